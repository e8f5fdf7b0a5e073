"""Evaluate a CSG tree to geometry: node -> Solid (3D) or Shape (2D), cached by structure.

The walk is iterative (deep trees do not hit Python's recursion limit) and every
node's result is cached by its structural key, so a subtree shared by several
parents, or equal to one evaluated before, is computed once.
"""

from __future__ import annotations

import atexit
import math
import os
import warnings
from collections import OrderedDict
from collections.abc import Callable

import numpy as np

from solidgen.csg import nodes as N
from solidgen.errors import GeometryErrorWarning, GeometryWarning, InvalidArgument
from solidgen.geom import extrude, offset, ops, primitives
from solidgen.geom.shape import Shape
from solidgen.geom.solid import Solid
from solidgen.geom.tessellation import (
    get_conical_helix_slices, get_diagonal_slices, get_fragments_from_r, get_helix_slices,
)

Value = Solid | Shape


class GeometryCache:
    """Least-recently-used results keyed by node key, bounded by entry count."""

    def __init__(self, max_entries: int = 4096) -> None:
        self.max_entries = max_entries
        self._items: OrderedDict[bytes, Value] = OrderedDict()
        self.hits = 0
        self.misses = 0

    def get(self, key: bytes) -> Value | None:
        value = self._items.get(key)
        if value is None:
            self.misses += 1
            return None
        self.hits += 1
        self._items.move_to_end(key)
        return value

    def put(self, key: bytes, value: Value) -> None:
        self._items[key] = value
        self._items.move_to_end(key)
        while len(self._items) > self.max_entries:
            self._items.popitem(last=False)

    def clear(self) -> None:
        self._items.clear()
        self.hits = self.misses = 0

    def __len__(self) -> int:
        return len(self._items)


CACHE = GeometryCache()
# Drop the kernel objects before interpreter shutdown, so nanobind sees nothing leaked.
atexit.register(CACHE.clear)

_RULES: dict[type, Callable[[N.Node, list[Value]], Value]] = {}


def _rule(*types: type) -> Callable:
    def register(fn: Callable) -> Callable:
        for t in types:
            _RULES[t] = fn
        return fn
    return register


def evaluate(node: N.Node, *, cache: GeometryCache | None = None) -> Value:
    """The geometry of `node`: a Solid for a 3D tree, a Shape for a 2D one.

    A subtree met again is computed once, but says its messages again where OpenSCAD would
    build it again: its geometry cache takes a node's result only when the node's parent is
    done, so equal siblings are each built (and warn) there.
    """
    cache = CACHE if cache is None else cache
    hit = cache.get(node.key)
    if hit is not None:
        return hit
    repeated = _repeated_keys(node)
    done: dict[bytes, Value] = {}
    said: dict[bytes, tuple[N.Node, list]] = {}  # a repeated node, first met, and its own messages
    cached: set[bytes] = set()  # what OpenSCAD's cache would hold by now
    stack: list[tuple[N.Node, bool]] = [(node, True), *((child, False) for child in reversed(node.children))]
    while stack:
        current, expanded = stack.pop()
        key = current.key
        if key in done:
            if key in said and key not in cached:  # OpenSCAD builds it again, its children cached by now
                first, messages = said[key]
                _say_again(first, messages, current, [done[c.key] for c in current.children])
            continue
        if not expanded:
            hit = cache.get(key)
            if hit is not None:
                done[key] = hit
                cached.add(key)
                continue
            stack.append((current, True))
            stack.extend((child, False) for child in reversed(current.children))
            continue
        rule = _RULES.get(type(current))
        if rule is None:
            raise InvalidArgument(f"no evaluation rule for node type {type(current).__name__}")
        operands = [done[c.key] for c in current.children]
        if key in repeated:
            done[key], messages = _saying(rule, current, operands)
            said[key] = (current, messages)
        else:
            done[key] = rule(current, operands)
        for child, value in zip(current.children, operands):  # OpenSCAD caches them now
            cache.put(child.key, value)
            cached.add(child.key)
    cache.put(node.key, done[node.key])
    return done[node.key]


def _repeated_keys(root: N.Node) -> set[bytes]:
    """Keys of the subtrees that occur more than once in the tree."""
    seen, repeated, stack = {root.key}, set(), [root]
    while stack:
        for child in stack.pop().children:
            if child.key in seen:
                repeated.add(child.key)
            else:
                seen.add(child.key)
                stack.append(child)
    return repeated


def _saying(rule: Callable, node: N.Node, operands: list[Value]) -> tuple[Value, list[tuple[str, type[Warning]]]]:
    """The rule's value and the geometry messages it gave (given on as well, to be said again)."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        value = rule(node, operands)
    for w in caught:
        warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return value, [(str(w.message), w.category) for w in caught if issubclass(w.category, GeometryWarning)]


def _say_again(first: N.Node, messages: list[tuple[str, type[Warning]]], again: N.Node,
               operands: list[Value]) -> None:
    """The messages `first` gave, as the equal node `again` (with these operands) gives them:
    with its own places."""
    moved = dict(zip(_placed(first, operands), _placed(again, operands)))
    for message, category in messages:
        warnings.warn(moved.get(message, message), category, stacklevel=3)


def _placed(node: N.Node, operands: list[Value]) -> list[str]:
    """The node's messages that name a place in the source (where equal nodes differ)."""
    if isinstance(node, N.Polygon):
        return [problem + node.made_at() for problem in node.problems]
    if isinstance(node, N.Unreadable):
        return [node.problem + node.made_at()] if node.problem else []
    return _mixed_lines(*_collected(node, operands))


def _collected(node: N.Node, values: list[Value]) -> tuple[list[tuple[N.Node, Value]], int]:
    """The children an operation takes, with their values (background `%` ones are none), and its
    dimension: the first of theirs that has one (an empty group has none), as openscad 2021.01 takes them."""
    items = [(child, value) for child, value in zip(node.children, values) if not N.is_background(child)]
    return items, next((child.dim for child, _ in items if child.dim), 0)


def _mixed_lines(items: list[tuple[N.Node, Value]], dim: int) -> list[str]:
    """openscad's words for the children of the other dimension an operation leaves out: 'Mixing'
    once, at the first that is not empty, then 'Ignoring' at each, in the order written."""
    other = [(child, value) for child, value in items if child.dim and child.dim != dim]
    mixing = next((child for child, value in other if not value.is_empty()), None)
    lines = [] if mixing is None else [f"Mixing 2D and 3D objects is not supported{mixing.made_at()}"]
    return lines + [f"Ignoring {child.dim}D child object for {dim}D operation{child.made_at()}" for child, _ in other]


def evaluate_solid(node: N.Node) -> Solid:
    value = evaluate(node)
    if isinstance(value, Shape):
        if value.is_empty() and node.dim == 0:
            return Solid()
        raise InvalidArgument("this model is 2D: extrude it (linear_extrude, rotate_extrude) to get a solid")
    return value


def evaluate_shape(node: N.Node) -> Shape:
    value = evaluate(node)
    if isinstance(value, Solid):
        if value.is_empty() and node.dim == 0:
            return Shape()
        raise InvalidArgument("this model is 3D: use projection() to get a 2D shape")
    return value


# -- helpers -------------------------------------------------------------------------------


def _operands(node: N.Node, values: list[Value]) -> tuple[int, list[Value | None]]:
    """An operation's dimension and operands as openscad 2021.01 takes them, with its warnings: a
    child of the other dimension is left out (None), as is an empty group (None, which empties an
    intersection, and a difference whose first operand it is)."""
    items, dim = _collected(node, values)
    for line in _mixed_lines(items, dim):
        warnings.warn(line, GeometryWarning, stacklevel=3)
    return dim, [value if child.dim == dim else None for child, value in items]


def _same_dim(node: N.Node, values: list[Value]) -> tuple[int, list[Value]]:
    """The operation's dimension and the operands of that dimension (see _operands)."""
    dim, operands = _operands(node, values)
    return dim, [value for value in operands if value is not None]


def _empty(dim: int) -> Value:
    return Shape() if dim == 2 else Solid()


def _merged(values: list[Value], kind: type) -> Value:
    """The union of operands already known to be of one kind (none: empty)."""
    if len(values) == 1:
        return values[0]
    return kind.boolean(values, "union") if values else kind()


def _union_of(node: N.Node, values: list[Value]) -> Value:
    """The implicit union of a node's children, as OpenSCAD's group of them."""
    dim, kept = _same_dim(node, values)
    return _merged(kept, Shape if dim == 2 else Solid)


def _children_of_dim(node: N.Node, values: list[Value], want: int, what: str) -> list[Value]:
    kept = []
    for child, value in zip(node.children, values):
        if child.dim == want:
            kept.append(value)
        elif child.dim:
            warnings.warn(f"{what}() got a {child.dim}D child; it takes {want}D children only",
                          GeometryWarning, stacklevel=2)
    return kept


# -- primitives ---------------------------------------------------------------------------


@_rule(N.Cube)
def _cube(node: N.Cube, _: list) -> Value:
    return primitives.cube(node.size, center=node.center)


@_rule(N.Sphere)
def _sphere(node: N.Sphere, _: list) -> Value:
    return primitives.sphere(node.r, get_fragments_from_r(node.r, node.fn, node.fs, node.fa))


@_rule(N.Cylinder)
def _cylinder(node: N.Cylinder, _: list) -> Value:
    fragments = get_fragments_from_r(max(node.r1, node.r2), node.fn, node.fs, node.fa)
    return primitives.cylinder(node.h, node.r1, node.r2, fragments, center=node.center)


@_rule(N.Polyhedron)
def _polyhedron(node: N.Polyhedron, _: list) -> Value:
    return primitives.polyhedron(node.points, node.faces, repair=node.repair)


@_rule(N.Prism)
def _prism(node: N.Prism, _: list) -> Value:
    return primitives.prism(np.asarray(node.base), node.h, center=node.center)


@_rule(N.Pyramid)
def _pyramid(node: N.Pyramid, _: list) -> Value:
    return primitives.pyramid(np.asarray(node.base), node.h, center=node.center)


@_rule(N.Torus)
def _torus(node: N.Torus, _: list) -> Value:
    major = get_fragments_from_r(node.R + node.r, node.fn, node.fs, node.fa)
    minor = get_fragments_from_r(node.r, node.fn, node.fs, node.fa)
    return primitives.torus(node.R, node.r, major, minor)


@_rule(N.Wedge)
def _wedge(node: N.Wedge, _: list) -> Value:
    return primitives.wedge(node.size, center=node.center)


@_rule(N.Geometry)
def _geometry(node: N.Geometry, _: list) -> Value:
    return node.value


@_rule(N.Circle)
def _circle(node: N.Circle, _: list) -> Value:
    return primitives.circle(node.r, get_fragments_from_r(node.r, node.fn, node.fs, node.fa))


@_rule(N.Square)
def _square(node: N.Square, _: list) -> Value:
    return primitives.square(node.size, center=node.center)


@_rule(N.Unreadable)
def _unreadable(node: N.Unreadable, _: list) -> Value:
    if node.problem:  # OpenSCAD prints it while rendering, and goes on
        warnings.warn(node.problem + node.made_at(), GeometryErrorWarning, stacklevel=2)
    return Shape() if node.dim == 2 else Solid.empty()


@_rule(N.Import)
def _import(node: N.Import, _: list) -> Value:
    from solidgen import io

    if not node.file:  # import() of no file: OpenSCAD's empty result
        return Solid.empty()
    if _unreadable_import(node):  # from a .scad file: OpenSCAD's warning, and nothing
        suffix = os.path.splitext(node.file)[1].lower()
        if suffix == ".dxf":
            message = f"Can't open DXF file '{node.file}'."
        elif suffix == ".3mf":
            message = f"Could not read file '{node.file}', import() at line {node.line}"
        else:
            message = f"Can't open import file '{node.file}', import() at line {node.line}"
        warnings.warn(message, GeometryWarning, stacklevel=2)
        return Shape() if node.dim == 2 else Solid.empty()
    if node.dim == 2:
        options = {"fn": node.fn, "fa": node.fa, "fs": node.fs}
        if node.file.lower().endswith(".dxf"):
            options.update(layer=node.layer or None, origin=node.origin, scale=node.scale)
        else:
            options = {"center": node.center, "dpi": node.dpi}
        return io.load_shape(node.file, **options)
    return io.load(node.file).to_solid()


def _unreadable_import(node: N.Node) -> bool:
    """An import() written in a .scad file (it has a line) of a mesh or DXF file that is not
    there: OpenSCAD 2021.01 warns and goes on, where the Python API's import raises. SVG stays
    an error (OpenSCAD prints an ERROR line for it)."""
    return (isinstance(node, N.Import) and node.line > 0 and not node.file.lower().endswith(".svg")
            and not os.path.isfile(node.file))


@_rule(N.Surface)
def _surface(node: N.Surface, _: list) -> Value:
    from solidgen.geom.surface import surface

    if not node.file:
        return Solid.empty()
    if not os.path.isfile(node.file):  # OpenSCAD 2021.01 warns (while rendering) and makes nothing
        warnings.warn(f"The file '{node.file}' couldn't be opened.", GeometryWarning, stacklevel=2)
        return Solid.empty()
    return surface(node.file, center=node.center, invert=node.invert, convexity=node.convexity)


@_rule(N.Text)
def _text(node: N.Text, _: list) -> Value:
    from solidgen.geom.text import HALIGNS, VALIGNS, text

    if not math.isfinite(node.size):  # OpenSCAD draws nothing at an infinite size, and says nothing
        return Shape()
    # a .scad text() keeps an unknown alignment as written; OpenSCAD lays it out as the default
    halign = node.halign if node.halign in HALIGNS else "left"
    valign = node.valign if node.valign in VALIGNS else "baseline"
    return text(node.text, size=node.size, font=node.font, halign=halign, valign=valign,
                spacing=node.spacing, direction=node.direction, language=node.language,
                script=node.script or "latin", fn=node.fn, fa=node.fa, fs=node.fs)


@_rule(N.Polygon)
def _polygon(node: N.Polygon, _: list) -> Value:
    for problem in node.problems:  # OpenSCAD prints them while rendering, and goes on
        warnings.warn(problem + node.made_at(), GeometryWarning, stacklevel=2)
    return primitives.polygon(node.points, node.paths)


# -- booleans --------------------------------------------------------------------------------


@_rule(N.Group, N.Union, N.Render)
def _union(node: N.Node, values: list[Value]) -> Value:
    return _union_of(node, values)


@_rule(N.Difference, N.Intersection)
def _difference(node: N.Node, values: list[Value]) -> Value:
    dim, operands = _operands(node, values)
    intersection = isinstance(node, N.Intersection)
    if not operands or operands[0] is None or (intersection and None in operands):
        return _empty(dim)
    kept = [value for value in operands if value is not None]
    return (Shape if dim == 2 else Solid).boolean(kept, "intersection" if intersection else "difference")


@_rule(N.Modifier)
def _modifier(node: N.Modifier, values: list[Value]) -> Value:
    # `#` is part of the model; `%` (background) is dropped, as OpenSCAD's full render drops it.
    if node.kind == "#":
        return values[0]
    return _empty(node.children[0].dim)


# -- transforms and attributes ---------------------------------------------------------------


@_rule(N.MultMatrix)
def _multmatrix(node: N.MultMatrix, values: list[Value]) -> Value:
    value = _union_of(node, values)
    m = np.asarray(node.matrix, dtype=np.float64)
    if not np.isfinite(m).all():
        warnings.warn("Transformation matrix contains Not-a-Number and/or Infinity - removing object.",
                      GeometryWarning, stacklevel=2)
        return _empty(node.dim)
    if isinstance(value, Shape):
        if np.linalg.det(m[:2, :2]) == 0:
            warnings.warn("Scaling a 2D object with 0 - removing object", GeometryWarning, stacklevel=2)
            return Shape()
        return value.transform(m)
    if np.linalg.det(m[:3, :3]) == 0:
        warnings.warn("Scaling a 3D object with 0 - removing object", GeometryWarning, stacklevel=2)
        return Solid()
    return value.transform(m)


@_rule(N.Color)
def _color(node: N.Color, values: list[Value]) -> Value:
    value = _union_of(node, values)
    if isinstance(value, Solid) and not value.is_empty():
        return value.color(node.rgba)
    return value


@_rule(N.Resize)
def _resize(node: N.Resize, values: list[Value]) -> Value:
    value = _union_of(node, values)
    if value.is_empty():
        return value
    lo, hi = value.bounds()
    n = len(lo)
    factors = ops.resize_factors(hi - lo, node.newsize[:n], node.auto[:n])
    m = np.diag(list(factors) + [1.0] * (4 - n))
    return value.transform(m)


# -- operations ------------------------------------------------------------------------------


@_rule(N.Hull)
def _hull(node: N.Hull, values: list[Value]) -> Value:
    dim, kept = _same_dim(node, values)
    return ops.hull_2d(kept) if dim == 2 else ops.hull(kept)


@_rule(N.Minkowski)
def _minkowski(node: N.Minkowski, values: list[Value]) -> Value:
    dim, kept = _same_dim(node, values)
    return ops.minkowski_2d(kept) if dim == 2 else ops.minkowski(kept)


def _max_radius_sqr(shape: Shape) -> float:
    pts = shape.polygons()
    return max((float((p * p).sum(axis=1).max()) for p in pts), default=0.0)


def extrude_slices(node: N.LinearExtrude, shape: Shape) -> int:
    """Slices OpenSCAD 2021.01 uses when `slices` is not given (GeometryEvaluator's extrudePolygon).

    With twist: a helix over $fn/$fa/$fs, or a conical helix when the scale is
    uniform and not 1 (a non-uniform scale with twist uses the plain helix).
    Without twist: one slice, unless a non-uniform scale makes the sides
    curve, when the longest slanted vertex path over $fs (or $fn) decides.
    """
    if node.slices is not None:
        return node.slices
    sx, sy = node.scale
    if node.twist != 0:
        r_sqr = _max_radius_sqr(shape)
        if (sx == 1.0 and sy == 1.0) or sx != sy:
            return get_helix_slices(r_sqr, node.height, node.twist, node.fn, node.fs, node.fa)
        return get_conical_helix_slices(r_sqr, node.height, node.twist, sx, node.fn, node.fs, node.fa)
    if sx != sy:
        points = np.concatenate(shape.polygons())
        moved = points - points * [sx, sy]
        delta_sqr = float((moved * moved).sum(axis=1).max(initial=0.0))
        return get_diagonal_slices(delta_sqr, node.height, node.fn, node.fs)
    return 1


@_rule(N.LinearExtrude)
def _linear_extrude(node: N.LinearExtrude, values: list[Value]) -> Value:
    shapes = _children_of_dim(node, values, 2, "linear_extrude")
    shape = _merged(shapes, Shape)
    if shape.is_empty():
        return Solid()
    return extrude.linear_extrude(shape, node.height, center=node.center, twist=node.twist,
                                  slices=extrude_slices(node, shape), scale=node.scale,
                                  segments=node.segments or 0)


@_rule(N.RotateExtrude)
def _rotate_extrude(node: N.RotateExtrude, values: list[Value]) -> Value:
    shapes = _children_of_dim(node, values, 2, "rotate_extrude")
    shape = _merged(shapes, Shape)
    if shape.is_empty():
        return Solid()
    max_x = max(float(np.abs(p[:, 0]).max()) for p in shape.polygons())
    fragments = get_fragments_from_r(max_x, node.fn, node.fs, node.fa)
    try:
        return extrude.rotate_extrude(shape, angle=node.angle, fragments=fragments)
    except InvalidArgument as problem:  # a profile across the Y axis
        if not node.scad:
            raise
        warnings.warn(str(problem), GeometryErrorWarning, stacklevel=2)  # OpenSCAD: ERROR, nothing, go on
        return Solid()


@_rule(N.Offset)
def _offset(node: N.Offset, values: list[Value]) -> Value:
    shapes = _children_of_dim(node, values, 2, "offset")
    shape = _merged(shapes, Shape)
    if node.r is not None:
        fragments = get_fragments_from_r(abs(node.r), node.fn, node.fs, node.fa)
        return offset.offset(shape, r=node.r, fragments=fragments)
    return offset.offset(shape, delta=node.delta, chamfer=node.chamfer)


@_rule(N.Projection)
def _projection(node: N.Projection, values: list[Value]) -> Value:
    solids = _children_of_dim(node, values, 3, "projection")
    solid = _merged(solids, Solid)
    return ops.projection(solid, cut=node.cut)
