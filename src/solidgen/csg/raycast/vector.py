"""Vectorized numpy twins of the numba kernels, so a preview of analytic primitives never loads numba.

Importing numba and initialising its compiler target costs about half a
second of a short process, more than the whole ray cast of a typical model.
These functions compute exactly what `kernels` computes, with the same
floating-point expressions in the same order, so both give the same
hits to the bit (only `light` works in float32, within an 8-bit level of the
kernel's colours); the numba ones stay for mesh leaves (the BVH walk) and for
very large casts, where their lower per-row cost pays for the start-up. The
normals of convex leaves are computed here for both engines.
"""

from __future__ import annotations

import numpy as np

POLY, SPHERE, FRUSTUM = 0, 1, 2
SIDE, BOTTOM, TOP = 0, 1, 2
UNION, INTERSECTION, DIFFERENCE = 0, 1, 2
_MARGIN = 1.0  # pixels of slack around a projected hull, as in kernels
# Rays per batch: the dozens of temporaries of a batch stay in cache and in memory malloc reuses
# (one pass over a million rays would fault in fresh pages for each of them).
CHUNK = 1 << 16
_PAIRS = np.array([(i, j) for i in range(8) for j in range(i, 8)], np.int64)  # with i == j: single points


def _distinct(values: np.ndarray, size: int) -> np.ndarray:
    """The sorted distinct values of small non-negative ints (np.unique would import numpy.ma, ~10 ms)."""
    return np.flatnonzero(np.bincount(values, minlength=size))


def _lesser(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Python's min(a, b) elementwise (a unless b < a), which is what the numba kernels compute."""
    return np.where(b < a, b, a)


def _greater(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.where(b > a, b, a)


def footprint_spans(px: np.ndarray, py: np.ndarray, exact: np.ndarray, outline: np.ndarray, round_: np.ndarray,
                    rects: np.ndarray, sy: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per (leaf, pixel row) the columns [c0, c1) to cast: each leaf's rectangle, narrowed row by row
    (plus a pixel of slack) to its outline conic where `round_`, else to its corners' projected hull
    where that hull bounds the box.

    The hull's cross-section at a row is spanned by the segments between pairs of its points
    that cross the row, so no hull is built. Returns (leaf, row, c0, c1) of the non-empty spans.
    """
    heights = np.maximum(rects[:, 3] - rects[:, 2], 0) * (rects[:, 1] > rects[:, 0])
    leaf = np.repeat(np.arange(len(rects)), heights)
    if len(leaf) == 0:
        empty = np.zeros(0, np.int64)
        return empty, empty, empty, empty
    starts = np.cumsum(heights) - heights
    row = rects[leaf, 2] + np.arange(len(leaf)) - starts[leaf]
    c0, c1 = rects[leaf, 0].copy(), rects[leaf, 1].copy()
    for narrowed, span in ((exact & ~round_, _hull_span), (round_, _outline_span)):
        at = np.flatnonzero(narrowed[leaf])
        if len(at) == 0:
            continue
        who = leaf[at]
        lo, hi = span(px, py, outline, who, row[at] + 0.5, sy[row[at]])
        with np.errstate(invalid="ignore"):
            span_lo = np.ceil(lo - 0.5 - _MARGIN)
            span_hi = np.floor(hi - 0.5 + _MARGIN) + 1
        missed = ~(lo <= hi)
        c0[at] = np.where(missed, c1[at], np.maximum(c0[at], np.where(missed, 0, span_lo)))
        c1[at] = np.where(missed, c1[at], np.minimum(c1[at], np.where(missed, 0, span_hi)))
    keep = c1 > c0
    return leaf[keep], row[keep], c0[keep], c1[keep]


def _hull_span(px, py, outline, who, y, vy):
    """x-extent (lo > hi: none) of the corners' hull of leaves `who` at pixel heights y."""
    y = y[:, None]
    xa, xb = px[who][:, _PAIRS[:, 0]], px[who][:, _PAIRS[:, 1]]
    ya, yb = py[who][:, _PAIRS[:, 0]], py[who][:, _PAIRS[:, 1]]
    crosses = (ya - y) * (yb - y) <= 0
    flat = ya == yb
    with np.errstate(divide="ignore", invalid="ignore"):
        x = xa + (y - ya) * (xb - xa) / np.where(flat, 1.0, yb - ya)
    lo = np.where(crosses, np.where(flat, np.minimum(xa, xb), x), np.inf).min(axis=1)
    hi = np.where(crosses, np.where(flat, np.maximum(xa, xb), x), -np.inf).max(axis=1)
    return lo, hi


def _outline_span(px, py, outline, who, y, vy):
    """x-extent (lo > hi: none; infinite where the conic is no ellipse) of the outline conics of
    leaves `who` at screen row offsets vy: the roots of a2 x^2 + 2 a1 x + a0 = 0 (kernels._outline_span)."""
    c = outline[who]
    a2 = c[:, 0, 0]
    a1 = c[:, 0, 1] * vy + c[:, 0, 2]
    a0 = (c[:, 1, 1] * vy + 2 * c[:, 1, 2]) * vy + c[:, 2, 2]
    ellipse = a2 < 0
    disc = a1 * a1 - a2 * a0
    root = np.sqrt(np.where(ellipse & (disc >= 0), disc, 0.0))
    safe = np.where(ellipse, a2, -1.0)
    lo = np.where(ellipse, np.where(disc >= 0, (root - a1) / safe, np.inf), -np.inf)
    hi = np.where(ellipse, np.where(disc >= 0, (-root - a1) / safe, -np.inf), np.inf)
    return lo, hi


def _poly(ox, oy, oz, dx, dy, dz, planes, plane_count, lf):
    """kernels._poly over arrays; `planes` (L, P, 4) and `plane_count` (L,) of the leaves, `lf` each ray's."""
    n = len(ox)
    t0, t1 = np.full(n, -np.inf), np.full(n, np.inf)
    f0, f1 = np.zeros(n, np.int64), np.zeros(n, np.int64)
    dead = np.zeros(n, bool)
    used = _distinct(lf, len(plane_count))
    count = plane_count[lf] if plane_count[used].min() != plane_count[used].max() else None
    for p in range(int(plane_count[used].max())):
        live = True if count is None else p < count
        nx, ny, nz, w = (np.ascontiguousarray(planes[:, p, c])[lf] for c in range(4))
        den = nx * dx + ny * dy + nz * dz
        num = w - (nx * ox + ny * oy + nz * oz)
        parallel = den == 0
        dead |= live & parallel & (num < 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = num / den
        enter = live & ~parallel & (den < 0) & (t > t0)
        leave = live & ~parallel & (den > 0) & (t < t1)
        t0, f0 = np.where(enter, t, t0), np.where(enter, p, f0)
        t1, f1 = np.where(leave, t, t1), np.where(leave, p, f1)
    hit = ~dead & (t0 < t1)  # once t0 > t1 it stays so: the kernel's early exit changes nothing
    return hit, t0, t1, f0, f1


BOX = 3  # a POLY leaf whose planes are a box's: -x, -y, -z, +x, +y, +z (scene._box_planes)
_BOX_NORMALS = np.vstack([-np.eye(3), np.eye(3)])


def _box_kinds(kind: np.ndarray, planes: np.ndarray, plane_count: np.ndarray) -> np.ndarray:
    """`kind` with the POLY leaves whose planes are an axis-aligned box's marked BOX."""
    if planes.shape[1] < 6:
        return kind
    boxes = (kind == POLY) & (plane_count == 6) & (planes[:, :6, :3] == _BOX_NORMALS).all(axis=(1, 2))
    return np.where(boxes, BOX, kind)


def _box(ox, oy, oz, dx, dy, dz, lo, hi):
    """_poly for boxes [lo, hi] (three (n,) arrays each), with the very values _poly gives: plane a's
    num and den are o - lo and -d exactly (the other terms are zeros), plane a + 3's hi - o and d; the
    entry is the latest entering plane, the lowest index winning a tie, as _poly's strict > keeps it."""
    n = len(ox)
    dead = np.zeros(n, bool)
    enter, leave = [], []
    with np.errstate(divide="ignore", invalid="ignore"):
        for a, (o, d) in enumerate(((ox, dx), (oy, dy), (oz, dz))):
            below, above = o - lo[a], hi[a] - o
            near, far = below / -d, above / d
            dead |= (d == 0) & ((below < 0) | (above < 0))
            up, down = d > 0, d < 0
            enter.append((np.where(up, near, np.where(down, far, -np.inf)), np.where(up, a, a + 3)))
            leave.append((np.where(down, near, np.where(up, far, np.inf)), np.where(down, a, a + 3)))
    t0 = np.maximum(np.maximum(enter[0][0], enter[1][0]), enter[2][0])
    t1 = np.minimum(np.minimum(leave[0][0], leave[1][0]), leave[2][0])
    f0 = np.where(t0 > -np.inf, _first_plane(enter, t0), 0)
    f1 = np.where(t1 < np.inf, _first_plane(leave, t1), 0)
    return ~dead & (t0 < t1), t0, t1, f0, f1


def _first_plane(candidates: list, best: np.ndarray) -> np.ndarray:
    """The lowest plane index among the (t, plane) candidates of the three axes whose t is `best`."""
    (tx, fx), (ty, fy), (tz, fz) = candidates
    return np.minimum(np.minimum(np.where(tx == best, fx, 6), np.where(ty == best, fy, 6)),
                      np.where(tz == best, fz, 6))


def _sphere(ox, oy, oz, dx, dy, dz, r):
    a = dx * dx + dy * dy + dz * dz
    b = ox * dx + oy * dy + oz * dz
    c = ox * ox + oy * oy + oz * oz - r * r
    disc = b * b - a * c
    hit = ~((disc <= 0) | (a == 0))
    with np.errstate(divide="ignore", invalid="ignore"):
        q = -(b + np.copysign(np.sqrt(np.where(hit, disc, 0.0)), b))
        t0 = q / a
        t1 = np.where(q != 0, c / q, q / a)
    swap = t0 > t1
    t0, t1 = np.where(swap, t1, t0), np.where(swap, t0, t1)
    zero = np.zeros(len(ox), np.int64)
    return hit & (t0 < t1), t0, t1, zero, zero


def _frustum(ox, oy, oz, dx, dy, dz, z0, z1, r1, r2):
    """kernels._frustum over arrays: the slab, the cone's roots, and the longest inside piece of three."""
    n = len(ox)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        k = (r2 - r1) / (z1 - z0)
        ro = r1 + k * (oz - z0)
        rd = k * dz
        a = dx * dx + dy * dy - rd * rd
        b = ox * dx + oy * dy - ro * rd
        c = ox * ox + oy * oy - ro * ro
        flat = dz == 0
        outside = flat & ((oz < z0) | (oz > z1))
        sa, sb = (z0 - oz) / dz, (z1 - oz) / dz
        s0 = np.where(flat, -np.inf, _lesser(sa, sb))
        s1 = np.where(flat, np.inf, _greater(sa, sb))
        enter_cap = np.where(dz > 0, BOTTOM, TOP)
        exit_cap = np.where(dz > 0, TOP, BOTTOM)
        disc = b * b - a * c
        real = disc >= 0
        q = -(b + np.copysign(np.sqrt(np.where(real, disc, 0.0)), b))
        ra = np.where(a != 0, q / a, np.where(q > 0, np.inf, -np.inf))
        rb = np.where(q != 0, c / q, np.inf)
        lo_root = np.where(real, _lesser(ra, rb), np.inf)
        hi_root = np.where(real, _greater(ra, rb), np.inf)
        best0, best1, best_len = np.full(n, np.inf), np.full(n, -np.inf), np.full(n, -1.0)
        for piece in range(3):
            if piece == 0:
                lo, hi = s0, _lesser(s1, lo_root)
            elif piece == 1:
                lo, hi = _greater(s0, lo_root), _lesser(s1, hi_root)
            else:
                lo, hi = _greater(s0, hi_root), s1
            fin_lo, fin_hi = np.isfinite(lo), np.isfinite(hi)
            mid = np.where(fin_lo & fin_hi, 0.5 * (lo + hi),
                           np.where(fin_lo, lo + 1.0, np.where(fin_hi, hi - 1.0, 0.0)))
            length = hi - lo
            better = (hi > lo) & ((a * mid + 2 * b) * mid + c <= 0) & (length > best_len)
            best0, best1 = np.where(better, lo, best0), np.where(better, hi, best1)
            best_len = np.where(better, length, best_len)
    hit = ~outside & (best_len >= 0) & (best0 < best1)
    f0 = np.where(best0 <= s0, enter_cap, SIDE)
    f1 = np.where(best1 >= s1, exit_cap, SIDE)
    return hit, best0, best1, f0, f1


def convex_rows(kind, params, planes, plane_count, a_eye, a_right, a_up, a_back, px, py, hull_ok, outline,
                round_, rects, sx, sy, perspective, distance, width):
    """kernels.convex_rows over arrays: (pixel, leaf, t0, t1, f0, f1) of every hit, leaf by leaf and
    row-major within a leaf, as the kernel writes them."""
    leaf, row, c0, c1 = footprint_spans(px, py, hull_ok, outline, round_, rects, sy)
    sizes = c1 - c0
    who = np.repeat(leaf, sizes)
    starts = np.cumsum(sizes) - sizes
    col = np.repeat(c0 - starts, sizes) + np.arange(len(who))
    rows = np.repeat(row, sizes)
    frames = LeafFrames(kind, params, planes, plane_count, a_eye, a_right, a_up, a_back, perspective, distance)
    parts = []
    for start in range(0, len(who), CHUNK):
        part = slice(start, start + CHUNK)
        hit, t0, t1, f0, f1 = frames.intervals(who[part], sx[col[part]], sy[rows[part]])
        keep = np.flatnonzero(hit)
        parts.append(((rows[part] * width + col[part])[keep], who[part][keep], t0[keep], t1[keep], f0[keep],
                      f1[keep]))
    if not parts:
        empty = np.zeros(0, np.int64)
        return empty, empty, np.zeros(0), np.zeros(0), empty, empty
    return tuple(np.concatenate(column) for column in zip(*parts))


CONVEX_KINDS = {"poly": POLY, "sphere": SPHERE, "frustum": FRUSTUM}


def leaf_frames(leaves: list, rays) -> LeafFrames:
    """The LeafFrames of convex scene leaves (kinds in CONVEX_KINDS) seen by `rays`."""
    kind = np.array([CONVEX_KINDS[lf.kind] for lf in leaves], np.int64)
    params = np.zeros((len(leaves), 4))
    width = max([len(lf.params) for lf in leaves if lf.kind == "poly"], default=1)
    planes = np.zeros((len(leaves), width, 4))
    plane_count = np.zeros(len(leaves), np.int64)
    for i, lf in enumerate(leaves):
        if lf.kind == "poly":
            planes[i, :len(lf.params)] = lf.params
            plane_count[i] = len(lf.params)
        else:
            params[i, :len(lf.params)] = lf.params
    inverse = np.stack([lf.inverse for lf in leaves])
    linear = inverse[:, :3, :3]
    eye, right, up, back = rays.frame()
    return LeafFrames(kind, params, planes, plane_count, linear @ eye + inverse[:, :3, 3], linear @ right,
                      linear @ up, linear @ back, rays.camera.is_perspective, rays.camera.distance)


class LeafFrames:
    """Convex leaves with the camera frame taken into each leaf's local frame, to intersect any
    (leaf, pixel) pairs: the arithmetic of kernels.convex_rows, so the same t to the last bit."""

    def __init__(self, kind, params, planes, plane_count, a_eye, a_right, a_up, a_back, perspective, distance):
        self.kind, self.params, self.planes, self.plane_count = kind, params, planes, plane_count
        self.code = _box_kinds(kind, planes, plane_count)
        if (self.code == BOX).any():  # box bounds as contiguous columns (lo: -d of planes 0-2, hi: d of 3-5)
            self.box_lo = [np.ascontiguousarray(-planes[:, a, 3]) for a in range(3)]
            self.box_hi = [np.ascontiguousarray(planes[:, a + 3, 3]) for a in range(3)]
        self.frames = (a_eye, a_right, a_up, a_back)
        self.columns = [np.ascontiguousarray(params[:, i]) for i in range(params.shape[1])]
        # Columns kept contiguous: a 1D gather is much faster than a 2D one.
        self.eye, self.right, self.up, self.back = (
            [np.ascontiguousarray(frame[:, axis]) for axis in range(3)] for frame in (a_eye, a_right, a_up, a_back))
        self.perspective, self.distance = perspective, distance

    def intervals(self, who: np.ndarray, vx: np.ndarray, vy: np.ndarray):
        """(hit, t0, t1, f0, f1) of leaf `who[i]` along the ray at screen offsets (vx[i], vy[i])."""
        right, up, back = self.right, self.up, self.back
        # One leaf (a plate, a sponge): its numbers as they are, not gathered for every ray.
        one = len(self.kind) == 1
        at = (lambda column: column[0]) if one else (lambda column: column[who])
        ax = vx * at(right[0]) + vy * at(up[0])
        ay = vx * at(right[1]) + vy * at(up[1])
        az = vx * at(right[2]) + vy * at(up[2])
        ex, ey, ez = (self.eye[i][who] for i in range(3))
        if self.perspective:
            ox, oy, oz = ex, ey, ez
            dx, dy, dz = ax - at(back[0]), ay - at(back[1]), az - at(back[2])
        else:
            distance = self.distance
            ox, oy, oz = ex + distance * ax, ey + distance * ay, ez + distance * az
            dx, dy, dz = -back[0][who], -back[1][who], -back[2][who]
        n = len(who)
        code = self.code[who]
        if n > 0 and code.min() == code.max():  # one kind: no split, no copies
            return self._kind(int(code[0]), who, (ox, oy, oz, dx, dy, dz), one)
        hit = np.zeros(n, bool)
        t0, t1 = np.zeros(n), np.zeros(n)
        f0, f1 = np.zeros(n, np.int64), np.zeros(n, np.int64)
        for value in (POLY, SPHERE, FRUSTUM, BOX):
            m = np.flatnonzero(code == value)
            if len(m) == 0:
                continue
            ray = (ox[m], oy[m], oz[m], dx[m], dy[m], dz[m])
            hit[m], t0[m], t1[m], f0[m], f1[m] = self._kind(value, who[m], ray, one)
        return hit, t0, t1, f0, f1

    def _kind(self, value: int, lf: np.ndarray, ray: tuple, one: bool):
        """(hit, t0, t1, f0, f1) of rays (local origins and directions) through leaves `lf`, all of kind `value`."""
        if value == POLY:
            return _poly(*ray, self.planes, self.plane_count, lf)
        params = self.columns
        if value == SPHERE:
            return _sphere(*ray, params[0][lf])
        if value == BOX:
            ends = [column[0] if one else column[lf] for column in (*self.box_lo, *self.box_hi)]
            return _box(*ray, ends[:3], ends[3:])
        return _frustum(*ray, params[0][lf], params[1][lf], params[2][lf], params[3][lf])


def sweep(key, t0, t1, s0, s1, owner, parent, is_first, op_code, op_arity, eps):
    """kernels.sweep over arrays: per (parent, ray) group, the endpoints in order of t (entries first
    at equal t) with running inside counts; returns (key, t0, t1, s0, s1) of the pieces, by key then t.

    Each group's entries and exits cancel, so the running sums need no reset between groups, and
    a group ends outside, so the state before its first endpoint is "outside" without a mask.
    """
    n = len(key)
    keys = np.concatenate([key, key])
    t = np.concatenate([t0, t1])
    exits = np.concatenate([np.zeros(n, np.int8), np.ones(n, np.int8)])
    order = np.lexsort((exits, t, keys))
    own = np.concatenate([owner, owner])[order]
    step = np.where(exits[order] == 0, 1, -1)
    first = is_first[own]
    count_first = np.cumsum(np.where(first, step, 0))
    count_rest = np.cumsum(np.where(first, 0, step))
    up = parent[own]
    code = op_code[up]
    total = count_first + count_rest
    now = np.where(code == UNION, total > 0,
                   np.where(code == INTERSECTION, total == op_arity[up], (count_first > 0) & (count_rest == 0)))
    before = np.concatenate([[False], now[:-1]])
    opens = np.flatnonzero(now & ~before)
    closes = np.flatnonzero(before & ~now)
    ts = t[order]
    keep = ts[closes] - ts[opens] > eps
    opens, closes = opens[keep], closes[keep]
    s = np.concatenate([s0, s1])[order]
    return keys[order][opens], ts[opens], ts[closes], s[opens], s[closes]


def _world_normals(m: np.ndarray, nx: np.ndarray, ny: np.ndarray, nz: np.ndarray):
    """Local normals taken to the world by the inverse transpose (m is world-to-local), made unit."""
    wx = m[..., 0, 0] * nx + m[..., 1, 0] * ny + m[..., 2, 0] * nz
    wy = m[..., 0, 1] * nx + m[..., 1, 1] * ny + m[..., 2, 1] * nz
    wz = m[..., 0, 2] * nx + m[..., 1, 2] * ny + m[..., 2, 2] * nz
    length = np.sqrt(wx * wx + wy * wy + wz * wz)
    safe = np.where(length > 0, length, 1.0)
    return wx / safe, wy / safe, wz / safe


def _frustum_normals(part, lf, f, t, params, m, eye, right, up, dx, dy, dz, vx, vy, perspective, distance):
    """World unit normals (unflipped) of frustum hits (`part` indexes the hits): the side's gradient at
    the local hit point, or the cap's axis."""
    cx, cy, cz = dx[part], dy[part], dz[part]
    if perspective:
        x, y, z = eye[0] + t * cx, eye[1] + t * cy, eye[2] + t * cz
    else:
        ux, uy = vx[part], vy[part]
        x = eye[0] + distance * (ux * right[0] + uy * up[0]) + t * cx
        y = eye[1] + distance * (ux * right[1] + uy * up[1]) + t * cy
        z = eye[2] + distance * (ux * right[2] + uy * up[2]) + t * cz
    g = [[column[lf] for column in row] for row in m]
    lx = g[0][0] * x + g[0][1] * y + g[0][2] * z + g[0][3]
    ly = g[1][0] * x + g[1][1] * y + g[1][2] * z + g[1][3]
    lz = g[2][0] * x + g[2][1] * y + g[2][2] * z + g[2][3]
    z0, z1, r1, r2 = (np.ascontiguousarray(params[:, i])[lf] for i in range(4))
    with np.errstate(divide="ignore", invalid="ignore"):
        k = (r2 - r1) / (z1 - z0)
        side_z = -(r1 + k * (lz - z0)) * k
    side = f == SIDE
    nx = np.where(side, lx, 0.0)
    ny = np.where(side, ly, 0.0)
    nz = np.where(side, side_z, np.where(f == TOP, 1.0, -1.0))
    wx = g[0][0] * nx + g[1][0] * ny + g[2][0] * nz
    wy = g[0][1] * nx + g[1][1] * ny + g[2][1] * nz
    wz = g[0][2] * nx + g[1][2] * ny + g[2][2] * nz
    length = np.sqrt(wx * wx + wy * wy + wz * wz)
    safe = np.where(length > 0, length, 1.0)
    return wx / safe, wy / safe, wz / safe


def convex_normals(pixels, leaf, face, depth, kind, params, planes, inverse, eye, right, up, back, sx, sy,
                   perspective, distance, width):
    """(n, 3) world unit normals at the hits of convex leaves, facing the viewer (for both engines).

    A half-space leaf's normal depends only on its face, so those come from a small table of every
    (leaf, face) normal; spheres and frusta are evaluated at their hit points.
    """
    n = len(pixels)
    vx, vy = sx[pixels % width], sy[pixels // width]
    if perspective:
        dx = vx * right[0] + vy * up[0] - back[0]
        dy = vx * right[1] + vy * up[1] - back[1]
        dz = vx * right[2] + vy * up[2] - back[2]
    else:
        dx, dy, dz = (np.full(n, -back[i]) for i in range(3))
    wx, wy, wz = np.empty(n), np.empty(n), np.empty(n)
    kd = kind[leaf]
    flat = np.flatnonzero(kd == POLY)
    if len(flat):
        used = _distinct(leaf[flat], len(kind))
        table = _world_normals(inverse[used][:, None], planes[used, :, 0], planes[used, :, 1], planes[used, :, 2])
        row = np.searchsorted(used, leaf[flat])
        wx[flat], wy[flat], wz[flat] = (axis[row, face[flat]] for axis in table)
    round_ = np.flatnonzero(kd == SPHERE)
    if len(round_):
        table = _sphere_table(inverse, eye, right, up, back)
        for start in range(0, len(round_), CHUNK):
            part = round_[start:start + CHUNK]
            wx[part], wy[part], wz[part] = _sphere_normals(part, leaf[part], depth[part], table, vx, vy, perspective,
                                                           distance)
    curved = np.flatnonzero(kd == FRUSTUM)
    if len(curved):
        # Only the 12 entries of the inverse that are used, gathered from contiguous columns.
        m = [[np.ascontiguousarray(inverse[:, r, c]) for c in range(4)] for r in range(3)]
        for start in range(0, len(curved), CHUNK):
            part = curved[start:start + CHUNK]
            wx[part], wy[part], wz[part] = _frustum_normals(
                part, leaf[part], face[part], depth[part], params, m, eye, right, up, dx, dy, dz, vx, vy,
                perspective, distance)
    flip = np.where(wx * dx + wy * dy + wz * dz > 0, -1.0, 1.0)
    return np.column_stack([wx * flip, wy * flip, wz * flip])


def _sphere_table(inverse, eye, right, up, back) -> list[list[np.ndarray]]:
    """Per sphere leaf, the world normal at depth t along the ray at screen offsets (vx, vy) as
    k0 + t (vx k1 + vy k2 - k3) (perspective) or k0 + distance (vx k1 + vy k2) - t k3 (ortho): the local
    hit point (the local gradient) taken back by the inverse transpose, M^T (M x + m), with x the ray's
    point, folded into four vectors per leaf. Returns [k0, k1, k2, k3], each three contiguous columns."""
    linear, offset = inverse[:, :3, :3], inverse[:, :3, 3]
    back_to_world = linear.transpose(0, 2, 1)
    local = (linear @ eye + offset, linear @ right, linear @ up, linear @ back)
    return [[np.ascontiguousarray(k[:, axis]) for axis in range(3)]
            for k in (np.einsum("lij,lj->li", back_to_world, v) for v in local)]


def _sphere_normals(part, lf, t, table, vx, vy, perspective, distance):
    """World unit normals (unflipped) of sphere hits (`part` indexes the hits, `lf` their leaves)."""
    ux, uy = vx[part], vy[part]
    w = []
    for axis in range(3):
        k0, k1, k2, k3 = (k[axis][lf] for k in table)
        w.append(k0 + t * (ux * k1 + uy * k2 - k3) if perspective else k0 + distance * (ux * k1 + uy * k2) - t * k3)
    wx, wy, wz = w
    length = np.sqrt(wx * wx + wy * wy + wz * wz)
    scale = 1.0 / np.where(length > 0, length, 1.0)
    return wx * scale, wy * scale, wz * scale


def light(pixels, normals, base, view, sx, sy, perspective, width, key_light, fill_light, ambient, key, fill,
          specular, shininess):
    """kernels.light over arrays: (n, 3) float32 lit RGB in [0, 1] (float32: a picture of 8-bit colours
    needs no more, and each pass over the pixels moves half the bytes)."""
    f32 = np.float32
    wx, wy, wz = (normals[:, axis].astype(f32) for axis in range(3))
    v = [[float(value) for value in row] for row in view[:3, :3]]
    nx = v[0][0] * wx + v[0][1] * wy + v[0][2] * wz
    ny = v[1][0] * wx + v[1][1] * wy + v[1][2] * wz
    nz = v[2][0] * wx + v[2][1] * wy + v[2][2] * wz
    kx, ky, kz = (float(value) for value in key_light)
    fx, fy, fz = (float(value) for value in fill_light)
    if perspective:
        row = pixels // width
        ex, ey = -sx.astype(f32)[pixels - row * width], -sy.astype(f32)[row]
        scale = 1.0 / np.sqrt(ex * ex + ey * ey + 1.0)
        ex, ey, ez = ex * scale, ey * scale, scale
    else:
        ex, ey, ez = 0.0, 0.0, 1.0
    diffuse = float(ambient) + float(key) * np.maximum(nx * kx + ny * ky + nz * kz, 0.0) \
        + float(fill) * np.maximum(nx * fx + ny * fy + nz * fz, 0.0)
    diffuse = np.minimum(diffuse, 1.0)
    hx, hy, hz = kx + ex, ky + ey, kz + ez
    length = np.sqrt(hx * hx + hy * hy + hz * hz)
    spec = float(specular) * _power(np.maximum((nx * hx + ny * hy + nz * hz) / length, 0.0), float(shininess))
    return np.minimum(np.maximum(base.astype(f32) * diffuse[:, None] + spec[:, None], 0.0), 1.0)


def _power(x: np.ndarray, exponent: float) -> np.ndarray:
    """x ** exponent, by repeated squaring where the exponent is a small whole number (a tenth of pow's time
    for the renderer's shininess of 32)."""
    if exponent != int(exponent) or not 0 < exponent <= 256:
        return x ** exponent
    bits = int(exponent)
    result, square = None, x
    while bits:
        if bits & 1:
            result = square if result is None else result * square
        bits >>= 1
        if bits:
            square = square * square
    return result
