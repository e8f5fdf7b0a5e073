"""SVG export of a Shape, as OpenSCAD writes it: one even-odd <path>, y flipped upright, sizes in mm."""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

import numpy as np

from solidgen.geom.shape import Shape
from solidgen.io.text import format_rows


def encode(shape: Shape, *, fill: str = "lightgray", stroke: str = "black", stroke_width: float = 0.5) -> bytes:
    """The shape as an SVG document whose user unit is one millimetre.

    Every outline and hole is one subpath ("M x,y L ... Z") of a single path
    filled by the even-odd rule; y is negated, since SVG's y axis points down.
    """
    polygons = shape.polygons()
    (x0, y0), (x1, y1) = shape.bounds()
    width, height = _num(x1 - x0), _num(y1 - y0)
    head = ('<?xml version="1.0" standalone="no"?>\n'
            '<!DOCTYPE svg PUBLIC "-//W3C//DTD SVG 1.1//EN"\n'
            ' "http://www.w3.org/Graphics/SVG/1.1/DTD/svg11.dtd">\n'
            f'<svg width="{width}mm" height="{height}mm" viewBox="{_num(x0)} {_num(-y1)} {width} {height}" '
            'xmlns="http://www.w3.org/2000/svg" version="1.1">\n'
            "<title>solidgen model</title>\n")
    if not polygons:
        return (head + "</svg>\n").encode("utf-8")
    subpaths = []
    for polygon in polygons:
        # +0.0 turns -0.0 into 0.0, so no "-0" appears in the text.
        points = np.column_stack([polygon[:, 0], -polygon[:, 1]]) + 0.0
        subpaths.append("M " + format_rows("%.10g,%.10g L ", points)[:-3] + " Z\n")
    path = (f'<path d="\n{"".join(subpaths)}" fill-rule="evenodd" fill={quoteattr(fill)} '
            f'stroke={quoteattr(stroke)} stroke-width="{_num(stroke_width)}"/>\n')
    return (head + path + "</svg>\n").encode("utf-8")


def _num(value: float) -> str:
    return "%.10g" % (float(value) + 0.0)
