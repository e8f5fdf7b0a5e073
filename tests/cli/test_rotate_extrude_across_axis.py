"""rotate_extrude() of a profile on both sides of the Y axis in a .scad model: openscad 2021.01
prints an ERROR while rendering, makes nothing of that object, renders the rest and exits 0
(recorded from the binary); the Python API still raises InvalidArgument (tests/csg)."""

from __future__ import annotations

from pathlib import Path

import pytest

from solidgen.errors import GeometryErrorWarning
from solidgen.io import load
from solidgen.scad.evaluator import evaluate_file

# each test its own $fn: geometry is cached per process by the tree's structure, and the ERROR
# comes with the evaluation (once per process, as openscad's own cache would have it)
ACROSS = "rotate_extrude($fn={fn}) polygon([[-1,0],[2,0],[2,1],[-1,1]]);\ncube(0.5);\n"
ERROR = "ERROR: all points for rotate_extrude() must have the same X coordinate sign (range is -1.00 -> 2.00)\n"


@pytest.mark.parametrize(("flags", "fn"), [([], 16), (["--hardwarnings"], 17)])
def test_the_error_is_printed_and_the_rest_rendered(tmp_path: Path, render_cli, flags: list[str],
                                                    fn: int) -> None:
    (tmp_path / "re.scad").write_text(ACROSS.format(fn=fn))
    code, err = render_cli([*flags, "-o", "re.stl", "re.scad"], tmp_path)
    assert code == 0 and err == ERROR
    assert load(tmp_path / "re.stl").volume() == pytest.approx(0.125)


def test_nothing_else_is_empty(tmp_path: Path, render_cli) -> None:
    (tmp_path / "re.scad").write_text("echo(1);\n" + ACROSS.format(fn=18).splitlines()[0] + "\n")
    code, err = render_cli(["-o", "re.stl", "re.scad"], tmp_path)
    assert code == 1 and err == "ECHO: 1\n" + ERROR + "Current top level object is empty.\n"


def test_evaluating_the_scad_tree_warns(tmp_path: Path) -> None:
    path = tmp_path / "re.scad"
    path.write_text(ACROSS.format(fn=19))
    with pytest.warns(GeometryErrorWarning, match="same X coordinate sign"):
        solid = evaluate_file(path).root.evaluate()
    assert solid.volume() == pytest.approx(0.125)
