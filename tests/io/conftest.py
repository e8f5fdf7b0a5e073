"""Shared models for the file-format tests: a solid with a genus, and a two-coloured one."""

import manifold3d as m3d
import pytest

from solidgen.geom.shape import Shape
from solidgen.geom.solid import Solid


def sphere_minus_cube() -> Solid:
    return Solid(m3d.Manifold.sphere(10, 48) - m3d.Manifold.cube((10, 10, 10)))


@pytest.fixture(scope="session")
def solid() -> Solid:
    return sphere_minus_cube()


@pytest.fixture(scope="session")
def torus() -> Solid:
    """Genus 1, to see that genus survives a round trip."""
    outer = m3d.Manifold.cylinder(4, 10, circular_segments=32)
    return Solid(outer - m3d.Manifold.cylinder(4, 5, circular_segments=32))


@pytest.fixture(scope="session")
def colored() -> Solid:
    red = sphere_minus_cube().color((1, 0, 0, 1))
    blue = Solid(m3d.Manifold.cube((6, 6, 6)).translate((8, -3, -3))).color((0, 0, 1, 1))
    return red | blue


@pytest.fixture(scope="session")
def shape() -> Shape:
    """A square with a round hole, and a separate small square: three outlines."""
    holed = Shape(m3d.CrossSection.square((20, 20), center=True)) - Shape(m3d.CrossSection.circle(5, 32))
    return holed | Shape(m3d.CrossSection.square((3, 3))).translate((30, 0))

