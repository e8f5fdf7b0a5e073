"""3MF (3D Manufacturing Format): a zip package whose 3D/3dmodel.model XML holds the meshes.

Face colours are written with the core spec's <basematerials> (one <base
displaycolor> per distinct colour, `pid`/`p1` on triangles) and read back from
basematerials or the materials extension's <m:colorgroup>. On read, build
items, components and their transforms are applied; units become millimetres.
"""

from __future__ import annotations

import io
import os
import xml.etree.ElementTree as ET
import zipfile

import numpy as np

from solidgen.errors import FileFormatError
from solidgen.geom.mesh import Mesh
from solidgen.io.package import open_zip, parse_xml, read_member
from solidgen.io.text import format_rows, numbers

_CORE = "http://schemas.microsoft.com/3dmanufacturing/core/2015/02"
_MODEL_REL = "http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"
_MODEL_PART = "3D/3dmodel.model"
_UNITS = {"micron": 0.001, "millimeter": 1.0, "centimeter": 10.0, "inch": 25.4, "foot": 304.8, "meter": 1000.0}
_CONTENT_TYPES = """<?xml version="1.0" encoding="UTF-8"?>
<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">
 <Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>
 <Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>
</Types>
"""
_RELS = f"""<?xml version="1.0" encoding="UTF-8"?>
<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">
 <Relationship Target="/{_MODEL_PART}" Id="rel0" Type="{_MODEL_REL}"/>
</Relationships>
"""


def encode(mesh: Mesh) -> bytes:
    """The mesh as a 3MF package (one object, millimetres), colours as basematerials."""
    if mesh.face_colors is None:
        resources, object_attributes = "", ""
        triangles = format_rows('<triangle v1="%d" v2="%d" v3="%d"/>\n', mesh.faces)
    else:
        palette, which = np.unique(mesh.face_colors, axis=0, return_inverse=True)
        bases = "".join(f'<base name="color {i}" displaycolor="{_hex(c)}"/>\n' for i, c in enumerate(palette))
        resources = f'<basematerials id="1">\n{bases}</basematerials>\n'
        object_attributes = ' pid="1" pindex="0"'
        triangles = format_rows('<triangle v1="%d" v2="%d" v3="%d" p1="%d"/>\n',
                                np.column_stack([mesh.faces, which.reshape(-1)]))
    model = (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<model unit="millimeter" xml:lang="en-US" xmlns="{_CORE}">\n'
        '<metadata name="Application">solidgen</metadata>\n'
        f"<resources>\n{resources}"
        f'<object id="2" type="model"{object_attributes}>\n<mesh>\n<vertices>\n'
        + format_rows('<vertex x="%r" y="%r" z="%r"/>\n', mesh.vertices)
        + "</vertices>\n<triangles>\n" + triangles + "</triangles>\n</mesh>\n</object>\n</resources>\n"
        '<build>\n<item objectid="2"/>\n</build>\n</model>\n')
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w", compression=zipfile.ZIP_DEFLATED) as package:
        package.writestr("[Content_Types].xml", _CONTENT_TYPES)
        package.writestr("_rels/.rels", _RELS)
        package.writestr(_MODEL_PART, model)
    return buffer.getvalue()


def decode(data: bytes, path: str | os.PathLike) -> Mesh:
    """A Mesh of everything the package's build places, in millimetres.

    A bare model part (the XML alone, as some tools and OpenSCAD's tests keep
    it) is read too.

    Raises:
        FileFormatError: for a bad zip, a missing model part, bad XML (its line and
            column), or a bad vertex, index or colour (the object and element).
    """
    if data.lstrip()[:5] in (b"<?xml", b"<mode"):
        return _Model(parse_xml(data, path, "model"), path, "model").mesh()
    package = open_zip(data, path, "3MF is a zip package")
    names = {n.lower().lstrip("/"): n for n in package.namelist()}
    part = _model_part(package, names, path)
    if part.lower() not in names:
        raise FileFormatError(path, f"the package has no model part {part!r}")
    root = parse_xml(read_member(package, names[part.lower()], path), path, part)
    return _Model(root, path, part).mesh()


def _hex(rgba: np.ndarray) -> str:
    r, g, b, a = (int(round(float(np.clip(x, 0, 1)) * 255)) for x in rgba)
    return f"#{r:02X}{g:02X}{b:02X}{a:02X}"


def _model_part(package: zipfile.ZipFile, names: dict[str, str], path: str | os.PathLike) -> str:
    """The part the root relationship names, else the spec's default 3D/3dmodel.model."""
    rels = names.get("_rels/.rels")
    if rels is not None:
        root = parse_xml(read_member(package, rels, path), path, rels)
        for rel in root.iter("{*}Relationship"):
            if rel.get("Type") == _MODEL_REL and rel.get("Target"):
                return rel.get("Target").lstrip("/")
    return _MODEL_PART


def _color(text: str | None, path: str | os.PathLike, where: str) -> tuple[float, ...]:
    """An sRGB "#RRGGBB" or "#RRGGBBAA" as RGBA in [0, 1]."""
    digits = (text or "").strip().lstrip("#")
    try:
        if len(digits) not in (6, 8):
            raise ValueError
        values = [int(digits[i:i + 2], 16) / 255.0 for i in range(0, len(digits), 2)]
    except ValueError:
        raise FileFormatError(path, f"bad colour {text!r}; expected #RRGGBB or #RRGGBBAA",
                              element=where) from None
    return tuple(values + [1.0] * (4 - len(values)))


class _Model:
    """The resources of one model part, resolved into meshes on demand."""

    def __init__(self, root: ET.Element, path: str | os.PathLike, part: str) -> None:
        self.path, self.part = path, part
        self.scale = _UNITS.get(root.get("unit", "millimeter"))
        if self.scale is None:
            raise FileFormatError(
                path, f"unknown unit {root.get('unit')!r}; expected one of {', '.join(_UNITS)}",
                element=f"{part} <model>")
        resources = root.find("{*}resources")
        if resources is None:
            raise FileFormatError(path, "the model has no <resources>", element=part)
        self.objects = {o.get("id"): o for o in resources.findall("{*}object")}
        self.palettes: dict[str, np.ndarray] = {}
        for group in resources.findall("{*}basematerials"):
            self._palette(group, "{*}base", "displaycolor")
        for group in resources.findall("{*}colorgroup"):
            self._palette(group, "{*}color", "color")
        self.items = root.findall("{*}build/{*}item")

    def _palette(self, group: ET.Element, tag: str, attribute: str) -> None:
        where = f"{self.part} <{group.tag.split('}')[-1]} id={group.get('id')}>"
        self.palettes[group.get("id")] = np.array(
            [_color(e.get(attribute), self.path, where) for e in group.findall(tag)], np.float32).reshape(-1, 4)

    def mesh(self) -> Mesh:
        placed = [(item.get("objectid"), self._transform(item)) for item in self.items]
        if not self.items:
            placed = [(oid, np.eye(4)) for oid, o in self.objects.items() if o.find("{*}mesh") is not None]
        scale = np.diag([self.scale, self.scale, self.scale, 1.0])
        return Mesh.concatenate([self._object(oid, scale @ m, ()) for oid, m in placed])

    def _transform(self, element: ET.Element) -> np.ndarray:
        """A 3MF "m00 m01 m02 m10 .. m32" (row vectors times the matrix) as a column-vector 4x4."""
        text = element.get("transform")
        matrix = np.eye(4)
        if text is None:
            return matrix
        where = f"{self.part} <{element.tag.split('}')[-1]} transform>"
        values = numbers(text.split(), self.path, lambda _: {"element": where})
        if len(values) != 12 or not np.isfinite(values).all():
            raise FileFormatError(self.path, f"a transform is 12 finite numbers, found {text!r}", element=where)
        matrix[:3, :4] = values.reshape(4, 3).T
        return matrix

    def _object(self, oid: str | None, matrix: np.ndarray, seen: tuple) -> Mesh:
        obj = self.objects.get(oid)
        if obj is None:
            raise FileFormatError(self.path, f"refers to object {oid!r}, which is not defined",
                                  element=f"{self.part} <item/component objectid={oid}>")
        if oid in seen:
            raise FileFormatError(self.path, f"object {oid} contains itself",
                                  element=f"{self.part} <object id={oid}>")
        mesh = obj.find("{*}mesh")
        if mesh is not None:
            return self._mesh(obj, mesh).transformed(matrix)
        components = obj.findall("{*}components/{*}component")
        if any(key.endswith("}path") for c in components for key in c.attrib):
            raise FileFormatError(self.path, "components in other model parts (the production extension's "
                                  "p:path) are not supported", element=f"{self.part} <object id={oid}>")
        parts = [self._object(c.get("objectid"), matrix @ self._transform(c), seen + (oid,))
                 for c in components]
        return Mesh.concatenate(parts)

    def _mesh(self, obj: ET.Element, mesh: ET.Element) -> Mesh:
        where = f"{self.part} <object id={obj.get('id')}>"
        vertex_elements = mesh.findall("{*}vertices/{*}vertex")
        coords = [v.get(a) for v in vertex_elements for a in "xyz"]
        if None in coords:
            k = coords.index(None)
            raise FileFormatError(self.path, f"vertex {k // 3} has no {'xyz'[k % 3]} attribute", element=where)
        vertices = numbers(coords, self.path, lambda k: {"element": f"{where} vertex {k // 3}"}).reshape(-1, 3)
        triangles = mesh.findall("{*}triangles/{*}triangle")
        corners = [t.get(a) for t in triangles for a in ("v1", "v2", "v3")]
        if None in corners:
            k = corners.index(None)
            raise FileFormatError(self.path, f"triangle {k // 3} has no v{k % 3 + 1} attribute", element=where)
        faces = numbers(corners, self.path, lambda k: {"element": f"{where} triangle {k // 3}"},
                        integer=True).reshape(-1, 3)
        bad = (faces < 0) | (faces >= len(vertices))
        if bad.any():
            t = int(np.argmax(bad.any(axis=1)))
            raise FileFormatError(
                self.path, f"triangle {t} refers to vertex {faces[t][bad[t]][0]}, but the object has "
                f"{len(vertices)} vertices", element=f"{where} triangle {t}")
        return Mesh(vertices, faces, self._colors(obj, triangles, where))

    def _colors(self, obj: ET.Element, triangles: list[ET.Element], where: str) -> np.ndarray | None:
        """RGBA per triangle from its pid/p1, else the object's pid/pindex; None when nothing is coloured."""
        pids = np.array([t.get("pid", obj.get("pid")) for t in triangles], dtype=object)
        groups = [p for p in dict.fromkeys(pids.tolist()) if p in self.palettes]
        if not groups:
            return None
        default = obj.get("pindex", "0")
        indices = numbers([t.get("p1", default) for t in triangles], self.path,
                          lambda t: {"element": f"{where} triangle {t} p1"}, integer=True)
        colors = np.ones((len(triangles), 4), np.float32)
        for pid in groups:
            palette = self.palettes[pid]
            mine = np.flatnonzero(pids == pid)
            bad = (indices[mine] < 0) | (indices[mine] >= len(palette))
            if bad.any():
                t = int(mine[np.argmax(bad)])
                raise FileFormatError(self.path, f"triangle {t} uses colour {indices[t]} of group {pid}, "
                                      f"which has {len(palette)} colours", element=f"{where} triangle {t}")
            colors[mine] = palette[indices[mine]]
        return colors
