"""The CSG tree as OpenSCAD's .csg text (what `openscad -o x.csg` writes).

Numbers print as C++ streams print doubles (6 significant digits), node by
node in OpenSCAD 2021.01's argument order. solidgen's own primitives
(prism, pyramid, torus, wedge) and finished geometry are written as the
OpenSCAD nodes that make the same geometry, so the dump stays valid OpenSCAD.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from solidgen.csg import nodes as N


def fmt(value: Any) -> str:
    """One value in OpenSCAD's dump notation."""
    if value is None:
        return "undef"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return f"{float(value):g}"
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n").replace("\t", "\\t")
        return f'"{escaped}"'
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(fmt(v) for v in value) + "]"
    raise TypeError(f"cannot write {type(value).__name__} in a .csg dump")


def _special(node: Any) -> str:
    return f"$fn = {fmt(node.fn)}, $fa = {fmt(node.fa)}, $fs = {fmt(node.fs)}"


def _args(node: N.Node) -> str:
    """The text between the parentheses of `node`'s dump line."""
    if isinstance(node, N.Cube | N.Square):
        return f"size = {fmt(node.size)}, center = {fmt(node.center)}"
    if isinstance(node, N.Sphere | N.Circle):
        return f"{_special(node)}, r = {fmt(node.r)}"
    if isinstance(node, N.Cylinder):
        return (f"{_special(node)}, h = {fmt(node.h)}, r1 = {fmt(node.r1)}, r2 = {fmt(node.r2)}, "
                f"center = {fmt(node.center)}")
    if isinstance(node, N.Polyhedron):
        return f"points = {fmt(node.points)}, faces = {fmt(node.faces)}, convexity = {node.convexity}"
    if isinstance(node, N.Polygon):
        return f"points = {fmt(node.points)}, paths = {fmt(node.paths)}, convexity = {node.convexity}"
    if isinstance(node, N.MultMatrix):
        return fmt(node.matrix)
    if isinstance(node, N.Color):
        return fmt(node.rgba)
    if isinstance(node, N.Render):
        return f"convexity = {node.convexity}"
    if isinstance(node, N.Minkowski):
        return f"convexity = {node.convexity}"
    if isinstance(node, N.Resize):
        # OpenSCAD writes these two vectors without spaces.
        newsize = ",".join(fmt(x) for x in node.newsize)
        auto = ",".join("1" if a else "0" for a in node.auto)
        return f"newsize = [{newsize}], auto = [{auto}], convexity = {node.convexity}"
    if isinstance(node, N.LinearExtrude):
        text = f"height = {fmt(node.height)}, center = {fmt(node.center)}, convexity = {node.convexity}"
        if node.twist != 0:
            text += f", twist = {fmt(node.twist)}"
        if node.slices is not None:
            text += f", slices = {node.slices}"
        text += f", scale = {fmt(node.scale)}"
        if node.slices is None:
            text += f", {_special(node)}"
        return text
    if isinstance(node, N.RotateExtrude):
        return f"angle = {fmt(node.angle)}, convexity = {node.convexity}, {_special(node)}"
    if isinstance(node, N.Offset):
        if node.r is not None:
            return f"r = {fmt(node.r)}, {_special(node)}"
        return f"delta = {fmt(node.delta)}, chamfer = {fmt(node.chamfer)}, {_special(node)}"
    if isinstance(node, N.Projection):
        return f"cut = {fmt(node.cut)}, convexity = {node.convexity}"
    if isinstance(node, N.Geometry):
        return (f"file = {fmt(node.source)}, layer = \"\", origin = [0, 0], scale = 1, convexity = 1, "
                f"$fn = 0, $fa = 12, $fs = 2, timestamp = 0")
    return ""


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


def openscad_equivalent(node: N.Node) -> N.Node:
    """The OpenSCAD node that makes the same geometry as one of solidgen's own leaves."""
    from solidgen import api

    if isinstance(node, N.Prism):
        solid = api.linear_extrude(node.h, api.polygon(node.base), center=node.center)
        return solid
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


def _lines(node: N.Node, depth: int, out: list[str]) -> None:
    node = openscad_equivalent(node)
    pad = "\t" * depth
    head = f"{pad}{node.name}({_args(node)})"
    if not node.children:
        out.append(head + ";")
        return
    out.append(head + " {")
    for child in node.children:
        _lines(child, depth + 1, out)
    out.append(pad + "}")


def dump(node: N.Node | Iterable[N.Node]) -> str:
    """OpenSCAD .csg text for one node, or for a file's top-level nodes given as a list."""
    roots = [node] if isinstance(node, N.Node) else list(node)
    out: list[str] = []
    for root in roots:
        _lines(root, 0, out)
    return "\n".join(out) + "\n"
