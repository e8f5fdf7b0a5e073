"""OpenSCAD's tessellation rules: fragment counts from $fn/$fa/$fs and exact-degree trig.

These reproduce OpenSCAD 2021.01 (calc.cc, degree_trig.cc, primitives.cc) so a
circle, cylinder or sphere here has the same vertices as OpenSCAD's.
"""

from __future__ import annotations

import math

import numpy as np

# OpenSCAD's GRID_FINE: radii below it count as zero.
GRID_FINE = 0.00000095367431640625

_SQRT3_4 = math.sqrt(3.0) / 2.0  # sin(60)


def get_fragments_from_r(r: float, fn: float = 0, fs: float = 2, fa: float = 12) -> int:
    """Number of segments OpenSCAD uses for a full circle of radius `r`."""
    if r < GRID_FINE or math.isinf(fn) or math.isnan(fn):
        return 3
    if fn > 0.0:
        return int(fn) if fn >= 3 else 3
    return int(math.ceil(max(min(360.0 / fa, r * 2 * math.pi / fs), 5)))


def get_helix_slices(r_sqr: float, h: float, twist: float,
                     fn: float = 0, fs: float = 2, fa: float = 12) -> int:
    """Slices OpenSCAD uses for a twisted linear_extrude of a shape of max radius^2 `r_sqr`."""
    twist = abs(twist)
    # At least 3 slices per full turn: 180 degrees per slice is always non-manifold.
    min_slices = max(int(math.ceil(twist / 120.0)), 1)
    if math.sqrt(r_sqr) < GRID_FINE or math.isinf(fn) or math.isnan(fn):
        return min_slices
    if fn > 0.0:
        return max(int(math.ceil(twist / 360.0 * fn)), min_slices)
    fa_slices = int(math.ceil(twist / fa))
    arc = math.sqrt(r_sqr) * math.radians(twist)
    fs_slices = int(math.ceil(math.sqrt(arc * arc + h * h) / fs))
    return max(min(fa_slices, fs_slices), min_slices)


def _deg2rad(x: float) -> float:
    # Multiply before dividing, as OpenSCAD's deg2rad does, so results agree to the last bit.
    return x * math.pi / 180.0


def _reduce(x: float) -> float:
    """Reduce an angle in degrees to [0, 360) the way OpenSCAD does before exact lookups."""
    if 0.0 <= x < 360.0:
        return x
    x = math.fmod(x, 360.0)
    if x < 0.0:
        x += 360.0
        if x >= 360.0:
            x -= 360.0
    return x


def sin_degrees(x: float) -> float:
    """sin of an angle in degrees, exact at multiples of 30 and 45 degrees (OpenSCAD's rule)."""
    if not math.isfinite(x):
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
    if not math.isfinite(x):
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
