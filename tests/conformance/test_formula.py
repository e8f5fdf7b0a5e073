"""OpenSCAD 2021.01's tessellation formulas, checked without OpenSCAD (always runs).

The expected figures are OpenSCAD's own: each was read off the real binary
(test_tessellation_vs_openscad.py and test_dump_vs_openscad.py check them
all again against it when it is installed).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import solidgen as sg
from solidgen.csg.dump import number, stream_number
from solidgen.geom.extrude import revolve_angle, revolve_steps
from solidgen.geom.tessellation import (
    GRID_FINE, cos_degrees, get_conical_helix_slices, get_diagonal_slices, get_fragments_from_r,
    get_helix_slices, sin_degrees,
)


@pytest.mark.parametrize(("r", "fn", "fs", "fa", "expected"), [
    (10, 0, 2, 12, 30),        # 360/12 = 30 beats 2*pi*10/2 = 31.4
    (1, 0, 2, 12, 5),          # never fewer than 5 from $fa/$fs
    (3, 0, 2, 12, 10),         # ceil(3*pi) = 10
    (100, 0, 2, 5, 72),
    (1, 0, 0.5, 12, 13),       # ceil(4*pi)
    (25, 0, 0.5, 5, 72),
    (0.5, 0, 0.5, 5, 7),
    (5, 64, 2, 12, 64),        # $fn wins outright
    (5, 3.7, 2, 12, 3),        # ... truncated
    (5, 2, 2, 12, 3),          # ... but never below 3
    (5, 0.5, 2, 12, 3),        # any $fn > 0 counts, even one below 3
    (5, -4, 2, 12, 16),        # a negative $fn is ignored
    (GRID_FINE / 2, 0, 2, 12, 3),  # a point-sized circle
    (0, 64, 2, 12, 3),
    (5, math.inf, 2, 12, 3),
    (5, math.nan, 2, 12, 3),
])
def test_fragments(r, fn, fs, fa, expected) -> None:
    assert get_fragments_from_r(r, fn, fs, fa) == expected


@pytest.mark.parametrize(("angle", "sin", "cos"), [
    (0, 0.0, 1.0), (30, 0.5, math.sqrt(3) / 2), (45, math.sqrt(0.5), math.sqrt(0.5)),
    (60, math.sqrt(3) / 2, 0.5), (90, 1.0, 0.0), (120, math.sqrt(3) / 2, -0.5), (135, math.sqrt(0.5), -math.sqrt(0.5)),
    (150, 0.5, -math.sqrt(3) / 2), (180, 0.0, -1.0), (210, -0.5, -math.sqrt(3) / 2), (270, -1.0, 0.0),
    (300, -math.sqrt(3) / 2, 0.5), (330, -0.5, math.sqrt(3) / 2), (360, 0.0, 1.0),
    (-30, -0.5, math.sqrt(3) / 2), (-45, -math.sqrt(0.5), math.sqrt(0.5)), (-60, -math.sqrt(3) / 2, 0.5),
    (-90, -1.0, 0.0), (-180, 0.0, -1.0), (-270, 1.0, 0.0), (-300, math.sqrt(3) / 2, 0.5),
    (390, 0.5, math.sqrt(3) / 2), (420, math.sqrt(3) / 2, 0.5), (450, 1.0, 0.0), (720, 0.0, 1.0),
    (-390, -0.5, math.sqrt(3) / 2), (3600 + 45, math.sqrt(0.5), math.sqrt(0.5)),
])
def test_degree_trig_is_exact(angle, sin, cos) -> None:
    """Multiples of 30 and 45 degrees come out exactly (==, not approx), whatever the turn."""
    assert sin_degrees(angle) == sin
    assert cos_degrees(angle) == cos


def test_degree_trig_elsewhere() -> None:
    # One multiplication by pi/180 (OpenSCAD's deg2rad); x * pi / 180 is an ulp off at 12.
    assert sin_degrees(12) == math.sin(12 * (math.pi / 180))
    assert sin_degrees(12) != math.sin(12 * math.pi / 180)
    # Past 90 degrees the angle folds back, so sin(100) is computed as cos(10).
    assert sin_degrees(100) == math.cos(10 * (math.pi / 180))
    assert cos_degrees(-12) == cos_degrees(12)
    assert sin_degrees(-12) == -sin_degrees(12)
    assert math.isnan(sin_degrees(math.inf)) and math.isnan(cos_degrees(math.nan))
    # Angles too large to hold a fraction of a degree are meaningless: NaN, as OpenSCAD says.
    assert math.isnan(sin_degrees(2.0 ** 52 * 360))
    assert sin_degrees(1e-300) == 1e-300 * (math.pi / 180)


@pytest.mark.parametrize(("r", "fn", "fa", "fs"), [
    (0.5, 0, 12, 2), (1, 0, 12, 2), (3, 0, 12, 2), (10, 0, 12, 2), (25, 0, 5, 0.5), (100, 0, 5, 2),
    (10, 3, 12, 2), (10, 5, 12, 2), (10, 8, 12, 2), (10, 31, 12, 2), (10, 64, 12, 2),
])
def test_vertex_counts_follow_the_formula(r, fn, fa, fs) -> None:
    n = get_fragments_from_r(r, fn, fs, fa)
    # A sphere is (n+1)//2 rings of n points and no poles.
    assert sg.sphere(r, fn=fn, fa=fa, fs=fs).solid().n_vertices == n * ((n + 1) // 2)
    assert sg.circle(r, fn=fn, fa=fa, fs=fs).shape().n_vertices == n
    assert sg.cylinder(h=2, r=r, fn=fn, fa=fa, fs=fs).solid().n_vertices == 2 * n
    # A cone's apex is one point; the fragments come from the larger radius.
    assert sg.cylinder(h=2, r1=r, r2=0, fn=fn, fa=fa, fs=fs).solid().n_vertices == n + 1
    assert sg.cylinder(h=2, r1=r / 2, r2=r, fn=fn, fa=fa, fs=fs).solid().n_vertices == 2 * n


def test_sphere_vertices_are_openscads() -> None:
    """Ring i sits at polar angle 180*(i+0.5)/rings; points start on +X."""
    top = sg.sphere(10, fn=6).solid().to_mesh().vertices
    z = sorted({round(float(v), 9) for v in top[:, 2]})
    assert z == pytest.approx([-10 * math.sqrt(3) / 2, 0.0, 10 * math.sqrt(3) / 2])


@pytest.mark.parametrize(("r_sqr", "h", "twist", "fn", "fs", "fa", "expected"), [
    (20, 10, 90, 0, 2, 12, 7),      # square([4,2]), twist 90: 32 vertices in OpenSCAD
    (20, 10, 360, 0, 2, 12, 15),    # 64 vertices
    (20, 10, -45, 0, 2, 12, 4),     # the sign of the twist does not matter
    (20, 10, 90, 10, 2, 12, 3),     # $fn: twist/360 of it
    (20, 10, 360, 1, 2, 12, 3),     # ... but at least 3 per turn
    (0, 10, 90, 0, 2, 12, 1),       # a shape at the origin needs no slices for twist
])
def test_helix_slices(r_sqr, h, twist, fn, fs, fa, expected) -> None:
    assert get_helix_slices(r_sqr, h, twist, fn, fs, fa) == expected


def test_conical_and_diagonal_slices() -> None:
    # square([4,2]), height 10: twist 90 with scale 0.5 has 28 vertices in OpenSCAD (6 slices).
    assert get_conical_helix_slices(20, 10, 90, 0.5) == 6
    assert get_conical_helix_slices(20, 10, 90, 1.8) == 6  # 31 OFF vertices (28 distinct)
    assert get_conical_helix_slices(20, 10, 90, 0.5, fn=10) == 3
    # scale [0.5, 2] without twist: 28 vertices (6 slices): sqrt(8 + 100) / 2 rounded up.
    assert get_diagonal_slices(8, 10) == 6
    assert get_diagonal_slices(8, 10, fn=4) == 4
    assert get_diagonal_slices(0, 10) == 1


@pytest.mark.parametrize(("node", "vertices"), [
    (lambda: sg.linear_extrude(10, sg.square([4, 2]), twist=90), 32),
    (lambda: sg.linear_extrude(10, sg.square([4, 2]), twist=90, slices=5), 24),
    (lambda: sg.linear_extrude(10, sg.square([4, 2]), scale=[0.5, 2]), 28),
    (lambda: sg.linear_extrude(10, sg.square([4, 2]), twist=90, scale=0.5), 28),
    (lambda: sg.linear_extrude(10, sg.square([4, 2]), twist=90, scale=[0.5, 2]), 32),
    (lambda: sg.linear_extrude(10, sg.square([4, 2]), scale=0), 5),
])
def test_extrude_vertex_counts(node, vertices) -> None:
    assert node().solid().n_vertices == vertices


def test_twisted_extrude_volume_is_openscads() -> None:
    """Twisted side quads are not flat: splitting each along its shorter diagonal gives OpenSCAD's volume."""
    assert sg.linear_extrude(10, sg.square([4, 2]), twist=90).solid().volume() == pytest.approx(86.7488, rel=2e-6)
    assert sg.linear_extrude(10, sg.square([4, 2]), twist=360).solid().volume() == pytest.approx(91.2524, rel=2e-6)


@pytest.mark.parametrize(("fragments", "angle", "steps"), [
    (30, 360, 30), (19, 359.9, 18), (7, 90, 1), (30, 90, 7), (30, -90, 7), (30, 45.5, 3), (30, 1, 1),
    (30, 400, 30), (30, -400, 30), (30, -360, 30),
])
def test_revolve_steps(fragments, angle, steps) -> None:
    """A partial turn takes its share of the circle's fragments, rounded down (at least 1)."""
    assert revolve_steps(fragments, angle) == steps


def test_revolve_angle() -> None:
    assert [revolve_angle(a) for a in (360, 400, -360, -400, -359, 0, 90)] == [360, 360, 360, 360, -359, 0, 90]
    assert sg.rotate_extrude(sg.translate([5, 0], sg.circle(1)), angle=0).solid().is_empty()


@pytest.mark.parametrize(("node", "vertices"), [
    (lambda: sg.offset(sg.square(10), r=1), 8),            # 5 fragments: a 90 degree corner is 1 step
    (lambda: sg.offset(sg.square(10), r=1, fn=30), 32),     # 7.5 steps, just under: 7
    (lambda: sg.offset(sg.square(10), r=1, fn=32), 36),
    (lambda: sg.offset(sg.square(10), r=1, fn=200), 204),
    (lambda: sg.offset(sg.square(10), r=1, fn=4), 8),       # Clipper caps the tolerance: 4.37 steps a turn
    (lambda: sg.offset(sg.square(10), delta=1, chamfer=True), 8),
    (lambda: sg.offset(sg.square(10), delta=1), 4),
    (lambda: sg.offset(sg.circle(5, fn=400), delta=0.5, chamfer=True), 760),  # CleanPolygon drops 40
])
def test_offset_vertex_counts(node, vertices) -> None:
    assert node().shape().n_vertices == vertices


@pytest.mark.parametrize(("value", "text"), [
    (1e-7, "1e-7"), (1e7, "1e+7"), (123456789, "1.23457e+8"), (0.1, "0.1"), (1 / 3, "0.333333"),
    (2e-5, "0.00002"), (1e-6, "1e-6"), (1.5e-6, "1.5e-6"), (123456, "123456"), (1234565, "1.23457e+6"),
    (1234585, "1.23459e+6"), (-0.0, "0"), (1e21, "1e+21"), (999999.5, "1e+6"), (-2.5, "-2.5"),
    (0.1 + 0.2, "0.3"), (-1e-300, "-1e-300"), (100, "100"), (0.1234565, "0.123456"), (5, "5"),
    (math.inf, "inf"), (-math.inf, "-inf"), (math.nan, "nan"),
])
def test_dump_value_numbers(value, text) -> None:
    """Points and matrices: 6 digits, exact ties away from zero, exponents from 1e-6 and 1e+6."""
    assert number(value) == text


@pytest.mark.parametrize(("value", "text"), [
    (1e-7, "1e-07"), (2e-5, "2e-05"), (1234565, "1.23456e+06"), (1234575, "1.23458e+06"), (-0.0, "-0"),
    (0.1234565, "0.123456"), (float(np.float32(0.1234565)), "0.123457"), (2.5, "2.5"), (12, "12"),
])
def test_dump_streamed_numbers(value, text) -> None:
    """Every other argument is streamed as C++ prints a double: %g, ties to even."""
    assert stream_number(value) == text
