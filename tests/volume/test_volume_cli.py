"""`solidgen voxelize`, `solidgen repair` and `solidgen tetra` end to end."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from solidgen import api, io
from solidgen.cli.main import app
from solidgen.geom.mesh import Mesh
from solidgen.volume import messy
from solidgen.volume.voxels import VoxelGrid

runner = CliRunner()


@pytest.fixture(scope="module")
def messy_stl(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, float]:
    ball = api.sphere(1, fn=40).solid().to_mesh()
    bad = messy.flip_faces(messy.cut_holes(Mesh.concatenate([ball, ball]), 3, radius=0.03, seed=1), 0.05)
    path = tmp_path_factory.mktemp("cli") / "messy.stl"
    io.save(bad, path)
    return path, ball.volume()


def test_repair_writes_a_closed_manifold(messy_stl: tuple[Path, float], tmp_path: Path) -> None:
    source, volume = messy_stl
    out = tmp_path / "clean.stl"
    result = runner.invoke(app, ["repair", str(source), "-o", str(out), "--resolution", "48"])
    assert result.exit_code == 0, result.output
    assert "closed manifold" in result.output and "boundary" in result.output
    clean = io.load(out)
    assert clean.is_watertight()
    assert clean.volume() == pytest.approx(volume, rel=0.03)


def test_voxelize_to_grid_and_to_mesh(messy_stl: tuple[Path, float], tmp_path: Path) -> None:
    source, volume = messy_stl
    grid_path = tmp_path / "grid.npz"
    result = runner.invoke(app, ["voxelize", str(source), "-o", str(grid_path), "--resolution", "32"])
    assert result.exit_code == 0, result.output
    grid = VoxelGrid.load(grid_path)
    assert grid.shape == (34, 34, 34)
    assert grid.volume == pytest.approx(volume, rel=0.05)
    parity = tmp_path / "parity.npz"
    runner.invoke(app, ["voxelize", str(source), "-o", str(parity), "--resolution", "32", "--method", "parity"])
    assert VoxelGrid.load(parity).count < 0.5 * grid.count  # the doubled surface cancels out
    surface = tmp_path / "voxels.stl"
    result = runner.invoke(app, ["voxelize", str(source), "-o", str(surface), "--resolution", "16",
                                 "--method", "rays", "--mode", "conservative"])
    assert result.exit_code == 0, result.output
    assert io.load(surface).is_watertight()


def test_tetra_writes_vtk_and_medit(tmp_path: Path) -> None:
    pytest.importorskip("tetgen")
    model = tmp_path / "ball.stl"
    io.save(api.sphere(1, fn=12).solid(), model)
    for name in ("ball.vtk", "ball.mesh", "ball.npz"):
        out = tmp_path / name
        result = runner.invoke(app, ["tetra", str(model), "-o", str(out), "--engine", "tetgen",
                                     "--max-volume", "0.05", "--radius-edge-ratio", "1.5"])
        assert result.exit_code == 0, result.output
        assert "tets" in result.output and "radius-edge" in result.output
    vtk = (tmp_path / "ball.vtk").read_text().splitlines()
    n_tets = int(next(line for line in vtk if line.startswith("CELL_TYPES")).split()[1])
    data = np.load(tmp_path / "ball.npz")
    assert data["tets"].shape == (n_tets, 4)
    medit = (tmp_path / "ball.mesh").read_text().split()
    assert medit[medit.index("Tetrahedra") + 1] == str(n_tets)


def test_bad_output_suffix_is_an_error_without_traceback(messy_stl: tuple[Path, float], tmp_path: Path) -> None:
    source, _ = messy_stl
    proc = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", "repair", str(source), "-o",
                           str(tmp_path / "clean.png")], capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 1
    assert "ERROR:" in proc.stderr and "cannot write a repaired mesh as .png" in proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "clean.png").exists()
