"""`solidgen terrain`, `noise` and `fractal`, and the heightfield()/planet()/menger_sponge() .scad modules."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from solidgen.cli.main import app
from solidgen.geom.solid import Solid
from solidgen.io import load
from solidgen.scad.evaluator import evaluate_source

runner = CliRunner()


def _run(*args: object):
    result = runner.invoke(app, [str(a) for a in args])
    return result


def test_terrain_solid_stl_is_watertight(tmp_path) -> None:
    out = tmp_path / "t.stl"
    result = _run("terrain", "-o", out, "--size", 65, "--feature", 30, "--amplitude", 8, "--solid",
                  "--thermal", 5, "--seed", 4)
    assert result.exit_code == 0, result.output
    mesh = load(out)
    assert mesh.merged(1e-6).is_watertight()
    assert Solid.from_mesh(mesh.merged(1e-6)).volume() > 0


def test_terrain_adaptive_solid_is_watertight(tmp_path) -> None:
    out = tmp_path / "a.3mf"
    result = _run("terrain", "-o", out, "--size", 65, "--adaptive", 0.3, "--solid", "--seed", 6)
    assert result.exit_code == 0, result.output
    mesh = load(out).merged(1e-6)
    assert mesh.is_watertight() and mesh.n_faces < 2 * 64 * 64


def test_terrain_adaptive_reports_its_ratio_and_pictures_show_water(tmp_path) -> None:
    out = tmp_path / "t.obj"
    result = _run("terrain", "-o", out, "--size", 129, "--adaptive", 0.5, "--seed", 1)
    assert result.exit_code == 0, result.output
    assert "fewer than the grid" in result.output
    assert load(out).n_faces < 2 * 128 * 128
    pic = tmp_path / "t.png"
    result = _run("terrain", "-o", pic, "--size", 65, "--water", 0.0, "--imgsize", "160,120", "--seed", 2)
    assert result.exit_code == 0, result.output
    image = np.asarray(Image.open(pic).convert("RGB")).astype(int)
    assert image.shape == (120, 160, 3)
    bluish = (image[..., 2] > image[..., 0] + 40).mean()
    assert bluish > 0.05
    top = tmp_path / "map.png"
    assert _run("terrain", "-o", top, "--size", 65, "--map", "--water", 0.0).exit_code == 0
    assert Image.open(top).size == (65, 65)


def test_terrain_bad_input_is_one_clear_error(tmp_path) -> None:
    result = _run("terrain", "-o", tmp_path / "t.xyz")
    assert result.exit_code != 0 and "solidgen terrain writes" in str(result.exception)
    result = _run("terrain", "-o", tmp_path / "t.stl", "--method", "diamond-square", "--size", 100)
    assert "2^n + 1" in str(result.exception)
    assert not (tmp_path / "t.stl").exists()


@pytest.mark.parametrize("kind", ["noise", "fbm", "turbulence", "ridged", "warp"])
def test_noise_pictures(tmp_path, kind: str) -> None:
    out = tmp_path / f"{kind}.png"
    result = _run("noise", "-o", out, "--kind", kind, "--size", "96,64", "--scale", 24, "--seed", 3)
    assert result.exit_code == 0, result.output
    grey = np.asarray(Image.open(out).convert("L")).astype(float)
    assert grey.shape == (64, 96) and grey.std() > 8


def test_tileable_noise_picture_wraps(tmp_path) -> None:
    out = tmp_path / "tile.png"
    assert _run("noise", "-o", out, "--tileable", "--size", "128,128", "--scale", 32).exit_code == 0
    g = np.asarray(Image.open(out).convert("L")).astype(float)
    seam = np.abs(g[:, 0] - g[:, -1]).mean()            # across the wrap
    inside = np.abs(np.diff(g, axis=1)).mean()           # between ordinary neighbours
    assert seam < 2.5 * inside


@pytest.mark.parametrize("args,suffix", [
    (("mandelbrot", "--size", "80,60"), ".png"), (("koch", "--level", 3), ".svg"),
    (("menger", "--level", 2), ".stl"), (("diamond-square", "--level", 5), ".png")])
def test_fractal_outputs(tmp_path, args: tuple, suffix: str) -> None:
    out = tmp_path / f"f{suffix}"
    result = _run("fractal", *args, "-o", out)
    assert result.exit_code == 0, result.output
    assert out.stat().st_size > 100
    if suffix == ".stl":
        assert load(out).merged(1e-6).is_watertight()


def test_scad_extension_modules_make_solids() -> None:
    result = evaluate_source("heightfield(size=33, feature=12, amplitude=4, seed=2, base=-6);")
    solid = result.root.solid()
    assert solid.is_watertight() and solid.volume() > 32 * 32 * 2
    sponge = evaluate_source("menger_sponge(level=2, size=9, center=true);").root.solid()
    assert sponge.volume() == pytest.approx(729 * (20 / 27) ** 2)
    lo, _ = sponge.bounds()
    assert lo[0] == pytest.approx(-4.5)
    world = evaluate_source("planet(r=5, subdivisions=3, seed=1);").root.solid()
    assert world.is_watertight()


def test_noise_gif_loops_seamlessly(tmp_path) -> None:
    out = tmp_path / "loop.gif"
    result = _run("noise", "-o", out, "--size", "48,32", "--frames", 8, "--scale", 16, "--octaves", 3)
    assert result.exit_code == 0, result.output
    gif = Image.open(out)
    frames = []
    for k in range(gif.n_frames):
        gif.seek(k)
        frames.append(np.asarray(gif.convert("L")).astype(float))
    assert len(frames) == 8
    steps = [np.abs(frames[(k + 1) % 8] - frames[k]).mean() for k in range(8)]
    # The wrap from the last frame to the first is an ordinary step, not a jump.
    assert steps[-1] < 2.0 * np.mean(steps[:-1]) and np.mean(steps) > 1.0


def test_errors_print_one_line_and_exit_1(tmp_path) -> None:
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", "noise", "-o", str(tmp_path / "n.png"),
                           "--kind", "worley"], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 1
    assert proc.stderr.startswith("ERROR: --kind must be one of") and "Traceback" not in proc.stderr
