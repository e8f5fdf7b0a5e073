"""polygon() points that are not two finite numbers: openscad 2021.01 prints an ERROR for the first
such point of each polygon while rendering (not in the .echo file), makes that polygon empty and
goes on (recorded from the binary)."""

from __future__ import annotations

from pathlib import Path

import pytest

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


def test_unreadable_points_are_errors_on_rendering(tmp_path: Path, render_cli) -> None:
    (tmp_path / "pp.scad").write_text(MODEL)
    code, err = render_cli(["-o", "pp.stl", "pp.scad"], tmp_path)
    assert code == 0 and err == ERRORS
    assert load(tmp_path / "pp.stl").volume() == pytest.approx(0.125)


def test_the_echo_file_has_none_of_them(tmp_path: Path, render_cli) -> None:
    (tmp_path / "pp.scad").write_text(MODEL)
    code, _ = render_cli(["-o", "pp.echo", "pp.scad"], tmp_path)
    assert code == 0 and (tmp_path / "pp.echo").read_text() == ""
