"""Decoding of OpenSCAD number and string literals, as 2021.01's lexer.l does it."""

from __future__ import annotations

import re

# lexer.l (cond_string): \n \t \r \\ \" ; \xNN with NN in 01..7F (00 gives a
# space); \uNNNN and \UNNNNNN (invalid or zero code points give a space).  Any
# other backslash is dropped (flex's default rule), and raw newlines and
# carriage returns inside a string are dropped too.
_ESCAPE = re.compile(r'\\(?:([ntr\\"])|x([0-7][0-9a-fA-F])|u([0-9a-fA-F]{4})|U([0-9a-fA-F]{6}))?|[\r\n]')
_SIMPLE = {"n": "\n", "t": "\t", "r": "\r", "\\": "\\", '"': '"'}


def _code_point(value: int) -> str:
    if value == 0 or value >= 0x110000 or 0xD800 <= value <= 0xDFFF:
        return " "
    return chr(value)


def _replace(match: re.Match[str]) -> str:
    simple, byte, short, long = match.groups()
    if simple is not None:
        return _SIMPLE[simple]
    if byte is not None:
        return _code_point(int(byte, 16))
    if short is not None or long is not None:
        return _code_point(int(short or long, 16))
    return ""


def decode_string(token: str) -> str:
    """The value of a string token, quotes included in `token`: escapes decoded."""
    body = token[1:-1]
    if "\\" not in body and "\n" not in body and "\r" not in body:
        return body
    return _ESCAPE.sub(_replace, body)


def decode_number(token: str) -> float:
    """The value of a number token (`12`, `.5`, `1.`, `2e-3`): always a float."""
    return float(token)


_PATH = re.compile(r"^(?:include|use)[ \t\r\n]*<([^>]*)>$")


def directive_path(token: str) -> str:
    """The path between the angle brackets of an `include <...>` or `use <...>` token."""
    match = _PATH.match(token)
    return match.group(1) if match else ""
