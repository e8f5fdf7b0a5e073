"""polygon() points that are not two finite numbers: openscad 2021.01 prints an ERROR for the first
such point of each polygon while rendering (not in the .echo file), makes that polygon empty and
goes on (recorded from the binary)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from solidgen.cli import main as cli_main
from solidgen.io import load

MODEL = """\
linear_extrude(1) polygon([[0,0],[2,"a"],["b",1]]);
translate([5,0,0]) cube(0.5);
linear_extrude(1) polygon([[0,0],[2,1],[0,1], 7]);
linear_extrude(1) polygon([[0,0],[2,1/0]]);
linear_extrude(1) polygon(points=5);
"""
ERRORS = """\
ERROR: Unable to convert points[1] = [2, "a"] to a vec2 of numbers in file pp.scad, line 1
ERROR: Unable to convert points[3] = 7 to a vec2 of numbers in file pp.scad, line 3
ERROR: Unable to convert points[1] = [2, inf] to a vec2 of numbers in file pp.scad, line 4
"""


def _render(args: list[str], cwd: Path, monkeypatch, capsys) -> tuple[int, str]:
    monkeypatch.chdir(cwd)
    monkeypatch.setattr(sys, "argv", ["solidgen", "render", *args])
    code = 0
    try:
        cli_main.main()
    except SystemExit as stop:
        code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
    return code, capsys.readouterr().err


def test_unreadable_points_are_errors_on_rendering(tmp_path: Path, monkeypatch, capsys) -> None:
    (tmp_path / "pp.scad").write_text(MODEL)
    code, err = _render(["-o", "pp.stl", "pp.scad"], tmp_path, monkeypatch, capsys)
    assert code == 0 and err == ERRORS
    assert load(tmp_path / "pp.stl").volume() == pytest.approx(0.125)


def test_the_echo_file_has_none_of_them(tmp_path: Path, monkeypatch, capsys) -> None:
    (tmp_path / "pp.scad").write_text(MODEL)
    code, _ = _render(["-o", "pp.echo", "pp.scad"], tmp_path, monkeypatch, capsys)
    assert code == 0 and (tmp_path / "pp.echo").read_text() == ""
