"""Colour specifications as OpenSCAD reads them: SVG names, hex strings, RGB(A) vectors."""

from __future__ import annotations

from collections.abc import Sequence

from solidgen.errors import InvalidArgument

RGBA = tuple[float, float, float, float]


def _named(name: str) -> RGBA | None:
    from PIL import ImageColor

    if name == "transparent":
        return (0.0, 0.0, 0.0, 0.0)
    hexcode = ImageColor.colormap.get(name)
    if not isinstance(hexcode, str):
        return None
    return _hex(hexcode)


def _hex(text: str) -> RGBA | None:
    digits = text[1:]
    if len(digits) in (3, 4):
        digits = "".join(c * 2 for c in digits)
    if len(digits) not in (6, 8):
        return None
    try:
        values = [int(digits[i:i + 2], 16) / 255.0 for i in range(0, len(digits), 2)]
    except ValueError:
        return None
    if len(values) == 3:
        values.append(1.0)
    return tuple(values)  # type: ignore[return-value]


def parse_color(c: str | Sequence[float], alpha: float | None = None) -> RGBA:
    """RGBA in [0, 1] from a name ("red"), hex ("#f00", "#ff000080") or a 3/4-vector.

    Raises:
        InvalidArgument: for an unknown name or a malformed value.
    """
    if isinstance(c, str):
        text = c.strip().lower()
        rgba = _hex(text) if text.startswith("#") else _named(text)
        if rgba is None:
            raise InvalidArgument(f'Unable to parse color "{c}"')
    else:
        values = [float(x) for x in c]
        if len(values) == 3:
            values.append(1.0)
        if len(values) != 4:
            raise InvalidArgument(f"a colour vector has 3 or 4 numbers, got {len(values)}")
        rgba = tuple(min(max(v, 0.0), 1.0) for v in values)  # type: ignore[assignment]
    if alpha is not None:
        rgba = (rgba[0], rgba[1], rgba[2], float(alpha))
    return rgba
