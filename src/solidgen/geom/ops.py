"""Operations on solids and shapes: hull, minkowski, extrusions, offset, projection, resize.

Each takes resolved numbers (fragment counts, not $fn/$fa/$fs) and follows
OpenSCAD 2021.01's conventions (twist clockwise, full revolutions starting
at 180 degrees, resize's `auto`).
"""

from __future__ import annotations

from collections.abc import Sequence

import manifold3d as m3d
import numpy as np

from solidgen.errors import InvalidArgument
from solidgen.geom.shape import Shape
from solidgen.geom.solid import Solid


def hull(solids: Sequence[Solid]) -> Solid:
    """Convex hull of all the given solids together."""
    solids = [s for s in solids if not s.is_empty()]
    if not solids:
        return Solid()
    return Solid(m3d.Manifold.batch_hull([s.manifold for s in solids]))


def hull_2d(shapes: Sequence[Shape]) -> Shape:
    shapes = [s for s in shapes if not s.is_empty()]
    if not shapes:
        return Shape()
    return Shape(m3d.CrossSection.batch_hull([s.section for s in shapes]))


def minkowski(solids: Sequence[Solid]) -> Solid:
    """Minkowski sum of all the solids in turn; non-convex operands work (manifold decomposes them)."""
    solids = [s for s in solids if not s.is_empty()]
    if not solids:
        return Solid()
    result = solids[0].manifold
    for s in solids[1:]:
        result = result.minkowski_sum(s.manifold)
    colors = {k: v for s in solids for k, v in s.colors.items()}
    return Solid(result, colors)


def _convex_pieces(shape: Shape) -> list[np.ndarray]:
    """The shape as convex polygons: itself when convex, else its triangles."""
    hull_area = m3d.CrossSection.batch_hull([shape.section]).area()
    if abs(hull_area - shape.area()) <= 1e-9 * max(hull_area, 1.0):
        return [np.concatenate(shape.polygons())]
    points, tris = shape.triangulate()
    return list(points[tris])


def minkowski_2d(shapes: Sequence[Shape]) -> Shape:
    """Minkowski sum of 2D shapes: the union of the hulls of every pair of convex pieces."""
    shapes = [s for s in shapes if not s.is_empty()]
    if not shapes:
        return Shape()
    result = shapes[0]
    for other in shapes[1:]:
        pieces_b = _convex_pieces(other)
        sums = []
        for a in _convex_pieces(result):
            for b in pieces_b:
                # The sum of two convex polygons is the hull of all pairwise vertex sums.
                pts = (a[:, None, :] + b[None, :, :]).reshape(-1, 2)
                sums.append(m3d.CrossSection.hull_points(pts))
        result = Shape(m3d.CrossSection.batch_boolean(sums, m3d.OpType.Add))
    return result


def linear_extrude(shape: Shape, height: float, *, center: bool = False, twist: float = 0.0,
                   slices: int = 1, scale: Sequence[float] = (1.0, 1.0)) -> Solid:
    """Extrude up +Z; OpenSCAD's twist turns the top clockwise by `twist` degrees."""
    if shape.is_empty() or height <= 0:
        return Solid()
    sx, sy = (float(s) for s in scale)
    if sx < 0 or sy < 0:
        raise InvalidArgument(f"linear_extrude scale must not be negative, got [{sx}, {sy}]")
    solid = Solid(shape.section.extrude(float(height), max(int(slices), 1) - 1, -float(twist), (sx, sy)))
    return solid.translate([0, 0, -height / 2]) if center else solid


def rotate_extrude(shape: Shape, *, angle: float = 360.0, fragments: int) -> Solid:
    """Revolve the XY profile about Y, which becomes Z (OpenSCAD's rotate_extrude).

    Raises:
        InvalidArgument: if the profile has points on both sides of the Y axis.
    """
    if shape.is_empty():
        return Solid()
    (xmin, _), (xmax, _) = shape.bounds()
    if xmin < 0 < xmax:
        raise InvalidArgument("all points for rotate_extrude() must have the same X coordinate sign "
                              f"(range is {xmin:g} -> {xmax:g})")
    section = shape.section
    if xmax <= 0:
        section = section.mirror((1.0, 0.0))
    angle = float(angle)
    full = abs(angle) >= 360.0 or angle == 0.0
    if full:
        solid = Solid(section.revolve(int(fragments), 360.0))
        # OpenSCAD starts a full revolution at 180 degrees.
        return solid.transform(np.diag([-1.0, -1.0, 1.0, 1.0]))
    steps = max(int(np.ceil(fragments * abs(angle) / 360.0)), 1)
    solid = Solid(section.revolve(steps, abs(angle)))
    if angle < 0:
        solid = solid.transform(np.diag([1.0, -1.0, 1.0, 1.0]))
    return solid


def offset(shape: Shape, *, r: float | None = None, delta: float | None = None,
           chamfer: bool = False, fragments: int = 0) -> Shape:
    """Grow (or shrink, when negative) by `r` with round corners or by `delta` with sharp ones."""
    if shape.is_empty():
        return shape
    if r is not None:
        if r == 0:
            return shape
        return Shape(shape.section.offset(float(r), m3d.JoinType.Round, 2.0, int(fragments)))
    d = float(delta or 0.0)
    if d == 0:
        return shape
    join = m3d.JoinType.Square if chamfer else m3d.JoinType.Miter
    return Shape(shape.section.offset(d, join, 1e6, 0))


def projection(solid: Solid, *, cut: bool = False) -> Shape:
    """Shadow on the XY plane, or the slice at z = 0 when `cut`."""
    if solid.is_empty():
        return Shape()
    if cut:
        return Shape(solid.manifold.slice(0.0))
    return Shape(solid.manifold.project())


def resize_factors(size: Sequence[float], newsize: Sequence[float], auto: Sequence[bool]) -> np.ndarray:
    """Per-axis scale OpenSCAD's resize() applies: newsize/size, or the largest factor where `auto`."""
    n = len(size)
    scale = np.ones(n)
    for i in range(n):
        if newsize[i] > 0 and size[i] > 0:
            scale[i] = newsize[i] / size[i]
    given = [scale[i] for i in range(n) if newsize[i] > 0 and size[i] > 0]
    autoscale = max(given) if given else 1.0
    for i in range(n):
        if auto[i] and newsize[i] <= 0:
            scale[i] = autoscale
    return scale
