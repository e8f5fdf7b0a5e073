"""`dxf_dim()` and `dxf_cross()`: numbers read from a DXF drawing, as OpenSCAD 2021.01 computes them."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import TYPE_CHECKING

from solidgen.errors import SolidgenError
from solidgen.geom.tessellation import cos_degrees, sin_degrees
from solidgen.scad.format import echo_repr, str_text
from solidgen.scad.values import UNDEF, Value

if TYPE_CHECKING:
    from solidgen.scad.functions import Call

__all__ = ["DXF_FUNCTIONS"]


def _options(call: Call, name: str, allowed: tuple[str, ...]) -> dict[str, Value] | None:
    """The named arguments OpenSCAD reads, with its warnings; None when the origin is bad."""
    options: dict[str, Value] = {}
    for key, value in call.named_args():
        if key not in allowed:
            call.warn(f"{name}(..., {key or ''}=...) is not supported")
            continue
        if key == "origin":
            ok = (isinstance(value, tuple) and len(value) == 2 and all(isinstance(v, float) for v in value)
                  and all(math.isfinite(v) for v in value))
            if not ok:
                call.warn(f"{name}(..., origin={echo_repr(value)}) could not be converted")
                if not (isinstance(value, tuple) and len(value) == 2 and all(isinstance(v, float) for v in value)):
                    continue  # OpenSCAD keeps a pair of numbers even when one is not finite
        options[key] = value
    return options


def _read(call: Call, options: dict[str, Value]) -> tuple[bytes, str, str] | None:
    """(bytes, name as written, layer) of the file, or None after OpenSCAD's warning."""
    raw = str_text(options["file"]) if "file" in options else ""
    root = call.document_root
    path = Path(raw)
    if not path.is_absolute() and call.directory is not None:
        path = call.directory / path
        if raw and not path.is_file() and root is not None and (root / raw).is_file():
            path = root / raw  # OpenSCAD's lookup_file(): next, the main file's folder
    if not raw or not path.is_file():
        call.warn(f"Can't open DXF file '{raw}'!")
        return None
    layer = str_text(options["layer"]) if "layer" in options else ""
    data = path.read_bytes()
    from solidgen.io.dxf_dims import unsupported_entities

    # OpenSCAD names the file relative to the main file's folder (its working folder while it runs)
    shown = os.path.relpath(path, root or call.directory or os.curdir)
    for kind, count in unsupported_entities(data, raw, layer=layer or None).items():
        where = f'in "{shown}"' if not layer else f"in layer '{layer}' of \"{shown}\""
        call.log(f"Unsupported DXF Entity '{kind}' ({count:x}) {where}.")
    return data, raw, layer


def _placement(options: dict[str, Value]) -> tuple[tuple[float, float], float]:
    origin = options.get("origin", (0.0, 0.0))
    scale = options.get("scale", 1.0)
    return origin, scale if isinstance(scale, float) else 1.0  # type: ignore[return-value]


def dxf_dim(call: Call) -> Value:
    """`dxf_dim(file=, name=, layer=, origin=, scale=)`: the measurement a named DIMENSION shows."""
    options = _options(call, "dxf_dim", ("file", "layer", "origin", "scale", "name"))
    found = _read(call, options)
    if found is None:
        return UNDEF
    data, raw, layer = found
    name = str_text(options["name"]) if "name" in options else ""
    origin, scale = _placement(options)
    from solidgen.io.dxf_dims import dxf_dimensions

    try:
        dims = dxf_dimensions(data, raw, layer=layer or None, origin=origin, scale=scale)
    except SolidgenError as error:
        call.warn(str(error))
        return UNDEF
    for d in dims:
        if name and d.name != name:
            continue
        p = d.points
        kind = d.kind & 7
        if kind == 0:  # rotated, horizontal or vertical: the distance along the dimension's angle
            x, y = p[4][0] - p[3][0], p[4][1] - p[3][1]
            return abs(x * cos_degrees(d.angle) + y * sin_degrees(d.angle))
        if kind == 1:  # aligned
            return math.hypot(p[4][0] - p[3][0], p[4][1] - p[3][1])
        if kind == 2:  # angular (OpenSCAD's atan2 takes x first here)
            a1 = math.degrees(math.atan2(p[0][0] - p[5][0], p[0][1] - p[5][1]))
            a2 = math.degrees(math.atan2(p[4][0] - p[3][0], p[4][1] - p[3][1]))
            return abs(a1 - a2)
        if kind in (3, 4):  # diameter or radius
            return math.hypot(p[5][0] - p[0][0], p[5][1] - p[0][1])
        if kind == 6:  # ordinate
            return p[3][0] if d.kind & 64 else p[3][1]
        call.warn(f"Dimension '{name}' in '{raw}', layer '{layer}' has unsupported type!")
        return UNDEF
    call.warn(f"Can't find dimension '{name}' in '{raw}', layer '{layer}'!")
    return UNDEF


def dxf_cross(call: Call) -> Value:
    """`dxf_cross(file=, layer=, origin=, scale=)`: where the first two lone lines of a layer cross."""
    options = _options(call, "dxf_cross", ("file", "layer", "origin", "scale"))
    found = _read(call, options)
    if found is None:
        return UNDEF
    data, raw, layer = found
    origin, scale = _placement(options)
    from solidgen.io.dxf_read import dxf_paths

    try:
        lines = [p for p in dxf_paths(data, raw, layer=layer or None, origin=origin, scale=scale)
                 if len(p) == 2]
    except SolidgenError as error:
        call.warn(str(error))
        return UNDEF
    if len(lines) >= 2:
        (x1, y1), (x2, y2) = lines[0]
        (x3, y3), (x4, y4) = lines[1]
        den = (y4 - y3) * (x2 - x1) - (x4 - x3) * (y2 - y1)
        if den != 0:
            ua = ((x4 - x3) * (y1 - y3) - (y4 - y3) * (x1 - x3)) / den
            return (float(x1 + ua * (x2 - x1)), float(y1 + ua * (y2 - y1)))
    call.warn(f"Can't find cross in '{raw}', layer '{layer}'!")
    return UNDEF


DXF_FUNCTIONS = {"dxf_dim": dxf_dim, "dxf_cross": dxf_cross}
