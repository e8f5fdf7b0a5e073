"""`-o model.amf`: an AMF document laid out as openscad 2021.01 writes one.

solidgen.io reads AMF but does not write it; openscad scripts ask for it, so the CLI writes the
same layout openscad does: one object, one volume, millimetres, no colours.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from solidgen.errors import GeometryError


def _number(x: float) -> str:
    """The shortest text that reads back as `x` ('1', not '1.0'; '-0' as '0')."""
    text = repr(float(x) + 0.0)
    return text.removesuffix(".0")


def amf_text(vertices: np.ndarray, faces: np.ndarray, producer: str) -> str:
    """The AMF XML of one triangle mesh."""
    parts = ['<?xml version="1.0" encoding="UTF-8"?>\n<amf unit="millimeter">\n',
             f' <metadata type="producer">{producer}</metadata>\n <object id="0">\n  <mesh>\n   <vertices>\n']
    parts.extend(f"    <vertex><coordinates>\n     <x>{_number(x)}</x>\n     <y>{_number(y)}</y>\n"
                 f"     <z>{_number(z)}</z>\n    </coordinates></vertex>\n" for x, y, z in vertices.tolist())
    parts.append("   </vertices>\n   <volume>\n")
    parts.extend(f"    <triangle>\n     <v1>{a}</v1>\n     <v2>{b}</v2>\n     <v3>{c}</v3>\n    </triangle>\n"
                 for a, b, c in faces.tolist())
    parts.append("   </volume>\n  </mesh>\n </object>\n</amf>\n")
    return "".join(parts)


def save_amf(geometry: object, path: Path) -> None:
    """Write a Solid, Mesh or evaluated node's geometry to `path` as AMF, atomically.

    Raises:
        GeometryError: the geometry is 2D (AMF holds 3D meshes).
    """
    from solidgen import __version__
    from solidgen.geom.mesh import Mesh
    from solidgen.geom.shape import Shape
    from solidgen.io.atomic import atomic_write

    if isinstance(geometry, Shape):
        raise GeometryError(f"{path.name}: AMF holds 3D meshes, and this model is 2D; write .svg or .dxf")
    mesh = geometry if isinstance(geometry, Mesh) else geometry.to_mesh()  # type: ignore[attr-defined]
    mesh = mesh.merged()
    atomic_write(path, amf_text(np.asarray(mesh.vertices, dtype=float), np.asarray(mesh.faces, dtype=np.int64),
                                f"solidgen {__version__}"))
