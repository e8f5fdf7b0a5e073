"""What openscad 2021.01 says when the top level has no geometry to export (recorded from the
binary): "empty" for a 3D format; for a 2D one (.svg, .dxf) "not a 2D object", even of an empty
2D result. Either way it exits 1 and writes no file."""

from __future__ import annotations

from pathlib import Path

import pytest

EMPTY_2D = ["square(0);", "circle(0);", "difference() { square(1); square(2); }",
            "intersection() { square(1); translate([5, 0]) square(1); }", "offset(r=-5) square(1);",
            "hull() square(0);", "projection() cube(0);"]
NOTHING = ["echo(1);", "assert(false);", "*square(1);"]
EMPTY_3D = ["cube(0);", "difference() { cube(1); cube(2); }",
            "intersection() { cube(1); translate([5, 0, 0]) cube(1); }"]

CASES = ([(source, ".svg", "not a 2D object") for source in EMPTY_2D + NOTHING + EMPTY_3D]
         + [(source, ".dxf", "not a 2D object") for source in EMPTY_2D[:2] + NOTHING[:1] + EMPTY_3D[:1]]
         + [(source, suffix, "empty") for source in EMPTY_2D[:3] + NOTHING + EMPTY_3D for suffix in (".stl", ".off")])


@pytest.mark.parametrize(("source", "suffix", "words"), CASES)
def test_openscads_words_for_nothing_to_export(tmp_path: Path, render_cli, source: str, suffix: str,
                                               words: str) -> None:
    (tmp_path / "m.scad").write_text(source + "\n")
    code, err = render_cli(["-o", f"m{suffix}", "m.scad"], tmp_path)
    assert code == 1
    assert err.splitlines()[-1] == f"Current top level object is {words}."
    assert not (tmp_path / f"m{suffix}").exists()
