"""`node.dump()` is, line for line, the .csg text OpenSCAD 2021.01 writes for the same model."""

from __future__ import annotations

import pytest

import solidgen as sg
# OpenSCAD's render() is not in the top-level namespace, where `solidgen.render` is the renderer.
from solidgen.api import render

pytestmark = [
    pytest.mark.slow,
    # Some one-liners clamp $fa/$fs on purpose; OpenSCAD warns the same words.
    pytest.mark.filterwarnings(r"ignore:\$f[as] too small - clamping to 0.010000"),
]

C = sg.cube(1)
S = sg.sphere(1)
SQ = sg.square(1)

# (OpenSCAD source, the same model built with the Python API)
CASES: list = [
    # primitives
    ("cube([1,2,3], center=true);", lambda: sg.cube([1, 2, 3], center=True)),
    ("cube(2.5);", lambda: sg.cube(2.5)),
    ("sphere(r=2, $fn=10);", lambda: sg.sphere(2, fn=10)),
    ("sphere(r=1e-7, $fs=0.001, $fa=0.5);", lambda: sg.sphere(1e-7, fs=0.001, fa=0.5)),
    ("sphere(d=3, $fa=5, $fs=0.5);", lambda: sg.sphere(d=3, fa=5, fs=0.5)),
    ("cylinder(h=5, r1=2, r2=0, center=true);", lambda: sg.cylinder(h=5, r1=2, r2=0, center=True)),
    ("cylinder(h=3, r=1.5, $fn=7);", lambda: sg.cylinder(h=3, r=1.5, fn=7)),
    ("cylinder(h=3, d1=4, d2=2);", lambda: sg.cylinder(h=3, d1=4, d2=2)),
    ("polyhedron(points=[[0,0,0],[1,0,0],[0,1,0],[0,0,1]], faces=[[0,1,2],[0,3,1],[0,2,3],[1,3,2]]);",
     lambda: sg.polyhedron([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]],
                           [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])),
    ("polyhedron(points=[[0,0,0],[2,0,0],[2,2,0],[0,2,0],[1,1,1.5]], "
     "faces=[[0,1,4],[1,2,4],[2,3,4],[3,0,4],[1,0,3,2]], convexity=3);",
     lambda: sg.polyhedron([[0, 0, 0], [2, 0, 0], [2, 2, 0], [0, 2, 0], [1, 1, 1.5]],
                           [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [1, 0, 3, 2]], convexity=3)),
    ("polygon(points=[[0,0],[10,0],[0,10],[2,2],[4,2],[2,4]], paths=[[0,1,2],[3,4,5]]);",
     lambda: sg.polygon([[0, 0], [10, 0], [0, 10], [2, 2], [4, 2], [2, 4]], [[0, 1, 2], [3, 4, 5]])),
    ("polygon([[0,0],[1,0],[0,1]]);", lambda: sg.polygon([[0, 0], [1, 0], [0, 1]])),
    ("square([2,3]);", lambda: sg.square([2, 3])),
    ("square(4, center=true);", lambda: sg.square(4, center=True)),
    ("circle(d=4);", lambda: sg.circle(d=4)),
    ("circle(r=0.75, $fn=12);", lambda: sg.circle(0.75, fn=12)),
    # numbers: most arguments are streamed as C++ prints doubles (%g), a primitive's $fa/$fs
    # are clamped to 0.01, and points and matrices are written as OpenSCAD values
    ("sphere(r=1234565, $fn=1e-7);", lambda: sg.sphere(1234565, fn=1e-7)),
    ("cylinder(h=2e-5, r1=1234565, r2=1e-7, $fs=0.001);", lambda: sg.cylinder(h=2e-5, r1=1234565, r2=1e-7, fs=0.001)),
    ("circle(r=2e-5, $fa=0.002);", lambda: sg.circle(2e-5, fa=0.002)),
    ("cube([1e-7, 2e-5, 1234565]);", lambda: sg.cube([1e-7, 2e-5, 1234565])),
    ("square([-0.0, 1234575]);", lambda: sg.square([-0.0, 1234575])),
    ("linear_extrude(height=2e-5, twist=1e-7, scale=[2e-5, 1234565], $fs=0.001, $fa=0.001) square(1);",
     lambda: sg.linear_extrude(2e-5, SQ, twist=1e-7, scale=[2e-5, 1234565], fs=0.001, fa=0.001)),
    ("linear_extrude(height=1234565, slices=3, scale=1e-7) square(1);",
     lambda: sg.linear_extrude(1234565, SQ, slices=3, scale=1e-7)),
    ("rotate_extrude(angle=2e-5, $fs=0.001, $fa=0.001, $fn=1e-7) square(1);",
     lambda: sg.rotate_extrude(SQ, angle=2e-5, fs=0.001, fa=0.001, fn=1e-7)),
    ("offset(r=1e-7, $fs=0.001, $fa=0.001) square(1);", lambda: sg.offset(SQ, r=1e-7, fs=0.001, fa=0.001)),
    ("offset(delta=1234565) square(1);", lambda: sg.offset(SQ, delta=1234565)),
    ("color([1e-7, 2e-5, 0.5, 0.1234565]) cube(1);", lambda: sg.color([1e-7, 2e-5, 0.5, 0.1234565], C)),
    ("resize([1e-7, 2e-5, 1234565]) cube(1);", lambda: sg.resize([1e-7, 2e-5, 1234565], C)),
    ("polygon([[1e-7, 2e-5], [1234565, 0], [0, 1]]);", lambda: sg.polygon([[1e-7, 2e-5], [1234565, 0], [0, 1]])),
    ("polyhedron([[1e-7,0,0],[2e-5,0,0],[0,1234565,0],[0,0,1]], [[0,1,2],[0,3,1],[0,2,3],[1,3,2]]);",
     lambda: sg.polyhedron([[1e-7, 0, 0], [2e-5, 0, 0], [0, 1234565, 0], [0, 0, 1]],
                           [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])),
    # transforms
    ("translate([1,2,3]) cube(1);", lambda: sg.translate([1, 2, 3], C)),
    ("translate([1e-7, 1e7, 123456789]) cube(1);", lambda: sg.translate([1e-7, 1e7, 123456789], C)),
    ("translate([0.1, 1/3, 2e-5]) cube(1);", lambda: sg.translate([0.1, 1 / 3, 2e-5], C)),
    ("translate([0.000001, 0.0000015, 123456]) cube(1);", lambda: sg.translate([0.000001, 0.0000015, 123456], C)),
    ("translate([1234565, 1234575, 1234585]) cube(1);", lambda: sg.translate([1234565, 1234575, 1234585], C)),
    ("translate([-0.0, 1e21, 999999.5]) cube(1);", lambda: sg.translate([-0.0, 1e21, 999999.5], C)),
    ("translate([-2.5, 0.1+0.2, -1e-300]) cube(1);", lambda: sg.translate([-2.5, 0.1 + 0.2, -1e-300], C)),
    ("rotate(45, [1,1,0]) cube(1);", lambda: sg.rotate(45, C, v=[1, 1, 0])),
    ("rotate(-120, [0.3,-2,5]) cube(1);", lambda: sg.rotate(-120, C, v=[0.3, -2, 5])),
    ("rotate([10,20,30]) cube(1);", lambda: sg.rotate([10, 20, 30], C)),
    ("rotate([90,180,-90]) cube(1);", lambda: sg.rotate([90, 180, -90], C)),
    ("rotate([0,0,45]) cube(1);", lambda: sg.rotate([0, 0, 45], C)),
    ("rotate(30) cube(1);", lambda: sg.rotate(30, C)),
    ("rotate(390) cube(1);", lambda: sg.rotate(390, C)),
    ("scale([2,-1,0.5]) cube(1);", lambda: sg.scale([2, -1, 0.5], C)),
    ("scale(3) cube(1);", lambda: sg.scale(3, C)),
    ("mirror([1,1,0]) cube(1);", lambda: sg.mirror([1, 1, 0], C)),
    ("mirror([0,0,1]) cube(1);", lambda: sg.mirror([0, 0, 1], C)),
    ("multmatrix([[1,0.5,0,1],[0,1,0,2],[0,0,1,3],[0.1,0.2,0.3,2]]) cube(1);",
     lambda: sg.multmatrix([[1, 0.5, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0.1, 0.2, 0.3, 2]], C)),
    ("multmatrix([[1,0.5,0,1],[0,1,0,2],[0,0,1,3],[0.1,0.2,0.3,1]]) cube(1);",
     lambda: sg.multmatrix([[1, 0.5, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3], [0.1, 0.2, 0.3, 1]], C)),
    ("multmatrix([[1,0.5,0,1],[0,1,0,2],[0,0,1,3]]) cube(1);",
     lambda: sg.multmatrix([[1, 0.5, 0, 1], [0, 1, 0, 2], [0, 0, 1, 3]], C)),
    # colour
    ('color("red") cube(1);', lambda: sg.color("red", C)),
    ('color("DarkOliveGreen") cube(1);', lambda: sg.color("DarkOliveGreen", C)),
    ('color("#00ff0080") cube(1);', lambda: sg.color("#00ff0080", C)),
    ('color("#f0a") cube(1);', lambda: sg.color("#f0a", C)),
    ('color("blue", 0.5) cube(1);', lambda: sg.color("blue", C, alpha=0.5)),
    ('color("#ff000080", 0.25) cube(1);', lambda: sg.color("#ff000080", C, alpha=0.25)),
    ('color("transparent") cube(1);', lambda: sg.color("transparent", C)),
    ("color([0.2,0.3,0.4]) cube(1);", lambda: sg.color([0.2, 0.3, 0.4], C)),
    ("color([0.2,0.3,0.4,0.7]) cube(1);", lambda: sg.color([0.2, 0.3, 0.4, 0.7], C)),
    # extrusions
    ("linear_extrude(height=10, twist=90, slices=5, scale=[1,2]) square(1);",
     lambda: sg.linear_extrude(10, SQ, twist=90, slices=5, scale=[1, 2])),
    ("linear_extrude(height=10) square(1);", lambda: sg.linear_extrude(10, SQ)),
    ("linear_extrude(height=5, twist=0) square(1);", lambda: sg.linear_extrude(5, SQ, twist=0)),
    ("linear_extrude(height=5, slices=4) square(1);", lambda: sg.linear_extrude(5, SQ, slices=4)),
    ("linear_extrude(height=10, twist=30) square(1);", lambda: sg.linear_extrude(10, SQ, twist=30)),
    ("linear_extrude(height=10, twist=-30, slices=3) square(1);",
     lambda: sg.linear_extrude(10, SQ, twist=-30, slices=3)),
    ("linear_extrude(height=10, center=true, scale=0.5, $fn=8) square(1);",
     lambda: sg.linear_extrude(10, SQ, center=True, scale=0.5, fn=8)),
    ("linear_extrude(height=2, convexity=4, scale=[0,1.5], $fa=3, $fs=0.25) square(1);",
     lambda: sg.linear_extrude(2, SQ, convexity=4, scale=[0, 1.5], fa=3, fs=0.25)),
    ("rotate_extrude(angle=90, $fn=10) translate([2,0]) square(1);",
     lambda: sg.rotate_extrude(sg.translate([2, 0], SQ), angle=90, fn=10)),
    ("rotate_extrude() translate([2,0]) square(1);",
     lambda: sg.rotate_extrude(sg.translate([2, 0], SQ))),
    ("rotate_extrude(angle=-45.5, convexity=4) translate([2,0]) square(1);",
     lambda: sg.rotate_extrude(sg.translate([2, 0], SQ), angle=-45.5, convexity=4)),
    ("rotate_extrude(angle=400) translate([2,0]) square(1);",
     lambda: sg.rotate_extrude(sg.translate([2, 0], SQ), angle=400)),
    ("rotate_extrude(angle=-360) translate([2,0]) square(1);",
     lambda: sg.rotate_extrude(sg.translate([2, 0], SQ), angle=-360)),
    # 2D operations
    ("offset(r=1) square(1);", lambda: sg.offset(SQ, r=1)),
    ("offset(r=-0.25, $fn=16) square(1);", lambda: sg.offset(SQ, r=-0.25, fn=16)),
    ("offset(delta=2) square(1);", lambda: sg.offset(SQ, delta=2)),
    ("offset(delta=2, chamfer=true) square(1);", lambda: sg.offset(SQ, delta=2, chamfer=True)),
    ("offset() square(1);", lambda: sg.offset(SQ)),
    ("projection(cut=true) cube(1);", lambda: sg.projection(C, cut=True)),
    ("projection() cube(1);", lambda: sg.projection(C)),
    # operations and booleans
    ("hull() { cube(1); sphere(1); }", lambda: sg.hull(C, S)),
    ("minkowski() { cube(1); sphere(1); }", lambda: sg.minkowski(C, S)),
    ("minkowski(convexity=5) { square(1); circle(1); }", lambda: sg.minkowski(SQ, sg.circle(1), convexity=5)),
    ("resize([10,0,0], auto=true) cube(1);", lambda: sg.resize([10, 0, 0], C, auto=True)),
    ("resize([10,0,7], auto=[true,false,false]) cube(1);",
     lambda: sg.resize([10, 0, 7], C, auto=[True, False, False])),
    ("resize([10,20]) square(1);", lambda: sg.resize([10, 20], SQ)),
    ("union() { cube(1); sphere(1); }", lambda: sg.union(C, S)),
    ("difference() { cube(1); sphere(1); translate([1,0,0]) sphere(0.5); }",
     lambda: sg.difference(C, S, sg.translate([1, 0, 0], sg.sphere(0.5)))),
    ("intersection() { cube(1); sphere(1); }", lambda: sg.intersection(C, S)),
    ("group() { cube(1); }", lambda: sg.group(C)),
    ("render(convexity=3) cube(1);", lambda: render(C, convexity=3)),
    ("render() { cube(1); sphere(1); }", lambda: render(C, S)),
    ("translate([1,0,0]) rotate([0,90,0]) difference() { cube(2, center=true); cylinder(h=3, r=0.5, center=true); }",
     lambda: sg.translate([1, 0, 0], sg.rotate([0, 90, 0], sg.difference(
         sg.cube(2, center=True), sg.cylinder(h=3, r=0.5, center=True))))),
]


def _scad(case) -> str:
    return case.values[0] if hasattr(case, "values") else case[0]


@pytest.fixture(scope="module", autouse=True)
def _prefetch(openscad) -> None:
    openscad.run_many([_scad(c) for c in CASES], "csg")


@pytest.mark.parametrize(("scad", "build"), CASES, ids=[_scad(c) for c in CASES])
def test_dump_is_openscads(openscad, scad: str, build) -> None:
    expected = openscad.csg(scad).rstrip("\n").splitlines()
    got = build().dump().rstrip("\n").splitlines()
    assert got == expected
