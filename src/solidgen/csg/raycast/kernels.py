"""numba kernels of the ray caster: convex leaves over their exact screen footprints, and the 1D sweep.

Both are ragged loops that numpy cannot express without materializing every
(pixel, leaf) pair and every temporary: `convex_rows` walks each leaf's
projected hull (a sphere's outline) row by row, as a rasterizer walks a triangle, and intersects
only those pixels' rays, in one pass per leaf; `sweep` combines the sorted
endpoints of each (parent, ray) group with running counts.
"""

from __future__ import annotations

import math

import numba
import numpy as np

POLY, SPHERE, FRUSTUM = 0, 1, 2
SIDE, BOTTOM, TOP = 0, 1, 2
UNION, INTERSECTION, DIFFERENCE = 0, 1, 2
_MARGIN = 1.0  # pixels of slack around a projected hull


@numba.njit(cache=True)
def _hull(px: np.ndarray, py: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
    """Convex hull (monotone chain, counter-clockwise in y-down pixels) of up to 8 points."""
    n = px.shape[0]
    order = np.argsort(px * 1e6 + py)
    hx = np.empty(2 * n + 1)
    hy = np.empty(2 * n + 1)
    k = 0
    for sweep in range(2):
        start = k
        for j in range(n):
            i = order[j] if sweep == 0 else order[n - 1 - j]
            while k >= start + 2 and ((hx[k - 1] - hx[k - 2]) * (py[i] - hy[k - 2])
                                      - (hy[k - 1] - hy[k - 2]) * (px[i] - hx[k - 2])) <= 0:
                k -= 1
            hx[k] = px[i]
            hy[k] = py[i]
            k += 1
        k -= 1
    return hx, hy, max(k, 1)


@numba.njit(cache=True)
def _span(hx: np.ndarray, hy: np.ndarray, k: int, y: float) -> tuple[float, float]:
    """x-extent of the convex polygon at height y (lo > hi when the line misses it)."""
    lo, hi = np.inf, -np.inf
    for i in range(k):
        j = (i + 1) % k
        y0, y1 = hy[i], hy[j]
        if (y0 - y) * (y1 - y) <= 0:
            if y0 == y1:
                x = min(hx[i], hx[j])
                lo, hi = min(lo, x), max(hi, max(hx[i], hx[j]))
            else:
                x = hx[i] + (y - y0) * (hx[j] - hx[i]) / (y1 - y0)
                lo, hi = min(lo, x), max(hi, x)
    return lo, hi


@numba.njit(cache=True)
def _outline_span(outline: np.ndarray, vy: float) -> tuple[float, float]:
    """x-extent of a (3, 3) outline conic (rays.sphere_outlines) at screen row offset vy (lo > hi when the
    row misses it, infinite when the conic is no ellipse): the roots of a2 x^2 + 2 a1 x + a0."""
    a2 = outline[0, 0]
    if not a2 < 0:
        return -np.inf, np.inf
    a1 = outline[0, 1] * vy + outline[0, 2]
    a0 = (outline[1, 1] * vy + 2 * outline[1, 2]) * vy + outline[2, 2]
    disc = a1 * a1 - a2 * a0
    if disc < 0:
        return np.inf, -np.inf
    root = math.sqrt(disc)
    return (root - a1) / a2, (-root - a1) / a2


@numba.njit(cache=True)
def _columns(x0: int, x1: int, lo: float, hi: float) -> tuple[int, int]:
    """The columns [c0, c1) of [x0, x1) whose centres lie in [lo, hi] grown by the margin."""
    if not lo <= hi:
        return x0, x0
    c0, c1 = x0, x1
    if lo > -np.inf:
        c0 = max(x0, math.ceil(lo - 0.5 - _MARGIN))
    if hi < np.inf:
        c1 = min(x1, math.floor(hi - 0.5 + _MARGIN) + 1)
    return c0, c1


@numba.njit(cache=True)
def _row_span(hx, hy, k, outline, use_hull, use_outline, x0, x1, row, vy):
    """The columns [c0, c1) of one footprint row: the outline's span, the hull's, or the whole rectangle's."""
    if use_outline:
        lo, hi = _outline_span(outline, vy)
        return _columns(x0, x1, lo, hi)
    if use_hull:
        lo, hi = _span(hx, hy, k, row + 0.5)
        return _columns(x0, x1, lo, hi)
    return x0, x1


@numba.njit(cache=True)
def _sphere(ox, oy, oz, dx, dy, dz, r):
    a = dx * dx + dy * dy + dz * dz
    b = ox * dx + oy * dy + oz * dz
    c = ox * ox + oy * oy + oz * oz - r * r
    disc = b * b - a * c
    if disc <= 0 or a == 0:
        return np.inf, -np.inf, 0, 0
    q = -(b + math.copysign(math.sqrt(disc), b))
    t0, t1 = q / a, c / q if q != 0 else q / a
    if t0 > t1:
        t0, t1 = t1, t0
    return t0, t1, 0, 0


@numba.njit(cache=True)
def _poly(ox, oy, oz, dx, dy, dz, planes, count):
    t0, t1 = -np.inf, np.inf
    f0, f1 = 0, 0
    for p in range(count):
        nx, ny, nz, w = planes[p, 0], planes[p, 1], planes[p, 2], planes[p, 3]
        den = nx * dx + ny * dy + nz * dz
        num = w - (nx * ox + ny * oy + nz * oz)
        if den == 0:
            if num < 0:
                return np.inf, -np.inf, 0, 0
            continue
        t = num / den
        if den < 0:
            if t > t0:
                t0, f0 = t, p
        elif t < t1:
            t1, f1 = t, p
        if t0 > t1:
            return np.inf, -np.inf, 0, 0
    return t0, t1, f0, f1


@numba.njit(cache=True)
def _frustum(ox, oy, oz, dx, dy, dz, z0, z1, r1, r2):
    """One interval of a frustum (radius r1 at z0 to r2 at z1 about Z), from the slab and the cone."""
    k = (r2 - r1) / (z1 - z0)
    ro = r1 + k * (oz - z0)
    rd = k * dz
    a = dx * dx + dy * dy - rd * rd
    b = ox * dx + oy * dy - ro * rd
    c = ox * ox + oy * oy - ro * ro
    if dz == 0:
        if oz < z0 or oz > z1:
            return np.inf, -np.inf, 0, 0
        s0, s1 = -np.inf, np.inf
    else:
        sa, sb = (z0 - oz) / dz, (z1 - oz) / dz
        s0, s1 = min(sa, sb), max(sa, sb)
    enter_cap = BOTTOM if dz > 0 else TOP
    exit_cap = TOP if dz > 0 else BOTTOM
    disc = b * b - a * c
    lo_root, hi_root = np.inf, np.inf
    if disc >= 0:
        q = -(b + math.copysign(math.sqrt(disc), b))
        ra = q / a if a != 0 else (np.inf if q > 0 else -np.inf)
        rb = c / q if q != 0 else np.inf
        lo_root, hi_root = min(ra, rb), max(ra, rb)
    best0, best1, best_len = np.inf, -np.inf, -1.0
    for piece in range(3):
        if piece == 0:
            lo, hi = s0, min(s1, lo_root)
        elif piece == 1:
            lo, hi = max(s0, lo_root), min(s1, hi_root)
        else:
            lo, hi = max(s0, hi_root), s1
        if not hi > lo:
            continue
        if math.isfinite(lo) and math.isfinite(hi):
            mid = 0.5 * (lo + hi)
        elif math.isfinite(lo):
            mid = lo + 1.0
        elif math.isfinite(hi):
            mid = hi - 1.0
        else:
            mid = 0.0
        if (a * mid + 2 * b) * mid + c <= 0:
            length = hi - lo
            if length > best_len:
                best0, best1, best_len = lo, hi, length
    if best_len < 0:
        return np.inf, -np.inf, 0, 0
    return best0, best1, enter_cap if best0 <= s0 else SIDE, exit_cap if best1 >= s1 else SIDE


@numba.njit(cache=True)
def span_count(px, py, hull_ok, outline, round_, rects, sy) -> np.ndarray:
    """Pixels each leaf's footprint covers (an upper bound on its hits)."""
    total = np.zeros(rects.shape[0], np.int64)
    for leaf in range(rects.shape[0]):
        x0, x1, y0, y1 = rects[leaf, 0], rects[leaf, 1], rects[leaf, 2], rects[leaf, 3]
        if x0 >= x1 or y0 >= y1:
            continue
        hx, hy, k = _hull(px[leaf], py[leaf])
        for row in range(y0, y1):
            c0, c1 = _row_span(hx, hy, k, outline[leaf], hull_ok[leaf], round_[leaf], x0, x1, row, sy[row])
            if c1 > c0:
                total[leaf] += c1 - c0
    return total


@numba.njit(cache=True)
def convex_rows(kind, params, planes, plane_count, a_eye, a_right, a_up, a_back, px, py, hull_ok, outline, round_,
                rects, sx, sy, perspective, distance, width, out_pixel, out_leaf, out_t0, out_t1, out_f0, out_f1):
    """Intersect every convex leaf with the rays of its footprint; returns the rows written."""
    k_out = 0
    for leaf in range(rects.shape[0]):
        x0, x1, y0, y1 = rects[leaf, 0], rects[leaf, 1], rects[leaf, 2], rects[leaf, 3]
        if x0 >= x1 or y0 >= y1:
            continue
        hx, hy, k = _hull(px[leaf], py[leaf])
        ex, ey, ez = a_eye[leaf, 0], a_eye[leaf, 1], a_eye[leaf, 2]
        kd = kind[leaf]
        for row in range(y0, y1):
            c0, c1 = _row_span(hx, hy, k, outline[leaf], hull_ok[leaf], round_[leaf], x0, x1, row, sy[row])
            vy = sy[row]
            for col in range(c0, c1):
                vx = sx[col]
                ax = vx * a_right[leaf, 0] + vy * a_up[leaf, 0]
                ay = vx * a_right[leaf, 1] + vy * a_up[leaf, 1]
                az = vx * a_right[leaf, 2] + vy * a_up[leaf, 2]
                if perspective:
                    ox, oy, oz = ex, ey, ez
                    dx, dy, dz = ax - a_back[leaf, 0], ay - a_back[leaf, 1], az - a_back[leaf, 2]
                else:
                    ox, oy, oz = ex + distance * ax, ey + distance * ay, ez + distance * az
                    dx, dy, dz = -a_back[leaf, 0], -a_back[leaf, 1], -a_back[leaf, 2]
                if kd == POLY:
                    t0, t1, f0, f1 = _poly(ox, oy, oz, dx, dy, dz, planes[leaf], plane_count[leaf])
                elif kd == SPHERE:
                    t0, t1, f0, f1 = _sphere(ox, oy, oz, dx, dy, dz, params[leaf, 0])
                else:
                    t0, t1, f0, f1 = _frustum(ox, oy, oz, dx, dy, dz, params[leaf, 0], params[leaf, 1],
                                              params[leaf, 2], params[leaf, 3])
                if t0 < t1:
                    out_pixel[k_out] = row * width + col
                    out_leaf[k_out] = leaf
                    out_t0[k_out], out_t1[k_out] = t0, t1
                    out_f0[k_out], out_f1[k_out] = f0, f1
                    k_out += 1
    return k_out


@numba.njit(cache=True)
def _shell_sort(bt, bs, bd, bf, m):
    """In place by (t, entries first): no allocation, fast for the few dozen endpoints of a ray."""
    gap = 1
    while gap < m // 3:
        gap = 3 * gap + 1
    while gap > 0:
        for i in range(gap, m):
            t, s, d, f = bt[i], bs[i], bd[i], bf[i]
            j = i
            while j >= gap and (bt[j - gap] > t or (bt[j - gap] == t and bd[j - gap] < d)):
                bt[j], bs[j], bd[j], bf[j] = bt[j - gap], bs[j - gap], bd[j - gap], bf[j - gap]
                j -= gap
            bt[j], bs[j], bd[j], bf[j] = t, s, d, f
        gap //= 3


@numba.njit(cache=True)
def sweep(order, keys, t0, t1, s0, s1, owner, parent, is_first, op_code, op_arity, eps,
          out_key, out_t0, out_t1, out_s0, out_s1):
    """Combine rows taken in `order`, which groups them by key (parent * n_rays + ray); returns the
    intervals written.

    In each group the endpoints are taken in order of t (entries before exits at equal t):
    union is inside where any child is, intersection where all `arity` are, difference
    where the first child is and no other; pieces no longer than eps are dropped.
    """
    n = order.shape[0]
    k_out = 0
    start = 0
    bt = np.empty(64)
    bs = np.empty(64, np.int64)
    bd = np.empty(64, np.int64)
    bf = np.empty(64, np.bool_)
    while start < n:
        end = start + 1
        group_key = keys[order[start]]
        while end < n and keys[order[end]] == group_key:
            end += 1
        half = end - start
        m = 2 * half
        if m > bt.shape[0]:
            bt = np.empty(2 * m)
            bs = np.empty(2 * m, np.int64)
            bd = np.empty(2 * m, np.int64)
            bf = np.empty(2 * m, np.bool_)
        for i in range(start, end):
            j = i - start
            r = order[i]
            f = is_first[owner[r]]
            bt[j], bs[j], bd[j], bf[j] = t0[r], s0[r], 1, f
            bt[half + j], bs[half + j], bd[half + j], bf[half + j] = t1[r], s1[r], -1, f
        up = parent[owner[order[start]]]
        code = op_code[up]
        need = op_arity[up]
        _shell_sort(bt, bs, bd, bf, m)
        count_first = 0
        count_rest = 0
        inside = False
        open_t, open_s = 0.0, 0
        for k in range(m):
            if bf[k]:
                count_first += bd[k]
            else:
                count_rest += bd[k]
            if code == UNION:
                now = count_first + count_rest > 0
            elif code == INTERSECTION:
                now = count_first + count_rest == need
            else:
                now = count_first > 0 and count_rest == 0
            if now and not inside:
                open_t, open_s = bt[k], bs[k]
            elif inside and not now and bt[k] - open_t > eps:
                out_key[k_out] = group_key
                out_t0[k_out], out_t1[k_out] = open_t, bt[k]
                out_s0[k_out], out_s1[k_out] = open_s, bs[k]
                k_out += 1
            inside = now
        start = end
    return k_out


@numba.njit(cache=True)
def light(pixels, normals, base, view, sx, sy, perspective, width, key_light, fill_light, ambient, key, fill,
          specular, shininess, out):
    """The renderer's lighting per pixel: ambient + key + fill (capped at 1) times the colour, plus specular."""
    for i in range(pixels.shape[0]):
        p = pixels[i]
        wx, wy, wz = normals[i, 0], normals[i, 1], normals[i, 2]
        nx = view[0, 0] * wx + view[0, 1] * wy + view[0, 2] * wz
        ny = view[1, 0] * wx + view[1, 1] * wy + view[1, 2] * wz
        nz = view[2, 0] * wx + view[2, 1] * wy + view[2, 2] * wz
        if perspective:
            ex, ey, ez = -sx[p % width], -sy[p // width], 1.0
            length = math.sqrt(ex * ex + ey * ey + 1.0)
            ex, ey, ez = ex / length, ey / length, ez / length
        else:
            ex, ey, ez = 0.0, 0.0, 1.0
        diffuse = ambient + key * max(nx * key_light[0] + ny * key_light[1] + nz * key_light[2], 0.0) \
            + fill * max(nx * fill_light[0] + ny * fill_light[1] + nz * fill_light[2], 0.0)
        diffuse = min(diffuse, 1.0)
        hx, hy, hz = key_light[0] + ex, key_light[1] + ey, key_light[2] + ez
        length = math.sqrt(hx * hx + hy * hy + hz * hz)
        spec = specular * max((nx * hx + ny * hy + nz * hz) / length, 0.0) ** shininess
        for c in range(3):
            out[i, c] = min(max(base[i, c] * diffuse + spec, 0.0), 1.0)
