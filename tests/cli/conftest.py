"""Fixtures of the CLI tests."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from solidgen.cli import main as cli_main


@pytest.fixture
def render_cli(monkeypatch, capsys) -> Callable[[list[str], Path], tuple[int, str]]:
    """`render_cli(args, cwd)` runs `solidgen render *args` in `cwd` in this process: (exit status, stderr)."""

    def run(args: list[str], cwd: Path) -> tuple[int, str]:
        monkeypatch.chdir(cwd)
        monkeypatch.setattr(sys, "argv", ["solidgen", "render", *args])
        code = 0
        try:
            cli_main.main()
        except SystemExit as stop:
            code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
        return code, capsys.readouterr().err
    return run
