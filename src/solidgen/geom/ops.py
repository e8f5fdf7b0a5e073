"""Operations on solids and shapes: hull, minkowski, projection, resize.

Each takes resolved numbers and gives what OpenSCAD 2021.01 gives; the
extrusions live in `extrude` and offset in `offset`.
"""

from __future__ import annotations

from collections.abc import Sequence

import manifold3d as m3d
import numpy as np

from solidgen.geom.shape import Shape
from solidgen.geom.solid import Solid


def hull(solids: Sequence[Solid]) -> Solid:
    """Convex hull of all the given solids together: its vertices are exactly the extreme points.

    manifold3d's QuickHull keeps points lying inside a hull face; CGAL's (OpenSCAD's)
    does not, so those are collapsed away (`simplify(0)` changes no geometry).
    """
    solids = [s for s in solids if not s.is_empty()]
    if not solids:
        return Solid()
    return Solid(m3d.Manifold.batch_hull([s.manifold for s in solids]).simplify(0.0))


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
    # As for hull: no vertices in the middle of flat faces or straight edges, as CGAL gives.
    result = result.simplify(0.0)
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
