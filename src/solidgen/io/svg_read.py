"""SVG import of a Shape as OpenSCAD 2021.01's import() reads it (libsvg).

Shapes are flattened with libsvg's fixed subdivisions (20 segments per Bézier
curve, 40 per circle or ellipse, 10/pi per radian of arc plus 4), open paths
become strokes (svg_stroke), each element is filled even-odd, the elements
are united, and y is flipped so the page's bottom edge is y = 0, in millimetres.
"""

from __future__ import annotations

import math
import os
import re
import xml.etree.ElementTree as ET

import numpy as np

from solidgen.errors import FileFormatError
from solidgen.geom.shape import Shape
from solidgen.io.svg_stroke import stroke_outline

__all__ = ["decode_svg", "parse_transform", "path_subpaths"]

CURVE_SEGMENTS = 20
ELLIPSE_SEGMENTS = 40
DEFAULT_DPI = 72.0

_MM_PER = {"mm": 1.0, "cm": 10.0, "in": 25.4, "pt": 25.4 / 72.0, "pc": 25.4 / 6.0, "px": 25.4 / 96.0}
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")
_COMMAND = re.compile(r"([MmLlHhVvCcSsQqTtAaZz])|([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)")
_SHAPES = ("rect", "circle", "ellipse", "line", "polyline", "polygon", "path")
_ARGS = {"M": 2, "L": 2, "H": 1, "V": 1, "C": 6, "S": 4, "Q": 4, "T": 2, "A": 7, "Z": 0}


def _length(text: str | None, dpi: float) -> float | None:
    """A length attribute in millimetres; unitless numbers count as pixels at `dpi`."""
    if not text:
        return None
    m = re.fullmatch(r"\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*([a-z%]*)\s*", text)
    if not m:
        return None
    unit = m.group(2)
    if unit == "":
        return float(m.group(1)) * 25.4 / dpi
    return float(m.group(1)) * _MM_PER.get(unit, 1.0)


def _floats(text: str | None) -> list[float]:
    return [float(v) for v in _NUMBER.findall(text or "")]


def parse_transform(text: str | None) -> np.ndarray:
    """The 3x3 matrix of an SVG transform list (translate, scale, rotate, matrix, skewX, skewY)."""
    m = np.eye(3)
    for name, args in re.findall(r"(\w+)\s*\(([^)]*)\)", text or ""):
        a = _floats(args)
        t = np.eye(3)
        if name == "matrix" and len(a) == 6:
            t[:2, :] = [[a[0], a[2], a[4]], [a[1], a[3], a[5]]]
        elif name == "translate" and a:
            t[:2, 2] = [a[0], a[1] if len(a) > 1 else 0.0]
        elif name == "scale" and a:
            t[0, 0], t[1, 1] = a[0], a[1] if len(a) > 1 else a[0]
        elif name == "rotate" and a:
            c, s = math.cos(math.radians(a[0])), math.sin(math.radians(a[0]))
            t[:2, :2] = [[c, -s], [s, c]]
            if len(a) == 3:
                pre, post = np.eye(3), np.eye(3)
                pre[:2, 2], post[:2, 2] = [a[1], a[2]], [-a[1], -a[2]]
                t = pre @ t @ post
        elif name == "skewX" and a:
            t[0, 1] = math.tan(math.radians(a[0]))
        elif name == "skewY" and a:
            t[1, 0] = math.tan(math.radians(a[0]))
        m = m @ t
    return m


def _bezier(p: np.ndarray) -> np.ndarray:
    """CURVE_SEGMENTS points of a quadratic (3 controls) or cubic (4) Bézier, without its start."""
    t = (np.arange(1, CURVE_SEGMENTS + 1) / CURVE_SEGMENTS)[:, None]
    if len(p) == 3:
        return (1 - t) ** 2 * p[0] + 2 * (1 - t) * t * p[1] + t ** 2 * p[2]
    return (1 - t) ** 3 * p[0] + 3 * (1 - t) ** 2 * t * p[1] + 3 * (1 - t) * t ** 2 * p[2] + t ** 3 * p[3]


def _arc(p1: np.ndarray, rx: float, ry: float, angle: float, large: bool, sweep: bool,
         p2: np.ndarray) -> np.ndarray:
    """An elliptical arc from p1 to p2 (SVG's endpoint parameterization), without its start."""
    if rx == 0 or ry == 0 or np.allclose(p1, p2):
        return p2[None, :]
    rx, ry = abs(rx), abs(ry)
    phi = math.radians(angle)
    c, s = math.cos(phi), math.sin(phi)
    dx, dy = (p1 - p2) / 2.0
    x1, y1 = c * dx + s * dy, -s * dx + c * dy
    lam = (x1 / rx) ** 2 + (y1 / ry) ** 2
    if lam > 1:
        rx, ry = rx * math.sqrt(lam), ry * math.sqrt(lam)
    num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1
    den = rx * rx * y1 * y1 + ry * ry * x1 * x1
    k = math.sqrt(max(0.0, num / den)) * (-1.0 if large == sweep else 1.0)
    cx1, cy1 = k * rx * y1 / ry, -k * ry * x1 / rx
    centre = np.array([c * cx1 - s * cy1, s * cx1 + c * cy1]) + (p1 + p2) / 2.0
    theta1 = math.atan2((y1 - cy1) / ry, (x1 - cx1) / rx)
    theta2 = math.atan2((-y1 - cy1) / ry, (-x1 - cx1) / rx)
    delta = theta2 - theta1
    if sweep and delta < 0:
        delta += 2 * math.pi
    elif not sweep and delta > 0:
        delta -= 2 * math.pi
    steps = int(abs(delta) * 10.0 / math.pi + 4)
    a = theta1 + delta * np.arange(1, steps + 1) / steps
    ex, ey = rx * np.cos(a), ry * np.sin(a)
    return np.column_stack([c * ex - s * ey, s * ex + c * ey]) + centre


def path_subpaths(d: str) -> list[tuple[np.ndarray, bool]]:
    """(points, closed) for every subpath of SVG path data, curves flattened as libsvg does."""
    tokens = _COMMAND.findall(d or "")
    out: list[tuple[np.ndarray, bool]] = []
    pts: list[np.ndarray] = []
    cur = np.zeros(2)
    start = np.zeros(2)
    last_ctrl: np.ndarray | None = None
    last_cmd = ""
    i, cmd = 0, ""

    def flush(closed: bool) -> None:
        if len(pts) > 1:
            out.append((np.concatenate(pts), closed))

    while i < len(tokens):
        letter = tokens[i][0]
        if letter:
            cmd = letter
            i += 1
            if cmd in "Zz":
                flush(True)
                pts, cur = [], start.copy()
                last_cmd = "Z"
                continue
        elif not cmd or cmd in "Zz":
            i += 1
            continue
        n = _ARGS[cmd.upper()]
        args = [float(t[1]) for t in tokens[i:i + n] if t[1]]
        if len(args) < n:
            break
        i += n
        rel = cmd.islower()
        up = cmd.upper()
        base = cur if rel else np.zeros(2)
        if up == "M":
            flush(False)
            cur = base + args
            start = cur.copy()
            pts = [cur[None, :]]
            cmd = "l" if rel else "L"
            last_ctrl = None
            last_cmd = "M"
            continue
        if not pts:
            pts = [cur[None, :]]
            start = cur.copy()
        ctrl = None
        if up == "L":
            new = (base + args)[None, :]
        elif up == "H":
            new = np.array([[args[0] + (cur[0] if rel else 0.0), cur[1]]])
        elif up == "V":
            new = np.array([[cur[0], args[0] + (cur[1] if rel else 0.0)]])
        elif up in "CS":
            if up == "C":
                c1, c2, end = base + args[0:2], base + args[2:4], base + args[4:6]
            else:
                c1 = 2 * cur - last_ctrl if last_cmd in "CS" and last_ctrl is not None else cur
                c2, end = base + args[0:2], base + args[2:4]
            new, ctrl = _bezier(np.array([cur, c1, c2, end])), c2
        elif up in "QT":
            if up == "Q":
                c1, end = base + args[0:2], base + args[2:4]
            else:
                c1 = 2 * cur - last_ctrl if last_cmd in "QT" and last_ctrl is not None else cur
                end = base + args[0:2]
            new, ctrl = _bezier(np.array([cur, c1, end])), c1
        else:
            end = base + args[5:7]
            new = _arc(cur, args[0], args[1], args[2], bool(args[3]), bool(args[4]), end)
        pts.append(new)
        cur = new[-1].copy()
        last_ctrl, last_cmd = ctrl, up
    flush(False)
    return out


def _ellipse(cx: float, cy: float, rx: float, ry: float) -> np.ndarray:
    a = np.arange(1, ELLIPSE_SEGMENTS + 1) * (2 * math.pi / ELLIPSE_SEGMENTS)
    return np.column_stack([rx * np.sin(a) + cx, ry * np.cos(a) + cy])


def _rounded_rect(x: float, y: float, w: float, h: float, rx: float, ry: float) -> np.ndarray:
    """A rectangle whose corners are quarter ellipses of 10 points each, as libsvg draws them."""
    a = np.linspace(0.0, math.pi / 2, 10)
    corners = [((x + w - rx, y + h - ry), 0.0), ((x + rx, y + h - ry), 0.5 * math.pi),
               ((x + rx, y + ry), math.pi), ((x + w - rx, y + ry), 1.5 * math.pi)]
    return np.concatenate([np.column_stack([cx + rx * np.cos(a + a0), cy + ry * np.sin(a + a0)])
                           for (cx, cy), a0 in corners])


def _stroke_style(el: ET.Element) -> tuple[float, str, str]:
    """(width, cap, join) of an element's stroke, from attributes or its style; libsvg's defaults."""
    width = _floats(el.get("stroke-width") or _style(el, "stroke-width"))
    cap = el.get("stroke-linecap") or _style(el, "stroke-linecap") or "square"
    join = el.get("stroke-linejoin") or _style(el, "stroke-linejoin") or "miter"
    return (width[0] if width and width[0] >= 0.01 else 1.0), cap, join


def _element_outlines(el: ET.Element, tag: str) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """(outlines filled even-odd, stroke pieces to unite) one element draws, in its user units."""
    get = el.get

    def num(key: str) -> float:
        values = _floats(get(key))
        return values[0] if values else 0.0

    width, cap, join = _stroke_style(el)

    def stroke(points: np.ndarray) -> list[np.ndarray]:
        return [stroke_outline(points, width, cap=cap, join=join)]

    if tag == "rect":
        x, y, w, h = num("x"), num("y"), num("width"), num("height")
        rx, ry = num("rx") or num("ry"), num("ry") or num("rx")
        if rx <= 0 or ry <= 0:
            return [np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]])], []
        return [_rounded_rect(x, y, w, h, min(rx, w / 2), min(ry, h / 2))], []
    if tag == "circle":
        return [_ellipse(num("cx"), num("cy"), num("r"), num("r"))], []
    if tag == "ellipse":
        return [_ellipse(num("cx"), num("cy"), num("rx"), num("ry"))], []
    if tag == "line":
        return [], stroke(np.array([[num("x1"), num("y1")], [num("x2"), num("y2")]]))
    if tag in ("polyline", "polygon"):
        v = _floats(get("points"))
        pts = np.array(v[:len(v) // 2 * 2]).reshape(-1, 2)
        return ([pts], []) if tag == "polygon" else ([], stroke(pts))
    if tag == "path":
        fills: list[np.ndarray] = []
        strokes: list[np.ndarray] = []
        for p, closed in path_subpaths(get("d", "")):
            # A subpath that ends where it began is filled like a closed one.
            if closed or np.array_equal(p[0], p[-1]):
                fills.append(p)
            else:
                strokes.extend(stroke(p))
        return fills, strokes
    return [], []


def _style(el: ET.Element, name: str) -> str:
    for item in (el.get("style") or "").split(";"):
        key, _, value = item.partition(":")
        if key.strip() == name:
            return value.strip()
    return ""


def _page_matrix(root: ET.Element, dpi: float) -> np.ndarray:
    """User units to millimetres with y up: the viewBox mapping, then the flip at the page height."""
    w, h = _length(root.get("width"), dpi), _length(root.get("height"), dpi)
    box = _floats(root.get("viewBox"))
    m = np.eye(3)
    if len(box) == 4 and box[2] > 0 and box[3] > 0:
        # A page with no size is the viewBox's size in pixels at `dpi`.
        w = box[2] * 25.4 / dpi if w is None else w
        h = box[3] * 25.4 / dpi if h is None else h
        sx, sy = w / box[2], h / box[3]
        tx, ty = 0.0, 0.0
        align, _, mode = (root.get("preserveAspectRatio") or "xMidYMid meet").strip().partition(" ")
        if align != "none":
            sx = sy = max(sx, sy) if mode == "slice" else min(sx, sy)
            fx = {"xMin": 0.0, "xMid": 0.5, "xMax": 1.0}.get(align[:4], 0.5)
            fy = {"YMin": 0.0, "YMid": 0.5, "YMax": 1.0}.get(align[4:], 0.5)
            tx, ty = (w - box[2] * sx) * fx, (h - box[3] * sy) * fy
        # OpenSCAD 2021.01 adds the viewBox's min-y where SVG subtracts it (min-x is right);
        # kept, so a file lands where OpenSCAD puts it.
        m = np.array([[sx, 0, tx - box[0] * sx], [0, sy, ty + box[1] * sy], [0, 0, 1]])
    flip = np.array([[1.0, 0, 0], [0, -1.0, h or 0.0], [0, 0, 1]])
    return flip @ m


def _walk(el: ET.Element, matrix: np.ndarray, out: list[Shape]) -> None:
    tag = el.tag.rsplit("}", 1)[-1]
    # As OpenSCAD 2021.01: <defs>, <use> and <text> draw nothing; display:none is not honoured;
    # a nested <svg> is a plain group (its x, y and viewBox are not applied).
    if tag in ("defs", "use", "text"):
        return
    m = matrix @ parse_transform(el.get("transform"))
    fills, strokes = _element_outlines(el, tag)
    moved = [o @ m[:2, :2].T + m[:2, 2] for o in fills if len(o) >= 3]
    if moved:
        out.append(Shape.from_polygons(moved))
    # A transform that mirrors (the page's y flip does) turns the outlines' orientation round.
    mirror = np.linalg.det(m[:2, :2]) < 0
    outlines = [(o[::-1] if mirror else o) @ m[:2, :2].T + m[:2, 2] for o in strokes if len(o) >= 3]
    if outlines:
        out.append(Shape.from_polygons(outlines, fill_rule="positive"))
    if tag not in _SHAPES:
        for child in el:
            _walk(child, m, out)


def decode_svg(data: bytes, path: str | os.PathLike = "<svg>", *, dpi: float = DEFAULT_DPI,
               center: bool = False) -> Shape:
    """The region OpenSCAD's import() makes of an SVG document, in millimetres, y up.

    Args:
        data: the document's bytes.
        path: its name, for messages.
        dpi: pixels per inch for unitless page sizes (OpenSCAD's `dpi`, default 72).
        center: move the result's bounding box centre to the origin.

    Raises:
        FileFormatError: if the document is not well-formed XML (naming the line) or not SVG.
    """
    try:
        root = ET.fromstring(data)
    except ET.ParseError as e:
        raise FileFormatError(path, f"not well-formed XML: {e.msg if hasattr(e, 'msg') else e}",
                              line=e.position[0]) from None
    if root.tag.rsplit("}", 1)[-1] != "svg":
        raise FileFormatError(path, f"the root element is <{root.tag}>, not <svg>", element=root.tag)
    shapes: list[Shape] = []
    page = _page_matrix(root, dpi)
    for child in root:
        _walk(child, page @ parse_transform(root.get("transform")), shapes)
    shape = Shape.boolean(shapes, "union")
    if center and not shape.is_empty():
        lo, hi = shape.bounds()
        shape = shape.translate(-(lo + hi) / 2.0)
    return shape
