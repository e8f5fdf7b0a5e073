"""DXF export of a Shape: ASCII DXF R12, one closed POLYLINE (with VERTEX entities) per outline.

Laid out as OpenSCAD's export: an empty BLOCKS section (some importers need
it), the ENTITIES on layer 0, then EOF; units are millimetres by convention.
"""

from __future__ import annotations

from solidgen.geom.shape import Shape
from solidgen.io.text import format_rows

_HEADER = "  0\nSECTION\n  2\nHEADER\n  9\n$ACADVER\n  1\nAC1009\n  0\nENDSEC\n"
_BLOCKS = "  0\nSECTION\n  2\nBLOCKS\n  0\nENDSEC\n"
# 66=1: vertices follow; 70=1: closed; 10/20/30 is the (dummy) polyline origin R12 requires.
_POLYLINE = "  0\nPOLYLINE\n  8\n0\n 66\n1\n 10\n0.0\n 20\n0.0\n 30\n0.0\n 70\n1\n"
_VERTEX = "  0\nVERTEX\n  8\n0\n 10\n%.10g\n 20\n%.10g\n 30\n0.0\n"
_SEQEND = "  0\nSEQEND\n  8\n0\n"


def encode(shape: Shape) -> bytes:
    """The shape's outlines (CCW) and holes (CW) as closed polylines in an R12 DXF."""
    # +0.0 turns -0.0 into 0.0, so no "-0" appears in the text.
    entities = "".join(_POLYLINE + format_rows(_VERTEX, p + 0.0) + _SEQEND for p in shape.polygons())
    text = (_HEADER + _BLOCKS + "  0\nSECTION\n  2\nENTITIES\n" + entities + "  0\nENDSEC\n  0\nEOF\n")
    return text.encode("ascii")
