"""surface() against OpenSCAD 2021.01: recorded volumes, bounds and vertex counts, a live check, errors."""

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from solidgen.errors import FileFormatError, InvalidArgument
from solidgen.geom.surface import read_heights, surface

ROOT = Path("/usr/share/openscad")
needs_testdata = pytest.mark.skipif(not (ROOT / "testdata").is_dir(),
                                    reason="OpenSCAD's test data (Debian openscad-testing-data) is not installed")

# (file, center, invert): (volume, vertices, (xmin, ymin, zmin, xmax, ymax, zmax)) from
# OpenSCAD 2021.01's OFF export of surface(file, center, invert).
SURFACE_REFERENCE = {
    ('testdata/scad/3D/features/surface-simple.dat', False, False): (2.5, 9, (0, 0, -1, 1, 1, 3)),
    ('testdata/scad/3D/features/surface-simple.dat', True, False): (2.5, 9, (-0.5, -0.5, -1, 0.5, 0.5, 3)),
    ('testdata/scad/3D/features/surface-simple.dat', False, True): (2.5, 9, (0, 0, -1, 1, 1, 3)),
    ('testdata/scad/3D/features/surface-simple2.dat', False, False): (2.5, 9, (0, 0, -1, 1, 1, 3)),
    ('testdata/scad/3D/features/surface-simple2.dat', True, False): (2.5, 9, (-0.5, -0.5, -1, 0.5, 0.5, 3)),
    ('testdata/scad/3D/features/surface-simple2.dat', False, True): (2.5, 9, (0, 0, -1, 1, 1, 3)),
    ('testdata/scad/3D/features/surface.dat', False, False): (21785.62173, 4321, (0, 0, -10.9927, 45, 45, 9.96117)),
    ('testdata/scad/3D/features/surface.dat', True, False): (21785.62173, 4321, (-22.5, -22.5, -10.9927, 22.5, 22.5, 9.96117)),
    ('testdata/scad/3D/features/surface.dat', False, True): (21785.62173, 4321, (0, 0, -10.9927, 45, 45, 9.96117)),
    ('testdata/scad/3D/issues/issue1223.dat', False, False): (25.75, 21, (0, 0, 0, 2, 2, 9)),
    ('testdata/scad/3D/issues/issue1223.dat', True, False): (25.75, 21, (-1, -1, 0, 1, 1, 9)),
    ('testdata/scad/3D/issues/issue1223.dat', False, True): (25.75, 21, (0, 0, 0, 2, 2, 9)),
    ('testdata/scad/3D/issues/issue1223b.dat', False, False): (16.5, 37, (0, 0, -1, 3, 3, 2)),
    ('testdata/scad/3D/issues/issue1223b.dat', True, False): (16.5, 37, (-1.5, -1.5, -1, 1.5, 1.5, 2)),
    ('testdata/scad/3D/issues/issue1223b.dat', False, True): (16.5, 37, (0, 0, -1, 3, 3, 2)),
    ('examples/Old/example010.dat', False, False): (21785.62173, 4321, (0, 0, -10.9927, 45, 45, 9.96117)),
    ('examples/Old/example010.dat', True, False): (21785.62173, 4321, (-22.5, -22.5, -10.9927, 22.5, 22.5, 9.96117)),
    ('examples/Old/example010.dat', False, True): (21785.62173, 4321, (0, 0, -10.9927, 45, 45, 9.96117)),
    ('testdata/image/smiley.png', False, False): (3003250.795, 80397, (0, 0, -1, 199, 199, 100)),
    ('testdata/image/smiley.png', True, False): (3003250.795, 80397, (-99.5, -99.5, -1, 99.5, 99.5, 100)),
    ('testdata/image/smiley.png', False, True): (1036058.427, 80397, (0, 0, -100.608, 199, 199, 0.392157)),
    ('testdata/image/black-white-gradient.png', False, False): (2004057.657, 80397, (0, 0, -0.607843, 199, 199, 99.6078)),
    ('testdata/image/black-white-gradient.png', True, False): (2004057.657, 80397, (-99.5, -99.5, -0.607843, 99.5, 99.5, 99.6078)),
    ('testdata/image/black-white-gradient.png', False, True): (2004197.178, 80397, (0, 0, -100.216, 199, 199, 0)),
}


@needs_testdata
@pytest.mark.parametrize("key", sorted(SURFACE_REFERENCE), ids=lambda k: f"{Path(k[0]).name}-c{int(k[1])}-i{int(k[2])}")
def test_surface_matches_openscad(key):
    name, center, invert = key
    volume, vertices, bounds = SURFACE_REFERENCE[key]
    solid = surface(ROOT / name, center=center, invert=invert)
    # OpenSCAD's OFF keeps 6 significant digits, hence the tolerance on volume.
    assert solid.volume() == pytest.approx(volume, rel=2e-5)
    assert np.concatenate(solid.bounds()) == pytest.approx(np.array(bounds), abs=1e-3)
    assert solid.n_vertices == vertices
    assert solid.is_watertight() and solid.genus() == 0


def test_dat_grid_and_base(tmp_path):
    (tmp_path / "h.dat").write_text("# heights\n1 2 3\n\n4 5 6\n")
    z = read_heights(tmp_path / "h.dat")
    assert z.tolist() == [[1, 2, 3], [4, 5, 6]]
    solid = surface(tmp_path / "h.dat")
    lo, hi = solid.bounds()
    # The base is at min(heights) - 1 = 0 (never above 0); x runs over columns, y over rows.
    assert list(lo) == pytest.approx([0, 0, 0]) and list(hi) == pytest.approx([2, 1, 6])
    # Each cell is four triangles to a centre at the mean height: exact volume is the mean of the fans.
    assert solid.volume() == pytest.approx(7.0)


def test_dat_short_rows_are_padded_with_zero(tmp_path):
    (tmp_path / "h.dat").write_text("1 2 3\n4\n")
    assert read_heights(tmp_path / "h.dat").tolist() == [[1, 2, 3], [4, 0, 0]]


def test_center_moves_the_grid_not_the_heights(tmp_path):
    (tmp_path / "h.dat").write_text("5 5 5\n5 5 5\n5 5 5\n")
    lo, hi = surface(tmp_path / "h.dat", center=True).bounds()
    assert list(lo) == pytest.approx([-1, -1, 0]) and list(hi) == pytest.approx([1, 1, 5])


def test_png_luminance_and_invert(tmp_path):
    pil = pytest.importorskip("PIL.Image")
    img = pil.new("RGB", (2, 2))
    img.putdata([(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)])
    img.save(tmp_path / "p.png")
    z = read_heights(tmp_path / "p.png")
    # The image's top row is the far (largest y) row.
    expected = np.array([[0.0722, 1.0], [0.2126, 0.7152]]) * 100
    assert z == pytest.approx(expected, abs=1e-9)
    # OpenSCAD 2021.01 inverts as 1 - pixel on the 0..255 scale.
    inv = read_heights(tmp_path / "p.png", invert=True)
    assert inv == pytest.approx(100 / 255 * (1 - expected * 2.55), abs=1e-9)


def _png(path: Path, kind: str) -> Path:
    pil = pytest.importorskip("PIL.Image")
    if kind == "grey16":
        pil.fromarray((np.arange(12).reshape(3, 4) * 5000).astype(np.uint16)).save(path)
    elif kind == "palette":
        img = pil.new("P", (2, 2))
        img.putpalette([255, 0, 0, 0, 255, 0, 0, 0, 255, 200, 200, 200])
        img.putdata([0, 1, 2, 3])
        img.save(path)
    else:
        pil.fromarray((np.arange(9).reshape(3, 3) * 30).astype(np.uint8)).convert("LA").save(path)
    return path


# Volume and top of OpenSCAD 2021.01's surface() of these small images (lodepng reads them as 8-bit RGBA).
PNG_MODES = {"grey16": (257.7647266666666, 83.9216), "palette": (44.607833333333325, 78.4314),
             "grey_alpha": (192.2352, 94.1176)}


@pytest.mark.parametrize("kind", sorted(PNG_MODES))
def test_png_modes_match_openscad(tmp_path, kind):
    volume, top = PNG_MODES[kind]
    solid = surface(_png(tmp_path / f"{kind}.png", kind))
    assert solid.volume() == pytest.approx(volume, rel=1e-6)
    assert solid.bounds()[1][2] == pytest.approx(top, abs=1e-4)


def test_bad_number_names_file_and_line(tmp_path):
    (tmp_path / "bad.dat").write_text("# c\n1 2\n3 x\n")
    with pytest.raises(FileFormatError, match=r"bad\.dat:3: illegal value 'x'") as err:
        surface(tmp_path / "bad.dat")
    assert err.value.line == 3


def test_missing_file_and_bad_convexity(tmp_path):
    with pytest.raises(FileFormatError, match="no such file"):
        surface(tmp_path / "none.dat")
    (tmp_path / "h.dat").write_text("1 2\n3 4\n")
    with pytest.raises(InvalidArgument, match="convexity"):
        surface(tmp_path / "h.dat", convexity=0)


def test_a_single_row_is_empty(tmp_path):
    (tmp_path / "h.dat").write_text("1 2 3\n")
    assert surface(tmp_path / "h.dat").is_empty()


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("openscad") is None, reason="the openscad binary is not installed")
def test_live_openscad_surface_agrees(tmp_path):
    from solidgen.io import load

    (tmp_path / "h.dat").write_text("# live\n0 1 2 3\n-2 4 1 0\n3 3 -1 2\n")
    (tmp_path / "s.scad").write_text('surface("h.dat", center=true);\n')
    subprocess.run(["openscad", "-o", str(tmp_path / "s.off"), str(tmp_path / "s.scad")],
                   capture_output=True, timeout=120, check=True)
    theirs = load(tmp_path / "s.off")
    ours = surface(tmp_path / "h.dat", center=True)
    assert ours.volume() == pytest.approx(theirs.volume(), rel=1e-5)
    assert np.concatenate(ours.bounds()) == pytest.approx(np.concatenate(theirs.bounds()), abs=1e-5)
    assert ours.n_vertices == theirs.n_vertices
