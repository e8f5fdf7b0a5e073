"""Node identity: structural keys, immutability and composition."""

import dataclasses

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import solidgen as sg
from solidgen.csg import nodes as N


def test_equal_trees_have_equal_keys():
    a = sg.cube(2) - sg.sphere(1).translate([1, 1, 1])
    b = sg.difference(sg.cube([2, 2, 2]), sg.translate([1, 1, 1], sg.sphere(r=1)))
    assert a.key == b.key and a == b and hash(a) == hash(b)
    assert a != sg.cube(2) - sg.sphere(1.0001).translate([1, 1, 1])


def test_nodes_are_immutable():
    c = sg.cube(1)
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.size = (2, 2, 2)


def test_operators_build_booleans():
    a, b = sg.cube(1), sg.sphere(1)
    assert isinstance(a | b, N.Union)
    assert isinstance(a - b, N.Difference)
    assert isinstance(a & b, N.Intersection)
    assert (a | b).children == (a, b)


def test_functional_and_chained_forms_agree():
    s = sg.sphere(2)
    assert s.translate([1, 2, 3]) == sg.translate([1, 2, 3], s)
    assert s.rotate([10, 20, 30]) == sg.rotate([10, 20, 30], s)
    assert s.scale(2) == sg.scale([2, 2, 2], s)
    assert s.color("red") == sg.color([1, 0, 0], s)
    assert sg.union([s, sg.cube(1)]) == sg.union(s, sg.cube(1))


def test_dimension():
    assert sg.cube(1).dim == 3 and sg.circle(1).dim == 2
    assert sg.circle(1).linear_extrude(2).dim == 3
    assert sg.sphere(1).projection().dim == 2
    assert sg.group().dim == 0


def test_argument_validation():
    with pytest.raises(sg.InvalidArgument):
        sg.cube([1, 2])
    with pytest.raises(sg.InvalidArgument):
        sg.cylinder(h=-1, r=1)
    with pytest.raises(sg.InvalidArgument):
        sg.linear_extrude(1, sg.square(1), fs=0)
    with pytest.raises(sg.InvalidArgument):
        sg.union(sg.cube(1), 3)
    with pytest.raises(sg.InvalidArgument, match="Unable to parse color"):
        sg.color("no-such-colour", sg.cube(1))


def test_tiny_fa_fs_are_clamped_with_openscads_warning():
    with pytest.warns(sg.GeometryWarning, match=r"\$fs too small - clamping to 0.010000"):
        s = sg.sphere(1, fs=0)
    assert s.fs == 0.01
    with pytest.warns(sg.GeometryWarning, match=r"\$fa too small - clamping to 0.010000"):
        assert sg.circle(1, fa=-1).fa == 0.01


def test_bare_offset_is_r_1_as_in_openscad():
    assert sg.offset(sg.square(1)).r == 1.0


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-100, 100, allow_nan=False), min_size=3, max_size=3))
def test_keys_are_structural(v):
    assert sg.cube(1).translate(v).key == sg.cube(1).translate(list(v)).key


_FLOAT = st.floats(-1e6, 1e6, allow_nan=False)


@settings(max_examples=100, deadline=None)
@given(st.tuples(_FLOAT, _FLOAT, _FLOAT), st.booleans(), st.integers(0, 2))
def test_frozen_construction_is_the_checked_one(v, center, depth):
    """The api's fast constructors build the node __init__ would: equal fields, key, repr, dimension."""
    child = sg.cube(list(v), center=center)
    for _ in range(depth):
        child = sg.group(sg.translate(v, child))
    pairs = [
        (N.MultMatrix.frozen((child,), matrix=sg.translate(v, child).matrix),
         N.MultMatrix(matrix=sg.translate(v, child).matrix, children=(child,))),
        (sg.cylinder(abs(v[0]), abs(v[1]), abs(v[2]), center), N.Cylinder(
            h=abs(v[0]), r1=abs(v[1]), r2=abs(v[2]), center=center)),
        (sg.square([v[0], v[1]]), N.Square(size=(v[0], v[1]))),
        (sg.circle(abs(v[2])), N.Circle(r=abs(v[2]))),
        (sg.group(child, sg.sphere(1)), N.Group(children=(child, sg.sphere(1)))),
        (N.Group.frozen(), N.Group()),
    ]
    for fast, checked in pairs:
        assert type(fast) is type(checked) and vars(fast) == vars(checked)
        assert fast == checked and repr(fast) == repr(checked) and fast.dim == checked.dim
    # a class with its own __post_init__ gets it
    marked = N.Modifier.frozen((child,), kind="#")
    assert marked == N.Modifier(kind="#", children=(child,))
