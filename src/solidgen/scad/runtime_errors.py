"""ScadRuntimeError: an error OpenSCAD stops evaluation for, with its place and OpenSCAD's ERROR text;
CallTrace: the calls under way when evaluation stopped, which its TRACE lines name."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from solidgen.errors import SolidgenError
from solidgen.scad.errors import caret
from solidgen.scad.limits import MAX_TRACE


class CallTrace:
    """The calls under way where evaluation stopped, outermost first: (name, position) pairs.

    It is taken from the evaluator's call stack when the error is made. A builtin function's
    call is no entry of that stack (it would cost every call a push and a pop); its frame is
    put in place while the error passes through the call on its way out (`add_frame`), which
    in Python costs nothing until something is raised.
    """

    def __init__(self, frames: list[tuple[str, Any]], where: Callable[[Any], str]) -> None:
        self.frames = frames
        self.where = where  # a position as messages name it: " in file f.scad, line 3"

    def lines(self) -> list[str]:
        """OpenSCAD's TRACE lines: the innermost MAX_TRACE calls, innermost first (five of a repeated line)."""
        from solidgen.scad.messages import unrepeated

        return unrepeated([f"TRACE: called by '{name}'{self.where(pos)}"
                           for name, pos in reversed(self.frames[-MAX_TRACE:])])


def add_frame(stopped: BaseException, outer_calls: int, frame: tuple[str, Any]) -> None:
    """The frame of a call an exception leaves (a builtin's), which came after the `outer_calls`
    calls still under way, put in the exception's trace where it has one."""
    trace = getattr(stopped, "call_trace", None)
    if trace is not None:
        trace.frames.insert(outer_calls, frame)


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
        self.call_trace: CallTrace | None = None  # set where the evaluator raises it
        self.openscad_text = f"ERROR: {reason}" + (f" in file {file}, line {line}" if line else "")
        message = f"{file}:{line}:{column}: error: {reason}" if line else f"error: {reason}"
        super().__init__(message + caret(source_line, column))

    @property
    def trace(self) -> list[str]:
        """OpenSCAD's TRACE lines after the ERROR: the calls under way, innermost first."""
        return [] if self.call_trace is None else self.call_trace.lines()
