"""The straight skeleton: faces partition the polygon, lie on their edge's roof plane, and form a tree."""

from __future__ import annotations

import math

import networkx as nx
import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon, box

from solidgen.errors import InvalidArgument
from solidgen.procedural.grammar.skeleton import polygon_skeleton, straight_skeleton

L_SHAPE = Polygon([(0, 0), (10, 0), (10, 4), (4, 4), (4, 10), (0, 10)])
T_SHAPE = Polygon([(4, 0), (8, 0), (8, 6), (12, 6), (12, 10), (0, 10), (0, 6), (4, 6)])
U_SHAPE = Polygon([(0, 0), (12, 0), (12, 9), (8, 9), (8, 4), (4, 4), (4, 9), (0, 9)])
COURTYARD = box(0, 0, 20, 16).difference(box(6, 5, 14, 11))


def check_skeleton(poly: Polygon, *, generic: bool = False):
    """Assert every property a straight skeleton has; returns it."""
    sk = polygon_skeleton(poly)
    n = sk.n_input
    assert len(sk.faces) == n
    face_polys = [Polygon(sk.nodes[f]) for f in sk.faces]
    scale = math.sqrt(poly.area)
    # The faces partition the polygon: areas add up, nothing overlaps, nothing is left out.
    assert all(p.is_valid and p.exterior.is_ccw for p in face_polys)
    total = sum(p.area for p in face_polys)
    assert total == pytest.approx(poly.area, rel=1e-9)
    union = shapely.union_all(face_polys)
    assert union.area == pytest.approx(poly.area, rel=1e-7)
    assert poly.symmetric_difference(union).area < 1e-7 * poly.area
    # Each face touches exactly its own edge: of the input vertices it has only the edge's two ends.
    base = 0
    for size in sk.ring_sizes:
        for i in range(size):
            face = sk.faces[base + i]
            assert face[0] == base + i and face[1] == base + (i + 1) % size
            assert set(face[face < n].tolist()) == {base + i, base + (i + 1) % size}
        base += size
    # Heights are planar: every face vertex's time is its distance to its edge's line.
    normal = np.column_stack([-sk.edge_dir[:, 1], sk.edge_dir[:, 0]])
    for i, face in enumerate(sk.faces):
        dist = (sk.nodes[face] - sk.edge_start[i]) @ normal[i]
        assert np.allclose(dist, sk.times[face], atol=1e-7 * scale)
    # The skeleton graph: a tree without holes, one independent cycle per hole.
    g = nx.Graph()
    g.add_nodes_from(range(len(sk.nodes)))
    g.add_edges_from(sk.arcs.tolist())
    assert nx.is_connected(g)
    holes = len(sk.ring_sizes) - 1
    assert len(sk.arcs) == len(sk.nodes) - 1 + holes
    # Input vertices are leaves; inner nodes branch (degree >= 3), and the degrees add up:
    # sum(degree - 2) over inner nodes = n - 2 + 2 holes, so a generic polygon (all degree 3)
    # has n - 2 + 2 holes inner nodes.
    degree = np.bincount(sk.arcs.ravel(), minlength=len(sk.nodes))
    assert np.all(degree[:n] == 1) and np.all(degree[n:] >= 3)
    assert int(np.sum(degree[n:] - 2)) == n - 2 + 2 * holes
    if generic or np.all(degree[n:] == 3):
        assert len(sk.nodes) - n == n - 2 + 2 * holes
    assert np.all(sk.times[n:] > 0)
    return sk


def test_l_shape_matches_the_hand_known_hip_roof():
    sk = check_skeleton(L_SHAPE)
    inner = {tuple(p) for p in np.round(sk.nodes[6:], 9)}
    assert inner == {(2.0, 2.0), (8.0, 2.0), (2.0, 8.0)}
    assert np.allclose(sk.times[6:], 2.0)
    areas = [Polygon(sk.nodes[f]).area for f in sk.faces]
    assert areas == pytest.approx([16, 4, 12, 12, 4, 16])
    arcs = {tuple(sorted((tuple(sk.nodes[a]), tuple(sk.nodes[b])))) for a, b in sk.arcs}
    ridges = {((2.0, 2.0), (8.0, 2.0)), ((2.0, 2.0), (2.0, 8.0))}
    assert ridges <= arcs
    # The reflex corner's valley runs to where both ridges meet.
    assert ((2.0, 2.0), (4.0, 4.0)) in arcs


def test_rectangle_square_and_textbook_shapes():
    sk = check_skeleton(box(0, 0, 10, 6))
    assert sorted(map(tuple, np.round(sk.nodes[4:], 9))) == [(3.0, 3.0), (7.0, 3.0)]
    sk = check_skeleton(box(0, 0, 4, 4))
    assert len(sk.nodes) == 5 and sk.times[4] == pytest.approx(2.0)
    for poly in (T_SHAPE, U_SHAPE):
        sk = check_skeleton(poly)
        assert sk.times.max() == pytest.approx(2.0)


def test_courtyard_ring_has_a_cycle_around_the_hole():
    sk = check_skeleton(COURTYARD)
    assert sk.times.max() == pytest.approx(3.0)
    assert len(sk.ring_sizes) == 2


def test_collinear_input_points_split_their_edge_faces():
    sk = check_skeleton(Polygon([(0, 0), (5, 0), (10, 0), (10, 6), (0, 6)]))
    # The middle vertex of the bottom moves straight up to the ridge.
    arcs = {tuple(sorted((tuple(sk.nodes[a]), tuple(sk.nodes[b])))) for a, b in sk.arcs}
    assert ((5.0, 0.0), (5.0, 3.0)) in arcs


def test_bad_input():
    with pytest.raises(InvalidArgument, match="fewer than 3"):
        straight_skeleton([np.array([[0, 0], [1, 0], [1, 0]])])
    with pytest.raises(InvalidArgument, match="extent"):
        straight_skeleton([np.zeros((3, 2))])
    with pytest.raises(InvalidArgument, match="simple polygon"):
        straight_skeleton([np.array([[0, 0], [4, 4], [4, 0], [0, 4]], float)])  # a bow tie


def _star(radii, jitter) -> Polygon:
    k = len(radii)
    angles = (np.arange(k) + np.asarray(jitter) * 0.8) * 2 * np.pi / k
    return Polygon(np.column_stack([np.cos(angles), np.sin(angles)]) * np.asarray(radii)[:, None])


@settings(max_examples=60, deadline=None)
@given(st.integers(3, 14).flatmap(lambda k: st.tuples(st.lists(st.floats(2, 15), min_size=k, max_size=k),
                                                      st.lists(st.floats(-0.4, 0.4), min_size=k, max_size=k))))
def test_random_star_polygons_with_reflex_vertices(shape):
    poly = _star(*shape)
    if not poly.is_valid or poly.area < 1:
        return
    check_skeleton(poly)


def test_a_generic_polygon_has_n_minus_2_inner_nodes():
    rng = np.random.default_rng(7)
    for k in (5, 9, 17, 40):
        poly = _star(rng.uniform(4, 12, k), rng.uniform(-0.3, 0.3, k))
        sk = check_skeleton(poly, generic=True)
        assert len(sk.nodes) - k == k - 2


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6), st.integers(1, 4), st.integers(1, 4)),
                min_size=1, max_size=5))
def test_random_orthogonal_polygons_with_simultaneous_events(rects):
    """Unions of grid rectangles: L, T, U, stairs, courtyards; events coincide all the time."""
    union = shapely.union_all([box(x, y, x + w, y + h) for x, y, w, h in rects])
    union = shapely.simplify(union, 0)
    if union.geom_type != "Polygon" or not union.is_valid:
        return
    if any(union.exterior.distance(hole) == 0 for hole in union.interiors):
        with pytest.raises(InvalidArgument, match="rings that do not touch"):
            polygon_skeleton(union)
        return
    check_skeleton(union)


@settings(max_examples=30, deadline=None)
@given(st.integers(3, 12), st.floats(0, 2 * math.pi), st.floats(0.3, 3.0))
def test_regular_polygons_meet_in_one_point(k, phase, stretch):
    angles = phase + np.arange(k) * 2 * np.pi / k
    poly = Polygon(np.column_stack([np.cos(angles), np.sin(angles)]) * 5)
    sk = check_skeleton(poly)
    assert sk.times.max() == pytest.approx(5 * math.cos(math.pi / k), rel=1e-9)
    assert len(sk.nodes) - k == 1
    check_skeleton(shapely.affinity.scale(poly, stretch, 1.0))


@settings(max_examples=30, deadline=None)
@given(st.lists(st.tuples(st.floats(1, 15), st.floats(1, 15), st.floats(1, 4), st.floats(1, 4),
                          st.one_of(st.just(0.0), st.floats(0.01, 90))), min_size=1, max_size=3))
def test_random_courtyards_rotated_holes(holes):
    """A lot with up to three rotated rectangular holes: hole wavefronts join the boundary's.
    (Holes turned by less than 0.01 degree are the known failure below.)"""
    cut = shapely.union_all([shapely.affinity.rotate(box(x, y, x + w, y + h), a) for x, y, w, h, a in holes])
    poly = box(0, 0, 20, 20).difference(cut)
    if poly.geom_type != "Polygon" or not poly.is_valid or not poly.interiors:
        return
    if any(poly.exterior.distance(h) < 1e-6 for h in poly.interiors):
        return
    check_skeleton(poly)


@pytest.mark.xfail(strict=True, reason="known bug: a hole turned by a hair (edges 1e-6 off parallel to the "
                   "lot's) leaves an unresolved degenerate event; found by hypothesis, not fixed yet")
def test_a_hole_turned_by_a_hair():
    check_skeleton(box(0, 0, 20, 20).difference(shapely.affinity.rotate(box(1, 1, 2, 2), 6.103515625e-05)))


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5), st.integers(3, 11), st.integers(3, 11)),
                min_size=1, max_size=3),
       st.lists(st.tuples(st.integers(1, 11), st.integers(1, 11), st.integers(1, 3), st.integers(1, 3)),
                min_size=1, max_size=3))
def test_random_grid_courtyards(outer, holes):
    """Grid lots minus grid courtyards: hole and boundary fronts meet head on, all at once."""
    poly = shapely.simplify(shapely.union_all([box(x, y, x + w, y + h) for x, y, w, h in outer]).difference(
        shapely.union_all([box(x, y, x + w, y + h) for x, y, w, h in holes])), 0)
    if poly.geom_type != "Polygon" or poly.is_empty or not poly.is_valid:
        return
    rings = [poly.exterior, *poly.interiors]
    if any(rings[i].distance(rings[j]) == 0 for i in range(len(rings)) for j in range(i + 1, len(rings))):
        return
    check_skeleton(poly)


@pytest.mark.parametrize("poly", [
    # The hole's front meets the boundary's on all four sides at t = 1.5: a ring of zero width.
    Polygon([(8, 2), (0, 2), (0, 9), (8, 9)], [[(5, 5), (5, 6), (3, 6), (3, 5)]]),
    # Nearly parallel edges (holes turned by 1e-7 and 1/32 degree): ill-conditioned meeting points.
    box(0, 0, 20, 20).difference(shapely.affinity.rotate(box(1, 1, 2, 2), 1.192092896e-07)),
    box(0, 0, 20, 20).difference(shapely.affinity.rotate(box(1, 1, 2, 2), 0.03125)),
], ids=["head-on ring", "hole turned 1e-7 deg", "hole turned 1/32 deg"])
def test_degenerate_courtyards(poly):
    sk = check_skeleton(poly)
    assert len(sk.ring_sizes) == 2
