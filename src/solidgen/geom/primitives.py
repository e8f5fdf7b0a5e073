"""Primitive solids and shapes from resolved numbers, tessellated as OpenSCAD does.

These take plain numbers (a fragment count, not $fn/$fa/$fs); the CSG nodes
resolve OpenSCAD's special variables and call them.
"""

from __future__ import annotations

from collections.abc import Sequence

import manifold3d as m3d
import numpy as np

from solidgen.errors import GeometryError, InvalidArgument
from solidgen.geom.mesh import Mesh
from solidgen.geom.shape import Shape
from solidgen.geom.solid import Solid
from solidgen.geom.tessellation import circle_points, sphere_rings


def cube(size: Sequence[float], *, center: bool = False) -> Solid:
    """Axis-aligned box with one corner at the origin (or centred)."""
    sx, sy, sz = (float(s) for s in size)
    if not min(sx, sy, sz) > 0 or not np.isfinite([sx, sy, sz]).all():
        return Solid()  # OpenSCAD makes nothing of an infinite size (its kernels drop the non-finite points)
    v = np.array([[x, y, z] for z in (0, sz) for y in (0, sy) for x in (0, sx)], dtype=np.float64)
    if center:
        v -= [sx / 2, sy / 2, sz / 2]
    f = [[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
         [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]]
    return Solid.from_arrays(v, f, what="cube")


def _ring_band(upper: np.ndarray, lower: np.ndarray) -> np.ndarray:
    """Quads (as two triangles) joining two rings of equal length, outward facing."""
    n = len(upper)
    j = np.arange(n)
    k = (j + 1) % n
    return np.concatenate([np.column_stack([upper[j], lower[j], lower[k]]),
                           np.column_stack([upper[j], lower[k], upper[k]])])


def _fan(ring: np.ndarray, *, reverse: bool) -> np.ndarray:
    """Triangle fan over a convex ring; CCW from +Z unless reversed."""
    tris = np.column_stack([np.full(len(ring) - 2, ring[0]), ring[1:-1], ring[2:]])
    return tris[:, ::-1] if reverse else tris


_MAX_SPHERE_VERTICES = 20_000_000  # beyond this a sphere would take gigabytes (OpenSCAD runs out of memory)


def sphere(r: float, fragments: int) -> Solid:
    """OpenSCAD's sphere: (fragments+1)//2 rings of `fragments` points, no poles."""
    if r <= 0 or not np.isfinite(r):
        return Solid()
    if fragments * ((fragments + 1) // 2) > _MAX_SPHERE_VERTICES:
        raise InvalidArgument(f"a sphere of {fragments} segments would have "
                              f"{fragments * ((fragments + 1) // 2)} vertices; at most {_MAX_SPHERE_VERTICES} "
                              "are made (use a smaller $fn, or $fa/$fs)")
    rings = sphere_rings(r, fragments)
    verts = np.concatenate([
        np.column_stack([circle_points(rr, fragments), np.full(fragments, z)])
        for rr, z in rings])
    idx = np.arange(len(verts)).reshape(len(rings), fragments)
    faces = [_fan(idx[0], reverse=False), _fan(idx[-1], reverse=True)]
    faces += [_ring_band(idx[i], idx[i + 1]) for i in range(len(rings) - 1)]
    return Solid.from_arrays(verts, np.concatenate(faces), what="sphere")


def cylinder(h: float, r1: float, r2: float, fragments: int, *, center: bool = False) -> Solid:
    """OpenSCAD's cylinder or cone: a circle of r1 at the bottom and r2 at the top."""
    if h <= 0 or r1 < 0 or r2 < 0 or (r1 <= 0 and r2 <= 0) or not np.isfinite([h, r1, r2]).all():
        return Solid()
    z1, z2 = (-h / 2, h / 2) if center else (0.0, h)
    parts, rings = [], []
    for r, z in ((r2, z2), (r1, z1)):
        pts = np.zeros((1, 3)) if r <= 0 else np.column_stack(
            [circle_points(r, fragments), np.zeros(fragments)])
        pts[:, 2] = z
        rings.append(np.arange(len(pts)) + sum(len(p) for p in parts))
        parts.append(pts)
    top, bottom = rings
    faces = []
    if len(top) > 1:
        faces.append(_fan(top, reverse=False))
    if len(bottom) > 1:
        faces.append(_fan(bottom, reverse=True))
    if len(top) == 1:
        faces.append(np.column_stack([np.full(fragments, top[0]), bottom, np.roll(bottom, -1)]))
    elif len(bottom) == 1:
        faces.append(np.column_stack([top, np.full(fragments, bottom[0]), np.roll(top, -1)]))
    else:
        faces.append(_ring_band(top, bottom))
    return Solid.from_arrays(np.concatenate(parts), np.concatenate(faces), what="cylinder")


def _triangulate_face(points: np.ndarray, face: Sequence[int]) -> np.ndarray:
    """Triangles of one planar polygon face (any vertex count, convex or not)."""
    face = np.asarray(face, dtype=np.int64)
    if len(face) == 3:
        return face[None]
    p = points[face]
    # Newell's normal is robust for non-convex and slightly non-planar faces.
    normal = np.cross(p, np.roll(p, -1, axis=0)).sum(axis=0)
    if np.linalg.norm(normal) == 0:
        return np.zeros((0, 3), dtype=np.int64)
    axis = int(np.argmax(np.abs(normal)))
    uv = np.delete(p, axis, axis=1)
    if normal[axis] < 0:
        uv = uv[:, ::-1]
    tris = np.asarray(m3d.triangulate([uv]), dtype=np.int64).reshape(-1, 3)
    return face[tris]


def polyhedron_mesh(points: Sequence[Sequence[float]], faces: Sequence[Sequence[int]]) -> Mesh:
    """Triangles of an OpenSCAD polyhedron (faces clockwise seen from outside), made CCW."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    tris = []
    for i, face in enumerate(faces):
        face = list(face)
        if len(face) < 3:
            raise InvalidArgument(f"polyhedron face {i} has {len(face)} points; a face needs at least 3")
        bad = [j for j in face if not 0 <= j < len(pts)]
        if bad:
            raise InvalidArgument(
                f"polyhedron face {i} refers to point {bad[0]}, but there are {len(pts)} points")
        # OpenSCAD lists face points clockwise seen from outside; ours are counter-clockwise.
        tris.append(_triangulate_face(pts, face[::-1]))
    faces_arr = np.concatenate(tris) if tris else np.zeros((0, 3), dtype=np.int64)
    return Mesh(pts, faces_arr)


def describe_defects(mesh: Mesh) -> str:
    """A sentence naming what keeps a mesh from being a closed oriented manifold."""
    report = mesh.merged().edge_report()
    problems = []
    if report["boundary"]:
        problems.append(f"{report['boundary']} open (boundary) edges")
    if report["non_manifold"]:
        problems.append(f"{report['non_manifold']} edges shared by more than two faces")
    if report["misoriented"]:
        problems.append(f"{report['misoriented']} edges where neighbouring faces disagree in orientation")
    return ", ".join(problems) or "self-intersections or degenerate faces"


def repair_mesh(mesh: Mesh) -> Mesh:
    """Weld vertices, make winding consistent and outward, and fill simple holes (via trimesh)."""
    import trimesh

    tm = trimesh.Trimesh(mesh.vertices, mesh.faces, process=True, validate=True)
    trimesh.repair.fix_winding(tm)
    trimesh.repair.fill_holes(tm)
    trimesh.repair.fix_inversion(tm)
    return Mesh(np.asarray(tm.vertices), np.asarray(tm.faces))


def polyhedron(points: Sequence[Sequence[float]], faces: Sequence[Sequence[int]], *,
               repair: bool = False) -> Solid:
    """A closed polyhedron; GeometryError saying what is wrong unless `repair` fixes it."""
    mesh = polyhedron_mesh(points, faces).merged()
    if mesh.is_empty():
        return Solid()
    if mesh.volume() < 0:
        # Every face wound the other way (a common mistake): the solid is still clear.
        mesh = Mesh(mesh.vertices, mesh.faces[:, ::-1])
    try:
        return Solid.from_mesh(mesh)
    except GeometryError as err:
        if not repair:
            raise GeometryError(
                f"polyhedron is not a closed oriented manifold: {describe_defects(mesh)} "
                f"({err}); fix the faces or pass repair=True") from None
    fixed = repair_mesh(mesh)
    try:
        return Solid.from_mesh(fixed)
    except GeometryError:
        raise GeometryError(
            f"polyhedron could not be repaired: {describe_defects(fixed)} remain") from None


# -- 2D ----------------------------------------------------------------------------


def circle(r: float, fragments: int) -> Shape:
    if r <= 0 or not np.isfinite(r):
        return Shape()
    return Shape.from_polygons([circle_points(r, fragments)])


def square(size: Sequence[float], *, center: bool = False) -> Shape:
    sx, sy = (float(s) for s in size)
    if not (sx > 0 and sy > 0) or not np.isfinite([sx, sy]).all():
        return Shape()  # as cube(): OpenSCAD makes nothing of an infinite size
    p = np.array([[0, 0], [sx, 0], [sx, sy], [0, sy]], dtype=np.float64)
    if center:
        p -= [sx / 2, sy / 2]
    return Shape.from_polygons([p])


def polygon(points: Sequence[Sequence[float]], paths: Sequence[Sequence[int]] | None = None) -> Shape:
    """OpenSCAD's polygon: outlines combined by the even-odd rule, so inner paths are holes.

    No paths (None or empty) is one outline through all the points in order, as in OpenSCAD.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if not paths:
        return Shape.from_polygons([pts])
    outlines = []
    for i, path in enumerate(paths):
        bad = [j for j in path if not 0 <= j < len(pts)]
        if bad:
            raise InvalidArgument(f"polygon path {i} refers to point {bad[0]}, but there are {len(pts)} points")
        outlines.append(pts[list(path)])
    return Shape.from_polygons(outlines)


# -- lecture primitives OpenSCAD lacks ---------------------------------------------------


def prism(base: np.ndarray, h: float, *, center: bool = False) -> Solid:
    """A right prism: the polygon `base` (n, 2) swept up by `h`."""
    shape = Shape.from_polygons([base])
    if shape.is_empty() or h <= 0:
        return Solid()
    solid = Solid(shape.section.extrude(h))
    return solid.translate([0, 0, -h / 2]) if center else solid


def pyramid(base: np.ndarray, h: float, *, center: bool = False) -> Solid:
    """A pyramid over the convex polygon `base` (n, 2), apex above its centroid."""
    base = np.asarray(base, dtype=np.float64).reshape(-1, 2)
    if len(base) < 3 or h <= 0:
        return Solid()
    apex = np.append(base.mean(axis=0), h)
    pts = np.vstack([np.column_stack([base, np.zeros(len(base))]), apex])
    solid = Solid(m3d.Manifold.hull_points(pts))
    return solid.translate([0, 0, -h / 2]) if center else solid


def torus(R: float, r: float, major_fragments: int, minor_fragments: int) -> Solid:
    """A ring torus around Z: OpenSCAD's rotate_extrude() translate([R, 0]) circle(r)."""
    from solidgen.geom.extrude import rotate_extrude

    if r <= 0 or R <= r:
        raise InvalidArgument(f"torus needs 0 < r < R (got R={R}, r={r}); a spindle torus is not a manifold")
    ring = Shape.from_polygons([circle_points(r, minor_fragments) + [R, 0]])
    return rotate_extrude(ring, fragments=major_fragments)


def wedge(size: Sequence[float], *, center: bool = False) -> Solid:
    """A ramp: the right triangle (0,0)-(x,0)-(0,z) in XZ swept along Y by `size[1]`."""
    sx, sy, sz = (float(s) for s in size)
    if not min(sx, sy, sz) > 0 or not np.isfinite([sx, sy, sz]).all():
        return Solid()  # as cube(): an infinite size makes nothing
    v = np.array([[0, 0, 0], [sx, 0, 0], [0, 0, sz], [0, sy, 0], [sx, sy, 0], [0, sy, sz]], dtype=np.float64)
    if center:
        v -= [sx / 2, sy / 2, sz / 2]
    f = [[0, 1, 2], [3, 5, 4], [0, 4, 1], [0, 3, 4], [0, 5, 3], [0, 2, 5], [1, 5, 2], [1, 4, 5]]
    return Solid.from_arrays(v, f, what="wedge")
