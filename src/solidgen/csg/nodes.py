"""The CSG node types: immutable, hashable by structure, one class per OpenSCAD node.

A node only records what was asked for (OpenSCAD's arguments, resolved to
numbers); `solidgen.csg.evaluate` turns nodes into geometry and
`solidgen.csg.dump` into OpenSCAD's .csg text. Equal subtrees have equal
`key`s, so the evaluator computes a shared subtree once.
"""

from __future__ import annotations

import sys
from dataclasses import FrozenInstanceError
from itertools import chain
from typing import TYPE_CHECKING, Any, ClassVar

from solidgen._digest import blake2b
from solidgen._fields import dataclass_field
from solidgen.csg.api_mixin import NodeAPI

if TYPE_CHECKING:
    from collections.abc import Callable

    from solidgen.geom.mesh import Mesh
    from solidgen.geom.shape import Shape
    from solidgen.geom.solid import Solid

Vec = tuple[float, ...]


_SCALARS = frozenset((float, int, bool, str, type(None)))
_TUPLES = frozenset((tuple,))


def _freeze(value: Any) -> Any:
    """A hashable, repr-stable form of a parameter (arrays become tuples)."""
    kind = type(value)
    if kind in _SCALARS:
        return value
    if kind is tuple and _SCALARS.issuperset(map(type, value)):
        return value
    if kind is tuple and _TUPLES.issuperset(map(type, value)) and _SCALARS.issuperset(
            map(type, chain.from_iterable(value))):
        return value  # a matrix, or points, already frozen (each test a loop in C)
    if isinstance(value, (list, tuple)):
        return tuple(map(_freeze, value))
    np = sys.modules.get("numpy")  # without numpy loaded, no value is a numpy one: a .scad run may not load it
    if np is not None:
        if isinstance(value, np.ndarray):
            return _freeze(value.tolist())
        if isinstance(value, np.generic):
            return value.item()
    return value


class _ConstructorSignature:
    """`inspect.signature` of a node class: its keyword-only arguments with their defaults (made when asked)."""

    def __get__(self, instance: Node | None, owner: type[Node]) -> Any:
        if instance is not None:
            raise AttributeError("__signature__")
        import inspect

        fields = owner.__dataclass_fields__
        return inspect.Signature([inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=default,
                                                    annotation=fields[name].type)
                                  for name, default in owner._defaults.items()], return_annotation=None)


NODE_TYPES: set[type] = set()  # Node and every subclass: `NODE_TYPES.issuperset(map(type, xs))` tests nodes in C


class Node(NodeAPI):
    """Base of every CSG node. `children` are the operands of an operation.

    A subclass declares its arguments as annotated class attributes with
    defaults, as a dataclass does; they behave as the fields of
    `@dataclass(frozen=True, eq=False, kw_only=True)`: the same keyword-only
    constructor, `__post_init__`, immutability, repr and `dataclasses.fields()`
    / `replace()`.  `__init_subclass__` records them instead of `dataclass()`,
    which compiled four generated functions per class at import.
    """

    name: ClassVar[str] = "node"
    fixed_dim: ClassVar[int | None] = None
    __match_args__: ClassVar[tuple[str, ...]] = ()
    children: tuple[Node, ...] = ()
    key: bytes = b""  # computed when first read (Node._node_key), not an argument
    dim: int = 0      # computed
    _defaults: ClassVar[dict[str, Any]]  # the constructor's arguments and their defaults, children first
    _names: ClassVar[tuple[str, ...]]    # the node's own arguments, in declaration order
    __signature__ = _ConstructorSignature()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        _record_fields(cls)
        NODE_TYPES.add(cls)

    def __init__(self, **arguments: Any) -> None:
        defaults = self._defaults
        if not arguments.keys() <= defaults.keys():
            unknown = next(name for name in arguments if name not in defaults)
            raise TypeError(f"{type(self).__name__}.__init__() got an unexpected keyword argument {unknown!r}")
        fields = self.__dict__  # written directly: the node is frozen to everyone else
        fields.update(defaults)
        fields.update(arguments)
        self.__post_init__()

    def __post_init__(self) -> None:
        fields = self.__dict__
        for name in self._names:
            value = fields[name]
            if type(value) not in _SCALARS:
                fields[name] = _freeze(value)
        if type(self.children) is not tuple:
            fields["children"] = tuple(self.children)
        fields["dim"] = self.fixed_dim if self.fixed_dim is not None else self._children_dim()

    @classmethod
    def frozen(cls, children: tuple[Node, ...] = (), **arguments: Any) -> Node:
        """The node of `arguments` already in their frozen form (floats, bools, tuples of floats, a
        tuple of nodes), as the api's constructors of the commonest nodes build them: the same node
        as `cls(children=children, **arguments)`, without its checks and conversions (a third of
        the time of a `.scad` translate()). A class with a `__post_init__` of its own gets that."""
        if cls.__post_init__ is not Node.__post_init__:
            return cls(children=children, **arguments)
        node = object.__new__(cls)
        fields = node.__dict__
        fields.update(cls._defaults)
        fields.update(arguments)
        fields["children"] = children
        fields["dim"] = cls.fixed_dim if cls.fixed_dim is not None else node._children_dim()
        return node

    def __repr__(self) -> str:
        shown = ", ".join(f"{name}={getattr(self, name)!r}" for name in self._defaults)
        return f"{type(self).__qualname__}({shown})"

    def __setattr__(self, name: str, value: object) -> None:
        raise FrozenInstanceError(f"cannot assign to field {name!r}")

    def __delattr__(self, name: str) -> None:
        raise FrozenInstanceError(f"cannot delete field {name!r}")

    def params(self) -> dict[str, Any]:
        """The node's own arguments, in declaration order (children excluded)."""
        return {name: getattr(self, name) for name in self._names}

    def _key_material(self) -> bytes:
        return repr(self.params()).encode()

    def _node_key(self) -> bytes:
        """The content digest: made when first asked for (a tree only dumped as .csg never needs one),
        children first, without recursion (trees may be deeper than Python's stack)."""
        known = self.__dict__.get("_key")
        if known is not None:
            return known
        stack = [self]
        while stack:
            node = stack[-1]
            missing = [child for child in node.children if "_key" not in child.__dict__]
            if missing:
                stack.extend(missing)
                continue
            stack.pop()
            if "_key" not in node.__dict__:
                h = blake2b(digest_size=20)
                h.update(node.name.encode())
                h.update(node._key_material())
                for child in node.children:
                    h.update(child.__dict__["_key"])
                node.__dict__["_key"] = h.digest()
        return self.__dict__["_key"]

    def made_at(self) -> str:
        """Where the .scad source made this node, as messages name it (" in file f.scad, line 3"), or
        "". Not part of the node's value: equal nodes made at two places are equal."""
        place = self.__dict__.get("_made_at")
        return "" if place is None else place()

    def __hash__(self) -> int:
        return hash(self.key)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Node) and self.key == other.key

    def _children_dim(self) -> int:
        """2 or 3 from the first child that has a dimension; 0 for an empty group."""
        for child in self.children:
            if child.dim:
                return child.dim
        return 0


NODE_TYPES.add(Node)

_COMPUTED = ("key", "dim")


def is_background(node: Node) -> bool:
    """Whether the node is marked `%` (directly or under `#`): shown in a preview, no part of the model."""
    while isinstance(node, Modifier):
        if node.kind == "%":
            return True
        node = node.children[0]
    return False


def made_at(node: Node, place: Callable[[], str]) -> Node:
    """`node`, told where the source made it (`place()` gives the text, made only when a message
    needs it), unless it was told before."""
    node.__dict__.setdefault("_made_at", place)
    return node


def _record_fields(cls: type[Node]) -> None:
    """Record a node class's fields, its bases' first, as `dataclass(kw_only=True)` would."""
    fields = {}
    for base in reversed(cls.__mro__[1:]):
        fields.update(base.__dict__.get("__dataclass_fields__", {}))
    for name, annotation in cls.__dict__.get("__annotations__", {}).items():
        if annotation.startswith("ClassVar"):
            continue
        if name not in cls.__dict__:
            raise TypeError(f"{cls.__name__}.{name}: a node's argument needs a default")
        computed = name in _COMPUTED
        fields[name] = dataclass_field(name, annotation, default=cls.__dict__[name], kw_only=True,
                                       init=not computed, repr=not computed, compare=not computed)
    cls.__dataclass_fields__ = fields
    cls._defaults = {name: f.default for name, f in fields.items() if f.init}
    cls._names = tuple(name for name in cls._defaults if name != "children")


_record_fields(Node)
# `key` stays a computed field for dataclasses.fields(); reading it makes it (see Node._node_key)
Node.key = property(Node._node_key, doc="The node's content digest: equal digests, equal subtrees.")


# -- 3D primitives ----------------------------------------------------------------------


class Cube(Node):
    name: ClassVar[str] = "cube"
    size: Vec = (1.0, 1.0, 1.0)
    center: bool = False
    fixed_dim = 3


class Sphere(Node):
    name: ClassVar[str] = "sphere"
    r: float = 1.0
    fn: float = 0.0
    fa: float = 12.0
    fs: float = 2.0
    fixed_dim = 3


class Cylinder(Node):
    name: ClassVar[str] = "cylinder"
    h: float = 1.0
    r1: float = 1.0
    r2: float = 1.0
    center: bool = False
    fn: float = 0.0
    fa: float = 12.0
    fs: float = 2.0
    fixed_dim = 3


class Polyhedron(Node):
    name: ClassVar[str] = "polyhedron"
    points: tuple[Vec, ...] = ()
    faces: tuple[tuple[int, ...], ...] = ()
    convexity: int = 1
    repair: bool = False
    fixed_dim = 3


class Prism(Node):
    """A right prism over a polygon (a regular n-gon when built from `n`)."""

    name: ClassVar[str] = "prism"
    base: tuple[Vec, ...] = ()
    h: float = 1.0
    center: bool = False
    fixed_dim = 3


class Pyramid(Node):
    name: ClassVar[str] = "pyramid"
    base: tuple[Vec, ...] = ()
    h: float = 1.0
    center: bool = False
    fixed_dim = 3


class Torus(Node):
    name: ClassVar[str] = "torus"
    R: float = 2.0
    r: float = 1.0
    fn: float = 0.0
    fa: float = 12.0
    fs: float = 2.0
    fixed_dim = 3


class Wedge(Node):
    name: ClassVar[str] = "wedge"
    size: Vec = (1.0, 1.0, 1.0)
    center: bool = False
    fixed_dim = 3


class Geometry(Node):
    """A leaf holding finished geometry (an imported file, a generator's output).

    `source` names it in the .csg dump (a file name, or a description).
    """

    name: ClassVar[str] = "import"
    value: Any = None
    source: str = ""
    dimension: int = 3

    def __post_init__(self) -> None:
        object.__setattr__(self, "children", ())
        object.__setattr__(self, "dim", self.dimension)

    def _key_material(self) -> bytes:
        return _geometry_digest(self.value) + self.source.encode()

    def params(self) -> dict[str, Any]:
        return {"file": self.source}



def _geometry_digest(value: Solid | Shape | Mesh) -> bytes:
    """Content digest of finished geometry, so equal imports share a cache entry."""
    import numpy as np  # loaded already: finished geometry is made of numpy arrays

    h = blake2b(digest_size=20)
    if hasattr(value, "manifold"):
        mesh = value.manifold.to_mesh64()
        h.update(np.asarray(mesh.vert_properties).tobytes())
        h.update(np.asarray(mesh.tri_verts).tobytes())
        h.update(repr(sorted(value.colors.items())).encode())
    elif hasattr(value, "section"):
        for p in value.polygons():
            h.update(p.tobytes())
    else:
        h.update(value.vertices.tobytes())
        h.update(value.faces.tobytes())
    return h.digest()


_SHAPE_FILES = (".svg", ".dxf")


class Import(Node):
    """OpenSCAD's import(): a mesh (3D) or a drawing (.svg, .dxf: 2D) read from `file` when evaluated.

    `timestamp` (the file's modification time, as OpenSCAD records it) is part of
    the key, so a changed file is read again.
    """

    name: ClassVar[str] = "import"
    file: str = ""
    layer: str = ""
    origin: Vec = (0.0, 0.0)
    center: bool = False  # .svg: centre the drawing on the origin
    dpi: float = 72.0     # .svg: pixels per inch for unitless lengths
    scale: float = 1.0
    convexity: int = 1
    fn: float = 0.0
    fa: float = 12.0
    fs: float = 2.0
    timestamp: int = 0
    line: int = 0  # the line of the .scad import() call, named by OpenSCAD's warning of a missing file
    # the deprecated file= of linear_extrude()/rotate_extrude(): the .csg dump writes the file into
    # the extrusion's own line, as OpenSCAD does, instead of as a child import()
    in_extrusion: bool = False

    def _children_dim(self) -> int:
        return 2 if self.file.lower().endswith(_SHAPE_FILES) else 3


class Surface(Node):
    """OpenSCAD's surface(): the solid under a height map read from a .dat matrix or a PNG."""

    name: ClassVar[str] = "surface"
    file: str = ""
    center: bool = False
    invert: bool = False
    convexity: int = 1
    timestamp: int = 0
    fixed_dim = 3


# -- 2D primitives ----------------------------------------------------------------------


class Circle(Node):
    name: ClassVar[str] = "circle"
    r: float = 1.0
    fn: float = 0.0
    fa: float = 12.0
    fs: float = 2.0
    fixed_dim = 2


class Square(Node):
    name: ClassVar[str] = "square"
    size: Vec = (1.0, 1.0)
    center: bool = False
    fixed_dim = 2


class Unreadable(Node):
    """A polygon() or polyhedron() whose arguments make no shape (points = undef, ...).

    OpenSCAD keeps such a call in its tree, so the .csg dump shows it with its
    arguments as written; it evaluates to nothing.
    """

    name: ClassVar[str] = "unreadable"
    primitive: str = "polygon"
    arguments: str = ""
    dimension: int = 2
    problem: str = ""  # OpenSCAD's ERROR on rendering it ("" for none; its place added: made_at)

    def _children_dim(self) -> int:
        return self.dimension


class Polygon(Node):
    name: ClassVar[str] = "polygon"
    points: tuple[Vec, ...] = ()
    paths: tuple[tuple[int, ...], ...] | None = None
    convexity: int = 1
    written: str = ""  # paths as the .scad call gave them, for the dump ("": the paths above)
    problems: tuple[str, ...] = ()  # OpenSCAD's WARNINGs on rendering it (its place added: made_at)
    fixed_dim = 2


class Text(Node):
    """One line of text as a 2D region (OpenSCAD's text(), shaped with HarfBuzz, drawn with FreeType)."""

    name: ClassVar[str] = "text"
    text: str = ""
    size: float = 10.0
    font: str | None = None
    halign: str = "left"
    valign: str = "baseline"
    spacing: float = 1.0
    direction: str = "ltr"
    language: str = "en"
    script: str | None = None
    fn: float = 0.0
    fa: float = 12.0
    fs: float = 2.0
    fixed_dim = 2


# -- booleans and groups ----------------------------------------------------------------


class Group(Node):
    """OpenSCAD's group(): its children unioned; what a module call or a file makes."""

    name: ClassVar[str] = "group"


class Union(Node):
    name: ClassVar[str] = "union"


class Difference(Node):
    name: ClassVar[str] = "difference"

    def _children_dim(self) -> int:
        first = next((child for child in self.children if not is_background(child)), None)
        return 0 if first is None else first.dim


class Intersection(Node):
    name: ClassVar[str] = "intersection"


class Render(Node):
    """OpenSCAD's render(): evaluate the children to geometry (here always so)."""

    name: ClassVar[str] = "render"
    convexity: int = 1


class Modifier(Node):
    """OpenSCAD's `#` (highlight) or `%` (background) mark on one subtree.

    `#` takes part in the model and is also shown translucent red in a
    preview; `%` is shown transparent grey in a preview and is no part of the
    model (a full render drops it, so its dimension counts as none).
    """

    name: ClassVar[str] = "modifier"
    kind: str = "#"

    def __post_init__(self) -> None:
        from solidgen.errors import InvalidArgument

        if self.kind not in ("#", "%"):
            raise InvalidArgument(f"modifier kind must be '#' or '%', got {self.kind!r}")
        if len(self.children) != 1:
            raise InvalidArgument(f"a modifier marks exactly one subtree, got {len(self.children)}")
        super().__post_init__()

    def _children_dim(self) -> int:
        return 0 if self.kind == "%" else self.children[0].dim


# -- transforms and attributes ------------------------------------------------------------


class MultMatrix(Node):
    """Every transform: translate, rotate, scale, mirror and multmatrix become one 4x4."""

    name: ClassVar[str] = "multmatrix"
    matrix: tuple[Vec, ...] = ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0),
                               (0.0, 0.0, 1.0, 0.0), (0.0, 0.0, 0.0, 1.0))


class Color(Node):
    name: ClassVar[str] = "color"
    rgba: Vec = (1.0, 1.0, 1.0, 1.0)


class Resize(Node):
    name: ClassVar[str] = "resize"
    newsize: Vec = (0.0, 0.0, 0.0)
    auto: tuple[bool, ...] = (False, False, False)
    convexity: int = 0


# -- operations ---------------------------------------------------------------------------


class Hull(Node):
    name: ClassVar[str] = "hull"


class Minkowski(Node):
    name: ClassVar[str] = "minkowski"
    convexity: int = 0


class LinearExtrude(Node):
    name: ClassVar[str] = "linear_extrude"
    height: float = 100.0
    center: bool = False
    convexity: int = 1
    twist: float = 0.0
    slices: int | None = None
    scale: Vec = (1.0, 1.0)
    segments: int | None = None
    fn: float = 0.0
    fa: float = 12.0
    fs: float = 2.0
    fixed_dim = 3


class RotateExtrude(Node):
    name: ClassVar[str] = "rotate_extrude"
    angle: float = 360.0
    convexity: int = 2
    fn: float = 0.0
    fa: float = 12.0
    fs: float = 2.0
    # made by a .scad file: a profile across the Y axis is OpenSCAD's ERROR and nothing (not InvalidArgument)
    scad: bool = False
    fixed_dim = 3


class Offset(Node):
    """offset(r=) rounds corners; offset(delta=) keeps them sharp, or chamfers them."""

    name: ClassVar[str] = "offset"
    r: float | None = None
    delta: float | None = None
    chamfer: bool = False
    fn: float = 0.0
    fa: float = 12.0
    fs: float = 2.0
    fixed_dim = 2


class Projection(Node):
    name: ClassVar[str] = "projection"
    cut: bool = False
    convexity: int = 0
    fixed_dim = 2


PRIMITIVES_3D = (Cube, Sphere, Cylinder, Polyhedron, Prism, Pyramid, Torus, Wedge, Surface)
PRIMITIVES_2D = (Circle, Square, Polygon, Text)
