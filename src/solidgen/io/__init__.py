"""Model files: `save` and `load` pick the format from the suffix; one module per format family.

Meshes: STL, OBJ, OFF, PLY, 3MF, GLB (read and write) and AMF (read only);
2D shapes: SVG and DXF (write, and read by `load_shape` as OpenSCAD's import()).
Every file is written atomically.
"""

from __future__ import annotations

import importlib
import inspect
import os
from pathlib import Path
from types import ModuleType
from typing import TYPE_CHECKING

from solidgen.errors import InvalidArgument
from solidgen.io.atomic import atomic_open, atomic_write
from solidgen.io.source import read_input

if TYPE_CHECKING:  # the value types load with the first save or load, not with solidgen.io.atomic
    from solidgen.geom.mesh import Mesh
    from solidgen.geom.shape import Shape
    from solidgen.geom.solid import Solid

__all__ = ["MESH_SUFFIXES", "READ_SUFFIXES", "SHAPE_READ_SUFFIXES", "SHAPE_SUFFIXES", "atomic_open",
           "atomic_write", "load", "load_shape", "save"]

_MESH_MODULES = {".stl": "stl", ".obj": "obj", ".off": "off", ".ply": "ply", ".3mf": "threemf",
                 ".glb": "glb"}
_SHAPE_MODULES = {".svg": "svg", ".dxf": "dxf"}
_READ_MODULES = {**_MESH_MODULES, ".amf": "amf"}
_SHAPE_READERS = {".svg": ("svg_read", "decode_svg"), ".dxf": ("dxf_read", "decode_dxf")}

MESH_SUFFIXES: tuple[str, ...] = tuple(_MESH_MODULES)
"""Suffixes `save` writes a Mesh or Solid to."""
SHAPE_SUFFIXES: tuple[str, ...] = tuple(_SHAPE_MODULES)
"""Suffixes `save` writes a Shape to."""
READ_SUFFIXES: tuple[str, ...] = tuple(_READ_MODULES)
"""Suffixes `load` reads a Mesh from."""
SHAPE_READ_SUFFIXES: tuple[str, ...] = tuple(_SHAPE_READERS)
"""Suffixes `load_shape` reads a Shape from."""


def save(obj: Mesh | Solid | Shape, path: str | os.PathLike, **options: object) -> None:
    """Write `obj` to `path` atomically, in the format its suffix names (any case).

    Args:
        obj: a Mesh or Solid for a mesh format, a Shape for .svg or .dxf.
        path: the file to write; its folder must exist.
        **options: passed to the format's encoder, e.g. `ascii=True` for STL.

    Raises:
        InvalidArgument: for an unknown suffix, an object the format cannot hold
            (a Shape to a mesh format, a Solid to a 2D format), or an unknown option.
    """
    suffix = Path(path).suffix.lower()
    if suffix in _MESH_MODULES:
        module = _module(_MESH_MODULES[suffix])
        data = _call_encoder(module, suffix, _as_mesh(obj, suffix), options)
    elif suffix in _SHAPE_MODULES:
        from solidgen.geom.shape import Shape

        if not isinstance(obj, Shape):
            raise InvalidArgument(
                f"{suffix} holds 2D shapes, not a {type(obj).__name__}; "
                "make a Shape first (projection() of a solid, or a 2D model)")
        data = _call_encoder(_module(_SHAPE_MODULES[suffix]), suffix, obj, options)
    elif suffix in _READ_MODULES:
        raise InvalidArgument(
            f"cannot save {path}: {suffix} files can be read but not written; "
            f"write one of {', '.join(MESH_SUFFIXES + SHAPE_SUFFIXES)}")
    else:
        raise InvalidArgument(
            f"cannot save {path}: unknown suffix {suffix or '(none)'!r}; "
            f"supported: {', '.join(MESH_SUFFIXES + SHAPE_SUFFIXES)}")
    atomic_write(path, data)


def load(path: str | os.PathLike) -> Mesh:
    """Read a mesh from `path` in the format its suffix names (any case).

    Raises:
        InvalidArgument: for a suffix that is not one of READ_SUFFIXES.
        FileFormatError: if the file is missing, empty or malformed; the message
            names the file, the line or element, and what was wrong.
    """
    suffix = Path(path).suffix.lower()
    if suffix not in _READ_MODULES:
        raise InvalidArgument(
            f"cannot load {path}: unknown suffix {suffix or '(none)'!r}; "
            f"supported: {', '.join(READ_SUFFIXES)}")
    data = read_input(path)
    return _module(_READ_MODULES[suffix]).decode(data, path)


def load_shape(path: str | os.PathLike, **options: object) -> Shape:
    """Read a 2D shape from an .svg or .dxf file as OpenSCAD 2021.01's import() does.

    Args:
        path: the file; its suffix (any case) picks the reader.
        **options: for .dxf `layer`, `origin`, `scale`, `fn`, `fa`, `fs`;
            for .svg `dpi` and `center`.

    Raises:
        InvalidArgument: for a suffix that is not one of SHAPE_READ_SUFFIXES, or an unknown option.
        FileFormatError: if the file is missing, empty or malformed; the message
            names the file and the line.
    """
    suffix = Path(path).suffix.lower()
    if suffix not in _SHAPE_READERS:
        raise InvalidArgument(
            f"cannot load a shape from {path}: unknown suffix {suffix or '(none)'!r}; "
            f"supported: {', '.join(SHAPE_READ_SUFFIXES)}")
    module_name, function_name = _SHAPE_READERS[suffix]
    decode = getattr(_module(module_name), function_name)
    accepted = [name for name, p in inspect.signature(decode).parameters.items()
                if p.kind is inspect.Parameter.KEYWORD_ONLY]
    unknown = sorted(set(options) - set(accepted))
    if unknown:
        raise InvalidArgument(f"{suffix} import does not take option {', '.join(unknown)}; "
                              f"it takes: {', '.join(accepted)}")
    return decode(read_input(path), path, **options)


def _module(name: str) -> ModuleType:
    # Imported on first use, so `import solidgen` stays fast (zipfile and XML cost milliseconds).
    return importlib.import_module(f"solidgen.io.{name}")


def _as_mesh(obj: object, suffix: str) -> Mesh:
    from solidgen.geom.mesh import Mesh
    from solidgen.geom.shape import Shape
    from solidgen.geom.solid import Solid

    if isinstance(obj, Mesh):
        return obj
    if isinstance(obj, Solid):
        return obj.to_mesh()
    if isinstance(obj, Shape):
        raise InvalidArgument(
            f"{suffix} holds 3D meshes and a Shape is 2D: extrude it first "
            "(linear_extrude or rotate_extrude), or save it as .svg or .dxf")
    raise InvalidArgument(f"save takes a Mesh, Solid or Shape, got {type(obj).__name__}")


def _call_encoder(module: ModuleType, suffix: str, obj: object, options: dict) -> bytes:
    if options:
        accepted = [name for name, p in inspect.signature(module.encode).parameters.items()
                    if p.kind is inspect.Parameter.KEYWORD_ONLY]
        unknown = sorted(set(options) - set(accepted))
        if unknown:
            takes = ", ".join(accepted) if accepted else "no options"
            raise InvalidArgument(f"{suffix} does not take option {', '.join(unknown)}; it takes: {takes}")
    return module.encode(obj, **options)
