"""OpenSCAD's text(): one line shaped by HarfBuzz, glyph outlines from FreeType, as a Shape.

Reproduces OpenSCAD 2021.01's FreetypeRenderer (Liberation Sans by default); the scale
factors below were measured against that binary (tests/geom/test_text.py holds the figures).
"""

from __future__ import annotations

import functools
import math
import struct
from collections.abc import Generator, Iterator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from solidgen.errors import InvalidArgument, MissingDependency
from solidgen.geom.fonts import FontFile, find_font
from solidgen.geom.shape import Shape
from solidgen.geom.tessellation import get_fragments_from_r

# OpenSCAD renders every glyph at one FreeType size, a 100000/64 pt face at 100 dpi (2170 px
# per em), hinted, and scales by `size`: an outline point in 26.6 units is x * size / 100000.
FACE_CHAR_SIZE = 100000
FACE_DPI = 100
# HarfBuzz's advances and the grid-fitted box that halign/valign use come in the same 26.6
# units but are divided by 1024 * 100, not by 100000: glyphs sit 2.3 % closer than their
# outlines' scale would put them. The measured constants of OpenSCAD 2021.01 (see tests).
METRIC_DIVISOR = 102400
# HarfBuzz's exact ppem in 26.6 units per em (FreeType's ppem is rounded to whole pixels).
_EXACT_PPEM_26_6 = FACE_CHAR_SIZE * FACE_DPI / 72

HALIGNS = ("left", "center", "right")
VALIGNS = ("top", "center", "baseline", "bottom")
DIRECTIONS = ("ltr", "rtl", "ttb", "btt")

# OpenSCAD passes script names ("latin") to HarfBuzz; the HarfBuzz it was built with shaped
# them as their ISO 15924 scripts (ligatures on), which today's HarfBuzz only does for the tag.
_SCRIPT_TAGS = {"latin": "Latn", "greek": "Grek", "cyrillic": "Cyrl", "arabic": "Arab",
                "hebrew": "Hebr", "armenian": "Armn", "georgian": "Geor", "thai": "Thai",
                "devanagari": "Deva", "han": "Hani", "hangul": "Hang", "hiragana": "Hira",
                "katakana": "Kana", "common": "Zyyy"}

_ON_CURVE = 1
_CUBIC = 2


@dataclass(frozen=True)
class PlacedGlyph:
    """A glyph id and its origin on the line, in font units (advances already times `spacing`)."""

    glyph: int
    x: float
    y: float


def text_segments(size: float, fn: float = 0, fa: float = 12, fs: float = 2) -> int:
    """Line segments per Bezier curve: OpenSCAD's max(floor(fragments(size) / 8 + 1), 2)."""
    return max(math.floor(get_fragments_from_r(size, fn, fs, fa) / 8.0 + 1.0), 2)


def text(text: str, *, size: float = 10, font: str | None = None, halign: str = "left",
         valign: str = "baseline", spacing: float = 1, direction: str = "ltr",
         language: str = "en", script: str = "latin",
         fn: float = 0, fa: float = 12, fs: float = 2) -> Shape:
    """The outline of one line of `text` as a Shape, the same region OpenSCAD's text() makes.

    `size` is roughly the ascent of capitals; curves are flattened into
    max(floor(fragments(size) / 8 + 1), 2) segments each, from $fn/$fa/$fs.

    Raises:
        InvalidArgument: if `size` is not positive or an alignment or direction is unknown.
        MissingDependency: if freetype-py or uharfbuzz is not installed.

    Warns:
        GeometryWarning: when `font` is not installed, naming the font used instead.
    """
    _check(size, halign, valign, direction)
    freetype, hb = _imports()
    found = find_font(font)
    if not text:
        return Shape.empty()
    face = _ft_face(found.path, found.index)
    glyphs = _shape(found, text, direction, language, script, hb)
    if direction in ("ttb", "btt") and not face.has_vertical:
        glyphs = [_vertical_metrics(face, found, g, freetype) for g in glyphs]
    # font units -> output units for HarfBuzz positions
    metric = _EXACT_PPEM_26_6 / face.units_per_EM * size / METRIC_DIVISOR
    segments = text_segments(size, fn, fa, fs)
    boxes = [_grid_box(_hinted_outline(found.path, found.index, g.glyph), size) for g in glyphs]
    advances = [(g.x_advance * spacing * metric, g.y_advance * spacing * metric) for g in glyphs]
    placed = list(_spaced(glyphs, spacing))
    dx, dy = _alignment(advances, boxes, halign, valign, direction)
    contours: list[np.ndarray] = []
    for g in placed:
        origin = np.array([dx + g.x * metric, dy + g.y * metric])
        for contour in _glyph_contours(found.path, found.index, g.glyph, segments):
            contours.append(origin + contour * (size / FACE_CHAR_SIZE))
    return Shape.from_polygons(contours, fill_rule="non_zero")


def _check(size: float, halign: str, valign: str, direction: str) -> None:
    if not (isinstance(size, (int, float)) and math.isfinite(size) and size > 0):
        raise InvalidArgument(f"text(): size must be a positive number, got {size!r}")
    for name, value, allowed in (("halign", halign, HALIGNS), ("valign", valign, VALIGNS),
                                 ("direction", direction, DIRECTIONS)):
        if value not in allowed:
            raise InvalidArgument(f"text(): {name} must be one of {', '.join(allowed)}; got {value!r}")


def _imports() -> tuple[Any, Any]:
    try:
        import freetype
        import uharfbuzz
    except ImportError as exc:
        raise MissingDependency("text() needs FreeType and HarfBuzz: "
                                "pip install freetype-py uharfbuzz") from exc
    return freetype, uharfbuzz


@functools.lru_cache(maxsize=32)
def _ft_face(path: str, index: int) -> Any:  # a freetype.Face (optional import)
    import freetype

    # One face per file, shared: glyph loads reuse its slot, so text() is not thread-safe.
    face = freetype.Face(path, index)
    face.set_char_size(0, FACE_CHAR_SIZE, FACE_DPI, FACE_DPI)
    return face


@functools.lru_cache(maxsize=32)
def _hb_font(path: str, index: int) -> Any:  # a uharfbuzz.Font (optional import)
    import uharfbuzz as hb

    with open(path, "rb") as fh:
        face = hb.Face(hb.Blob(fh.read()), index)
    font = hb.Font(face)
    font.scale = (face.upem, face.upem)  # positions in font units
    return font


@dataclass(frozen=True)
class _Shaped:
    """One glyph as HarfBuzz placed it, in font units."""

    glyph: int
    x_offset: float
    y_offset: float
    x_advance: float
    y_advance: float


def _shape(found: FontFile, text: str, direction: str, language: str, script: str,
           hb: Any) -> list[_Shaped]:
    """HarfBuzz's glyphs for `text`, in visual order, with offsets and advances in font units."""
    font = _hb_font(found.path, found.index)
    buf = hb.Buffer()
    buf.add_str(text)
    buf.direction = direction
    buf.language = language
    buf.script = _SCRIPT_TAGS.get(script.lower(), script)
    hb.shape(font, buf, {})
    return [_Shaped(i.codepoint, p.x_offset, p.y_offset, p.x_advance, p.y_advance)
            for i, p in zip(buf.glyph_infos, buf.glyph_positions)]


def _vertical_metrics(face: Any, found: FontFile, g: _Shaped, freetype: Any) -> _Shaped:
    """Vertical placement as FreeType makes it up for a font without vmtx (what hb_ft uses).

    The advance is the OS/2 typo ascender minus descender; the glyph is centred on it
    horizontally by half its horizontal advance and vertically by its own height.
    """
    ascender, descender = _typo_metrics(found.path, found.index)
    advance = ascender - descender
    face.load_glyph(g.glyph, freetype.FT_LOAD_NO_SCALE)
    points = np.asarray(face.glyph.outline.points, dtype=np.float64).reshape(-1, 2)
    ymin, ymax = (points[:, 1].min(), points[:, 1].max()) if len(points) else (0.0, 0.0)
    # FreeType's integer (advance - height) / 2, truncated as C truncates.
    top = float(int((advance - (ymax - ymin)) / 2))
    h_advance = face.glyph.metrics.horiAdvance
    return _Shaped(g.glyph, -h_advance / 2, -(ymax + top), 0.0, -advance)


@functools.lru_cache(maxsize=32)
def _typo_metrics(path: str, index: int) -> tuple[int, int]:
    """OS/2 sTypoAscender and sTypoDescender, or hhea's ascender/descender without OS/2."""
    os2 = _hb_font(path, index).face.reference_table("OS/2").data
    if len(os2) >= 72:
        ascender, descender = struct.unpack(">hh", os2[68:72])
        return ascender, descender
    extents = _hb_font(path, index).get_font_extents("ltr")
    return extents.ascender, extents.descender


def _spaced(glyphs: Sequence[_Shaped], spacing: float) -> Iterator[PlacedGlyph]:
    """Glyph origins along the pen path; each advance is multiplied by `spacing`."""
    pen_x = pen_y = 0.0
    for g in glyphs:
        yield PlacedGlyph(g.glyph, pen_x + g.x_offset, pen_y + g.y_offset)
        pen_x += g.x_advance * spacing
        pen_y += g.y_advance * spacing


def _grid_box(glyph: _Outline, size: float) -> tuple[float, float, float, float]:
    """A glyph's control box snapped outward to whole pixels (FreeType's GRIDFIT), in output units."""
    if not len(glyph.points):
        return 0.0, 0.0, 0.0, 0.0
    lo = np.floor(glyph.points.min(axis=0) / 64) * 64 * size / METRIC_DIVISOR
    hi = np.ceil(glyph.points.max(axis=0) / 64) * 64 * size / METRIC_DIVISOR
    return float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1])


def _alignment(advances: Sequence[tuple[float, float]],
               boxes: Sequence[tuple[float, float, float, float]],
               halign: str, valign: str, direction: str) -> tuple[float, float]:
    """OpenSCAD's offset of the whole line for halign/valign, from output-unit advances and boxes.

    Horizontal text: the width is the sum of advances, the ascent and descent the
    largest above and below the baseline; vertical text: the widest glyph and the
    sum of vertical advances.
    """
    if direction in ("ltr", "rtl"):
        width = sum(a[0] for a in advances)
        ascend = max((max(0.0, b[3]) for b in boxes), default=0.0)
        descend = max((max(0.0, -b[1]) for b in boxes), default=0.0)
    else:
        width = max((b[2] - b[0] for b in boxes), default=0.0)
        ascend = sum(a[1] for a in advances)
        descend = 0.0
    dx = {"left": 0.0, "center": -width / 2, "right": -width}[halign]
    dy = {"top": -ascend, "center": descend / 2 - ascend / 2, "baseline": 0.0,
          "bottom": descend}[valign]
    return dx, dy


@dataclass(frozen=True)
class _Outline:
    """A hinted glyph outline at the face size: 26.6 points, their curve tags, contour ends."""

    points: np.ndarray
    tags: tuple[int, ...]
    ends: tuple[int, ...]


@functools.lru_cache(maxsize=4096)
def _hinted_outline(path: str, index: int, glyph: int) -> _Outline:
    """The outline FreeType loads for `glyph` with FT_LOAD_DEFAULT (hinted, as OpenSCAD loads it)."""
    import freetype

    face = _ft_face(path, index)
    face.load_glyph(glyph, freetype.FT_LOAD_DEFAULT)
    outline = face.glyph.outline
    points = np.asarray(outline.points, dtype=np.float64).reshape(-1, 2)
    points.setflags(write=False)
    return _Outline(points, tuple(t & 3 for t in outline.tags), tuple(outline.contours))


@functools.lru_cache(maxsize=4096)
def _glyph_contours(path: str, index: int, glyph: int, segments: int) -> tuple[np.ndarray, ...]:
    """A glyph's closed contours in 26.6 units, curves cut into `segments` lines each."""
    outline = _hinted_outline(path, index, glyph)
    contours: list[np.ndarray] = []
    start = 0
    for end in outline.ends:
        pieces = list(_decompose(outline.points[start:end + 1], outline.tags[start:end + 1], segments))
        start = end + 1
        contour = np.vstack(pieces)
        if len(contour) >= 3:
            contour.setflags(write=False)
            contours.append(contour)
    return tuple(contours)


def _decompose(pts: np.ndarray, tags: Sequence[int], segments: int) -> Iterator[np.ndarray]:
    """Vertex runs of one contour, walked as FT_Outline_Decompose walks it (start repeated last)."""
    limit = len(pts) - 1
    point = 0
    v_start = pts[0]
    if not tags[0] & _ON_CURVE:
        if tags[limit] & _ON_CURVE:
            v_start = pts[limit]
            limit -= 1
        else:
            v_start = (pts[0] + pts[limit]) / 2
        point = -1
    pen = v_start
    yield pen[None]
    while point < limit:
        point += 1
        if tags[point] & _ON_CURVE:
            pen = pts[point]
            yield pen[None]
        elif tags[point] & _CUBIC:
            c1, c2 = pts[point], pts[min(point + 1, limit)]
            point += 2
            end = pts[point] if point <= limit else v_start
            yield _curve(pen, (c1, c2), end, segments)
            if point > limit:
                return
            pen = end
        else:
            pen, point, closed = yield from _conics(pts, tags, point, limit, pen, v_start, segments)
            if closed:
                return
    yield v_start[None]


def _conics(pts: np.ndarray, tags: Sequence[int], point: int, limit: int, pen: np.ndarray,
            v_start: np.ndarray, segments: int) -> Generator[np.ndarray, None, tuple[np.ndarray, int, bool]]:
    """A run of conic control points, with the implied on-curve midpoints between them.

    Returns the new pen, the index reached, and whether the run closed the contour.
    """
    control = pts[point]
    while point < limit:
        point += 1
        if tags[point] & _ON_CURVE:
            yield _curve(pen, (control,), pts[point], segments)
            return pts[point], point, False
        middle = (control + pts[point]) / 2
        yield _curve(pen, (control,), middle, segments)
        pen, control = middle, pts[point]
    yield _curve(pen, (control,), v_start, segments)
    return v_start, point, True


def _curve(p0: np.ndarray, controls: tuple[np.ndarray, ...], p3: np.ndarray, segments: int) -> np.ndarray:
    """OpenSCAD's DrawingCallback: `segments` points on a quadratic or cubic Bezier, ending at p3."""
    a = (np.arange(1, segments + 1) / segments)[:, None]
    b = 1 - a
    if len(controls) == 1:
        return p0 * b ** 2 + controls[0] * 2 * b * a + p3 * a ** 2
    return p0 * b ** 3 + controls[0] * 3 * b ** 2 * a + controls[1] * 3 * b * a ** 2 + p3 * a ** 3
