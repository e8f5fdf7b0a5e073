"""A convexity as openscad 2021.01 stores it, and text() of what is not a string, read from the .csg
tree (every expected number below is what the binary wrote for the same calls). The C++ converts
the number to an int (toward zero; NaN, the infinities and anything out of int's range become
INT_MIN); minkowski() and resize() keep it unsigned, render() and projection() as it is, and the
primitives, extrusions and import() take their default for anything under 1."""

from __future__ import annotations

import re
from pathlib import Path

VALUES = ("-5", "0", "0.5", "1e10", '"a"', "0/0", "1/0", "-1/0", "undef", "3.9", "-0.5", "4294967297")
INT_MIN, WRAPPED = -2147483648, 2147483648
CALLS = {  # module call with the convexity as {v} -> what openscad wrote for each of VALUES
    "minkowski(convexity = {v}) cube();": [4294967291, 0, 0, WRAPPED, 0, WRAPPED, WRAPPED, WRAPPED, 0, 3, 0, WRAPPED],
    "render(convexity = {v}) cube();": [-5, 0, 0, INT_MIN, 1, INT_MIN, INT_MIN, INT_MIN, 1, 3, 0, INT_MIN],
    "projection(convexity = {v}) cube();": [-5, 0, 0, INT_MIN, 0, INT_MIN, INT_MIN, INT_MIN, 0, 3, 0, INT_MIN],
    "resize([1, 1, 1], convexity = {v}) cube();": [4294967291, 0, 0, WRAPPED, 0, WRAPPED, WRAPPED, WRAPPED, 0, 3, 0,
                                                   WRAPPED],
    "linear_extrude(1, convexity = {v}) square();": [1, 1, 1, 1, 1, 1, 1, 1, 1, 3, 1, 1],
    "rotate_extrude(convexity = {v}) square();": [2, 2, 2, 2, 2, 2, 2, 2, 2, 3, 2, 2],
    "polyhedron([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]], "
    "convexity = {v});": [1, 1, 1, 1, 1, 1, 1, 1, 1, 3, 1, 1],
    "polygon([[0, 0], [1, 0], [0, 1]], convexity = {v});": [1, 1, 1, 1, 1, 1, 1, 1, 1, 3, 1, 1],
    'import("nofile.stl", convexity = {v});': [1, 1, 1, 1, 1, 1, 1, 1, 1, 3, 1, 1],
}


def test_convexity_as_openscad_stores_it(tmp_path: Path, render_cli) -> None:
    source = "".join(call.format(v=v) + "\n" for call in CALLS for v in VALUES)
    (tmp_path / "c.scad").write_text(source)
    code, _ = render_cli(["-o", "c.csg", "c.scad"], tmp_path)
    written = [int(m.group(1)) for m in re.finditer(r"convexity = (-?\d+)", (tmp_path / "c.csg").read_text())]
    assert code == 0 and written == [number for expected in CALLS.values() for number in expected]


def test_text_of_a_non_string_is_empty(tmp_path: Path, render_cli) -> None:
    (tmp_path / "t.scad").write_text('text(5); text(undef); text([1]); text(true); text("ok");\n')
    code, _ = render_cli(["-o", "t.csg", "t.scad"], tmp_path)
    texts = re.findall(r'text\(text = "([^"]*)"', (tmp_path / "t.csg").read_text())
    assert code == 0 and texts == ["", "", "", "", "ok"]
