"""Text helpers for the text formats: numbers parsed in bulk yet reported by place, rows formatted in bulk."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence

import numpy as np

from solidgen.errors import FileFormatError

Where = Callable[[int], dict]
"""Maps an item's index to FileFormatError keywords naming its place: {"line": n} or {"element": "..."}."""

_INT64 = (-(2**63), 2**63 - 1)


def decode_text(data: bytes) -> str:
    """UTF-8 (a byte-order mark dropped); stray bytes become U+FFFD and fail later as non-numbers."""
    return data.decode("utf-8-sig", errors="replace")


def line_at(text: str, pos: int) -> int:
    """1-based line number of character offset `pos`."""
    return text.count("\n", 0, pos) + 1


def numbers(tokens: Sequence[str], path: str | os.PathLike, where: Where, *,
            integer: bool = False) -> np.ndarray:
    """`tokens` as a float64 (or int64) array, converted in one numpy call.

    Raises:
        FileFormatError: naming the first token that is not a number, at `where(index)`.
    """
    try:
        return np.array(tokens, dtype=np.int64 if integer else np.float64)
    except (ValueError, OverflowError):
        bad = _first_bad(tokens, integer)
    what = "a whole number" if integer else "a number"
    raise FileFormatError(path, f"expected {what}, found {tokens[bad]!r}", **where(bad))


def _first_bad(tokens: Sequence[str], integer: bool) -> int:
    """Index of the first token numpy could not convert (only called once conversion failed)."""
    convert = int if integer else float
    for i, token in enumerate(tokens):
        try:
            value = convert(token)
        except (ValueError, OverflowError):
            return i
        if integer and not _INT64[0] <= value <= _INT64[1]:
            return i
    return 0


def format_rows(row_format: str, rows: np.ndarray, *, chunk: int = 1 << 15) -> str:
    """Every row of a 2D array through the %-format `row_format`, concatenated.

    One `%` per chunk of rows runs the formatting at C speed; values pass as
    Python floats and ints, so `%r` gives the shortest text that reads back exactly.
    """
    rows = np.asarray(rows)
    parts = []
    for start in range(0, len(rows), chunk):
        block = rows[start:start + chunk]
        parts.append((row_format * len(block)) % tuple(block.reshape(-1).tolist()))
    return "".join(parts)
