"""Pictures of models: a software z-buffer rasterizer with OpenSCAD's look.

`render` draws a Mesh, Solid or Shape as an RGB array; `save_png` and
`save_gif` write pictures atomically. `Camera` frames models and parses
OpenSCAD's `--camera` strings. Modules: camera, raster (numba kernel in
_kernel), shading, edges, axes, colors, picture, files.
"""

from solidgen.render.camera import Camera
from solidgen.render.files import save_gif, save_png
from solidgen.render.picture import render

__all__ = ["Camera", "render", "save_gif", "save_png"]
