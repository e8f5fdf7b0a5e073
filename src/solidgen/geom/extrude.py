"""linear_extrude and rotate_extrude, building OpenSCAD 2021.01's own meshes.

Twist turns clockwise, full revolutions start at 180 degrees and partial ones
on +X, side quads split as OpenSCAD splits them: so vertices and volumes are
OpenSCAD's (checked against the real binary in tests/conformance).
"""

from __future__ import annotations

from collections.abc import Sequence

import manifold3d as m3d
import numpy as np

from solidgen.errors import GeometryError, InvalidArgument
from solidgen.geom.shape import Shape
from solidgen.geom.solid import Solid
from solidgen.geom.tessellation import cos_degrees, sin_degrees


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
    # Per level j: rotation, scale and height, each from OpenSCAD's scalar expressions (bit for bit).
    j = range(slices + 1)
    rot = [-(twist * k / slices) for k in j]
    c = np.array([cos_degrees(r) for r in rot])[:, None]
    s = np.array([sin_degrees(r) for r in rot])[:, None]
    scale_x = np.array([1 - (1 - sx) * k / slices for k in j])[:, None]
    scale_y = np.array([1 - (1 - sy) * k / slices for k in j])[:, None]
    x = (c * pts[:, 0] - s * pts[:, 1]) * scale_x
    y = (s * pts[:, 0] + c * pts[:, 1]) * scale_y
    z = np.repeat([h1 + (h2 - h1) * k / slices for k in j], n)
    verts = np.column_stack([x.ravel(), y.ravel(), z])

    # Edges prev -> curr of every outline, and whether the outline is a hole.
    starts = np.cumsum([0] + [len(o) for o in outlines[:-1]])
    prev = np.concatenate([s0 + np.arange(len(o)) for s0, o in zip(starts, outlines)])
    curr = np.concatenate([s0 + (np.arange(len(o)) + 1) % len(o) for s0, o in zip(starts, outlines)])
    hole = np.concatenate([np.full(len(o), _signed_area(o) < 0) for o in outlines])

    # Every side quad at once: rows are slices, columns are outline edges.
    level = (np.arange(slices) * n)[:, None]
    p1, c1, p2, c2 = prev + level, curr + level, prev + level + n, curr + level + n
    upper = np.arange(1, slices + 1)
    top_x = (1 - (1 - sx) * upper / slices)[:, None]
    top_y = (1 - (1 - sy) * upper / slices)[:, None]
    any_zero = (top_x == 0) | (top_y == 0)
    any_non_zero = (top_x != 0) | (top_y != 0)
    back_twist = np.array([twist * (k + 1) / slices <= twist * k / slices for k in range(slices)])[:, None]
    flip = hole[None, :] ^ back_twist
    diff = _sgn_vdiff((verts[p1] - verts[c2]).reshape(-1, 3),
                      (verts[c1] - verts[p2]).reshape(-1, 3)).reshape(slices, n)
    first = ((diff == -1) | ((diff == 0) & ~flip)) ^ any_zero
    # A quad whose top edge collapsed to a point is one triangle.
    second = np.where(any_zero, any_non_zero & np.any(verts[p2, :2] != verts[c2, :2], axis=-1), True)
    # Diagonal p1-c2 ("split first") or p2-c1; outward for counter-clockwise outlines.
    f1 = np.where(first[..., None], np.stack([p1, c1, c2], -1), np.stack([p1, c1, p2], -1))
    f2 = np.where(first[..., None], np.stack([p1, c2, p2], -1), np.stack([p2, c1, c2], -1))
    if any_zero.any():
        faces = [np.concatenate([f1[k], f2[k][second[k]]]) for k in range(slices)]
    else:
        faces = [np.concatenate([f1, f2], axis=1).reshape(-1, 3)]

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


def split_outlines(outlines: list[np.ndarray], segments: int) -> list[np.ndarray]:
    """Outlines with points added along their edges until they have `segments` points in all.

    The shape is unchanged; the extra points let a twist bend long edges. Each
    edge gets a share of the new points in proportion to its length.
    """
    total = sum(len(o) for o in outlines)
    extra = segments - total
    if extra <= 0:
        return outlines
    edges = [np.roll(o, -1, axis=0) - o for o in outlines]
    lengths = np.concatenate([np.linalg.norm(e, axis=1) for e in edges])
    share = extra * lengths / lengths.sum()
    counts = np.floor(share).astype(int)
    # Largest remainders get the points left over, so the total is exact.
    counts[np.argsort(share - counts)[::-1][:extra - counts.sum()]] += 1
    out, start = [], 0
    for o, e in zip(outlines, edges):
        pieces = []
        for i in range(len(o)):
            t = np.arange(counts[start + i] + 1)[:, None] / (counts[start + i] + 1)
            pieces.append(o[i] + t * e[i])
        out.append(np.concatenate(pieces))
        start += len(o)
    return out


def linear_extrude(shape: Shape, height: float, *, center: bool = False, twist: float = 0.0,
                   slices: int = 1, scale: Sequence[float] = (1.0, 1.0), segments: int = 0) -> Solid:
    """Extrude up +Z; OpenSCAD's twist turns the top clockwise by `twist` degrees.

    The mesh is OpenSCAD 2021.01's, triangle for triangle on the sides, so a
    twisted or scaled extrusion has OpenSCAD's vertices and volume. `segments`
    (from later OpenSCAD releases) first splits the outline's edges so it has
    that many points.
    """
    if shape.is_empty() or height <= 0:
        return Solid()
    sx, sy = (float(s) for s in scale)
    if sx < 0 or sy < 0:
        raise InvalidArgument(f"linear_extrude scale must not be negative, got [{sx}, {sy}]")
    h1, h2 = (-height / 2.0, height / 2.0) if center else (0.0, float(height))
    slices = max(int(slices), 1)
    outlines = split_outlines(shape.polygons(), int(segments))
    verts, tris = _extrude_mesh(outlines, h1, h2, float(twist), slices, sx, sy)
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
