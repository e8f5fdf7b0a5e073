"""The `solidgen` command end to end, in real subprocesses."""

import subprocess
import sys

import numpy as np
import pytest

from solidgen.io import load

MODEL = """\
from solidgen import *
size = param("size", 10)
model = cube(size) - sphere(size * 0.6)
"""


def run(*args, cwd=None):
    proc = subprocess.run([sys.executable, "-m", "solidgen.cli.main", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=120)
    return proc


@pytest.fixture
def model(tmp_path):
    path = tmp_path / "model.py"
    path.write_text(MODEL)
    return path


def test_render_to_stl_and_parameters(model, tmp_path):
    out = tmp_path / "x.stl"
    proc = run("render", model, "-o", out, "-D", "size=20")
    assert proc.returncode == 0, proc.stderr
    mesh = load(out).merged()
    lo, hi = mesh.bounds()
    assert hi - lo == pytest.approx([20, 20, 20], rel=1e-6)
    assert mesh.is_watertight()


@pytest.mark.parametrize("suffix", [".obj", ".off", ".ply", ".3mf", ".glb"])
def test_render_mesh_formats(model, tmp_path, suffix):
    out = tmp_path / f"x{suffix}"
    assert run("render", model, "-o", out).returncode == 0
    assert load(out).merged().is_watertight()


def test_render_png_has_model_in_frame(model, tmp_path):
    from PIL import Image

    out = tmp_path / "x.png"
    proc = run("render", model, "-o", out, "--imgsize", "320,240", "--edges", "--axes")
    assert proc.returncode == 0, proc.stderr
    img = np.asarray(Image.open(out).convert("RGB")).astype(int)
    assert img.shape == (240, 320, 3)
    background = img[0, 0]
    fg = np.abs(img - background).sum(axis=2) > 30
    assert 0.1 < fg.mean() < 0.9


def test_render_csg_dump(model, tmp_path):
    out = tmp_path / "x.csg"
    assert run("render", model, "-o", out).returncode == 0
    text = out.read_text()
    assert text.startswith("difference() {")
    assert "sphere($fn = 0, $fa = 12, $fs = 2, r = 6);" in text


def test_2d_model_to_svg_and_dxf(tmp_path):
    path = tmp_path / "flat.py"
    path.write_text("from solidgen import *\nshow(square(10) - circle(3).translate([5, 5]))\n")
    for suffix in (".svg", ".dxf", ".png"):
        proc = run("render", path, "-o", tmp_path / f"flat{suffix}")
        assert proc.returncode == 0, proc.stderr
    assert "<path" in (tmp_path / "flat.svg").read_text()


def test_info_reports_measures(model, tmp_path):
    proc = run("info", model)
    assert proc.returncode == 0
    assert "volume" in proc.stdout and "watertight  yes" in proc.stdout
    assert "genus       0" in proc.stdout


def test_convert_keeps_an_open_mesh(tmp_path):
    src = tmp_path / "open.off"
    src.write_text("OFF\n4 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n")
    dst = tmp_path / "open.stl"
    assert run("convert", src, dst).returncode == 0
    assert load(dst).n_faces == 3
    proc = run("info", src)
    assert "3 open edges" in proc.stdout


@pytest.mark.parametrize("content,expected", [
    ("from solidgen import *\nmodel = cube(1) +\n", "model.py:2:"),
    ("from solidgen import *\nmodel = cube([1, 2])\n", "model.py:2: cube size needs"),
    ("x = 1\n", "defines no model"),
    ("raise RuntimeError('boom')\n", "RuntimeError: boom"),
])
def test_bad_models_fail_cleanly(tmp_path, content, expected):
    path = tmp_path / "model.py"
    path.write_text(content)
    out = tmp_path / "out.stl"
    proc = run("render", path, "-o", out)
    assert proc.returncode == 1
    assert expected in proc.stderr
    assert "Traceback (most recent call last)" not in proc.stderr or "RuntimeError" in expected
    assert not out.exists()


def test_errors_have_no_traceback_unless_debug(tmp_path):
    bad = tmp_path / "bad.stl"
    bad.write_bytes(b"\x00" * 90)
    proc = run("info", bad)
    assert proc.returncode == 1 and "bad.stl" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert "Traceback" in run("--debug", "info", bad).stderr


def test_failed_render_keeps_the_old_output(model, tmp_path):
    out = tmp_path / "keep.stl"
    assert run("render", model, "-o", out).returncode == 0
    before = out.read_bytes()
    broken = tmp_path / "broken.py"
    broken.write_text("from solidgen import *\nmodel = cube([1])\n")
    assert run("render", broken, "-o", out).returncode == 1
    assert out.read_bytes() == before


def test_unknown_suffix_and_missing_file(model, tmp_path):
    proc = run("render", model, "-o", tmp_path / "x.xyz")
    assert proc.returncode == 1 and "unknown suffix '.xyz'" in proc.stderr
    proc = run("render", tmp_path / "missing.py", "-o", tmp_path / "x.stl")
    assert proc.returncode == 1 and "no such file" in proc.stderr


def test_demo_writes_models_and_pictures(tmp_path):
    proc = run("demo", tmp_path / "demo", "--imgsize", "200,150")
    assert proc.returncode == 0, proc.stderr
    files = {p.name for p in (tmp_path / "demo").iterdir()}
    assert {"README.md", "csg_classic.png", "csg_classic.3mf", "menger_sponge.stl"} <= files
    sponge = load(tmp_path / "demo" / "menger_sponge.stl").merged()
    assert sponge.volume() == pytest.approx(8000, rel=1e-6)
    colours = load(tmp_path / "demo" / "csg_classic.3mf").face_colors
    assert colours is not None and len(np.unique(colours, axis=0)) >= 3


def test_version():
    proc = run("--version")
    assert proc.returncode == 0 and proc.stdout.startswith("solidgen ")


def test_usage_errors_exit_2_with_a_message(model):
    proc = run("render", model)
    assert proc.returncode == 2
    assert "-o" in proc.stderr and "Traceback" not in proc.stderr
