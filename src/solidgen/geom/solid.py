"""Solid: a closed, oriented 2-manifold in 3D over manifold3d.Manifold, with colours.

Colours ride on manifold's original IDs: a coloured part is marked as an
original mesh and `colors` maps its ID to RGBA, so colours survive booleans
(the triangles of a cut keep the ID of the solid they came from).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

import manifold3d as m3d
import numpy as np

from solidgen.errors import GeometryError

if TYPE_CHECKING:
    import trimesh

    from solidgen.geom.mesh import Mesh

RGBA = tuple[float, float, float, float]


class Solid:
    """An immutable closed solid. Booleans are `|` `-` `&`; transforms return new solids."""

    __slots__ = ("manifold", "colors")

    def __init__(self, manifold: m3d.Manifold | None = None,
                 colors: Mapping[int, RGBA] | None = None) -> None:
        self.manifold = manifold if manifold is not None else m3d.Manifold()
        self.colors: dict[int, RGBA] = dict(colors or {})

    # -- construction -------------------------------------------------------------

    @classmethod
    def empty(cls) -> Solid:
        return cls()

    @classmethod
    def from_arrays(cls, vertices: np.ndarray, faces: np.ndarray, *, what: str = "mesh") -> Solid:
        """Build from vertices and CCW triangles; GeometryError naming the kernel status if invalid."""
        # The kernel's bindings need writeable C arrays; Mesh's are read-only.
        verts = np.require(np.reshape(vertices, (-1, 3)), np.float64, ["C", "W"])
        tris = np.require(np.reshape(faces, (-1, 3)), np.uint64, ["C", "W"])
        if len(tris) == 0:
            return cls()
        solid = m3d.Manifold(m3d.Mesh64(vert_properties=verts, tri_verts=tris))
        status = solid.status()
        if status != m3d.Error.NoError:
            raise GeometryError(f"{what} is not a closed oriented manifold (manifold3d: {status.name})")
        return cls(solid)

    @classmethod
    def from_mesh(cls, mesh: Mesh) -> Solid:
        """The solid a watertight Mesh bounds; its face colours are kept where present."""
        welded = mesh.merged()
        solid = cls.from_arrays(welded.vertices, welded.faces)
        if mesh.face_colors is None or solid.is_empty():
            return solid
        # One run (original ID) per distinct colour, so colours survive later booleans.
        colors = np.asarray(mesh.face_colors, np.float32)
        palette, which = np.unique(colors, axis=0, return_inverse=True)
        order = np.argsort(which.reshape(-1), kind="stable")
        first = m3d.Manifold.reserve_ids(len(palette))
        run_index = np.searchsorted(which.reshape(-1)[order], np.arange(len(palette) + 1)).astype(np.uint64)
        run_index *= 3
        mesh64 = m3d.Mesh64(
            vert_properties=np.array(welded.vertices), tri_verts=np.ascontiguousarray(welded.faces[order], np.uint64),
            run_index=run_index,
            run_original_id=np.arange(first, first + len(palette), dtype=np.uint32))
        built = m3d.Manifold(mesh64)
        if built.status() != m3d.Error.NoError:
            raise GeometryError(f"mesh is not a closed oriented manifold (manifold3d: {built.status().name})")
        return cls(built, {first + i: tuple(float(x) for x in palette[i]) for i in range(len(palette))})

    @classmethod
    def from_trimesh(cls, mesh: trimesh.Trimesh) -> Solid:
        from solidgen.geom.mesh import Mesh

        return cls.from_mesh(Mesh.from_trimesh(mesh))

    # -- measures -----------------------------------------------------------------

    def is_empty(self) -> bool:
        return self.manifold.is_empty()

    def volume(self) -> float:
        return float(self.manifold.volume())

    def area(self) -> float:
        return float(self.manifold.surface_area())

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """(min corner, max corner); zeros for an empty solid."""
        if self.is_empty():
            return np.zeros(3), np.zeros(3)
        b = np.asarray(self.manifold.bounding_box(), dtype=np.float64)
        return b[:3], b[3:]

    def genus(self) -> int:
        return int(self.manifold.genus())

    @property
    def n_triangles(self) -> int:
        return int(self.manifold.num_tri())

    @property
    def n_vertices(self) -> int:
        return int(self.manifold.num_vert())

    def is_watertight(self) -> bool:
        """Always true of a non-empty Solid: the kernel guarantees a closed manifold."""
        return not self.is_empty()

    # -- booleans -----------------------------------------------------------------

    def _with(self, manifold: m3d.Manifold, *others: Solid) -> Solid:
        colors = dict(self.colors)
        for o in others:
            colors.update(o.colors)
        return Solid(manifold, colors)

    def __or__(self, other: Solid) -> Solid:
        return self._with(self.manifold + other.manifold, other)

    def __sub__(self, other: Solid) -> Solid:
        return self._with(self.manifold - other.manifold, other)

    def __and__(self, other: Solid) -> Solid:
        return self._with(self.manifold ^ other.manifold, other)

    @staticmethod
    def boolean(solids: Iterable[Solid], op: str) -> Solid:
        """n-ary 'union', 'difference' (first minus the rest) or 'intersection', batched."""
        solids = list(solids)
        if not solids:
            return Solid()
        kind = {"union": m3d.OpType.Add, "difference": m3d.OpType.Subtract,
                "intersection": m3d.OpType.Intersect}[op]
        result = m3d.Manifold.batch_boolean([s.manifold for s in solids], kind)
        return solids[0]._with(result, *solids[1:])

    # -- transforms ---------------------------------------------------------------

    def transform(self, matrix: np.ndarray) -> Solid:
        """Apply a 4x4 or 3x4 affine matrix (shear and mirror included)."""
        m = np.asarray(matrix, dtype=np.float64)[:3, :4]
        return Solid(self.manifold.transform(m), self.colors)

    def translate(self, v: Iterable[float]) -> Solid:
        return Solid(self.manifold.translate(tuple(float(x) for x in v)), self.colors)

    def color(self, rgba: RGBA) -> Solid:
        """Colour the parts that have no colour yet (the innermost colour wins, as in OpenSCAD)."""
        rgba = tuple(float(x) for x in rgba)
        if not self.colors:
            fresh = self.manifold.as_original()
            return Solid(fresh, {int(fresh.original_id()): rgba})
        mesh = self.manifold.to_mesh64()
        ids = np.asarray(mesh.run_original_id, dtype=np.uint32).copy()
        uncoloured = [i for i, v in enumerate(ids) if int(v) not in self.colors]
        if not uncoloured:
            return self
        new_id = m3d.Manifold.reserve_ids(1)
        ids[uncoloured] = new_id
        rebuilt = m3d.Manifold(m3d.Mesh64(
            vert_properties=np.array(mesh.vert_properties, np.float64),
            tri_verts=np.array(mesh.tri_verts, np.uint64),
            run_index=np.array(mesh.run_index, np.uint64), run_original_id=ids,
            run_transform=np.array(mesh.run_transform, np.float64),
            face_id=np.array(mesh.face_id, np.uint64)))
        colors = dict(self.colors)
        colors[int(new_id)] = rgba
        return Solid(rebuilt, colors)

    # -- conversions --------------------------------------------------------------

    def to_mesh(self, *, default_color: RGBA = (1.0, 1.0, 1.0, 1.0)) -> Mesh:
        """Indexed triangles, with per-face colours when any part is coloured.

        Args:
            default_color: the colour of uncoloured parts of a partly coloured solid.
        """
        from solidgen.geom.mesh import Mesh

        mesh = self.manifold.to_mesh64()
        verts = np.asarray(mesh.vert_properties, dtype=np.float64)[:, :3]
        faces = np.asarray(mesh.tri_verts, dtype=np.int64)
        colors = None
        if self.colors:
            colors = np.tile(np.asarray(default_color, np.float32), (len(faces), 1))
            run_index = np.asarray(mesh.run_index, dtype=np.int64) // 3
            for k, oid in enumerate(np.asarray(mesh.run_original_id)):
                rgba = self.colors.get(int(oid))
                if rgba is not None:
                    colors[run_index[k]:run_index[k + 1]] = rgba
        return Mesh(verts, faces, colors)

    def to_trimesh(self) -> trimesh.Trimesh:
        return self.to_mesh().to_trimesh()

    def __repr__(self) -> str:
        if self.is_empty():
            return "Solid(empty)"
        return f"Solid({self.n_triangles} triangles, volume={self.volume():.6g})"
