"""Geometry values and the functions that make and change them.

`Solid` (3D, manifold3d.Manifold), `Shape` (2D, manifold3d.CrossSection) and
`Mesh` (indexed triangles, possibly messy); `primitives` and `ops` follow
OpenSCAD's tessellation; `tessellation` holds its fragment rules.
"""

from solidgen.geom.mesh import Mesh
from solidgen.geom.shape import Shape
from solidgen.geom.solid import Solid

__all__ = ["Mesh", "Shape", "Solid"]
