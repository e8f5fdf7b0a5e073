"""A `solidgen render` that builds no geometry loads no numpy, nor the mesh libraries.

An interpreter run that only computes and echoes (`-o x.echo`, or a tree of groups dumped to
`-o x.csg`) is a whole process per file, as openscad's is, so numpy's start-up (0.1-0.2 s) would be
most of its time; numpy loads with the first geometry built.
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from solidgen import api
from solidgen.csg import nodes as N
from solidgen.csg.dump import fmt_value
from solidgen.io import load

NOT_FOR_AN_ECHO = ("numpy", "manifold3d", "trimesh", "scipy", "PIL")

LIBRARY = """function twice(x) = 2 * x;
module shout(s) { echo(str(s, "!")); children(); }
"""

MODEL = """include <MCAD/units.scad>
use <lib.scad>
function fib(n) = n < 2 ? n : fib(n - 1) + fib(n - 2);
squares = [for (i = [0:5]) if (i % 2 == 0) let(j = i * i) each [i, j]];
echo(fib(15), squares, twice(mm), sin(30), cos(60), str("a", 1.5, [1, 2]), ord("A"), chr(66));
assert(len(squares) == 6, "six");
r = rands(0, 1, 1000, 42);
echo(len(r), max(r) < 1, r[0] == rands(0, 1, 1, 42)[0]);
shout("hi") group() { echo(search("b", "abc"), norm([3, 4]), cross([1, 0, 0], [0, 1, 0])); }
"""

# what `openscad -o model.echo model.scad` and `-o model.csg` (2021.01) write for MODEL
MODEL_ECHO = ('ECHO: 610, [0, 0, 2, 4, 4, 16], 2, 0.5, 0.5, "a1.5[1, 2]", 65, "B"\n'
              "ECHO: 1000, true, true\n"
              'ECHO: "hi!"\n'
              "ECHO: [1], 5, [0, 0, 1]\n")
MODEL_CSG = "group() {\n\tgroup() {\n\t\tgroup();\n\t}\n}\n\n"


def _render_process(model: Path, out: Path) -> tuple[int, str, list[str]]:
    """Run the `solidgen` entry point on `render MODEL -o OUT`: exit status, stderr, the heavy modules loaded."""
    code = ("import sys\nfrom solidgen.cli.entry import main\n"
            f"sys.argv = ['solidgen', 'render', {str(model)!r}, '-o', {str(out)!r}]\n"
            "try:\n    main()\nexcept SystemExit as stop:\n    status = stop.code\nelse:\n    status = 0\n"
            f"print(sorted(m for m in {NOT_FOR_AN_ECHO!r} if m in sys.modules))\n"
            "sys.exit(status)\n")
    done = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True, timeout=120,
                          cwd=model.parent, env={**os.environ, "PYTHONWARNINGS": "ignore"})
    return done.returncode, done.stderr, ast.literal_eval(done.stdout.strip().splitlines()[-1])


@pytest.fixture
def model(tmp_path: Path) -> Path:
    (tmp_path / "lib.scad").write_text(LIBRARY)
    path = tmp_path / "model.scad"
    path.write_text(MODEL)
    return path


def test_echo_only_run_loads_no_numpy(model: Path) -> None:
    out = model.with_suffix(".echo")
    status, err, loaded = _render_process(model, out)
    assert status == 0, err
    assert loaded == []
    assert out.read_text() == MODEL_ECHO


def test_tree_of_groups_dumps_without_numpy(model: Path) -> None:
    out = model.with_suffix(".csg")
    status, err, loaded = _render_process(model, out)
    assert status == 0, err
    assert loaded == []
    assert out.read_text() == MODEL_CSG


def test_empty_top_level_is_told_without_numpy(tmp_path: Path) -> None:
    model = tmp_path / "empty.scad"
    model.write_text('x = 3;\necho(x);\n')
    status, err, loaded = _render_process(model, tmp_path / "empty.stl")
    assert (status, loaded) == (1, [])
    assert "Current top level object is empty." in err
    assert not (tmp_path / "empty.stl").exists()


def test_geometry_still_loads_numpy_and_renders(tmp_path: Path) -> None:
    model = tmp_path / "box.scad"
    model.write_text('echo("box");\ntranslate([5, 0, 0]) cube([1, 2, 3]);\n')
    out = tmp_path / "box.stl"
    status, err, loaded = _render_process(model, out)
    assert status == 0, err
    assert "numpy" in loaded and "manifold3d" in loaded
    assert load(out).volume() == pytest.approx(6.0)


def test_numpy_values_still_read_as_numbers() -> None:
    """numpy is only looked for where it is loaded: once it is, its scalars and arrays work as before."""
    assert api.cube(np.float32(2)).size == (2.0, 2.0, 2.0)
    assert api.rotate(np.int64(90), api.cube()).matrix[0] == pytest.approx((0.0, -1.0, 0.0, 0.0))
    assert len(api.prism(np.int64(5)).base) == 5
    assert api.polyhedron(np.eye(3), np.array([[0, 1, 2]])).faces == ((0, 1, 2),)
    assert N.Cube(size=np.array([1.0, 2.0, 3.0])).size == (1.0, 2.0, 3.0)  # frozen to tuples and floats
    assert type(N.Sphere(r=np.float32(1.5)).r) is float
    assert fmt_value(np.array([np.int64(1), 2.5])) == "[1, 2.5]"
