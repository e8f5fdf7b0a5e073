"""offset() as OpenSCAD 2021.01 computes it: Clipper 1's algorithm on the 1/65536 integer grid.

Reproducing Clipper 1 (not manifold's Clipper 2) is what gives OpenSCAD's
vertex counts for round joins and its cleaned outlines.
"""

from __future__ import annotations

import math

import numpy as np

from solidgen.errors import GeometryError
from solidgen.geom.shape import Shape
from solidgen.geom.tessellation import cos_degrees, get_fragments_from_r


# OpenSCAD 2021.01's ClipperUtils::CLIPPER_SCALE: 2D coordinates become integers of 1/65536.
CLIPPER_SCALE = float(1 << 16)
_DEF_ARC_TOLERANCE = 0.25  # Clipper's def_arc_tolerance
_MITER_LIMIT = 1000000.0  # OffsetNode's miter_limit
_HI_RANGE = float(0x3FFFFFFFFFFFFFFF)  # ClipperLib's hiRange: the largest integer coordinate it takes


def _clipper_round(v: float) -> int:
    """ClipperLib::Round: half away from zero."""
    return int(v - 0.5) if v < 0 else int(v + 0.5)


def _clipper_paths(shape: Shape) -> list[list[tuple[int, int]]]:
    """The shape's outlines as Clipper's integer paths (fromPolygon2d truncates), cleaned as AddPath does."""
    paths = []
    for outline in shape.polygons():
        q = [(int(x), int(y)) for x, y in np.trunc(outline * CLIPPER_SCALE)]
        while len(q) > 1 and q[-1] == q[0]:
            q.pop()
        path = [q[0]]
        for p in q[1:]:
            if p != path[-1]:
                path.append(p)
        if len(path) >= 3:
            paths.append(path)
    # FixOrientations: if the path holding the lowest point (largest Y, then smallest X) runs
    # clockwise, every path is reversed.
    if paths:
        lowest = min(range(len(paths)), key=lambda i: min((-y, x) for x, y in paths[i]))
        if _path_area(paths[lowest]) < 0:
            paths = [p[::-1] for p in paths]
    return paths


def _path_area(path: list[tuple[int, int]]) -> float:
    a = 0.0
    j = len(path) - 1
    for i in range(len(path)):
        a += (float(path[j][0]) + path[i][0]) * (float(path[j][1]) - path[i][1])
        j = i
    return -a * 0.5


def _offset_path(src: list[tuple[int, int]], delta: float, join: str, step_sin: float,
                 step_cos: float, steps_per_rad: float) -> list[tuple[int, int]]:
    """ClipperOffset::DoOffset for one closed path (OffsetPoint, DoMiter, DoSquare, DoRound)."""
    n = len(src)
    normals = []
    for j in range(n):
        (x1, y1), (x2, y2) = src[j], src[(j + 1) % n]
        dx, dy = float(x2 - x1), float(y2 - y1)
        f = 1.0 / math.sqrt(dx * dx + dy * dy)
        normals.append((dy * f, -(dx * f)))
    miter_lim = 2.0 / (_MITER_LIMIT * _MITER_LIMIT)
    out: list[tuple[int, int]] = []
    R = _clipper_round
    k = n - 1
    for j in range(n):
        sx, sy = src[j]
        (kx, ky), (jx, jy) = normals[k], normals[j]
        sin_a = kx * jy - jx * ky
        if abs(sin_a * delta) < 1.0:
            cos_a = kx * jx + jy * ky
            if cos_a > 0:  # (almost) straight on: one point, and k stays
                out.append((R(sx + kx * delta), R(sy + ky * delta)))
                continue
        elif sin_a > 1.0:
            sin_a = 1.0
        elif sin_a < -1.0:
            sin_a = -1.0
        if sin_a * delta < 0:
            # A concave corner: a loop the final union removes.
            out += [(R(sx + kx * delta), R(sy + ky * delta)), (sx, sy),
                    (R(sx + jx * delta), R(sy + jy * delta))]
        elif join == "miter" and 1 + (jx * kx + jy * ky) >= miter_lim:
            q = delta / (1 + (jx * kx + jy * ky))
            out.append((R(sx + (kx + jx) * q), R(sy + (ky + jy) * q)))
        elif join in ("miter", "square"):
            t = math.tan(math.atan2(sin_a, kx * jx + ky * jy) / 4)
            out += [(R(sx + delta * (kx - ky * t)), R(sy + delta * (ky + kx * t))),
                    (R(sx + delta * (jx + jy * t)), R(sy + delta * (jy - jx * t)))]
        else:
            a = math.atan2(sin_a, kx * jx + ky * jy)
            steps = max(R(steps_per_rad * abs(a)), 1)
            x, y = kx, ky
            for _ in range(steps):
                out.append((R(sx + x * delta), R(sy + y * delta)))
                x, y = x * step_cos - step_sin * y, x * step_sin + y * step_cos
            out.append((R(sx + jx * delta), R(sy + jy * delta)))
        k = j
    return out


def offset(shape: Shape, *, r: float | None = None, delta: float | None = None,
           chamfer: bool = False, fragments: int = 0) -> Shape:
    """Grow (or shrink, when negative) by `r` with round corners or by `delta` with sharp ones.

    This is Clipper 1's ClipperOffset as OpenSCAD 2021.01 drives it, on the same
    1/65536 integer grid: a round corner turning by angle a gets
    round(n * a / 2pi) steps of 2pi/n (at least 1) and then the exact end point,
    where n comes from Clipper's arc tolerance |r| * (1 - cos(180/n)) for the
    `fragments` n of a circle of radius |r| (so n, except that Clipper caps the
    tolerance at |r|/4, which makes n = 3 and 4 into 4.37). `delta` mitres
    (limit 10^6); `chamfer` cuts each corner square at distance `delta`. The
    raw outline's loops go in the positive-winding union, as Clipper's do.
    """
    if shape.is_empty():
        return shape
    amount = float(r) if r is not None else float(delta or 0.0)
    join = "round" if r is not None else ("square" if chamfer else "miter")
    if amount == 0:
        return shape
    scaled = amount * CLIPPER_SCALE
    if abs(scaled) < 1e-20:  # Clipper's NEAR_ZERO(delta): the outlines as they are
        return shape
    lo, hi = shape.bounds()
    if not (max(float(np.abs(lo).max()), float(np.abs(hi).max())) * CLIPPER_SCALE + abs(scaled) < _HI_RANGE):
        # OpenSCAD 2021.01 aborts here (Clipper throws "Coordinate outside allowed range")
        raise GeometryError(f"offset({'r' if r is not None else 'delta'}={amount:g}) reaches outside the range "
                            f"of the 2D kernel (coordinates up to {_HI_RANGE / CLIPPER_SCALE:.3g}); "
                            "use a smaller offset")
    arc_tolerance = 0.0
    if join == "round":
        n = float(fragments if fragments >= 3 else get_fragments_from_r(abs(amount)))
        arc_tolerance = abs(amount) * (1 - cos_degrees(180.0 / n)) * CLIPPER_SCALE
    if arc_tolerance <= 0.0:
        y = _DEF_ARC_TOLERANCE
    elif arc_tolerance > abs(scaled) * _DEF_ARC_TOLERANCE:
        y = abs(scaled) * _DEF_ARC_TOLERANCE
    else:
        y = arc_tolerance
    cosine = 1 - y / abs(scaled)
    # C's acos of a value past -1 (a miter or square join offset by under 1/8 unit) is nan; only a
    # round join uses the steps, and there y <= |scaled| / 4 keeps the value in range
    steps = math.pi / math.acos(cosine) if -1.0 <= cosine <= 1.0 else math.nan
    steps = min(steps, abs(scaled) * math.pi)
    step_sin, step_cos = math.sin(2 * math.pi / steps), math.cos(2 * math.pi / steps)
    if scaled < 0:
        step_sin = -step_sin
    raw = [_offset_path(p, scaled, join, step_sin, step_cos, steps / (2 * math.pi))
           for p in _clipper_paths(shape)]
    outlines = [np.asarray(p, dtype=np.float64) / CLIPPER_SCALE for p in raw if len(p) >= 3]
    united = Shape.from_polygons(outlines, fill_rule="positive")
    # OpenSCAD's toPolygon2d then cleans every outline (CleanPolygon, default distance).
    cleaned = [_clean_polygon(np.rint(p * CLIPPER_SCALE).astype(np.int64).tolist())
               for p in united.polygons()]
    return Shape.from_polygons([np.asarray(p, dtype=np.float64) / CLIPPER_SCALE for p in cleaned if p],
                               fill_rule="positive")


_CLEAN_DIST_SQRD = 1.415 * 1.415  # ClipperLib::CleanPolygon's default distance, squared


def _near_collinear(p1: list[int], p2: list[int], p3: list[int]) -> bool:
    """ClipperLib::SlopesNearCollinear: the middle one of three points within the distance of the line."""
    def dist_sqrd(pt, ln1, ln2):
        a = float(ln1[1] - ln2[1])
        b = float(ln2[0] - ln1[0])
        c = a * pt[0] + b * pt[1] - (a * ln1[0] + b * ln1[1])
        return (c * c) / (a * a + b * b)

    i = 0 if abs(p1[0] - p2[0]) > abs(p1[1] - p2[1]) else 1
    if (p1[i] > p2[i]) == (p1[i] < p3[i]):
        return dist_sqrd(p1, p2, p3) < _CLEAN_DIST_SQRD
    if (p2[i] > p1[i]) == (p2[i] < p3[i]):
        return dist_sqrd(p2, p1, p3) < _CLEAN_DIST_SQRD
    return dist_sqrd(p3, p1, p2) < _CLEAN_DIST_SQRD


def _clean_polygon(path: list[list[int]]) -> list[list[int]]:
    """ClipperLib::CleanPolygon: drop points within sqrt(2) units of a neighbour or of the line
    through their neighbours, walking a ring and stepping back after each removal."""
    n = len(path)
    nxt = [(i + 1) % n for i in range(n)]
    prv = [(i - 1) % n for i in range(n)]
    done = [False] * n
    size = n

    def exclude(i: int) -> int:
        p = prv[i]
        nxt[p], prv[nxt[i]] = nxt[i], p
        done[p] = False
        return p

    def close(a: list[int], b: list[int]) -> bool:
        dx, dy = float(a[0]) - b[0], float(a[1]) - b[1]
        return dx * dx + dy * dy <= _CLEAN_DIST_SQRD

    op = 0
    while not done[op] and nxt[op] != prv[op]:
        if close(path[op], path[prv[op]]):
            op = exclude(op)
            size -= 1
        elif close(path[prv[op]], path[nxt[op]]):
            exclude(nxt[op])
            op = exclude(op)
            size -= 2
        elif _near_collinear(path[prv[op]], path[op], path[nxt[op]]):
            op = exclude(op)
            size -= 1
        else:
            done[op] = True
            op = nxt[op]
    if size < 3:
        return []
    out = []
    for _ in range(size):
        out.append(path[op])
        op = nxt[op]
    return out
