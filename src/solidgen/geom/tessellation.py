"""OpenSCAD's tessellation rules: fragment counts from $fn/$fa/$fs and exact-degree trig.

These reproduce OpenSCAD 2021.01 (calc.cc, degree_trig.cc, primitives.cc) so a
circle, cylinder or sphere here has the same vertices as OpenSCAD's.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np

# OpenSCAD's GRID_FINE: radii below it count as zero.
GRID_FINE = 0.00000095367431640625

_SQRT3_4 = math.sqrt(3.0) / 2.0  # sin(60)


# More segments than this for one circle is refused (OpenSCAD runs out of memory or aborts).
MAX_FRAGMENTS = 1_000_000


def _c_div(a: float, b: float) -> float:
    """a / b as C computes doubles: x/0 is +-inf (nan for 0/0 or nan), never ZeroDivisionError."""
    if b != 0 or math.isnan(b):
        return a / b
    if a == 0 or math.isnan(a):
        return math.nan
    return math.copysign(math.inf, a) * math.copysign(1.0, b)


def _fmin(a: float, b: float) -> float:
    """C's fmin: a nan operand is ignored."""
    return b if math.isnan(a) else a if math.isnan(b) else min(a, b)


def _fmax(a: float, b: float) -> float:
    """C's fmax: a nan operand is ignored."""
    return b if math.isnan(a) else a if math.isnan(b) else max(a, b)


def _checked_fragments(n: float, fn: float, fs: float, fa: float) -> int:
    if n > MAX_FRAGMENTS:
        from solidgen.errors import InvalidArgument

        raise InvalidArgument(f"$fn={fn:g}, $fs={fs:g}, $fa={fa:g} ask for {n:g} segments of a circle; "
                              f"at most {MAX_FRAGMENTS} are made (use a smaller $fn, or $fa/$fs)")
    return int(n)


def get_fragments_from_r(r: float, fn: float = 0, fs: float = 2, fa: float = 12) -> int:
    """Number of segments OpenSCAD uses for a full circle of radius `r`.

    Computed in C's double arithmetic as calc.cc does ($fa=0 or $fs=0 divide to infinity,
    fmin/fmax pass over nan). A count OpenSCAD cannot make either (over MAX_FRAGMENTS, or
    infinite) raises InvalidArgument.
    """
    if r < GRID_FINE or math.isinf(fn) or math.isnan(fn):
        return 3
    if fn > 0.0:
        return _checked_fragments(fn, fn, fs, fa) if fn >= 3 else 3
    n = _fmax(_fmin(_c_div(360.0, fa), _c_div(r * 2 * math.pi, fs)), 5)
    return _checked_fragments(math.ceil(n) if math.isfinite(n) else n, fn, fs, fa)


def _helix_arc_length(r_sqr: float, height: float, twist: float) -> float:
    """Length of the helix a vertex at radius^2 `r_sqr` follows over `twist` degrees (calc.cc)."""
    turn = twist * (math.pi / 180.0)
    pitch = height / turn
    return turn * math.sqrt(r_sqr + pitch * pitch)


def _min_twist_slices(twist: float) -> int:
    # 180 degrees per slice is always non-manifold: at least 3 slices per full turn.
    return max(int(math.ceil(twist / 120.0)), 1)


def get_helix_slices(r_sqr: float, h: float, twist: float,
                     fn: float = 0, fs: float = 2, fa: float = 12) -> int:
    """Slices OpenSCAD uses for a twisted linear_extrude of a shape of max radius^2 `r_sqr`."""
    twist = abs(twist)
    min_slices = _min_twist_slices(twist)
    if math.sqrt(r_sqr) < GRID_FINE or math.isinf(fn) or math.isnan(fn):
        return min_slices
    if fn > 0.0:
        return max(int(math.ceil(twist / 360.0 * fn)), min_slices)
    fa_slices = int(math.ceil(twist / fa))
    fs_slices = int(math.ceil(_helix_arc_length(r_sqr, h, twist) / fs))
    return max(min(fa_slices, fs_slices), min_slices)


def _archimedes_length(a: float, theta: float) -> float:
    return 0.5 * a * (theta * math.sqrt(1 + theta * theta) + math.asinh(theta))


def get_conical_helix_slices(r_sqr: float, h: float, twist: float, scale: float,
                             fn: float = 0, fs: float = 2, fa: float = 12) -> int:
    """Slices for a twisted linear_extrude with a uniform scale other than 1 (calc.cc).

    A vertex follows a conical helix: its XY path is a piece of an Archimedes
    spiral, whose length with the height as the other leg gives the $fs limit.
    """
    twist = abs(twist)
    r = math.sqrt(r_sqr)
    min_slices = _min_twist_slices(twist)
    if r < GRID_FINE or math.isinf(fn) or math.isnan(fn):
        return min_slices
    if fn > 0.0:
        return max(int(math.ceil(twist * fn / 360)), min_slices)
    rads = twist * (math.pi / 180.0)
    # Extend the cone to its apex: the spiral runs from angle_start to angle_end there.
    angle_end = rads * scale / (scale - 1) if scale > 1 else rads / (1 - scale)
    angle_start = angle_end - rads
    a = r / angle_end
    spiral = _archimedes_length(a, angle_end) - _archimedes_length(a, angle_start)
    total = math.sqrt(spiral * spiral + h * h)
    fs_slices = int(math.ceil(total / fs))
    fa_slices = int(math.ceil(twist / fa))
    return max(min(fa_slices, fs_slices), min_slices)


def get_diagonal_slices(delta_sqr: float, h: float, fn: float = 0, fs: float = 2) -> int:
    """Slices for an untwisted linear_extrude with a non-uniform scale (calc.cc).

    `delta_sqr` is the largest squared XY move of a vertex from bottom to top;
    $fn is the slice count itself, else the longest slanted path over $fs.
    """
    if math.sqrt(delta_sqr) < GRID_FINE or math.isinf(fn) or math.isnan(fn):
        return 1
    if fn > 0.0:
        return max(int(fn), 1)
    return max(int(math.ceil(math.sqrt(delta_sqr + h * h) / fs)), 1)


_DEG2RAD = math.pi / 180.0  # OpenSCAD's M_DEG2RAD (the same double)


def _deg2rad(x: float) -> float:
    # One multiplication by the constant, as OpenSCAD 2021.01's deg2rad: x * pi / 180 would
    # round twice and differ in the last bit (sin(12) is one such angle).
    return x * _DEG2RAD


# Beyond this, an angle has no fractional degrees left (26 + 26 bits of mantissa): NaN.
_TRIG_HUGE_VAL = float(1 << 26) * 360.0 * float(1 << 26)


def _reduce(x: float) -> float:
    """An angle in degrees brought into [0, 360) as OpenSCAD does (x - 360*floor(x/360))."""
    if 0.0 <= x < 360.0:
        return x
    return x - 360.0 * math.floor(x / 360.0)


def sin_degrees(x: float) -> float:
    """sin of an angle in degrees, exact at multiples of 30 and 45 degrees (OpenSCAD's rule)."""
    if not -_TRIG_HUGE_VAL < x < _TRIG_HUGE_VAL:
        return math.nan
    x = _reduce(x)
    oppose = x >= 180.0
    if oppose:
        x -= 180.0
    if x > 90.0:
        x = 180.0 - x
    if x < 45.0:
        y = 0.5 if x == 30.0 else math.sin(_deg2rad(x))
    elif x == 45.0:
        y = math.sqrt(0.5)
    elif x == 60.0:
        y = _SQRT3_4
    else:
        y = math.cos(_deg2rad(90.0 - x))
    return -y if oppose else y


def cos_degrees(x: float) -> float:
    """cos of an angle in degrees, exact at multiples of 30 and 45 degrees (OpenSCAD's rule)."""
    if not -_TRIG_HUGE_VAL < x < _TRIG_HUGE_VAL:
        return math.nan
    x = _reduce(x)
    oppose = x >= 180.0
    if oppose:
        x -= 180.0
    if x > 90.0:
        x = 180.0 - x
        oppose = not oppose
    if x > 45.0:
        y = 0.5 if x == 60.0 else math.sin(_deg2rad(90.0 - x))
    elif x == 45.0:
        y = math.sqrt(0.5)
    elif x == 30.0:
        y = _SQRT3_4
    else:
        y = math.cos(_deg2rad(x))
    return -y if oppose else y


def circle_points(r: float, fragments: int) -> np.ndarray:
    """The `fragments` points of an OpenSCAD circle of radius `r`, starting on +X, CCW."""
    import numpy as np  # here: the degree trig above serves .scad functions, which need no numpy

    phis = [360.0 * i / fragments for i in range(fragments)]
    return np.array([[r * cos_degrees(p), r * sin_degrees(p)] for p in phis], dtype=np.float64)


def sphere_rings(r: float, fragments: int) -> list[tuple[float, float]]:
    """(ring radius, z) of each ring of an OpenSCAD sphere, from the top down."""
    rings = (fragments + 1) // 2
    out = []
    for i in range(rings):
        phi = 180.0 * (i + 0.5) / rings
        out.append((r * sin_degrees(phi), r * cos_degrees(phi)))
    return out
