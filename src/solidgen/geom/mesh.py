"""Mesh: indexed triangles as files and scanners give them (may be open or messy)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from solidgen.errors import InvalidArgument

if TYPE_CHECKING:
    import trimesh

    from solidgen.geom.solid import Solid


@dataclass(frozen=True, eq=False)
class Mesh:
    """Indexed triangle mesh; immutable. Nothing is assumed about its topology.

    Attributes:
        vertices: (n, 3) float64 positions.
        faces: (m, 3) int64 vertex indices, counter-clockwise seen from outside.
        face_colors: (m, 4) float32 RGBA in [0, 1], or None when uncoloured.
    """

    vertices: np.ndarray
    faces: np.ndarray
    face_colors: np.ndarray | None = None

    def __post_init__(self) -> None:
        v = np.ascontiguousarray(self.vertices, dtype=np.float64).reshape(-1, 3)
        f = np.ascontiguousarray(self.faces, dtype=np.int64).reshape(-1, 3)
        if len(f) and (f.min() < 0 or f.max() >= len(v)):
            bad = int(np.argmax((f < 0).any(axis=1) | (f >= len(v)).any(axis=1)))
            raise InvalidArgument(
                f"face {bad} refers to vertex {f[bad].tolist()}, but there are {len(v)} vertices")
        c = self.face_colors
        if c is not None:
            c = np.asarray(c, dtype=np.float32)
            if c.shape != (len(f), 4):
                raise InvalidArgument(f"face_colors must be ({len(f)}, 4) RGBA, got {c.shape}")
        v.setflags(write=False)
        f.setflags(write=False)
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "faces", f)
        object.__setattr__(self, "face_colors", c)

    @classmethod
    def empty(cls) -> Mesh:
        return cls(np.zeros((0, 3)), np.zeros((0, 3), dtype=np.int64))

    # -- measures -----------------------------------------------------------------

    @property
    def n_vertices(self) -> int:
        return len(self.vertices)

    @property
    def n_faces(self) -> int:
        return len(self.faces)

    def is_empty(self) -> bool:
        return len(self.faces) == 0

    def triangles(self) -> np.ndarray:
        """(m, 3, 3) corner positions of every face."""
        return self.vertices[self.faces]

    def face_normals(self) -> np.ndarray:
        """Unit normals (zero for degenerate faces)."""
        t = self.triangles()
        n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        length = np.linalg.norm(n, axis=1, keepdims=True)
        return np.divide(n, length, out=np.zeros_like(n), where=length > 0)

    def area(self) -> float:
        t = self.triangles()
        return float(0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1).sum())

    def volume(self) -> float:
        """Signed enclosed volume (divergence theorem); meaningful when watertight."""
        t = self.triangles()
        return float(np.einsum("ij,ij->i", t[:, 0], np.cross(t[:, 1], t[:, 2])).sum() / 6.0)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(min corner, max corner) of the vertices that faces use."""
        if self.is_empty():
            return np.zeros(3), np.zeros(3)
        used = np.zeros(len(self.vertices), dtype=bool)
        used[self.faces.reshape(-1)] = True
        v = self.vertices[used]
        return v.min(axis=0), v.max(axis=0)

    # -- topology -----------------------------------------------------------------

    def merged(self, tolerance: float = 0.0) -> Mesh:
        """Same triangles with coincident vertices (within `tolerance`) welded into one."""
        if tolerance > 0:
            key = np.round(self.vertices / tolerance).astype(np.int64)
        else:
            key = self.vertices
        unique, inverse = np.unique(key, axis=0, return_inverse=True)
        inverse = inverse.reshape(-1)
        first = np.full(len(unique), -1, dtype=np.int64)
        first[inverse[::-1]] = np.arange(len(self.vertices))[::-1]
        return Mesh(self.vertices[first], inverse[self.faces], self.face_colors)

    def _edge_counts(self) -> tuple[np.ndarray, np.ndarray]:
        """Undirected edge use counts and directed-edge duplicate counts."""
        f = self.faces
        directed = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
        undirected = np.sort(directed, axis=1)
        _, und_counts = np.unique(undirected, axis=0, return_counts=True)
        _, dir_counts = np.unique(directed, axis=0, return_counts=True)
        return und_counts, dir_counts

    def edge_report(self) -> dict[str, int]:
        """Counts of boundary (1 face), manifold (2 faces) and non-manifold (3+) edges."""
        if self.is_empty():
            return {"edges": 0, "boundary": 0, "manifold": 0, "non_manifold": 0, "misoriented": 0}
        und, directed = self._edge_counts()
        return {
            "edges": int(len(und)),
            "boundary": int((und == 1).sum()),
            "manifold": int((und == 2).sum()),
            "non_manifold": int((und > 2).sum()),
            "misoriented": int((directed > 1).sum()),
        }

    def is_watertight(self) -> bool:
        """Every edge is shared by exactly two faces that traverse it in opposite directions."""
        if self.is_empty():
            return False
        r = self.merged().edge_report()
        return r["boundary"] == 0 and r["non_manifold"] == 0 and r["misoriented"] == 0

    def euler_characteristic(self) -> int:
        m = self.merged()
        used = len(np.unique(m.faces))
        return used - m.edge_report()["edges"] + m.n_faces

    def genus(self) -> int:
        """Genus of a watertight single-component mesh, from Euler's formula V - E + F = 2 - 2g."""
        return (2 - self.euler_characteristic()) // 2

    # -- conversions --------------------------------------------------------------

    def transformed(self, matrix: np.ndarray) -> Mesh:
        """Apply a 4x4 (or 3x4) affine matrix; faces flip when the matrix mirrors."""
        m = np.asarray(matrix, dtype=np.float64)
        v = self.vertices @ m[:3, :3].T + m[:3, 3]
        f = self.faces if np.linalg.det(m[:3, :3]) >= 0 else self.faces[:, ::-1]
        return Mesh(v, f, self.face_colors)

    def with_color(self, rgba: tuple[float, float, float, float] | None) -> Mesh:
        if rgba is None:
            return Mesh(self.vertices, self.faces)
        return Mesh(self.vertices, self.faces, np.tile(np.asarray(rgba, np.float32), (self.n_faces, 1)))

    @staticmethod
    def concatenate(meshes: list[Mesh]) -> Mesh:
        """One mesh holding all the given meshes' triangles (no welding)."""
        meshes = [m for m in meshes if not m.is_empty()]
        if not meshes:
            return Mesh.empty()
        offsets = np.cumsum([0] + [m.n_vertices for m in meshes[:-1]])
        faces = np.concatenate([m.faces + o for m, o in zip(meshes, offsets)])
        colors = None
        if any(m.face_colors is not None for m in meshes):
            default = np.array([1, 1, 1, 1], np.float32)
            colors = np.concatenate([
                m.face_colors if m.face_colors is not None else np.tile(default, (m.n_faces, 1))
                for m in meshes])
        return Mesh(np.concatenate([m.vertices for m in meshes]), faces, colors)

    def to_solid(self) -> Solid:
        """The closed solid these triangles bound; GeometryError if they are not a manifold."""
        from solidgen.geom.solid import Solid

        return Solid.from_mesh(self)

    def to_trimesh(self) -> trimesh.Trimesh:
        import trimesh

        kwargs = {}
        if self.face_colors is not None:
            kwargs["face_colors"] = np.round(self.face_colors * 255).astype(np.uint8)
        return trimesh.Trimesh(self.vertices.copy(), self.faces.copy(), process=False, **kwargs)

    @classmethod
    def from_trimesh(cls, mesh: trimesh.Trimesh) -> Mesh:
        colors = None
        visual = getattr(mesh, "visual", None)
        if visual is not None and getattr(visual, "kind", None) == "face":
            colors = np.asarray(visual.face_colors, np.float32) / 255.0
        elif visual is not None and getattr(visual, "kind", None) == "vertex":
            vc = np.asarray(visual.vertex_colors, np.float32) / 255.0
            colors = vc[np.asarray(mesh.faces)].mean(axis=1)
        return cls(np.asarray(mesh.vertices), np.asarray(mesh.faces), colors)

    def __repr__(self) -> str:
        return f"Mesh({self.n_vertices} vertices, {self.n_faces} faces)"
