"""Cast every pixel's ray through a flattened Scene: leaf intervals, tree levels, first surface.

Each leaf is intersected only over its footprint (its box's projected hull, a
sphere's exact outline, clipped to every ancestor's rectangle: a subtracted
part only matters where the part it is cut from is): all convex leaves in one
pass, all tori in one numpy batch, each mesh through its BVH. The tree is then
combined level by level, each level in one grouped sweep; a union at the root
needs no combining, only the nearest surface over its children.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass

import numpy as np

from solidgen.csg.raycast import front as walk_front
from solidgen.csg.raycast.intervals import OP_CODES, UNION, Intervals, combine, front
from solidgen.csg.raycast.rays import Footprints, Rays, pixel_rects, rect_pixels
from solidgen.csg.raycast.scene import Scene

FACE_BITS = 32


@dataclass(frozen=True, eq=False)
class Hits:
    """What each pixel's ray sees first (arrays of shape (H, W), normals (H, W, 3)).

    Attributes:
        depth: depth in front of the eye along the viewing axis; inf where nothing is hit.
        leaf: index into the scene's leaves of the surface seen, -1 where none.
        face: the leaf's face code (triangle index for a mesh leaf).
        normal: world-space unit normal of the surface seen, oriented toward the viewer.
        back: the surface is seen from inside (the eye is within the solid).
    """

    depth: np.ndarray
    leaf: np.ndarray
    face: np.ndarray
    normal: np.ndarray
    back: np.ndarray

    @property
    def covered(self) -> np.ndarray:
        return self.leaf >= 0


def _op_rects(scene: Scene, leaf_rects: np.ndarray, width: int, height: int) -> np.ndarray:
    """(n_ops, 4) pixel rectangle of every op, clipped by all its ancestors' rectangles."""
    ops = scene.ops
    rects = np.zeros((len(ops), 4), np.int64)
    done = [False] * len(ops)
    stack = [scene.root]
    while stack:  # post-order: a rectangle from the children's
        i = stack[-1]
        kind, arg = ops[i]
        if kind == "leaf":
            rects[i] = leaf_rects[arg]
            done[i] = True
            stack.pop()
            continue
        pending = [c for c in arg if not done[c]]
        if pending:
            stack.extend(pending)
            continue
        kids = rects[list(arg)]
        if kind == "union":
            rects[i] = [kids[:, 0].min(), kids[:, 1].max(), kids[:, 2].min(), kids[:, 3].max()]
        elif kind == "intersection":
            rects[i] = [kids[:, 0].max(), kids[:, 1].min(), kids[:, 2].max(), kids[:, 3].min()]
        else:
            rects[i] = kids[0]
        done[i] = True
        stack.pop()
    clipped = rects.copy()
    stack = [scene.root]
    while stack:  # pre-order: intersect with the parent's clipped rectangle
        i = stack.pop()
        kind, arg = ops[i]
        if kind == "leaf":
            continue
        for c in arg:
            r, p = clipped[c], clipped[i]
            clipped[c] = [max(r[0], p[0]), min(r[1], p[1]), max(r[2], p[2]), min(r[3], p[3])]
            stack.append(c)
    return clipped


_CONVEX = {"poly": 0, "sphere": 1, "frustum": 2}  # kernels.POLY, SPHERE, FRUSTUM


# Pixels of leaf footprints beyond which the numba kernels pay for their start-up (about 0.5 s to
# import numba and initialise its compiler; less once it is imported), measured on the benchmarks.
NUMBA_COLD_PIXELS = 1_500_000
NUMBA_WARM_PIXELS = 200_000
# Once numba is loaded, its sweep beats the numpy grid walk (front.py) on differences up to this many
# footprint pixels (a plate's few holes per ray), the walk beats it beyond (a sponge's dozens).
WALK_PIXELS = 3_000_000


def uses_numba(scene: Scene, rays: Rays | None = None) -> bool:
    """Whether to cast with the numba kernels rather than their numpy twins (vector.py; the same pixels).

    Mesh leaves need numba (the BVH walk); otherwise only a cast large enough to repay numba's
    start-up uses it. A root the walk (front.py, numpy) can draw -- a difference of convex leaves, or
    a union of those and convex leaves -- uses the walk, unless numba is loaded already and the
    footprints are small enough for its sweep to be faster.
    """
    if _has_mesh(scene):
        return True
    if rays is None or scene.root is None or not scene.leaves:
        return False
    feet = pixel_rects(np.stack([leaf.corners for leaf in scene.leaves]), rays)
    r = feet.rects
    pixels = int((np.maximum(r[:, 1] - r[:, 0], 0) * np.maximum(r[:, 3] - r[:, 2], 0)).sum())
    warm = "numba" in sys.modules
    if walk_front.applies(scene, feet):
        return warm and pixels < WALK_PIXELS
    return pixels > (NUMBA_WARM_PIXELS if warm else NUMBA_COLD_PIXELS)


def footprints(scene: Scene, rays: Rays) -> Footprints:
    """Where the scene's leaves fall on the picture: their boxes' footprints, a sphere's narrowed to its
    exact outline."""
    feet = pixel_rects(np.stack([leaf.corners for leaf in scene.leaves]), rays)
    spheres = np.array([i for i, lf in enumerate(scene.leaves) if lf.kind == "sphere"], np.int64)
    if len(spheres) == 0:
        return feet
    inverse = np.stack([scene.leaves[i].inverse for i in spheres])
    radius = np.array([scene.leaves[i].params[0] for i in spheres])
    return feet.with_spheres(spheres, inverse, radius, rays)


def _has_mesh(scene: Scene) -> bool:
    return any(lf.kind == "mesh" for lf in scene.leaves) or any(
        _has_mesh(sub) for sub in (*scene.highlights, *scene.backgrounds))


def _leaf_rows(scene: Scene, rays: Rays, feet: Footprints, rects: np.ndarray, leaf_op: np.ndarray,
               numba: bool) -> Intervals:
    """Intervals of every leaf over the pixels it covers: convex leaves in one pass, tori in a
    numpy batch, each mesh through its BVH."""
    leaves = scene.leaves
    parts = []
    convex = np.array([i for i, lf in enumerate(leaves) if lf.kind in _CONVEX], np.int64)
    if len(convex):
        parts.append(_convex_rows(scene, rays, feet, rects, convex, leaf_op, numba))
    for kind in ("torus", "mesh"):
        members = np.array([i for i, lf in enumerate(leaves) if lf.kind == kind], np.int64)
        groups = [members] if kind == "torus" else [members[i:i + 1] for i in range(len(members))]
        for group in groups:
            if len(group) == 0:
                continue
            owner, pixel = rect_pixels(rects[group], rays.width)
            if len(pixel) == 0:
                continue
            if kind == "mesh":
                pair, t0, t1, f0, f1 = _mesh_rows(leaves[group[0]].params, rays, pixel)
            else:
                pair, t0, t1, f0, f1 = _torus_rows([leaves[i] for i in group], owner, rays, pixel)
            hit_leaf = group[owner[pair]]
            base = hit_leaf.astype(np.int64) << FACE_BITS
            parts.append(Intervals(pixel[pair], t0, t1, base | np.maximum(f0, 0), base | np.maximum(f1, 0),
                                   leaf_op[hit_leaf]))
    return Intervals.concatenate(parts)


def _convex_rows(scene: Scene, rays: Rays, feet: Footprints, rects: np.ndarray, convex: np.ndarray,
                 leaf_op: np.ndarray, numba: bool) -> Intervals:
    from solidgen.csg.raycast import vector

    frames = vector.leaf_frames([scene.leaves[i] for i in convex], rays)
    kind, params, planes, plane_count = frames.kind, frames.params, frames.planes, frames.plane_count
    own_rects = np.ascontiguousarray(rects[convex])
    own = feet.take(convex)
    shape = (own.px, own.py, own.exact, own.outline, own.round)
    if not numba:
        pixel, which, t0, t1, f0, f1 = vector.convex_rows(
            kind, params, planes, plane_count, *frames.frames, *shape,
            own_rects, rays.sx, rays.sy, rays.camera.is_perspective, rays.camera.distance, rays.width)
        hit_leaf = convex[which]
        base = hit_leaf << FACE_BITS
        return Intervals(pixel, t0, t1, base | f0, base | f1, leaf_op[hit_leaf])
    from solidgen.csg.raycast.kernels import convex_rows, span_count

    capacity = int(span_count(*shape, own_rects, rays.sy).sum())
    out = (np.empty(capacity, np.int64), np.empty(capacity, np.int64), np.empty(capacity), np.empty(capacity),
           np.empty(capacity, np.int64), np.empty(capacity, np.int64))
    count = convex_rows(kind, params, planes, plane_count, *frames.frames, *shape, own_rects, rays.sx,
                        rays.sy, rays.camera.is_perspective, rays.camera.distance, rays.width, *out)
    pixel, which, t0, t1, f0, f1 = (a[:count] for a in out)
    hit_leaf = convex[which]
    base = hit_leaf << FACE_BITS
    return Intervals(pixel, t0, t1, base | f0, base | f1, leaf_op[hit_leaf])


def _local_rays(members: list, owner: np.ndarray, rays: Rays, pixel: np.ndarray):
    inverse = np.stack([leaf.inverse for leaf in members])
    if len(members) == 1:
        return rays.local(inverse[:, :3, :3], inverse[:, :3, 3], None, pixel)
    return rays.local(inverse[:, :3, :3], inverse[:, :3, 3], owner, pixel)


def _torus_rows(members: list, owner: np.ndarray, rays: Rays, pixel: np.ndarray):
    from solidgen.csg.raycast.torus import torus_intervals

    o, d = _local_rays(members, owner, rays, pixel)
    return torus_intervals(o, d, np.stack([leaf.params for leaf in members])[owner])


def _mesh_rows(triangles: np.ndarray, rays: Rays, pixel: np.ndarray):
    from solidgen.csg.raycast.bvh import mesh_leaf_intervals

    return mesh_leaf_intervals(triangles, rays.origins_at(pixel), rays.directions_at(pixel))


def _levels(scene: Scene) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Height of every op (leaves 0), its parent (-1 at the root) and whether it is a first child."""
    ops = scene.ops
    height = np.zeros(len(ops), np.int64)
    parent = np.full(len(ops), -1, np.int64)
    first = np.zeros(len(ops), bool)
    order = []
    stack = [scene.root]
    while stack:
        i = stack.pop()
        order.append(i)
        kind, arg = ops[i]
        if kind != "leaf":
            for j, c in enumerate(arg):
                parent[c] = i
                first[c] = j == 0
                stack.append(c)
    for i in reversed(order):  # children before parents
        kind, arg = ops[i]
        if kind != "leaf":
            height[i] = 1 + max(height[c] for c in arg)
    return height, parent, first


def trace_scene(scene: Scene, rays: Rays, *, numba: bool | None = None) -> Hits:
    """The first surface along every ray of `rays` through the scene (with the numba kernels or their
    numpy twins, the same pixels either way; by default as `uses_numba` says)."""
    if numba is None:
        numba = uses_numba(scene, rays)
    h, w = rays.height, rays.width
    n_rays = rays.count
    depth = np.full(n_rays, np.inf)
    surface = np.full(n_rays, -1, np.int64)
    back = np.zeros(n_rays, bool)
    if scene.root is not None and scene.leaves:
        feet = footprints(scene, rays)
        op_rects = _op_rects(scene, feet.rects, w, h)
        leaf_op = np.zeros(len(scene.leaves), np.int64)
        for i, (kind, arg) in enumerate(scene.ops):
            if kind == "leaf":
                leaf_op[arg] = i
        seen = None
        if not numba and walk_front.applies(scene, feet):
            seen = walk_front.first_surface(scene, rays, feet, op_rects[leaf_op], _epsilon(scene))
        if seen is None:
            rows = _leaf_rows(scene, rays, feet, op_rects[leaf_op], leaf_op, numba)
            final = _combine_tree(scene, rows, n_rays, _epsilon(scene), numba)
            seen = front(final, n_rays, rays.t_min)
        depth, surface, back = seen
    leaf = np.where(surface >= 0, surface >> FACE_BITS, -1)
    face = np.where(surface >= 0, surface & ((1 << FACE_BITS) - 1), -1)
    normal = _normals(scene, rays, depth, leaf, face)
    return Hits(depth.reshape(h, w), leaf.reshape(h, w), face.reshape(h, w), normal.reshape(h, w, 3),
                back.reshape(h, w))


def _epsilon(scene: Scene) -> float:
    corners = np.concatenate([leaf.corners for leaf in scene.leaves])
    return 1e-9 * max(1.0, float(np.abs(corners).max()))


def _combine_tree(scene: Scene, rows: Intervals, n_rays: int, eps: float, numba: bool) -> Intervals:
    """Combine the leaves' intervals up to the root (a root union only gathers its children's)."""
    ops = scene.ops
    height, parent, first = _levels(scene)
    code = np.array([OP_CODES.get(kind, UNION) for kind, _ in ops], np.int64)
    arity = np.array([len(arg) if kind != "leaf" else 0 for kind, arg in ops], np.int64)
    root = scene.root
    if ops[root][0] == "leaf":
        return rows
    top = int(height[root]) if ops[root][0] != "union" else int(height[root]) - 1
    safe_parent = np.where(parent >= 0, parent, root)
    parent_height = height[safe_parent]
    buckets: dict[int, list[Intervals]] = {}

    def distribute(part: Intervals) -> None:
        if len(part) == 0:
            return
        level = parent_height[part.owner]
        low, high = int(level.min()), int(level.max())
        if low == high:
            buckets.setdefault(low, []).append(part)
            return
        order = np.argsort(level, kind="stable")
        bounds = np.searchsorted(level[order], np.arange(low, high + 2))
        for value in range(low, high + 1):
            if bounds[value - low + 1] > bounds[value - low]:
                buckets.setdefault(value, []).append(part.take(order[bounds[value - low]:bounds[value - low + 1]]))

    distribute(rows)
    finals: list[Intervals] = []
    for level in range(1, top + 1):
        batch = Intervals.concatenate(buckets.pop(level, []))
        if len(batch) == 0:
            continue
        result = combine(batch, parent=safe_parent, is_first=first, code=code, arity=arity,
                         n_rays=n_rays, eps=eps, numba=numba)
        if level == height[root]:
            finals.append(result)
        else:
            distribute(result)
    if ops[root][0] == "union":
        finals.extend(buckets.pop(int(height[root]), []))
    return Intervals.concatenate(finals)


def _normals(scene: Scene, rays: Rays, depth: np.ndarray, leaf: np.ndarray, face: np.ndarray) -> np.ndarray:
    """World normals at every pixel's hit, facing the viewer: a leaf's local gradient taken to the
    world by the inverse transpose of its matrix (so shears and non-uniform scales stay right), and a
    cut face showing the subtracted surface's normal, flipped. Numpy whichever engine cast the rays
    (a pass over the seen pixels only), so both engines' normals are the same to the bit."""
    normal = np.zeros((rays.count, 3))
    seen = np.flatnonzero(leaf >= 0)
    if len(seen) == 0:
        return normal
    leaves = scene.leaves
    code = np.array([_CONVEX.get(lf.kind, -1) for lf in leaves], np.int64)
    convex = code[leaf[seen]] >= 0
    if convex.any():
        idx = seen[convex]
        width = max([len(lf.params) for lf in leaves if lf.kind == "poly"], default=1)
        planes = np.zeros((len(leaves), width, 4))
        params = np.zeros((len(leaves), 4))
        for i, lf in enumerate(leaves):
            if lf.kind == "poly":
                planes[i, :len(lf.params)] = lf.params
            elif lf.kind in _CONVEX:
                params[i, :len(lf.params)] = lf.params
        inverse = np.ascontiguousarray(np.stack([lf.inverse for lf in leaves]))
        eye, right, up, back = rays.frame()
        from solidgen.csg.raycast import vector

        normal[idx] = vector.convex_normals(idx, leaf[idx], face[idx], depth[idx], code, params, planes, inverse, eye,
                                            right, up, back, rays.sx, rays.sy, rays.camera.is_perspective,
                                            rays.camera.distance, rays.width)
    other = seen[~convex]
    if len(other) == 0:
        return normal
    directions = rays.directions_at(other)
    points = rays.origins_at(other) + depth[other, None] * directions
    for kind in ("torus", "mesh"):
        for lid in [i for i, lf in enumerate(leaves) if lf.kind == kind]:
            m = leaf[other] == lid
            if not m.any():
                continue
            lf = leaves[lid]
            if kind == "mesh":
                tri = lf.params[face[other[m]]]
                normal[other[m]] = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
                continue
            from solidgen.csg.raycast.torus import torus_normals

            linear, offset = lf.inverse[:3, :3], lf.inverse[:3, 3]
            local = points[m] @ linear.T + offset
            n_local = torus_normals(local, np.tile(lf.params, (len(local), 1)))
            normal[other[m]] = n_local @ linear  # the inverse transpose
    n = normal[other]
    length = np.linalg.norm(n, axis=1, keepdims=True)
    n = np.divide(n, length, out=np.zeros_like(n), where=length > 0)
    n[np.einsum("ij,ij->i", n, directions) > 0] *= -1
    normal[other] = n
    return normal
