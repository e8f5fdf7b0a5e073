"""Light ray-cast hits with the renderer's lights and colours, and blend `#` / `%` subtrees over them.

The key light, fill light, ambient and specular terms are the renderer's
(solidgen.render.shading), applied per pixel to the exact surface normal,
so a preview and a full render of one model look alike.
"""

from __future__ import annotations

import numpy as np

from solidgen.csg.raycast.rays import Rays
from solidgen.csg.raycast.scene import Scene
from solidgen.csg.raycast.trace import Hits
from solidgen.render import colors
from solidgen.render.shading import (
    AMBIENT,
    FILL,
    FILL_LIGHT,
    KEY,
    KEY_LIGHT,
    SHININESS,
    SPECULAR,
)

# OpenSCAD's preview colours for modifiers: `#` translucent red, `%` transparent grey (alpha 128/255).
HIGHLIGHT = (255 / 255, 81 / 255, 81 / 255)
BACKGROUND_OBJECT = (180 / 255, 180 / 255, 180 / 255)
MODIFIER_ALPHA = 128 / 255
# The colour of a cut (a subtracted leaf's surface, where it has no colour of its own): the "back"
# colour of OpenSCAD's default scheme, Cornfield (#9dcb51), which its preview gives those surfaces.
CUT_FACE = (157 / 255, 203 / 255, 81 / 255)


def lit(rays: Rays, pixels: np.ndarray, normals: np.ndarray, base: np.ndarray, *, numba: bool = True
        ) -> np.ndarray:
    """(n, 3) RGB in [0, 1]: `base` (n, 3) lit at world unit normals (n, 3) facing the viewer (with the
    numba kernel or its numpy twin)."""
    args = (pixels, np.ascontiguousarray(normals), np.ascontiguousarray(base, dtype=np.float64),
            rays.camera.view_matrix()[:3, :3].copy(), rays.sx, rays.sy, rays.camera.is_perspective, rays.width,
            KEY_LIGHT, FILL_LIGHT, AMBIENT, KEY, FILL, SPECULAR, SHININESS)
    if not numba:
        from solidgen.csg.raycast import vector

        return vector.light(*args)
    from solidgen.csg.raycast.kernels import light

    out = np.empty((len(pixels), 3))
    light(*args, out)
    return out


def base_colors(scene: Scene, hits: Hits, seen: np.ndarray) -> np.ndarray:
    """(n, 3) colour of each seen pixel's leaf (its own face colours for coloured meshes); an uncoloured
    leaf's colour is the face colour, or CUT_FACE where its surface is a cut (OpenSCAD's preview colours)."""
    leaf = hits.leaf.reshape(-1)[seen]
    face = hits.face.reshape(-1)[seen]
    table = np.array([lf.color[:3] if lf.color is not None else CUT_FACE if lf.cut else colors.FACE
                      for lf in scene.leaves])
    base = table[leaf]
    for i, lf in enumerate(scene.leaves):
        if lf.face_colors is not None:
            m = leaf == i
            base[m] = lf.face_colors[face[m], :3]
    back = hits.back.reshape(-1)[seen]
    base[back] = colors.BACK_FACE
    return base


def shade_hits(scene: Scene, hits: Hits, rays: Rays, background: np.ndarray, *, numba: bool = True) -> np.ndarray:
    """(H, W, 3) float32 RGB of the scene's hits over `background` (float32: the picture becomes 8-bit, and
    half the bytes make the whole-picture passes half as long)."""
    image = np.empty((rays.count, 3), np.float32)
    image[:] = np.asarray(background, dtype=np.float32)
    seen = np.flatnonzero(hits.covered.reshape(-1))
    if len(seen):
        image[seen] = lit(rays, seen, hits.normal.reshape(-1, 3)[seen], base_colors(scene, hits, seen), numba=numba)
    return image.reshape(rays.height, rays.width, 3)


def blend_modifier(image: np.ndarray, depth: np.ndarray, hits: Hits, rays: Rays, color: tuple, *,
                   numba: bool = True) -> None:
    """Blend a `#` or `%` subtree's lit surface over `image` where it is not behind the model."""
    tolerance = 1e-6 * max(1.0, rays.camera.distance)
    shown = hits.covered & (hits.depth <= depth + tolerance)
    seen = np.flatnonzero(shown.reshape(-1))
    if len(seen) == 0:
        return
    colour = lit(rays, seen, hits.normal.reshape(-1, 3)[seen], np.tile(np.asarray(color), (len(seen), 1)),
                 numba=numba)
    flat = image.reshape(-1, 3)
    flat[seen] = (1 - MODIFIER_ALPHA) * flat[seen] + MODIFIER_ALPHA * colour
