"""The CSG tree as OpenSCAD's .csg text (what `openscad -o x.csg` writes).

Numbers print as OpenSCAD 2021.01 prints them (see `number`), node by node
in its argument order. solidgen's own primitives (prism, pyramid, torus,
wedge) and finished geometry are written as the OpenSCAD nodes that make the
same geometry, so the dump stays valid OpenSCAD.
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Iterable
from dataclasses import replace
from decimal import ROUND_HALF_UP, Context, Decimal
from typing import Any

from solidgen.csg import nodes as N
from solidgen.io.source import file_timestamp


_SIX_DIGITS = Context(prec=6, rounding=ROUND_HALF_UP)

# OpenSCAD clamps a primitive's $fa and $fs to this ("$fs too small - clamping to 0.010000").
F_MINIMUM = 0.01


_NUMBER_TEXTS: dict[float, str] = {}  # number()'s answers: a tree repeats its numbers (0, 1, a grid's steps)
_NUMBER_TEXTS_HELD = 1 << 16


def number(x: float) -> str:
    """A number as an OpenSCAD 2021.01 *value* prints (double-conversion's ToPrecision(6)).

    Six significant digits, exact ties rounded away from zero (1234565 -> 1.23457e+6);
    positional notation for decimal exponents -5..5, else d.ddddde+N with no
    padding; trailing zeros dropped; -0 prints as 0; inf, -inf and nan. The
    dump writes polygon and polyhedron points and multmatrix this way.
    """
    text = _NUMBER_TEXTS.get(x)  # equal numbers print alike (0 and -0 both as 0; 1 as 1.0)
    if text is None:
        x = float(x)
        text = _number_text(x)
        if len(_NUMBER_TEXTS) < _NUMBER_TEXTS_HELD:
            _NUMBER_TEXTS[x] = text
    return text


def _number_text(x: float) -> str:
    if x.is_integer() and -1e6 < x < 1e6:  # at most six digits: exactly as written (-0 as 0)
        return str(int(x))
    shortest = repr(x)  # six significant digits or fewer, positional: already its own rounding
    if "e" not in shortest and "n" not in shortest and len(shortest.lstrip("-0.").replace(".", "")) <= 6:
        return shortest
    return number_by_decimal(x)


def number_by_decimal(x: float) -> str:
    """`number`'s general rule, by the exact binary value of `x` (its shortcuts give the same text)."""
    if math.isnan(x):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if x == 0:
        return "0"
    d = _SIX_DIGITS.plus(Decimal(x))  # exact binary value, correctly rounded to 6 digits
    exponent = d.adjusted()
    sign, digits, _ = d.as_tuple()
    mantissa = "".join(map(str, digits)).rstrip("0") or "0"
    prefix = "-" if sign else ""
    if exponent < -5 or exponent >= 6:
        head, tail = mantissa[0], mantissa[1:]
        return f"{prefix}{head}{'.' + tail if tail else ''}e{'+' if exponent > 0 else '-'}{abs(exponent)}"
    if exponent < 0:
        return f"{prefix}0.{'0' * (-exponent - 1)}{mantissa}"
    whole, frac = mantissa[:exponent + 1], mantissa[exponent + 1:]
    return f"{prefix}{whole.ljust(exponent + 1, '0')}{'.' + frac if frac else ''}"


def stream_number(x: float) -> str:
    """A number as a C++ ostream prints a double (printf's %g: 1e-07, 1.23456e+06, -0).

    The other nodes' arguments (sizes, radii, $fn/$fa/$fs, heights, colours,
    resize) are streamed this way in OpenSCAD 2021.01, not as values.
    """
    return f"{float(x):g}"


def _format(value: Any, num) -> str:
    kind = type(value)
    if kind is float:
        return num(value)
    if kind is tuple or kind is list:
        return "[" + ", ".join([num(v) if type(v) is float else _format(v, num) for v in value]) + "]"
    if value is None:
        return "undef"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        # OpenSCAD's numbers are all doubles, so integers print by the same rule.
        return num(value)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\t", "\\t")
        return f'"{escaped}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_format(v, num) for v in value) + "]"
    np = sys.modules.get("numpy")  # a numpy value exists only once numpy is loaded: an echo-only dump needs none
    if np is not None and isinstance(value, (np.integer, np.floating)):
        return num(value)
    if np is not None and isinstance(value, np.ndarray):
        return "[" + ", ".join(_format(v, num) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} in a .csg dump")


def fmt(value: Any) -> str:
    """A node argument as OpenSCAD streams it (numbers as %g)."""
    return _format(value, stream_number)


def fmt_value(value: Any) -> str:
    """A node argument OpenSCAD writes as a value (numbers as `number` does)."""
    return _format(value, number)


_MATRIX_TEXTS: dict[tuple, str] = {}  # _matrix_text()'s answers: a tree repeats its transforms


def _matrix_text(matrix: tuple) -> str:
    """`fmt_value` of a multmatrix's rows (the commonest line of a dump), kept for the next equal one."""
    text = _MATRIX_TEXTS.get(matrix)
    if text is None:
        num = number
        text = "[" + ", ".join(["[" + ", ".join([num(v) if type(v) is float else _format(v, num) for v in row])
                                + "]" for row in matrix]) + "]"
        if len(_MATRIX_TEXTS) < _NUMBER_TEXTS_HELD:
            _MATRIX_TEXTS[matrix] = text
    return text


def _special(node: Any, *, clamped: bool = False) -> str:
    """$fn, $fa, $fs; a primitive's $fa and $fs as OpenSCAD clamps them (extrusions keep theirs)."""
    fa, fs = (max(node.fa, F_MINIMUM), max(node.fs, F_MINIMUM)) if clamped else (node.fa, node.fs)
    return f"$fn = {fmt(node.fn)}, $fa = {fmt(fa)}, $fs = {fmt(fs)}"


def _args(node: N.Node, folder: str | None = None) -> str:
    """The text between the parentheses of `node`'s dump line (files named relative to `folder`)."""
    kind = type(node)
    if kind is N.MultMatrix:  # the two most common nodes of a .scad tree first
        return _matrix_text(node.matrix)
    if kind is N.Group:
        return ""
    if isinstance(node, N.Unreadable):
        return node.arguments
    if isinstance(node, N.Cube | N.Square):
        return f"size = {fmt(node.size)}, center = {fmt(node.center)}"
    if isinstance(node, N.Sphere | N.Circle):
        return f"{_special(node, clamped=True)}, r = {fmt(node.r)}"
    if isinstance(node, N.Cylinder):
        return (f"{_special(node, clamped=True)}, h = {fmt(node.h)}, r1 = {fmt(node.r1)}, r2 = {fmt(node.r2)}, "
                f"center = {fmt(node.center)}")
    if isinstance(node, N.Polyhedron):
        return (f"points = {fmt_value(node.points)}, faces = {fmt_value(node.faces)}, "
                f"convexity = {node.convexity}")
    if isinstance(node, N.Polygon):
        paths = node.written or fmt_value(node.paths)  # a .scad call's paths as written, as OpenSCAD
        return f"points = {fmt_value(node.points)}, paths = {paths}, convexity = {node.convexity}"
    if isinstance(node, N.MultMatrix):
        return fmt_value(node.matrix)
    if isinstance(node, N.Color):
        # OpenSCAD keeps a colour in single precision (Color4f).
        import numpy as np

        return fmt([float(np.float32(c)) for c in node.rgba])
    if isinstance(node, N.Render):
        return f"convexity = {node.convexity}"
    if isinstance(node, N.Minkowski):
        return f"convexity = {node.convexity}"
    if isinstance(node, N.Resize):
        # OpenSCAD writes these two vectors without spaces.
        newsize = ",".join(fmt(x) for x in node.newsize)
        auto = ",".join("1" if a else "0" for a in node.auto)
        return f"newsize = [{newsize}], auto = [{auto}], convexity = {node.convexity}"
    if isinstance(node, N.LinearExtrude | N.RotateExtrude) and _extruded_file(node) is not None:
        # OpenSCAD writes the deprecated file= first: `linear_extrude(file = ..., height = ...);`
        file = _extruded_file(node)
        scale = f"scale = {fmt(file.scale)}, " if isinstance(node, N.RotateExtrude) else ""
        return (f"file = {fmt(_shown_path(file.file, folder))}, layer = {fmt(file.layer)}, "
                f"origin = {fmt(file.origin)}, {scale}timestamp = {file.timestamp}, "
                f"{_args(replace(node, children=()))}")
    if isinstance(node, N.LinearExtrude):
        text = f"height = {fmt(node.height)}, center = {fmt(node.center)}, convexity = {node.convexity}"
        if node.twist != 0:
            text += f", twist = {fmt(node.twist)}"
        if node.slices is not None:
            text += f", slices = {node.slices}"
        if node.segments is not None:  # later OpenSCAD releases write it here
            text += f", segments = {node.segments}"
        text += f", scale = {fmt(node.scale)}"
        if node.slices is None:
            text += f", {_special(node)}"
        return text
    if isinstance(node, N.RotateExtrude):
        from solidgen.geom.extrude import revolve_angle  # here: it loads manifold3d, which a preview never needs

        return f"angle = {fmt(revolve_angle(node.angle))}, convexity = {node.convexity}, {_special(node)}"
    if isinstance(node, N.Offset):
        if node.r is not None:
            return f"r = {fmt(node.r)}, {_special(node)}"
        return f"delta = {fmt(node.delta)}, chamfer = {fmt(node.chamfer)}, {_special(node)}"
    if isinstance(node, N.Projection):
        return f"cut = {fmt(node.cut)}, convexity = {node.convexity}"
    if isinstance(node, N.Text):
        script = _script_tag(node)
        script_arg = "" if script is None else f"script = {fmt(script)}, "
        return (f"text = {fmt(node.text)}, size = {fmt(node.size)}, spacing = {fmt(node.spacing)}, "
                f"font = {fmt(node.font or '')}, direction = {fmt(node.direction)}, language = {fmt(node.language)}, "
                f"{script_arg}halign = {fmt(node.halign)}, valign = {fmt(node.valign)}, {_special(node)}")
    if isinstance(node, N.Surface):
        return (f"file = {fmt(_shown_path(node.file, folder))}, center = {fmt(node.center)}, "
                f"invert = {fmt(node.invert)}, timestamp = {node.timestamp}")
    if isinstance(node, N.Import):
        svg = f"center = {fmt(node.center)}, dpi = {fmt(node.dpi)}, " if node.file.lower().endswith(".svg") else ""
        return (f"file = {fmt(_shown_path(node.file, folder))}, layer = {fmt(node.layer)}, "
                f"origin = {fmt(node.origin)}, {svg}scale = {fmt(node.scale)}, convexity = {node.convexity}, {_special(node)}, "
                f"timestamp = {node.timestamp}")
    if isinstance(node, N.Geometry):
        return (f"file = {fmt(_shown_path(node.source, folder))}, layer = \"\", origin = [0, 0], scale = 1, "
                f"convexity = 1, $fn = 0, $fa = 12, $fs = 2, timestamp = {file_timestamp(node.source)}")
    return ""


def _extruded_file(node: N.Node) -> N.Import | None:
    """The import an extrusion's deprecated file= stands for, or None (an extrusion of children)."""
    if isinstance(node, N.LinearExtrude | N.RotateExtrude) and len(node.children) == 1:
        child = node.children[0]
        if isinstance(child, N.Import) and child.in_extrusion:
            return child
    return None


def _script_tag(node: N.Text) -> str | None:
    """The script OpenSCAD prints: HarfBuzz's tag for a given name (its first four letters,
    capitalised), else the one HarfBuzz guesses from the text; None (not printed) for digits
    and symbols alone."""
    if node.script is not None:
        return node.script[:4].capitalize()
    try:
        import uharfbuzz
    except ImportError:
        return "Latn"
    buffer = uharfbuzz.Buffer()
    buffer.add_str(node.text)
    buffer.guess_segment_properties()
    return buffer.script


def _shown_path(path: str, folder: str | None = None) -> str:
    """A file as OpenSCAD names it in a dump: relative to the main file's folder (OpenSCAD's
    working folder while it runs), else to the working folder."""
    try:
        return os.path.relpath(path, folder) if folder else os.path.relpath(path)
    except ValueError:  # another drive on Windows
        return path


def _geometry_as_node(node: N.Geometry) -> N.Node:
    """Finished geometry without a file behind it, as a polyhedron or polygon node."""
    value = node.value
    if node.dim == 2:
        polys = value.polygons()
        points, paths, start = [], [], 0
        for p in polys:
            points.extend(map(tuple, p))
            paths.append(tuple(range(start, start + len(p))))
            start += len(p)
        return N.Polygon(points=tuple(points), paths=tuple(paths))
    mesh = value.to_mesh()
    return N.Polyhedron(points=tuple(map(tuple, mesh.vertices)),
                        faces=tuple(tuple(f[::-1]) for f in mesh.faces.tolist()))


_OWN_LEAVES = (N.Prism, N.Torus, N.Pyramid, N.Wedge, N.Geometry)  # what openscad_equivalent rewrites


def openscad_equivalent(node: N.Node) -> N.Node:
    """The OpenSCAD node that makes the same geometry as one of solidgen's own leaves."""
    if not isinstance(node, _OWN_LEAVES):
        return node
    from solidgen import api

    if isinstance(node, N.Prism):
        return api.linear_extrude(node.h, api.polygon(node.base), center=node.center)
    if isinstance(node, N.Torus):
        return N.RotateExtrude(angle=360.0, fn=node.fn, fa=node.fa, fs=node.fs, children=(
            api.translate([node.R, 0, 0], api.circle(node.r, fn=node.fn, fa=node.fa, fs=node.fs)),))
    if isinstance(node, N.Pyramid | N.Wedge):
        mesh = node.solid().to_mesh()
        return N.Polyhedron(points=tuple(map(tuple, mesh.vertices)),
                            faces=tuple(tuple(f[::-1]) for f in mesh.faces.tolist()))
    if isinstance(node, N.Geometry) and not node.source:
        return _geometry_as_node(node)
    return node


_EXTRUSIONS = (N.LinearExtrude, N.RotateExtrude)  # the nodes that may stand for a file (_extruded_file)


def _lines(root: N.Node, out: list[str], folder: str | None = None) -> None:
    """Append the dump of `root`, one line a node; iterative, so deep trees cannot overflow."""
    stack: list[tuple[N.Node | None, int]] = [(root, 0)]
    pop, append = stack.pop, out.append
    pads = [""]  # pads[depth]: that many tabs
    while stack:
        node, depth = pop()
        while depth >= len(pads):
            pads.append("\t" * len(pads))
        pad = pads[depth]
        if node is None:  # the end of a node's children
            append(pad + "}")
            continue
        prefix = ""
        if isinstance(node, N.Modifier):  # written as a mark before the tabs of the line it marks
            marks = set()
            while isinstance(node, N.Modifier):
                marks.add(node.kind)
                node = node.children[0]
            prefix = ("%" if "%" in marks else "") + ("#" if "#" in marks else "")
        node = openscad_equivalent(node)
        title = node.primitive if isinstance(node, N.Unreadable) else node.name
        head = f"{prefix}{pad}{title}({_args(node, folder)})"
        children = node.children
        if not children or (isinstance(node, _EXTRUSIONS) and _extruded_file(node) is not None):
            append(head + ";")
            continue
        append(head + " {")
        stack.append((None, depth))
        inner = depth + 1
        stack.extend([(child, inner) for child in reversed(children)])


def dump(node: N.Node | Iterable[N.Node], *, relative_to: str | os.PathLike | None = None) -> str:
    """OpenSCAD .csg text for one node, or for a file's top-level nodes given as a list.

    Files (import, surface) are named relative to `relative_to`, the main .scad file's folder
    as OpenSCAD names them, or else to the working folder.
    """
    roots = [node] if isinstance(node, N.Node) else list(node)
    folder = os.fspath(relative_to) if relative_to is not None else None
    out: list[str] = []
    for root in roots:
        _lines(root, out, folder)
    return "\n".join(out) + "\n"
