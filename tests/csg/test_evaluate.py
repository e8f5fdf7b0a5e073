"""Evaluation: booleans against analytic volumes, transforms, the cache, OpenSCAD's soft rules."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import solidgen as sg
from solidgen.csg.evaluate import CACHE, GeometryCache, evaluate
from solidgen.errors import GeometryWarning


def box(lo, hi):
    return sg.cube([b - a for a, b in zip(lo, hi)]).translate(lo)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0, 4), min_size=3, max_size=3), st.lists(st.floats(0.5, 4), min_size=3, max_size=3))
def test_two_box_booleans_follow_inclusion_exclusion(offset, size):
    a = box([0, 0, 0], [4, 4, 4])
    b = box(offset, [o + s for o, s in zip(offset, size)])
    overlap = np.prod([max(0.0, min(4.0, o + s) - max(0.0, o)) for o, s in zip(offset, size)])
    vb = np.prod(size)
    assert (a & b).volume() == pytest.approx(overlap, abs=1e-9)
    assert (a | b).volume() == pytest.approx(64 + vb - overlap, abs=1e-9)
    assert (a - b).volume() == pytest.approx(64 - overlap, abs=1e-9)


def test_nary_booleans():
    cubes = [sg.cube(1).translate([i, 0, 0]) for i in range(10)]
    assert sg.union(*cubes).volume() == pytest.approx(10)
    assert sg.difference(sg.cube([10, 1, 1]), *cubes[::2]).volume() == pytest.approx(5)
    assert sg.intersection(sg.cube(2), sg.cube(2).translate([1, 1, 1]), sg.cube(2).translate([1.5, 0, 0])).volume() \
        == pytest.approx(0.5)


def test_rotations_follow_openscad():
    # rotate([0, 0, 90]) sends +X to +Y; rotate(a, v) is right-handed about v.
    lo, hi = sg.cube([2, 1, 1]).rotate([0, 0, 90]).bounds()
    assert lo == pytest.approx([-1, 0, 0]) and hi == pytest.approx([0, 2, 1])
    lo, hi = sg.cube([2, 1, 1]).rotate(90, v=[1, 0, 0]).bounds()
    assert lo == pytest.approx([0, -1, 0]) and hi == pytest.approx([2, 0, 1])
    lo, hi = sg.cube([2, 1, 1]).rotate(90).bounds()
    assert lo == pytest.approx([-1, 0, 0])


def test_mirror_scale_and_shear():
    assert sg.cube(1).mirror([1, 1, 0]).volume() == pytest.approx(1)
    assert sg.cube(1).mirror([1, 0, 0]).bounds()[0] == pytest.approx([-1, 0, 0])
    assert sg.cube(1).scale([2, 3, 4]).volume() == pytest.approx(24)
    sheared = sg.cube(1).multmatrix([[1, 0.5, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]])
    assert sheared.volume() == pytest.approx(1)
    assert sheared.bounds()[1] == pytest.approx([1.5, 1, 1])


def test_projective_matrix_is_normalised_as_openscad_does():
    m = sg.cube(1).multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0.1, 0, 0, 2]])
    assert m.volume() == pytest.approx(0.125)


def test_singular_matrix_removes_object_with_openscads_warning():
    with pytest.warns(GeometryWarning, match="Scaling a 3D object with 0 - removing object"):
        assert sg.cube(1).scale([1, 0, 1]).solid().is_empty()


def test_mixing_2d_and_3d_warns_and_keeps_the_first_kind():
    with pytest.warns(GeometryWarning) as caught:
        s = sg.union(sg.cube(1), sg.square(5)).solid()
    assert [str(w.message) for w in caught] == ["Mixing 2D and 3D objects is not supported",
                                                "Ignoring 2D child object for 3D operation"]
    assert s.volume() == pytest.approx(1)


def test_an_intersection_with_a_left_out_or_empty_operand_is_empty():
    with pytest.warns(GeometryWarning):
        assert sg.intersection(sg.sphere(1), sg.square(1)).solid().is_empty()
    assert sg.intersection(sg.sphere(1), sg.group()).solid().is_empty()
    assert sg.difference(sg.group(), sg.cube(1)).solid().is_empty()
    assert sg.difference(sg.cube(2), sg.group(), sg.cube(1)).solid().volume() == pytest.approx(7)


def test_resize_auto():
    lo, hi = sg.cube([1, 2, 3]).resize([10, 0, 0], auto=True).bounds()
    assert hi - lo == pytest.approx([10, 20, 30])
    lo, hi = sg.cube([1, 2, 3]).resize([10, 0, 0]).bounds()
    assert hi - lo == pytest.approx([10, 2, 3])
    lo, hi = sg.cube([1, 2, 3]).resize([0, 0, 6], auto=[True, False, False]).bounds()
    assert hi - lo == pytest.approx([2, 2, 6])


def test_hull_3d_and_2d():
    assert sg.hull(sg.cube(1), sg.cube(1).translate([3, 0, 0])).volume() == pytest.approx(4)
    assert sg.hull(sg.square(1), sg.square(1).translate([3, 3])).area() == pytest.approx(7)


def test_minkowski_of_non_convex_operands():
    ell = sg.polygon([(0, 0), (3, 0), (3, 1), (1, 1), (1, 3), (0, 3)])
    grown = sg.minkowski(ell, sg.square(1, center=True))
    # An L of arm width 1 grown by a unit square: the L of arm width 2, outer size 4.
    assert grown.area() == pytest.approx(4 * 4 - 2 * 2)
    prism = ell.linear_extrude(1)
    solid = sg.minkowski(prism, sg.cube(1, center=True))
    assert solid.volume() == pytest.approx((16 - 4) * 2)
    assert sg.minkowski(sg.cube(2), sg.cube(1)).volume() == pytest.approx(27)


def test_linear_extrude_twist_scale_and_center():
    s = sg.square(2, center=True).linear_extrude(10, twist=90, slices=200)
    assert s.volume() == pytest.approx(40, rel=0.01)
    lo, hi = sg.square(2).linear_extrude(4, center=True).bounds()
    assert lo[2] == pytest.approx(-2) and hi[2] == pytest.approx(2)
    frustum = sg.square(2, center=True).linear_extrude(3, scale=0.5)
    assert frustum.volume() == pytest.approx(3 / 3 * (4 + 1 + 2))
    cone = sg.square(2, center=True).linear_extrude(3, scale=0)
    assert cone.volume() == pytest.approx(4)
    top = sg.square([2, 1]).linear_extrude(1, twist=90, slices=1).solid().to_mesh().vertices
    corner = top[np.isclose(top[:, 2], 1)]
    # OpenSCAD twists clockwise seen from above: +X goes to -Y at 90 degrees.
    assert corner[:, 1].min() == pytest.approx(-2)


def test_rotate_extrude():
    ring = sg.square([1, 2]).translate([4, 0]).rotate_extrude(fn=200)
    assert ring.volume() == pytest.approx(math.pi * (25 - 16) * 2, rel=1e-3)
    quarter = sg.square([1, 2]).translate([4, 0]).rotate_extrude(angle=90, fn=200)
    assert quarter.volume() == pytest.approx(ring.volume() / 4, rel=1e-3)
    with pytest.raises(sg.InvalidArgument, match="same X coordinate sign"):
        sg.square(2, center=True).rotate_extrude().solid()


def test_offset_and_projection():
    assert sg.square(2).offset(delta=1).area() == pytest.approx(16)
    # OpenSCAD's chamfer squares each corner off at distance delta from it (Clipper's jtSquare).
    assert sg.square(2).offset(delta=1, chamfer=True).area() == pytest.approx(16 - 4 * (math.sqrt(2) - 1) ** 2)
    assert sg.square(2).offset(r=1, fn=400).area() == pytest.approx(4 + 8 + math.pi, rel=1e-3)
    assert sg.square(4).offset(r=-1).area() == pytest.approx(4)
    assert sg.cube(2).projection().area() == pytest.approx(4)
    assert sg.cube(2, center=True).projection(cut=True).area() == pytest.approx(4)
    assert sg.cube(2).translate([0, 0, 1]).projection(cut=True).shape().is_empty()


def test_2d_booleans_and_transforms():
    s = (sg.square(4) - sg.circle(1, fn=64).translate([2, 2])).rotate(30).scale([2, 1, 1])
    assert s.area() == pytest.approx(2 * (16 - 32 * math.sin(2 * math.pi / 64)), rel=1e-9)


def test_shared_subtrees_are_evaluated_once():
    cache = GeometryCache()
    part = sg.sphere(3, fn=24) - sg.cube(2)
    model = sg.union(part.translate([0, 0, 0]), part.translate([10, 0, 0]), part.translate([20, 0, 0]))
    evaluate(model, cache=cache)
    # Nodes: sphere, cube, difference, 3 translates, union -> 7 computed, the shared part once.
    assert cache.misses == 7
    evaluate(model, cache=cache)
    assert cache.hits == 1


def test_deep_trees_do_not_hit_the_recursion_limit():
    node = sg.cube(1)
    for _ in range(5000):
        node = node.translate([0.001, 0, 0])
    CACHE.clear()
    assert node.bounds()[0][0] == pytest.approx(5.0)


def test_2d_and_3d_accessors():
    with pytest.raises(sg.InvalidArgument, match="2D"):
        sg.square(1).solid()
    with pytest.raises(sg.InvalidArgument, match="3D"):
        sg.cube(1).shape()


def test_geometry_node_composes():
    solid = sg.sphere(2).solid()
    node = sg.geometry(solid) - sg.cube(5)
    assert node.volume() < solid.volume()
    assert sg.geometry(solid).key == sg.geometry(sg.sphere(2).solid()).key


def test_polyhedron_node():
    tet = sg.polyhedron([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]])
    assert tet.volume() == pytest.approx(1 / 6)
    broken = sg.polyhedron([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], [[0, 1, 2], [0, 3, 1], [0, 2, 3]])
    with pytest.raises(sg.GeometryError, match="pass repair=True"):
        broken.solid()


def test_deep_trees_dump_without_recursion():
    node = sg.cube(1)
    for _ in range(3000):
        node = node.translate([1, 0, 0])
    text = node.dump()
    assert text.count("multmatrix(") == 3000 and text.rstrip().endswith("}")
    assert "\t" * 3000 + "cube(size = [1, 1, 1], center = false);" in text


def test_linear_extrude_segments_split_edges_without_changing_the_shape():
    plain = sg.square(10).linear_extrude(5)
    split = sg.square(10).linear_extrude(5, segments=40)
    assert split.volume() == pytest.approx(plain.volume())
    assert split.solid().n_vertices == 2 * 40
    twisted = sg.square(10, center=True).linear_extrude(5, twist=60, slices=10, segments=40)
    assert twisted.solid().n_vertices == 11 * 40
    assert "segments = 40" in split.dump()


def test_text_node_dumps_as_openscad_and_extrudes():
    pytest.importorskip("freetype")
    pytest.importorskip("uharfbuzz")
    t = sg.text("Hi", size=5, font="Liberation Sans:style=Bold", halign="center", valign="top",
                spacing=1.2, direction="rtl", language="fr", script="latin", fn=8)
    # `openscad -o x.csg` of the same text() call, 2021.01.
    assert t.dump() == ('text(text = "Hi", size = 5, spacing = 1.2, font = "Liberation Sans:style=Bold", '
                        'direction = "rtl", language = "fr", script = "Lati", halign = "center", '
                        'valign = "top", $fn = 8, $fa = 12, $fs = 2);\n')
    assert "script = \"Latn\"" in sg.text("a").dump()
    solid = sg.text("o", size=10).linear_extrude(2).solid()
    assert solid.genus() == 1 and solid.volume() == pytest.approx(2 * sg.text("o", size=10).area())
    with pytest.raises(sg.InvalidArgument):
        sg.text("x", halign="middle")


def test_surface_node(tmp_path, monkeypatch):
    (tmp_path / "h.dat").write_text("# heights\n0 1\n1 2\n")
    monkeypatch.chdir(tmp_path)
    node = sg.surface("h.dat", center=True)
    text = node.dump()
    assert text.startswith('surface(file = "h.dat", center = true, invert = false, timestamp = ')
    assert int(text.split("timestamp = ")[1].split(")")[0]) > 0
    lo, hi = node.bounds()
    # One cell of side 1; the base is at min(heights) - 1 = -1.
    assert lo == pytest.approx([-0.5, -0.5, -1]) and hi == pytest.approx([0.5, 0.5, 2])
    assert node.solid().is_watertight()


def test_load_2d_drawing(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (sg.square(4) - sg.square(1).translate([1, 1])).save("part.dxf")
    node = sg.load("part.dxf")
    assert node.dim == 2 and node.area() == pytest.approx(15)
    assert node.dump().startswith('import(file = "part.dxf", layer = "", origin = [0, 0], scale = 1')
    assert node.linear_extrude(2).volume() == pytest.approx(30)
