"""OFF (Geomview's Object File Format), with COFF vertex colours and per-face colours.

A face line is "n i1 .. in [r g b [a]]", colours as 0-255 integers or 0-1
floats; polygons are fanned into triangles; '#' starts a comment. Written as
plain OFF with triangles and, for a coloured mesh, "3 a b c r g b a" in 0-255.
"""

from __future__ import annotations

import itertools
import os
import re

import numpy as np

from solidgen.errors import FileFormatError
from solidgen.geom.mesh import Mesh
from solidgen.io.faces import polygons_to_triangles
from solidgen.io.text import decode_text, format_rows, numbers

_KEYWORD = re.compile(r"(ST)?(C)?(N)?(4)?(n)?OFF", re.I)
_COMMENT = re.compile(r"#[^\n]*")
_FLOAT_SIGN = re.compile(r"[.eE]")


def encode(mesh: Mesh) -> bytes:
    """The mesh as OFF text; face colours as 0-255 RGBA after each face's indices."""
    head = f"OFF\n# written by solidgen\n{mesh.n_vertices} {mesh.n_faces} 0\n"
    vertices = format_rows("%r %r %r\n", mesh.vertices)
    if mesh.face_colors is None:
        faces = format_rows("3 %d %d %d\n", mesh.faces)
    else:
        rgba = np.round(np.clip(mesh.face_colors, 0, 1) * 255).astype(np.int64)
        faces = format_rows("3 %d %d %d %d %d %d %d\n", np.column_stack([mesh.faces, rgba]))
    return (head + vertices + faces).encode("utf-8")


def decode(data: bytes, path: str | os.PathLike) -> Mesh:
    """A Mesh from OFF bytes; COFF vertex colours become face colours (the corners' mean).

    Raises:
        FileFormatError: naming the line of a bad header, count, number or index.
    """
    lines = _COMMENT.sub("", decode_text(data)).split("\n")
    rows = [(number, line.split()) for number, line in enumerate(lines, 1) if line.strip()]
    keyword, n_vertices, n_faces, at = _header(rows, path)
    vertex_rows = _take(rows, at, n_vertices, "vertex", path)
    face_rows = _take(rows, at + n_vertices, n_faces, "face", path)
    colored, has_normals = bool(keyword and keyword.group(2)), bool(keyword and keyword.group(3))
    vertices, vertex_colors = _vertices(vertex_rows, colored, has_normals, path)
    return _faces(face_rows, vertices, vertex_colors, path)


def _header(rows: list, path: str | os.PathLike) -> tuple[re.Match | None, int, int, int]:
    """The OFF keyword (None where it is left out), vertex and face counts, and the first data row."""
    if not rows:
        raise FileFormatError(path, "nothing but comments: an OFF file starts with 'OFF' and the counts")
    number, tokens = rows[0]
    keyword = _KEYWORD.fullmatch(tokens[0])
    if not keyword and not tokens[0].isdigit():
        raise FileFormatError(path, f"not an OFF file: expected 'OFF', found {tokens[0][:20]!r}", line=number)
    if keyword and (keyword.group(4) or keyword.group(5)):
        raise FileFormatError(path, f"{tokens[0]}: only 3D OFF is supported, not 4D or nOFF", line=number)
    counts, at = (tokens[1:] if keyword else tokens), 1
    if keyword and not counts:
        if len(rows) < 2:
            raise FileFormatError(path, "the file ends before the vertex and face counts", line=number)
        (number, counts), at = rows[1], 2
    if len(counts) < 2:
        raise FileFormatError(path, f"expected the counts 'vertices faces edges', found {' '.join(counts)!r}",
                              line=number)
    n_vertices, n_faces = (int(n) for n in numbers(counts[:2], path, lambda _: {"line": number}, integer=True))
    if n_vertices < 0 or n_faces < 0:
        raise FileFormatError(path, "vertex and face counts must not be negative", line=number)
    return keyword, n_vertices, n_faces, at


def _take(rows: list, start: int, count: int, what: str, path: str | os.PathLike) -> list:
    taken = rows[start:start + count]
    if len(taken) < count:
        last = rows[-1][0]
        raise FileFormatError(
            path, f"the header promises {count} {what} lines, the file ends after {len(taken)}", line=last)
    return taken


def _vertices(rows: list, colored: bool, has_normals: bool,
              path: str | os.PathLike) -> tuple[np.ndarray, np.ndarray | None]:
    """Positions, and RGBA vertex colours for COFF files whose vertex lines all carry them."""
    if not rows:
        return np.zeros((0, 3)), None
    widths = np.fromiter((len(t) for _, t in rows), dtype=np.int64, count=len(rows))
    if widths.min() < 3:
        k = int(np.argmin(widths))
        raise FileFormatError(path, f"a vertex needs 3 coordinates, found {widths[k]}", line=rows[k][0])
    start = 6 if has_normals else 3
    width = int(widths[0]) if colored and (widths == widths[0]).all() and widths[0] >= start + 3 else 3

    def where(i: int) -> dict:
        return {"line": rows[i // width][0]}

    table = numbers(list(itertools.chain.from_iterable(t[:width] for _, t in rows)), path, where)
    table = table.reshape(-1, width)
    if width == 3:
        return table, None
    colors = np.ones((len(table), 4), np.float32)
    channels = min(width - start, 4)
    colors[:, :channels] = table[:, start:start + channels]
    if not _FLOAT_SIGN.search(" ".join(itertools.chain.from_iterable(t[start:width] for _, t in rows))):
        colors[:, :channels] /= 255.0
    return table[:, :3], colors


def _faces(rows: list, vertices: np.ndarray, vertex_colors: np.ndarray | None,
           path: str | os.PathLike) -> Mesh:
    if not rows:
        return Mesh(vertices, np.zeros((0, 3), np.int64))

    def face_line(p: int) -> dict:
        return {"line": rows[p][0]}

    sizes = numbers([t[0] for _, t in rows], path, face_line, integer=True)
    widths = np.fromiter((len(t) for _, t in rows), dtype=np.int64, count=len(rows))
    extra = widths - 1 - sizes
    if (extra < 0).any():
        p = int(np.argmax(extra < 0))
        raise FileFormatError(path, f"the face lists {sizes[p]} corners but gives {widths[p] - 1} indices",
                              line=rows[p][0])
    ends = np.cumsum(sizes)

    def corner_line(k: int) -> dict:
        return face_line(int(np.searchsorted(ends, k, side="right")))

    corners = list(itertools.chain.from_iterable(t[1:1 + n] for (_, t), n in zip(rows, sizes.tolist())))
    flat = numbers(corners, path, corner_line, integer=True)
    faces, owner = polygons_to_triangles(flat, sizes, len(vertices), path, face_line)
    colors = _face_colors(rows, sizes, extra, path)
    if colors is not None:
        return Mesh(vertices, faces, colors[owner])
    if vertex_colors is not None:
        return Mesh(vertices, faces, vertex_colors[faces].mean(axis=1))
    return Mesh(vertices, faces)


def _face_colors(rows: list, sizes: np.ndarray, extra: np.ndarray,
                 path: str | os.PathLike) -> np.ndarray | None:
    """RGBA per face from the values after the indices; white where a face has none."""
    colored = np.flatnonzero(extra >= 3)
    if len(colored) == 0:
        return None
    channels = np.minimum(extra[colored], 4)
    tokens = [rows[p][1][1 + int(sizes[p]):1 + int(sizes[p]) + int(c)] for p, c in zip(colored, channels)]
    flat = list(itertools.chain.from_iterable(tokens))
    ends = np.cumsum(channels)

    def where(k: int) -> dict:
        return {"line": rows[int(colored[np.searchsorted(ends, k, side="right")])][0]}

    values = numbers(flat, path, where)
    # Geomview: integers are 0-255, floats 0-1; one file uses one convention.
    if not _FLOAT_SIGN.search(" ".join(flat)):
        values = values / 255.0
    colors = np.ones((len(rows), 4), np.float32)
    owner = np.repeat(colored, channels)
    channel = np.arange(len(flat)) - np.repeat(ends - channels, channels)
    colors[owner, channel] = values
    return colors
