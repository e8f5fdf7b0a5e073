"""Coordinate axes drawn over a picture: X red, Y green, Z blue, dashed on the negative side.

Lines are depth tested against the raster, so the model hides the parts of
the axes inside or behind it, as in OpenSCAD's viewer.
"""

from __future__ import annotations

import numpy as np

from solidgen.render import colors
from solidgen.render.camera import Camera
from solidgen.render.raster import NEAR, Raster, project, view_depth

# Lines this many pixel footprints behind a surface still show, so axes lying on a face are drawn.
DEPTH_SLACK = 3.0
DASH = 6  # pixels on, then off, along a negative half-axis


def _clip(c0: np.ndarray, c1: np.ndarray, near: float) -> tuple[float, float] | None:
    """Parameter range [t0, t1] of the clip-space segment c0 -> c1 (x, y, w) inside the view volume."""
    t0, t1 = 0.0, 1.0
    reach = 1.02  # slightly past the picture's edges, so thick lines meet them
    # Liang-Barsky: each boundary is a linear function of t, inside where >= 0.
    inside = [(reach * c[2] - c[0], reach * c[2] + c[0], reach * c[2] - c[1], reach * c[2] + c[1], c[2] - near)
              for c in (c0, c1)]
    for f0, f1 in zip(*inside):
        if f0 < 0 and f1 < 0:
            return None
        if f0 < 0:
            t0 = max(t0, f0 / (f0 - f1))
        elif f1 < 0:
            t1 = min(t1, f0 / (f0 - f1))
    return (t0, t1) if t0 < t1 else None


def _stroke(image: np.ndarray, raster: Raster, camera: Camera, start: np.ndarray, end: np.ndarray,
            rgb: np.ndarray, *, thickness: int, dashed: bool) -> None:
    """Draw the world segment start -> end into `image` in place, depth tested."""
    height, width = raster.shape
    near = NEAR * camera.distance if camera.is_perspective else -np.inf
    ends = np.array([start, end])
    clip, _ = project(ends, camera, width=width, height=height)
    span = _clip(clip[0], clip[1], near)
    if span is None:
        return
    t = np.array(span)
    # Clip coordinates and depth are linear along the world segment.
    clip = clip[0] + t[:, None] * (clip[1] - clip[0])
    depth0, depth1 = view_depth(ends, camera)
    depth_ends = depth0 + t * (depth1 - depth0)
    px = np.column_stack([(clip[:, 0] / clip[:, 2] + 1) * 0.5 * width,
                          (1 - clip[:, 1] / clip[:, 2]) * 0.5 * height])
    length = float(np.linalg.norm(px[1] - px[0]))
    s = np.linspace(0.0, 1.0, int(np.ceil(2 * length)) + 2)
    if dashed:
        s = s[(s * length // (DASH * thickness)) % 2 == 0]
    points = px[0] + s[:, None] * (px[1] - px[0])
    # Along the screen, 1/w is linear in perspective and w itself in ortho.
    if camera.is_perspective:
        depth = 1.0 / (1.0 / depth_ends[0] + s * (1.0 / depth_ends[1] - 1.0 / depth_ends[0]))
        slack = DEPTH_SLACK * 2 * camera.half_height(1.0) / height * depth
    else:
        depth = depth_ends[0] + s * (depth_ends[1] - depth_ends[0])
        slack = np.full_like(depth, DEPTH_SLACK * 2 * camera.half_height() / height)
    color = np.round(np.asarray(rgb) * 255).astype(np.uint8)
    lo = -(thickness // 2)
    for dy in range(lo, lo + thickness):
        for dx in range(lo, lo + thickness):
            cols = np.floor(points[:, 0]).astype(np.int64) + dx
            rows = np.floor(points[:, 1]).astype(np.int64) + dy
            inside = (cols >= 0) & (cols < width) & (rows >= 0) & (rows < height)
            r, c = rows[inside], cols[inside]
            visible = depth[inside] <= raster.depth[r, c] + slack[inside]
            image[r[visible], c[visible]] = color


def draw_axes(image: np.ndarray, raster: Raster, camera: Camera, *, length: float,
              thickness: int = 1) -> None:
    """Draw the X, Y and Z axes from -length to +length through the origin into `image`, in place."""
    origin = np.zeros(3)
    for axis, rgb in enumerate((colors.AXIS_X, colors.AXIS_Y, colors.AXIS_Z)):
        tip = np.zeros(3)
        tip[axis] = length
        _stroke(image, raster, camera, origin, tip, np.asarray(rgb), thickness=thickness, dashed=False)
        _stroke(image, raster, camera, origin, -tip, np.asarray(rgb), thickness=thickness, dashed=True)
