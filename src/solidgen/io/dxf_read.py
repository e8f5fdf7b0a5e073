"""DXF import of a Shape as OpenSCAD 2021.01's import() reads it (dxfdata.cc).

Entities become line segments, segments are chained into paths where their
endpoints meet (open paths are closed implicitly), and the paths are filled
by the even-odd rule. Beyond OpenSCAD 2021.01, which skips them with a
warning or draws chords, this also reads POLYLINE/VERTEX, LWPOLYLINE bulges
(as arcs, by the $fn/$fa/$fs rule) and SPLINE (dxf_spline).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from solidgen.errors import FileFormatError
from solidgen.geom.shape import Shape
from solidgen.geom.tessellation import get_fragments_from_r
from solidgen.io.dxf_spline import spline_points

__all__ = ["decode_dxf", "dxf_paths"]

# OpenSCAD's GRID_COARSE: endpoints closer than this are one point.
GRID_COARSE = 0.001


@dataclass
class _Entity:
    kind: str
    line: int
    layer: str = ""
    groups: list[tuple[int, str, int]] = field(default_factory=list)

    def floats(self, code: int, path: object) -> list[float]:
        return [_float(v, path, n) for c, v, n in self.groups if c == code]

    def first(self, code: int, path: object, default: float = 0.0) -> float:
        values = self.floats(code, path)
        return values[0] if values else default

    def text(self, code: int) -> str:
        return next((v for c, v, _ in self.groups if c == code), "")


def _float(value: str, path: object, line: int) -> float:
    try:
        return float(value)
    except ValueError:
        raise FileFormatError(path, f"illegal number {value!r}; write a decimal with a point",
                              line=line) from None


def _groups(text: str, path: object) -> list[tuple[int, str, int]]:
    """(group code, value, 1-based line of the value) for every pair of lines."""
    lines = text.splitlines()
    out = []
    for i in range(0, len(lines) - 1, 2):
        code = lines[i].strip()
        try:
            out.append((int(code), lines[i + 1].strip(), i + 2))
        except ValueError:
            raise FileFormatError(path, f"illegal group code {code!r}; DXF alternates an integer "
                                        "code line and a value line", line=i + 1) from None
    if len(lines) % 2 and lines[-1].strip():
        raise FileFormatError(path, "group code without a value at the end of the file", line=len(lines))
    return out


def _entities(groups: list[tuple[int, str, int]]) -> list[tuple[str, str, _Entity]]:
    """(section, block name, entity) for every entity in the BLOCKS and ENTITIES sections."""
    out: list[tuple[str, str, _Entity]] = []
    section, block, current = "", "", None
    for code, value, line in groups:
        if code == 0:
            if current is not None:
                if current.kind == "SECTION":
                    section = current.text(2)
                elif current.kind == "BLOCK":
                    block = current.text(2)
                elif current.kind == "ENDBLK":
                    block = ""
                elif section in ("ENTITIES", "BLOCKS"):
                    out.append((section, block, current))
            current = _Entity(value, line)
        elif current is not None:
            if code == 8:
                current.layer = value
            current.groups.append((code, value, line))
    return out


def _arc(cx: float, cy: float, r: float, start: float, sweep: float, n: int) -> np.ndarray:
    """n + 1 points on an arc; angles in radians."""
    a = start + sweep * np.arange(n + 1) / n
    return np.column_stack([np.cos(a) * r + cx, np.sin(a) * r + cy])


def _bulge_points(p1: np.ndarray, p2: np.ndarray, bulge: float, fn: float, fs: float, fa: float) -> np.ndarray:
    """The arc from p1 to p2 whose bulge is tan(included angle / 4), without p1."""
    theta = 4.0 * math.atan(bulge)
    chord = float(np.hypot(*(p2 - p1)))
    if chord == 0.0 or theta == 0.0:
        return p2[None, :]
    r = chord / (2.0 * math.sin(abs(theta) / 2.0))
    mid = (p1 + p2) / 2.0
    # The centre lies on the chord's normal, at distance r cos(theta/2), on the side bulge's sign says.
    normal = np.array([-(p2 - p1)[1], (p2 - p1)[0]]) / chord
    centre = mid + normal * (r * math.cos(theta / 2.0)) * math.copysign(1.0, theta)
    n = max(1, math.ceil(get_fragments_from_r(r, fn, fs, fa) * abs(theta) / (2 * math.pi)))
    start = math.atan2(p1[1] - centre[1], p1[0] - centre[0])
    return _arc(centre[0], centre[1], r, start, theta, n)[1:]


def _polyline(vertices: np.ndarray, bulges: list[float], closed: bool,
              fn: float, fs: float, fa: float) -> list[np.ndarray]:
    """Chains of points for a polyline, its bulged segments as arcs."""
    if len(vertices) < 2:
        return []
    pts = [vertices[0][None, :]]
    count = len(vertices) if closed else len(vertices) - 1
    for i in range(count):
        p1, p2 = vertices[i], vertices[(i + 1) % len(vertices)]
        b = bulges[i] if i < len(bulges) else 0.0
        pts.append(_bulge_points(p1, p2, b, fn, fs, fa) if b else p2[None, :])
    return [np.concatenate(pts)]


def _chains(kind: str, e: _Entity, path: object, fn: float, fs: float, fa: float,
            blocks: dict[str, list[np.ndarray]]) -> list[np.ndarray]:
    """The entity as point chains (each chain a run of connected segments), in its own coordinates."""
    xs, ys = e.floats(10, path), e.floats(20, path)
    if kind == "LINE":
        x2, y2 = e.floats(11, path), e.floats(21, path)
        if not (xs and ys and x2 and y2):
            raise FileFormatError(path, "LINE needs both ends (groups 10, 20, 11, 21)", line=e.line)
        return [np.array([[xs[0], ys[0]], [x2[0], y2[0]]])]
    if kind == "LWPOLYLINE":
        if len(xs) != len(ys):
            raise FileFormatError(path, "LWPOLYLINE has unequal numbers of x (10) and y (20) values",
                                  line=e.line)
        # A bulge (42) belongs to the vertex before it.
        bulges, index = [0.0] * len(xs), -1
        for code, value, line in e.groups:
            if code == 10:
                index += 1
            elif code == 42 and index >= 0:
                bulges[index] = _float(value, path, line)
        closed = bool(int(e.first(70, path)) & 1)
        return _polyline(np.column_stack([xs, ys]), bulges, closed, fn, fs, fa)
    if kind == "CIRCLE":
        r = e.first(40, path)
        n = get_fragments_from_r(r, fn, fs, fa)
        return [_arc(xs[0] if xs else 0.0, ys[0] if ys else 0.0, r, 0.0, 2 * math.pi, n)]
    if kind == "ARC":
        r, start, stop = e.first(40, path), e.first(50, path), e.first(51, path)
        while start > stop:
            stop += 360.0
        n = math.ceil(get_fragments_from_r(r, fn, fs, fa) * (stop - start) / 360.0)
        if n <= 0:
            return []
        return [_arc(xs[0], ys[0], r, math.radians(start), math.radians(stop - start), n)]
    if kind == "ELLIPSE":
        return _ellipse(e, path, fn, fs, fa)
    if kind == "SPLINE":
        return _spline(e, path)
    if kind == "INSERT":
        chains = blocks.get(e.text(2), [])
        a = math.radians(e.first(50, path))
        sx, sy = e.first(41, path, 1.0), e.first(42, path, 1.0)
        rot = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
        at = np.array([xs[0] if xs else 0.0, ys[0] if ys else 0.0])
        return [(c * [sx, sy]) @ rot.T + at for c in chains]
    return []


def _ellipse(e: _Entity, path: object, fn: float, fs: float, fa: float) -> list[np.ndarray]:
    xs, ys = e.floats(10, path) + e.floats(11, path), e.floats(20, path) + e.floats(21, path)
    if len(xs) < 2 or len(ys) < 2:
        raise FileFormatError(path, "ELLIPSE needs a centre (10, 20) and a major axis end (11, 21)",
                              line=e.line)
    cx, cy, ex, ey = xs[0], ys[0], xs[1], ys[1]
    ratio, start, stop = e.first(40, path), e.first(41, path), e.first(42, path)
    while start > stop:
        stop += 2 * math.pi
    r_major = math.hypot(ex, ey)
    rot = math.acos(max(-1.0, min(1.0, ex / r_major)))
    if ey < 0.0:
        rot = 2 * math.pi - rot
    sweep = stop - start
    n = math.ceil(get_fragments_from_r(r_major, fn, fs, fa) * sweep / (2 * math.pi))
    if n <= 0:
        return []
    a = start + sweep * np.arange(n + 1) / n
    px, py = np.cos(a) * r_major, np.sin(a) * r_major * ratio
    return [np.column_stack([math.cos(rot) * px - math.sin(rot) * py + cx,
                             math.sin(rot) * px + math.cos(rot) * py + cy])]


def _spline(e: _Entity, path: object) -> list[np.ndarray]:
    """A SPLINE from its control points and knots; one with fit points only, through those."""
    xs, ys = e.floats(10, path), e.floats(20, path)
    if not xs:
        fit = np.column_stack([e.floats(11, path), e.floats(21, path)])
        return [fit] if len(fit) >= 2 else []
    degree, knots = int(e.first(71, path, 3.0)), np.array(e.floats(40, path))
    weights = np.array(e.floats(41, path)) if e.floats(41, path) else None
    if len(xs) != len(ys) or len(knots) != len(xs) + degree + 1 or not 1 <= degree < len(xs) \
            or (weights is not None and len(weights) != len(xs)):
        raise FileFormatError(path, f"SPLINE of degree {degree} with {len(xs)} control points needs "
                                    f"{len(xs) + degree + 1} knots (40), got {len(knots)}", line=e.line)
    return [spline_points(np.column_stack([xs, ys]), knots, degree, weights)]


def _polyline_entities(items: list[tuple[str, str, _Entity]]) -> list[tuple[str, str, _Entity]]:
    """Fold each POLYLINE with its VERTEX entities (up to SEQEND) into one LWPOLYLINE-like entity."""
    out: list[tuple[str, str, _Entity]] = []
    poly: _Entity | None = None
    for section, block, e in items:
        if e.kind == "POLYLINE":
            poly = _Entity("LWPOLYLINE", e.line, e.layer, [g for g in e.groups if g[0] in (8, 70)])
            out.append((section, block, poly))
        elif e.kind == "VERTEX" and poly is not None:
            poly.groups.extend(g for g in e.groups if g[0] in (10, 20, 42))
        elif e.kind == "SEQEND":
            poly = None
        else:
            out.append((section, block, e))
    return out


def _snap(chains: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Unique points (within GRID_COARSE) and segments (k, 2) as indices into them."""
    if not chains:
        return np.zeros((0, 2)), np.zeros((0, 2), dtype=np.int64)
    starts = np.concatenate([c[:-1] for c in chains])
    ends = np.concatenate([c[1:] for c in chains])
    pts = np.concatenate([starts, ends])
    # Points are merged on a grid of GRID_COARSE cells, as OpenSCAD's Grid2d aligns them.
    keys = np.round(pts / GRID_COARSE).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.reshape(-1)
    segs = np.column_stack([inverse[:len(starts)], inverse[len(starts):]])
    return pts[first], segs[segs[:, 0] != segs[:, 1]]


def _join(n_points: int, segs: np.ndarray) -> list[list[int]]:
    """Chain segments into paths where endpoints meet: open paths first, then closed ones."""
    at: list[list[int]] = [[] for _ in range(n_points)]
    for i, (a, b) in enumerate(segs):
        at[a].append(i)
        at[b].append(i)
    used = np.zeros(len(segs), dtype=bool)

    def walk(line: int, point: int) -> list[int]:
        chain = [int(segs[line][point])]
        while True:
            ref = int(segs[line][1 - point])
            chain.append(ref)
            used[line] = True
            nxt = next((k for k in at[ref] if not used[k]), None)
            if nxt is None:
                return chain
            line, point = nxt, 0 if segs[nxt][0] == ref else 1

    paths = []
    for i in range(len(segs)):
        for j in (0, 1):
            if used[i]:
                break
            if all(k == i or used[k] for k in at[segs[i][j]]):
                paths.append(walk(i, j))
    for i in range(len(segs)):
        if not used[i]:
            paths.append(walk(i, 0))
    return paths


def dxf_paths(data: bytes, path: object = "<dxf>", *, layer: str | None = None,
              origin: tuple[float, float] = (0.0, 0.0), scale: float = 1.0,
              fn: float = 0, fa: float = 12, fs: float = 2) -> list[np.ndarray]:
    """The outlines OpenSCAD makes of a DXF file, each an (n, 2) array (open paths included).

    Raises:
        FileFormatError: for an illegal group code or number, naming the line.
    """
    text = data.decode("utf-8", errors="replace")
    items = _polyline_entities(_entities(_groups(text, path)))
    blocks: dict[str, list[np.ndarray]] = {}
    for section, block, e in items:
        if section == "BLOCKS" and block:
            blocks.setdefault(block, []).extend(_chains(e.kind, e, path, fn, fs, fa, blocks))
    offset = np.asarray(origin, dtype=np.float64)
    chains: list[np.ndarray] = []
    for section, _, e in items:
        if section != "ENTITIES" or (layer is not None and e.layer != layer):
            continue
        # Entity coordinates are moved by -origin and scaled before arcs are made, as OpenSCAD does.
        local = _scaled(e, offset, scale, path)
        chains.extend(_chains(e.kind, local, path, fn, fs, fa, blocks) if e.kind != "INSERT"
                      else [c * scale + _insert_shift(e, offset, scale, path)
                            for c in _chains("INSERT", _unshifted(e), path, fn, fs, fa, blocks)])
    points, segs = _snap(chains)
    return [points[p[:-1] if p[0] == p[-1] and len(p) > 2 else p] for p in _join(len(points), segs)]


def _scaled(e: _Entity, origin: np.ndarray, scale: float, path: object) -> _Entity:
    if origin[0] == 0.0 and origin[1] == 0.0 and scale == 1.0:
        return e
    groups = []
    for code, value, line in e.groups:
        # As dxfdata.cc does: every 10/11/20/21 is moved by -origin and scaled (an ellipse's axis
        # vector too), and every 40 is scaled (an ellipse's axis ratio too; a spline's knots not).
        if code in (10, 11, 20, 21):
            value = repr(float((_float(value, path, line) - origin[code // 10 - 1]) * scale))
        elif code == 40 and e.kind != "SPLINE":
            value = repr(_float(value, path, line) * scale)
        groups.append((code, value, line))
    return _Entity(e.kind, e.line, e.layer, groups)


def _unshifted(e: _Entity) -> _Entity:
    return _Entity(e.kind, e.line, e.layer, [g for g in e.groups if g[0] not in (10, 20)])


def _insert_shift(e: _Entity, origin: np.ndarray, scale: float, path: object) -> np.ndarray:
    return (np.array([e.first(10, path), e.first(20, path)]) - origin) * scale


def decode_dxf(data: bytes, path: str | os.PathLike = "<dxf>", *, layer: str | None = None,
               origin: tuple[float, float] = (0.0, 0.0), scale: float = 1.0,
               fn: float = 0, fa: float = 12, fs: float = 2) -> Shape:
    """The region OpenSCAD's import() makes of a DXF file: its paths filled by the even-odd rule.

    Args:
        data: the file's bytes (ASCII DXF).
        path: the file's name, for messages.
        layer: read only the entities on this layer; None reads all.
        origin: the point that becomes (0, 0); scale: applied after moving.
        fn, fa, fs: OpenSCAD's $fn, $fa, $fs for circles, arcs and ellipses.

    Raises:
        FileFormatError: for an illegal group code or number, naming the line.
    """
    shape = Shape.from_polygons(dxf_paths(data, path, layer=layer, origin=origin, scale=scale,
                                          fn=fn, fa=fa, fs=fs))
    # OpenSCAD's Clipper pass drops collinear and repeated points; so does this.
    return Shape(shape.section.simplify(1e-9))
