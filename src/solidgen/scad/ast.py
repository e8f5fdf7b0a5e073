"""Immutable AST of an OpenSCAD file, one class per syntactic form.

Every node carries ``pos = (file, line, column)`` of its first token; ``pos``
is keyword-only and left out of equality, so trees compare by shape alone.

The classes behave as ``@dataclass(frozen=True, slots=True)`` classes with
``pos = field(default=NOPOS, compare=False, kw_only=True)`` last: the same
constructors, slots, equality, hash, repr, ``__match_args__``, pickling and
``dataclasses.fields()`` / ``replace()``.  They are written out because
``dataclass()`` compiles six generated functions per class when the module is
imported, some 100 million instructions for these 34 classes, in every process
that reads a .scad file: `_Node` holds the methods that need no per-class code,
each class its ``__slots__`` and ``__init__`` (slots in field order, ``pos`` last).

``FunctionDef`` and ``ModuleDef`` may come from the disk parse cache with their
parameters and body still to be read (`_Deferred`): they are read on first use,
unseen by the code that uses them.
"""

from __future__ import annotations

import dataclasses
import threading
from collections.abc import Callable
from operator import attrgetter
from typing import Any

from solidgen._fields import dataclass_field

Pos = tuple[str, int, int]
NOPOS: Pos = ("<none>", 0, 0)

_set = object.__setattr__


class _Node:
    """Frozen, compared and hashed by the values of the fields before `pos`, as a frozen dataclass."""

    __slots__ = ()
    __match_args__: tuple[str, ...] = ()
    _values: Callable[[Any], tuple[Any, ...]]  # the compared fields' values, one getter per class

    def __init_subclass__(cls) -> None:
        super().__init_subclass__()
        slots = cls.__slots__
        if slots[-1:] != ("pos",):
            raise TypeError(f"{cls.__name__}: an AST node's last slot must be pos, got {slots}")
        compared = slots[:-1]
        cls.__match_args__ = compared
        cls._values = staticmethod(_getter(compared))
        hints = cls.__init__.__annotations__
        cls.__dataclass_fields__ = {
            **{name: dataclass_field(name, hints[name], kw_only=False) for name in compared},
            "pos": dataclass_field("pos", hints["pos"], default=NOPOS, compare=False, kw_only=True)}

    def __eq__(self, other: object) -> bool:
        if other.__class__ is self.__class__:
            return self._values(self) == other._values(other)  # type: ignore[attr-defined]
        return NotImplemented

    def __hash__(self) -> int:
        return hash(self._values(self))

    def __repr__(self) -> str:
        fields = ", ".join(f"{name}={getattr(self, name)!r}" for name in self.__slots__)
        return f"{self.__class__.__qualname__}({fields})"

    def __setattr__(self, name: str, value: object) -> None:
        raise dataclasses.FrozenInstanceError(f"cannot assign to field {name!r}")

    def __delattr__(self, name: str) -> None:
        raise dataclasses.FrozenInstanceError(f"cannot delete field {name!r}")

    def __getstate__(self) -> list[Any]:
        return [getattr(self, name) for name in self.__slots__]

    def __setstate__(self, state: list[Any]) -> None:
        for name, value in zip(self.__slots__, state, strict=True):
            _set(self, name, value)


def _getter(names: tuple[str, ...]) -> Callable[[Any], tuple[Any, ...]]:
    """A function giving the tuple of a node's `names` (the tuple a dataclass compares and hashes)."""
    if len(names) > 1:
        return attrgetter(*names)
    if names:
        one = attrgetter(names[0])
        return lambda node: (one(node),)
    return lambda node: ()


# ------------------------------------------------------------------ expressions

class Number(_Node):
    __slots__ = ("value", "pos")

    def __init__(self, value: float, *, pos: Pos = NOPOS) -> None:
        _set(self, "value", value)
        _set(self, "pos", pos)


class String(_Node):
    __slots__ = ("value", "pos")

    def __init__(self, value: str, *, pos: Pos = NOPOS) -> None:
        _set(self, "value", value)
        _set(self, "pos", pos)


class Bool(_Node):
    __slots__ = ("value", "pos")

    def __init__(self, value: bool, *, pos: Pos = NOPOS) -> None:
        _set(self, "value", value)
        _set(self, "pos", pos)


class Undef(_Node):
    __slots__ = ("pos",)

    def __init__(self, *, pos: Pos = NOPOS) -> None:
        _set(self, "pos", pos)


class Var(_Node):
    """A variable lookup, `$special` names included."""

    __slots__ = ("name", "pos")

    def __init__(self, name: str, *, pos: Pos = NOPOS) -> None:
        _set(self, "name", name)
        _set(self, "pos", pos)


class Range(_Node):
    """`[start:end]` (step None) or `[start:step:end]`."""

    __slots__ = ("start", "step", "end", "pos")

    def __init__(self, start: Expr, step: Expr | None, end: Expr, *, pos: Pos = NOPOS) -> None:
        _set(self, "start", start)
        _set(self, "step", step)
        _set(self, "end", end)
        _set(self, "pos", pos)


class Vector(_Node):
    """`[a, b, ...]`; items may be comprehension elements (LcFor, LcIf, ...)."""

    __slots__ = ("items", "pos")

    def __init__(self, items: tuple[Element, ...], *, pos: Pos = NOPOS) -> None:
        _set(self, "items", items)
        _set(self, "pos", pos)


class BinaryOp(_Node):
    """`op` is one of || && == != < <= > >= + - * / % ^."""

    __slots__ = ("op", "left", "right", "pos")

    def __init__(self, op: str, left: Expr, right: Expr, *, pos: Pos = NOPOS) -> None:
        _set(self, "op", op)
        _set(self, "left", left)
        _set(self, "right", right)
        _set(self, "pos", pos)


class UnaryOp(_Node):
    """`op` is "!" or "-" (unary plus is dropped, as OpenSCAD does)."""

    __slots__ = ("op", "operand", "pos")

    def __init__(self, op: str, operand: Expr, *, pos: Pos = NOPOS) -> None:
        _set(self, "op", op)
        _set(self, "operand", operand)
        _set(self, "pos", pos)


class Ternary(_Node):
    __slots__ = ("cond", "then", "otherwise", "pos")

    def __init__(self, cond: Expr, then: Expr, otherwise: Expr, *, pos: Pos = NOPOS) -> None:
        _set(self, "cond", cond)
        _set(self, "then", then)
        _set(self, "otherwise", otherwise)
        _set(self, "pos", pos)


class Call(_Node):
    """`callee(args)`; the callee is any expression (`f(x)(y)`)."""

    __slots__ = ("callee", "args", "pos")

    def __init__(self, callee: Expr, args: tuple[Argument, ...], *, pos: Pos = NOPOS) -> None:
        _set(self, "callee", callee)
        _set(self, "args", args)
        _set(self, "pos", pos)


class Index(_Node):
    __slots__ = ("value", "index", "pos")

    def __init__(self, value: Expr, index: Expr, *, pos: Pos = NOPOS) -> None:
        _set(self, "value", value)
        _set(self, "index", index)
        _set(self, "pos", pos)


class Member(_Node):
    """`value.name` (`.x`, `.y`, `.z` and any other identifier)."""

    __slots__ = ("value", "name", "pos")

    def __init__(self, value: Expr, name: str, *, pos: Pos = NOPOS) -> None:
        _set(self, "value", value)
        _set(self, "name", name)
        _set(self, "pos", pos)


class FunctionLiteral(_Node):
    __slots__ = ("params", "body", "pos")

    def __init__(self, params: tuple[Parameter, ...], body: Expr, *, pos: Pos = NOPOS) -> None:
        _set(self, "params", params)
        _set(self, "body", body)
        _set(self, "pos", pos)


class Let(_Node):
    __slots__ = ("args", "body", "pos")

    def __init__(self, args: tuple[Argument, ...], body: Expr, *, pos: Pos = NOPOS) -> None:
        _set(self, "args", args)
        _set(self, "body", body)
        _set(self, "pos", pos)


class Assert(_Node):
    """`assert(args) body`; body is None when nothing follows."""

    __slots__ = ("args", "body", "pos")

    def __init__(self, args: tuple[Argument, ...], body: Expr | None, *, pos: Pos = NOPOS) -> None:
        _set(self, "args", args)
        _set(self, "body", body)
        _set(self, "pos", pos)


class Echo(_Node):
    """`echo(args) body`; body is None when nothing follows."""

    __slots__ = ("args", "body", "pos")

    def __init__(self, args: tuple[Argument, ...], body: Expr | None, *, pos: Pos = NOPOS) -> None:
        _set(self, "args", args)
        _set(self, "body", body)
        _set(self, "pos", pos)


# ------------------------------------------------- list comprehension elements

class LcFor(_Node):
    """`for (i = a, j = b) body`: several variables nest, first outermost."""

    __slots__ = ("args", "body", "pos")

    def __init__(self, args: tuple[Argument, ...], body: Element, *, pos: Pos = NOPOS) -> None:
        _set(self, "args", args)
        _set(self, "body", body)
        _set(self, "pos", pos)


class LcForC(_Node):
    """C-style `for (init; cond; update) body`."""

    __slots__ = ("init", "cond", "update", "body", "pos")

    def __init__(self, init: tuple[Argument, ...], cond: Expr, update: tuple[Argument, ...], body: Element,
                 *, pos: Pos = NOPOS) -> None:
        _set(self, "init", init)
        _set(self, "cond", cond)
        _set(self, "update", update)
        _set(self, "body", body)
        _set(self, "pos", pos)


class LcIf(_Node):
    __slots__ = ("cond", "then", "otherwise", "pos")

    def __init__(self, cond: Expr, then: Element, otherwise: Element | None, *, pos: Pos = NOPOS) -> None:
        _set(self, "cond", cond)
        _set(self, "then", then)
        _set(self, "otherwise", otherwise)
        _set(self, "pos", pos)


class LcLet(_Node):
    __slots__ = ("args", "body", "pos")

    def __init__(self, args: tuple[Argument, ...], body: Element, *, pos: Pos = NOPOS) -> None:
        _set(self, "args", args)
        _set(self, "body", body)
        _set(self, "pos", pos)


class LcEach(_Node):
    __slots__ = ("body", "pos")

    def __init__(self, body: Element, *, pos: Pos = NOPOS) -> None:
        _set(self, "body", body)
        _set(self, "pos", pos)


# ------------------------------------------------ parameters and arguments

class Parameter(_Node):
    """A formal parameter; `default` is None when none is given."""

    __slots__ = ("name", "default", "pos")

    def __init__(self, name: str, default: Expr | None, *, pos: Pos = NOPOS) -> None:
        _set(self, "name", name)
        _set(self, "default", default)
        _set(self, "pos", pos)


class Argument(_Node):
    """An actual argument; `name` is None for a positional one."""

    __slots__ = ("name", "value", "pos")

    def __init__(self, name: str | None, value: Expr, *, pos: Pos = NOPOS) -> None:
        _set(self, "name", name)
        _set(self, "value", value)
        _set(self, "pos", pos)


# ------------------------------------------------------------------ statements

class Assignment(_Node):
    __slots__ = ("name", "value", "pos")

    def __init__(self, name: str, value: Expr, *, pos: Pos = NOPOS) -> None:
        _set(self, "name", name)
        _set(self, "value", value)
        _set(self, "pos", pos)


class ModuleCall(_Node):
    """`name(args) children`; `for`, `let`, `echo`, `intersection_for` ... are calls too.

    `children` holds the child statement (`;` gives none, `{...}` its contents).
    """

    __slots__ = ("name", "args", "children", "pos")

    def __init__(self, name: str, args: tuple[Argument, ...], children: tuple[Statement, ...],
                 *, pos: Pos = NOPOS) -> None:
        _set(self, "name", name)
        _set(self, "args", args)
        _set(self, "children", children)
        _set(self, "pos", pos)


class IfElse(_Node):
    """`if (cond) then else otherwise`; `otherwise` is None without `else`."""

    __slots__ = ("cond", "then", "otherwise", "pos")

    def __init__(self, cond: Expr, then: tuple[Statement, ...], otherwise: tuple[Statement, ...] | None,
                 *, pos: Pos = NOPOS) -> None:
        _set(self, "cond", cond)
        _set(self, "then", then)
        _set(self, "otherwise", otherwise)
        _set(self, "pos", pos)


class Modifier(_Node):
    """A modifier prefix: "!" root, "#" highlight, "%" background, "*" disable."""

    __slots__ = ("op", "statement", "pos")

    def __init__(self, op: str, statement: Statement, *, pos: Pos = NOPOS) -> None:
        _set(self, "op", op)
        _set(self, "statement", statement)
        _set(self, "pos", pos)


class Block(_Node):
    """`{ ... }`: groups statements; OpenSCAD gives it no scope of its own."""

    __slots__ = ("body", "pos")

    def __init__(self, body: tuple[Statement, ...], *, pos: Pos = NOPOS) -> None:
        _set(self, "body", body)
        _set(self, "pos", pos)


class _Deferred:
    """A definition whose `params` and `body` may be read on first use: the disk cache leaves those
    slots empty and `_pending` holding a function that gives them (see scad.loader).

    An empty slot makes reading it fall through to `__getattr__`, which fills both once and for
    good; filled slots cost nothing, so the class, equality, hash, repr, pickling and `match`
    of the node are those of an eager one.  One lock: two threads never build two bodies.
    """

    __slots__ = ("_pending",)
    _reading = threading.RLock()

    def __getattr__(self, name: str) -> Any:
        if name != "body" and name != "params":
            raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")
        with self._reading:
            if body_pending(self):  # else filled meanwhile by another thread
                params, body = self._pending()
                _set(self, "params", params)
                _set(self, "body", body)
                object.__delattr__(self, "_pending")
        return object.__getattribute__(self, name)


def body_pending(node: ModuleDef | FunctionDef) -> bool:
    """Whether a definition's parameters and body are still to be read (reading either reads both)."""
    try:
        _PENDING(node)
    except AttributeError:
        return False
    return True


_PENDING = _Deferred.__dict__["_pending"].__get__


class ModuleDef(_Node, _Deferred):
    __slots__ = ("name", "params", "body", "pos")

    def __init__(self, name: str, params: tuple[Parameter, ...], body: tuple[Statement, ...],
                 *, pos: Pos = NOPOS) -> None:
        _set(self, "name", name)
        _set(self, "params", params)
        _set(self, "body", body)
        _set(self, "pos", pos)


class FunctionDef(_Node, _Deferred):
    __slots__ = ("name", "params", "body", "pos")

    def __init__(self, name: str, params: tuple[Parameter, ...], body: Expr, *, pos: Pos = NOPOS) -> None:
        _set(self, "name", name)
        _set(self, "params", params)
        _set(self, "body", body)
        _set(self, "pos", pos)


class Include(_Node):
    """`include <path>`: path as written between the angle brackets."""

    __slots__ = ("path", "pos")

    def __init__(self, path: str, *, pos: Pos = NOPOS) -> None:
        _set(self, "path", path)
        _set(self, "pos", pos)


class Use(_Node):
    """`use <path>`: path as written between the angle brackets."""

    __slots__ = ("path", "pos")

    def __init__(self, path: str, *, pos: Pos = NOPOS) -> None:
        _set(self, "path", path)
        _set(self, "pos", pos)


class File(_Node):
    """A parsed source file: its top-level statements in order."""

    __slots__ = ("filename", "body", "pos")

    def __init__(self, filename: str, body: tuple[Statement, ...], *, pos: Pos = NOPOS) -> None:
        _set(self, "filename", filename)
        _set(self, "body", body)
        _set(self, "pos", pos)


Expr = (Number | String | Bool | Undef | Var | Range | Vector | BinaryOp | UnaryOp
        | Ternary | Call | Index | Member | FunctionLiteral | Let | Assert | Echo)
Element = Expr | LcFor | LcForC | LcIf | LcLet | LcEach
Statement = (Assignment | ModuleCall | IfElse | Modifier | Block | ModuleDef
             | FunctionDef | Include | Use)
