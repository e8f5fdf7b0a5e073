"""STL, binary and ASCII: read either (told apart by content, not by the word "solid"), write either.

Binary STL stores float32 corners, so a round trip keeps about 7 significant
digits; ASCII STL is written with full float64 precision. Triangles come back
as a soup (three fresh vertices each); `Mesh.merged()` welds them.
"""

from __future__ import annotations

import itertools
import os
import re
import struct

import numpy as np

from solidgen.errors import FileFormatError
from solidgen.geom.mesh import Mesh
from solidgen.io.text import decode_text, format_rows, line_at, numbers

_HEADER = 84
_RECORD = np.dtype([("normal", "<f4", (3,)), ("corners", "<f4", (3, 3)), ("attribute", "<u2")])
# Bytes no text file holds: NUL and the control codes other than tab, newlines and form feed.
_CONTROL = re.compile(rb"[\x00-\x08\x0e-\x1f\x7f]")
# Keywords are matched case-sensitively when the file writes them in lower case (the
# usual; several times faster), and case-insensitively otherwise.
_VERTEX = {case: re.compile(r"^[ \t]*vertex\b([^\n]*)", re.M | case) for case in (0, re.I)}
_FACET = {case: re.compile(r"^[ \t]*facet\b", re.M | case) for case in (0, re.I)}
_FACET_ROW = ("facet normal %r %r %r\n outer loop\n  vertex %r %r %r\n  vertex %r %r %r\n"
              "  vertex %r %r %r\n endloop\nendfacet\n")


def encode(mesh: Mesh, *, ascii: bool = False, name: str = "solidgen") -> bytes:
    """The mesh as STL bytes: binary (the default) or ASCII with `ascii=True`."""
    name = " ".join(name.split())
    normals = mesh.face_normals()
    corners = mesh.triangles()
    if ascii:
        rows = np.concatenate([normals, corners.reshape(-1, 9)], axis=1)
        text = f"solid {name}\n" + format_rows(_FACET_ROW, rows) + f"endsolid {name}\n"
        return text.encode("utf-8")
    records = np.zeros(mesh.n_faces, dtype=_RECORD)
    records["normal"] = normals
    records["corners"] = corners
    header = f"binary STL written by solidgen: {name}".encode()[:80].ljust(80, b" ")
    return header + struct.pack("<I", mesh.n_faces) + records.tobytes()


def decode(data: bytes, path: str | os.PathLike) -> Mesh:
    """A Mesh from STL bytes, ASCII or binary.

    Raises:
        FileFormatError: if the bytes are neither a complete binary STL nor a well-formed ASCII one.
    """
    if _is_ascii(data):
        return _decode_ascii(decode_text(data), path)
    return _decode_binary(data, path)


def _is_ascii(data: bytes) -> bool:
    # A binary header may begin with "solid" too; but its count and float fields
    # always hold control bytes (a NUL in every small count), which text never does.
    return _starts_with_solid(data) and _CONTROL.search(data) is None


def _starts_with_solid(data: bytes) -> bool:
    return data[:256].lstrip()[:5].lower() == b"solid"


def _decode_binary(data: bytes, path: str | os.PathLike) -> Mesh:
    if len(data) < _HEADER:
        raise FileFormatError(
            path, f"not an STL file: too short ({len(data)} bytes) for a binary STL's 84-byte header, "
            "and not ASCII STL (which starts with 'solid')")
    (count,) = struct.unpack_from("<I", data, 80)
    have = len(data) - _HEADER
    need = count * _RECORD.itemsize
    if have != need:
        hint = "" if not _starts_with_solid(data) else " (it starts with 'solid' but is not ASCII text)"
        state = "truncated" if have < need else "has trailing bytes"
        raise FileFormatError(
            path, f"binary STL {state}: expected {need} bytes of triangles for {count} facets, "
            f"file has {have}{hint}", element="byte 80 (facet count)")
    records = np.frombuffer(data, dtype=_RECORD, count=count, offset=_HEADER)
    with np.errstate(invalid="ignore"):  # a NaN in the file stays a NaN, without a warning
        vertices = records["corners"].reshape(-1, 3).astype(np.float64)
    return Mesh(vertices, np.arange(len(vertices)).reshape(-1, 3))


def _decode_ascii(text: str, path: str | os.PathLike) -> Mesh:
    case = 0 if "facet" in text[:4096] else re.I
    vertex, facet = _VERTEX[case], _FACET[case]
    matches = vertex.findall(text)
    tokens = " ".join(matches).split()
    if len(tokens) != 3 * len(matches):
        bad = next(m for m in vertex.finditer(text) if len(m.group(1).split()) != 3)
        raise FileFormatError(path, f"a vertex needs 3 coordinates, found {bad.group(1).strip()!r}",
                              line=line_at(text, bad.start()))
    facets = len(facet.findall(text))
    if 3 * facets != len(matches):
        raise _bad_facet(text, vertex, facet, path)
    if not matches and not re.search(r"\bendsolid\b", text, re.I):
        raise FileFormatError(
            path, "not an STL file: it starts with 'solid' but has no facets and no 'endsolid'")

    def where(i: int) -> dict:
        match = next(itertools.islice(vertex.finditer(text), i // 3, None))
        return {"line": line_at(text, match.start())}

    vertices = numbers(tokens, path, where).reshape(-1, 3)
    return Mesh(vertices, np.arange(len(vertices)).reshape(-1, 3))


def _bad_facet(text: str, vertex: re.Pattern, facet: re.Pattern, path: str | os.PathLike) -> FileFormatError:
    """The error naming the first facet without exactly three vertices."""
    facet_at = np.array([m.start() for m in facet.finditer(text)], dtype=np.int64)
    vertex_at = np.array([m.start() for m in vertex.finditer(text)], dtype=np.int64)
    if len(vertex_at) and (len(facet_at) == 0 or vertex_at[0] < facet_at[0]):
        return FileFormatError(path, "a vertex outside any 'facet'", line=line_at(text, int(vertex_at[0])))
    per_facet = np.bincount(np.searchsorted(facet_at, vertex_at, side="right") - 1, minlength=len(facet_at))
    k = int(np.argmax(per_facet != 3))
    return FileFormatError(path, f"facet {k} has {per_facet[k]} vertices; an STL facet has exactly 3",
                           line=line_at(text, int(facet_at[k])))
