"""`solidgen sdf` and `solidgen slice` end to end, in real subprocesses."""

import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

from solidgen.io import load
from solidgen.volume.voxels import VoxelGrid

MODEL = """\
from solidgen import param
from solidgen.volume.sdf import box, cylinder, sphere

r = param("r", 1.0)
model = (sphere(r) & box(1.5 * r)) - cylinder(0.4 * r, 4 * r)
"""


def run(*args):
    return subprocess.run([sys.executable, "-m", "solidgen.cli.entry", *map(str, args)],
                          capture_output=True, text=True, timeout=120)


@pytest.fixture
def model(tmp_path):
    path = tmp_path / "model.py"
    path.write_text(MODEL)
    return path


def test_sdf_writes_a_watertight_mesh_with_parameters(model, tmp_path):
    out = tmp_path / "part.stl"
    proc = run("sdf", model, "-o", out, "--resolution", "48", "-D", "r=2")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"{out}: ") and "watertight" in proc.stdout
    mesh = load(out)
    assert mesh.is_watertight()
    lo, hi = mesh.bounds()
    assert np.allclose(hi - lo, 3.0, atol=0.05)  # the box of side 1.5 r clips the sphere


def test_sdf_to_voxels_and_slice_outputs(model, tmp_path):
    grid_path = tmp_path / "part.npz"
    assert run("sdf", model, "-o", grid_path, "--resolution", "32").returncode == 0
    grid = VoxelGrid.load(grid_path)
    assert grid.shape == (32, 32, 32) and grid.is_occupancy
    folder = tmp_path / "slices"
    proc = run("slice", grid_path, "-o", folder, "--step", "4", "--pixel", "2")
    assert proc.returncode == 0, proc.stderr
    files = sorted(folder.glob("slice_*.png"))
    assert [f.name for f in files] == [f"slice_{i:02d}.png" for i in range(0, 32, 4)]
    middle = np.asarray(Image.open(folder / "slice_16.png"))
    assert middle.shape == (64, 64, 3)
    # The middle slice: a square with a round hole, white on black.
    assert middle[32, 32].tolist() == [0, 0, 0] and middle[32, 8].tolist() == [255, 255, 255]
    xray = tmp_path / "xray.png"
    assert run("slice", grid_path, "-o", xray, "--mode", "xray", "--axis", "x").returncode == 0
    picture = np.asarray(Image.open(xray))
    assert picture[0, 0, 0] == 0 and picture.max() == 230  # densest ray absorbs 90%


def test_errors_are_one_line(model, tmp_path):
    proc = run("sdf", model, "-o", tmp_path / "part.xyz")
    assert proc.returncode == 1 and proc.stderr.startswith("ERROR: -o ") and "Traceback" not in proc.stderr
    plain = tmp_path / "plain.py"
    plain.write_text("from solidgen import cube\nmodel = cube(1)\n")
    proc = run("sdf", plain, "-o", tmp_path / "p.stl")
    assert proc.returncode == 1 and "not an SDF" in proc.stderr
    proc = run("slice", tmp_path / "missing.npz", "-o", tmp_path / "m.png", "--mode", "montage")
    assert proc.returncode == 1 and proc.stderr.strip() == f"ERROR: no such file: {tmp_path / 'missing.npz'}"
