"""Geometry values and the functions that make and change them.

`Solid` (3D, manifold3d.Manifold), `Shape` (2D, manifold3d.CrossSection) and
`Mesh` (indexed triangles, possibly messy); `primitives` and `ops` follow
OpenSCAD's tessellation; `tessellation` holds its fragment rules.

The three value types load on first use, so `solidgen.geom.transforms` alone
(what building a CSG tree needs) does not import manifold3d.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from solidgen.geom.mesh import Mesh
    from solidgen.geom.shape import Shape
    from solidgen.geom.solid import Solid

__all__ = ["Mesh", "Shape", "Solid"]


def __getattr__(name: str) -> Any:
    if name not in __all__:
        raise AttributeError(f"module 'solidgen.geom' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"solidgen.geom.{name.lower()}"), name)
    globals()[name] = value
    return value
