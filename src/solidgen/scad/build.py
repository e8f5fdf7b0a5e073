"""Builds the AST while lark's LALR parser reduces: one method per grammar alias.

The methods run as lark's inline transformer (no parse tree is built, and no
recursion, so deep nesting is fine).  The parser keeps all tokens, so a node's
position is that of its first token, and keywords and brackets are skipped here.
"""

from __future__ import annotations

import contextvars
from typing import Any

from lark import Token

from solidgen.scad import ast
from solidgen.scad.literals import decode_number, decode_string, directive_path

Children = list[Any]

# the file being parsed: positions carry its name
FILENAME: contextvars.ContextVar[str] = contextvars.ContextVar("scad_filename", default="<string>")

_MODIFIERS = frozenset("!#%*")


def _pos(first: Any) -> ast.Pos:
    if isinstance(first, Token):
        return (FILENAME.get(), first.line or 0, first.column or 0)
    pos = getattr(first, "pos", None)
    if pos is not None:
        return pos  # type: ignore[no-any-return]
    return (FILENAME.get(), 1, 1)


def _nodes(children: Children) -> list[Any]:
    """The built children: tokens (keywords, brackets, commas) left out."""
    return [c for c in children if not isinstance(c, Token)]


def _body(child: Any) -> tuple[Any, ...]:
    """A child statement as a tuple: `;` gives (), `{...}` its contents."""
    if child is None:
        return ()
    if isinstance(child, ast.Block):
        return child.body
    return (child,)


def _statements(children: Children) -> tuple[Any, ...]:
    return tuple(c for c in children if c is not None and not isinstance(c, Token))


class AstBuilder:
    """lark callbacks: each gets the rule's children (tokens included) and returns a node."""

    # ------------------------------------------------------------ statements
    def start(self, c: Children) -> ast.File:
        return ast.File(FILENAME.get(), _statements(c), pos=(FILENAME.get(), 1, 1))

    def use_stmt(self, c: Children) -> ast.Use:
        return ast.Use(directive_path(str(c[0])), pos=_pos(c[0]))

    def include_stmt(self, c: Children) -> ast.Include:
        return ast.Include(directive_path(str(c[0])), pos=_pos(c[0]))

    def empty_stmt(self, c: Children) -> None:
        return None

    def block(self, c: Children) -> ast.Block:
        return ast.Block(_statements(c), pos=_pos(c[0]))

    def assignment(self, c: Children) -> ast.Assignment:
        return ast.Assignment(str(c[0]), c[2], pos=_pos(c[0]))

    def module_def(self, c: Children) -> ast.ModuleDef:
        return ast.ModuleDef(str(c[1]), c[3], _body(c[5]), pos=_pos(c[0]))

    def function_def(self, c: Children) -> ast.FunctionDef:
        return ast.FunctionDef(str(c[1]), c[3], c[6], pos=_pos(c[0]))

    def module_id(self, c: Children) -> Token:
        return c[0]  # type: ignore[no-any-return]  # the name token, position and all

    def module_call(self, c: Children) -> ast.ModuleCall:
        return ast.ModuleCall(str(c[0]), c[2], _body(c[4]), pos=_pos(c[0]))

    def if_stmt(self, c: Children) -> ast.IfElse:
        otherwise = _body(c[6]) if len(c) == 7 else None
        return ast.IfElse(c[2], _body(c[4]), otherwise, pos=_pos(c[0]))

    def _modifier(self, c: Children) -> ast.Modifier:
        return ast.Modifier(str(c[0]), c[1], pos=_pos(c[0]))

    mod_root = mod_highlight = mod_background = mod_disable = _modifier

    # -------------------------------------------- parameters and arguments
    def parameters(self, c: Children) -> tuple[ast.Parameter, ...]:
        return tuple(_nodes(c))

    def parameter(self, c: Children) -> ast.Parameter:
        return ast.Parameter(str(c[0]), c[2] if len(c) == 3 else None, pos=_pos(c[0]))

    def arguments(self, c: Children) -> tuple[ast.Argument, ...]:
        return tuple(_nodes(c))

    def argument(self, c: Children) -> ast.Argument:
        return ast.Argument(None, c[0], pos=_pos(c[0]))

    def named_argument(self, c: Children) -> ast.Argument:
        return ast.Argument(str(c[0]), c[2], pos=_pos(c[0]))

    # ----------------------------------------------------------- expressions
    def func_literal(self, c: Children) -> ast.FunctionLiteral:
        return ast.FunctionLiteral(c[2], c[4], pos=_pos(c[0]))

    def ternary(self, c: Children) -> ast.Ternary:
        return ast.Ternary(c[0], c[2], c[4], pos=_pos(c[0]))

    def let_expr(self, c: Children) -> ast.Let:
        return ast.Let(c[2], c[4], pos=_pos(c[0]))

    def assert_expr(self, c: Children) -> ast.Assert:
        return ast.Assert(c[2], c[4], pos=_pos(c[0]))

    def echo_expr(self, c: Children) -> ast.Echo:
        return ast.Echo(c[2], c[4], pos=_pos(c[0]))

    def _binary(self, c: Children) -> ast.BinaryOp:
        return ast.BinaryOp(str(c[1]), c[0], c[2], pos=_pos(c[0]))

    or_ = and_ = eq = ne = gt = ge = lt = le = add = sub = mul = div = mod = pow = _binary

    def pos(self, c: Children) -> Any:
        return c[1]  # unary plus is the identity, as in parser.y

    def neg(self, c: Children) -> Any:
        operand = c[1]
        if isinstance(operand, ast.Number):  # parser.y folds -literal into a literal
            return ast.Number(-operand.value, pos=_pos(c[0]))
        return ast.UnaryOp("-", operand, pos=_pos(c[0]))

    def not_(self, c: Children) -> ast.UnaryOp:
        return ast.UnaryOp("!", c[1], pos=_pos(c[0]))

    def fcall(self, c: Children) -> ast.Call:
        return ast.Call(c[0], c[2], pos=_pos(c[0]))

    def index(self, c: Children) -> ast.Index:
        return ast.Index(c[0], c[2], pos=_pos(c[0]))

    def member(self, c: Children) -> ast.Member:
        return ast.Member(c[0], str(c[2]), pos=_pos(c[0]))

    def primary(self, c: Children) -> Any:
        return c[1]  # "(" expr ")"

    def true(self, c: Children) -> ast.Bool:
        return ast.Bool(True, pos=_pos(c[0]))

    def false(self, c: Children) -> ast.Bool:
        return ast.Bool(False, pos=_pos(c[0]))

    def undef(self, c: Children) -> ast.Undef:
        return ast.Undef(pos=_pos(c[0]))

    def number(self, c: Children) -> ast.Number:
        return ast.Number(decode_number(str(c[0])), pos=_pos(c[0]))

    def string(self, c: Children) -> ast.String:
        return ast.String(decode_string(str(c[0])), pos=_pos(c[0]))

    def var(self, c: Children) -> ast.Var:
        return ast.Var(str(c[0]), pos=_pos(c[0]))

    def range(self, c: Children) -> ast.Range:
        return ast.Range(c[1], None, c[3], pos=_pos(c[0]))

    def range3(self, c: Children) -> ast.Range:
        return ast.Range(c[1], c[3], c[5], pos=_pos(c[0]))

    def vector(self, c: Children) -> ast.Vector:
        return ast.Vector(tuple(_nodes(c)), pos=_pos(c[0]))

    # --------------------------------------------------- list comprehensions
    def lc_let(self, c: Children) -> ast.LcLet:
        args, body = _nodes(c)
        return ast.LcLet(args, body, pos=_pos(c[0]))

    def lc_each(self, c: Children) -> ast.LcEach:
        (body,) = _nodes(c)
        return ast.LcEach(body, pos=_pos(c[0]))

    def lc_for(self, c: Children) -> ast.LcFor:
        args, body = _nodes(c)
        return ast.LcFor(args, body, pos=_pos(c[0]))

    def lc_for_c(self, c: Children) -> ast.LcForC:
        init, cond, update, body = _nodes(c)
        return ast.LcForC(init, cond, update, body, pos=_pos(c[0]))

    def lc_if(self, c: Children) -> ast.LcIf:
        parts = _nodes(c)
        otherwise = parts[2] if len(parts) == 3 else None
        return ast.LcIf(parts[0], parts[1], otherwise, pos=_pos(c[0]))
