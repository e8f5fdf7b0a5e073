"""Primitives: OpenSCAD's tessellation, volumes and validation of polyhedra."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solidgen.errors import GeometryError, InvalidArgument
from solidgen.geom import primitives as P
from solidgen.geom.tessellation import get_fragments_from_r


@pytest.mark.parametrize("r", [0.5, 1, 5, 10, 50])
@pytest.mark.parametrize("fn", [0, 3, 8, 30])
def test_sphere_vertex_count_and_volume(r, fn):
    n = get_fragments_from_r(r, fn)
    s = P.sphere(r, n)
    rings = (n + 1) // 2
    assert s.n_vertices == rings * n
    assert s.volume() < 4 / 3 * math.pi * r ** 3
    # A tessellated sphere is within a few percent of the true volume once it has enough fragments.
    if n >= 30:
        assert s.volume() == pytest.approx(4 / 3 * math.pi * r ** 3, rel=0.02)


def test_sphere_10_matches_openscad_first_ring():
    s = P.sphere(10, get_fragments_from_r(10))
    v = s.to_mesh().vertices
    assert len(v) == 450  # OpenSCAD 2021.01 exports 450 vertices for sphere(10)
    top = v[np.isclose(v[:, 2], v[:, 2].max())]
    assert top[:, 2][0] == pytest.approx(9.94522, abs=1e-5)
    assert np.hypot(top[:, 0], top[:, 1]).max() == pytest.approx(1.04528, abs=1e-5)


@pytest.mark.parametrize("r1,r2", [(2, 1), (0, 3), (3, 0), (2, 2)])
def test_cylinder_and_cones(r1, r2):
    n = get_fragments_from_r(max(r1, r2))
    s = P.cylinder(5, r1, r2, n, center=True)
    apexes = (r1 == 0) + (r2 == 0)
    assert s.n_vertices == 2 * n - apexes * (n - 1)
    lo, hi = s.bounds()
    assert lo[2] == pytest.approx(-2.5) and hi[2] == pytest.approx(2.5)
    # Frustum of regular n-gons: V = h/3 (A1 + A2 + sqrt(A1 A2)).
    a = 0.5 * n * math.sin(2 * math.pi / n)
    a1, a2 = a * r1 * r1, a * r2 * r2
    assert s.volume() == pytest.approx(5 / 3 * (a1 + a2 + math.sqrt(a1 * a2)))


def test_degenerate_primitives_are_empty():
    assert P.cube([0, 1, 1]).is_empty()
    assert P.sphere(0, 5).is_empty()
    assert P.cylinder(0, 1, 1, 5).is_empty()
    assert P.circle(-1, 5).is_empty()


def test_polyhedron_quads_and_inverted_faces():
    pts = [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]
    faces = [[0, 1, 2, 3], [4, 5, 1, 0], [7, 6, 5, 4], [5, 6, 2, 1], [6, 7, 3, 2], [7, 4, 0, 3]]
    assert P.polyhedron(pts, faces).volume() == pytest.approx(1)
    flipped = [f[::-1] for f in faces]
    assert P.polyhedron(pts, flipped).volume() == pytest.approx(1)


def test_polyhedron_non_convex_face():
    # An L-shaped prism whose top and bottom are single non-convex hexagons.
    ring = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]
    pts = [(x, y, 0) for x, y in ring] + [(x, y, 1) for x, y in ring]
    bottom = list(range(6))
    top = list(range(11, 5, -1))
    sides = [[i, i + 6, (i + 1) % 6 + 6, (i + 1) % 6] for i in range(6)]
    assert P.polyhedron(pts, [bottom, top] + sides).volume() == pytest.approx(3)


def test_polyhedron_errors_say_what_is_wrong():
    pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    with pytest.raises(GeometryError, match="3 open"):
        P.polyhedron(pts, [[0, 1, 2], [0, 3, 1], [0, 2, 3]])
    with pytest.raises(InvalidArgument, match="face 0 refers to point 9"):
        P.polyhedron(pts, [[0, 1, 9]])
    with pytest.raises(InvalidArgument, match="at least 3"):
        P.polyhedron(pts, [[0, 1]])


def test_polyhedron_repair_closes_a_hole():
    pts = [[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]
    repaired = P.polyhedron(pts, [[0, 1, 2], [0, 3, 1], [0, 2, 3]], repair=True)
    assert repaired.volume() == pytest.approx(1 / 6)


def test_polygon_with_hole_paths():
    s = P.polygon([[0, 0], [10, 0], [0, 10], [1, 1], [2, 1], [1, 2]], [[0, 1, 2], [3, 4, 5]])
    assert s.area() == pytest.approx(50 - 0.5)


def test_lecture_primitives():
    square = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    assert P.prism(square, 3).volume() == pytest.approx(12)
    assert P.pyramid(square, 3).volume() == pytest.approx(4)
    assert P.wedge([1, 2, 3]).volume() == pytest.approx(3)
    t = P.torus(5, 1, 60, 30)
    assert t.genus() == 1
    assert t.volume() == pytest.approx(2 * math.pi ** 2 * 5, rel=0.01)
    with pytest.raises(InvalidArgument):
        P.torus(1, 2, 10, 10)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.1, 10), min_size=3, max_size=3), st.booleans())
def test_cube_volume_property(size, center):
    s = P.cube(size, center=center)
    assert s.volume() == pytest.approx(size[0] * size[1] * size[2], rel=1e-9)
    lo, hi = s.bounds()
    assert (hi - lo) == pytest.approx(size)
