"""Shape: a 2D region (outlines with holes) over manifold3d.CrossSection."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING

import manifold3d as m3d
import numpy as np

if TYPE_CHECKING:
    from solidgen.geom.mesh import Mesh


def _in_range(operation: Callable[[], m3d.CrossSection]) -> m3d.CrossSection:
    """A kernel operation, its range error (coordinates past about +-1.5e10) as a GeometryError.

    OpenSCAD 2021.01 aborts there (Clipper throws "Coordinate outside allowed range").
    """
    try:
        return operation()
    except RuntimeError as error:
        from solidgen.errors import GeometryError

        raise GeometryError(f"a 2D boolean has coordinates outside the 2D kernel's range ({error}); "
                            "coordinates must be finite and below 1e10 in size") from None


class Shape:
    """An immutable planar region in the XY plane. Booleans are `|` `-` `&`."""

    __slots__ = ("section",)

    def __init__(self, section: m3d.CrossSection | None = None) -> None:
        self.section = section if section is not None else m3d.CrossSection()

    @classmethod
    def empty(cls) -> Shape:
        return cls()

    @classmethod
    def from_polygons(cls, polygons: Sequence[np.ndarray], *, fill_rule: str = "even_odd") -> Shape:
        """Region from closed outlines; holes by the even-odd rule, as OpenSCAD's polygon()."""
        rule = {"even_odd": m3d.FillRule.EvenOdd, "non_zero": m3d.FillRule.NonZero,
                "positive": m3d.FillRule.Positive}[fill_rule]
        contours = [np.ascontiguousarray(p, dtype=np.float64).reshape(-1, 2) for p in polygons]
        # an outline with an infinite or nan point is dropped: OpenSCAD's Clipper conversion makes
        # nothing of it (text(spacing=-1/0) keeps its first, finite glyph)
        contours = [c for c in contours if len(c) >= 3 and np.isfinite(c).all()]
        if not contours:
            return cls()
        try:
            return cls(m3d.CrossSection(contours, rule))
        except RuntimeError as error:  # Clipper2's range check: coordinates past about +-1.5e10, or inf
            from solidgen.errors import GeometryError

            largest = max(float(np.abs(c).max()) for c in contours)
            raise GeometryError(f"a 2D outline has a coordinate of {largest:g}, outside the 2D kernel's range "
                                f"({error}); coordinates must be finite and below 1e10 in size") from None

    # -- measures -----------------------------------------------------------------

    def is_empty(self) -> bool:
        return self.section.is_empty()

    def area(self) -> float:
        return float(self.section.area())

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        if self.is_empty():
            return np.zeros(2), np.zeros(2)
        b = np.asarray(self.section.bounds(), dtype=np.float64)
        return b[:2], b[2:]

    def polygons(self) -> list[np.ndarray]:
        """Outlines CCW and holes CW, each an (n, 2) array."""
        return [np.asarray(p, dtype=np.float64) for p in self.section.to_polygons()]

    @property
    def n_vertices(self) -> int:
        return int(self.section.num_vert())

    # -- booleans -----------------------------------------------------------------

    def __or__(self, other: Shape) -> Shape:
        return Shape(_in_range(lambda: self.section + other.section))

    def __sub__(self, other: Shape) -> Shape:
        return Shape(_in_range(lambda: self.section - other.section))

    def __and__(self, other: Shape) -> Shape:
        return Shape(_in_range(lambda: self.section ^ other.section))

    @staticmethod
    def boolean(shapes: Iterable[Shape], op: str) -> Shape:
        """n-ary 'union', 'difference' (first minus the rest) or 'intersection', batched."""
        shapes = list(shapes)
        if not shapes:
            return Shape()
        kind = {"union": m3d.OpType.Add, "difference": m3d.OpType.Subtract,
                "intersection": m3d.OpType.Intersect}[op]
        return Shape(_in_range(lambda: m3d.CrossSection.batch_boolean([s.section for s in shapes], kind)))

    # -- transforms ---------------------------------------------------------------

    def transform(self, matrix: np.ndarray) -> Shape:
        """Apply the XY part of a 4x4 (or a 2x3) affine matrix."""
        m = np.asarray(matrix, dtype=np.float64)
        if m.shape == (4, 4) or m.shape == (3, 4):
            m = np.array([[m[0, 0], m[0, 1], m[0, 3]], [m[1, 0], m[1, 1], m[1, 3]]])
        return Shape(self.section.transform(m[:2, :3]))

    def translate(self, v: Iterable[float]) -> Shape:
        x, y = list(v)[:2]
        return Shape(self.section.translate((float(x), float(y))))

    # -- conversions --------------------------------------------------------------

    def triangulate(self) -> tuple[np.ndarray, np.ndarray]:
        """(points (n, 2), triangles (m, 3)) covering the region, CCW."""
        polys = self.polygons()
        if not polys:
            return np.zeros((0, 2)), np.zeros((0, 3), dtype=np.int64)
        tris = np.asarray(m3d.triangulate(polys), dtype=np.int64).reshape(-1, 3)
        return np.concatenate(polys), tris

    def to_mesh(self) -> Mesh:
        """The region as flat triangles at z = 0, for pictures and files."""
        from solidgen.geom.mesh import Mesh

        pts, tris = self.triangulate()
        return Mesh(np.column_stack([pts, np.zeros(len(pts))]), tris)

    def __repr__(self) -> str:
        return f"Shape({len(self.polygons())} outlines, area={self.area():.6g})"
