"""The message log of a run, with OpenSCAD's rule for repeated warnings.

OpenSCAD stops printing a WARNING, ERROR or TRACE line once the last five such
lines were that same line (printutils' `lastmessages`); ECHO lines do not
count. A loop that warns on every pass prints its warning five times.
"""

from __future__ import annotations

from collections import deque

_REPEATS = 5
_KINDS = ("WARNING:", "ERROR:", "TRACE:")


class MessageLog(list):
    """A list of output lines whose `append` drops a warning repeated more than five times in a row."""

    def __init__(self, *args: object) -> None:
        super().__init__(*args)
        self._recent: deque[str] = deque(maxlen=_REPEATS)

    def append(self, line: str) -> None:  # type: ignore[override]
        if line.startswith(_KINDS):
            if len(self._recent) == _REPEATS and all(last == line for last in self._recent):
                return
            self._recent.append(line)
        super().append(line)


def unrepeated(lines: list[str]) -> list[str]:
    """`lines` as OpenSCAD prints them in a row (an ERROR's TRACE lines): a line said five times
    running is not printed again."""
    log = MessageLog()
    for line in lines:
        log.append(line)
    return list(log)
