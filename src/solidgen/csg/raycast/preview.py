"""preview(): draw a CSG tree by ray casting, as OpenSCAD's F5 preview does, without evaluating booleans."""

from __future__ import annotations

from typing import Any

import numpy as np

from solidgen.csg import nodes as N
from solidgen.csg.raycast.rays import camera_rays
from solidgen.csg.raycast.scene import Scene, build_scene
from solidgen.csg.raycast.shade import (
    BACKGROUND_OBJECT,
    HIGHLIGHT,
    blend_modifier,
    shade_hits,
)
from solidgen.csg.raycast.trace import Hits, trace_scene, uses_numba
from solidgen.errors import InvalidArgument
from solidgen.render import colors
from solidgen.render.camera import DEFAULT_ROTATION, Camera
from solidgen.render.colors import ColorLike, parse_color

MAX_SIDE = 16384


def scene_bounds(scene: Scene) -> tuple[np.ndarray, np.ndarray] | None:
    """A world box around what the scene shows (intersections and differences bounded by their
    operands), with its `#` and `%` subtrees; None when it shows nothing."""
    boxes = []
    if scene.root is not None:
        ops = scene.ops
        memo: dict[int, tuple[np.ndarray, np.ndarray] | None] = {}
        stack = [scene.root]
        while stack:
            i = stack[-1]
            kind, arg = ops[i]
            if kind == "leaf":
                c = scene.leaves[arg].corners
                memo[i] = (c.min(axis=0), c.max(axis=0))
                stack.pop()
                continue
            pending = [c for c in arg if c not in memo]
            if pending:
                stack.extend(pending)
                continue
            kids = [memo[c] for c in arg if memo[c] is not None]
            if kind == "difference":
                memo[i] = memo[arg[0]]
            elif kind == "intersection" and len(kids) == len(arg):
                lo, hi = np.max([k[0] for k in kids], axis=0), np.min([k[1] for k in kids], axis=0)
                memo[i] = (lo, hi) if np.all(lo <= hi) else None
            elif kind == "union" and kids:
                memo[i] = (np.min([k[0] for k in kids], axis=0), np.max([k[1] for k in kids], axis=0))
            else:
                memo[i] = None
            stack.pop()
        if memo[scene.root] is not None:
            boxes.append(memo[scene.root])
    for sub in (*scene.highlights, *scene.backgrounds):
        found = scene_bounds(sub)
        if found is not None:
            boxes.append(found)
    if not boxes:
        return None
    return np.min([b[0] for b in boxes], axis=0), np.max([b[1] for b in boxes], axis=0)


def _check(width: int, height: int, camera: Camera | None, antialias: int) -> None:
    for name, side in (("width", width), ("height", height)):
        if not isinstance(side, (int, np.integer)) or not 1 <= side <= MAX_SIDE:
            raise InvalidArgument(f"{name} must be a whole number of pixels from 1 to {MAX_SIDE}, got {side!r}")
    if not isinstance(antialias, (int, np.integer)) or not 1 <= antialias <= 4:
        raise InvalidArgument(f"antialias must be 1, 2, 3 or 4, got {antialias!r}")
    if camera is not None and not isinstance(camera, Camera):
        raise InvalidArgument(f"camera must be a Camera, got {type(camera).__name__}")


def default_camera(scene: Scene, *, width: int, height: int) -> Camera:
    """OpenSCAD's default view fitted to the scene's bounds."""
    bounds = scene_bounds(scene)
    lo, hi = bounds if bounds is not None else (np.zeros(3), np.zeros(3))
    return Camera.frame(lo, hi, width=width, height=height, rotate=DEFAULT_ROTATION)


def trace_node(node: N.Node, *, camera: Camera, width: int, height: int) -> Hits:
    """What each pixel's ray sees first of a 3D CSG tree (`#` subtrees as part of it, `%` ones not)."""
    _check(width, height, camera, 1)
    return trace_scene(build_scene(node), camera_rays(camera, width, height))


def _downsample(image: np.ndarray, factor: int) -> np.ndarray:
    if factor == 1:
        return image
    h, w = image.shape[0] // factor, image.shape[1] // factor
    return image.reshape(h, factor, w, factor, 3).mean(axis=(1, 3))


def preview(obj: Any, *, width: int = 1024, height: int = 768, camera: Camera | None = None,
            background: ColorLike | None = None, antialias: int = 1) -> np.ndarray:
    """A (height, width, 3) uint8 picture of a model by ray casting its CSG tree.

    Booleans are never evaluated: each pixel's ray is cut by every primitive
    and the pieces are combined in 1D, so trees of thousands of booleans show
    at once and spheres and cylinders are exact at any zoom. `#` subtrees
    show translucent red and `%` subtrees transparent grey, as in OpenSCAD's
    preview. A 2D tree, or finished geometry (a Solid, Shape or Mesh), is
    drawn by the renderer instead.

    Args:
        obj: a CSG node (or a Solid, Shape or Mesh).
        width, height: picture size in pixels.
        camera: where to look from; by default OpenSCAD's default view fitted to the model.
        background: RGB in [0, 1] or '#rrggbb'; OpenSCAD's #ffffe5 by default.
        antialias: supersampling factor per side (1 for none).

    Raises:
        InvalidArgument: for a bad size, camera or colour, or an object that is not a model.
    """
    _check(width, height, camera, antialias)
    if not isinstance(obj, N.Node) or obj.dim == 2:
        from solidgen.render.picture import render

        value = obj.evaluate() if isinstance(obj, N.Node) else obj
        return render(value, width=width, height=height, camera=camera, background=background,
                      antialias=antialias)
    bg = parse_color(colors.BACKGROUND if background is None else background, what="background")
    scene = build_scene(obj)
    if camera is None:
        camera = default_camera(scene, width=width, height=height)
    rays = camera_rays(camera, width * antialias, height * antialias)
    numba = uses_numba(scene, rays)
    bands = _band_count(rays, numba)
    if bands == 1:
        image = _cast(scene, rays, bg, numba)
    else:  # numpy lets go of the GIL in its loops: bands of rows cast side by side on the cores
        cuts = np.linspace(0, rays.height, bands + 1).round().astype(int)
        image = np.concatenate(_side_by_side([lambda k=k: _cast(scene, rays.band(cuts[k], cuts[k + 1]), bg, numba)
                                              for k in range(bands)]))
    image = _downsample(image, antialias)
    image *= 255
    return np.round(image, out=image).astype(np.uint8)


def _side_by_side(jobs: list) -> list:
    """The jobs' results, the first run on this thread and the others on threads of their own; the
    first exception raised is raised here. (Plain threads: concurrent.futures would load logging,
    a tenth of a small preview's import time.)"""
    import threading

    results: list = [None] * len(jobs)
    errors: list[Exception] = []

    def run(k: int) -> None:
        try:
            results[k] = jobs[k]()
        except Exception as err:  # handed to the calling thread
            errors.append(err)

    threads = [threading.Thread(target=run, args=(k,), daemon=True) for k in range(1, len(jobs))]
    for thread in threads:
        thread.start()
    try:
        results[0] = jobs[0]()
    finally:
        for thread in threads:
            thread.join()
    if errors:
        raise errors[0]
    return results


BAND_PIXELS = 100_000  # fewer pixels than this per band are not worth a thread


def _band_count(rays, numba: bool) -> int:
    """How many bands of rows to cast in parallel: one per core for a large numpy cast (the numba
    kernels are compiled without releasing the GIL, so they cast in one piece)."""
    import os

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    return 1 if numba else max(1, min(cores, 8, rays.count // BAND_PIXELS, rays.height))


def _cast(scene: Scene, rays, bg: np.ndarray, numba: bool) -> np.ndarray:
    """The lit (h, w, 3) float picture of `rays`, with the `%` and `#` subtrees blended over it."""
    hits = trace_scene(scene, rays, numba=numba)
    image = shade_hits(scene, hits, rays, bg, numba=numba)
    for subs, color in ((scene.backgrounds, BACKGROUND_OBJECT), (scene.highlights, HIGHLIGHT)):
        for sub in subs:
            blend_modifier(image, hits.depth, trace_scene(sub, rays, numba=numba), rays, color, numba=numba)
    return image
