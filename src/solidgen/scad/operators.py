"""OpenSCAD 2021.01's operators over values: arithmetic, comparison, equality, truthiness.

An operation OpenSCAD leaves undefined gives undef; at the top level it warns
in OpenSCAD's words (`undefined operation (number + string)`), inside a
vector it is an undef element and silent, as OpenSCAD does.
"""

from __future__ import annotations

import math
import operator
import sys
from collections.abc import Callable, Iterable
from itertools import chain
from operator import mul as _times

from solidgen.scad import utf8
from solidgen.scad.values import (
    UNDEF,
    FunctionValue,
    Range,
    Value,
    range_count,
    type_name,
)

__all__ = ["binary", "unary", "equals", "is_true", "div", "power", "fmod", "APPLY", "Undefined", "negate"]

Warn = Callable[[str], None]


class _Undefined:
    """An undef result carrying OpenSCAD's reason, warned about only at the top level."""

    __slots__ = ("reason", "logged")

    def __init__(self, reason: str, logged: tuple[str, ...] = ()) -> None:
        self.reason = reason
        self.logged = logged  # warnings OpenSCAD logs on the spot, without a location


def _clean(value: object) -> Value:
    """A nested result: a failed element becomes a plain (silent) undef."""
    return UNDEF if isinstance(value, _Undefined) else value  # type: ignore[return-value]


_FLOATS = frozenset((float,))
_TUPLES = frozenset((tuple,))


def _num(v: Value) -> bool:
    return isinstance(v, float) and not isinstance(v, bool)


def is_true(value: Value) -> bool:
    """OpenSCAD truthiness: undef, false, 0, "" and [] are false; NaN, ranges, functions true."""
    if value is UNDEF:
        return False
    if isinstance(value, bool):
        return value
    if isinstance(value, float):
        return value != 0.0
    if isinstance(value, str | tuple):
        return len(value) > 0
    return True


def equals(a: Value, b: Value) -> bool:
    """`a == b`: deep equality; values of different types are never equal (1 != true)."""
    kind = type(a)
    if kind is type(b) and (kind is float or kind is str):  # the common cases first
        return a == b
    if kind is tuple and type(b) is tuple:
        n = len(a)
        if n != len(b):
            return False
        if n == 2:  # 2D and 3D points of numbers, written out
            x, y = a
            p, q = b
            if type(x) is float and type(y) is float and type(p) is float and type(q) is float:
                return x == p and y == q
        elif n == 3:
            x, y, z = a
            p, q, r = b
            if type(x) is float and type(y) is float and type(z) is float and type(p) is float \
                    and type(q) is float and type(r) is float:
                return x == p and y == q and z == r
        if n <= 4:  # other small vectors: a loop costs less than map's setting up
            for x, y in zip(a, b):
                if type(x) is float and type(y) is float:
                    if x != y:
                        return False
                elif not equals(x, y):
                    return False
            return True
        if all_floats(a) and all_floats(b):
            return all(map(operator.eq, a, b))  # float ==, pair by pair: nan is not nan, even the same object
        return all(map(equals, a, b))
    if isinstance(a, bool) or isinstance(b, bool):
        return isinstance(a, bool) and isinstance(b, bool) and a == b
    if isinstance(a, float) and isinstance(b, float):
        return a == b
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(equals(x, y) for x, y in zip(a, b))
    if isinstance(a, str) and isinstance(b, str):
        return a == b
    if isinstance(a, Range) and isinstance(b, Range):
        # OpenSCAD: empty ranges are equal; others by begin, step and element count.
        n, m = range_count(a), range_count(b)
        return n == m == 0 or (n > 0 and m > 0 and a.start == b.start and a.step == b.step and n == m)
    if isinstance(a, FunctionValue) or isinstance(b, FunctionValue):
        return a is b
    return a is UNDEF and b is UNDEF


def div(a: float, b: float) -> float:
    """IEEE division: x/0 is ±inf, 0/0 is nan."""
    try:
        return a / b
    except ZeroDivisionError:
        if a == 0.0 or math.isnan(a):
            return math.nan
        return math.copysign(math.inf, a) * math.copysign(1.0, b)


def fmod(a: float, b: float) -> float:
    """C's fmod: the sign of the dividend; nan for x % 0 and inf % x."""
    try:
        return math.fmod(a, b)
    except ValueError:
        return math.nan


def power(a: float, b: float) -> float:
    """C's pow: inf on overflow and for 0 to a negative power, nan where undefined."""
    try:
        return math.pow(a, b)
    except OverflowError:
        odd = b.is_integer() and b % 2 == 1
        return -math.inf if a < 0 and odd else math.inf
    except ValueError:
        if a == 0.0:
            odd = b.is_integer() and b % 2 == 1
            return math.copysign(math.inf, a) if odd else math.inf
        return math.nan


def _undefined(a: Value, op: str, b: Value) -> _Undefined:
    return _Undefined(f"undefined operation ({type_name(a)} {op} {type_name(b)})")


def _add_sub(op: str, a: Value, b: Value) -> object:
    if _num(a) and _num(b):
        return a + b if op == "+" else a - b  # type: ignore[operator]
    if isinstance(a, tuple) and isinstance(b, tuple):
        if all_floats(a) and all_floats(b):
            return tuple(map(operator.add if op == "+" else operator.sub, a, b))
        return tuple(_clean(_add_sub(op, x, y)) for x, y in zip(a, b))
    return _undefined(a, op, b)


def _times_vector(vec: tuple, n: Value, vec_first: bool) -> tuple:
    if type(n) is float and all_floats(vec):
        return tuple([x * n for x in vec]) if vec_first else tuple([n * x for x in vec])
    return tuple(_clean(_mul(x, n) if vec_first else _mul(n, x)) for x in vec)


def _mat_vec(mat: tuple, vec: tuple) -> object:
    out = []
    for i, row in enumerate(mat):
        if not isinstance(row, tuple) or len(row) != len(vec):
            return _Undefined(f"Matrix must be rectangular. Problem at row {i}")
        total = 0.0
        for j, (x, y) in enumerate(zip(row, vec)):
            if not (_num(x) and _num(y)):
                return _Undefined(f"Matrix must contain only numbers. Problem at row {i}, col {j}")
            total += x * y
        out.append(total)
    return tuple(out)


def _logged(reason: str) -> _Undefined:
    """OpenSCAD's vector*matrix both logs its complaint at once and returns it as the undef's reason."""
    return _Undefined(reason, (reason,))


def _vec_mat(vec: tuple, mat: tuple) -> object:
    first = mat[0]
    width = len(first) if isinstance(first, tuple) else 0
    out = []
    for i in range(width):
        total = 0.0
        for j, x in enumerate(vec):
            row = mat[j]
            if not isinstance(row, tuple) or len(row) != width:
                return _logged(f"Matrix must be rectangular. Problem at row {j}")
            if not _num(x):
                return _logged(f"Vector must contain only numbers. Problem at index {j}")
            if not _num(row[i]):
                return _logged(f"Matrix must contain only numbers. Problem at row {j}, col {i}")
            total += x * row[i]
        out.append(total)
    return tuple(out)


def _mul(a: Value, b: Value) -> object:
    if _num(a) and _num(b):
        return a * b  # type: ignore[operator]
    if isinstance(a, tuple) and _num(b):
        return _times_vector(a, b, True)
    if _num(a) and isinstance(b, tuple):
        return _times_vector(b, a, False)
    if isinstance(a, tuple) and isinstance(b, tuple):
        if not a or not b:
            return _Undefined("Multiplication is undefined on empty vectors")
        first_a, first_b = a[0], b[0]
        if _num(first_a) and _num(first_b):
            if len(a) != len(b):
                return _Undefined(f"vector*vector requires matching lengths ({len(a)} != {len(b)})")
            total = 0.0
            for x, y in zip(a, b):
                if not (_num(x) and _num(y)):
                    return _undefined(x, "*", y)
                total += x * y
            return total
        if isinstance(first_a, tuple) and _num(first_b):
            if len(first_a) != len(b):
                return _Undefined(f"matrix*vector requires matrix column count to match vector length ({len(first_a)} != {len(b)})")
            return _mat_vec(a, b)
        if _num(first_a) and isinstance(first_b, tuple):
            if len(a) != len(b):
                return _Undefined(f"vector*matrix requires vector length to match matrix row count ({len(a)} != {len(b)})")
            return _vec_mat(a, b)
        if isinstance(first_a, tuple) and isinstance(first_b, tuple):
            if len(first_a) != len(b):
                return _Undefined("matrix*matrix requires left operand column count to match right "
                                  f"operand row count ({len(first_a)} != {len(b)})")
            rows = []
            for i, row in enumerate(a):
                if not isinstance(row, tuple) or len(row) != len(b):
                    size = len(row) if isinstance(row, tuple) else 0
                    return _Undefined("matrix*matrix left operand row length does not match right "
                                      f"operand row count ({size} != {len(b)}) at row {i}")
                product = _vec_mat(row, b)
                if isinstance(product, _Undefined):
                    return _Undefined(f"{product.reason}\n\twhile processing left operand at row {i}",
                                      product.logged)
                rows.append(product)
            return tuple(rows)
        return _Undefined("undefined vector*vector multiplication where first elements are types "
                          f"{type_name(first_a)} and {type_name(first_b)}")
    return _undefined(a, "*", b)


def _div(a: Value, b: Value) -> object:
    if _num(a) and _num(b):
        return div(a, b)  # type: ignore[arg-type]
    if isinstance(a, tuple) and _num(b):
        return tuple(_clean(_div(x, b)) for x in a)
    if _num(a) and isinstance(b, tuple):
        return tuple(_clean(_div(a, x)) for x in b)
    return _undefined(a, "/", b)


def _less(a: Value, b: Value, op: str) -> object:
    """`a < b` (or <=, >, >=): numbers, strings, bools of one type, vectors lexicographically."""
    if isinstance(a, str) and isinstance(b, str) and not (a.isascii() and b.isascii()):
        return _less(utf8.encode(a), utf8.encode(b), op)  # std::string's order: by bytes, raw ones too
    if (_num(a) and _num(b)) or (isinstance(a, str | bytes) and isinstance(b, str | bytes)) \
            or (isinstance(a, bool) and isinstance(b, bool)):
        if op == "<":
            return a < b  # type: ignore[operator]
        if op == "<=":
            return a <= b  # type: ignore[operator]
        if op == ">":
            return a > b  # type: ignore[operator]
        return a >= b  # type: ignore[operator]
    if isinstance(a, tuple) and isinstance(b, tuple):
        forward, backward = _vector_order(a, b)
        less = forward if op in ("<", ">=") else backward  # a > b is b < a; a <= b is not b < a
        if isinstance(less, _Undefined) or op in ("<", ">"):
            return less
        return not less
    if isinstance(a, Range) and isinstance(b, Range):
        # OpenSCAD orders ranges by begin, then step, then element count; an empty one comes first.
        n, m = range_count(a), range_count(b)
        left = (0.0,) if n == 0 else (1.0, a.start, a.step, float(n))
        right = (0.0,) if m == 0 else (1.0, b.start, b.step, float(m))
        return _less(left, right, op)
    if (a is UNDEF and b is UNDEF) or (isinstance(a, FunctionValue) and isinstance(b, FunctionValue)):
        # OpenSCAD words these two cases the other way round.
        return _Undefined(f"operation undefined ({type_name(a)} {op} {type_name(b)})")
    return _undefined(a, op, b)


def _both_ways(x: Value, y: Value) -> tuple[object, object]:
    """(`x < y`, `y < x`): for two vectors in one walk over them, else two scalar comparisons."""
    if type(x) is tuple and type(y) is tuple:
        return _vector_order(x, y)
    return _less(x, y, "<"), _less(y, x, "<")


def _vector_order(a: tuple, b: tuple) -> tuple[object, object]:
    """OpenSCAD's lexicographic (`a < b`, `b < a`); an element pair it cannot order makes one undef.

    Each way stops at the first pair that decides it: an undef there, or a pair less one way
    (then the other way is false where the reverse comparison holds). Both ways come from one
    (x < y, y < x) per element pair, so nested vectors cost their size, not 2 ** depth.
    """
    forward: object = None
    backward: object = None
    for i, (x, y) in enumerate(zip(a, b)):
        less, greater = _both_ways(x, y)
        if forward is None:
            forward = _decided(less, greater, i)
        if backward is None:
            backward = _decided(greater, less, i)
        if forward is not None and backward is not None:
            return forward, backward
    return (len(a) < len(b) if forward is None else forward,
            len(b) < len(a) if backward is None else backward)


def _decided(less: object, reverse: object, i: int) -> object:
    """What one way of a vector comparison is at an element pair: undef, True, False, or None (go on)."""
    if isinstance(less, _Undefined):
        return _Undefined(f"{less.reason}\n\tin vector comparison at index {i}", less.logged)
    if less:
        return True
    if is_true(_clean(reverse)):
        return False
    return None


def _apply(op: str, a: Value, b: Value) -> object:
    if op in ("+", "-"):
        return _add_sub(op, a, b)
    if op == "*":
        return _mul(a, b)
    if op == "/":
        return _div(a, b)
    if op == "%":
        return fmod(a, b) if _num(a) and _num(b) else _undefined(a, op, b)  # type: ignore[arg-type]
    if op == "^":
        return power(a, b) if _num(a) and _num(b) else _undefined(a, op, b)  # type: ignore[arg-type]
    if op in ("<", "<=", ">", ">="):
        return _less(a, b, op)
    if op == "==":
        return equals(a, b)
    if op == "!=":
        return not equals(a, b)
    if op == "&&":
        return is_true(a) and is_true(b)
    if op == "||":
        return is_true(a) or is_true(b)
    raise ValueError(f"unknown binary operator {op!r}")


# ------------------------------------------------------------------ fast paths
# Numeric vectors and matrices are tuples of floats; the operators below check that in C
# (`all_floats`, `_matrix`) and compute with map/sum, falling back to the
# element-by-element rules above (and their exact messages) for anything else.

if sys.version_info < (3, 12):
    def _dot_any(a: tuple, b: tuple) -> float:
        """Σ a[i]*b[i] added left to right from 0.0 (sum() of floats does just that before 3.12)."""
        return sum(map(_times, a, b))

    def _dots_any(rows: Iterable[tuple], v: tuple) -> list[float]:
        return [sum(map(_times, row, v)) for row in rows]
else:  # pragma: no cover - sum() of floats is compensated from 3.12 on; OpenSCAD's is not
    def _dot_any(a: tuple, b: tuple) -> float:
        total = 0.0
        for x, y in zip(a, b):
            total += x * y
        return total

    def _dots_any(rows: Iterable[tuple], v: tuple) -> list[float]:
        return [_dot_any(row, v) for row in rows]


# Points and transforms are 2, 3 and 4 wide: written out, the same additions in the same order
# (from 0.0, left to right, so -0.0 products still sum to 0) cost a third of map and sum.

def dot(a: tuple, b: tuple) -> float:
    """Σ a[i]*b[i] of two float vectors of one length, added left to right from 0.0 (as OpenSCAD)."""
    width = len(a)
    if width == 3:
        x, y, z = a
        p, q, r = b
        return 0.0 + x * p + y * q + z * r
    if width == 2:
        x, y = a
        p, q = b
        return 0.0 + x * p + y * q
    if width == 4:
        x, y, z, w = a
        p, q, r, t = b
        return 0.0 + x * p + y * q + z * r + w * t
    return _dot_any(a, b)


def _dots(rows: Iterable[tuple], v: tuple) -> list[float]:
    """[dot(row, v) for row in rows], without a Python call per row (each row as long as `v`)."""
    width = len(v)
    if width == 3:
        x, y, z = v
        return [0.0 + a * x + b * y + c * z for a, b, c in rows]
    if width == 4:
        x, y, z, w = v
        return [0.0 + a * x + b * y + c * z + d * w for a, b, c, d in rows]
    if width == 2:
        x, y = v
        return [0.0 + a * x + b * y for a, b in rows]
    return _dots_any(rows, v)


def all_floats(v: Iterable) -> bool:
    """Whether every element of `v` is a number (float), in one C-level pass."""
    return _FLOATS.issuperset(map(type, v))


def _matrix(m: tuple, width: int) -> bool:
    """Whether every row of `m` is a tuple of `width` floats (row types, lengths, then elements, each in C)."""
    return (_TUPLES.issuperset(map(type, m)) and {width}.issuperset(map(len, m))
            and _FLOATS.issuperset(map(type, chain.from_iterable(m))))


def _rows_of_floats(m: tuple) -> bool:
    """Whether every element of `m` is a tuple of floats (of any length)."""
    return _TUPLES.issuperset(map(type, m)) and _FLOATS.issuperset(map(type, chain.from_iterable(m)))


def _scaled_rows(m: tuple, k: float) -> tuple:
    """Each row of float rows `m` times `k`; rows of points (all 2 or all 3 wide) written out."""
    widths = set(map(len, m))
    if widths == {2}:
        return tuple([(x * k, y * k) for x, y in m])
    if widths == {3}:
        return tuple([(x * k, y * k, z * k) for x, y, z in m])
    return tuple([tuple([x * k for x in row]) for row in m])


def _matrix_product(a: tuple, b: tuple) -> tuple:
    """a * b for matrices of floats that fit: each entry the row·column dot. Tall `a` (BOSL2's point
    lists times a transform) goes column by column, one pass over its rows per column."""
    columns = list(zip(*b))
    if len(a) > len(columns) > 0:
        shape = (len(b), len(columns))
        if shape == (2, 2):  # 2D and 3D points times a linear map, one row at a time written out
            (p, q), (r, t) = b
            return tuple([(0.0 + x * p + y * r, 0.0 + x * q + y * t) for x, y in a])
        if shape == (3, 3):
            (p, q, r), (s, t, u), (v, w, z) = b
            return tuple([(0.0 + x * p + y * s + c * v, 0.0 + x * q + y * t + c * w, 0.0 + x * r + y * u + c * z)
                          for x, y, c in a])
        return tuple(zip(*[_dots(a, column) for column in columns]))
    return tuple([tuple(_dots(columns, row)) for row in a])


def _add(a: Value, b: Value) -> object:
    if type(a) is tuple and type(b) is tuple and all_floats(a) and all_floats(b):
        return tuple(map(operator.add, a, b))
    return _add_sub("+", a, b)


def _sub(a: Value, b: Value) -> object:
    if type(a) is tuple and type(b) is tuple and all_floats(a) and all_floats(b):
        return tuple(map(operator.sub, a, b))
    return _add_sub("-", a, b)


def _mul_fast(a: Value, b: Value) -> object:
    ta, tb = type(a), type(b)
    if ta is tuple:
        if tb is float:
            if all_floats(a):
                return tuple([x * b for x in a])
            if _rows_of_floats(a):  # matrix * number, rows of any length
                return _scaled_rows(a, b)
        elif tb is tuple and a and b:
            fa, fb = a[0], b[0]
            if type(fa) is float:
                if type(fb) is float:  # vector . vector
                    if len(a) == len(b) and all_floats(a) and all_floats(b):
                        return dot(a, b)
                elif type(fb) is tuple and len(a) == len(b) and all_floats(a) and _matrix(b, len(fb)):
                    return tuple(_dots(zip(*b), a))  # vector * matrix (x*y is y*x, exactly)
            elif type(fa) is tuple:
                if type(fb) is float:  # matrix * vector
                    if len(fa) == len(b) and all_floats(b) and _matrix(a, len(b)):
                        return tuple(_dots(a, b))
                elif type(fb) is tuple and len(fa) == len(b) and _matrix(b, len(fb)) and _matrix(a, len(b)):
                    return _matrix_product(a, b)
    elif ta is float and tb is tuple:
        if all_floats(b):
            return tuple([a * x for x in b])
        if _rows_of_floats(b):  # number * matrix (x*y is y*x, exactly)
            return _scaled_rows(b, a)
    return _mul(a, b)


def _div_fast(a: Value, b: Value) -> object:
    if type(b) is float and b != 0.0:
        if type(a) is float:
            return a / b
        if type(a) is tuple and all_floats(a):
            return tuple([x / b for x in a])
    return _div(a, b)


def _mod(a: Value, b: Value) -> object:
    return fmod(a, b) if _num(a) and _num(b) else _undefined(a, "%", b)  # type: ignore[arg-type]


def _pow(a: Value, b: Value) -> object:
    return power(a, b) if _num(a) and _num(b) else _undefined(a, "^", b)  # type: ignore[arg-type]


def _comparison(op: str) -> Callable[[Value, Value], object]:
    return lambda a, b: _less(a, b, op)


APPLY: dict[str, Callable[[Value, Value], object]] = {
    "+": _add, "-": _sub, "*": _mul_fast, "/": _div_fast, "%": _mod, "^": _pow,
    "<": _comparison("<"), "<=": _comparison("<="), ">": _comparison(">"), ">=": _comparison(">="),
    "==": equals, "!=": lambda a, b: not equals(a, b),
}
"""`a op b` for each operator but && and ||: the value, or an `Undefined` carrying OpenSCAD's reason."""

Undefined = _Undefined


def negate(a: Value) -> object:
    """`-a`: the value, or an `Undefined` with OpenSCAD's reason."""
    if type(a) is float:
        return -a
    if type(a) is tuple and all_floats(a):
        return tuple([-x for x in a])
    return _negate(a)


def binary(op: str, a: Value, b: Value, warn: Warn, log: Warn | None = None) -> Value:
    """`a op b` for op in + - * / % ^ < <= > >= == != && || with OpenSCAD's warnings.

    `warn` places a warning at the operator; `log` writes one OpenSCAD logs without a place.
    """
    result = _apply(op, a, b)
    if isinstance(result, _Undefined):
        for message in result.logged:
            (log or warn)(message)
        warn(result.reason)
        return UNDEF
    return result  # type: ignore[return-value]


def _negate(a: Value) -> object:
    if _num(a):
        return -a  # type: ignore[operator]
    if isinstance(a, tuple):
        return tuple(_clean(_negate(x)) for x in a)
    return _Undefined(f"undefined operation (-{type_name(a)})")


def unary(op: str, a: Value, warn: Warn) -> Value:
    """`-a` (numbers and vectors, elementwise) or `!a` (truthiness)."""
    if op == "!":
        return not is_true(a)
    if op == "+":
        return a
    if op != "-":
        raise ValueError(f"unknown unary operator {op!r}")
    result = _negate(a)
    if isinstance(result, _Undefined):
        warn(result.reason)
        return UNDEF
    return result  # type: ignore[return-value]
