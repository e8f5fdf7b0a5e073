"""Number literals in bulk: a vector of number vectors (`[[x, y, z], ...]`) to AST nodes at once.

Why: exported meshes are mostly `points=[[x,y,z],...]` and `faces=[[a,b,c],...]`;
building their Number and Vector nodes one Python statement at a time costs
~1.5 us a number.  Here one regular expression finds every number of the
matrix, and map/accumulate pipelines (loops in C) decode them, compute their
(file, line, column) and fill the nodes; the result is node for node what the
grammar gives (tests/scad/test_parser_fast.py compares them with lark's).
"""

from __future__ import annotations

import re
from bisect import bisect_left
from collections import deque
from itertools import accumulate, chain, compress, count, repeat
from operator import add, itemgetter, sub
from typing import Any

from solidgen.scad import ast

# The NUMBER terminal of grammar.lark (tests/scad/test_parser_fast.py checks they agree).
NUMBER = r"(?:\d*\.\d+|\d+\.\d*)(?:[eE][+-]?\d+)?|\d+[eE][+-]\d+|\d+(?:[eE]\d+)?(?![A-Za-z0-9_])"
WS = r"[ \t\r\n\u00a0\udca0]"  # \udca0: a Latin-1 no-break space, a raw byte (see scad.utf8)
# NUMBER where a separator (whitespace, "," or "]") must follow: the same
# matches, without NUMBER's backtracking (checked by tests/scad/test_parser_fast.py)
NUMBER_IN_VECTOR = r"(?:\d++(?:\.\d*+)?+|\.\d++)(?:[eE][+-]?+\d++)?+"
# a literal number with an optional minus: -literal folds into a Number (as parser.y does)
_ITEM = rf"(?:-{WS}*+)?{NUMBER_IN_VECTOR}"
_SEP = rf"(?:{WS}*+,)++{WS}*+"
# `[1, -2.5, 3e2]`, commas as the grammar allows them (`[1,,2,]`), no comments inside
NUMVEC = rf"\[{WS}*+{_ITEM}(?:{_SEP}{_ITEM})*+(?:{WS}*+,)*+{WS}*+\]"
# `[[...], [...], ...]`: a vector of at least one NUMVEC
MATRIX = rf"\[{WS}*+{NUMVEC}(?:{_SEP}{NUMVEC})*+(?:{WS}*+,)*+{WS}*+\]"

# in a NUMVEC or MATRIX token (already checked), a number is a run of other characters
_SEPARATOR = rf"[\[\],{WS[1:-1]}]"
_NUMBER_RUN = rf"[^\[\],{WS[1:-1]}-][^\[\],{WS[1:-1]}]*+"
# each number with the separators before it: (separators, "-"? + number)
_PARTS = re.compile(rf"({_SEPARATOR}*+)(-?{WS}*+{_NUMBER_RUN})")
_SIGNED = re.compile(rf"(-)?{WS}*+({_NUMBER_RUN})")

_new = object.__new__


def _filled(cls: type, n: int, **columns: Any) -> list[Any]:
    """`n` instances of the frozen slots dataclass `cls`, field `name` set from `columns[name]`.

    What the dataclass's own __init__ does (object.__setattr__ on each slot),
    done by the slot descriptors over whole columns.
    """
    nodes = list(map(_new, repeat(cls, n)))
    for name, values in columns.items():
        deque(map(getattr(cls, name).__set__, nodes, values), 0)
    return nodes


class Positions:
    """(file, line, column) of character offsets, counted as lark counts them ('\\n' ends a line)."""

    def __init__(self, source: str, filename: str) -> None:
        self.filename = filename
        self.newlines = [m.start() for m in re.finditer("\n", source)]
        self.before = [-1, *self.newlines]  # offset of the newline before line k + 1 (-1 for line 1)

    def at(self, offset: int) -> ast.Pos:
        line = bisect_left(self.newlines, offset)
        return (self.filename, line + 1, offset - self.before[line])

    def many(self, offsets: list[int]) -> list[ast.Pos]:
        lines = list(map(bisect_left, repeat(self.newlines), offsets))
        return list(zip(repeat(self.filename), map(add, lines, repeat(1)),
                        map(sub, offsets, map(self.before.__getitem__, lines))))


def numbers(text: str, start: int, positions: Positions) -> tuple[ast.Number, ...]:
    """The Number nodes of a NUMVEC token `text` at offset `start`."""
    number = ast.Number
    if "\n" in text:
        pos_at = positions.at
        return tuple(
            number(-float(m.group(2)), pos=pos_at(start + m.start(1))) if m.group(1)
            else number(float(m.group(2)), pos=pos_at(start + m.start(2)))
            for m in _SIGNED.finditer(text))
    filename, line, column = positions.at(start)  # one line: columns follow offsets
    return tuple(
        number(-float(m.group(2)), pos=(filename, line, column + m.start(1))) if m.group(1)
        else number(float(m.group(2)), pos=(filename, line, column + m.start(2)))
        for m in _SIGNED.finditer(text))


def matrix(text: str, start: int, positions: Positions) -> ast.Vector:
    """The Vector of Vectors of Numbers of a MATRIX token `text` at offset `start`."""
    parts = _PARTS.findall(text)
    items = list(map(itemgetter(1), parts))
    try:
        values = list(map(float, items))
    except ValueError:  # "- 1": a minus, whitespace, a number
        values = [-float(item[1:]) if item[0] == "-" else float(item) for item in items]
    # offset of each item: the lengths of everything before it, and its own separators
    ends = list(accumulate(map(len, chain.from_iterable(parts))))
    item_starts = list(map(add, ends[0::2], repeat(start)))
    number_nodes = _filled(ast.Number, len(values), value=values,
                           pos=positions.many(item_starts))
    # a row starts at each item whose separators hold a "[" (its last one opens the row)
    separators = list(map(itemgetter(0), parts))
    first = list(compress(count(), map(str.__contains__, separators, repeat("["))))
    rows = list(map(tuple, map(number_nodes.__getitem__,
                               map(slice, first, [*first[1:], len(number_nodes)]))))
    row_opens = [item_starts[k] - len(separators[k]) + separators[k].rindex("[") for k in first]
    row_nodes = _filled(ast.Vector, len(rows), items=rows, pos=positions.many(row_opens))
    return ast.Vector(tuple(row_nodes), pos=positions.at(start))
