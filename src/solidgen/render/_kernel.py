"""The z-buffer kernel (numba): screen-space triangles into depth and face-index buffers.

Imported only when a picture is drawn, so that importing solidgen.render
does not pay for importing numba.
"""

from __future__ import annotations

import math

import numba
import numpy as np

# Pixel centres this close outside an edge still count as inside, so that
# the two triangles of a shared edge leave no crack between them.
_SLACK = 1e-7


@numba.njit(cache=True, nogil=True)
def _fill(x0: float, y0: float, k0: float, x1: float, y1: float, k1: float, x2: float, y2: float,
          k2: float, face: int, depth: np.ndarray, index: np.ndarray) -> None:
    """Write one triangle's pixels whose key (closeness) beats the depth buffer's.

    The key is affine in screen space, so it is interpolated linearly. Each
    row is filled over the span where all three edge functions are >= 0.
    """
    height, width = depth.shape
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    if not abs(area) > 1e-12:  # degenerate, or not finite
        return
    xmin, xmax = min(x0, x1, x2), max(x0, x1, x2)
    ymin, ymax = min(y0, y1, y2), max(y0, y1, y2)
    if xmax < 0.0 or ymax < 0.0 or xmin > width or ymin > height:
        return
    inv = 1.0 / area
    # Edge i is opposite vertex i: e_i(x, y) = a_i (x - xr_i) + b_i (y - yr_i), scaled so inside >= 0.
    a0, b0 = (y1 - y2) * inv, (x2 - x1) * inv
    a1, b1 = (y2 - y0) * inv, (x0 - x2) * inv
    a2, b2 = (y0 - y1) * inv, (x1 - x0) * inv
    # e_i are the barycentric coordinates, so the key's gradient is sum(k_i * grad e_i).
    kx = a0 * k0 + a1 * k1 + a2 * k2
    ky = b0 * k0 + b1 * k1 + b2 * k2
    row_first = int(math.ceil(max(ymin, 0.0) - 0.5))
    row_last = int(math.floor(min(ymax, float(height)) - 0.5))
    for row in range(row_first, min(row_last, height - 1) + 1):
        sy = row + 0.5
        lo = max(xmin, 0.0)
        hi = min(xmax, float(width))
        empty = False
        for a, b, xr, yr in ((a0, b0, x1, y1), (a1, b1, x2, y2), (a2, b2, x0, y0)):
            offset = b * (sy - yr)
            if a > 0.0:
                lo = max(lo, xr - offset / a)
            elif a < 0.0:
                hi = min(hi, xr - offset / a)
            elif offset < -_SLACK:
                empty = True
        if empty or lo > hi + 2 * _SLACK:
            continue
        col_first = max(0, int(math.ceil(lo - _SLACK - 0.5)))
        col_last = min(width - 1, int(math.floor(hi + _SLACK - 0.5)))
        k_row = k0 + ky * (sy - y0) + kx * (0.5 - x0)
        for col in range(col_first, col_last + 1):
            k = k_row + kx * col
            if k > depth[row, col]:
                depth[row, col] = k
                index[row, col] = face


@numba.njit(cache=True, nogil=True)
def rasterize_triangles(px: np.ndarray, py: np.ndarray, key: np.ndarray, clip: np.ndarray,
                        faces: np.ndarray, near: float, depth: np.ndarray, index: np.ndarray) -> None:
    """Rasterize every face into `depth` (closeness keys, larger is nearer) and `index`.

    Args:
        px, py: per-vertex pixel coordinates (valid where clip w >= near).
        key: per-vertex closeness, affine in screen space (1/w in perspective).
        clip: (n, 3) per-vertex clip-space x, y, w, for clipping at the near plane.
        faces: (m, 3) vertex indices.
        near: faces are clipped to clip w >= near (-inf: no clipping).
        depth, index: (H, W) buffers, updated in place.
    """
    height, width = depth.shape
    cx = np.empty(4)
    cy = np.empty(4)
    ck = np.empty(4)
    for f in range(faces.shape[0]):
        i0, i1, i2 = faces[f, 0], faces[f, 1], faces[f, 2]
        behind = (clip[i0, 2] < near) + (clip[i1, 2] < near) + (clip[i2, 2] < near)
        if behind == 0:
            _fill(px[i0], py[i0], key[i0], px[i1], py[i1], key[i1], px[i2], py[i2], key[i2],
                  f, depth, index)
            continue
        if behind == 3:
            continue
        # Clip the triangle to the near plane (perspective only): a triangle or a quad.
        n = 0
        for j in range(3):
            a, b = faces[f, j], faces[f, (j + 1) % 3]
            a_in, b_in = clip[a, 2] >= near, clip[b, 2] >= near
            if a_in:
                cx[n], cy[n], ck[n] = px[a], py[a], key[a]
                n += 1
            if a_in != b_in:
                t = (near - clip[a, 2]) / (clip[b, 2] - clip[a, 2])
                x = clip[a, 0] + t * (clip[b, 0] - clip[a, 0])
                y = clip[a, 1] + t * (clip[b, 1] - clip[a, 1])
                cx[n] = (x / near + 1.0) * 0.5 * width
                cy[n] = (1.0 - y / near) * 0.5 * height
                ck[n] = 1.0 / near
                n += 1
        for j in range(1, n - 1):
            _fill(cx[0], cy[0], ck[0], cx[j], cy[j], ck[j], cx[j + 1], cy[j + 1], ck[j + 1],
                  f, depth, index)


@numba.njit(cache=True, nogil=True)
def _plane_meets(normals: np.ndarray, offsets: np.ndarray, face: int, other: int, row: int, col: int,
                 seen: float, perspective: bool, half_w: float, half_h: float, height: int, width: int,
                 jump: float) -> bool:
    """Whether the plane of `face` passes through the point seen at (row, col), where `other` is seen,
    within what one pixel of surface can account for (more where the surfaces are seen edge-on)."""
    u = (2.0 * (col + 0.5) / width - 1.0) * half_w
    v = (1.0 - 2.0 * (row + 0.5) / height) * half_h
    nx, ny, nz = normals[face, 0], normals[face, 1], normals[face, 2]
    if perspective:
        # Eye-space point at depth w on this pixel's ray: w * (u, v, -1).
        denominator = nx * u + ny * v - nz
        if denominator == 0.0:
            return False
        extended = offsets[face] / denominator
        footprint = 2.0 * half_h / height * seen
        length = math.sqrt(u * u + v * v + 1.0)
        dx, dy, dz = u / length, v / length, -1.0 / length
    else:
        # Eye-space point at depth w: (u, v, -w).
        if nz == 0.0:
            return False
        extended = (nx * u + ny * v - offsets[face]) / nz
        footprint = 2.0 * half_h / height
        dx, dy, dz = 0.0, 0.0, -1.0
    # A surface seen at a grazing angle changes depth by tan(angle) footprints per pixel.
    slope = 0.0
    for f in (face, other):
        c = abs(normals[f, 0] * dx + normals[f, 1] * dy + normals[f, 2] * dz)
        c = min(max(c, 0.05), 1.0)
        slope += math.sqrt(1.0 - c * c) / c
    return abs(extended - seen) <= jump * footprint * (1.0 + slope)


@numba.njit(cache=True, nogil=True)
def feature_lines(face: np.ndarray, depth: np.ndarray, normals: np.ndarray, offsets: np.ndarray,
                  perspective: bool, half_w: float, half_h: float, cos_crease: float, jump: float,
                  mask: np.ndarray) -> None:
    """Mark in `mask` the nearer pixel of every right/down neighbour pair on a feature line.

    A pair is on a line when the pixels see different faces and one sees
    nothing, or their normals differ by more than the crease angle, or either
    face's plane misses the point seen at the other pixel (a depth jump).
    Normals and plane offsets (n . p = d) are in eye space; half_w and half_h
    are the picture's half-size at unit depth (perspective) or in world units (ortho).
    """
    height, width = face.shape
    for row in range(height):
        for col in range(width):
            fa = face[row, col]
            for step in range(2):
                r2, c2 = (row, col + 1) if step == 0 else (row + 1, col)
                if r2 >= height or c2 >= width:
                    continue
                fb = face[r2, c2]
                if fa == fb:
                    continue
                line = fa < 0 or fb < 0
                if not line:
                    dot = (normals[fa, 0] * normals[fb, 0] + normals[fa, 1] * normals[fb, 1]
                           + normals[fa, 2] * normals[fb, 2])
                    line = dot < cos_crease or not (
                        _plane_meets(normals, offsets, fa, fb, r2, c2, depth[r2, c2], perspective,
                                     half_w, half_h, height, width, jump)
                        and _plane_meets(normals, offsets, fb, fa, row, col, depth[row, col], perspective,
                                         half_w, half_h, height, width, jump))
                if line:
                    if depth[r2, c2] < depth[row, col]:
                        mask[r2, c2] = True
                    else:
                        mask[row, col] = True
