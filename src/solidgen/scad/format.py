"""OpenSCAD 2021.01's text of values and expressions: what `echo` and `str` print.

Numbers print with six significant digits (the .csg dump's `number` rule);
strings print raw between quotes in echo (no escaping), while string
literals inside printed expressions (function values) are escaped.
"""

from __future__ import annotations

from collections.abc import Iterable

from solidgen.csg.dump import number
from solidgen.scad import ast
from solidgen.scad.values import UNDEF, FunctionValue, Range, Value

__all__ = ["echo_repr", "str_text", "echo_line", "expr_text", "quote_literal", "number"]

_LITERAL_ESCAPES = {'"': '\\"', "\\": "\\\\", "\n": "\\n", "\t": "\\t", "\r": "\\r"}


def echo_repr(value: Value) -> str:
    """A value as `echo(value)` prints it: strings quoted, vectors `[a, b]`, ranges `[a : s : b]`."""
    if isinstance(value, str):
        return f'"{value}"'
    if value is UNDEF:
        return "undef"
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, float | int):
        return number(value)
    if isinstance(value, tuple):  # numbers, the commonest elements, without a call each
        return "[" + ", ".join([number(v) if type(v) is float else echo_repr(v) for v in value]) + "]"
    if isinstance(value, Range):
        return f"[{number(value.start)} : {number(value.step)} : {number(value.end)}]"
    if isinstance(value, FunctionValue):
        return function_text(value)
    return str(value)


def str_text(value: Value) -> str:
    """A value as `str(value)` converts it: a string as itself, anything else as echo prints it."""
    return value if isinstance(value, str) else echo_repr(value)


def echo_line(args: Iterable[tuple[str | None, Value]]) -> str:
    """The whole `ECHO: a = 1, "b"` line for echo's (name or None, value) arguments."""
    parts = [echo_repr(v) if name is None else f"{name} = {echo_repr(v)}" for name, v in args]
    return "ECHO: " + ", ".join(parts)


def function_text(value: FunctionValue) -> str:
    """A function value as OpenSCAD prints it: `function(x, y = 2) body`."""
    params = ", ".join(name if default is None else f"{name} = {expr_text(default)}"
                       for name, default in value.params)
    return f"function({params}) {expr_text(value.body)}"


def quote_literal(text: str) -> str:
    """A string literal as printed inside an expression: quoted, with \\ \" \\n \\t \\r escaped."""
    return '"' + "".join(_LITERAL_ESCAPES.get(c, c) for c in text) + '"'


def _args_text(args: Iterable[ast.Argument]) -> str:
    return ", ".join(expr_text(a.value) if a.name is None else f"{a.name} = {expr_text(a.value)}"
                     for a in args)


def _params_text(params: Iterable[ast.Parameter]) -> str:
    return ", ".join(p.name if p.default is None else f"{p.name} = {expr_text(p.default)}"
                     for p in params)


def expr_text(e: object) -> str:  # noqa: C901 - one case per AST form, as OpenSCAD's print()
    """An AST expression (or comprehension element) printed back as OpenSCAD 2021.01 prints it."""
    if isinstance(e, ast.Number):
        return number(e.value)
    if isinstance(e, ast.String):
        return quote_literal(e.value)
    if isinstance(e, ast.Bool):
        return "true" if e.value else "false"
    if isinstance(e, ast.Undef):
        return "undef"
    if isinstance(e, ast.Var):
        return e.name
    if isinstance(e, ast.Range):
        if e.step is None:
            return f"[{expr_text(e.start)} : {expr_text(e.end)}]"
        return f"[{expr_text(e.start)} : {expr_text(e.step)} : {expr_text(e.end)}]"
    if isinstance(e, ast.Vector):
        return "[" + ", ".join(expr_text(i) for i in e.items) + "]"
    if isinstance(e, ast.BinaryOp):
        return f"({expr_text(e.left)} {e.op} {expr_text(e.right)})"
    if isinstance(e, ast.UnaryOp):
        return f"{e.op}{expr_text(e.operand)}"
    if isinstance(e, ast.Ternary):
        return f"({expr_text(e.cond)} ? {expr_text(e.then)} : {expr_text(e.otherwise)})"
    if isinstance(e, ast.Call):
        callee = e.callee.name if isinstance(e.callee, ast.Var) else f"({expr_text(e.callee)})"
        return f"{callee}({_args_text(e.args)})"
    if isinstance(e, ast.Index):
        return f"{expr_text(e.value)}[{expr_text(e.index)}]"
    if isinstance(e, ast.Member):
        return f"{expr_text(e.value)}.{e.name}"
    if isinstance(e, ast.FunctionLiteral):
        return f"function({_params_text(e.params)}) {expr_text(e.body)}"
    if isinstance(e, ast.Let):
        return f"let({_args_text(e.args)}) {expr_text(e.body)}"
    if isinstance(e, ast.Assert | ast.Echo):
        word = "assert" if isinstance(e, ast.Assert) else "echo"
        body = "" if e.body is None else f" {expr_text(e.body)}"
        return f"{word}({_args_text(e.args)}){body}"
    if isinstance(e, ast.LcFor):
        # several variables print as nested loops, first outermost
        text = expr_text(e.body)
        for arg in reversed(e.args):
            text = f"for({arg.name} = {expr_text(arg.value)}) ({text})"
        return text
    if isinstance(e, ast.LcForC):
        return (f"for({_args_text(e.init)};{expr_text(e.cond)};{_args_text(e.update)}) "
                f"{expr_text(e.body)}")
    if isinstance(e, ast.LcIf):
        text = f"if({expr_text(e.cond)}) ({expr_text(e.then)})"
        return text if e.otherwise is None else f"{text} else ({expr_text(e.otherwise)})"
    if isinstance(e, ast.LcLet):
        return f"let({_args_text(e.args)}) ({expr_text(e.body)})"
    if isinstance(e, ast.LcEach):
        return f"each ({expr_text(e.body)})"
    return repr(e)
