"""OpenSCAD's run-time values as Python values, shared by the evaluator and the builtins.

undef is `UNDEF`; booleans are `bool`; numbers are `float` (OpenSCAD has only
doubles); strings are `str`; vectors are `tuple`s of values; ranges are
`Range`; function literals are `FunctionValue` closures.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Union


class _Undef:
    """The one undef value."""

    __slots__ = ()
    _instance: _Undef | None = None

    def __new__(cls) -> _Undef:
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "undef"

    def __bool__(self) -> bool:
        return False


UNDEF = _Undef()


@dataclass(frozen=True, slots=True)
class Range:
    """`[start : step : end]`; iterating yields start, start+step, ... up to end inclusive."""

    start: float
    step: float
    end: float


def range_count(r: Range) -> int:
    """How many elements OpenSCAD 2021.01 finds in a range (UINT32_MAX for a bad one)."""
    bad = 2**32 - 1
    if math.isnan(r.start) or math.isnan(r.step) or math.isnan(r.end):
        return 0
    if r.step == 0:
        return 0 if r.start == r.end else bad
    if (r.step > 0 and r.start > r.end) or (r.step < 0 and r.start < r.end):
        return 0
    if r.start == r.end or math.isinf(r.step):
        return 1
    if math.isinf(r.start) or math.isinf(r.end):
        return bad
    # nextafter: a quotient just below a whole number (0:1/93:1) still counts that number;
    # the count saturates at UINT32_MAX as OpenSCAD's 32-bit conversion does
    return min(math.floor(math.nextafter((r.end - r.start) / r.step, math.inf)) + 1, bad)


@dataclass(frozen=True, slots=True, eq=False)
class FunctionValue:
    """A function literal: its parameters (name, default expression or None), body and scope."""

    params: tuple[tuple[str, Any], ...]
    body: Any
    scope: Any


Value = Union[_Undef, bool, float, str, tuple, Range, FunctionValue]


def type_name(value: Value) -> str:
    """OpenSCAD's name for a value's type, as warnings print it."""
    if value is UNDEF:
        return "undefined"
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, float):
        return "number"
    if isinstance(value, str):
        return "string"
    if isinstance(value, tuple):
        return "vector"
    if isinstance(value, Range):
        return "range"
    return "function"


def c_int(x: float) -> int:
    """`(int)x` as OpenSCAD 2021.01's C++ converts a double on x86-64: toward zero, and INT_MIN for
    NaN, the infinities and whatever is out of int's range."""
    return int(x) if -2147483649.0 < x < 2147483648.0 else -(1 << 31)
