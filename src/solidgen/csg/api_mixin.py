"""Methods every CSG node has: set operators, chained transforms, evaluation and saving.

They delegate to the functions of `solidgen.api`, so `a.translate(v)` and
`translate(v, a)` build the same node.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import numpy as np

    from solidgen.csg.nodes import Node
    from solidgen.geom.mesh import Mesh
    from solidgen.geom.shape import Shape
    from solidgen.geom.solid import Solid


def _api():
    from solidgen import api

    return api


class NodeAPI:
    """Mixed into every node: `|` union, `-` difference, `&` intersection, chainable transforms."""

    __slots__ = ()

    # -- booleans -----------------------------------------------------------------

    def __or__(self, other: Node) -> Node:
        return _api().union(self, other)

    def __sub__(self, other: Node) -> Node:
        return _api().difference(self, other)

    def __and__(self, other: Node) -> Node:
        return _api().intersection(self, other)

    # -- transforms ---------------------------------------------------------------

    def translate(self, v: Sequence[float]) -> Node:
        return _api().translate(v, self)

    def rotate(self, a: float | Sequence[float], v: Sequence[float] | None = None) -> Node:
        return _api().rotate(a, self, v=v)

    def scale(self, v: float | Sequence[float]) -> Node:
        return _api().scale(v, self)

    def mirror(self, v: Sequence[float]) -> Node:
        return _api().mirror(v, self)

    def multmatrix(self, m: Sequence[Sequence[float]]) -> Node:
        return _api().multmatrix(m, self)

    def resize(self, newsize: float | Sequence[float], *, auto: bool | Sequence[bool] = False) -> Node:
        return _api().resize(newsize, self, auto=auto)

    def color(self, c: str | Sequence[float], alpha: float | None = None) -> Node:
        return _api().color(c, self, alpha=alpha)

    # -- operations ---------------------------------------------------------------

    def hull(self, *others: Node) -> Node:
        return _api().hull(self, *others)

    def minkowski(self, *others: Node) -> Node:
        return _api().minkowski(self, *others)

    def linear_extrude(self, height: float = 100, **options: Any) -> Node:
        return _api().linear_extrude(height, self, **options)

    def rotate_extrude(self, **options: Any) -> Node:
        return _api().rotate_extrude(self, **options)

    def offset(self, r: float | None = None, **options: Any) -> Node:
        return _api().offset(self, r=r, **options)

    def projection(self, *, cut: bool = False) -> Node:
        return _api().projection(self, cut=cut)

    # -- evaluation ---------------------------------------------------------------

    def evaluate(self) -> Solid | Shape:
        """The geometry this tree describes (cached by structure)."""
        from solidgen.csg.evaluate import evaluate

        return evaluate(self)

    def solid(self) -> Solid:
        """The 3D solid; InvalidArgument if this tree is 2D."""
        from solidgen.csg.evaluate import evaluate_solid

        return evaluate_solid(self)

    def shape(self) -> Shape:
        """The 2D shape; InvalidArgument if this tree is 3D."""
        from solidgen.csg.evaluate import evaluate_shape

        return evaluate_shape(self)

    def to_mesh(self) -> Mesh:
        return self.evaluate().to_mesh()

    def volume(self) -> float:
        return self.solid().volume()

    def area(self) -> float:
        """Surface area of a 3D tree; the region's area of a 2D one."""
        return self.evaluate().area()

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.evaluate().bounds()

    def dump(self) -> str:
        """The tree as OpenSCAD's .csg text."""
        from solidgen.csg.dump import dump

        return dump(self)

    def save(self, path: str | Path, **options: Any) -> None:
        """Write to a file whose suffix picks the format (mesh, 2D, .csg or a .png picture)."""
        from solidgen.export import save

        save(self, path, **options)

    def show(self) -> Node:
        """Mark this node as the model of the running .py model file."""
        return _api().show(self)
