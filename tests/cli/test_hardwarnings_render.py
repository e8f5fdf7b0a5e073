"""`--hardwarnings` meets a WARNING that comes while rendering (an import() of a missing file):
openscad 2021.01 prints the line and exits 1 without writing the file (recorded from the binary)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from solidgen.cli import main as cli_main

MISSING = 'echo("a");\nimport("nope.stl");\ncube(1);\necho("b");\n'


def _render(args: list[str], cwd: Path, monkeypatch, capsys) -> tuple[int, str]:
    monkeypatch.chdir(cwd)
    monkeypatch.setattr(sys, "argv", ["solidgen", "render", *args])
    code = 0
    try:
        cli_main.main()
    except SystemExit as stop:
        code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
    return code, capsys.readouterr().err


@pytest.mark.parametrize("output", ["hw.stl", "hw.png"])
def test_a_render_warning_stops_a_hardwarnings_run(tmp_path: Path, monkeypatch, capsys, output: str) -> None:
    (tmp_path / "hw.scad").write_text(MISSING)
    code, err = _render(["--hardwarnings", "-o", output, "hw.scad"], tmp_path, monkeypatch, capsys)
    assert code == 1 and not (tmp_path / output).exists()
    assert err == ('ECHO: "a"\nECHO: "b"\n'
                   f"WARNING: Can't open import file '{tmp_path / 'nope.stl'}', import() at line 2\n")


def test_without_hardwarnings_the_render_goes_on(tmp_path: Path, monkeypatch, capsys) -> None:
    (tmp_path / "hw.scad").write_text(MISSING)
    code, err = _render(["-o", "hw.stl", "hw.scad"], tmp_path, monkeypatch, capsys)
    assert code == 0 and (tmp_path / "hw.stl").exists()
    assert err.endswith(f"WARNING: Can't open import file '{tmp_path / 'nope.stl'}', import() at line 2\n")
