"""How often a message given while building geometry is printed, as openscad 2021.01 prints it
(recorded from the binary): once per build. Its geometry cache takes a node's result when the
node's parent is done, so an equal node met later is not built again (and says nothing), but
equal siblings, and equal nodes under siblings not yet done, are each built (each with its own
line)."""

from __future__ import annotations

from pathlib import Path

BAD = "polygon([[0,0],[10,0],[10,10]], paths=[[0,1,2,7]])"

MODULE_TWICE = f"""\
module m() {BAD};
m();
m();
translate([20,0]) m();
translate([40,0]) {BAD};
translate([60,0]) polygon([[0,0],[10,0],[10,10]], paths=[[0,1,2,7.5]]);
"""
MODULE_TWICE_ERR = """\
WARNING: Point index 7 is out of bounds (from paths[0][3]) in file m.scad, line 1
WARNING: Point index 7 is out of bounds (from paths[0][3]) in file m.scad, line 6
"""

SIBLINGS = f"""\
{BAD};
{BAD};
translate([1,0]) {BAD};
translate([1,0]) {BAD};
union() {{
{BAD};
}}
"""
SIBLINGS_ERR = """\
WARNING: Point index 7 is out of bounds (from paths[0][3]) in file s.scad, line 1
WARNING: Point index 7 is out of bounds (from paths[0][3]) in file s.scad, line 2
WARNING: Point index 7 is out of bounds (from paths[0][3]) in file s.scad, line 3
"""

ERRORS = """\
rotate_extrude() polygon([[-1,0],[10,0],[10,10]]);
translate([50,0]) rotate_extrude() polygon([[-1,0],[10,0],[10,10]]);
translate([0,0,30]) linear_extrude(1) polygon([[0,0],[1,0],[1/0,1]]);
translate([0,0,40]) linear_extrude(1) polygon([[0,0],[1,0],[1/0,1]]);
cube(1);
"""
ERRORS_ERR = """\
ERROR: all points for rotate_extrude() must have the same X coordinate sign (range is -1.00 -> 10.00)
ERROR: all points for rotate_extrude() must have the same X coordinate sign (range is -1.00 -> 10.00)
ERROR: Unable to convert points[2] = [inf, 1] to a vec2 of numbers in file e.scad, line 3
"""


def test_a_module_instantiated_twice_warns_once(tmp_path: Path, render_cli) -> None:
    (tmp_path / "m.scad").write_text(MODULE_TWICE)
    code, err = render_cli(["-o", "m.svg", "m.scad"], tmp_path)
    assert code == 0 and err == MODULE_TWICE_ERR


def test_equal_siblings_each_warn_at_their_own_line(tmp_path: Path, render_cli) -> None:
    (tmp_path / "s.scad").write_text(SIBLINGS)
    code, err = render_cli(["-o", "s.svg", "s.scad"], tmp_path)
    assert code == 0 and err == SIBLINGS_ERR


def test_the_same_error_text_twice_is_printed_twice(tmp_path: Path, render_cli) -> None:
    (tmp_path / "e.scad").write_text(ERRORS)
    code, err = render_cli(["-o", "e.stl", "e.scad"], tmp_path)
    assert code == 0 and err == ERRORS_ERR


def test_a_second_run_in_one_process_says_them_again(tmp_path: Path, render_cli) -> None:
    (tmp_path / "s.scad").write_text(SIBLINGS)
    first = render_cli(["-o", "s.svg", "s.scad"], tmp_path)
    assert render_cli(["-o", "t.svg", "s.scad"], tmp_path) == first == (0, SIBLINGS_ERR)
