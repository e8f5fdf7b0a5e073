"""Strokes of open SVG paths as Clipper's open-path offset draws them, which is what OpenSCAD 2021.01 uses.

The outline runs out along one side, round the end cap, back along the other
side and round the start cap, with Clipper's joins at every vertex (mitre,
square or round, arcs with its step rule: user units x 10000, arc tolerance
0.25); it is then filled by the positive rule, as Clipper unites it.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["circle_steps", "stroke_outline"]

_CLIPPER_SCALE = 10000.0
_ARC_TOLERANCE = 0.25
_MITER_LIMIT = 2.0


def circle_steps(radius: float) -> float:
    """Steps Clipper uses for a full round of `radius` user units."""
    delta = abs(radius) * _CLIPPER_SCALE
    if delta <= _ARC_TOLERANCE:
        return 4.0
    return math.pi / math.acos(1.0 - _ARC_TOLERANCE / delta)


class _Offsetter:
    """ClipperOffset's OffsetPoint, DoSquare, DoMiter and DoRound for one open path."""

    def __init__(self, pts: np.ndarray, delta: float, join: str) -> None:
        self.pts, self.delta, self.join = pts, delta, join
        self.out: list[tuple[float, float]] = []
        steps = circle_steps(delta)
        self.steps_per_rad = steps / (2 * math.pi)
        self.sin, self.cos = math.sin(2 * math.pi / steps), math.cos(2 * math.pi / steps)
        self.sin_a = 0.0

    def add(self, p: np.ndarray, v: np.ndarray, scale: float = 1.0) -> None:
        self.out.append((p[0] + v[0] * scale, p[1] + v[1] * scale))

    def square(self, p: np.ndarray, nk: np.ndarray, nj: np.ndarray) -> None:
        dx = math.tan(math.atan2(self.sin_a, float(nk @ nj)) / 4.0)
        self.add(p, np.array([nk[0] - nk[1] * dx, nk[1] + nk[0] * dx]), self.delta)
        self.add(p, np.array([nj[0] + nj[1] * dx, nj[1] - nj[0] * dx]), self.delta)

    def miter(self, p: np.ndarray, nk: np.ndarray, nj: np.ndarray, r: float) -> None:
        self.add(p, nk + nj, self.delta / r)

    def round(self, p: np.ndarray, nk: np.ndarray, nj: np.ndarray) -> None:
        a = math.atan2(self.sin_a, float(nk @ nj))
        # Clipper's Round is half away from zero.
        steps = max(math.floor(self.steps_per_rad * abs(a) + 0.5), 1)
        x, y = float(nk[0]), float(nk[1])
        for _ in range(steps):
            self.add(p, np.array([x, y]), self.delta)
            x, y = x * self.cos - self.sin * y, x * self.sin + y * self.cos
        self.add(p, nj, self.delta)

    def point(self, p: np.ndarray, nk: np.ndarray, nj: np.ndarray) -> None:
        self.sin_a = float(nk[0] * nj[1] - nj[0] * nk[1])
        if abs(self.sin_a * self.delta * _CLIPPER_SCALE) < 1.0:
            if float(nk @ nj) > 0:
                self.add(p, nk, self.delta)
                return
        else:
            self.sin_a = max(-1.0, min(1.0, self.sin_a))
        if self.sin_a * self.delta < 0:
            # The inner side: out to the first edge, through the vertex, out to the second.
            self.add(p, nk, self.delta)
            self.out.append((float(p[0]), float(p[1])))
            self.add(p, nj, self.delta)
        elif self.join == "round":
            self.round(p, nk, nj)
        elif self.join == "miter" and 1.0 + float(nj @ nk) >= 2.0 / _MITER_LIMIT ** 2:
            self.miter(p, nk, nj, 1.0 + float(nj @ nk))
        else:
            self.square(p, nk, nj)


def stroke_outline(points: np.ndarray, width: float, *, cap: str = "square",
                   join: str = "miter") -> np.ndarray:
    """The closed outline Clipper makes of an open polyline stroked `width` wide (fill it positive).

    Args:
        points: (n, 2) vertices of the polyline.
        width: the stroke width; half of it lies on each side.
        cap: "butt", "square" or "round" ends.
        join: "miter" (past a limit of 2, square), "bevel" (drawn square, as OpenSCAD
            maps it onto Clipper's jtSquare) or "round" corners.
    """
    keep = np.r_[True, np.any(np.diff(points, axis=0) != 0, axis=1)]
    pts = np.asarray(points, dtype=np.float64)[keep]
    if len(pts) < 2 or width <= 0:
        return np.zeros((0, 2))
    d = np.diff(pts, axis=0)
    d = d / np.linalg.norm(d, axis=1)[:, None]
    # Clipper's unit normal of p -> q is (dy, -dx); the last vertex repeats the last segment's.
    normals = np.vstack([np.column_stack([d[:, 1], -d[:, 0]]), [[d[-1, 1], -d[-1, 0]]]])
    n = len(pts)
    o = _Offsetter(pts, width / 2.0, join)
    for j in range(1, n - 1):
        o.point(pts[j], normals[j - 1], normals[j])
    last = pts[n - 1]
    if cap == "butt":
        o.add(last, normals[n - 1], o.delta)
        o.add(last, -normals[n - 1], o.delta)
    else:
        o.sin_a = 0.0
        normals[n - 1] = -normals[n - 1]
        (o.square if cap == "square" else o.round)(last, normals[n - 2], normals[n - 1])
    # Back along the other side: each vertex's normals reversed and shifted by one.
    back = np.vstack([normals[:1], -normals[:-1]])
    for j in range(n - 2, 0, -1):
        o.point(pts[j], back[j + 1], back[j])
    if cap == "butt":
        o.add(pts[0], -back[0], o.delta)
        o.add(pts[0], back[0], o.delta)
    else:
        o.sin_a = 0.0
        (o.square if cap == "square" else o.round)(pts[0], back[1], back[0])
    return np.array(o.out)
