"""Immutable AST of an OpenSCAD file, one frozen dataclass per syntactic form.

Every node carries ``pos = (file, line, column)`` of its first token; ``pos``
is keyword-only and left out of equality, so trees compare by shape alone.
"""

from __future__ import annotations

from dataclasses import dataclass, field

Pos = tuple[str, int, int]
NOPOS: Pos = ("<none>", 0, 0)


# ------------------------------------------------------------------ expressions

@dataclass(frozen=True, slots=True)
class Number:
    value: float
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class String:
    value: str
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Bool:
    value: bool
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Undef:
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Var:
    """A variable lookup, `$special` names included."""

    name: str
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Range:
    """`[start:end]` (step None) or `[start:step:end]`."""

    start: Expr
    step: Expr | None
    end: Expr
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Vector:
    """`[a, b, ...]`; items may be comprehension elements (LcFor, LcIf, ...)."""

    items: tuple[Element, ...]
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class BinaryOp:
    """`op` is one of || && == != < <= > >= + - * / % ^."""

    op: str
    left: Expr
    right: Expr
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class UnaryOp:
    """`op` is "!" or "-" (unary plus is dropped, as OpenSCAD does)."""

    op: str
    operand: Expr
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Ternary:
    cond: Expr
    then: Expr
    otherwise: Expr
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Call:
    """`callee(args)`; the callee is any expression (`f(x)(y)`)."""

    callee: Expr
    args: tuple[Argument, ...]
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Index:
    value: Expr
    index: Expr
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Member:
    """`value.name` (`.x`, `.y`, `.z` and any other identifier)."""

    value: Expr
    name: str
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class FunctionLiteral:
    params: tuple[Parameter, ...]
    body: Expr
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Let:
    args: tuple[Argument, ...]
    body: Expr
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Assert:
    """`assert(args) body`; body is None when nothing follows."""

    args: tuple[Argument, ...]
    body: Expr | None
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Echo:
    """`echo(args) body`; body is None when nothing follows."""

    args: tuple[Argument, ...]
    body: Expr | None
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


# ------------------------------------------------- list comprehension elements

@dataclass(frozen=True, slots=True)
class LcFor:
    """`for (i = a, j = b) body`: several variables nest, first outermost."""

    args: tuple[Argument, ...]
    body: Element
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class LcForC:
    """C-style `for (init; cond; update) body`."""

    init: tuple[Argument, ...]
    cond: Expr
    update: tuple[Argument, ...]
    body: Element
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class LcIf:
    cond: Expr
    then: Element
    otherwise: Element | None
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class LcLet:
    args: tuple[Argument, ...]
    body: Element
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class LcEach:
    body: Element
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


# ------------------------------------------------ parameters and arguments

@dataclass(frozen=True, slots=True)
class Parameter:
    """A formal parameter; `default` is None when none is given."""

    name: str
    default: Expr | None
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Argument:
    """An actual argument; `name` is None for a positional one."""

    name: str | None
    value: Expr
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


# ------------------------------------------------------------------ statements

@dataclass(frozen=True, slots=True)
class Assignment:
    name: str
    value: Expr
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class ModuleCall:
    """`name(args) children`; `for`, `let`, `echo`, `intersection_for` ... are calls too.

    `children` holds the child statement (`;` gives none, `{...}` its contents).
    """

    name: str
    args: tuple[Argument, ...]
    children: tuple[Statement, ...]
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class IfElse:
    """`if (cond) then else otherwise`; `otherwise` is None without `else`."""

    cond: Expr
    then: tuple[Statement, ...]
    otherwise: tuple[Statement, ...] | None
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Modifier:
    """A modifier prefix: "!" root, "#" highlight, "%" background, "*" disable."""

    op: str
    statement: Statement
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Block:
    """`{ ... }`: groups statements; OpenSCAD gives it no scope of its own."""

    body: tuple[Statement, ...]
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class ModuleDef:
    name: str
    params: tuple[Parameter, ...]
    body: tuple[Statement, ...]
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class FunctionDef:
    name: str
    params: tuple[Parameter, ...]
    body: Expr
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Include:
    """`include <path>`: path as written between the angle brackets."""

    path: str
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class Use:
    """`use <path>`: path as written between the angle brackets."""

    path: str
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


@dataclass(frozen=True, slots=True)
class File:
    """A parsed source file: its top-level statements in order."""

    filename: str
    body: tuple[Statement, ...]
    pos: Pos = field(default=NOPOS, compare=False, kw_only=True)


Expr = (Number | String | Bool | Undef | Var | Range | Vector | BinaryOp | UnaryOp
        | Ternary | Call | Index | Member | FunctionLiteral | Let | Assert | Echo)
Element = Expr | LcFor | LcForC | LcIf | LcLet | LcEach
Statement = (Assignment | ModuleCall | IfElse | Modifier | Block | ModuleDef
             | FunctionDef | Include | Use)
