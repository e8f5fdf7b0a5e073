"""Errors of the OpenSCAD front end: a syntax error names file, line and column."""

from __future__ import annotations

from solidgen.errors import SolidgenError


class ScadSyntaxError(SolidgenError):
    """A .scad source that OpenSCAD's parser would reject.

    The message reads ``file:line:column: syntax error: <reason>`` followed by
    the offending source line and a caret under the column.

    Args:
        file: the file name given to the parser.
        line: 1-based line number.
        column: 1-based column (in characters).
        reason: what was wrong, e.g. "unexpected ';'; expected one of ...".
        source_line: the text of that line, shown under the message (None: not shown).
    """

    def __init__(self, file: str, line: int, column: int, reason: str,
                 source_line: str | None = None) -> None:
        self.file = file
        self.line = line
        self.column = column
        self.reason = reason
        self.source_line = source_line
        super().__init__(f"{file}:{line}:{column}: syntax error: {reason}" + caret(source_line, column))


def caret(source_line: str | None, column: int) -> str:
    """The source line and a caret under `column`, as lines to append to a message ('' when unknown)."""
    if source_line is None or column < 1:
        return ""
    return f"\n    {source_line.expandtabs(1)}\n    {' ' * (column - 1)}^"
