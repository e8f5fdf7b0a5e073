"""Wavefront OBJ: `v` and `f` lines (polygons fanned into triangles, negative and `v/vt/vn` indices).

Colours travel as the common "v x y z r g b" extension: written when the mesh
has face colours (a vertex is split where faces of different colours meet), and
read back as face colours; alpha is not kept. Materials (.mtl) are not read.
"""

from __future__ import annotations

import itertools
import os
import re

import numpy as np

from solidgen.errors import FileFormatError
from solidgen.geom.mesh import Mesh
from solidgen.io.faces import polygons_to_triangles
from solidgen.io.text import decode_text, format_rows, line_at, numbers

_V = re.compile(r"^[ \t]*v[ \t]+([^\n#]*)", re.M)
_F = re.compile(r"^[ \t]*f[ \t]+([^\n#]*)", re.M)
_AFTER_SLASH = re.compile(r"/[^ \t\r\n]*")


def encode(mesh: Mesh) -> bytes:
    """The mesh as OBJ text, 1-based indices; vertex colours when the mesh is coloured."""
    if mesh.face_colors is None:
        body = format_rows("v %r %r %r\n", mesh.vertices)
        count = mesh.n_vertices
        faces = mesh.faces
    else:
        # One vertex per (position, colour) pair, so each face's corners carry its colour.
        palette, which = np.unique(mesh.face_colors, axis=0, return_inverse=True)
        key = mesh.faces * len(palette) + which.reshape(-1, 1)
        corners, faces = np.unique(key, return_inverse=True)
        rows = np.column_stack([mesh.vertices[corners // len(palette)],
                                palette[corners % len(palette), :3].astype(np.float64)])
        body = format_rows("v %r %r %r %.6g %.6g %.6g\n", rows)
        count = len(rows)
        faces = faces.reshape(-1, 3)
    head = f"# written by solidgen\n# {count} vertices, {len(faces)} faces\n"
    return (head + body + format_rows("f %d %d %d\n", faces + 1)).encode("utf-8")


def decode(data: bytes, path: str | os.PathLike) -> Mesh:
    """A Mesh from OBJ bytes.

    Raises:
        FileFormatError: naming the line of a bad number, a zero or out-of-range
            index, or saying that there are no vertices at all.
    """
    text = decode_text(data)
    v_lines = list(_V.finditer(text))
    if not v_lines:
        raise FileFormatError(path, "no vertices: an OBJ file needs 'v x y z' lines")
    vertices, colors = _vertices(text, v_lines, path)
    f_lines = list(_F.finditer(text))
    if not f_lines:
        return Mesh(vertices, np.zeros((0, 3), np.int64))
    rows = [line.split() for line in _AFTER_SLASH.sub("", "\n".join(m.group(1) for m in f_lines)).split("\n")]
    counts = np.fromiter(map(len, rows), dtype=np.int64, count=len(rows))
    ends = np.cumsum(counts)

    def face_line(p: int) -> dict:
        return {"line": line_at(text, f_lines[p].start())}

    def token_line(k: int) -> dict:
        return face_line(int(np.searchsorted(ends, k, side="right")))

    indices = numbers(list(itertools.chain.from_iterable(rows)), path, token_line, integer=True)
    if (indices == 0).any():
        raise FileFormatError(path, "vertex index 0: OBJ counts vertices from 1 (or from -1 backwards)",
                              **token_line(int(np.argmax(indices == 0))))
    # A negative index counts back from the last vertex defined above the face's line.
    defined = np.searchsorted([m.start() for m in v_lines], [m.start() for m in f_lines])
    before = np.repeat(defined, counts)
    resolved = np.where(indices > 0, indices - 1, before + indices)
    if (resolved < 0).any():
        k = int(np.argmax(resolved < 0))
        raise FileFormatError(path, f"vertex index {indices[k]} reaches back past the first vertex: "
                              f"only {before[k]} vertices are defined above this line", **token_line(k))
    faces, _ = polygons_to_triangles(resolved, counts, len(vertices), path, face_line, base=1)
    face_colors = None if colors is None else colors[faces].mean(axis=1)
    return Mesh(vertices, faces, face_colors)


def _vertices(text: str, v_lines: list[re.Match],
              path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray | None]:
    """Positions (n, 3) and, when every vertex has "x y z r g b", RGBA colours (n, 4)."""
    rows = [m.group(1).split() for m in v_lines]
    widths = np.fromiter(map(len, rows), dtype=np.int64, count=len(rows))
    if widths.min() < 3:
        k = int(np.argmin(widths))
        raise FileFormatError(path, f"a vertex needs 3 coordinates, found {len(rows[k])}",
                              line=line_at(text, v_lines[k].start()))
    width = 6 if (widths == 6).all() else 3

    def where(i: int) -> dict:
        return {"line": line_at(text, v_lines[i // width].start())}

    tokens = list(itertools.chain.from_iterable(row[:width] for row in rows))
    table = numbers(tokens, path, where).reshape(-1, width)
    if width == 3:
        return table, None
    colors = np.ones((len(table), 4), np.float32)
    colors[:, :3] = table[:, 3:]
    return table[:, :3], colors
