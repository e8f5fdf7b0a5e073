"""solidgen: procedural solid modeling over one CSG tree.

Build models with OpenSCAD's primitives and operations, combine them with
`|` (union), `-` (difference) and `&` (intersection), and save them::

    from solidgen import cube, cylinder
    plate = cube([40, 20, 4]) - cylinder(h=4, r=3).translate([10, 10, 0])
    plate.save("plate.stl")

Names load on first use (PEP 562), so a command that needs only part of the
package (the ray-cast preview, `--version`) does not pay for the rest.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

_API = ("background circle color cone cube cuboid cylinder difference geometry group highlight hull "
        "intersection linear_extrude load minkowski mirror multmatrix offset param polygon polyhedron "
        "preview prism projection pyramid resize rotate rotate_extrude scale show sphere square surface "
        "text torus translate union wedge").split()
_ERRORS = ["FileFormatError", "GeometryError", "GeometryWarning", "InvalidArgument", "MissingDependency",
           "SolidgenError"]
_HOMES = {**dict.fromkeys(_API, "solidgen.api"), **dict.fromkeys(_ERRORS, "solidgen.errors"),
          "Node": "solidgen.csg.nodes", "save": "solidgen.export",
          "Mesh": "solidgen.geom.mesh", "Shape": "solidgen.geom.shape", "Solid": "solidgen.geom.solid"}

__all__ = sorted(_HOMES)


def __getattr__(name: str) -> Any:
    home = _HOMES.get(name)
    if home is None:
        raise AttributeError(f"module 'solidgen' has no attribute {name!r}")
    value = getattr(importlib.import_module(home), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
