"""Pictures of models: a software z-buffer rasterizer with OpenSCAD's look.

`render` draws a Mesh, Solid or Shape as an RGB array; `save_png` and
`save_gif` write pictures atomically. `Camera` frames models and parses
OpenSCAD's `--camera` strings. Modules: camera, raster (numba kernel in
_kernel), shading, edges, axes, colors, picture, files.

The names are imported on first use, so `solidgen.render.camera` alone (what
the ray-cast preview needs) loads neither the rasterizer nor Pillow.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from solidgen.render.camera import Camera
    from solidgen.render.files import save_gif, save_png
    from solidgen.render.picture import render

_HOMES = {"Camera": "camera", "render": "picture", "save_gif": "files", "save_png": "files"}

__all__ = ["Camera", "render", "save_gif", "save_png"]


def __getattr__(name: str) -> Any:
    if name not in _HOMES:
        raise AttributeError(f"module 'solidgen.render' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"solidgen.render.{_HOMES[name]}"), name)
    globals()[name] = value
    return value
