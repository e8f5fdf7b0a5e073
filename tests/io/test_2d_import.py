"""Importing 2D files as OpenSCAD 2021.01 does: its test data against recorded results, round trips, errors.

The recorded figures (area, vertex count, bounds) come from OpenSCAD 2021.01
exporting `import("file")` to SVG; the slow tests rerun the binary live.
"""

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from solidgen.errors import FileFormatError, InvalidArgument
from solidgen.geom.shape import Shape
from solidgen.io import SHAPE_READ_SUFFIXES, load_shape, save

TESTDATA = Path("/usr/share/openscad/testdata")
needs_testdata = pytest.mark.skipif(not TESTDATA.is_dir(),
                                    reason="OpenSCAD's test data (Debian openscad-testing-data) is not installed")
needs_openscad = pytest.mark.skipif(shutil.which("openscad") is None, reason="the openscad binary is not installed")

# name: (area, vertices, (xmin, ymin, xmax, ymax)) of OpenSCAD 2021.01's import(), from its SVG export.
DXF_REFERENCE = {
    "arc.dxf": (7803.57142, 10, (0, 0, 100, 100)),
    "circle-advanced.dxf": (15329.0569, 286, (-87.34, -86.86, 87.34, 86.86)),
    "circle-double.dxf": (3600, 4, (-30, -30, 30, 30)),
    "circle-small.dxf": (599.268727, 56, (-16, -15.91, 16, 15.91)),
    "circle.dxf": (31186.675, 30, (-100, -99.45, 100, 99.45)),
    "ellipse-arc-rot.dxf": (7742.83025, 71, (-89.79, -90.17, 90.29, 86.34)),
    "ellipse-arc.dxf": (1401.79275, 9, (0, 0, 100, 50)),
    "ellipse-reverse.dxf": (15600.518, 33, (-99.77, -49.88, 110, 60)),
    "ellipse-rot.dxf": (21206.8163, 120, (-94.64, -102.93, 102.93, 94.68)),
    "ellipse.dxf": (15593.4375, 30, (-100, -49.73, 100, 49.73)),
    "lwpolyline-closed.dxf": (1250, 3, (0, 0, 50, 50)),
    "lwpolyline.dxf": (1250, 3, (0, 0, 50, 50)),
    "lwpolyline2.dxf": (2950, 16, (0, 0, 100, 100)),
    "multiple-layers.dxf": (16787.4066, 40, (-100, -86.6, 100, 86.6)),
    "null-polygons.dxf": (138.267324, 11, (42.36, 0, 52.36, 15)),
    "open-polyline.dxf": (10000, 4, (100, 0, 200, 100)),
    "polygon-concave-hole.dxf": (6450, 22, (0, 0, 100, 100)),
    "polygon-concave-simple.dxf": (7000.04484, 6, (-50, -49.64, 45.98, 86.6)),
    "polygon-concave.dxf": (20400, 37, (-140, -80, 100, 120)),
    "polygon-holes-touch.dxf": (1650.59567, 52, (-20, 48, 30, 88)),
    "polygon-intersect.dxf": (15000, 12, (-50, -50, 100, 100)),
    "polygon-many-holes.dxf": (4949.36883, 227, (-50, 0, 50, 130)),
    "polygon-mesh.dxf": (8495.6895, 13, (0, 0, 140, 140)),
    "polygon-overlap.dxf": (10000, 4, (0, 0, 100, 100)),
    "polygon-riser.dxf": (4727.22217, 64, (-10, -40, 10, 205)),
    "polygon-self-intersect.dxf": (5000, 6, (0, 0, 100, 100)),
    "polygon8.dxf": (20825.6374, 11, (-138.44, -100, 100, 100)),
    "polygons.dxf": (9100, 10, (0, 0, 100, 100)),
    "transform-insert.dxf": (972.002532, 60, (-10, -14, 67.07, 14)),
    "triangle-with-duplicate-vertex.dxf": (5000, 3, (0, 0, 100, 100)),
}
SVG_REFERENCE = {
    "box-w-holes.svg": (2183.68484, 324, (20, 23.85, 69.99, 73.84)),
    "line-cap-line-join.svg": (7662.51307, 3979, (1.57, 5.31, 208.43, 97.68)),
    "simple.svg": (300.000468, 164, (0, 0, 20, 20)),
    "svg-spec/spec-paths-arcs01.svg": (747.13955, 154, (12.5, 10.91, 105.34, 43.75)),
    "svg-spec/spec-paths-arcs02.svg": (59.4402154, 120, (42.23, 9.72, 112.77, 45.35)),
    "svg-spec/spec-paths-cubic01.svg": (28.8565288, 368, (9, 9, 41, 31)),
    "svg-spec/spec-paths-cubic02.svg": (119.476847, 1385, (1.5, 9, 98.5, 91)),
    "svg-spec/spec-paths-quad01.svg": (83.06183, 276, (19, 4, 101, 56)),
    "svg-spec/spec-paths-triangle01.svg": (200, 3, (10, 10, 30, 30)),
    "svg-spec/spec-shapes-circle01.svg": (312.870508, 40, (50, 10, 70, 30)),
    "svg-spec/spec-shapes-ellipse01.svg": (1564.3489, 80, (5, 4.8, 112.17, 35.2)),
    "svg-spec/spec-shapes-line01.svg": (225.885702, 20, (9.65, 8.23, 111.77, 31.77)),
    "svg-spec/spec-shapes-polygon01.svg": (585.604047, 16, (23.1, 7.5, 95.8, 32.5)),
    "svg-spec/spec-shapes-polyline01.svg": (311, 44, (4.5, 2, 115.5, 38)),
    "svg-spec/spec-shapes-rect01.svg": (800, 4, (40, 10, 80, 30)),
    "svg-spec/spec-shapes-rect02.svg": (1556.28221, 80, (10, 3.51, 112.81, 37.17)),
    "viewbox/viewbox_300x400_meet_xMaxYMin.svg": (11005.8806, 70, (37.5, 0, 187.5, 150)),
    "viewbox/viewbox_300x400_meet_xMidYMin.svg": (11005.8837, 70, (0, 0, 150, 150)),
    "viewbox/viewbox_300x400_meet_xMinYMin.svg": (11005.8923, 70, (-37.5, 0, 112.5, 150)),
    "viewbox/viewbox_300x400_none.svg": (22011.7869, 70, (-75, 0, 225, 150)),
    "viewbox/viewbox_600x200_meet_xMinYMax.svg": (11005.8902, 70, (-37.5, -50, 112.5, 100)),
    "viewbox/viewbox_600x200_meet_xMinYMid.svg": (11005.8948, 70, (-37.5, -25, 112.5, 125)),
    "viewbox/viewbox_600x200_meet_xMinYMin.svg": (11005.8923, 70, (-37.5, 0, 112.5, 150)),
    "viewbox/viewbox_600x200_none.svg": (22011.7795, 70, (-37.5, -100, 112.5, 200)),
    "viewbox/viewbox_600x200_slice_xMaxYMin.svg": (44023.5637, 70, (-225, -100, 75, 200)),
    "viewbox/viewbox_600x200_slice_xMidYMin.svg": (44023.5914, 70, (-150, -100, 150, 200)),
    "viewbox/viewbox_600x200_slice_xMinYMin.svg": (44023.5637, 70, (-75, -100, 225, 200)),
    "viewbox/viewbox_600x600_slice_xMinYMax.svg": (11005.8677, 70, (-37.5, 50, 112.5, 200)),
    "viewbox/viewbox_600x600_slice_xMinYMid.svg": (11005.877, 70, (-37.5, 25, 112.5, 175)),
    "viewbox/viewbox_600x600_slice_xMinYMin.svg": (11005.8923, 70, (-37.5, 0, 112.5, 150)),
}

# Where we knowingly differ from OpenSCAD 2021.01, and why.
DXF_KNOWN = {
    # Lines branch at shared points; which branch a chain follows depends on OpenSCAD's hash order.
    "polygon-mesh.dxf": "branching lines are chained in another order",
}
# Clipper rounds to 1e-4 and drops the points that then coincide; we keep them.
SVG_VERTEX_SLACK = {"svg-spec/spec-paths-cubic02.svg": 2, "line-cap-line-join.svg": 40}

# import() options, with OpenSCAD 2021.01's (area, vertices, bounds) for them.
OPTION_REFERENCE = [
    ("dxf/multiple-layers.dxf", {"layer": "0"}, (6400, 4, (-40, -40, 40, 40))),
    ("dxf/circle.dxf", {"fn": 7}, (27364.175, 7, (-90.1, -97.49, 100, 97.49))),
    ("dxf/circle.dxf", {"fa": 5, "fs": 1}, (31376.046, 72, (-100, -100, 100, 100))),
    ("dxf/arc.dxf", {"origin": (10, 20), "scale": 2}, (31214.455, 10, (-20, -40, 180, 160))),
    ("dxf/ellipse-rot.dxf", {"origin": (10, 20), "scale": 0.5}, (4020.1573, 120, (-55, -65.71, 39.85, 25.66))),
    ("dxf/transform-insert.dxf", {"origin": (1, 2), "scale": 3}, (8747.976, 60, (-33, -48, 198.21, 36))),
    ("svg/simple.svg", {"dpi": 96}, (300, 164, (0, 0, 20, 20))),
    ("svg/box-w-holes.svg", {"dpi": 96}, (1228.323, 324, (15, 17.89, 52.49, 55.38))),
    ("svg/simple.svg", {"center": True}, (300, 164, (-10, -10, 10, 10))),
]


def _check(shape: Shape, area: float, vertices: int | None, bounds: tuple) -> None:
    # OpenSCAD's SVG export keeps 6 significant digits, hence the tolerances.
    assert shape.area() == pytest.approx(area, rel=2e-5, abs=1e-3)
    assert np.concatenate(shape.bounds()) == pytest.approx(np.array(bounds, dtype=float), abs=0.011)
    if vertices is not None:
        assert shape.n_vertices == vertices


@needs_testdata
@pytest.mark.parametrize("name", [
    pytest.param(n, marks=[pytest.mark.xfail(strict=True, reason=DXF_KNOWN[n])] if n in DXF_KNOWN else [])
    for n in sorted(DXF_REFERENCE)])
def test_dxf_testdata_matches_openscad(name):
    _check(load_shape(TESTDATA / "dxf" / name), *DXF_REFERENCE[name])


@needs_testdata
@pytest.mark.parametrize("name", sorted(SVG_REFERENCE))
def test_svg_testdata_matches_openscad(name):
    area, vertices, bounds = SVG_REFERENCE[name]
    shape = load_shape(TESTDATA / "svg" / name)
    _check(shape, area, None, bounds)
    assert abs(shape.n_vertices - vertices) <= SVG_VERTEX_SLACK.get(name, 0)


@needs_testdata
@pytest.mark.parametrize("name, options, expected", OPTION_REFERENCE,
                         ids=[f"{n}-{o}" for n, o, _ in OPTION_REFERENCE])
def test_import_options_match_openscad(name, options, expected):
    _check(load_shape(TESTDATA / name, **options), *expected)


@needs_testdata
def test_dxf_layer_that_is_absent_gives_an_empty_shape():
    shape = load_shape(TESTDATA / "dxf" / "multiple-layers.dxf", layer="no such layer")
    assert shape.is_empty() and shape.area() == 0


@needs_testdata
def test_dxf_decimal_comma_is_an_error_naming_the_line():
    # OpenSCAD warns "Illegal value" and imports nothing; we say where the bad number is.
    path = TESTDATA / "dxf" / "nothing-decimal-comma-separated.dxf"
    with pytest.raises(FileFormatError, match=r"nothing-decimal-comma-separated\.dxf:72: illegal number '0,1'"):
        load_shape(path)


# -- round trips through our own writers ---------------------------------------

@pytest.fixture(scope="module")
def holed() -> Shape:
    square = np.array([[0, 0], [30, 0], [30, 20], [0, 20]], dtype=float)
    hole = np.array([[5, 5], [5, 15], [12, 15], [12, 5]], dtype=float)
    disc = np.column_stack([np.cos(np.linspace(0, 2 * np.pi, 33)[:-1]),
                            np.sin(np.linspace(0, 2 * np.pi, 33)[:-1])]) * 4 + [40, 10]
    return Shape.from_polygons([square, hole, disc])


@pytest.mark.parametrize("suffix", [".svg", ".dxf"])
def test_round_trip_keeps_area_bounds_and_outlines(tmp_path, holed, suffix):
    path = tmp_path / f"shape{suffix}"
    save(holed, path)
    back = load_shape(path)
    assert back.area() == pytest.approx(holed.area(), rel=1e-9)
    (lo, hi), (lo0, hi0) = back.bounds(), holed.bounds()
    assert hi - lo == pytest.approx(hi0 - lo0, abs=1e-9)
    if suffix == ".dxf":
        assert lo == pytest.approx(lo0, abs=1e-9)
    assert len(back.polygons()) == len(holed.polygons()) == 3


@pytest.mark.slow
@needs_openscad
def test_live_openscad_reads_our_svg_export_as_we_do(tmp_path, holed):
    save(holed, tmp_path / "ours.svg")
    theirs, ours = _openscad_shape(tmp_path, tmp_path / "ours.svg"), load_shape(tmp_path / "ours.svg")
    assert ours.area() == pytest.approx(theirs.area(), rel=2e-5)
    assert np.concatenate(ours.bounds()) == pytest.approx(np.concatenate(theirs.bounds()), abs=0.011)


def test_svg_view_box_origin_as_openscad_places_it(tmp_path):
    # OpenSCAD 2021.01 moves x by -min-x but y by +min-y; recorded from the binary.
    doc = '<rect x="0" y="0" width="10" height="10"/>'
    lo, hi = load_shape(_svg(tmp_path, doc, 'width="200mm" height="200mm" viewBox="-20 -50 100 100"')).bounds()
    assert list(lo) == pytest.approx([40, 280]) and list(hi) == pytest.approx([60, 300])
    attrs = 'width="200mm" height="100mm" viewBox="-20 -50 100 100" preserveAspectRatio="xMinYMin meet"'
    lo, hi = load_shape(_svg(tmp_path, doc, attrs)).bounds()
    assert list(lo) == pytest.approx([20, 140]) and list(hi) == pytest.approx([30, 150])


# -- readers on small documents ------------------------------------------------

def _svg(tmp_path, body: str, attrs: str = 'width="100mm" height="100mm" viewBox="0 0 100 100"') -> Path:
    path = tmp_path / "t.svg"
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" {attrs}>{body}</svg>')
    return path


def test_svg_y_axis_points_up_from_the_page_bottom(tmp_path):
    lo, hi = load_shape(_svg(tmp_path, '<rect x="10" y="0" width="20" height="30"/>')).bounds()
    assert list(lo) == pytest.approx([10, 70]) and list(hi) == pytest.approx([30, 100])


@pytest.mark.parametrize("transform, area, centre", [
    ("translate(10 5)", 100, (15, 90)),
    ("scale(2)", 400, (10, 90)),
    ("rotate(90 5 5)", 100, (5, 95)),
    ("matrix(1 0 0 3 0 0)", 300, (5, 85)),
    ("skewX(45)", 100, (10, 95)),
])
def test_svg_group_transforms(tmp_path, transform, area, centre):
    doc = f'<g transform="{transform}"><rect x="0" y="0" width="10" height="10"/></g>'
    shape = load_shape(_svg(tmp_path, doc))
    lo, hi = shape.bounds()
    assert shape.area() == pytest.approx(area)
    assert list((lo + hi) / 2) == pytest.approx(list(centre))


@pytest.mark.parametrize("d", ["M 0 0 L 10 0 L 10 10 L 0 10 Z", "m 0 0 l 10 0 l 0 10 l -10 0 z",
                               "M0,0H10V10H0Z", "m0 0h10v10h-10z"])
def test_svg_path_commands_absolute_and_relative(tmp_path, d):
    assert load_shape(_svg(tmp_path, f'<path d="{d}"/>')).area() == pytest.approx(100)


def test_svg_curves_use_twenty_segments(tmp_path):
    shape = load_shape(_svg(tmp_path, '<path d="M 0 50 C 10 60 20 60 30 50 Z"/>'))
    assert shape.n_vertices == 21


def test_svg_subpaths_of_one_path_are_even_odd(tmp_path):
    d = "M 0 0 L 10 0 L 10 10 L 0 10 Z M 2 2 L 8 2 L 8 8 L 2 8 Z"
    assert load_shape(_svg(tmp_path, f'<path d="{d}"/>')).area() == pytest.approx(64)


def test_svg_elements_are_united(tmp_path):
    doc = '<rect x="0" y="0" width="20" height="20"/><rect x="10" y="10" width="20" height="20"/>'
    assert load_shape(_svg(tmp_path, doc)).area() == pytest.approx(700)


# Small documents and the area OpenSCAD 2021.01 gives them (recorded from the binary).
OPENSCAD_QUIRKS = [
    ('<defs><rect x="0" y="0" width="5" height="5"/></defs>', 0),
    ('<rect id="r" x="0" y="0" width="5" height="5"/><use xlink:href="#r" x="50" y="0"/>', 25),
    ('<defs><g id="g"><rect x="0" y="0" width="5" height="5"/></g></defs><use xlink:href="#g"/>', 0),
    (('<g style="display:none"><rect x="100" y="0" width="5" height="5"/></g>'
      '<rect display="none" x="200" y="0" width="5" height="5"/>'), 50),
    ('<path fill-rule="nonzero" d="M 0 0 L 10 0 L 10 10 L 0 10 Z M 2 2 L 8 2 L 8 8 L 2 8 Z"/>', 64),
    ('<svg x="200" y="0"><rect x="0" y="0" width="5" height="5"/></svg>', 25),
    (('<symbol id="s"><rect x="0" y="0" width="5" height="5"/></symbol>'
      '<clipPath id="c"><rect x="10" y="0" width="5" height="5"/></clipPath>'
      '<mask id="m"><rect x="20" y="0" width="5" height="5"/></mask>'
      '<switch><rect x="30" y="0" width="5" height="5"/></switch>'
      '<a><rect x="40" y="0" width="5" height="5"/></a><text x="0" y="0">hi</text><defs/>'), 125),
]


@pytest.mark.parametrize("body, area", OPENSCAD_QUIRKS)
def test_svg_elements_openscad_draws_or_skips(tmp_path, body, area):
    # <defs>, <use> and <text> draw nothing; display:none and fill-rule are ignored; a nested
    # <svg>, <symbol>, <clipPath>, <mask>, <switch> and <a> are plain groups.
    attrs = 'xmlns:xlink="http://www.w3.org/1999/xlink"'
    assert load_shape(_svg(tmp_path, body, attrs)).area() == pytest.approx(area)


def test_svg_line_is_a_stroke_with_square_caps(tmp_path):
    shape = load_shape(_svg(tmp_path, '<line x1="10" y1="50" x2="30" y2="50" stroke-width="2"/>'))
    lo, hi = shape.bounds()
    assert shape.area() == pytest.approx(44)
    assert list(lo) == pytest.approx([9, 49]) and list(hi) == pytest.approx([31, 51])


@pytest.mark.parametrize("style, area", [
    ("stroke-linecap:butt", 40),
    ("stroke-linecap:square", 44),
    ("stroke-linecap:round", 40 + np.pi),
])
def test_svg_stroke_caps(tmp_path, style, area):
    doc = f'<path d="M 10 50 L 30 50" style="stroke-width:2;{style}"/>'
    # Round parts are polygons within Clipper's arc tolerance (2.5e-5 units here).
    assert load_shape(_svg(tmp_path, doc)).area() == pytest.approx(area, abs=1e-3)


@pytest.mark.parametrize("join, corner", [("miter", 1.0), ("round", np.pi / 4), ("bevel", 2 * np.sqrt(2) - 2)])
def test_svg_stroke_joins(tmp_path, join, corner):
    # A right-angle corner of a 2-wide butt-capped stroke: two 10 x 2 arms less the shared 1 x 1
    # square, plus the outer corner piece (a bevel is cut square, 1 from the vertex, as Clipper does).
    doc = f'<path d="M 10 50 L 20 50 L 20 60" style="stroke-width:2;stroke-linecap:butt;stroke-linejoin:{join}"/>'
    assert load_shape(_svg(tmp_path, doc)).area() == pytest.approx(39 + corner, abs=1e-3)


def test_svg_unitless_page_size_is_pixels_at_dpi(tmp_path):
    # OpenSCAD 2021.01: a unitless height counts at `dpi` (72); user units stay millimetres.
    path = _svg(tmp_path, '<rect x="10" y="10" width="20" height="10"/>', 'width="100" height="50"')
    lo, _ = load_shape(path).bounds()
    assert lo[1] == pytest.approx(50 * 25.4 / 72 - 20)
    assert load_shape(path, dpi=96).bounds()[0][1] == pytest.approx(50 * 25.4 / 96 - 20)


def test_dxf_bulge_makes_an_arc(tmp_path):
    text = ("0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n8\n0\n70\n1\n"
            "10\n0\n20\n0\n42\n1\n10\n10\n20\n0\n0\nENDSEC\n0\nEOF\n")
    (tmp_path / "b.dxf").write_text(text)
    # A bulge of 1 is a half circle on the chord: radius 5.
    shape = load_shape(tmp_path / "b.dxf", fn=64)
    assert shape.area() == pytest.approx(np.pi * 25 / 2, rel=2e-3)
    # A positive bulge turns counter-clockwise: from (0, 0) to (10, 0) it passes below.
    assert shape.bounds()[0][1] == pytest.approx(-5)
    # OpenSCAD 2021.01 ignores bulges and would draw the chord (no area at all here).


def test_dxf_polyline_with_vertices(tmp_path):
    vertex = "0\nVERTEX\n8\n0\n10\n{}\n20\n{}\n"
    body = "".join(vertex.format(x, y) for x, y in [(0, 0), (4, 0), (4, 3)])
    text = ("0\nSECTION\n2\nENTITIES\n0\nPOLYLINE\n8\n0\n66\n1\n70\n1\n" + body +
            "0\nSEQEND\n0\nENDSEC\n0\nEOF\n")
    (tmp_path / "p.dxf").write_text(text)
    assert load_shape(tmp_path / "p.dxf").area() == pytest.approx(6)


def test_dxf_open_lines_are_joined_into_an_outline(tmp_path):
    line = "0\nLINE\n8\n0\n10\n{}\n20\n{}\n11\n{}\n21\n{}\n"
    ends = [(0, 0, 10, 0), (10, 10, 10, 0), (10, 10, 0, 10), (0, 0.0004, 0, 10)]
    text = "0\nSECTION\n2\nENTITIES\n" + "".join(line.format(*e) for e in ends) + "0\nENDSEC\n0\nEOF\n"
    (tmp_path / "l.dxf").write_text(text)
    shape = load_shape(tmp_path / "l.dxf")
    assert shape.area() == pytest.approx(100, abs=0.01) and shape.n_vertices == 4


def _dxf_entities(*entities: str) -> str:
    return "0\nSECTION\n2\nENTITIES\n" + "".join(entities) + "0\nENDSEC\n0\nEOF\n"


def _groups(*pairs: object) -> str:
    return "".join(f"{code}\n{value}\n" for code, value in zip(pairs[::2], pairs[1::2]))


def test_dxf_spline_quarter_circle_closes_with_lines(tmp_path):
    # A rational quadratic B-spline with weights 1, sqrt(1/2), 1 is an exact quarter circle.
    spline = _groups(0, "SPLINE", 8, 0, 70, 12, 71, 2, 72, 6, 73, 3, 40, 0, 40, 0, 40, 0, 40, 1, 40, 1, 40, 1,
                     41, 1, 41, np.sqrt(0.5), 41, 1, 10, 10, 20, 0, 10, 10, 20, 10, 10, 0, 20, 10)
    lines = _groups(0, "LINE", 8, 0, 10, 0, 20, 10, 11, 0, 21, 0) + _groups(0, "LINE", 8, 0, 10, 0, 20, 0, 11, 10, 21, 0)
    (tmp_path / "s.dxf").write_text(_dxf_entities(spline, lines))
    shape = load_shape(tmp_path / "s.dxf")
    # 20 chords under the arc lose a sliver of about 1 - sin(x)/x of the sector, x = pi/40
    # (the parameter steps are not equal angles, hence the tolerance).
    assert shape.area() == pytest.approx(25 * np.pi * np.sin(np.pi / 40) / (np.pi / 40), rel=2e-5)
    assert shape.n_vertices == 22


def test_dxf_spline_with_wrong_knot_count_names_its_line(tmp_path):
    spline = _groups(0, "SPLINE", 8, 0, 71, 2, 40, 0, 40, 1, 10, 0, 20, 0, 10, 1, 20, 1, 10, 2, 20, 0)
    (tmp_path / "k.dxf").write_text(_dxf_entities(spline))
    with pytest.raises(FileFormatError, match=r"k\.dxf:6: SPLINE of degree 2 with 3 control points needs 6 knots"):
        load_shape(tmp_path / "k.dxf")


# -- errors --------------------------------------------------------------------

def test_dxf_bad_group_code_names_file_and_line(tmp_path):
    path = tmp_path / "bad.dxf"
    path.write_text("0\nSECTION\n2\nENTITIES\nzero\nLINE\n")
    with pytest.raises(FileFormatError, match=r"bad\.dxf:5: illegal group code 'zero'") as err:
        load_shape(path)
    assert err.value.line == 5


def test_dxf_line_without_an_end_names_its_line(tmp_path):
    path = tmp_path / "short.dxf"
    path.write_text("0\nSECTION\n2\nENTITIES\n0\nLINE\n10\n1\n20\n2\n0\nENDSEC\n0\nEOF\n")
    with pytest.raises(FileFormatError, match=r"short\.dxf:6: LINE needs both ends"):
        load_shape(path)


def test_svg_broken_xml_names_file_and_line(tmp_path):
    path = tmp_path / "bad.svg"
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg">\n<rect x="1"\n<g></svg>')
    with pytest.raises(FileFormatError, match=r"bad\.svg:3: not well-formed XML"):
        load_shape(path)


def test_svg_that_is_not_svg(tmp_path):
    path = tmp_path / "x.svg"
    path.write_text("<html/>")
    with pytest.raises(FileFormatError, match="not <svg>"):
        load_shape(path)


def test_missing_and_empty_files(tmp_path):
    with pytest.raises(FileFormatError, match="no such file"):
        load_shape(tmp_path / "none.dxf")
    (tmp_path / "empty.svg").write_text("")
    with pytest.raises(FileFormatError, match="empty"):
        load_shape(tmp_path / "empty.svg")


def test_load_shape_rejects_unknown_suffixes_and_options(tmp_path):
    assert set(SHAPE_READ_SUFFIXES) == {".svg", ".dxf"}
    with pytest.raises(InvalidArgument, match=r"\.svg, \.dxf"):
        load_shape(tmp_path / "a.stl")
    (tmp_path / "a.dxf").write_text("0\nEOF\n")
    with pytest.raises(InvalidArgument, match="does not take option dpi"):
        load_shape(tmp_path / "a.dxf", dpi=96)


# -- the live binary -----------------------------------------------------------

def _openscad_shape(tmp_path: Path, source: Path, args: str = "") -> Shape:
    scad = tmp_path / "import.scad"
    scad.write_text(f'import("{source}"{args});\n')
    out = tmp_path / "out.svg"
    subprocess.run(["openscad", "-o", str(out), str(scad)], capture_output=True, timeout=120, check=False)
    if not out.exists():
        return Shape()
    d = re.search(r'd="(.*?)"', out.read_text(), re.DOTALL)
    polygons = [np.array([[float(x), -float(y)] for x, y in re.findall(r"(-?[\d.e+-]+),(-?[\d.e+-]+)", sub)])
                for sub in (d.group(1).split("M")[1:] if d else [])]
    return Shape.from_polygons(polygons)


LIVE = sorted(f"dxf/{n}" for n in DXF_REFERENCE if n not in DXF_KNOWN) + \
    sorted(f"svg/{n}" for n in SVG_REFERENCE)


@pytest.mark.slow
@needs_openscad
@needs_testdata
@pytest.mark.parametrize("name", LIVE)
def test_live_openscad_import_agrees(tmp_path, name):
    theirs = _openscad_shape(tmp_path, TESTDATA / name)
    ours = load_shape(TESTDATA / name)
    assert ours.area() == pytest.approx(theirs.area(), rel=2e-5, abs=1e-3)
    assert np.concatenate(ours.bounds()) == pytest.approx(np.concatenate(theirs.bounds()), abs=0.011)


def _scad_args(options: dict) -> str:
    names = {"fn": "$fn", "fa": "$fa", "fs": "$fs"}
    text = {k: (f'"{v}"' if isinstance(v, str) else str(list(v)) if isinstance(v, tuple) else
                str(v).lower() if isinstance(v, bool) else str(v)) for k, v in options.items()}
    return "".join(f", {names.get(k, k)}={v}" for k, v in text.items())


@pytest.mark.slow
@needs_openscad
@needs_testdata
@pytest.mark.parametrize("name, options, expected", OPTION_REFERENCE,
                         ids=[f"{n}-{o}" for n, o, _ in OPTION_REFERENCE])
def test_live_openscad_import_options_agree(tmp_path, name, options, expected):
    theirs = _openscad_shape(tmp_path, TESTDATA / name, _scad_args(options))
    assert theirs.area() == pytest.approx(expected[0], rel=2e-5, abs=1e-3)


@pytest.mark.slow
@needs_openscad
@pytest.mark.parametrize("body, area", OPENSCAD_QUIRKS)
def test_live_openscad_quirks_agree(tmp_path, body, area):
    attrs = 'xmlns:xlink="http://www.w3.org/1999/xlink"'
    assert _openscad_shape(tmp_path, _svg(tmp_path, body, attrs)).area() == pytest.approx(area)
