"""polygon() with odd `paths`, as openscad 2021.01 takes them (recorded from the binary).

An entry that is not a vector is an empty outline, an index is `(unsigned int)` of the number
(a non-number is 0, -7 is 4294967289, 1e10 wraps to 1410065408, NaN is 0), an index past the
points is left out with a WARNING printed while rendering, an empty or non-vector `paths` means
all points in order; the .csg dump shows `paths` as written.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from solidgen.io import load

MODEL = """\
pts = [[0,0],[10,0],[10,10],[0,10],[2,2],[8,2],[8,8],[2,8]];
sq = [[0,0],[10,0],[10,10],[0,10]];
linear_extrude(1) polygon(pts, paths=[[0,1,2,3],5,[4,5,6,7]]);
translate([20,0]) linear_extrude(1) polygon(pts, paths=[[0,1,2,3,99],[4,5,6,-7]]);
translate([40,0]) linear_extrude(1) polygon(pts, paths=[[0,1.5,2,3.7],[]]);
translate([60,0]) linear_extrude(1) polygon(pts, paths=[[0,1,2,1e10]]);
translate([80,0]) linear_extrude(1) polygon(pts, paths=[[0,1,2,"a"],[4,5,6,0/0]]);
translate([100,0]) linear_extrude(1) polygon(sq, paths=[]);
translate([120,0]) linear_extrude(1) polygon(sq, paths="abc");
translate([140,0]) linear_extrude(1) polygon(pts, paths=[0,1,2,3]);
"""
WARNINGS = """\
WARNING: Point index 99 is out of bounds (from paths[0][4]) in file pt.scad, line 4
WARNING: Point index 4294967289 is out of bounds (from paths[1][3]) in file pt.scad, line 4
WARNING: Point index 1410065408 is out of bounds (from paths[0][3]) in file pt.scad, line 6
"""
# openscad's .csg lines, from `paths = ` on
DUMPED_PATHS = [
    'paths = [[0, 1, 2, 3], 5, [4, 5, 6, 7]], convexity = 1);',
    'paths = [[0, 1, 2, 3, 99], [4, 5, 6, -7]], convexity = 1);',
    'paths = [[0, 1.5, 2, 3.7], []], convexity = 1);',
    'paths = [[0, 1, 2, 1e+10]], convexity = 1);',
    'paths = [[0, 1, 2, "a"], [4, 5, 6, nan]], convexity = 1);',
    'paths = [], convexity = 1);',
    'paths = "abc", convexity = 1);',
    'paths = [0, 1, 2, 3], convexity = 1);',
]
# per polygon: 100-36 (hole), 100-18 (the triangle 4,5,6), 100, 50, 50-18, 100, 100, nothing
VOLUME = 528.0


def test_odd_paths_give_openscads_geometry_and_warnings(tmp_path: Path, render_cli) -> None:
    (tmp_path / "pt.scad").write_text(MODEL)
    code, err = render_cli(["-o", "pt.stl", "pt.scad"], tmp_path)
    assert code == 0 and err == WARNINGS
    assert load(tmp_path / "pt.stl").volume() == pytest.approx(VOLUME, rel=1e-9)


def test_the_dump_shows_paths_as_written(tmp_path: Path, render_cli) -> None:
    (tmp_path / "pt.scad").write_text(MODEL)
    code, err = render_cli(["-o", "pt.csg", "pt.scad"], tmp_path)
    dumped = [line.split("paths = ", 1)[1] for line in (tmp_path / "pt.csg").read_text().splitlines()
              if "polygon(" in line]
    assert code == 0 and err == ""
    assert ["paths = " + text for text in dumped] == DUMPED_PATHS


def test_the_echo_file_has_no_render_time_warning(tmp_path: Path, render_cli) -> None:
    (tmp_path / "pt.scad").write_text(MODEL)
    code, _ = render_cli(["-o", "pt.echo", "pt.scad"], tmp_path)
    assert code == 0 and (tmp_path / "pt.echo").read_text() == ""


def test_only_index_lists_of_points_that_are_there_make_outlines(tmp_path: Path, render_cli) -> None:
    # paths=[0,1,2,3] is four empty outlines: openscad's top level object is empty
    (tmp_path / "e.scad").write_text("linear_extrude(1) polygon([[0,0],[1,0],[0,1]], paths=[0,1,2]);\n")
    code, err = render_cli(["-o", "e.stl", "e.scad"], tmp_path)
    assert code == 1 and err == "Current top level object is empty.\n"
    assert not (tmp_path / "e.stl").exists()
