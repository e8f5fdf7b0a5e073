"""Operations on solids and shapes: hull, minkowski, extrusions, offset, projection, resize.

Each takes resolved numbers (fragment counts, not $fn/$fa/$fs) and gives what
OpenSCAD 2021.01 gives: the extrusions build OpenSCAD's own meshes (twist
clockwise, full revolutions starting at 180 degrees, partial ones on +X), and
offset is Clipper 1's algorithm on OpenSCAD's 1/65536 grid. The suite in
tests/conformance checks this against the real binary.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import manifold3d as m3d
import numpy as np

from solidgen.errors import GeometryError, InvalidArgument
from solidgen.geom.shape import Shape
from solidgen.geom.solid import Solid
from solidgen.geom.tessellation import cos_degrees, get_fragments_from_r, sin_degrees


def hull(solids: Sequence[Solid]) -> Solid:
    """Convex hull of all the given solids together: its vertices are exactly the extreme points.

    manifold3d's QuickHull keeps points lying inside a hull face; CGAL's (OpenSCAD's)
    does not, so those are collapsed away (`simplify(0)` changes no geometry).
    """
    solids = [s for s in solids if not s.is_empty()]
    if not solids:
        return Solid()
    return Solid(m3d.Manifold.batch_hull([s.manifold for s in solids]).simplify(0.0))


def hull_2d(shapes: Sequence[Shape]) -> Shape:
    shapes = [s for s in shapes if not s.is_empty()]
    if not shapes:
        return Shape()
    return Shape(m3d.CrossSection.batch_hull([s.section for s in shapes]))


def minkowski(solids: Sequence[Solid]) -> Solid:
    """Minkowski sum of all the solids in turn; non-convex operands work (manifold decomposes them)."""
    solids = [s for s in solids if not s.is_empty()]
    if not solids:
        return Solid()
    result = solids[0].manifold
    for s in solids[1:]:
        result = result.minkowski_sum(s.manifold)
    # As for hull: no vertices in the middle of flat faces or straight edges, as CGAL gives.
    result = result.simplify(0.0)
    colors = {k: v for s in solids for k, v in s.colors.items()}
    return Solid(result, colors)


def _convex_pieces(shape: Shape) -> list[np.ndarray]:
    """The shape as convex polygons: itself when convex, else its triangles."""
    hull_area = m3d.CrossSection.batch_hull([shape.section]).area()
    if abs(hull_area - shape.area()) <= 1e-9 * max(hull_area, 1.0):
        return [np.concatenate(shape.polygons())]
    points, tris = shape.triangulate()
    return list(points[tris])


def minkowski_2d(shapes: Sequence[Shape]) -> Shape:
    """Minkowski sum of 2D shapes: the union of the hulls of every pair of convex pieces."""
    shapes = [s for s in shapes if not s.is_empty()]
    if not shapes:
        return Shape()
    result = shapes[0]
    for other in shapes[1:]:
        pieces_b = _convex_pieces(other)
        sums = []
        for a in _convex_pieces(result):
            for b in pieces_b:
                # The sum of two convex polygons is the hull of all pairwise vertex sums.
                pts = (a[:, None, :] + b[None, :, :]).reshape(-1, 2)
                sums.append(m3d.CrossSection.hull_points(pts))
        result = Shape(m3d.CrossSection.batch_boolean(sums, m3d.OpType.Add))
    return result


def _weld(vertices: np.ndarray, triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Merge bit-identical vertices (as OpenSCAD's exporters do) and drop the triangles that collapse."""
    # Adding 0.0 turns -0.0 into 0.0, so points on an axis merge whatever their sign.
    unique, inverse = np.unique(np.asarray(vertices, dtype=np.float64) + 0.0, axis=0, return_inverse=True)
    tris = inverse.reshape(-1)[triangles]
    keep = (tris[:, 0] != tris[:, 1]) & (tris[:, 1] != tris[:, 2]) & (tris[:, 0] != tris[:, 2])
    return unique, tris[keep]


def _oriented_solid(vertices: np.ndarray, triangles: np.ndarray, *, what: str, weld: bool) -> Solid:
    """A solid from a consistently wound mesh, turned outward if it came out inside-out.

    `weld` merges coincident vertices first (a collapsed top, points on the axis).
    """
    if weld:
        vertices, triangles = _weld(vertices, triangles)
    if len(triangles) == 0:
        return Solid()
    a, b, c = (vertices[triangles[:, i]] for i in range(3))
    if np.einsum("ij,ij->i", a, np.cross(b, c)).sum() < 0:
        triangles = triangles[:, ::-1]
    return Solid.from_arrays(vertices, triangles, what=what)


def _sgn_vdiff(v1: np.ndarray, v2: np.ndarray) -> np.ndarray:
    """-1, 0 or 1 per row: |v1| shorter, about equal (10 ppm) or longer than |v2| (OpenSCAD's sgn_vdiff)."""
    l1 = np.linalg.norm(v1, axis=1)
    l2 = np.linalg.norm(v2, axis=1)
    differ = 2.0 * np.abs(l1 - l2) * 1e5 > l1 + l2
    return np.where(differ, np.where(l1 < l2, -1, 1), 0)


def _extrude_mesh(outlines: list[np.ndarray], h1: float, h2: float, twist: float, slices: int,
                  sx: float, sy: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertices and triangles of OpenSCAD 2021.01's linear_extrude (extrudePolygon, add_slice).

    Level j of `slices` turns the outline by -twist*j/slices and scales it by
    1 - (1 - scale)*j/slices. Each side quad is split along its shorter diagonal;
    on a tie (an edge in line with the origin) by the twist direction and
    whether the outline is a hole. Twisted quads are not planar, so this choice
    is what makes the volume OpenSCAD's.
    """
    pts = np.concatenate(outlines)
    n = len(pts)
    levels = []
    for j in range(slices + 1):
        rot = -(twist * j / slices)
        c, s = cos_degrees(rot), sin_degrees(rot)
        scale = (1 - (1 - sx) * j / slices, 1 - (1 - sy) * j / slices)
        xy = np.column_stack([c * pts[:, 0] - s * pts[:, 1], s * pts[:, 0] + c * pts[:, 1]]) * scale
        z = np.full(n, h1 + (h2 - h1) * j / slices)
        levels.append(np.column_stack([xy, z]))
    verts = np.concatenate(levels)

    # Edges prev -> curr of every outline, and whether the outline is a hole.
    starts = np.cumsum([0] + [len(o) for o in outlines[:-1]])
    prev = np.concatenate([s0 + np.arange(len(o)) for s0, o in zip(starts, outlines)])
    curr = np.concatenate([s0 + (np.arange(len(o)) + 1) % len(o) for s0, o in zip(starts, outlines)])
    hole = np.concatenate([np.full(len(o), _signed_area(o) < 0) for o in outlines])

    faces = []
    for j in range(slices):
        p1, c1, p2, c2 = prev + j * n, curr + j * n, prev + (j + 1) * n, curr + (j + 1) * n
        scale2 = (1 - (1 - sx) * (j + 1) / slices, 1 - (1 - sy) * (j + 1) / slices)
        any_zero = scale2[0] == 0 or scale2[1] == 0
        any_non_zero = scale2[0] != 0 or scale2[1] != 0
        back_twist = twist * (j + 1) / slices <= twist * j / slices
        flip = hole ^ back_twist
        diff = _sgn_vdiff(verts[p1] - verts[c2], verts[c1] - verts[p2])
        split_first = (diff == -1) | ((diff == 0) & ~flip)
        first = split_first ^ any_zero
        # A quad whose top edge collapsed to a point is one triangle.
        second = np.ones(n, dtype=bool) if not any_zero else (
            any_non_zero & np.any(verts[p2, :2] != verts[c2, :2], axis=1))
        # Diagonal p1-c2 ("split first") or p2-c1; outward for counter-clockwise outlines.
        faces.append(np.where(first[:, None], np.column_stack([p1, c1, c2]), np.column_stack([p1, c1, p2])))
        faces.append(np.where(first[:, None], np.column_stack([p1, c2, p2]),
                              np.column_stack([p2, c1, c2]))[second])

    cap = np.asarray(m3d.triangulate([np.ascontiguousarray(o) for o in outlines]), dtype=np.int64).reshape(-1, 3)
    faces.append(cap[:, ::-1])
    if sx > 0 and sy > 0:
        faces.append(cap + slices * n)
    return verts, np.concatenate(faces)


def _split_on_segment(verts: np.ndarray, tris: np.ndarray, on_line: np.ndarray,
                      axis: int) -> tuple[np.ndarray, np.ndarray]:
    """Split triangle edges lying along a line at the line's other vertices (no T-junctions).

    A top scaled to 0 in one direction is a segment whose points the two sides of
    the extrusion reach in a different order; OpenSCAD keeps the T-junctions,
    a manifold needs each edge split there. Splitting a triangle at a point of its
    edge changes no volume. `on_line` marks the vertices on the line, `axis` is
    the coordinate that runs along it.
    """
    line = np.flatnonzero(on_line)
    order = line[np.argsort(verts[line, axis])]
    pos = verts[order, axis]
    out = []
    for tri in tris:
        flags = on_line[tri]
        if flags.sum() != 2:
            out.append(tri)
            continue
        i = int(np.flatnonzero(~flags)[0])
        apex, a, b = tri[i], tri[(i + 1) % 3], tri[(i + 2) % 3]
        ta, tb = verts[a, axis], verts[b, axis]
        lo, hi = np.searchsorted(pos, min(ta, tb), "right"), np.searchsorted(pos, max(ta, tb), "left")
        inner = order[lo:hi] if ta < tb else order[lo:hi][::-1]
        chain = [a, *inner, b]
        out.extend((apex, chain[m], chain[m + 1]) for m in range(len(chain) - 1))
    return verts, np.asarray(out, dtype=np.int64).reshape(-1, 3)


def _signed_area(outline: np.ndarray) -> float:
    x, y = outline[:, 0], outline[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def linear_extrude(shape: Shape, height: float, *, center: bool = False, twist: float = 0.0,
                   slices: int = 1, scale: Sequence[float] = (1.0, 1.0)) -> Solid:
    """Extrude up +Z; OpenSCAD's twist turns the top clockwise by `twist` degrees.

    The mesh is OpenSCAD 2021.01's, triangle for triangle on the sides, so a
    twisted or scaled extrusion has OpenSCAD's vertices and volume.
    """
    if shape.is_empty() or height <= 0:
        return Solid()
    sx, sy = (float(s) for s in scale)
    if sx < 0 or sy < 0:
        raise InvalidArgument(f"linear_extrude scale must not be negative, got [{sx}, {sy}]")
    h1, h2 = (-height / 2.0, height / 2.0) if center else (0.0, float(height))
    slices = max(int(slices), 1)
    verts, tris = _extrude_mesh(shape.polygons(), h1, h2, float(twist), slices, sx, sy)
    if (sx == 0) != (sy == 0):
        verts, tris = _weld(verts, tris)
        top = verts[:, 2] == verts[:, 2].max()
        verts, tris = _split_on_segment(verts, tris, top, 1 if sx == 0 else 0)
    try:
        return _oriented_solid(verts, tris, what="linear_extrude", weld=sx == 0 or sy == 0)
    except GeometryError:
        # A top squashed to a line (one scale 0) can leave T-junctions OpenSCAD's
        # polygon soup tolerates but a manifold cannot; manifold3d's own extrude copes.
        solid = Solid(shape.section.extrude(float(height), slices - 1, -float(twist), (sx, sy)))
        return solid.translate([0, 0, h1]) if h1 else solid


def revolve_angle(angle: float) -> float:
    """The angle OpenSCAD's rotate_extrude uses: 360 for anything outside (-360, 360]."""
    angle = float(angle)
    return 360.0 if angle <= -360.0 or angle > 360.0 else angle


def revolve_steps(fragments: int, angle: float) -> int:
    """Segments of a rotate_extrude over `angle` degrees: the full-circle count scaled, truncated."""
    return int(max(fragments * abs(revolve_angle(angle)) / 360.0, 1.0))


def rotate_extrude(shape: Shape, *, angle: float = 360.0, fragments: int) -> Solid:
    """Revolve the XY profile about Y, which becomes Z (OpenSCAD 2021.01's rotatePolygon).

    A full turn starts on -X (OpenSCAD's legacy start); a partial one starts on
    +X and turns counter-clockwise for a positive angle, clockwise for a negative
    one. `fragments` is the full-circle count for the profile's largest |x|;
    a partial turn uses that share of it, rounded down. Angles outside
    (-360, 360] are a full turn; 0 is nothing.

    Raises:
        InvalidArgument: if the profile has points on both sides of the Y axis.
    """
    if shape.is_empty():
        return Solid()
    (xmin, _), (xmax, _) = shape.bounds()
    if xmin < 0 < xmax:
        raise InvalidArgument("all points for rotate_extrude() must have the same X coordinate sign "
                              f"(range is {xmin:.2f} -> {xmax:.2f})")
    angle = revolve_angle(angle)
    if angle == 0:
        return Solid()
    full = angle == 360.0
    steps = revolve_steps(fragments, angle)
    outlines = shape.polygons()
    pts = np.concatenate(outlines)
    n = len(pts)
    rings = steps if full else steps + 1
    # Ring j sits at OpenSCAD's angle a: the profile's x goes to (x sin a, x cos a).
    if full:
        angles = [-90.0 + j * 360.0 / steps for j in range(rings)]
    else:
        angles = [90.0 - j * angle / steps for j in range(rings)]
    verts = np.concatenate([np.column_stack([pts[:, 0] * sin_degrees(a), pts[:, 0] * cos_degrees(a), pts[:, 1]])
                            for a in angles])

    starts = np.cumsum([0] + [len(o) for o in outlines[:-1]])
    i0 = np.concatenate([s0 + np.arange(len(o)) for s0, o in zip(starts, outlines)])
    i1 = np.concatenate([s0 + (np.arange(len(o)) + 1) % len(o) for s0, o in zip(starts, outlines)])
    faces = []
    for j in range(steps):
        k = (j + 1) % rings
        a, b, c, d = i0 + j * n, i1 + j * n, i1 + k * n, i0 + k * n
        faces += [np.column_stack([a, c, b]), np.column_stack([a, d, c])]
    if not full:
        cap = np.asarray(m3d.triangulate([np.ascontiguousarray(o) for o in outlines]),
                         dtype=np.int64).reshape(-1, 3)
        faces += [cap, cap[:, ::-1] + steps * n]
    try:
        on_axis = bool((pts[:, 0] == 0).any())
        return _oriented_solid(verts, np.concatenate(faces), what="rotate_extrude", weld=on_axis)
    except GeometryError:
        # A profile touching the axis at a single point pinches the surface there,
        # which OpenSCAD's polygon soup allows; manifold3d's revolve splits it cleanly.
        return _kernel_revolve(shape, angle, steps)


def _kernel_revolve(shape: Shape, angle: float, steps: int) -> Solid:
    section = shape.section
    (_, _), (xmax, _) = shape.bounds()
    if xmax <= 0:
        section = section.mirror((1.0, 0.0))
    if angle == 360.0:
        return Solid(section.revolve(steps, 360.0)).transform(np.diag([-1.0, -1.0, 1.0, 1.0]))
    solid = Solid(section.revolve(steps, abs(angle)))
    return solid.transform(np.diag([1.0, -1.0, 1.0, 1.0])) if angle < 0 else solid


# -- offset, as Clipper 1 (which OpenSCAD 2021.01 links) does it ----------------------------

# OpenSCAD 2021.01's ClipperUtils::CLIPPER_SCALE: 2D coordinates become integers of 1/65536.
CLIPPER_SCALE = float(1 << 16)
_DEF_ARC_TOLERANCE = 0.25  # Clipper's def_arc_tolerance
_MITER_LIMIT = 1000000.0  # OffsetNode's miter_limit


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
    steps = math.pi / math.acos(1 - y / abs(scaled))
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


def projection(solid: Solid, *, cut: bool = False) -> Shape:
    """Shadow on the XY plane, or the slice at z = 0 when `cut`."""
    if solid.is_empty():
        return Shape()
    if cut:
        return Shape(solid.manifold.slice(0.0))
    return Shape(solid.manifold.project())


def resize_factors(size: Sequence[float], newsize: Sequence[float], auto: Sequence[bool]) -> np.ndarray:
    """Per-axis scale OpenSCAD's resize() applies: newsize/size, or the largest factor where `auto`."""
    n = len(size)
    scale = np.ones(n)
    for i in range(n):
        if newsize[i] > 0 and size[i] > 0:
            scale[i] = newsize[i] / size[i]
    given = [scale[i] for i in range(n) if newsize[i] > 0 and size[i] > 0]
    autoscale = max(given) if given else 1.0
    for i in range(n):
        if auto[i] and newsize[i] <= 0:
            scale[i] = autoscale
    return scale
