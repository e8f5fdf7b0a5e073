"""The CLI on .scad files: geometry, OpenSCAD's echo lines, its .csg text, and located errors."""

import subprocess
import sys

import pytest

from solidgen.io import load

PLATE = """\
module holes(n=3) { for (i=[0:n-1]) translate([i*10+5, 5, -1]) cylinder(h=12, r=2, $fn=24); }
echo("plate", size=[n*10, 10]);
n = 4;
difference() { cube([n*10, 10, 10]); holes(n); }
"""

# What `openscad -o plate.csg plate.scad` (2021.01) writes for PLATE, byte for byte.
PLATE_CSG = "difference() {\n\tcube(size = [40, 10, 10], center = false);\n\tgroup() {\n\t\tgroup() {\n" + "".join(
    f"\t\t\tmultmatrix([[1, 0, 0, {x}], [0, 1, 0, 5], [0, 0, 1, -1], [0, 0, 0, 1]]) {{\n"
    "\t\t\t\tcylinder($fn = 24, $fa = 12, $fs = 2, h = 12, r1 = 2, r2 = 2, center = false);\n\t\t\t}\n"
    for x in (5, 15, 25, 35)) + "\t\t}\n\t}\n}\n\n"


def run(*args):
    return subprocess.run([sys.executable, "-m", "solidgen.cli.entry", *map(str, args)],
                          capture_output=True, text=True, timeout=120)


@pytest.fixture
def plate(tmp_path):
    path = tmp_path / "plate.scad"
    path.write_text(PLATE)
    return path


def test_scad_to_stl_with_echo(plate, tmp_path):
    out = tmp_path / "plate.stl"
    proc = run("render", plate, "-o", out)
    assert proc.returncode == 0, proc.stderr
    assert 'ECHO: "plate", size = [40, 10]' in proc.stderr
    mesh = load(out).merged()
    assert mesh.is_watertight() and mesh.genus() == 4


def test_scad_csg_is_openscads(plate, tmp_path):
    out = tmp_path / "plate.csg"
    assert run("render", plate, "-o", out).returncode == 0
    assert out.read_text() == PLATE_CSG


def test_scad_defines_override_assignments(plate, tmp_path):
    proc = run("render", plate, "-o", tmp_path / "p.stl", "-D", "n=2")
    assert proc.returncode == 0 and "size = [20, 10]" in proc.stderr


def test_scad_syntax_error_is_located(tmp_path):
    bad = tmp_path / "bad.scad"
    bad.write_text("cube(1);\nsphere(2)\ntranslate([1,0,0] cube(1);\n")
    out = tmp_path / "bad.stl"
    proc = run("render", bad, "-o", out)
    assert proc.returncode == 1
    assert "bad.scad:3:" in proc.stderr and "syntax error" in proc.stderr and "^" in proc.stderr
    assert "Traceback" not in proc.stderr and not out.exists()


def test_scad_assertion_stops_with_openscads_words(tmp_path):
    bad = tmp_path / "assert.scad"
    bad.write_text('x = 5;\nassert(x < 3, "too big");\ncube(x);\n')
    proc = run("render", bad, "-o", tmp_path / "a.stl")
    assert proc.returncode == 1
    assert "Assertion '(x < 3)' failed" in proc.stderr and "too big" in proc.stderr
