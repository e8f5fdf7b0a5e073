"""The lark LALR parser of grammar.lark: the reference for the AST and the words of syntax errors.

Imported only when the fast parser hands a file over (or for `parse_lalr`), so
a run of ordinary files never pays for lark's import.
"""

from __future__ import annotations

import functools
from pathlib import Path

from lark import Lark, Token, UnexpectedCharacters, UnexpectedInput, UnexpectedToken

from solidgen.scad import ast
from solidgen.scad.build import FILENAME, AstBuilder
from solidgen.scad.errors import ScadSyntaxError

_GRAMMAR = Path(__file__).with_name("grammar.lark")

# how terminals that are not plain strings read in "expected one of ..."
_TERMINAL_NAMES = {
    "ID": "identifier", "NUMBER": "number", "STRING": "string",
    "INCLUDE": "include <...>", "USE": "use <...>", "$END": "end of input", "ELSE": "'else'",
}


class _Unterminated(Exception):
    """Raised from a lexer callback: a string or block comment runs off the end."""

    def __init__(self, what: str, token: Token) -> None:
        super().__init__(what)
        self.what = what
        self.token = token


def _check_string(token: Token) -> Token:
    text = str(token)
    if len(text) < 2 or not text.endswith('"') or _escaped_quote_at_end(text):
        raise _Unterminated("unterminated string", token)
    return token


def _escaped_quote_at_end(text: str) -> bool:
    backslashes = len(text) - 1 - len(text[:-1].rstrip("\\"))
    return backslashes % 2 == 1


def _check_comment(token: Token) -> Token:
    if len(token) < 4 or not str(token).endswith("*/"):
        raise _Unterminated("unterminated comment", token)
    return token


def _check_include(token: Token) -> Token:
    if not str(token).endswith(">"):
        raise _Unterminated("unterminated include statement: expected '>'", token)
    return token


def _check_use(token: Token) -> Token:
    if not str(token).endswith(">"):
        raise _Unterminated("unterminated use statement: expected '>'", token)
    return token


@functools.cache
def _lark() -> Lark:
    return Lark(
        _GRAMMAR.read_text(encoding="utf-8"),
        parser="lalr",
        lexer="contextual",
        keep_all_tokens=True,
        maybe_placeholders=True,
        transformer=AstBuilder(),
        lexer_callbacks={"STRING": _check_string, "BLOCK_COMMENT": _check_comment,
                         "INCLUDE": _check_include, "USE": _check_use},
        cache=True,
    )


@functools.cache
def _terminal_display() -> dict[str, str]:
    shown = dict(_TERMINAL_NAMES)
    for terminal in _lark().terminals:
        if terminal.name not in shown and terminal.pattern.type == "str":
            shown[terminal.name] = repr(terminal.pattern.value)
    return shown


def _expected(names: set[str] | frozenset[str] | list[str]) -> str:
    shown = _terminal_display()
    items = sorted({shown.get(n, n) for n in names if n not in _IGNORED})
    if not items:
        return ""
    if len(items) == 1:
        return f"; expected {items[0]}"
    return "; expected one of " + ", ".join(items)


_IGNORED = {"WS", "LINE_COMMENT", "BLOCK_COMMENT"}


def _accepted(error: UnexpectedToken) -> set[str]:
    """The terminals that would really be accepted here (LALR lookahead sets overshoot)."""
    interactive = getattr(error, "interactive_parser", None)
    if interactive is not None:
        try:
            return set(interactive.accepts())
        except UnexpectedInput:
            pass
    return set(error.expected)


def _source_line(source: str, line: int) -> str:
    lines = source.split("\n")
    if 1 <= line <= len(lines):
        return lines[line - 1].rstrip("\r")
    return ""


def _end_position(source: str) -> tuple[int, int]:
    line = source.count("\n") + 1
    return line, len(source) - (source.rfind("\n") + 1) + 1


def _syntax_error(error: UnexpectedInput | _Unterminated, source: str,
                  filename: str) -> ScadSyntaxError:
    if isinstance(error, _Unterminated):
        line, column = error.token.line or 1, error.token.column or 1
        reason = error.what
    elif isinstance(error, UnexpectedToken):
        token = error.token
        if token.type == "$END":
            line, column = _end_position(source)
            reason = "unexpected end of input"
        else:
            line, column = token.line or 1, token.column or 1
            reason = f"unexpected {str(token)!r}"
        reason += _expected(_accepted(error))
    elif isinstance(error, UnexpectedCharacters):
        line, column = error.line, error.column
        reason = f"unexpected character {error.char!r}"
    else:
        line, column = getattr(error, "line", 1) or 1, getattr(error, "column", 1) or 1
        reason = "unexpected end of input"
    return ScadSyntaxError(filename, line, column, reason, _source_line(source, line))


def parse_lark(source: str, filename: str) -> ast.File:
    """The file's AST by lark alone, or the ScadSyntaxError lark words."""
    parser = _lark()
    token = FILENAME.set(filename)
    try:
        result: ast.File = parser.parse(source)
    except (UnexpectedInput, _Unterminated) as error:
        raise _syntax_error(error, source, filename) from None
    finally:
        FILENAME.reset(token)
    return result
