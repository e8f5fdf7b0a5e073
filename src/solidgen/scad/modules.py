"""OpenSCAD's builtin modules as solidgen.api calls: OpenSCAD's parameter names, conversions and warnings.

Control flow (for, if, let, echo, assert, children, intersection_for) is the
evaluator's; every other builtin module only makes a node here.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

from solidgen import api
from solidgen.colors import parse_color
from solidgen.csg import nodes as N
from solidgen.errors import InvalidArgument, SolidgenError
from solidgen.scad.context import Scope
from solidgen.scad.extensions import EXTENSION_MODULES, lazy_module
from solidgen.scad.format import str_text
from solidgen.scad.operators import all_floats
from solidgen.scad.values import UNDEF, Value, c_int


@dataclass(frozen=True, slots=True)
class BuiltinSite:
    """What one call site of a builtin module gives each of its instantiations (made once per site)."""

    name: str
    warn: Callable[[str], None]
    show: Callable[[Value], str] = repr
    deprecate: Callable[[str], None] = field(default=lambda message: None)
    note: Callable[[str], None] = field(default=lambda line: None)  # a plain line, as OpenSCAD's notes
    deprecate_here: Callable[[str], None] = field(default=lambda message: None)  # ... at the call
    directory: Path | None = None  # the calling file's folder: relative file names start there
    document_root: Path | None = None  # the main file's folder: where OpenSCAD looks for a file next
    check_ranges: bool = False  # --check-parameter-ranges: warn of sizes and radii out of range
    line: int = 0  # the call's line (OpenSCAD names it when an imported file is missing)
    # the argument names in the order written (None: positional); None: positional ones, then `kwargs`
    written: tuple[str | None, ...] | None = None


def _from_site(name: str) -> property:
    return property(lambda call: getattr(call.site, name), doc=f"The call site's `{name}` (BuiltinSite).")


class BuiltinCall:
    """One instantiation of a builtin module, its arguments evaluated and children made.

    A plain __slots__ class, its place's constants in `site` (one per call site): a `.scad`
    tree makes one of these per builtin module instance.
    """

    __slots__ = ("site", "args", "kwargs", "children", "scope", "warn_args", "bound", "params")

    def __init__(self, site: BuiltinSite, args: list[Value], kwargs: dict[str, Value],
                 children: tuple[N.Node, ...], scope: Scope, warn_args: Callable[[str], None] | None = None,
                 bound: dict[str, Value] | None = None) -> None:
        self.site = site
        self.args = args
        self.kwargs = kwargs
        self.children = children
        self.scope = scope  # the instantiation's scope: its `$` variables (`special`)
        self.warn_args = warn_args  # argument-binding warnings (default: warn)
        self.bound = bound  # the arguments matched to parameters before they were evaluated
        self.params: dict[str, Value] = {}

    name = _from_site("name")
    warn = _from_site("warn")
    show = _from_site("show")
    deprecate = _from_site("deprecate")
    note = _from_site("note")
    deprecate_here = _from_site("deprecate_here")
    directory = _from_site("directory")
    document_root = _from_site("document_root")
    check_ranges = _from_site("check_ranges")
    line = _from_site("line")
    written = _from_site("written")

    def special(self, name: str) -> Value:
        """A `$` variable as the instantiation sees it (undef when unset)."""
        return self.scope.special(name)

    def bind(self, *names: str, also: tuple[str, ...] = ()) -> dict[str, Value]:
        """The arguments bound to parameters as OpenSCAD 2021.01 binds them ($ names left out).

        An OpenSCAD builtin's call comes bound already (`bound`: the evaluator matches its arguments
        against PARAMETERS before evaluating them, see argument_order). Otherwise (solidgen's own
        modules) the arguments are bound here against `names` (and `also`, the parameters that are
        named only), in the order written: a positional argument takes the next of `names` and a
        named one its name, the later winning. As OpenSCAD, this warns of surplus positional
        arguments, of names that are no parameter, and of a name given after a positional argument
        took it ("supplied more than once"; one named twice is warned of as the arguments are read).
        """
        if self.bound is not None:
            self.params = self.bound
            return self.bound
        if not names:
            names, also = PARAMETERS[self.name]
        warn = self.warn_args or self.warn
        written = self.written
        if written is None:
            written = (None,) * len(self.args) + tuple(self.kwargs)
        bound: dict[str, Value] = {}
        by_position: set[str] = set()  # parameters a positional argument holds now
        named: set[str] = set()
        index = 0
        for name in written:
            if name is None:
                if index < len(names):
                    bound[names[index]] = self.args[index]
                    by_position.add(names[index])
                elif index == len(names):
                    warn("Too many unnamed arguments supplied")
                index += 1
            elif name[0] != "$":
                if name not in names and name not in also:
                    warn(f"variable {name} not specified as parameter")
                if name in by_position and name not in named:
                    warn(f"argument {name} supplied more than once")
                named.add(name)
                by_position.discard(name)
                bound[name] = self.kwargs[name]
        self.params = bound
        return bound


def num(value: Value) -> float | None:
    """The value as a finite-or-not number, or None when it is not a number."""
    return value if isinstance(value, float) else None


def vec(value: Value, n: int) -> tuple[float, ...] | None:
    """A vector of exactly n numbers, or None."""
    if type(value) is tuple and len(value) == n and all_floats(value):
        return value
    return None


def _positive(x: float) -> bool:
    """A size or radius --check-parameter-ranges lets pass: finite and above zero."""
    return math.isfinite(x) and x > 0


def _finite(value: Value) -> float | None:
    """The value when it is a finite number (OpenSCAD's getFiniteDouble), else None."""
    return value if num(value) is not None and math.isfinite(value) else None


def _finite_pair(value: Value) -> bool:
    pair = vec(value, 2)
    return pair is not None and all(math.isfinite(x) for x in pair)


def _flag(value: Value) -> bool:
    return value is True


_FRAGMENT_NAMES = ("$fn", "$fa", "$fs")


def _specials(call: BuiltinCall) -> dict[str, float]:
    fn, fa, fs = call.scope.specials(_FRAGMENT_NAMES)  # the call's own $ arguments are in its scope
    return {"fn": fn if type(fn) is float else 0.0, "fa": fa if type(fa) is float else 12.0,
            "fs": fs if type(fs) is float else 2.0}


_F_MINIMUM = 0.01
PRIMITIVES = {"cube", "sphere", "cylinder", "polyhedron", "square", "circle", "polygon"}


def _primitive_specials(call: BuiltinCall) -> dict[str, float]:
    """$fn/$fa/$fs as OpenSCAD's primitives read them: a non-number is 0, and $fs and $fa
    below 0.01 are clamped with its warning (for every primitive, even a cube)."""
    fn, fa, fs = call.scope.specials(_FRAGMENT_NAMES)  # the call's own $ arguments are in its scope
    out = {"fn": fn if type(fn) is float else 0.0}
    for key, value in (("fs", fs), ("fa", fa)):  # warned of in this order
        out[key] = value if type(value) is float else 0.0
        if out[key] < _F_MINIMUM:
            call.warn(f"${key} too small - clamping to {_F_MINIMUM:f}")
            out[key] = _F_MINIMUM
    return out


def _size(call: BuiltinCall, value: Value, n: int, what: str) -> tuple[float, ...]:
    if value is UNDEF:
        return (1.0,) * n
    if isinstance(value, float):
        return (value,) * n
    found = vec(value, n)
    if found is None:
        call.warn(f"Unable to convert {call.name}(size={call.show(value)}, ...) parameter to a number or a {what} of numbers")
        return (1.0,) * n
    return found


def cube(call: BuiltinCall) -> N.Node:
    p = call.bind()
    _primitive_specials(call)
    size = _size(call, p.get("size", UNDEF), 3, "vec3")
    if call.check_ranges and not all(_positive(x) for x in size):
        call.warn(f"cube(size={call.show(p['size'])}, ...)")
    return api.cube(size, _flag(p.get("center")))


def square(call: BuiltinCall) -> N.Node:
    p = call.bind()
    _primitive_specials(call)
    size = _size(call, p.get("size", UNDEF), 2, "vec2")
    if call.check_ranges and not all(_positive(x) for x in size):
        call.warn(f"square(size={call.show(p['size'])}, ...)")
    return api.square(size, _flag(p.get("center")))


def _radius(call: BuiltinCall, p: dict[str, Value], r: str, d: str) -> float | None:
    """A diameter (halved) wins over a radius, with OpenSCAD's warning when both are numbers."""
    dv, rv = num(p.get(d, UNDEF)), num(p.get(r, UNDEF))
    if dv is not None:
        if rv is not None:
            call.warn(f"Ignoring radius variable '{r}' as diameter '{d}' is defined too.")
        return dv / 2
    return rv


def sphere(call: BuiltinCall) -> N.Node:
    p = call.bind()
    specials = _primitive_specials(call)
    r = _radius(call, p, "r", "d")
    if call.check_ranges and r is not None and not _positive(r):
        call.warn(f"sphere(r={call.show(r)})")
    return api.sphere(1.0 if r is None else r, **specials)


def circle(call: BuiltinCall) -> N.Node:
    p = call.bind()
    specials = _primitive_specials(call)
    r = _radius(call, p, "r", "d")
    if call.check_ranges and r is not None and not _positive(r):
        call.warn(f"circle(r={call.show(r)})")
    return api.circle(1.0 if r is None else r, **specials)


def cylinder(call: BuiltinCall) -> N.Node:
    p = call.bind()
    specials = _primitive_specials(call)
    h = num(p.get("h", UNDEF))
    base = _radius(call, p, "r", "d")
    r1, r2 = _radius(call, p, "r1", "d1"), _radius(call, p, "r2", "d2")
    if base is not None and (r1 is not None or r2 is not None):
        call.warn("Cylinder parameters ambiguous")
    # the range warning shows r1 (r2) where given, else r: undef when that is not given either
    given = (base if r1 is None else r1, base if r2 is None else r2)
    base = 1.0 if base is None else base
    r1, r2 = base if r1 is None else r1, base if r2 is None else r2
    if call.check_ranges:
        if h is not None and not _positive(h):
            call.warn(f"cylinder(h={call.show(h)}, ...)")
        if r1 < 0 or r2 < 0 or r1 == r2 == 0 or not (math.isfinite(r1) and math.isfinite(r2)):
            shown = [call.show(UNDEF if x is None else x) for x in given]
            call.warn(f"cylinder(r1={shown[0]}, r2={shown[1]}, ...)")
    # OpenSCAD keeps a cylinder with negative h or radii in the tree (it renders as nothing),
    # where api.cylinder would refuse it
    return N.Cylinder.frozen(h=1.0 if h is None else h, r1=r1, r2=r2, center=_flag(p.get("center")), **specials)


def _points(value: Value, n: int) -> tuple[tuple[float, ...], ...] | None:
    if not isinstance(value, tuple):
        return None
    out = []
    for p in value:
        if not isinstance(p, tuple) or len(p) < n or not all(isinstance(x, float) for x in p[:n]):
            return None
        out.append(p[:n])
    return tuple(out)


def _index_lists(value: Value) -> tuple[tuple[int, ...], ...] | None:
    if not isinstance(value, tuple):
        return None
    out = []
    for face in value:
        if not isinstance(face, tuple) or not all(isinstance(i, float) for i in face):
            return None
        out.append(tuple(int(i) for i in face))
    return tuple(out)


def _convexity(value: Value, default: int = 1) -> int:
    """A primitive's or an extrusion's convexity: the number as an int, where that is 1 or more."""
    c = c_int(value) if isinstance(value, float) else default
    return c if c >= 1 else default


def _signed_convexity(value: Value, default: int) -> int:
    """render()'s and projection()'s: any int (a negative one too), `default` for a non-number."""
    return c_int(value) if isinstance(value, float) else default


def _unsigned_convexity(value: Value) -> int:
    """minkowski()'s and resize()'s: the int kept as an unsigned one (-1 is 4294967295), 0 for a non-number."""
    return c_int(value) % (1 << 32) if isinstance(value, float) else 0


def polyhedron(call: BuiltinCall) -> N.Node | None:
    p = call.bind()
    _primitive_specials(call)
    points = _points(p.get("points", UNDEF), 3)
    faces_value = p.get("faces", UNDEF)
    if faces_value is UNDEF and "triangles" in p:
        call.deprecate("polyhedron(triangles=[]) will be removed in future releases. Use polyhedron(faces=[]) instead.")
        faces_value = p["triangles"]
    faces = _index_lists(faces_value)
    convexity = _convexity(p.get("convexity", UNDEF))
    if points is None or faces is None:
        # OpenSCAD 2021.01 keeps polyhedron(points = undef, ...) in its tree without a word
        return N.Unreadable(primitive="polyhedron", dimension=3, arguments=(
            f"points = {call.show(p.get('points', UNDEF))}, faces = {call.show(faces_value)}, "
            f"convexity = {convexity}"))
    return api.polyhedron(points, faces, convexity=convexity)


def _unconvertible_point(call: BuiltinCall, points: Value) -> str:
    """OpenSCAD's ERROR, printed on rendering, for a polygon's first point that is not two finite
    numbers ("" where points is no vector at all: that polygon is silently empty)."""
    if not isinstance(points, tuple):
        return ""
    for i, q in enumerate(points):
        if not (isinstance(q, tuple) and len(q) == 2 and all(type(x) is float and math.isfinite(x) for x in q)):
            return f"Unable to convert points[{i}] = {call.show(q)} to a vec2 of numbers"
    return ""


def polygon(call: BuiltinCall) -> N.Node | None:
    p = call.bind()
    _primitive_specials(call)
    points = _points(p.get("points", UNDEF), 2)
    if points is not None and not all(len(q) == 2 and all(map(math.isfinite, q)) for q in p["points"]):
        points = None  # OpenSCAD 2021.01 takes only finite [x, y] points; it dumps the others as given
    convexity = _convexity(p.get("convexity", UNDEF))
    if points is None:  # kept by OpenSCAD as polygon(points = undef, ...)
        return N.Unreadable(primitive="polygon", dimension=2, arguments=(
            f"points = {call.show(p.get('points', UNDEF))}, paths = {call.show(p.get('paths', UNDEF))}, "
            f"convexity = {convexity}"), problem=_unconvertible_point(call, p.get("points", UNDEF)))
    written = p.get("paths", UNDEF)
    paths, problems = _polygon_paths(written, len(points))
    return N.Polygon(points=points, paths=paths, convexity=convexity, written=call.show(written),
                     problems=problems)


def _point_index(value: Value) -> int:
    """A path entry as OpenSCAD 2021.01 reads it: `(unsigned int)toDouble()` on x86-64.

    A non-number is 0; a number is truncated to a 64-bit integer and its low 32 bits
    kept (-1 is 4294967295); NaN, infinities and numbers past 2**63 give 0.
    """
    if type(value) is not float or not -2.0**63 < value < 2.0**63:
        return 0
    return int(value) % 2**32


def _polygon_paths(value: Value, count: int) -> tuple[tuple[tuple[int, ...], ...], tuple[str, ...]]:
    """The outlines OpenSCAD 2021.01 makes of polygon()'s `paths` among `count` points, and the
    WARNINGs it prints while rendering for indices past the points (those are left out).

    Anything but a vector, and an empty one, is no paths (all points in order); an entry
    that is not a vector is an empty outline.
    """
    outlines, problems = [], []
    for i, entry in enumerate(value if isinstance(value, tuple) else ()):
        outline = []
        for j, index in enumerate(entry if isinstance(entry, tuple) else ()):
            k = _point_index(index)
            if k < count:
                outline.append(k)
            else:
                problems.append(f"Point index {k} is out of bounds (from paths[{i}][{j}])")
        outlines.append(tuple(outline))
    return tuple(outlines), tuple(problems)


def _group(call: BuiltinCall) -> N.Node:
    return api.group(call.children)


def _op(make: Callable[..., N.Node]) -> Callable[[BuiltinCall], N.Node]:
    return lambda call: make(call.children)


def translate(call: BuiltinCall) -> N.Node:
    v = call.bind().get("v", UNDEF)
    found = vec(v, 3) or ((vec(v, 2) or ()) and vec(v, 2) + (0.0,))
    if not found or not all(map(math.isfinite, found)):  # OpenSCAD then leaves the children in place
        call.warn(f"Unable to convert translate({call.show(v)}) parameter to a vec3 or vec2 of numbers")
        found = (0.0, 0.0, 0.0)
    return N.MultMatrix.frozen(call.children, matrix=api.translation(*found))


def rotate(call: BuiltinCall) -> N.Node:
    p = call.bind()
    a, v = p.get("a", UNDEF), p.get("v", UNDEF)
    if isinstance(a, tuple):
        # OpenSCAD reads z, y, x in turn into one variable: an unreadable angle repeats the last good one
        ok, last, angles = len(a) <= 3, 0.0, [0.0, 0.0, 0.0]
        for i in reversed(range(min(len(a), 3))):
            if num(a[i]) is not None:
                last = a[i]
            ok = ok and num(a[i]) is not None and math.isfinite(last)
            angles[i] = last
        if not ok:
            shown = f"a={call.show(a)}" + (f", v={call.show(v)}" if v is not UNDEF else "")
            call.warn(f"Problem converting rotate({shown}) parameter")
        elif v is not UNDEF:
            call.warn(f"When parameter a is supplied as vector, v is ignored rotate(a={call.show(a)}, "
                      f"v={call.show(v)})")
        return api.rotate(angles, call.children)
    angle = num(a)
    a_ok = angle is not None and math.isfinite(angle)
    axis = vec(v, 3) or (vec(v, 2) and vec(v, 2) + (0.0,))
    if v is not UNDEF and axis is None:
        shown = f"..., v={call.show(v)}" if a_ok else f"a={call.show(a)}, v={call.show(v)}"
        call.warn(f"Problem converting rotate({shown}) parameter")
    elif not a_ok:
        call.warn(f"Problem converting rotate(a={call.show(a)}) parameter")
    return api.rotate(angle if a_ok else 0.0, call.children, v=axis or (0.0, 0.0, 1.0))


def scale(call: BuiltinCall) -> N.Node:
    v = call.bind().get("v", UNDEF)
    if isinstance(v, float):
        factors = (v, v, v)
    elif vec(v, 3) is not None:
        factors = v
    elif vec(v, 2) is not None:
        factors = v + (1.0,)
    else:
        call.warn(f"Unable to convert scale({call.show(v)}) parameter to a number, a vec3 or vec2 of numbers "
                  "or a number")
        factors = (1.0, 1.0, 1.0)
    if call.check_ranges and not all(math.isfinite(f) and f != 0 for f in factors):
        call.warn(f"scale({call.show(v)})")
    return api.scale(factors, call.children)


def mirror(call: BuiltinCall) -> N.Node:
    v = call.bind().get("v", UNDEF)
    if vec(v, 3) is None and vec(v, 2) is None:
        call.warn(f"Unable to convert mirror({call.show(v)}) parameter to a vec3 or vec2 of numbers")
    normal = vec(v, 3) or ((vec(v, 2) or ()) and vec(v, 2) + (0.0,)) or (1.0, 0.0, 0.0)
    if not any(normal):
        return api.multmatrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]], call.children)
    return api.mirror(normal, call.children)


def multmatrix(call: BuiltinCall) -> N.Node:
    m = call.bind().get("m", UNDEF)
    rows = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
    if isinstance(m, tuple):
        for i, row in enumerate(m[:4]):
            if isinstance(row, tuple):
                for j, x in enumerate(row[:4]):
                    if isinstance(x, float):
                        rows[i][j] = x
    return api.multmatrix(rows, call.children)


def color(call: BuiltinCall) -> N.Node:
    p = call.bind()
    c, alpha = p.get("c", UNDEF), p.get("alpha", UNDEF)
    rgba = [-1.0, -1.0, -1.0, 1.0]  # OpenSCAD's "no colour"
    if isinstance(c, tuple):
        # the first four elements as numbers (anything else reads as 0), missing ones 1
        rgba = [(c[i] if num(c[i]) is not None else 0.0) if i < len(c) else 1.0 for i in range(4)]
        for x in rgba:
            if not 0.0 <= x <= 1.0:
                call.warn(f"color() expects numbers between 0.0 and 1.0. Value of {x:.1f} is out of range")
    elif isinstance(c, str):
        try:
            rgba = list(parse_color(c.lower()))
        except InvalidArgument:
            call.warn(f"Unable to parse color \"{c.lower()}\"")
            call.note("Please see https://en.wikipedia.org/wiki/Web_colors")
    if num(alpha) is not None:
        rgba[3] = alpha
    return N.Color(rgba=tuple(rgba), children=call.children)


def resize(call: BuiltinCall) -> N.Node:
    p = call.bind()
    size = p.get("newsize", UNDEF)
    if isinstance(size, tuple):  # OpenSCAD 2021.01 reads only a vector here; a number is [0, 0, 0]
        newsize = tuple((x if isinstance(x, float) else 0.0) for x in size[:3]) + (0.0,) * (3 - min(len(size), 3))
    else:
        newsize = (0.0, 0.0, 0.0)
    auto = p.get("auto", UNDEF)
    flags = (tuple(_flag(x) for x in auto[:3]) + (False,) * 3)[:3] if isinstance(auto, tuple) else (_flag(auto),) * 3
    node = api.resize(newsize, call.children, auto=flags)
    return N.Resize(newsize=node.newsize, auto=node.auto, convexity=_unsigned_convexity(p.get("convexity", UNDEF)),
                    children=node.children)


def _file_child(call: BuiltinCall, p: dict[str, Value]) -> tuple[N.Node, ...]:
    """The deprecated `file=` of the extrusions, read as the child import() it stands for."""
    value = p.get("file", UNDEF)
    file = _file(call, value)
    # rotate_extrude says so of any file given, linear_extrude only of one it reads as a name
    if file is None and (value is UNDEF or "rotate" not in call.name):
        return ()
    call.deprecate(f"Support for reading files in {call.name} will be removed in future releases. "
                   "Use a child import() instead.")
    if file is None:
        return ()
    layer, origin, factor = p.get("layer", UNDEF), vec(p.get("origin", UNDEF), 2), num(p.get("scale", UNDEF))
    node = api.load(file, layer=layer if isinstance(layer, str) else "", origin=origin or (0.0, 0.0),
                    scale=1.0 if factor is None else factor, **_specials(call))
    return (replace(node, in_extrusion=True, line=call.line) if isinstance(node, N.Import) else node,)


def linear_extrude(call: BuiltinCall) -> N.Node:
    p = call.bind()
    height = _finite(p.get("height", UNDEF))
    if height is None and call.args and _finite(call.args[0]) is not None:
        height = call.args[0]  # OpenSCAD takes a leading number as the height, not the file
    height = 100.0 if height is None else max(height, 0.0)
    twist = _finite(p.get("twist", UNDEF))
    slices = _finite(p.get("slices", UNDEF))  # a count below 1 means: OpenSCAD's own choice
    origin, s = p.get("origin", UNDEF), p.get("scale", UNDEF)
    if origin is not UNDEF and not _finite_pair(origin):
        call.warn(f"linear_extrude(..., origin={call.show(origin)}) could not be converted")
    factors = (s, s) if _finite(s) is not None else (vec(s, 2) if _finite_pair(s) else (1.0, 1.0))
    factors = tuple(max(f, 0.0) for f in factors)
    if origin is not UNDEF and not (_finite_pair(s) or num(s) is not None and math.isfinite(s)):
        # OpenSCAD 2021.01 checks the scale only when an origin is given (undef fails it then)
        call.warn(f"linear_extrude(..., scale={call.show(s)}) could not be converted")
    sp = _specials(call)
    children = _file_child(call, p) or call.children
    return api.linear_extrude(height, children, center=_flag(p.get("center")),
                              convexity=_convexity(p.get("convexity", UNDEF)), twist=twist or 0.0,
                              slices=int(slices) if slices is not None and int(slices) > 0 else None,
                              scale=factors, **sp)


def rotate_extrude(call: BuiltinCall) -> N.Node:
    p = call.bind()
    origin = p.get("origin", UNDEF)
    if origin is not UNDEF and not _finite_pair(origin):
        call.warn(f"rotate_extrude(..., origin={call.show(origin)}) could not be converted")
    angle = _finite(p.get("angle", UNDEF))
    children = _file_child(call, p) or call.children
    node = api.rotate_extrude(children, angle=360.0 if angle is None else angle,
                              convexity=_convexity(p.get("convexity", UNDEF), 2), **_specials(call))
    return replace(node, scad=True)  # a profile across the Y axis is then OpenSCAD's ERROR, and nothing


def offset(call: BuiltinCall) -> N.Node:
    p = call.bind()
    r, delta = num(p.get("r", UNDEF)), num(p.get("delta", UNDEF))
    if r is None and delta is not None:
        return api.offset(call.children, delta=delta if math.isfinite(delta) else 1.0,
                          chamfer=_flag(p.get("chamfer")), **_specials(call))
    # r wins over delta; neither given (or r not finite) is OpenSCAD's default r = 1
    return api.offset(call.children, r=r if r is not None and math.isfinite(r) else 1.0, **_specials(call))


def projection(call: BuiltinCall) -> N.Node:
    p = call.bind()
    return N.Projection(cut=_flag(p.get("cut")), convexity=_signed_convexity(p.get("convexity", UNDEF), 0),
                        children=call.children)


def render(call: BuiltinCall) -> N.Node:
    return api.render(call.children, convexity=_signed_convexity(call.bind().get("convexity", UNDEF), 1))


def minkowski(call: BuiltinCall) -> N.Node:
    return api.minkowski(call.children, convexity=_unsigned_convexity(call.bind().get("convexity", UNDEF)))


def text(call: BuiltinCall) -> N.Node:
    from solidgen.geom.text import HALIGNS, VALIGNS  # the text machinery only where text() is used

    p = call.bind()

    def word(name: str, default: str | None) -> str | None:
        value = p.get(name, UNDEF)
        return value if isinstance(value, str) else default

    value = p.get("text", UNDEF)
    shown = value if isinstance(value, str) else ""  # OpenSCAD 2021.01 writes nothing for a number or a list
    size, spacing = num(p.get("size", UNDEF)), num(p.get("spacing", UNDEF))
    # HarfBuzz reads a direction by its first letter ("ltl" is ltr); anything else is ltr
    given = (word("direction", "") or "")[:1].lower()
    direction = {"l": "ltr", "r": "rtl", "t": "ttb", "b": "btt"}.get(given, "ltr")
    halign, valign = word("halign", "left") or "left", word("valign", "baseline") or "baseline"
    node = api.text(shown, 10.0 if size is None else size, word("font", ""),
                    halign=halign if halign in HALIGNS else "left",
                    valign=valign if valign in VALIGNS else "baseline",
                    spacing=1.0 if spacing is None else spacing, direction=direction,
                    language=word("language", "en") or "en", script=word("script", None), **_specials(call))
    # an unknown alignment ("middle", "TOP") is laid out as the default, silently, and the tree
    # keeps the word as given (OpenSCAD 2021.01's dump shows it)
    return replace(node, halign=halign, valign=valign)


def _file(call: BuiltinCall, value: Value) -> str | None:
    """A file argument resolved against the calling file's folder (None when not a non-empty string)."""
    if not isinstance(value, str) or not value:
        return None
    path = Path(value)
    if not path.is_absolute() and call.directory is not None:
        path = call.directory / path
        root = call.document_root
        if not path.exists() and root is not None and (root / value).exists():
            # OpenSCAD's lookup_file(): a file missing beside the caller is taken from the main file's folder
            call.deprecate(f"Imported file ({value}) found in document root instead of relative to the "
                           "importing module. This behavior is deprecated")
            path = root / value
    return str(path)


def import_(call: BuiltinCall) -> N.Node | None:
    p = call.bind()
    for old, new in (("filename", "file"), ("layername", "layer")):
        if p.get(new, UNDEF) is UNDEF and p.get(old, UNDEF) is not UNDEF:
            call.deprecate(f"{old}= is deprecated. Please use {new}=")
            p[new] = p[old]
    file = _file(call, p.get("file", UNDEF))
    if file is None:  # OpenSCAD keeps an import of no file in the tree; it reads as nothing
        return N.Import(file="", **_specials(call))
    layer = p.get("layer", UNDEF)
    given = p.get("origin", UNDEF)
    if given is not UNDEF and not _finite_pair(given):
        # (sic: OpenSCAD 2021.01's import() names linear_extrude in this warning)
        call.warn(f"linear_extrude(..., origin={call.show(given)}) could not be converted")
    origin = vec(given, 2) if _finite_pair(given) else None
    scale_ = num(p.get("scale", UNDEF))
    dpi = num(p.get("dpi", UNDEF))
    if dpi is not None and not dpi >= 0.001:
        call.warn(f"Invalid dpi value giving, using default of 72.000000 dpi. Value must be positive "
                  f"and >= 0.001, file {p.get('file')}")
        dpi = None
    node = api.load(file, layer="" if layer is UNDEF else str_text(layer), origin=origin or (0.0, 0.0),
                    scale=1.0 if scale_ is None else scale_, convexity=_convexity(p.get("convexity", UNDEF)),
                    center=_flag(p.get("center")), dpi=72.0 if dpi is None else dpi, **_specials(call))
    return replace(node, line=call.line)


def surface(call: BuiltinCall) -> N.Node | None:
    p = call.bind()
    file = _file(call, p.get("file", UNDEF))
    if file is None:  # kept in the tree as OpenSCAD does; it reads as nothing
        return N.Surface(file="", center=_flag(p.get("center")), invert=_flag(p.get("invert")))
    return api.surface(file, _flag(p.get("center")), _flag(p.get("invert")),
                       convexity=_convexity(p.get("convexity", UNDEF)))


BUILTIN_MODULES: dict[str, Callable[[BuiltinCall], N.Node | None]] = {
    "cube": cube, "sphere": sphere, "cylinder": cylinder, "polyhedron": polyhedron,
    "circle": circle, "square": square, "polygon": polygon,
    "group": _group, "union": _op(api.union), "difference": _op(api.difference),
    "intersection": _op(api.intersection), "hull": _op(api.hull), "render": render,
    "minkowski": minkowski, "translate": translate, "rotate": rotate, "scale": scale,
    "mirror": mirror, "multmatrix": multmatrix, "color": color, "resize": resize,
    "linear_extrude": linear_extrude, "rotate_extrude": rotate_extrude, "offset": offset,
    "projection": projection,
    "text": text, "import": import_, "surface": surface,
}
# OpenSCAD 2021.01's parameters of each builtin module: (positional, named only). A call's arguments
# are matched against them before any is evaluated (solidgen.scad.argument_order). None: the module
# never looks at its arguments, so OpenSCAD evaluates none of them, `$` ones included.
PARAMETERS: dict[str, tuple[tuple[str, ...], tuple[str, ...]] | None] = {
    "cube": (("size", "center"), ()),
    "square": (("size", "center"), ()),
    "sphere": (("r",), ("d",)),
    "circle": (("r",), ("d",)),
    "cylinder": (("h", "r1", "r2", "center"), ("r", "d", "d1", "d2")),
    "polyhedron": (("points", "faces", "convexity"), ("triangles",)),
    "polygon": (("points", "paths", "convexity"), ()),
    "group": None, "union": None, "difference": None, "intersection": None,
    "hull": ((), ()),
    "render": (("convexity",), ()),
    "minkowski": (("convexity",), ()),
    "translate": (("v",), ()),
    "rotate": (("a", "v"), ()),
    "scale": (("v",), ()),
    "mirror": (("v",), ()),
    "multmatrix": (("m",), ()),
    "color": (("c", "alpha"), ()),
    "resize": (("newsize", "auto", "convexity"), ()),
    "linear_extrude": (("file", "layer", "height", "origin", "scale", "center", "twist", "slices"),
                       ("convexity",)),
    "rotate_extrude": (("file", "layer", "origin", "scale", "convexity", "angle"), ()),
    "offset": (("r", "delta", "chamfer"), ()),
    "projection": (("cut", "convexity"), ()),
    "text": (("text", "size", "font", "direction", "language", "script", "halign", "valign", "spacing"), ()),
    "import": (("file", "layer", "convexity", "origin", "scale"),
               ("filename", "layername", "width", "height", "center", "dpi")),
    "surface": (("file", "center", "invert", "convexity"), ()),
}


def _deprecated(target: str, replacement: str) -> Callable[[BuiltinCall], N.Node | None]:
    """One of OpenSCAD's deprecated module names: its DEPRECATED line, then the module it became."""
    def make(call: BuiltinCall) -> N.Node | None:
        call.deprecate_here(f"The {call.name}() module will be removed in future releases. "
                            f"Use {replacement}() instead.")
        return BUILTIN_MODULES[target](call)
    return make


BUILTIN_MODULES.update({
    "dxf_linear_extrude": _deprecated("linear_extrude", "linear_extrude"),
    "dxf_rotate_extrude": _deprecated("rotate_extrude", "rotate_extrude"),
    "import_stl": _deprecated("import", "import"),
    "import_off": _deprecated("import", "import"),
    "import_dxf": _deprecated("import", "import"),
})
PARAMETERS.update({"dxf_linear_extrude": PARAMETERS["linear_extrude"],
                   "dxf_rotate_extrude": PARAMETERS["rotate_extrude"],
                   "import_stl": PARAMETERS["import"], "import_off": PARAMETERS["import"],
                   "import_dxf": PARAMETERS["import"]})
BUILTIN_MODULES.update({name: lazy_module(target) for name, target in EXTENSION_MODULES.items()})


def instantiate(caught: list | None, call: BuiltinCall) -> N.Node | None:
    """The node a builtin module call makes (None: nothing); kernel-level complaints become warnings.

    `caught` is the list of a `warnings.catch_warnings(record=True)` (with the "always" filter)
    around the caller's whole run, where the warnings this call adds are taken from; None: this
    call records its own.
    """
    if caught is None:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            return instantiate(caught, call)
    mark = len(caught)
    try:
        node = BUILTIN_MODULES[call.name](call)
    except (SolidgenError, ValueError, TypeError, OverflowError) as error:
        call.warn(f"{call.name}(): {error}")
        node = None
    if len(caught) > mark:
        for item in caught[mark:]:
            call.warn(str(item.message))
        del caught[mark:]
    return node
