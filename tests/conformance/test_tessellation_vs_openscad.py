"""solidgen tessellates and evaluates as OpenSCAD 2021.01 does, checked against the real binary.

Each case is one line of OpenSCAD and the same model built with the Python API.
For a solid, OpenSCAD's OFF export and ours must have the same number of
distinct vertices, the same vertex set (OFF keeps 6 significant digits, so
within 1e-5 of the model's size) and the same volume (rel 1e-5). For a
shape, OpenSCAD's SVG export and ours must agree the same way on vertices
and area. OpenSCAD's special variables reach a node's children, ours do not,
so every child below carries its own $fn/$fa/$fs.

Where the two kernels cannot agree vertex for vertex, the case says why and
asserts what must still hold.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import pytest

import solidgen as sg
from openscad_runner import nearest_distances, point_set_distance
from solidgen.csg.dump import dump
from solidgen.geom.offset import CLIPPER_SCALE
from solidgen.geom.tessellation import cos_degrees, sin_degrees

pytestmark = [
    pytest.mark.slow,
    # The LIMITS cases clamp $fa/$fs on purpose; OpenSCAD warns the same words.
    pytest.mark.filterwarnings(r"ignore:\$f[as] too small - clamping to 0.010000"),
]

# OFF and SVG keep 6 significant digits.
REL = 1e-5
# OpenSCAD 2021.01 puts every 2D boolean, offset and minkowski result on Clipper's
# 1/65536 grid (truncating), so its vertices may be that far from exact ones.
GRID = 2.0 / CLIPPER_SCALE


@dataclass(frozen=True)
class Case:
    """One model: OpenSCAD source and the same model from the Python API."""

    id: str
    scad: str
    build: Callable[[], sg.Node] = field(compare=False)
    # What must match: "exact" (count, vertex set, measure), "measure+subset" (measure, and
    # every vertex of ours is one of OpenSCAD's), "measure+corners" (measure, and the vertex
    # sets agree once points in the middle of straight edges are dropped).
    check: str = "exact"

    @property
    def dim(self) -> int:
        return self.build().dim


def _fmt(x: float | bool | list) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, list):
        return "[" + ",".join(_fmt(v) for v in x) + "]"
    return repr(float(x)) if not float(x).is_integer() else str(int(x))


def _special(fn: float, fa: float, fs: float) -> str:
    return f"$fn={_fmt(fn)}, $fa={_fmt(fa)}, $fs={_fmt(fs)}"


# -- spheres, cylinders, circles -------------------------------------------------------------

RADII = [0.5, 1, 3, 10, 25, 100]
FNS = [0, 3, 5, 8, 31, 64]
FAS = [12, 5]
FSS = [2, 0.5]

SPHERES = [
    Case(f"sphere-r{r}-fn{fn}-fa{fa}-fs{fs}", f"sphere(r={_fmt(r)}, {_special(fn, fa, fs)});",
         lambda r=r, fn=fn, fa=fa, fs=fs: sg.sphere(r, fn=fn, fa=fa, fs=fs))
    for r, fn, fa, fs in itertools.product(RADII, FNS, FAS, FSS)
]

CIRCLES = [
    Case(f"circle-r{r}-fn{fn}-fa{fa}-fs{fs}", f"circle(r={_fmt(r)}, {_special(fn, fa, fs)});",
         lambda r=r, fn=fn, fa=fa, fs=fs: sg.circle(r, fn=fn, fa=fa, fs=fs))
    for r, fn, fa, fs in itertools.product(RADII, FNS, FAS, FSS)
]

CYLINDERS = [
    Case(f"cylinder-h{h}-r{r1}-{r2}-c{int(c)}-fn{fn}-fa{fa}-fs{fs}",
         f"cylinder(h={_fmt(h)}, r1={_fmt(r1)}, r2={_fmt(r2)}, center={_fmt(c)}, {_special(fn, fa, fs)});",
         lambda h=h, r1=r1, r2=r2, c=c, fn=fn, fa=fa, fs=fs:
         sg.cylinder(h=h, r1=r1, r2=r2, center=c, fn=fn, fa=fa, fs=fs))
    for h, (r1, r2), c, fn, (fa, fs) in itertools.product(
        [1, 10], [(2, 2), (3, 1), (1.5, 4), (0, 2), (2, 0), (25, 25)], [False, True],
        [0, 5, 17], [(12, 2), (5, 0.5)])
]

# -- linear_extrude ---------------------------------------------------------------------------

PROFILES = {
    "rect": ("square([4,2]);", lambda: sg.square([4, 2])),
    "disc": ("translate([1,0.5]) circle(3, $fn=12);", lambda: sg.translate([1, 0.5], sg.circle(3, fn=12))),
    "notch": ("polygon([[-3,-2],[4,-2],[4,3],[1,0.5],[-3,3]]);",
              lambda: sg.polygon([[-3, -2], [4, -2], [4, 3], [1, 0.5], [-3, 3]])),
    "ring": ("polygon([[-3,-3],[3,-3],[3,3],[-3,3],[-1,-1.5],[1.5,-1],[1,1.5],[-1.5,1]], "
             "[[0,1,2,3],[4,5,6,7]]);",
             lambda: sg.polygon([[-3, -3], [3, -3], [3, 3], [-3, 3], [-1, -1.5], [1.5, -1], [1, 1.5], [-1.5, 1]],
                                [[0, 1, 2, 3], [4, 5, 6, 7]])),
}


def _extrude_case(profile: str, height: float, twist: float, slices: int | None, scale, center: bool,
                  fn: float = 0, fa: float = 12, fs: float = 2) -> Case:
    scad_child, build_child = PROFILES[profile]
    args = f"height={_fmt(height)}, twist={_fmt(twist)}, scale={_fmt(scale)}, center={_fmt(center)}"
    if slices is not None:
        args += f", slices={slices}"
    scad = f"linear_extrude({args}, {_special(fn, fa, fs)}) {scad_child}"
    flat = scale if isinstance(scale, list) else [scale, scale]
    # A top scaled to 0 in one direction is a zero-thickness edge: manifold3d collapses
    # the degenerate slivers at its ends (and splits it where a hole's edge meets the
    # outline's), OpenSCAD keeps them, so only the volume and our vertices must agree.
    check = "measure+subset" if (flat[0] == 0) != (flat[1] == 0) else "exact"
    return Case(f"extrude-{profile}-h{height}-tw{twist}-sl{slices}-sc{flat[0]}x{flat[1]}-c{int(center)}"
                f"-fn{fn}-fa{fa}-fs{fs}", scad,
                lambda: sg.linear_extrude(height, build_child(), twist=twist, slices=slices, scale=scale,
                                          center=center, fn=fn, fa=fa, fs=fs), check)


EXTRUDES = [
    _extrude_case(p, 10, tw, sl, sc, c)
    for p, tw, sl, sc, c in itertools.product(
        PROFILES, [0, 90, -135, 360], [None, 5], [1, 0.5, 1.8, [0.5, 2], [2, 1]], [False, True])
    if not (p in ("notch", "ring") and c)  # centring is profile-independent; keep the count down
] + [
    _extrude_case(p, h, tw, None, sc, False, fn, fa, fs)
    for p, (h, tw, sc), (fn, fa, fs) in itertools.product(
        ["rect", "disc"], [(10, 90, 1), (3, 720, 1), (10, 60, 0.3), (10, 200, 2.5), (10, 0, [0.2, 3]),
                           (10, 45, [3, 0.5]), (10, 0, 0), (10, 180, 0), (10, 0, [0, 1]), (10, 30, [0, 0.5]),
                           (10, -60, [1.5, 0])],
        [(0, 12, 2), (10, 12, 2), (0, 5, 0.5), (0, 30, 0.25)])
]

# -- rotate_extrude ------------------------------------------------------------------------------

REVOLVE_PROFILES = {
    "torus": ("translate([5,0]) circle(1, $fn=8);", lambda: sg.translate([5, 0], sg.circle(1, fn=8))),
    "on-axis": ("square([2,3]);", lambda: sg.square([2, 3])),
    "quad": ("polygon([[1,0],[3,0],[2,2],[1,1.5]]);", lambda: sg.polygon([[1, 0], [3, 0], [2, 2], [1, 1.5]])),
    "left": ("translate([-4,0]) square([2,3]);", lambda: sg.translate([-4, 0], sg.square([2, 3]))),
    "washer": ("translate([6,0]) difference() { circle(2, $fn=10); circle(1, $fn=6); }",
               lambda: sg.translate([6, 0], sg.difference(sg.circle(2, fn=10), sg.circle(1, fn=6)))),
}

REVOLVES = [
    Case(f"revolve-{p}-a{a}-fn{fn}-fa{fa}-fs{fs}",
         f"rotate_extrude(angle={_fmt(a)}, {_special(fn, fa, fs)}) {REVOLVE_PROFILES[p][0]}",
         lambda p=p, a=a, fn=fn, fa=fa, fs=fs:
         sg.rotate_extrude(REVOLVE_PROFILES[p][1](), angle=a, fn=fn, fa=fa, fs=fs))
    for p, a, (fn, fa, fs) in itertools.product(
        REVOLVE_PROFILES, [360, 180, 90, -90, 45.5, -270, 400, -400, -360, 359.9, 10, 1, 0],
        [(0, 12, 2), (7, 12, 2), (0, 5, 0.5)])
]

# -- offset ------------------------------------------------------------------------------------

OFFSET_SHAPES = {
    "square": ("square(10);", lambda: sg.square(10)),
    "notch": ("polygon([[0,0],[10,0],[10,10],[5,3],[0,10]]);",
              lambda: sg.polygon([[0, 0], [10, 0], [10, 10], [5, 3], [0, 10]])),
    "hexagon": ("circle(3, $fn=6);", lambda: sg.circle(3, fn=6)),
    "frame": ("difference() { square(10, center=true); rotate(30) square(4, center=true); }",
              lambda: sg.difference(sg.square(10, center=True), sg.rotate(30, sg.square(4, center=True)))),
    "sliver": ("polygon([[0,0],[10,0],[0,1]]);", lambda: sg.polygon([[0, 0], [10, 0], [0, 1]])),
}

OFFSETS = [
    Case(f"offset-{s}-r{r}-fn{fn}-fa{fa}-fs{fs}",
         f"offset(r={_fmt(r)}, {_special(fn, fa, fs)}) {OFFSET_SHAPES[s][0]}",
         lambda s=s, r=r, fn=fn, fa=fa, fs=fs: sg.offset(OFFSET_SHAPES[s][1](), r=r, fn=fn, fa=fa, fs=fs))
    for s, r, (fn, fa, fs) in itertools.product(
        OFFSET_SHAPES, [1, 2.5, -1, -0.4],
        [(0, 12, 2), (3, 12, 2), (4, 12, 2), (5, 12, 2), (16, 12, 2), (30, 12, 2), (32, 12, 2), (0, 5, 0.3)])
] + [
    Case(f"offset-{s}-delta{d}-chamfer{int(ch)}",
         f"offset(delta={_fmt(d)}, chamfer={_fmt(ch)}) {OFFSET_SHAPES[s][0]}",
         lambda s=s, d=d, ch=ch: sg.offset(OFFSET_SHAPES[s][1](), delta=d, chamfer=ch))
    for s, d, ch in itertools.product(OFFSET_SHAPES, [1, -1, 0.3, 2.5], [False, True])
] + [
    # Corners turning less than 1 degree: Clipper 1 still chamfers them (Clipper 2 would mitre).
    Case("offset-fine-circle-chamfer", "offset(delta=0.5, chamfer=true) circle(5, $fn=400);",
         lambda: sg.offset(sg.circle(5, fn=400), delta=0.5, chamfer=True)),
    Case("offset-fine-circle-round", "offset(r=0.5, $fn=50) circle(5, $fn=200);",
         lambda: sg.offset(sg.circle(5, fn=200), r=0.5, fn=50)),
]

# -- resize, hull, minkowski, projection ------------------------------------------------------------

OPERATIONS = [
    Case("resize-auto-sphere", "resize([20,0,0], auto=true) sphere(5, $fn=16);",
         lambda: sg.resize([20, 0, 0], sg.sphere(5, fn=16), auto=True)),
    Case("resize-axes", "resize([20,0,5]) sphere(5, $fn=16);", lambda: sg.resize([20, 0, 5], sg.sphere(5, fn=16))),
    Case("resize-auto-mixed", "resize([20,0,0], auto=[true,false,true]) cube([2,3,4]);",
         lambda: sg.resize([20, 0, 0], sg.cube([2, 3, 4]), auto=[True, False, True])),
    Case("resize-two-given", "resize([0,9,6], auto=true) cube([2,3,4]);",
         lambda: sg.resize([0, 9, 6], sg.cube([2, 3, 4]), auto=True)),
    Case("resize-none", "resize([0,0,0]) cube([2,3,4]);", lambda: sg.resize([0, 0, 0], sg.cube([2, 3, 4]))),
    Case("resize-2d-auto", "resize([20,0], auto=true) circle(5, $fn=16);",
         lambda: sg.resize([20, 0], sg.circle(5, fn=16), auto=True)),
    Case("resize-2d", "resize([3,7]) square([2,5]);", lambda: sg.resize([3, 7], sg.square([2, 5]))),
    Case("hull-3d", "hull() { sphere(3, $fn=12); translate([10,0,0]) cube(2); translate([0,8,0]) cylinder(h=3, r=2); }",
         lambda: sg.hull(sg.sphere(3, fn=12), sg.translate([10, 0, 0], sg.cube(2)),
                         sg.translate([0, 8, 0], sg.cylinder(h=3, r=2)))),
    Case("hull-cubes", "hull() { cube(3); translate([5,5,5]) cube(3); }",
         lambda: sg.hull(sg.cube(3), sg.translate([5, 5, 5], sg.cube(3)))),
    Case("hull-2d", "hull() { circle(3); translate([10,0]) square(2); translate([4,7]) circle(1, $fn=5); }",
         lambda: sg.hull(sg.circle(3), sg.translate([10, 0], sg.square(2)), sg.translate([4, 7], sg.circle(1, fn=5)))),
    Case("minkowski-cube-sphere", "minkowski() { cube(10); sphere(2); }",
         lambda: sg.minkowski(sg.cube(10), sg.sphere(2))),
    Case("minkowski-box-cylinder", "minkowski() { cube([10,5,2]); cylinder(r=1, h=1, $fn=12); }",
         lambda: sg.minkowski(sg.cube([10, 5, 2]), sg.cylinder(r=1, h=1, fn=12))),
    Case("minkowski-nonconvex",
         "minkowski() { difference() { cube(10, center=true); cube([20,4,4], center=true); } sphere(1, $fn=8); }",
         lambda: sg.minkowski(sg.difference(sg.cube(10, center=True), sg.cube([20, 4, 4], center=True)),
                              sg.sphere(1, fn=8))),
    Case("minkowski-2d-round", "minkowski() { square(10); circle(2); }",
         lambda: sg.minkowski(sg.square(10), sg.circle(2))),
    Case("minkowski-2d-nonconvex", "minkowski() { polygon([[0,0],[10,0],[10,10],[5,3],[0,10]]); circle(1, $fn=8); }",
         lambda: sg.minkowski(sg.polygon([[0, 0], [10, 0], [10, 10], [5, 3], [0, 10]]), sg.circle(1, fn=8))),
    Case("minkowski-2d-three", "minkowski() { square([4,1]); rotate(45) square(1, center=true); circle(0.5, $fn=6); }",
         lambda: sg.minkowski(sg.square([4, 1]), sg.rotate(45, sg.square(1, center=True)), sg.circle(0.5, fn=6))),
    Case("projection", "projection() rotate([30,20,0]) cube(5);",
         lambda: sg.projection(sg.rotate([30, 20, 0], sg.cube(5)))),
    Case("projection-sphere", "projection() sphere(5, $fn=20);", lambda: sg.projection(sg.sphere(5, fn=20))),
    # A cut crosses the cube's faces where each kernel happened to triangulate them,
    # leaving extra points in the middle of the section's edges: compare the corners.
    Case("projection-cut", "projection(cut=true) rotate([30,20,0]) cube(5, center=true);",
         lambda: sg.projection(sg.rotate([30, 20, 0], sg.cube(5, center=True)), cut=True), "measure+corners"),
    Case("projection-cut-cylinder", "projection(cut=true) translate([0,0,-1]) cylinder(h=3, r=4, $fn=9);",
         lambda: sg.projection(sg.translate([0, 0, -1], sg.cylinder(h=3, r=4, fn=9)), cut=True), "measure+corners"),
]


# OpenSCAD clamps a primitive's $fa/$fs up to 0.01 (with a warning), and a bare offset() is r = 1.
LIMITS = [
    Case("clamped-fs-sphere", "sphere(0.01, $fa=1, $fs=0.005);", lambda: sg.sphere(0.01, fa=1, fs=0.005)),
    Case("clamped-fs-circle", "circle(0.02, $fa=1, $fs=0.004);", lambda: sg.circle(0.02, fa=1, fs=0.004)),
    Case("bare-offset", "offset() square(3);", lambda: sg.offset(sg.square(3))),
]

ALL = SPHERES + CIRCLES + CYLINDERS + EXTRUDES + REVOLVES + OFFSETS + OPERATIONS + LIMITS


@pytest.fixture(scope="module", autouse=True)
def _prefetch(openscad) -> None:
    """Run OpenSCAD on every case up front, in parallel; the tests then read the cache."""
    cases = ALL
    three = [c.scad for c in cases if c.dim == 3]
    two = [c.scad for c in cases if c.dim == 2]
    openscad.run_many(three, "off")
    openscad.run_many(two, "svg")


# -- comparisons --------------------------------------------------------------------------------


def _corners(outlines: list[np.ndarray], tol: float) -> np.ndarray:
    """Vertices that are not (within tol) on the straight line through their neighbours."""
    keep = []
    for p in outlines:
        a, b, c = np.roll(p, 1, axis=0), p, np.roll(p, -1, axis=0)
        ac = c - a
        ab = b - a
        cross = ac[:, 0] * ab[:, 1] - ac[:, 1] * ab[:, 0]
        off_line = np.abs(cross) / np.maximum(np.linalg.norm(ac, axis=1), 1e-300)
        keep.append(p[off_line > tol])
    return np.concatenate(keep) if keep else np.zeros((0, 2))


def _compare(case: Case, their_vertices: np.ndarray, ours: np.ndarray, their_measure: float,
             our_measure: float, grid: float, their_outlines=None, our_outlines=None) -> None:
    size = max(float(np.abs(their_vertices).max(initial=0.0)), 1.0)
    tol = REL * size + grid
    # rel 1e-5; the absolute floor only matters for an empty or vanishingly thin result.
    assert our_measure == pytest.approx(their_measure, rel=REL, abs=tol * size), "volume/area differs"
    if case.check == "exact":
        assert len(ours) == len(their_vertices), "vertex count differs"
        assert point_set_distance(ours, their_vertices) <= tol, "vertex sets differ"
    elif case.check == "measure+subset":
        assert nearest_distances(ours, their_vertices).max(initial=0.0) <= tol, "a vertex of ours is not OpenSCAD's"
    else:
        assert point_set_distance(_corners(our_outlines, tol), _corners(their_outlines, tol)) <= tol, \
            "section corners differ"


@pytest.mark.parametrize("case", ALL, ids=[c.id for c in ALL])
def test_same_geometry_as_openscad(openscad, case: Case) -> None:
    node = case.build()
    if node.dim == 3:
        theirs = openscad.off(case.scad)
        solid = node.solid()
        ours = solid.to_mesh().vertices if not solid.is_empty() else np.zeros((0, 3))
        _compare(case, theirs.distinct_vertices, ours, theirs.volume(), solid.volume(), 0.0)
    else:
        theirs = openscad.svg(case.scad)
        shape = node.shape()
        polys = shape.polygons()
        ours = np.concatenate(polys) if polys else np.zeros((0, 2))
        _compare(case, theirs.vertices, ours, theirs.area(), shape.area(), GRID, theirs.outlines, polys)


# -- rotations, through the dump ---------------------------------------------------------------

ANGLES = [0, 30, 45, 60, 90, -90, 120, 135, 150, 180, 225, 270, 300, 360, 390, -450, 12.5, -33.3, 1e-3, 1e6 + 0.5]
EULER = [[a, b, c] for a, b, c in zip(ANGLES, ANGLES[3:] + ANGLES[:3], ANGLES[7:] + ANGLES[:7])] + \
    [[a, 0, 0] for a in ANGLES] + [[0, a, 0] for a in ANGLES] + [[0, 0, a] for a in ANGLES]
AXES = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, 1, 1], [0.3, -2, 5], [-1, 0, 0], [0, 0, 0]]
ROTATIONS = [(f"rotate({_fmt(e)}) cube(1);", lambda e=e: sg.rotate(e, sg.cube(1))) for e in EULER] + [
    (f"rotate({_fmt(a)}, {_fmt(v)}) cube(1);", lambda a=a, v=v: sg.rotate(a, sg.cube(1), v=v))
    for a, v in itertools.product([30, 45, -120, 90, 12.5, 400], AXES)
] + [(f"rotate({_fmt(a)}) square(1);", lambda a=a: sg.rotate(a, sg.square(1))) for a in ANGLES]


def test_rotation_matrices_dump_as_openscads(openscad) -> None:
    """All rotations in one OpenSCAD run: the multmatrix lines must be identical."""
    source = "\n".join(scad for scad, _ in ROTATIONS)
    expected = openscad.csg(source).rstrip("\n").splitlines()
    got = dump([build() for _, build in ROTATIONS]).rstrip("\n").splitlines()
    assert got == expected


# -- degree trigonometry, to the last bit ----------------------------------------------------------

TRIG_ANGLES = [0, 1, 12, 15, 29.999, 30, 45, 60, 72, 89.5, 90, 120, 135, 150, 180, 210, 225, 240, 270, 300,
               315, 330, 359.9, 360, 390, 720, -30, -45, -60, -90, -120, -180, -270, -360, -400.5, 1e10 + 0.5,
               -7e15 - 0.5, 1e-300, 123.456]


def test_degree_trig_is_openscads_to_the_bit(openscad) -> None:
    """OpenSCAD compares its sin/cos with ours written out to 17 digits (exact for a double)."""
    lines = [f"echo(sin({x!r}) == {sin_degrees(x)!r}, cos({x!r}) == {cos_degrees(x)!r});" for x in TRIG_ANGLES]
    echoed = openscad.echo("\n".join(lines))
    assert len(echoed) == len(TRIG_ANGLES)
    wrong = [(x, e) for x, e in zip(TRIG_ANGLES, echoed) if e != "true, true"]
    assert not wrong


def test_circle_points_are_openscads_to_the_bit(openscad) -> None:
    """circle()'s points are r*cos(360*i/n), r*sin(360*i/n) in exact-degree trig."""
    checks = []
    for n in (5, 7, 12, 30, 64):
        for i in range(n):
            phi = 360.0 * i / n
            checks.append(f"echo(cos({phi!r}) == {cos_degrees(phi)!r} && sin({phi!r}) == {sin_degrees(phi)!r});")
    echoed = openscad.echo("\n".join(checks))
    assert echoed == ["true"] * len(checks)
