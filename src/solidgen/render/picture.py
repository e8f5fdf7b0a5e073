"""render(): a model to an RGB picture, framed as OpenSCAD frames it by default."""

from __future__ import annotations

from typing import Any

import numpy as np

from solidgen.errors import InvalidArgument
from solidgen.geom.mesh import Mesh
from solidgen.render import colors
from solidgen.render.axes import draw_axes
from solidgen.render.camera import DEFAULT_ROTATION, TOP_ROTATION, Camera
from solidgen.render.colors import ColorLike, parse_color
from solidgen.render.edges import edge_mask, thicken
from solidgen.render.raster import rasterize
from solidgen.render.shading import eye_space_faces, shade

MAX_SIDE = 16384
EDGE_DARKEN = 0.3  # an edge pixel keeps this much of its shade


def as_mesh(obj: Any) -> Mesh:
    """The triangles of a Mesh, or of anything with a `.to_mesh()` (Solid, Shape).

    The uncoloured parts of a partly coloured Solid take OpenSCAD's default
    face colour, as in OpenSCAD.
    """
    from solidgen.geom.solid import Solid  # here, not at import: it loads manifold3d, which a preview never needs

    if isinstance(obj, Mesh):
        return obj
    if isinstance(obj, Solid):
        return obj.to_mesh(default_color=(*colors.FACE, 1.0))
    to_mesh = getattr(obj, "to_mesh", None)
    if not callable(to_mesh):
        raise InvalidArgument(f"cannot render a {type(obj).__name__}: expected a Mesh, Solid, Shape "
                              "or anything with a .to_mesh()")
    mesh = to_mesh()
    if not isinstance(mesh, Mesh):
        raise InvalidArgument(f"{type(obj).__name__}.to_mesh() returned a {type(mesh).__name__}, not a Mesh")
    return mesh


def default_camera(mesh: Mesh, *, width: int, height: int) -> Camera:
    """OpenSCAD's default view of the model, fitted to the picture.

    A flat model (one that lies in a plane z = const, as a 2D shape does) is
    seen from straight above, in ortho.
    """
    lo, hi = mesh.bounds()
    if not mesh.is_empty() and hi[2] == lo[2]:
        return Camera.frame(lo, hi, width=width, height=height, rotate=TOP_ROTATION, projection="ortho")
    return Camera.frame(lo, hi, width=width, height=height, rotate=DEFAULT_ROTATION)


def _axis_length(mesh: Mesh, camera: Camera) -> float:
    """Axes reach well past the model (or a fair way across the view when there is none)."""
    if mesh.is_empty():
        return 0.5 * camera.distance
    lo, hi = mesh.bounds()
    reach = float(np.abs(np.concatenate([lo, hi])).max())
    return 1.5 * reach if reach > 0 else 0.5 * camera.distance


def _downsample(image: np.ndarray, factor: int) -> np.ndarray:
    """Average factor x factor blocks (supersampling antialiasing), rounding to nearest."""
    if factor == 1:
        return np.ascontiguousarray(image)
    total = np.full((image.shape[0] // factor, image.shape[1] // factor, 3), factor * factor // 2, np.uint16)
    for dy in range(factor):
        for dx in range(factor):
            total += image[dy::factor, dx::factor]
    return (total // (factor * factor)).astype(np.uint8)


def render(obj: Any, *, width: int = 1024, height: int = 768, camera: Camera | None = None,
           edges: bool = False, axes: bool = False, background: ColorLike | None = None,
           color: ColorLike | None = None, antialias: int = 2) -> np.ndarray:
    """Draw a model as an (height, width, 3) uint8 RGB picture.

    Args:
        obj: a Mesh, Solid or Shape (anything with `.to_mesh()`).
        width, height: picture size in pixels.
        camera: where to look from; by default OpenSCAD's default view
            fitted to the model, or straight down in ortho for a flat model.
        edges: outline silhouettes, contours and creases sharper than 30 degrees.
        axes: draw the X (red), Y (green) and Z (blue) axes through the origin.
        background: RGB in [0, 1] or '#rrggbb'; OpenSCAD's #ffffe5 by default.
        color: one colour for every face, overriding the model's colours.
        antialias: supersampling factor per side (1 for none).

    Raises:
        InvalidArgument: for an object that is not a model, or a bad size or colour.
    """
    for name, side in (("width", width), ("height", height)):
        if not isinstance(side, (int, np.integer)) or not 1 <= side <= MAX_SIDE:
            raise InvalidArgument(
                f"{name} must be a whole number of pixels from 1 to {MAX_SIDE}, got {side!r}")
    if not isinstance(antialias, (int, np.integer)) or not 1 <= antialias <= 4:
        raise InvalidArgument(f"antialias must be 1, 2, 3 or 4, got {antialias!r}")
    if camera is not None and not isinstance(camera, Camera):
        raise InvalidArgument(f"camera must be a Camera, got {type(camera).__name__}")
    bg = parse_color(colors.BACKGROUND if background is None else background, what="background")
    override = None if color is None else parse_color(color)
    mesh = as_mesh(obj)
    if camera is None:
        camera = default_camera(mesh, width=width, height=height)
    if mesh.is_empty() and not axes:
        return np.broadcast_to(np.round(bg * 255).astype(np.uint8), (height, width, 3)).copy()
    sw, sh = width * antialias, height * antialias
    raster = rasterize(mesh, camera, width=sw, height=sh)
    faces = eye_space_faces(mesh, camera)
    image = shade(mesh, raster, faces, background=bg, color=override)
    if edges:
        mask = thicken(edge_mask(raster, faces, camera), antialias)
        image[mask] = np.round(image[mask] * EDGE_DARKEN).astype(np.uint8)
    if axes:
        draw_axes(image, raster, camera, length=_axis_length(mesh, camera), thickness=antialias)
    return _downsample(image, antialias)
