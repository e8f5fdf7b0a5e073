"""PLY (the Stanford polygon format): read ASCII and binary of either byte order, write binary little-endian.

Face colours are face properties `red green blue alpha` (uchar); vertex colours
on read become face colours (the corners' mean). Polygons are fanned into triangles.
"""

from __future__ import annotations

import os
import re
import struct
from dataclasses import dataclass

import numpy as np

from solidgen.errors import FileFormatError
from solidgen.geom.mesh import Mesh
from solidgen.io.faces import polygons_to_triangles
from solidgen.io.text import decode_text, numbers

_TYPES = {"char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1", "short": "i2", "int16": "i2",
          "ushort": "u2", "uint16": "u2", "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
          "float": "f4", "float32": "f4", "double": "f8", "float64": "f8"}
_FORMATS = {"ascii": None, "binary_little_endian": "<", "binary_big_endian": ">"}
_END_HEADER = re.compile(rb"^end_header[ \t]*(\r?\n|$)", re.M)
_CHANNELS = ("red", "green", "blue", "alpha")
_STRUCT = {"i1": "b", "u1": "B", "i2": "h", "u2": "H", "i4": "i", "u4": "I", "f4": "f", "f8": "d"}


@dataclass(frozen=True)
class _Property:
    name: str
    type: str                 # numpy type code without byte order, e.g. "f4"
    count_type: str | None    # the list-length type for a list property, else None


@dataclass(frozen=True)
class _Element:
    name: str
    count: int
    properties: tuple[_Property, ...]


@dataclass(frozen=True)
class _Column:
    """One property of every row: `values` flat; for a list property `counts` per row."""

    values: np.ndarray
    type: str
    counts: np.ndarray | None = None


def encode(mesh: Mesh) -> bytes:
    """The mesh as binary little-endian PLY, float64 vertices, uchar RGBA face colours when coloured."""
    colored = mesh.face_colors is not None
    header = ["ply", "format binary_little_endian 1.0", "comment written by solidgen",
              f"element vertex {mesh.n_vertices}", "property double x", "property double y",
              "property double z", f"element face {mesh.n_faces}", "property list uchar int vertex_indices"]
    if colored:
        header += [f"property uchar {c}" for c in _CHANNELS]
    header.append("end_header\n")
    fields = [("n", "u1"), ("corners", "<i4", (3,))] + ([(c, "u1") for c in _CHANNELS] if colored else [])
    faces = np.zeros(mesh.n_faces, dtype=np.dtype(fields))
    faces["n"] = 3
    faces["corners"] = mesh.faces
    if colored:
        rgba = np.round(np.clip(mesh.face_colors, 0, 1) * 255).astype(np.uint8)
        for i, c in enumerate(_CHANNELS):
            faces[c] = rgba[:, i]
    vertices = np.ascontiguousarray(mesh.vertices, dtype="<f8")
    return "\n".join(header).encode("ascii") + vertices.tobytes() + faces.tobytes()


def decode(data: bytes, path: str | os.PathLike) -> Mesh:
    """A Mesh from PLY bytes (its `vertex` and `face` elements; others are skipped).

    Raises:
        FileFormatError: naming the header line, body line or byte offset at fault.
    """
    if not re.match(rb"ply[ \t]*\r?\n", data):
        raise FileFormatError(path, "not a PLY file: the first line must be 'ply'", line=1)
    end = _END_HEADER.search(data)
    if end is None:
        raise FileFormatError(path, "the header has no 'end_header' line")
    byte_order, elements = _header(decode_text(data[:end.start()]), path)
    face_lines: list[int] = []
    if byte_order is None:
        header_lines = data.count(b"\n", 0, end.end())
        columns, face_lines = _read_ascii(decode_text(data[end.end():]), header_lines, elements, path)
    else:
        columns = _read_binary(data, end.end(), byte_order, elements, path)
    return _mesh(columns, face_lines, path)


def _header(text: str, path: str | os.PathLike) -> tuple[str | None, list[_Element]]:
    byte_order: str | None = None
    seen_format = False
    elements: list[_Element] = []
    for number, line in enumerate(text.split("\n"), 1):
        words = line.split()
        if not words or words[0] in ("ply", "comment", "obj_info"):
            continue
        if words[0] == "format" and len(words) >= 2 and words[1] in _FORMATS:
            byte_order, seen_format = _FORMATS[words[1]], True
        elif words[0] == "element" and len(words) == 3 and words[2].isdigit():
            elements.append(_Element(words[1], int(words[2]), ()))
        elif words[0] == "property" and elements:
            prop = _property(words, number, path)
            last = elements[-1]
            elements[-1] = _Element(last.name, last.count, last.properties + (prop,))
        else:
            raise FileFormatError(path, f"cannot read header line {line.strip()!r}", line=number)
    if not seen_format:
        raise FileFormatError(
            path, "the header has no 'format ascii|binary_little_endian|binary_big_endian 1.0' line")
    return byte_order, elements


def _property(words: list[str], number: int, path: str | os.PathLike) -> _Property:
    if len(words) == 5 and words[1] == "list" and words[2] in _TYPES and words[3] in _TYPES:
        if _TYPES[words[2]][0] == "f":
            raise FileFormatError(path, f"a list length must be an integer type, not {words[2]}", line=number)
        return _Property(words[4], _TYPES[words[3]], _TYPES[words[2]])
    if len(words) == 3 and words[1] in _TYPES:
        return _Property(words[2], _TYPES[words[1]], None)
    raise FileFormatError(path, f"cannot read property {' '.join(words[1:])!r}; "
                          f"expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'", line=number)


def _wanted(elements: list[_Element]) -> list[_Element]:
    """The elements up to the last of `vertex` and `face`: later ones need not be read."""
    names = [e.name for e in elements]
    last = max((i for i, n in enumerate(names) if n in ("vertex", "face")), default=-1)
    return elements[:last + 1]


# -- ASCII ------------------------------------------------------------------------------

def _read_ascii(text: str, first_line: int, elements: list[_Element],
                path: str | os.PathLike) -> tuple[dict[str, dict[str, _Column]], list[int]]:
    """The columns of each element, and the line number of each face (for messages)."""
    rows = [(n, line.split()) for n, line in enumerate(text.split("\n"), first_line + 1) if line.strip()]
    columns: dict[str, dict[str, _Column]] = {}
    face_lines: list[int] = []
    at = 0
    for element in _wanted(elements):
        block = rows[at:at + element.count]
        if len(block) < element.count:
            raise FileFormatError(path, f"the header promises {element.count} {element.name} lines, "
                                  f"the file ends after {len(block)}", line=rows[-1][0] if rows else first_line)
        columns[element.name] = _ascii_table(block, element, path) or _ascii_rows(block, element, path)
        if element.name == "face":
            face_lines = [number for number, _ in block]
        at += element.count
    return columns, face_lines


def _ascii_table(block: list, element: _Element, path: str | os.PathLike) -> dict[str, _Column] | None:
    """All rows in one conversion when they share the first row's layout; None when they do not."""
    if not block:
        return {p.name: _Column(np.zeros(0, p.type), p.type, np.zeros(0, np.int64) if p.count_type else None)
                for p in element.properties}
    first = block[0][1]
    layout, pos = [], 0
    for prop in element.properties:
        if prop.count_type is None:
            layout.append((prop, pos, 1))
            pos += 1
        elif pos < len(first) and first[pos].isdigit():
            layout.append((prop, pos + 1, int(first[pos])))
            pos += 1 + int(first[pos])
        else:
            return None
    if pos != len(first) or any(len(tokens) != pos for _, tokens in block):
        return None
    if any(any(t[start - 1] != first[start - 1] for _, t in block) for p, start, _ in layout if p.count_type):
        return None
    table = numbers([x for _, tokens in block for x in tokens], path,
                    lambda k: {"line": block[k // pos][0]}).reshape(len(block), pos)
    result = {}
    for prop, start, n in layout:
        values = table[:, start:start + n]
        if prop.type[0] != "f":
            values = _whole(values, block, start, path)
        counts = np.full(len(block), n, np.int64) if prop.count_type else None
        result[prop.name] = _Column(values.reshape(-1), prop.type, counts)
    return result


def _whole(values: np.ndarray, block: list, start: int, path: str | os.PathLike) -> np.ndarray:
    fractional = ~np.isfinite(values) | (values != np.round(values))
    if fractional.any():
        r, c = np.argwhere(fractional)[0]
        raise FileFormatError(path, f"expected a whole number, found {block[r][1][start + c]!r}",
                              line=block[r][0])
    return values.astype(np.int64)


def _ascii_rows(block: list, element: _Element, path: str | os.PathLike) -> dict[str, _Column]:
    """Walk each row's tokens property by property; lists take their length from the row."""
    gathered: dict[str, list[str]] = {p.name: [] for p in element.properties}
    counts: dict[str, list[int]] = {p.name: [] for p in element.properties if p.count_type}
    owners: dict[str, list[int]] = {p.name: [] for p in element.properties}
    for r, (number, tokens) in enumerate(block):
        pos = 0
        for prop in element.properties:
            take = 1
            if prop.count_type is not None:
                if pos >= len(tokens) or not tokens[pos].isdigit():
                    found = tokens[pos] if pos < len(tokens) else "end of line"
                    raise FileFormatError(
                        path, f"{element.name} property {prop.name!r}: expected a list length, found {found!r}",
                        line=number)
                take = int(tokens[pos])
                counts[prop.name].append(take)
                pos += 1
            if pos + take > len(tokens):
                raise FileFormatError(path, f"{element.name} line ends before property {prop.name!r}",
                                      line=number)
            gathered[prop.name] += tokens[pos:pos + take]
            owners[prop.name] += [r] * take
            pos += take
        if pos != len(tokens):
            raise FileFormatError(path, f"{element.name} line has {len(tokens) - pos} values more than its "
                                  "properties describe", line=number)
    result = {}
    for prop in element.properties:
        rows_of = owners[prop.name]
        values = numbers(gathered[prop.name], path, lambda k, rows_of=rows_of: {"line": block[rows_of[k]][0]},
                         integer=prop.type[0] != "f")
        listed = np.array(counts[prop.name], dtype=np.int64) if prop.count_type else None
        result[prop.name] = _Column(values, prop.type, listed)
    return result


# -- binary -----------------------------------------------------------------------------

def _read_binary(data: bytes, offset: int, order: str, elements: list[_Element],
                 path: str | os.PathLike) -> dict[str, dict[str, _Column]]:
    columns: dict[str, dict[str, _Column]] = {}
    for element in _wanted(elements):
        columns[element.name], offset = _binary_table(data, offset, order, element, path)
    return columns


def _binary_table(data: bytes, offset: int, order: str, element: _Element,
                  path: str | os.PathLike) -> tuple[dict[str, _Column], int]:
    """All rows through one structured dtype when every list has the first row's length."""
    lengths = _first_row_lengths(data, offset, order, element, path) if element.count else {}
    fields = []
    for prop in element.properties:
        if prop.count_type is not None:
            fields.append((f"n {prop.name}", order + prop.count_type))
            fields.append((prop.name, order + prop.type, (lengths.get(prop.name, 0),)))
        else:
            fields.append((prop.name, order + prop.type))
    dtype = np.dtype(fields)
    end = offset + dtype.itemsize * element.count
    if end <= len(data):
        table = np.frombuffer(data, dtype=dtype, count=element.count, offset=offset)
        if all((table[f"n {name}"] == n).all() for name, n in lengths.items()):
            result = {}
            for prop in element.properties:
                counts = None
                if prop.count_type is not None:
                    counts = np.full(element.count, lengths.get(prop.name, 0), np.int64)
                result[prop.name] = _Column(table[prop.name].reshape(-1), prop.type, counts)
            return result, end
    return _binary_rows(data, offset, order, element, path)


def _first_row_lengths(data: bytes, offset: int, order: str, element: _Element,
                       path: str | os.PathLike) -> dict[str, int]:
    lengths = {}
    for prop in element.properties:
        if prop.count_type is not None:
            (n,) = _unpack(data, offset, order + _STRUCT[prop.count_type], element, path, 0)
            _check_length(n, element, prop, 0, offset, path)
            lengths[prop.name] = n
            offset += np.dtype(prop.count_type).itemsize + n * np.dtype(prop.type).itemsize
        else:
            offset += np.dtype(prop.type).itemsize
    return lengths


def _binary_rows(data: bytes, offset: int, order: str, element: _Element,
                 path: str | os.PathLike) -> tuple[dict[str, _Column], int]:
    """Row by row, for lists of varying length (polygons of mixed sizes) or a truncated file."""
    values: dict[str, list] = {p.name: [] for p in element.properties}
    counts: dict[str, list[int]] = {p.name: [] for p in element.properties if p.count_type}
    for row in range(element.count):
        for prop in element.properties:
            n = 1
            if prop.count_type is not None:
                (n,) = _unpack(data, offset, order + _STRUCT[prop.count_type], element, path, row)
                _check_length(n, element, prop, row, offset, path)
                offset += np.dtype(prop.count_type).itemsize
                counts[prop.name].append(n)
            fmt = f"{order}{n}{_STRUCT[prop.type]}"
            values[prop.name].extend(_unpack(data, offset, fmt, element, path, row))
            offset += n * np.dtype(prop.type).itemsize
    result = {p.name: _Column(np.array(values[p.name], dtype=p.type), p.type,
                              np.array(counts[p.name], np.int64) if p.count_type else None)
              for p in element.properties}
    return result, offset


def _check_length(n: int, element: _Element, prop: _Property, row: int, offset: int,
                  path: str | os.PathLike) -> None:
    if n < 0:
        raise FileFormatError(path, f"{element.name} {row}: list {prop.name!r} has negative length {n}",
                              element=f"byte {offset}")


def _unpack(data: bytes, offset: int, fmt: str, element: _Element, path: str | os.PathLike, row: int) -> tuple:
    try:
        return struct.unpack_from(fmt, data, offset)
    except struct.error:
        raise FileFormatError(path, f"binary data ends inside {element.name} {row} of {element.count} "
                              f"(the file is truncated: {len(data)} bytes)", element=f"byte {offset}") from None


# -- mesh -------------------------------------------------------------------------------

def _mesh(columns: dict[str, dict[str, _Column]], face_lines: list[int], path: str | os.PathLike) -> Mesh:
    vertex = columns.get("vertex")
    if vertex is None:
        raise FileFormatError(path, "the header declares no 'vertex' element")
    missing = [a for a in "xyz" if a not in vertex]
    if missing:
        raise FileFormatError(path, f"the vertex element has no {', '.join(missing)} property",
                              element="vertex")
    with np.errstate(invalid="ignore"):  # a signalling NaN in the file stays a NaN, without a warning
        vertices = np.column_stack([vertex[a].values.astype(np.float64) for a in "xyz"])
    face = columns.get("face")
    if face is None:
        return Mesh(vertices, np.zeros((0, 3), np.int64))
    name = "vertex_indices" if "vertex_indices" in face else "vertex_index"
    corners = face.get(name)
    if corners is None or corners.counts is None:
        raise FileFormatError(path, "the face element has no 'vertex_indices' list property", element="face")

    def where(p: int) -> dict:
        return {"line": face_lines[p]} if face_lines else {"element": f"face {p}"}

    triangles, owner = polygons_to_triangles(corners.values, corners.counts, len(vertices), path, where)
    colors = _colors(face)
    if colors is not None:
        return Mesh(vertices, triangles, colors[owner])
    colors = _colors(vertex)
    if colors is not None:
        return Mesh(vertices, triangles, colors[triangles].mean(axis=1))
    return Mesh(vertices, triangles)


def _colors(element: dict[str, _Column]) -> np.ndarray | None:
    """RGBA in [0, 1] from red/green/blue[/alpha] (integers scaled by their type's maximum)."""
    if not all(c in element for c in _CHANNELS[:3]):
        return None
    channels = [element[c] for c in _CHANNELS if c in element]
    rgba = np.ones((len(channels[0].values), 4), np.float32)
    for i, column in enumerate(channels):
        kind = np.dtype(column.type)
        scale = float(np.iinfo(kind).max) if kind.kind in "iu" else 1.0
        rgba[:, i] = column.values / scale
    return rgba
