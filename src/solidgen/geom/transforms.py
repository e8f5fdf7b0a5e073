"""4x4 affine matrices for OpenSCAD's transforms, exact at multiples of 30 and 45 degrees."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from solidgen.geom.tessellation import cos_degrees, sin_degrees


def rotation_euler(a: Sequence[float]) -> np.ndarray:
    """OpenSCAD's rotate([x, y, z]): about X, then Y, then Z (degrees)."""
    a = list(a) + [0.0] * (3 - len(a))
    sx, cx = sin_degrees(a[0]), cos_degrees(a[0])
    sy, cy = sin_degrees(a[1]), cos_degrees(a[1])
    sz, cz = sin_degrees(a[2]), cos_degrees(a[2])
    r = np.array([
        [cy * cz, cz * sx * sy - cx * sz, cx * cz * sy + sx * sz],
        [cy * sz, cx * cz + sx * sy * sz, -cz * sx + cx * sy * sz],
        [-sy, cy * sx, cx * cy],
    ])
    m = np.eye(4)
    # OpenSCAD applies it as identity * r (Eigen's rotate): a NaN angle spreads to every row, as there
    m[:3, :3] = (np.eye(3)[:, :, None] * r[None, :, :]).sum(axis=1)
    return m


def rotation_axis(angle: float, axis: Sequence[float]) -> np.ndarray:
    """OpenSCAD's rotate(a, v): `angle` degrees about `axis` (right-handed); a zero axis is no turn.

    OpenSCAD's angle_axis_degrees: the axis is not normalized first but divided by
    its squared length where it can be, so rotate(120, [1, 1, 1]) is an exact permutation.
    """
    v = np.asarray(list(axis) + [0.0] * (3 - len(axis)), dtype=np.float64)[:3]
    m = np.eye(4)
    sq = float(v @ v)
    if sq == 0 or not np.isfinite(sq):
        return m
    s, c = sin_degrees(angle), cos_degrees(angle)
    cv = v * ((1 - c) / sq)
    us = (v / np.sqrt(sq)) * s
    x, y, z = v
    m[:3, :3] = [
        [cv[0] * x + c, cv[1] * x - us[2], cv[2] * x + us[1]],
        [cv[0] * y + us[2], cv[1] * y + c, cv[2] * y - us[0]],
        [cv[0] * z - us[1], cv[1] * z + us[0], cv[2] * z + c],
    ]
    return m


def mirroring(normal: Sequence[float]) -> np.ndarray:
    """Reflection through the plane through the origin with this normal; zero normal is identity."""
    n = np.asarray(list(normal) + [0.0] * (3 - len(normal)), dtype=np.float64)[:3]
    m = np.eye(4)
    sq = float(n @ n)
    if sq > 0:
        m[:3, :3] -= 2.0 * np.outer(n, n) / sq
    return m


def normalize_matrix(matrix: Sequence[Sequence[float]]) -> np.ndarray:
    """A 4x4 from OpenSCAD's multmatrix argument (3x3, 3x4 or 4x4; missing rows from identity).

    A bottom-right element other than 0 or 1 divides the matrix, as OpenSCAD does;
    the bottom row is otherwise kept only for the dump: geometry uses the affine part.
    """
    m = np.eye(4)
    rows = [list(r) for r in matrix][:4]
    for i, row in enumerate(rows):
        for j, x in enumerate(row[:4]):
            m[i, j] = float(x)
    w = m[3, 3]
    if w != 0 and w != 1:
        m /= w
    return m
