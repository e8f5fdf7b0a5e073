"""DXF export of a Shape as OpenSCAD 2021.01 writes it: R12, one LINE entity per outline edge.

Laid out as OpenSCAD's export: an empty BLOCKS section (some importers need
it), the ENTITIES on layer 0, then EOF; units are millimetres by convention.
LINE is what every DXF reader takes (OpenSCAD's own importer skips POLYLINE).
"""

from __future__ import annotations

import numpy as np

from solidgen.geom.shape import Shape
from solidgen.io.text import format_rows

_BLOCKS = "  0\nSECTION\n  2\nBLOCKS\n  0\nENDSEC\n"
_LINE = "  0\nLINE\n  8\n0\n 10\n%.10g\n 20\n%.10g\n 11\n%.10g\n 21\n%.10g\n"


def encode(shape: Shape) -> bytes:
    """The shape's outlines (CCW) and holes (CW) as closed chains of LINEs."""
    # +0.0 turns -0.0 into 0.0, so no "-0" appears in the text.
    edges = [np.hstack([p, np.roll(p, -1, axis=0)]) + 0.0 for p in shape.polygons()]
    entities = "".join(format_rows(_LINE, e) for e in edges)
    text = _BLOCKS + "  0\nSECTION\n  2\nENTITIES\n" + entities + "  0\nENDSEC\n  0\nEOF\n"
    return text.encode("ascii")
