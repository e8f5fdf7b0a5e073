"""OpenSCAD 2021.01's numeric builtins: abs ... pow, trig in degrees with its exact angles.

Each takes a `Call` and returns a value; bad arguments give undef and
OpenSCAD's warning ("sqrt() parameter could not be converted").
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

from solidgen.geom.tessellation import cos_degrees, sin_degrees
from solidgen.scad.operators import power
from solidgen.scad.values import UNDEF, Value

if TYPE_CHECKING:
    from solidgen.scad.functions import Call

_RAD2DEG = 180.0 / math.pi
_DEG2RAD = math.pi / 180.0


def _is_num(v: Value) -> bool:
    return isinstance(v, float) and not isinstance(v, bool)


_SQRT1_3 = 0.57735026918962573106  # OpenSCAD's M_SQRT1_3, one ulp below 1/sqrt(3)


def tan_degrees(x: float) -> float:
    """tan of an angle in degrees, exact at 0, 30, 45, 60 and 90 (inf) as OpenSCAD's."""
    if not math.isfinite(x):
        return math.nan
    cycles = math.floor(x / 180.0)
    x -= 180.0 * cycles
    odd = cycles % 2 == 1
    oppose = x > 90.0
    if oppose:
        x = 180.0 - x
    if x == 0.0:
        y = -0.0 if odd else 0.0
    elif x == 30.0:
        y = _SQRT1_3
    elif x == 45.0:
        y = 1.0
    elif x == 60.0:
        y = math.sqrt(3.0)
    elif x == 90.0:
        y = -math.inf if odd else math.inf
    else:
        y = math.tan(x * _DEG2RAD)
    return -y if oppose else y


def _snapped(degs: float, exact: Callable[[float], float], x: float) -> float:
    """OpenSCAD's inverse trig: a whole number of degrees when the forward function gives x back."""
    whole = round_half_away(degs)
    return whole if exact(whole) == x else degs


def _asin_degrees(x: float) -> float:
    return _snapped(math.asin(x) * _RAD2DEG, sin_degrees, x) if -1.0 <= x <= 1.0 else math.nan


def _acos_degrees(x: float) -> float:
    return _snapped(math.acos(x) * _RAD2DEG, cos_degrees, x) if -1.0 <= x <= 1.0 else math.nan


def _atan_degrees(x: float) -> float:
    return _snapped(math.atan(x) * _RAD2DEG, tan_degrees, x) if not math.isnan(x) else x


def _atan2_degrees(y: float, x: float) -> float:
    degs = math.atan2(y, x) * _RAD2DEG
    whole = round_half_away(degs)
    return whole if abs(degs - whole) < 3.0e-14 else degs


def _sign(x: float) -> float:
    return -1.0 if x < 0 else (1.0 if x > 0 else 0.0)


def round_half_away(x: float) -> float:
    """C's round(): halves away from zero, exact for every double."""
    if not math.isfinite(x):
        return x
    a = abs(x)
    r = math.floor(a)
    if a - r >= 0.5:
        r += 1.0
    return math.copysign(r, x)


def _guard(f: Callable[[float], float], overflow: float = math.inf) -> Callable[[float], float]:
    """Python's math raising where C returns nan or inf."""
    def g(x: float) -> float:
        try:
            return f(x)
        except OverflowError:
            return overflow
        except ValueError:
            return math.nan
    return g


def _ln(x: float) -> float:
    if x > 0.0:
        return math.log(x)  # log(inf) is inf
    return -math.inf if x == 0.0 else math.nan  # below 0 and nan: nan


def _floor(x: float) -> float:
    return float(math.floor(x)) if math.isfinite(x) else x


def _ceil(x: float) -> float:
    return float(math.ceil(x)) if math.isfinite(x) else x


def _exp(x: float) -> float:
    try:
        return math.exp(x)
    except OverflowError:
        return math.inf


_UNARY: dict[str, Callable[[float], float]] = {
    "abs": abs, "sign": _sign, "sin": sin_degrees, "cos": cos_degrees, "tan": tan_degrees,
    "asin": _asin_degrees, "acos": _acos_degrees, "atan": _atan_degrees,
    "floor": _floor, "ceil": _ceil, "round": round_half_away, "ln": _ln, "exp": _exp,
    "sqrt": lambda x: math.sqrt(x) if x >= 0 else math.nan,
}


def _unary(name: str, f: Callable[[float], float]) -> Callable[[Call], Value]:
    def builtin(call: Call) -> Value:
        args = call.all_args()
        if len(args) != 1:
            call.argcount_warning(name)
            return UNDEF
        if not _is_num(args[0]):
            call.convert_warning(name)
            return UNDEF
        return float(f(args[0]))
    builtin.__name__ = name
    builtin.__doc__ = f"`{name}(x)` of a number."
    return builtin


def _binary(name: str, f: Callable[[float, float], float]) -> Callable[[Call], Value]:
    def builtin(call: Call) -> Value:
        args = call.all_args()
        if len(args) != 2:
            call.argcount_warning(name)
            return UNDEF
        if not (_is_num(args[0]) and _is_num(args[1])):
            call.convert_warning(name)
            return UNDEF
        return float(f(args[0], args[1]))
    builtin.__name__ = name
    builtin.__doc__ = f"`{name}(a, b)` of two numbers."
    return builtin


def log(call: Call) -> Value:
    """`log(x)` is log(x)/log(10) and `log(b, x)` is log(x)/log(b), as OpenSCAD divides."""
    args = call.all_args()
    if len(args) not in (1, 2):
        call.argcount_warning("log")
        return UNDEF
    if not all(_is_num(a) for a in args):
        call.convert_warning("log")
        return UNDEF
    base, x = (10.0, args[0]) if len(args) == 1 else (args[0], args[1])
    num, den = _ln(x), _ln(base)
    try:
        return num / den
    except ZeroDivisionError:
        return math.nan if num == 0 or math.isnan(num) else math.copysign(math.inf, num) * math.copysign(1.0, den)


MATH_FUNCTIONS: dict[str, Callable[[Call], Value]] = {
    **{name: _unary(name, f) for name, f in _UNARY.items()},
    "atan2": _binary("atan2", _atan2_degrees),
    "pow": _binary("pow", power),
    "log": log,
}
