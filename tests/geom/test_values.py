"""Solid, Shape and Mesh: measures, topology and conversions."""

import manifold3d as m3d
import numpy as np
import pytest

from solidgen.errors import GeometryError, InvalidArgument
from solidgen.geom import Mesh, Shape, Solid
from solidgen.geom import primitives as P


def test_cube_measures():
    s = P.cube([1, 2, 3])
    assert s.volume() == pytest.approx(6)
    assert s.area() == pytest.approx(2 * (2 + 6 + 3))
    lo, hi = s.bounds()
    assert lo.tolist() == [0, 0, 0] and hi.tolist() == [1, 2, 3]
    assert s.genus() == 0 and s.is_watertight()


def test_mesh_round_trip_keeps_topology():
    s = P.cube([2, 2, 2]) - P.cube([1, 1, 4]).translate([0.5, 0.5, -1])
    mesh = s.to_mesh()
    assert mesh.is_watertight()
    assert mesh.genus() == 1 == s.genus()
    assert mesh.volume() == pytest.approx(s.volume())
    back = Solid.from_mesh(mesh)
    assert back.volume() == pytest.approx(s.volume())


def test_open_mesh_is_not_a_solid():
    tet = P.polyhedron_mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2], [0, 3, 1], [0, 2, 3]])
    assert not tet.is_watertight()
    assert tet.edge_report()["boundary"] == 3
    with pytest.raises(GeometryError, match="NotManifold"):
        tet.to_solid()


def test_mesh_rejects_bad_index():
    with pytest.raises(InvalidArgument, match="face 0 refers to vertex"):
        Mesh(np.zeros((3, 3)), [[0, 1, 5]])


def test_merged_welds_duplicates():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 0]], float)
    m = Mesh(v, [[0, 1, 2], [3, 2, 1]]).merged()
    assert m.n_vertices == 3 and m.faces.max() == 2


def test_transformed_mirror_keeps_volume_positive():
    m = P.cube([1, 2, 3]).to_mesh().transformed(np.diag([-1, 1, 1, 1]))
    assert m.volume() == pytest.approx(6)


def test_colours_survive_booleans_and_innermost_wins():
    red = P.cube([1, 1, 1]).color((1, 0, 0, 1))
    plain = P.cube([1, 1, 1]).translate([0.5, 0, 0])
    both = (red | plain).color((0, 0, 1, 1))
    colours = {tuple(c) for c in both.to_mesh().face_colors.tolist()}
    assert colours == {(1, 0, 0, 1), (0, 0, 1, 1)}
    cut = red - P.cube([1, 1, 1]).translate([0.5, 0.5, 0.5])
    fc = cut.to_mesh().face_colors
    assert (fc == [1, 1, 1, 1]).all(axis=1).any()  # the cut faces come from the uncoloured cutter
    assert (fc == [1, 0, 0, 1]).all(axis=1).any()


def test_coloured_mesh_to_solid_keeps_colours():
    mesh = P.cube([1, 1, 1]).to_mesh()
    colours = np.tile([0, 1, 0, 1], (mesh.n_faces, 1)).astype(np.float32)
    colours[:2] = [1, 0, 0, 1]
    solid = Solid.from_mesh(Mesh(mesh.vertices, mesh.faces, colours))
    out = solid.to_mesh().face_colors
    assert (out == [1, 0, 0, 1]).all(axis=1).sum() == 2


def test_batch_boolean_matches_pairwise():
    parts = [P.cube([1, 1, 1]).translate([i * 0.5, 0, 0]) for i in range(5)]
    assert Solid.boolean(parts, "union").volume() == pytest.approx(3.0)
    assert Solid.boolean(parts, "intersection").volume() == pytest.approx(0.0)
    assert Solid.boolean(parts[:2], "difference").volume() == pytest.approx(0.5)


def test_shape_measures_and_holes():
    outer = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
    hole = np.array([[1, 1], [3, 1], [3, 3], [1, 3]], float)
    s = Shape.from_polygons([outer, hole])
    assert s.area() == pytest.approx(12)
    assert len(s.polygons()) == 2
    pts, tris = s.triangulate()
    t = pts[tris]
    e1, e2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum()
    assert area == pytest.approx(12)


def test_trimesh_round_trip():
    trimesh = pytest.importorskip("trimesh")
    s = Solid(m3d.Manifold.sphere(3, 32))
    tm = s.to_trimesh()
    assert isinstance(tm, trimesh.Trimesh) and tm.is_watertight
    assert Solid.from_trimesh(tm).volume() == pytest.approx(s.volume())


def test_to_mesh_default_colour_for_uncoloured_parts():
    s = P.cube([1, 1, 1]).color((1, 0, 0, 1)) | P.cube([1, 1, 1]).translate([2, 0, 0])
    fc = s.to_mesh(default_color=(0, 0, 1, 1)).face_colors
    assert (fc == [0, 0, 1, 1]).all(axis=1).sum() == 12
    assert (fc == [1, 0, 0, 1]).all(axis=1).sum() == 12
