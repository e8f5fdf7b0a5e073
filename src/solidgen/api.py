"""The Python modeling API: OpenSCAD's primitives and operations as functions that build nodes.

Argument names and defaults are OpenSCAD's, so a line of .scad reads the same
in Python; the special variables are the keywords `fn`, `fa`, `fs`.
"""

from __future__ import annotations

import importlib
import sys
import warnings
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from solidgen.colors import parse_color
from solidgen.csg import nodes as N
from solidgen.errors import GeometryWarning, InvalidArgument
from solidgen.geom.tessellation import circle_points

if TYPE_CHECKING:
    import numpy as np

    from solidgen.render.camera import Camera
    from solidgen.render.colors import ColorLike

Number = float | int


class _ImportedOnFirstUse:
    """A module this one names but imports only when one of its attributes is first read.

    The module then takes the stand-in's place among this module's globals, so later
    calls pay nothing. The transforms (and numpy under them) load with the first
    transform built, not with the .scad evaluator: a run that only echoes needs neither.
    """

    def __init__(self, module: str, alias: str) -> None:
        self._module = module
        self._alias = alias

    def __getattr__(self, name: str) -> Any:
        module = importlib.import_module(self._module)
        globals()[self._alias] = module
        return getattr(module, name)


T = _ImportedOnFirstUse("solidgen.geom.transforms", "T")


def _numpy_type(name: str) -> type | tuple[()]:
    """numpy's type `name`, or () (an isinstance of nothing) while numpy is not loaded: no value is one then."""
    np = sys.modules.get("numpy")
    return () if np is None else getattr(np, name)


def _is_number(value: object) -> bool:
    """An int, float or numpy number."""
    return isinstance(value, (int, float)) or isinstance(value, _numpy_type("number"))


def _vec(value: Number | Sequence[Number], n: int, what: str) -> tuple[float, ...]:
    """A scalar repeated n times, or a vector of n numbers (missing entries from a shorter one are errors)."""
    if _is_number(value):
        return (float(value),) * n
    values = [float(v) for v in value]
    if len(values) != n:
        raise InvalidArgument(f"{what} needs a number or a vector of {n} numbers, got {len(values)}")
    return tuple(values)


def _radius(r: Number | None, d: Number | None, default: float) -> float:
    if d is not None:
        return float(d) / 2.0
    if r is not None:
        return float(r)
    return default


# OpenSCAD's F_MINIMUM: a primitive's $fa and $fs are clamped up to it, with a warning.
_F_MINIMUM = 0.01


def _primitive_special(fn: Number, fa: Number, fs: Number) -> tuple[float, float, float]:
    """$fn/$fa/$fs of a primitive, with $fa and $fs clamped as OpenSCAD clamps them."""
    fa, fs = float(fa), float(fs)
    if fs < _F_MINIMUM:
        warnings.warn(f"$fs too small - clamping to {_F_MINIMUM:f}", GeometryWarning, stacklevel=3)
        fs = _F_MINIMUM
    if fa < _F_MINIMUM:
        warnings.warn(f"$fa too small - clamping to {_F_MINIMUM:f}", GeometryWarning, stacklevel=3)
        fa = _F_MINIMUM
    return float(fn), fa, fs


def _check_special(fn: Number, fa: Number, fs: Number) -> tuple[float, float, float]:
    """$fn/$fa/$fs of an operation (OpenSCAD does not clamp these), which must be positive."""
    if fa <= 0 or fs <= 0:
        raise InvalidArgument(f"fa and fs must be positive (got fa={fa}, fs={fs})")
    return float(fn), float(fa), float(fs)


def _nodes(items: Iterable[N.Node | Iterable[N.Node]]) -> tuple[N.Node, ...]:
    """Flatten node arguments: `union(a, b)` and `union([a, b])` mean the same."""
    if type(items) is tuple and len(items) == 1 and type(items[0]) is tuple and N.NODE_TYPES.issuperset(
            map(type, items[0])):
        return items[0]  # the .scad evaluator's one tuple of children
    out: list[N.Node] = []
    for item in items:
        if isinstance(item, N.Node):
            out.append(item)
        elif type(item) in (tuple, list) or (isinstance(item, Iterable) and not isinstance(item, (str, bytes))):
            out.extend(_nodes(item))
        else:
            raise InvalidArgument(f"expected a solidgen node, got {type(item).__name__}")
    return tuple(out)


# -- 3D primitives ----------------------------------------------------------------------


def cube(size: Number | Sequence[Number] = 1, center: bool = False) -> N.Node:
    """A box of `size` (a number or [x, y, z]) with a corner at the origin, or centred."""
    return N.Cube.frozen(size=_vec(size, 3, "cube size"), center=bool(center))


def cuboid(size: Number | Sequence[Number] = 1, center: bool = False) -> N.Node:
    """Another name for `cube`, as the lectures call it."""
    return cube(size, center)


def sphere(r: Number | None = None, *, d: Number | None = None,
           fn: Number = 0, fa: Number = 12, fs: Number = 2) -> N.Node:
    """A sphere tessellated exactly as OpenSCAD's (rings, no poles)."""
    fn, fa, fs = _primitive_special(fn, fa, fs)
    return N.Sphere.frozen(r=_radius(r, d, 1.0), fn=fn, fa=fa, fs=fs)


def cylinder(h: Number = 1, r1: Number | None = None, r2: Number | None = None,
             center: bool = False, *, r: Number | None = None, d: Number | None = None,
             d1: Number | None = None, d2: Number | None = None,
             fn: Number = 0, fa: Number = 12, fs: Number = 2) -> N.Node:
    """A cylinder standing on +Z; a cone or frustum when r1 and r2 differ.

    Raises:
        InvalidArgument: if `h` or a radius is negative.
    """
    fn, fa, fs = _primitive_special(fn, fa, fs)
    base = _radius(r, d, 1.0)
    bottom = _radius(r1, d1, base)
    top = _radius(r2, d2, base)
    if h < 0 or bottom < 0 or top < 0:
        raise InvalidArgument(f"cylinder needs h >= 0 and radii >= 0 (got h={h}, r1={bottom}, r2={top})")
    return N.Cylinder.frozen(h=float(h), r1=bottom, r2=top, center=bool(center), fn=fn, fa=fa, fs=fs)


def cone(h: Number = 1, r1: Number = 1, r2: Number = 0, center: bool = False, **special: Number) -> N.Node:
    """A cone (a cylinder whose top radius defaults to 0)."""
    return cylinder(h, r1, r2, center, **special)


def polyhedron(points: Sequence[Sequence[Number]], faces: Sequence[Sequence[int]] | None = None, *,
               triangles: Sequence[Sequence[int]] | None = None, convexity: int = 1,
               repair: bool = False) -> N.Node:
    """A solid from points and faces listed clockwise seen from outside (OpenSCAD's order).

    An invalid face list raises GeometryError on evaluation unless `repair` is set.
    """
    faces = faces if faces is not None else triangles
    if faces is None:
        raise InvalidArgument("polyhedron needs faces (a list of point-index lists)")
    pts = [tuple(float(x) for x in p) for p in points]
    if any(len(p) != 3 for p in pts):
        raise InvalidArgument("polyhedron points must each have 3 coordinates")
    return N.Polyhedron(points=tuple(pts), faces=tuple(tuple(int(i) for i in f) for f in faces),
                        convexity=int(convexity), repair=bool(repair))


def _base_polygon(base: int | Sequence[Sequence[Number]], r: Number) -> tuple[tuple[float, ...], ...]:
    if isinstance(base, int) or isinstance(base, _numpy_type("integer")):
        if base < 3:
            raise InvalidArgument(f"a regular polygon needs at least 3 sides, got {base}")
        return tuple(map(tuple, circle_points(float(r), int(base))))
    import numpy as np

    pts = np.asarray(base, dtype=np.float64)
    if pts.ndim != 2 or pts.shape[1] != 2 or len(pts) < 3:
        raise InvalidArgument("a base polygon is a list of at least 3 [x, y] points")
    return tuple(map(tuple, pts))


def prism(base: int | Sequence[Sequence[Number]] = 6, h: Number = 1, *, r: Number = 1,
          center: bool = False) -> N.Node:
    """A right prism: a regular `base`-gon of circumradius `r`, or the given polygon, swept up by `h`."""
    return N.Prism(base=_base_polygon(base, r), h=float(h), center=bool(center))


def pyramid(base: int | Sequence[Sequence[Number]] = 4, h: Number = 1, *, r: Number = 1,
            center: bool = False) -> N.Node:
    """A pyramid over a regular `base`-gon of circumradius `r` (or a convex polygon), apex at height `h`."""
    return N.Pyramid(base=_base_polygon(base, r), h=float(h), center=bool(center))


def torus(R: Number = 2, r: Number = 1, *, fn: Number = 0, fa: Number = 12, fs: Number = 2) -> N.Node:
    """A ring torus about Z: a tube of radius `r` whose centre circle has radius `R`."""
    fn, fa, fs = _primitive_special(fn, fa, fs)
    if not 0 < r < R:
        raise InvalidArgument(f"torus needs 0 < r < R (got R={R}, r={r})")
    return N.Torus(R=float(R), r=float(r), fn=fn, fa=fa, fs=fs)


def wedge(size: Number | Sequence[Number] = 1, center: bool = False) -> N.Node:
    """A ramp: the right triangle (0,0)-(x,0)-(0,z) in XZ swept along Y by size[1]."""
    return N.Wedge(size=_vec(size, 3, "wedge size"), center=bool(center))


# -- 2D primitives ----------------------------------------------------------------------


def circle(r: Number | None = None, *, d: Number | None = None,
           fn: Number = 0, fa: Number = 12, fs: Number = 2) -> N.Node:
    fn, fa, fs = _primitive_special(fn, fa, fs)
    return N.Circle.frozen(r=_radius(r, d, 1.0), fn=fn, fa=fa, fs=fs)


def square(size: Number | Sequence[Number] = 1, center: bool = False) -> N.Node:
    return N.Square.frozen(size=_vec(size, 2, "square size"), center=bool(center))


def polygon(points: Sequence[Sequence[Number]], paths: Sequence[Sequence[int]] | None = None, *,
            convexity: int = 1) -> N.Node:
    """A region from points; with `paths`, later outlines inside earlier ones are holes."""
    pts = tuple(tuple(float(x) for x in p[:2]) for p in points)
    frozen_paths = None if paths is None else tuple(tuple(int(i) for i in p) for p in paths)
    return N.Polygon(points=pts, paths=frozen_paths, convexity=int(convexity))


def text(text: str, size: Number = 10, font: str | None = None, *, halign: str = "left",
         valign: str = "baseline", spacing: Number = 1, direction: str = "ltr", language: str = "en",
         script: str | None = None, fn: Number = 0, fa: Number = 12, fs: Number = 2) -> N.Node:
    """One line of text as a 2D region, laid out as OpenSCAD's text() (default font Liberation Sans).

    Raises:
        InvalidArgument: for a size that is not positive, or an unknown alignment or direction.
    """
    if not size > 0:
        raise InvalidArgument(f"text size must be positive, got {size}")
    if halign not in ("left", "center", "right") or valign not in ("top", "center", "baseline", "bottom"):
        raise InvalidArgument(f"text halign is left/center/right and valign top/center/baseline/bottom "
                              f"(got {halign!r}, {valign!r})")
    if direction not in ("ltr", "rtl", "ttb", "btt"):
        raise InvalidArgument(f"text direction is ltr, rtl, ttb or btt (got {direction!r})")
    fn, fa, fs = _primitive_special(fn, fa, fs)
    return N.Text(text=str(text), size=float(size), font=font, halign=halign, valign=valign,
                  spacing=float(spacing), direction=direction, language=language, script=script,
                  fn=fn, fa=fa, fs=fs)


# -- booleans -----------------------------------------------------------------------------


def union(*nodes: N.Node | Iterable[N.Node]) -> N.Node:
    return N.Union(children=_nodes(nodes))


def difference(*nodes: N.Node | Iterable[N.Node]) -> N.Node:
    """The first node minus all the others."""
    return N.Difference(children=_nodes(nodes))


def intersection(*nodes: N.Node | Iterable[N.Node]) -> N.Node:
    return N.Intersection(children=_nodes(nodes))


def group(*nodes: N.Node | Iterable[N.Node]) -> N.Node:
    return N.Group.frozen(_nodes(nodes))


def render(*nodes: N.Node | Iterable[N.Node], convexity: int = 1) -> N.Node:
    return N.Render(children=_nodes(nodes), convexity=int(convexity))


# -- transforms ---------------------------------------------------------------------------


def _matrix_node(m: np.ndarray, nodes: tuple) -> N.Node:
    return N.MultMatrix.frozen(_nodes(nodes), matrix=tuple(map(tuple, m.tolist())))


def translate(v: Sequence[Number], *nodes: N.Node | Iterable[N.Node]) -> N.Node:
    x, y, z = ([float(c) for c in v] + [0.0, 0.0, 0.0])[:3]
    return N.MultMatrix.frozen(_nodes(nodes), matrix=translation(x, y, z))


def translation(x: float, y: float, z: float) -> tuple[tuple[float, ...], ...]:
    """The 4x4 matrix (rows) of a move by floats x, y, z, written out, not through numpy:
    translations are the most common node of a .scad tree."""
    return (1.0, 0.0, 0.0, x), (0.0, 1.0, 0.0, y), (0.0, 0.0, 1.0, z), (0.0, 0.0, 0.0, 1.0)


def rotate(a: Number | Sequence[Number], *nodes: N.Node | Iterable[N.Node],
           v: Sequence[Number] | None = None) -> N.Node:
    """rotate([x, y, z]) turns about X, then Y, then Z; rotate(a, v=axis) about an axis (Z by default)."""
    if _is_number(a):
        m = T.rotation_axis(float(a), v if v is not None else (0, 0, 1))
    else:
        m = T.rotation_euler([float(x) for x in a])
    return _matrix_node(m, nodes)


def scale(v: Number | Sequence[Number], *nodes: N.Node | Iterable[N.Node]) -> N.Node:
    factors = _vec(v, 3, "scale") if _is_number(v) else [float(x) for x in v]
    x, y, z = (list(factors) + [1.0, 1.0, 1.0])[:3]
    return N.MultMatrix.frozen(_nodes(nodes), matrix=((x, 0.0, 0.0, 0.0), (0.0, y, 0.0, 0.0), (0.0, 0.0, z, 0.0),
                                                      (0.0, 0.0, 0.0, 1.0)))


def mirror(v: Sequence[Number], *nodes: N.Node | Iterable[N.Node]) -> N.Node:
    """Reflect through the plane through the origin whose normal is `v`."""
    return _matrix_node(T.mirroring([float(x) for x in v]), nodes)


def multmatrix(m: Sequence[Sequence[Number]], *nodes: N.Node | Iterable[N.Node]) -> N.Node:
    """Any affine 4x4 (or 3x4) matrix, shear included."""
    return _matrix_node(T.normalize_matrix(m), nodes)


def color(c: str | Sequence[Number], *nodes: N.Node | Iterable[N.Node], alpha: float | None = None) -> N.Node:
    """Colour the parts inside that have no colour of their own (name, "#rrggbb[aa]" or [r, g, b, a])."""
    return N.Color(rgba=parse_color(c, alpha), children=_nodes(nodes))


def resize(newsize: Number | Sequence[Number], *nodes: N.Node | Iterable[N.Node],
           auto: bool | Sequence[bool] = False) -> N.Node:
    """Scale to `newsize`; a 0 entry keeps that axis, or scales it in proportion where `auto`."""
    size = _vec(newsize, 3, "resize newsize") if isinstance(newsize, (int, float)) else (
        [float(x) for x in newsize] + [0.0] * 3)[:3]
    flags = (bool(auto),) * 3 if isinstance(auto, bool) else tuple((list(map(bool, auto)) + [False] * 3)[:3])
    return N.Resize(newsize=tuple(size), auto=flags, children=_nodes(nodes))


# -- operations ---------------------------------------------------------------------------


def hull(*nodes: N.Node | Iterable[N.Node]) -> N.Node:
    return N.Hull(children=_nodes(nodes))


def minkowski(*nodes: N.Node | Iterable[N.Node], convexity: int = 0) -> N.Node:
    return N.Minkowski(children=_nodes(nodes), convexity=int(convexity))


def linear_extrude(height: Number = 100, *nodes: N.Node | Iterable[N.Node], center: bool = False,
                   convexity: int = 1, twist: Number = 0, slices: int | None = None,
                   segments: int | None = None,
                   scale: Number | Sequence[Number] = 1.0,
                   fn: Number = 0, fa: Number = 12, fs: Number = 2) -> N.Node:
    """Extrude 2D children up +Z by `height`, turning clockwise by `twist` degrees and scaling the top."""
    fn, fa, fs = _check_special(fn, fa, fs)
    if slices is not None and int(slices) < 1:
        raise InvalidArgument(f"linear_extrude slices must be at least 1, got {slices}")
    if segments is not None and int(segments) < 0:
        raise InvalidArgument(f"linear_extrude segments must not be negative, got {segments}")
    return N.LinearExtrude(height=float(height), center=bool(center), convexity=int(convexity),
                           twist=float(twist), slices=None if slices is None else int(slices),
                           segments=None if segments is None else int(segments),
                           scale=_vec(scale, 2, "linear_extrude scale"), fn=fn, fa=fa, fs=fs,
                           children=_nodes(nodes))


def rotate_extrude(*nodes: N.Node | Iterable[N.Node], angle: Number = 360, convexity: int = 2,
                   fn: Number = 0, fa: Number = 12, fs: Number = 2) -> N.Node:
    """Revolve 2D children (in the X >= 0 half-plane) about Z by `angle` degrees."""
    fn, fa, fs = _check_special(fn, fa, fs)
    return N.RotateExtrude(angle=float(angle), convexity=int(convexity), fn=fn, fa=fa, fs=fs,
                           children=_nodes(nodes))


def offset(*nodes: N.Node | Iterable[N.Node], r: Number | None = None, delta: Number | None = None,
           chamfer: bool = False, fn: Number = 0, fa: Number = 12, fs: Number = 2) -> N.Node:
    """Grow 2D children by `r` (rounded) or `delta` (sharp, or chamfered); negative values shrink."""
    fn, fa, fs = _check_special(fn, fa, fs)
    if r is not None and delta is not None:
        raise InvalidArgument("offset takes r or delta, not both")
    if r is None and delta is None:
        r = 1.0  # OpenSCAD's bare offset() is offset(r = 1)
    return N.Offset(r=None if r is None else float(r), delta=None if delta is None else float(delta),
                    chamfer=bool(chamfer), fn=fn, fa=fa, fs=fs, children=_nodes(nodes))


def projection(*nodes: N.Node | Iterable[N.Node], cut: bool = False) -> N.Node:
    """The 2D shadow of 3D children on XY, or their slice at z = 0 when `cut`."""
    return N.Projection(cut=bool(cut), children=_nodes(nodes))


# -- finished geometry ----------------------------------------------------------------------


def geometry(value, *, source: str = "") -> N.Node:
    """Wrap a Solid, Shape or watertight Mesh as a node that composes with the rest."""
    from solidgen.geom.mesh import Mesh
    from solidgen.geom.shape import Shape

    if isinstance(value, Mesh):
        value = value.to_solid()
    dimension = 2 if isinstance(value, Shape) else 3
    return N.Geometry(value=value, source=source, dimension=dimension)


def load(file: str | Path, *, layer: str = "", origin: Sequence[Number] = (0, 0), scale: Number = 1,
         convexity: int = 1, fn: Number = 0, fa: Number = 12, fs: Number = 2, center: bool = False,
         dpi: Number = 72) -> N.Node:
    """OpenSCAD's import(): a mesh file (.stl .obj .off .ply .3mf .glb .amf), which must bound a
    solid, or a 2D drawing (.svg, .dxf; `layer`, `origin` and `scale` apply to DXF, `center` and
    `dpi` to SVG), read on evaluation."""
    path = str(Path(file).resolve())
    if not dpi > 0:
        raise InvalidArgument(f"import dpi must be a positive number, got {dpi!r}")
    return N.Import(file=path, layer=str(layer), origin=_vec(origin, 2, "import origin"), scale=float(scale),
                    center=bool(center), dpi=float(dpi),
                    convexity=int(convexity), fn=float(fn), fa=float(fa), fs=float(fs), timestamp=_timestamp(path))


def surface(file: str | Path, center: bool = False, invert: bool = False, *, convexity: int = 1) -> N.Node:
    """OpenSCAD's surface(): the solid under a height map (.dat numbers or a PNG's brightness)."""
    path = str(Path(file).resolve())
    return N.Surface(file=path, center=bool(center), invert=bool(invert), convexity=int(convexity),
                     timestamp=_timestamp(path))


# -- .py model files ------------------------------------------------------------------------

_shown: list[N.Node] = []
_params: dict[str, object] = {}


def show(*nodes: N.Node | Iterable[N.Node]) -> N.Node:
    """Mark nodes as the model of the .py file being run (`solidgen render model.py`)."""
    found = _nodes(nodes)
    _shown.extend(found)
    return found[0] if len(found) == 1 else group(*found)


def param(name: str, default: object) -> object:
    """A model parameter: the value given with `-D name=value`, else `default` (converted to its type)."""
    if name not in _params:
        return default
    value = _params[name]
    if isinstance(default, bool) and isinstance(value, str):
        return value.lower() in ("1", "true", "yes", "on")
    if isinstance(default, (int, float)) and not isinstance(default, bool) and isinstance(value, str):
        try:
            return type(default)(value)
        except ValueError:
            return float(value)
    return value


def highlight(*nodes: N.Node | Iterable[N.Node]) -> N.Node:
    """OpenSCAD's `#`: part of the model, and shown translucent red in a preview."""
    found = _nodes(nodes)
    return N.Modifier(kind="#", children=(found[0] if len(found) == 1 else group(*found),))


def background(*nodes: N.Node | Iterable[N.Node]) -> N.Node:
    """OpenSCAD's `%`: shown transparent grey in a preview, and no part of the model."""
    found = _nodes(nodes)
    return N.Modifier(kind="%", children=(found[0] if len(found) == 1 else group(*found),))


def preview(obj: N.Node, *, width: int = 1024, height: int = 768, camera: Camera | None = None,
            background: ColorLike | None = None, antialias: int = 1) -> np.ndarray:
    """A (height, width, 3) uint8 picture ray cast from the CSG tree, without evaluating booleans.

    See solidgen.csg.raycast.preview (OpenSCAD's F5 preview: `#` red, `%` grey).
    """
    from solidgen.csg.raycast.preview import preview as ray_cast

    return ray_cast(obj, width=width, height=height, camera=camera, background=background,
                    antialias=antialias)


def _timestamp(path: str | Path) -> int:
    from solidgen.io.source import file_timestamp  # imported here: solidgen.io loads the mesh types

    return file_timestamp(path)
