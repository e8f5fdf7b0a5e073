"""text(): OpenSCAD 2021.01's figures for the same strings, and properties that need no binary."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import warnings

import numpy as np
import pytest

pytest.importorskip("freetype", reason="text() needs freetype-py")
pytest.importorskip("uharfbuzz", reason="text() needs uharfbuzz")

from solidgen.errors import GeometryWarning, InvalidArgument, MissingDependency
from solidgen.geom.fonts import find_font, parse_font_spec
from solidgen.geom.shape import Shape
from solidgen.geom.text import text, text_segments

# (string, keyword arguments, area, (xmin, ymin, xmax, ymax), vertices) as Debian's
# OpenSCAD 2021.01 exports them to SVG (6 significant digits), with fonts-liberation 1.07,
# fonts-dejavu 2.37 and fonts-hosny-amiri; "fn"/"fa"/"fs" are $fn/$fa/$fs.
OPENSCAD_TEXT = [
    ('H', {}, 30.3572, (1.1393, 0, 8.89699, 9.55479), 12),
    ('Hello', {}, 99.8566, (1.1393, -0.13559, 30.5057, 10.0634), 236),
    ('ogS', {}, 81.9883, (0.583191, -2.88199, 23.7123, 9.69719), 516),
    ('0123456789', {}, 245.505, (0.542496, -0.13559, 74.9554, 9.69719), 1260),
    ('Hello, World!', {}, 228.816, (1.1393, -1.77669, 76.2155, 10.0634), 715),
    ('@&%?', {'size': 4, 'fs': 0.5, 'fa': 5}, 21.7452, (0.436707, -0.767639, 16.8335, 4.02534), 1735),
    ('o', {'fn': 16}, 21.3916, (0.583191, -0.13559, 7.14069, 7.47289), 81),
    ('o', {'fn': 3}, 20.6637, (0.583191, -0.13559, 7.14069, 7.47289), 54),
    ('ogS', {'size': 3.7}, 11.0422, (0.215775, -1.06633, 8.77356, 3.58795), 262),
    ('ogS', {'size': 100, 'fn': 24}, 8198.83, (5.83199, -28.82, 237.123, 96.972), 516),
    ('Hg', {'valign': 'top'}, 61.4208, (1.1393, -12.2132, 16.6237, 0.223541), 218),
    ('Hg', {'valign': 'center'}, 61.4206, (1.1393, -6.13824, 16.6237, 6.29854), 218),
    ('Hg', {'valign': 'bottom'}, 61.4204, (1.1393, -0.0632477, 16.6237, 12.3735), 218),
    ('Hello', {'halign': 'center'}, 99.8557, (-14.3148, -0.13559, 15.0516, 10.0634), 236),
    ('Hello', {'halign': 'right', 'valign': 'top'}, 99.8557, (-29.769, -9.96684, -0.402557, 0.232147), 236),
    ('abc', {'spacing': 0.5, 'halign': 'right'}, 58.6, (-10.3441, -0.13559, 3.18692, 10.0634), 315),
    ('HH', {'spacing': 2}, 60.7145, (1.1393, 0, 28.487, 9.55479), 24),
    ('Hi', {'direction': 'rtl'}, 40.738, (0.928986, 0, 11.9104, 10.0634), 20),
    ('Hig', {'direction': 'ttb'}, 71.8014, (-3.75815, -36.9362, 3.99953, -1.47205), 226),
    ('Hig', {'direction': 'btt', 'valign': 'center', 'halign': 'right'}, 71.8013, (-11.3394, -17.3913, -3.58171, 17.9496), 226),
    ('Hig', {'direction': 'ttb', 'valign': 'bottom', 'halign': 'center', 'spacing': 1.5}, 71.8013, (-7.54878, -49.6651, 0.208908, -1.47205), 226),
    ('AVAWAY To', {}, 210.46, (0.0270996, -0.13559, 71.2094, 9.55479), 388),
    ('Hello', {'font': 'Liberation Sans:style=Bold'}, 145.722, (0.928986, -0.13559, 32.8158, 10.0634), 248),
    ('office', {'font': 'Liberation Serif:style=Italic'}, 83.9141, (0.413696, -2.95659, 29.9591, 9.77859), 569),
    ('Hello', {'font': 'Liberation Mono', 'halign': 'center', 'valign': 'center'}, 111.406, (-19.2498, -4.98247, 19.648, 5.21652), 276),
    ('fi ffl', {'font': 'DejaVu Sans'}, 81.6926, (0.318695, 0, 24.9797, 10.5536), 94),
    ('Hello', {'font': 'DejaVu Serif:style=Bold', 'size': 55}, 5723.87, (3.58049, -1.09119, 222.511, 58.0448), 181),
    ('Привет', {'script': 'cyrillic'}, 142.492, (1.12569, -2.88199, 45.1379, 9.55479), 469),
    ('مرحبا', {'script': 'arabic', 'direction': 'rtl', 'font': 'Amiri', 'language': 'ar'}, 44.8512,
     (0.570297, -4.5694, 25.7228, 10.0833), 313),
]

# Where OpenSCAD's Clipper drops a few collinear vertices that manifold keeps (W, r, d, y).
VERTEX_COUNT_DIFFERS = {"Hello, World!", "@&%?", "AVAWAY To", "Привет", "مرحبا"}


def _font_installed(spec: str) -> bool:
    with warnings.catch_warnings():
        warnings.simplefilter("error", GeometryWarning)
        try:
            find_font(spec)
        except GeometryWarning:
            return False
    return True


def _needs_fonts(kwargs: dict) -> None:
    spec = kwargs.get("font", "Liberation Sans")
    if not _font_installed(spec):
        pytest.skip(f"font {spec!r} is not installed (apt-get install fonts-liberation fonts-dejavu)")


def _assert_like_openscad(shape: Shape, area: float, bounds: tuple, vertices: int | None) -> None:
    lo, hi = shape.bounds()
    assert shape.area() == pytest.approx(area, rel=1e-3)
    assert np.concatenate([lo, hi]) == pytest.approx(np.array(bounds), abs=1e-3)
    if vertices is not None:
        assert shape.n_vertices == vertices


@pytest.mark.parametrize(("string", "kwargs", "area", "bounds", "vertices"), OPENSCAD_TEXT,
                         ids=[f"{c[0]}-{c[1]}" for c in OPENSCAD_TEXT])
def test_matches_openscad_figures(string, kwargs, area, bounds, vertices):
    _needs_fonts(kwargs)
    shape = text(string, **kwargs)
    if string in VERTEX_COUNT_DIFFERS:
        assert shape.n_vertices == pytest.approx(vertices, rel=0.02)
        vertices = None
    _assert_like_openscad(shape, area, bounds, vertices)


def _openscad_svg_figures(expr: str, tmp_path) -> tuple[float, tuple, int]:
    scad = tmp_path / "t.scad"
    svg = tmp_path / "t.svg"
    scad.write_text(expr + ";\n")
    subprocess.run(["openscad", "-o", str(svg), str(scad)], capture_output=True, check=True, timeout=120)
    path = re.search(r'<path d="(.*?)"', svg.read_text(), re.DOTALL).group(1)
    polys = [np.array([[float(x), -float(y)] for x, y in re.findall(r"(-?[\d.e+-]+),(-?[\d.e+-]+)", sub)])
             for sub in path.split("M")[1:]]
    area = sum(0.5 * np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]) for p in polys)
    pts = np.vstack(polys)
    return float(area), (*pts.min(axis=0), *pts.max(axis=0)), len(pts)


LIVE_CASES = [("Shapes", {}), ("ogS 42", {"size": 7, "halign": "center", "valign": "center"}),
              ("Kg?", {"direction": "ttb", "spacing": 1.2}), ("Ring", {"fn": 20, "direction": "rtl"}),
              ("Bold", {"font": "Liberation Sans:style=Bold", "halign": "right", "valign": "bottom"})]


@pytest.mark.slow
@pytest.mark.parametrize(("string", "kwargs"), LIVE_CASES, ids=[c[0] for c in LIVE_CASES])
def test_matches_live_openscad(string, kwargs, tmp_path):
    if shutil.which("openscad") is None:
        pytest.skip("the openscad binary is not installed")
    _needs_fonts(kwargs)
    args = [f'"{string}"'] + [f'{"$" + k if k in ("fn", "fa", "fs") else k}='
                              + (f'"{v}"' if isinstance(v, str) else repr(v)) for k, v in kwargs.items()]
    area, bounds, _ = _openscad_svg_figures(f"text({', '.join(args)})", tmp_path)
    _assert_like_openscad(text(string, **kwargs), area, bounds, None)


# -- properties that need no binary ---------------------------------------------------

@pytest.fixture
def any_font() -> str:
    return "Liberation Sans" if _font_installed("Liberation Sans") else "DejaVu Sans"


def _width(shape: Shape) -> float:
    lo, hi = shape.bounds()
    return float(hi[0] - lo[0])


def test_longer_strings_are_wider(any_font):
    assert _width(text("Hello world", font=any_font)) > _width(text("Hello", font=any_font)) > 0


def test_halign_center_centres_the_line(any_font):
    lo, hi = text("Hello", font=any_font, halign="center").bounds()
    assert abs((lo[0] + hi[0]) / 2) < 0.05 * (hi[0] - lo[0])


def test_valign_top_puts_the_line_below_zero(any_font):
    lo, hi = text("Hello", font=any_font, valign="top").bounds()
    assert abs(hi[1]) < 0.5 and lo[1] < -5


def test_rtl_reverses_the_glyph_order(any_font):
    rtl = text("Hi", font=any_font, direction="rtl")
    ltr = text("iH", font=any_font)
    assert (rtl - ltr).area() == pytest.approx(0, abs=1e-6)
    assert rtl.area() == pytest.approx(ltr.area(), rel=1e-9)


def test_o_has_a_hole(any_font):
    o = text("o", font=any_font)
    assert len(o.polygons()) == 2
    assert o.area() < 0.8 * Shape(o.section.hull()).area()


def test_size_scales_area_by_its_square(any_font):
    small = text("Hello", font=any_font, size=10, fn=24)
    big = text("Hello", font=any_font, size=25, fn=24)
    assert big.area() == pytest.approx(small.area() * 2.5 ** 2, rel=1e-9)


def test_spacing_spreads_glyphs(any_font):
    assert _width(text("HH", font=any_font, spacing=2)) > _width(text("HH", font=any_font)) * 1.5


def test_vertical_text_is_taller_than_wide(any_font):
    lo, hi = text("Hello", font=any_font, direction="ttb").bounds()
    assert hi[1] - lo[1] > 3 * (hi[0] - lo[0])
    assert hi[1] < 0


@pytest.mark.parametrize(("size", "fn", "segments"), [(10, 0, 4), (10, 16, 3), (10, 40, 6), (10, 3, 2), (3, 0, 2)])
def test_curve_segments_follow_openscad(size, fn, segments):
    assert text_segments(size, fn) == segments


def test_empty_string_is_an_empty_shape():
    assert text("").is_empty()


@pytest.mark.parametrize("kwargs", [{"size": 0}, {"halign": "middle"}, {"valign": "centre"},
                                    {"direction": "up"}])
def test_bad_arguments_say_what_is_right(kwargs):
    with pytest.raises(InvalidArgument):
        text("x", **kwargs)


def test_missing_font_warns_with_the_font_used():
    with pytest.warns(GeometryWarning, match="No Such Font Family") as record:
        shape = text("Hi", font="No Such Font Family:style=Bold")
    assert "using" in str(record[0].message)
    assert shape.area() > 0


def test_font_spec_is_parsed_as_fontconfig_pattern():
    assert parse_font_spec("Liberation Sans:style=Bold Italic") == ("Liberation Sans", "Bold Italic")
    assert parse_font_spec("DejaVu Sans") == ("DejaVu Sans", "")


def test_missing_libraries_raise_missing_dependency(monkeypatch):
    monkeypatch.setitem(sys.modules, "uharfbuzz", None)
    with pytest.raises(MissingDependency, match="pip install freetype-py uharfbuzz"):
        text("x")


def test_fonts_resolve_without_fontconfig(monkeypatch):
    from solidgen.geom import fonts

    monkeypatch.setattr(fonts.shutil, "which", lambda name: None)
    if not _font_installed("Liberation Sans:style=Bold"):
        pytest.skip("Liberation Sans Bold is not installed")
    found = find_font("Liberation Sans:style=Bold")
    assert (found.family, found.style) == ("Liberation Sans", "Bold")
