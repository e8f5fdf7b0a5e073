"""Flatten a CSG tree for ray casting: leaves with world-to-local matrices, and n-ary booleans.

Transforms and colours are pushed down to the leaves, nested unions (and
intersections, and differences of differences) merge into one n-ary node,
empty operands drop out, and `#` / `%` subtrees are set aside to be drawn
as OpenSCAD's preview draws them. Analytic primitives (box, sphere,
cylinder / cone / frustum, torus, convex prisms, pyramids and wedges as
half-space intersections) stay exact; every other leaf (polyhedra,
extrusions, imports, hull and minkowski results) is evaluated to triangles.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from solidgen.csg import nodes as N

# Union-like nodes: their children are unioned (a transform, colour or `#` of several children too).
_UNION_LIKE = (N.Group, N.Union, N.Render, N.MultMatrix, N.Color)
_CONVEX_CANDIDATES = (N.Prism, N.Pyramid, N.Wedge)


@dataclass(eq=False)
class Leaf:
    """One primitive as the ray caster sees it.

    Attributes:
        kind: "poly" (half-space intersection), "sphere", "frustum", "torus" or "mesh".
        inverse: (4, 4) world-to-local matrix (identity for "mesh", whose triangles are in world space).
        params: poly: (P, 4) planes n . x <= d; sphere: [r]; frustum: [z0, z1, r1, r2];
            torus: [R, r]; mesh: (T, 3, 3) triangles.
        color: RGBA of the leaf, or None for the default colour.
        corners: (8, 3) world corners of a box around the leaf.
        face_colors: (T, 4) per-triangle RGBA of a mesh leaf that carries its own colours, else None.
        cut: its surface shows as a cut: it is subtracted an odd number of times (in a later operand of
            a difference, not again in a later operand of one inside that, ...), counted down to the
            first render() (whose mesh's faces are faces again), as OpenSCAD's preview sees it
            (A - (B - C) is (A - B) | (A & C): B's surface shows as a cut, C's as a face).
    """

    kind: str
    inverse: np.ndarray
    params: np.ndarray
    color: tuple[float, ...] | None
    corners: np.ndarray
    face_colors: np.ndarray | None = None
    cut: bool = False


@dataclass(eq=False)
class Scene:
    """A flattened tree: `ops[i]` is ("leaf", leaf index) or (op, child op indices); `root` or None if empty.

    `highlights` and `backgrounds` are the `#` and `%` subtrees, each its own Scene.
    """

    leaves: list[Leaf] = field(default_factory=list)
    ops: list[tuple[str, object]] = field(default_factory=list)
    root: int | None = None
    highlights: list[Scene] = field(default_factory=list)
    backgrounds: list[Scene] = field(default_factory=list)


_CORNER_PICK = np.array([[x, y, z] for x in (0, 3) for y in (1, 4) for z in (2, 5)])  # into (lo, hi)


def _box_corners(lo: np.ndarray, hi: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """(L, 8, 3) world corners of boxes [lo, hi] (L, 3) under their (L, 4, 4) matrices, x slowest."""
    corners = np.concatenate([lo, hi], axis=1)[:, _CORNER_PICK]
    return corners @ matrix[:, :3, :3].transpose(0, 2, 1) + matrix[:, None, :3, 3]


_BOX_TEMPLATE = np.vstack([np.column_stack([-np.eye(3), np.zeros(3)]), np.column_stack([np.eye(3), np.zeros(3)])])


def _box_planes(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """The six planes -x <= -lo, ..., +z <= hi of a box (as a stack of -I | -lo over I | hi)."""
    planes = _BOX_TEMPLATE.copy()
    planes[:3, 3] = -lo
    planes[3:, 3] = hi
    return planes


def _is_translation(matrix: tuple) -> bool:
    """Whether a node's 4x4 (rows of floats) leaves directions as they are (a translate)."""
    return matrix[0][:3] == (1.0, 0.0, 0.0) and matrix[1][:3] == (0.0, 1.0, 0.0) and matrix[2][:3] == (0.0, 0.0, 1.0)


def _convex_planes(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray | None:
    """The distinct face planes (n . x <= d) of a closed mesh, or None when it is not convex."""
    tri = vertices[faces]
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(normals, axis=1)
    keep = length > 1e-12 * max(1.0, float(np.abs(vertices).max()) ** 2)
    normals = normals[keep] / length[keep, None]
    d = np.einsum("ij,ij->i", normals, tri[keep, 0])
    scale = max(1.0, float(np.abs(vertices).max()))
    if (vertices @ normals.T - d).max() > 1e-9 * scale:
        return None
    planes = np.column_stack([normals, d])
    rounded = np.round(planes / [1e-9, 1e-9, 1e-9, 1e-9 * scale])
    _, first = np.unique(rounded, axis=0, return_index=True)
    return planes[np.sort(first)]


class _Builder:
    def __init__(self, scene: Scene, root_scene: Scene) -> None:
        self.scene = scene
        self.root_scene = root_scene  # where # and % subtrees are collected
        # per leaf: its matrix, local box (lo, hi) and whether its inverse is the matrix's (else identity)
        self.frames: list[tuple[np.ndarray, np.ndarray, np.ndarray, bool]] = []

    def _add_op(self, op: str, children: list[int]) -> int:
        self.scene.ops.append((op, children))
        return len(self.scene.ops) - 1

    def _add_leaf(self, kind: str, params: np.ndarray, color: tuple[float, ...] | None, m: np.ndarray,
                  lo: np.ndarray, hi: np.ndarray, cut: bool, *, local: bool = True,
                  face_colors: np.ndarray | None = None) -> int:
        """A leaf whose box [lo, hi] is in the frame `m` maps to the world; its params in that frame
        (`local`) or in the world's. Inverses and corners come in one batch (`finish`)."""
        self.scene.leaves.append(Leaf(kind, None, params, color, None, face_colors, cut))  # type: ignore[arg-type]
        self.frames.append((m, np.asarray(lo, dtype=np.float64), np.asarray(hi, dtype=np.float64), local))
        return self._add_op("leaf", len(self.scene.leaves) - 1)

    def finish(self) -> None:
        """Every leaf's world-to-local matrix and world corners, each one numpy call for all leaves
        (per leaf, those calls were most of a 400-leaf scene's build)."""
        if not self.frames:
            return
        matrices = np.stack([f[0] for f in self.frames])
        corners = _box_corners(np.stack([f[1] for f in self.frames]), np.stack([f[2] for f in self.frames]), matrices)
        local = np.array([f[3] for f in self.frames])
        inverses = np.broadcast_to(np.eye(4), matrices.shape).copy()
        if local.any():
            inverses[local] = np.linalg.inv(matrices[local])
        for leaf, inverse, box in zip(self.scene.leaves, inverses, corners):
            leaf.inverse, leaf.corners = inverse, box
        self.frames.clear()

    def _combine(self, op: str, items: list[int | None]) -> int | None:
        ops = self.scene.ops
        if op == "union":
            kids: list[int] = []
            for item in items:
                if item is None:
                    continue
                kids.extend(ops[item][1] if ops[item][0] == "union" else [item])  # type: ignore[arg-type]
            if not kids:
                return None
            return kids[0] if len(kids) == 1 else self._add_op("union", kids)
        if op == "intersection":
            if not items or any(item is None for item in items):
                return None
            kids = []
            for item in items:
                kids.extend(ops[item][1] if ops[item][0] == "intersection" else [item])  # type: ignore
            return kids[0] if len(kids) == 1 else self._add_op("intersection", kids)
        first, rest = (items[0] if items else None), [i for i in items[1:] if i is not None]
        if first is None:
            return None
        if not rest:
            return first
        # a - (b | c) is a - b - c: subtrahends flat, so a difference of leaves stays one (front.py walks those)
        rest = [kid for item in rest for kid in (ops[item][1] if ops[item][0] == "union" else [item])]  # type: ignore
        if ops[first][0] == "difference":  # (a - b) - c is a - (b | c)
            return self._add_op("difference", list(ops[first][1]) + rest)  # type: ignore[arg-type]
        return self._add_op("difference", [first, *rest])

    def build(self, root: N.Node, matrix: np.ndarray, color: tuple[float, ...] | None) -> int | None:
        """The op index of `root` under `matrix` and `color`; iterative, so deep trees are fine."""
        results: list[int | None] = []
        # each node with its matrix, colour, whether its leaves are cuts (Leaf.cut) and whether it is
        # inside a render(), and for an inner node whose children are done, its op and their count
        work: list[tuple] = [(root, matrix, color, False, False, None)]
        while work:
            node, m, c, cut, rendered, pending = work.pop()
            if pending is not None:  # all children done: combine them
                op, count = pending
                items = results[len(results) - count:]
                del results[len(results) - count:]
                results.append(self._combine(op, items))
                continue
            expanded = self._expand(node, m, c, cut)
            if not isinstance(expanded, tuple):
                results.append(expanded)
                continue
            op, children = expanded
            inside = rendered or isinstance(node, N.Render)
            work.append((node, m, c, cut, rendered, (op, len(children))))
            work.extend((child, cm, cc, cut != (op == "difference" and j > 0 and not inside), inside, None)
                        for j, (child, cm, cc) in reversed(list(enumerate(children))))
        return results[0]

    def _expand(self, node: N.Node, m: np.ndarray, c: tuple[float, ...] | None, cut: bool):
        """A leaf's op index (or None), or (op, [(child, matrix, colour)]) for an inner node."""
        if isinstance(node, N.Modifier):
            sub = build_scene(node.children[0], matrix=m, color=c, collect_into=self.root_scene)
            (self.root_scene.highlights if node.kind == "#" else self.root_scene.backgrounds).append(sub)
            return ("union", [(node.children[0], m, c)]) if node.kind == "#" else None
        if isinstance(node, N.MultMatrix):
            local = np.asarray(node.matrix, dtype=np.float64)
            if not np.isfinite(local).all() or (not _is_translation(node.matrix) and np.linalg.det(local[:3, :3]) == 0):
                return None  # OpenSCAD removes the object
            m = m @ local
        if isinstance(node, N.Color):
            c = tuple(node.rgba)
        if isinstance(node, (*_UNION_LIKE, N.Difference, N.Intersection)):
            op = ("difference" if isinstance(node, N.Difference) else
                  "intersection" if isinstance(node, N.Intersection) else "union")
            for child in node.children:
                if child.dim == 0:  # nothing solid inside, but maybe `%` subtrees to show
                    self.build(child, m, c)
            # Operands as csg.evaluate takes them: solids only (2D children and `%` ones drop out).
            return op, [(child, m, c) for child in node.children if child.dim == 3]
        return self._leaf(node, m, c, cut)

    def _leaf(self, node: N.Node, m: np.ndarray, c: tuple[float, ...] | None, cut: bool) -> int | None:
        if node.dim != 3:
            return None
        if isinstance(node, N.Cube):
            size = np.asarray(node.size, dtype=np.float64)
            if size.min() <= 0:
                return None
            lo = -size / 2 if node.center else np.zeros(3)
            hi = lo + size
            return self._add_leaf("poly", _box_planes(lo, hi), c, m, lo, hi, cut)
        if isinstance(node, N.Sphere):
            if not node.r > 0:
                return None
            r = float(node.r)
            return self._add_leaf("sphere", np.array([r]), c, m, np.full(3, -r), np.full(3, r), cut)
        if isinstance(node, N.Cylinder):
            h, r1, r2 = float(node.h), float(node.r1), float(node.r2)
            if not (h > 0 and r1 >= 0 and r2 >= 0 and max(r1, r2) > 0):
                return None
            z0 = -h / 2 if node.center else 0.0
            r = max(r1, r2)
            return self._add_leaf("frustum", np.array([z0, z0 + h, r1, r2]), c, m, np.array([-r, -r, z0]),
                                  np.array([r, r, z0 + h]), cut)
        if isinstance(node, N.Torus) and 0 < node.r < node.R:
            big, small = float(node.R), float(node.r)
            reach = big + small
            return self._add_leaf("torus", np.array([big, small]), c, m, np.array([-reach, -reach, -small]),
                                  np.array([reach, reach, small]), cut)
        return self._evaluated_leaf(node, m, c, cut)

    def _evaluated_leaf(self, node: N.Node, m: np.ndarray, c: tuple[float, ...] | None, cut: bool) -> int | None:
        """Any other leaf: its evaluated triangles (convex ones become half-spaces)."""
        from solidgen.csg.evaluate import evaluate_solid

        solid = evaluate_solid(node)
        if solid.is_empty():
            return None
        mesh = solid.to_mesh()
        vertices, faces = np.asarray(mesh.vertices, dtype=np.float64), np.asarray(mesh.faces)
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        if isinstance(node, _CONVEX_CANDIDATES) and not solid.colors:
            planes = _convex_planes(vertices, faces)
            if planes is not None:
                return self._add_leaf("poly", planes, c, m, lo, hi, cut)
        world = vertices @ m[:3, :3].T + m[:3, 3]
        if np.linalg.det(m[:3, :3]) < 0:  # a mirror turns the triangles inside out
            faces = faces[:, ::-1]
        face_colors = None
        if solid.colors:
            default = (*(c[:3] if c else _default_rgb()), 1.0)
            face_colors = np.asarray(solid.to_mesh(default_color=default).face_colors, dtype=np.float64)
        return self._add_leaf("mesh", world[faces], c, m, lo, hi, cut, local=False, face_colors=face_colors)


def _default_rgb() -> tuple[float, float, float]:
    from solidgen.render import colors

    return colors.FACE


def build_scene(node: N.Node, *, matrix: np.ndarray | None = None, color: tuple[float, ...] | None = None,
                collect_into: Scene | None = None) -> Scene:
    """The flattened Scene of a 3D CSG tree (a 2D tree gives an empty one)."""
    scene = Scene()
    builder = _Builder(scene, collect_into if collect_into is not None else scene)
    scene.root = builder.build(node, np.eye(4) if matrix is None else matrix, color)
    builder.finish()
    return scene
