"""ScadRuntimeError: an error OpenSCAD stops evaluation for, with its place and OpenSCAD's ERROR text."""

from __future__ import annotations

from solidgen.errors import SolidgenError
from solidgen.scad.errors import caret


class ScadRuntimeError(SolidgenError):
    """OpenSCAD stopped evaluating: failed assertion, recursion, resource limit.

    `str(error)` reads ``file:line:column: error: <reason>`` with the source line
    and a caret; `openscad_text` is the ERROR line as OpenSCAD 2021.01 prints it, and
    `trace` the TRACE lines it prints after it (the calls under way, innermost first).

    Args:
        reason: OpenSCAD's words, e.g. "Assertion '(x < 3)' failed".
        file, line, column: where (the file as displayed in OpenSCAD's messages).
        source_line: the text of that line (None: not shown).
    """

    def __init__(self, reason: str, file: str = "", line: int = 0, column: int = 0,
                 source_line: str | None = None) -> None:
        self.reason = reason
        self.file = file
        self.line = line
        self.column = column
        self.source_line = source_line
        self.log: list[str] = []
        self.trace: list[str] = []  # OpenSCAD's TRACE lines: the calls under way, innermost first
        self.openscad_text = f"ERROR: {reason}" + (f" in file {file}, line {line}" if line else "")
        message = f"{file}:{line}:{column}: error: {reason}" if line else f"error: {reason}"
        super().__init__(message + caret(source_line, column))
