"""Save anything solidgen makes: the suffix picks a mesh or 2D format, .csg text or a .png picture."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from solidgen.errors import InvalidArgument


def save(obj: Any, path: str | Path, **options: Any) -> None:
    """Write a node, Solid, Shape or Mesh to `path`, atomically.

    Raises:
        InvalidArgument: for an unknown suffix, or a .csg dump of something that is not a node.
    """
    from solidgen.csg.nodes import Node

    from solidgen import io

    path = Path(path)
    suffix = path.suffix.lower()
    known = (*io.MESH_SUFFIXES, *io.SHAPE_SUFFIXES, ".png", ".csg")
    if suffix not in known:
        raise InvalidArgument(f"cannot save {path.name}: unknown suffix {suffix!r}; supported: {', '.join(known)}")
    if suffix == ".csg":
        if not isinstance(obj, Node):
            raise InvalidArgument(".csg holds a CSG tree; save a node (not evaluated geometry) to it")
        from solidgen.csg.dump import dump
        from solidgen.io.atomic import atomic_write

        atomic_write(path, dump(obj) + "\n")  # OpenSCAD's .csg files end with a blank line
        return
    geometry = obj.evaluate() if isinstance(obj, Node) else obj
    if suffix == ".png":
        from solidgen.render import save_png

        save_png(geometry, path, **options)
        return
    io.save(geometry, path, **options)
