"""A 2D model asked for as a mesh, or a 3D one as SVG/DXF: openscad 2021.01's words, exit 1 and
no file (recorded from the binary)."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.mark.parametrize(("source", "output", "message"), [
    ("square(1);", "x.stl", "Current top level object is not a 3D object.\n"),
    ("square(1);", "x.off", "Current top level object is not a 3D object.\n"),
    ("cube(1);", "x.svg", "Current top level object is not a 2D object.\n"),
    ("cube(1);", "x.dxf", "Current top level object is not a 2D object.\n"),
])
def test_the_wrong_kind_of_object(tmp_path: Path, render_cli, source: str, output: str, message: str) -> None:
    (tmp_path / "m.scad").write_text(source + "\n")
    code, err = render_cli(["-o", output, "m.scad"], tmp_path)
    assert (code, err) == (1, message)
    assert not (tmp_path / output).exists()
