"""Fixtures of the CLI tests."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from solidgen.cli import main as cli_main


@pytest.fixture
def render_status(monkeypatch) -> Callable[[list[str], Path], int]:
    """`render_status(args, cwd)` runs `solidgen render *args` in `cwd` in this process: its exit status
    (its output left to whichever capture the test asks for)."""

    def run(args: list[str], cwd: Path) -> int:
        monkeypatch.chdir(cwd)
        monkeypatch.setattr(sys, "argv", ["solidgen", "render", *args])
        try:
            cli_main.main()
        except SystemExit as stop:
            return stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
        return 0
    return run


@pytest.fixture
def render_cli(render_status, capsys) -> Callable[[list[str], Path], tuple[int, str]]:
    """`render_cli(args, cwd)` runs `solidgen render *args` in `cwd` in this process: (exit status, stderr)."""

    def run(args: list[str], cwd: Path) -> tuple[int, str]:
        code = render_status(args, cwd)
        return code, capsys.readouterr().err
    return run


@pytest.fixture
def echo_text(tmp_path, render_cli, monkeypatch) -> Callable[[str, str, str], str]:
    """`echo_text(name, source, codegen)`: the .echo `solidgen render` writes for `source` (saved as
    NAME.scad), through the closures alone (codegen "closures") or through code generated from each
    function's first call ("generated"); the run must exit 0."""
    from solidgen.scad import codegen as generator

    def run(name: str, source: str, codegen: str) -> str:
        monkeypatch.setenv("SOLIDGEN_NO_CODEGEN", "1" if codegen == "closures" else "0")
        monkeypatch.setattr(generator, "GENERATE_AFTER", 1)
        (tmp_path / f"{name}.scad").write_text(source)
        code, _ = render_cli(["-o", f"{name}.echo", f"{name}.scad"], tmp_path)
        assert code == 0
        return (tmp_path / f"{name}.echo").read_text()
    return run
