"""Sweeps: extrude, lathe and path extrusion are watertight solids with the volumes geometry says."""

import math

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from solidgen import api
from solidgen.errors import InvalidArgument
from solidgen.geom.shape import Shape
from solidgen.procedural.sweep import extrude, lathe, path_extrude


def polygon_area(n, r=1.0):
    return 0.5 * n * r * r * math.sin(2 * math.pi / n)


def check_solid(node):
    solid = node.solid()
    assert not solid.is_empty() and solid.volume() > 0
    assert solid.to_mesh().is_watertight()
    return solid


@pytest.mark.parametrize("path", [[[0, 0, 0], [0, 0, 7]], [[1, 2, 3], [4, -2, 9]],
                                  [[0, 0, 0], [0, 0, 2], [0, 0, 5], [0, 0, 7]]])
def test_circle_along_a_straight_segment_is_the_cylinder(path):
    solid = check_solid(path_extrude(api.circle(2, fn=40), path))
    length = np.linalg.norm(np.subtract(path[-1], path[0]))
    assert solid.volume() == pytest.approx(polygon_area(40, 2) * length, rel=1e-9)
    if path[0] == [0, 0, 0] and path[-1] == [0, 0, 7]:
        cylinder = api.cylinder(7, r=2, fn=40).solid()
        assert solid.volume() == pytest.approx(cylinder.volume(), rel=1e-9)
        assert (solid - cylinder).volume() == pytest.approx(0, abs=1e-6)


def test_lathe_of_a_rectangle_is_an_annular_cylinder():
    n, r1, r2, h = 36, 3.0, 5.0, 4.0
    solid = check_solid(lathe(api.square([r2 - r1, h]).translate([r1, 0]), segments=n))
    assert solid.volume() == pytest.approx((polygon_area(n, r2) - polygon_area(n, r1)) * h, rel=1e-12)
    assert solid.genus() == 1


def test_lathe_touching_the_axis_and_partial_angles():
    solid = check_solid(lathe(api.square([2, 3]), segments=24))
    assert solid.volume() == pytest.approx(polygon_area(24, 2) * 3, rel=1e-12)
    quarter = check_solid(lathe(api.square([2, 3]).translate([1, 0]), angle=90, segments=6))
    # A quarter turn in 6 steps: 6 of the 24 wedges of the full annulus.
    assert quarter.volume() == pytest.approx((polygon_area(24, 3) - polygon_area(24, 1)) * 3 / 4, rel=1e-12)
    lo, hi = quarter.bounds()
    assert lo[:2] == pytest.approx([0, 0], abs=1e-9) and hi[:2] == pytest.approx([3, 3])


def test_lathe_uses_openscads_fragment_rule_and_refuses_negative_x():
    a = lathe(api.square([1, 1]).translate([4, 0]), fn=30).solid()
    b = lathe(api.square([1, 1]).translate([4, 0]), segments=30).solid()
    assert a.volume() == pytest.approx(b.volume())
    with pytest.raises(InvalidArgument, match="x >= 0"):
        lathe(api.square([2, 2], center=True))
    with pytest.raises(InvalidArgument, match=r"\(0, 360\]"):
        lathe(api.square(1), angle=400)


def test_extrude_matches_linear_extrude_without_twist():
    profile = api.polygon([(0, 0), (4, 0), (4, 1), (1, 1), (1, 3), (0, 3)])
    ours = check_solid(extrude(profile, 5))
    theirs = api.linear_extrude(5, profile).solid()
    assert ours.volume() == pytest.approx(theirs.volume(), rel=1e-12)
    assert (ours - theirs).volume() == pytest.approx(0, abs=1e-6)
    # Along a slanted vector the section stays square to the line: area times length.
    slanted = check_solid(extrude(profile, [3, 0, 5]))
    assert slanted.volume() == pytest.approx(6 * math.sqrt(34), rel=1e-9)


def test_twist_and_scale_along_the_path():
    twisted = check_solid(extrude(api.circle(1, fn=32), 4, twist=180))
    # A twisted polygon's side quads bend inward a little: just under the prism.
    assert polygon_area(32) * 4 * 0.99 < twisted.volume() < polygon_area(32) * 4
    cone = check_solid(path_extrude(api.circle(2, fn=48), [[0, 0, 0], [0, 0, 3]], scale=0.0001 + 0.5))
    # A frustum from radius 2 to 1, height 3 (of the 48-gon).
    a1, a2 = polygon_area(48, 2), polygon_area(48, 1.0002)
    assert cone.volume() == pytest.approx(3 / 3 * (a1 + a2 + math.sqrt(a1 * a2)), rel=1e-3)
    lo, hi = path_extrude(api.square(2, center=True), [[0, 0, 0], [0, 0, 10]], twist=45,
                          scale=[2, 1]).solid().bounds()
    assert hi[0] > 1.9 and lo[2] == pytest.approx(0) and hi[2] == pytest.approx(10)


def test_frames_do_not_flip_on_a_helix_sweep():
    t = np.linspace(0, 6 * np.pi, 300)
    helix = np.column_stack([6 * np.cos(t), 6 * np.sin(t), 1.2 * t])
    profile = api.square([1.5, 0.5], center=True)
    solid = check_solid(path_extrude(profile, helix))
    # A ribbon that keeps its orientation has the volume area * length (within the helix's bend).
    length = np.linalg.norm(np.diff(helix, axis=0), axis=1).sum()
    assert solid.volume() == pytest.approx(0.75 * length, rel=2e-3)


def test_closed_path_makes_a_ring_without_caps():
    t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    loop = np.column_stack([10 * np.cos(t), 10 * np.sin(t), np.zeros_like(t)])
    ring = check_solid(path_extrude(api.circle(1, fn=24), loop, closed=True))
    assert ring.genus() == 1
    # Pappus: section area times the path length of the centroid (a 64-gon), with mitered corners.
    perimeter = 64 * 2 * 10 * math.sin(math.pi / 64)
    assert ring.volume() == pytest.approx(polygon_area(24) * perimeter, rel=1e-3)
    square_path = [[0, 0, 0], [10, 0, 0], [10, 10, 0], [0, 10, 0]]
    frame = check_solid(path_extrude(api.square(1, center=True), square_path, closed=True))
    assert frame.volume() == pytest.approx(40.0, rel=1e-9)  # mitred corners: exactly 4 x 10 x 1 x 1
    with pytest.raises(InvalidArgument, match="multiple of 360"):
        path_extrude(api.circle(1), loop, closed=True, twist=90)


def test_profile_with_a_hole_and_sharp_corners():
    washer = api.circle(2, fn=32) - api.circle(1, fn=32)
    solid = check_solid(path_extrude(washer, [[0, 0, 0], [10, 0, 0], [10, 10, 0]]))
    assert solid.genus() == 1
    assert solid.volume() == pytest.approx((polygon_area(32, 2) - polygon_area(32, 1)) * 20, rel=1e-7)


def test_self_intersecting_sweeps_still_make_valid_solids():
    t = np.linspace(0, 6 * np.pi, 300)
    tight = np.column_stack([5 * np.cos(t), 5 * np.sin(t), 0.8 * t])  # pitch 5 < tube diameter 6
    fused = check_solid(path_extrude(api.circle(3, fn=24), tight))
    raw = path_extrude(api.circle(3, fn=24), tight, resolve="none").solid()
    assert fused.volume() < raw.volume() * 0.97  # the overlap is counted once
    assert fused.genus() == 1                    # the whorls fuse round a hole along the axis
    # A bend tighter than the tube: consecutive cross-sections cross each other.
    x = np.linspace(-2, 2, 61)
    parabola = np.column_stack([x, x * x, 0 * x])  # radius of curvature 0.5 at the vertex
    folded = check_solid(path_extrude(api.circle(1, fn=16), parabola))
    assert folded.genus() == 0
    assert folded.volume() < path_extrude(api.circle(1, fn=16), parabola, resolve="none").solid().volume()
    assert check_solid(path_extrude(api.square([2, 1], center=True), parabola)).genus() == 0
    # Valid for booleans: cutting it keeps a closed solid.
    assert (folded - api.cube(2).solid()).to_mesh().is_watertight()


def test_sweeps_are_nodes_for_booleans():
    pipe = path_extrude(api.circle(2, fn=24), [[0, 0, 0], [0, 0, 10]]) - api.cube([10, 10, 5]).translate([-5, -5, 0])
    solid = check_solid(pipe)
    assert solid.volume() == pytest.approx(polygon_area(24, 2) * 10 * 0.5, rel=1e-9)


def test_bad_profiles_are_refused():
    with pytest.raises(InvalidArgument, match="2D"):
        path_extrude(api.cube(1), [[0, 0, 0], [0, 0, 1]])
    with pytest.raises(InvalidArgument, match="empty"):
        path_extrude(Shape(), [[0, 0, 0], [0, 0, 1]])
    with pytest.raises(InvalidArgument, match="scale must be positive"):
        path_extrude(api.circle(1), [[0, 0, 0], [0, 0, 1]], scale=-1)
    with pytest.raises(InvalidArgument, match="resolve"):
        path_extrude(api.circle(1), [[0, 0, 0], [0, 0, 1]], resolve="maybe")


def test_blended_cross_sections_along_a_path():
    from solidgen.procedural.loft import loft

    square, circle = api.square(2, center=True), api.circle(1, fn=32)
    same = check_solid(path_extrude([square, square], [[0, 0, 0], [0, 0, 5]]))
    assert same.volume() == pytest.approx(20.0)
    # Along a straight segment, blending two sections is the loft between them.
    path = np.column_stack([np.zeros(21), np.zeros(21), np.linspace(0, 4, 21)])
    blended = check_solid(path_extrude([square, circle], path))
    lofted = loft([square, circle], heights=[0, 4]).solid()
    assert blended.volume() == pytest.approx(lofted.volume(), rel=1e-9)
    t = np.linspace(0, np.pi, 40)
    arc = np.column_stack([20 * np.cos(t), 20 * np.sin(t), 5 * t])
    three = check_solid(path_extrude([square, circle, [[0, 0], [2, 0], [1, 1.5]]], arc, stations=[0, 0.3, 1]))
    assert three.genus() == 0
    with pytest.raises(InvalidArgument, match="stations must be 2 increasing"):
        path_extrude([square, circle], path, stations=[0.5, 0.2])
    with pytest.raises(InvalidArgument, match="open path"):
        path_extrude([square, circle], arc, closed=True)


@settings(max_examples=20, deadline=None)
@given(st.integers(3, 24), st.floats(0.2, 5), st.lists(st.floats(-10, 10), min_size=3, max_size=3),
       st.lists(st.floats(-10, 10), min_size=3, max_size=3))
def test_any_regular_polygon_along_any_segment_is_its_prism(n, r, a, b):
    length = float(np.linalg.norm(np.subtract(b, a)))
    assume(length > 0.1)
    solid = path_extrude(api.circle(r, fn=n), [a, b]).solid()
    # Shapes round coordinates to Clipper's grid: small sections differ in the 8th digit.
    assert solid.volume() == pytest.approx(polygon_area(n, r) * length, rel=1e-6)
    assert solid.to_mesh().is_watertight()


@settings(max_examples=20, deadline=None)
@given(st.floats(0, 5), st.floats(0.2, 3), st.floats(0.2, 5), st.integers(3, 64))
@example(1.5646964165663984e-12, 1.0, 2.0, 7)  # a hair off the axis: the kernel used to tear the inner wall
@example(1e-10, 1.0, 2.0, 16)
def test_any_lathed_rectangle_is_its_polygonal_annulus(r1, width, h, n):
    solid = lathe(api.square([width, h]).translate([r1, 0]), segments=n).solid()
    r2 = r1 + width
    assert solid.volume() == pytest.approx((polygon_area(n, r2) - polygon_area(n, r1)) * h, rel=1e-6)
    assert solid.to_mesh().is_watertight()
