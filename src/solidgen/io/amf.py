"""AMF (Additive Manufacturing File), read only: plain or zip-compressed XML.

Each <object>'s <mesh> gives <vertices> and <volume>s of <triangle>s; a colour
comes from the triangle, else its volume, the volume's material, or the object.
Units become millimetres; constellations are not applied.
"""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET

import numpy as np

from solidgen.errors import FileFormatError
from solidgen.geom.mesh import Mesh
from solidgen.io.package import open_zip, parse_xml, read_member
from solidgen.io.text import numbers

_UNITS = {"millimeter": 1.0, "inch": 25.4, "feet": 304.8, "meter": 1000.0, "micron": 0.001}


def decode(data: bytes, path: str | os.PathLike) -> Mesh:
    """A Mesh of every object in the AMF document.

    Raises:
        FileFormatError: for a bad zip, bad XML (line and column), a non-number
            coordinate or colour, or a triangle index out of range (object and element).
    """
    member = None
    if data[:2] == b"PK":
        data, member = _unzip(data, path)
    root = parse_xml(data, path, member)
    if root.tag.split("}")[-1] != "amf":
        raise FileFormatError(path, f"not an AMF document: the root element is <{root.tag}>, not <amf>")
    scale = _UNITS.get(root.get("unit", "millimeter"))
    if scale is None:
        raise FileFormatError(path, f"unknown unit {root.get('unit')!r}; expected one of {', '.join(_UNITS)}",
                              element="<amf>")
    materials = {m.get("id"): _color(m, path, f"<material id={m.get('id')}>")
                 for m in root.findall("{*}material")}
    meshes = []
    for obj in root.findall("{*}object"):
        where = f"<object id={obj.get('id')}>"
        object_color = _color(obj, path, where)
        for mesh in obj.findall("{*}mesh"):
            meshes.append(_mesh(mesh, object_color, materials, path, where))
    if not meshes:
        raise FileFormatError(path, "the document has no <object> with a <mesh>", element="<amf>")
    mesh = Mesh.concatenate(meshes)
    return Mesh(mesh.vertices * scale, mesh.faces, mesh.face_colors)


def _unzip(data: bytes, path: str | os.PathLike) -> tuple[bytes, str]:
    """The one document inside a zip-compressed AMF (the .amf member, else the first)."""
    package = open_zip(data, path, "a compressed AMF is a zip holding one .amf document")
    names = [n for n in package.namelist() if not n.endswith("/")]
    if not names:
        raise FileFormatError(path, "the zip archive is empty; a compressed AMF holds one .amf document")
    name = next((n for n in names if n.lower().endswith(".amf")), names[0])
    return read_member(package, name, path), name


def _mesh(mesh: ET.Element, object_color: np.ndarray | None, materials: dict,
          path: str | os.PathLike, where: str) -> Mesh:
    vertices = mesh.findall("{*}vertices/{*}vertex")
    coords = []
    for i, vertex in enumerate(vertices):
        c = vertex.find("{*}coordinates")
        values = [None if c is None else c.findtext("{*}" + a) for a in "xyz"]
        if None in values:
            raise FileFormatError(path, f"vertex {i} lacks <coordinates> with <x>, <y> and <z>",
                                  element=f"{where} vertex {i}")
        coords += values
    positions = numbers(coords, path, lambda k: {"element": f"{where} vertex {k // 3} <{'xyz'[k % 3]}>"})
    parts = []
    for v, volume in enumerate(mesh.findall("{*}volume")):
        here = f"{where} volume {v}"
        volume_color = _color(volume, path, here)
        if volume_color is None:
            volume_color = materials.get(volume.get("materialid"))
        if volume_color is None:
            volume_color = object_color
        parts.append(_volume(volume, volume_color, len(vertices), path, here))
    if not parts:
        return Mesh(positions.reshape(-1, 3), np.zeros((0, 3), np.int64))
    faces = np.concatenate([f for f, _ in parts])
    colored = [c for _, c in parts if c is not None]
    colors = None
    if colored:
        colors = np.concatenate([c if c is not None else np.ones((len(f), 4), np.float32) for f, c in parts])
    return Mesh(positions.reshape(-1, 3), faces, colors)


def _volume(volume: ET.Element, color: np.ndarray | None, n_vertices: int,
            path: str | os.PathLike, where: str) -> tuple[np.ndarray, np.ndarray | None]:
    triangles = volume.findall("{*}triangle")
    corners = [t.findtext("{*}" + k) for t in triangles for k in ("v1", "v2", "v3")]
    if None in corners:
        k = corners.index(None)
        raise FileFormatError(path, f"triangle {k // 3} has no <v{k % 3 + 1}>",
                              element=f"{where} triangle {k // 3}")
    faces = numbers(corners, path, lambda k: {"element": f"{where} triangle {k // 3} <v{k % 3 + 1}>"},
                    integer=True).reshape(-1, 3)
    bad = (faces < 0) | (faces >= n_vertices)
    if bad.any():
        t = int(np.argmax(bad.any(axis=1)))
        raise FileFormatError(path, f"triangle {t} refers to vertex {faces[t][bad[t]][0]}, but the object has "
                              f"{n_vertices} vertices", element=f"{where} triangle {t}")
    own = [_color(t, path, f"{where} triangle {i}") for i, t in enumerate(triangles)]
    if color is None and all(c is None for c in own):
        return faces, None
    base = color if color is not None else np.ones(4, np.float32)
    return faces, np.array([c if c is not None else base for c in own], np.float32).reshape(-1, 4)


def _color(element: ET.Element, path: str | os.PathLike, where: str) -> np.ndarray | None:
    """RGBA from the element's own <color><r><g><b>[<a>], or None."""
    color = element.find("{*}color")
    if color is None:
        return None
    texts = [color.findtext("{*}" + c) for c in "rgba"]
    if None in texts[:3]:
        raise FileFormatError(path, "a <color> needs <r>, <g> and <b>", element=f"{where} <color>")
    values = numbers([t for t in texts if t is not None], path,
                     lambda k: {"element": f"{where} <color> <{'rgba'[k]}>"})
    rgba = np.ones(4, np.float32)
    rgba[:len(values)] = values
    return rgba
