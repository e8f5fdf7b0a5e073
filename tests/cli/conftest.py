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
