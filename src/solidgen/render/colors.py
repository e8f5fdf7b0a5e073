"""Colours for pictures: OpenSCAD's Cornfield scheme and parsing of user colours."""

from __future__ import annotations

import re
from collections.abc import Sequence

import numpy as np

from solidgen.errors import InvalidArgument

# OpenSCAD's "Cornfield" colour scheme, the default of its viewer.
FACE = (249 / 255, 215 / 255, 44 / 255)        # #f9d72c
BACKGROUND = (255 / 255, 255 / 255, 229 / 255)  # #ffffe5
# OpenSCAD shows back faces (inside-out or open meshes) in #00bf99; a darker tone of it reads better.
BACK_FACE = (0.0, 0.52, 0.42)
AXIS_X = (0.86, 0.12, 0.12)
AXIS_Y = (0.10, 0.62, 0.16)
AXIS_Z = (0.12, 0.24, 0.90)

ColorLike = str | Sequence[float]

_HEX = re.compile(r"#?([0-9a-fA-F]{6}|[0-9a-fA-F]{8})")


def parse_color(value: ColorLike, *, what: str = "color") -> np.ndarray:
    """An RGB float array in [0, 1] from (r, g, b[, a]) floats in [0, 1] or '#rrggbb[aa]'.

    Alpha, when given, is accepted and dropped: pictures are opaque.

    Raises:
        InvalidArgument: if `value` is neither form.
    """
    if isinstance(value, str):
        match = _HEX.fullmatch(value.strip())
        if match is None:
            raise InvalidArgument(f"{what} {value!r} is not a hex colour like '#f9d72c'")
        digits = match.group(1)
        return np.array([int(digits[i:i + 2], 16) / 255 for i in (0, 2, 4)])
    try:
        rgb = np.asarray(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise InvalidArgument(f"{what} must be (r, g, b) or (r, g, b, a) in [0, 1], got {value!r}") from None
    if len(rgb) not in (3, 4) or not np.all(np.isfinite(rgb)) or rgb.min() < 0 or rgb.max() > 1:
        raise InvalidArgument(f"{what} must be (r, g, b) or (r, g, b, a) in [0, 1], got {value!r}")
    return rgb[:3]
