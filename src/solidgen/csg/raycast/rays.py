"""Camera rays for every pixel centre, and the pixel rectangles that world boxes cover.

Rays go through pixel centres exactly where the rasterizer samples them, and
are scaled so that the ray parameter t is the depth in front of the eye
along the viewing axis (the rasterizer's depth), so the two can be compared
pixel by pixel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from solidgen.render.camera import Camera
from solidgen.render.raster import NEAR


@dataclass(frozen=True, eq=False)
class Rays:
    """One ray per pixel centre of a width x height picture, row-major from the top-left pixel.

    Rays are kept as the camera frame and the per-column / per-row screen
    offsets `sx`, `sy` (at unit depth), so a ray is made only where it is
    needed: direction sx * right + sy * up - back in perspective (from the
    eye), -back in ortho (from the eye plane, offset by distance * (sx, sy)).
    `t_min` is the nearest visible t (the near plane in perspective, -inf in ortho).
    A band of a taller picture (`band`) holds its rows from `row0` of `image_height`.
    """

    camera: Camera
    width: int
    height: int
    t_min: float
    sx: np.ndarray
    sy: np.ndarray
    row0: int = 0
    image_height: int = 0  # 0: the rays are the whole picture

    def band(self, start: int, stop: int) -> Rays:
        """The rays of picture rows [start, stop), to be cast on their own (pixels count from `start`)."""
        return Rays(self.camera, self.width, stop - start, self.t_min, self.sx, self.sy[start:stop],
                    self.row0 + start, self.image_height or self.height)

    @property
    def count(self) -> int:
        return self.width * self.height

    def frame(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(eye, right, up, back) in world space."""
        right, up, back = self.camera.basis()
        return self.camera.eye, right, up, back

    def screen(self, pixels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(sx, sy) of flat pixel indices."""
        return self.sx[pixels % self.width], self.sy[pixels // self.width]

    def origins_at(self, pixels: np.ndarray) -> np.ndarray:
        eye, right, up, _ = self.frame()
        if self.camera.is_perspective:
            return np.broadcast_to(eye, (len(pixels), 3))
        sx, sy = self.screen(pixels)
        d = self.camera.distance
        return eye + (d * sx)[:, None] * right + (d * sy)[:, None] * up

    def directions_at(self, pixels: np.ndarray) -> np.ndarray:
        _, right, up, back = self.frame()
        if not self.camera.is_perspective:
            return np.broadcast_to(-back, (len(pixels), 3))
        sx, sy = self.screen(pixels)
        return sx[:, None] * right + sy[:, None] * up - back

    def local(self, linear: np.ndarray, offset: np.ndarray, owner: np.ndarray | None,
              pixels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Ray origins and directions at `pixels` in the frames x -> linear @ x + offset of leaves
        (L, 3, 3) and (L, 3), `owner` (n,) picking each pixel's leaf (None: the only one)."""
        eye, right, up, back = self.frame()
        a_right, a_up, a_back = linear @ right, linear @ up, linear @ back
        a_eye = linear @ eye + offset
        if owner is not None:
            a_right, a_up, a_back, a_eye = a_right[owner], a_up[owner], a_back[owner], a_eye[owner]
        sx, sy = self.screen(pixels)
        sx, sy = sx[:, None], sy[:, None]
        across = sx * a_right + sy * a_up
        n = len(pixels)
        if self.camera.is_perspective:
            return np.broadcast_to(a_eye, (n, 3)), across - a_back
        return a_eye + self.camera.distance * across, np.broadcast_to(-a_back, (n, 3))


def camera_rays(camera: Camera, width: int, height: int) -> Rays:
    """Rays through every pixel centre of a width x height picture (t is depth along the view axis)."""
    tan_half = math.tan(math.radians(camera.fov) / 2)
    aspect = width / height
    sx = ((np.arange(width) + 0.5) * (2.0 / width) - 1.0) * (tan_half * aspect)
    sy = (1.0 - (np.arange(height) + 0.5) * (2.0 / height)) * tan_half
    t_min = NEAR * camera.distance if camera.is_perspective else -np.inf
    return Rays(camera, width, height, float(t_min), sx, sy)


@dataclass(frozen=True, eq=False)
class Footprints:
    """Where boxes fall on the picture.

    Attributes:
        rects: (L, 4) int pixel rectangles [x0, x1) x [y0, y1) (empty when x0 >= x1 or y0 >= y1).
        px, py: (L, 8) pixel coordinates of the corners.
        exact: (L,) the corners' projected hull bounds the box (false when it reaches behind the eye).
        outline: (L, 3, 3) conics of round leaves (`sphere_outlines`), zero for the others.
        round: (L,) the leaf's rows are narrowed to its outline rather than to its corners' hull.
    """

    rects: np.ndarray
    px: np.ndarray
    py: np.ndarray
    exact: np.ndarray
    outline: np.ndarray
    round: np.ndarray

    def take(self, index: np.ndarray) -> Footprints:
        """The footprints of the leaves `index`."""
        return Footprints(*(np.ascontiguousarray(getattr(self, name)[index])
                            for name in ("rects", "px", "py", "exact", "outline", "round")))

    def with_spheres(self, members: np.ndarray, inverse: np.ndarray, radius: np.ndarray, rays: Rays
                     ) -> Footprints:
        """These footprints with the leaves `members` (spheres of `radius` in the local frames of
        `inverse`) narrowed to their exact outlines, where their boxes lie in front of the eye."""
        if len(members) == 0:
            return self
        outline, round_ = self.outline.copy(), self.round.copy()
        outline[members] = sphere_outlines(inverse, radius, rays)
        round_[members] = self.exact[members]
        return Footprints(self.rects, self.px, self.py, self.exact, outline, round_)


# A sphere's outline is drawn for its radius grown by this much, so that rounding in the conic never
# leaves out a pixel whose ray the sphere kernel counts as a hit (and a 1-pixel margin is added too).
OUTLINE_GROWTH = 1e-6


def sphere_outlines(inverse: np.ndarray, radius: np.ndarray, rays: Rays) -> np.ndarray:
    """(L, 3, 3) symmetric conics of the spheres of `radius` about the origins of the local frames
    x -> inverse @ x (L, 4, 4): the ray through continuous pixel column x (centres at c + 0.5) and
    screen row offset vy (`Rays.sy`) can meet sphere l only where q @ C[l] @ q >= 0, q = (x, vy, 1).

    That is the ray-sphere discriminant, a quadratic form in (vx, vy, 1) because only one of the
    ray's origin (ortho) or direction (perspective) moves with the pixel. Meant for spheres whose
    boxes lie in front of the eye, where the set is an ellipse.
    """
    cam = rays.camera
    right, up, back = cam.basis()
    linear, offset = inverse[:, :3, :3], inverse[:, :3, 3]
    a_right, a_up, a_back = linear @ right, linear @ up, linear @ back
    a_eye = linear @ cam.eye + offset
    grown = (radius * (1 + OUTLINE_GROWTH)) ** 2
    if cam.is_perspective:  # direction (vx, vy, 1) @ [right, up, -back], origin the eye
        lift = np.stack([a_right, a_up, -a_back], axis=1)
        along = lift @ a_eye[:, :, None]
        outside = (a_eye * a_eye).sum(axis=1) - grown
        conic = along * along.transpose(0, 2, 1) - outside[:, None, None] * (lift @ lift.transpose(0, 2, 1))
    else:  # origin (vx, vy, 1) @ [d right, d up, eye], direction -back
        d = cam.distance
        lift = np.stack([d * a_right, d * a_up, a_eye], axis=1)
        along = lift @ a_back[:, :, None]
        length = (a_back * a_back).sum(axis=1)[:, None, None]
        conic = along * along.transpose(0, 2, 1) - length * (lift @ lift.transpose(0, 2, 1))
        conic[:, 2, 2] += length[:, 0, 0] * grown
    # vx = scale * x - half, x the continuous pixel column
    half = math.tan(math.radians(cam.fov) / 2) * rays.width / (rays.image_height or rays.height)
    to_screen = np.array([[2 * half / rays.width, 0.0, -half], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
    return to_screen.T @ conic @ to_screen


def pixel_rects(corners: np.ndarray, rays: Rays) -> Footprints:
    """The footprints of boxes with (L, 8, 3) world corners.

    Conservative: a box reaching behind the near plane covers the whole picture.
    """
    w, h, cam = rays.width, rays.height, rays.camera
    full = rays.image_height or h  # a band's corners project into the whole picture, then shift
    n = len(corners)
    if n == 0:
        return Footprints(np.zeros((0, 4), dtype=np.int64), np.zeros((0, 8)), np.zeros((0, 8)),
                          np.zeros(0, bool), np.zeros((0, 3, 3)), np.zeros(0, bool))
    right, up, back = cam.basis()
    rel = corners - cam.eye
    depth = -(rel @ back)
    x_eye, y_eye = rel @ right, rel @ up
    tan_half = math.tan(math.radians(cam.fov) / 2)
    if cam.is_perspective:
        near = rays.t_min
        behind = (depth <= near).any(axis=1)
        safe = np.where(depth > near, depth, 1.0)
        px = (x_eye / (safe * tan_half * w / full) + 1) * 0.5 * w
        py = (1 - y_eye / (safe * tan_half)) * 0.5 * full - rays.row0
        all_behind = (depth <= near).all(axis=1)
    else:
        half = cam.distance * tan_half
        px = (x_eye / (half * w / full) + 1) * 0.5 * w
        py = (1 - y_eye / half) * 0.5 * full - rays.row0
        behind = np.zeros(n, dtype=bool)
        all_behind = behind
    # Pixel centres c + 0.5 inside [min, max] (with a little slack for rounding).
    x0 = np.floor(px.min(axis=1) - 0.5 - 1e-6) + 1
    x1 = np.floor(px.max(axis=1) - 0.5 + 1e-6) + 1
    y0 = np.floor(py.min(axis=1) - 0.5 - 1e-6) + 1
    y1 = np.floor(py.max(axis=1) - 0.5 + 1e-6) + 1
    rect = np.column_stack([x0, x1, y0, y1])
    rect = np.where(behind[:, None], [0, w, 0, h], rect)
    rect = np.where(all_behind[:, None], [0, 0, 0, 0], rect)
    rect[:, 0:2] = np.clip(rect[:, 0:2], 0, w)
    rect[:, 2:4] = np.clip(rect[:, 2:4], 0, h)
    return Footprints(rect.astype(np.int64), np.ascontiguousarray(px), np.ascontiguousarray(py), ~behind,
                      np.zeros((n, 3, 3)), np.zeros(n, bool))


def rect_pixels(rects: np.ndarray, width: int) -> tuple[np.ndarray, np.ndarray]:
    """(owner, pixel) of every pixel in every rectangle: owner indexes `rects`, pixel is row-major."""
    w = np.maximum(rects[:, 1] - rects[:, 0], 0)
    h = np.maximum(rects[:, 3] - rects[:, 2], 0)
    sizes = w * h
    total = int(sizes.sum())
    owner = np.repeat(np.arange(len(rects)), sizes)
    if total == 0:
        return owner, np.zeros(0, dtype=np.int64)
    starts = np.cumsum(sizes) - sizes
    local = np.arange(total) - starts[owner]
    rw = w[owner]
    px = rects[owner, 0] + local % rw
    py = rects[owner, 2] + local // rw
    return owner, py * width + px
