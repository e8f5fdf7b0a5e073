"""`solidgen animate`: GIFs, numbered frames and mesh sequences; bad input is one ERROR line."""

import subprocess
import sys

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

from solidgen.cli.main import app
from solidgen.errors import SolidgenError
from solidgen.io import load
from solidgen.procedural.sim.frames import frame_paths, save_animation

runner = CliRunner()


def gif_frames(path):
    with Image.open(path) as im:
        frames = []
        for i in range(im.n_frames):
            im.seek(i)
            frames.append(np.asarray(im.convert("RGB")))
        return frames


def test_life_gif_of_a_glider_gun(tmp_path):
    out = tmp_path / "gun.gif"
    result = runner.invoke(app, ["animate", "life", "-o", str(out), "--frames", "12", "--pattern", "gosper-gun",
                                 "--edges", "fixed", "--cell", "3", "--imgsize", "150,90", "--steps", "5"])
    assert result.exit_code == 0, result.output
    frames = gif_frames(out)
    assert len(frames) == 12 and frames[0].shape == (90, 150, 3)
    dark = [int((f.sum(axis=2) < 300).sum()) for f in frames]
    assert dark[0] == 36 * 9                       # 36 live cells of 3x3 pixels
    assert dark[-1] > dark[0]                      # gliders have been fired


def test_boids_3d_writes_frames_and_meshes(tmp_path):
    out = tmp_path / "frames"
    meshes = tmp_path / "meshes"
    result = runner.invoke(app, ["animate", "boids", "-o", str(out), "--frames", "3", "--dims", "3",
                                 "--count", "50", "--imgsize", "160,120", "--meshes", str(meshes),
                                 "--mesh-format", "obj"])
    assert result.exit_code == 0, result.output
    pngs = sorted(out.glob("frame_*.png"))
    objs = sorted(meshes.glob("frame_*.obj"))
    assert [p.name for p in pngs] == ["frame_0000.png", "frame_0001.png", "frame_0002.png"]
    assert len(objs) == 3
    mesh = load(objs[0])
    assert mesh.n_faces >= 50 * 6 and mesh.is_watertight()
    image = np.asarray(Image.open(pngs[0]))
    assert image.shape == (120, 160, 3) and len(np.unique(image.reshape(-1, 3), axis=0)) > 10


@pytest.mark.parametrize("kind, extra", [
    ("boids", ["--count", "60"]), ("life3d", ["--grid", "16", "--steps", "3"]), ("particles", ["--count", "200"]),
    ("clouds", []), ("flame", []), ("blob", []),
])
def test_every_kind_animates(tmp_path, kind, extra):
    out = tmp_path / f"{kind}.gif"
    result = runner.invoke(app, ["animate", kind, "-o", str(out), "--frames", "3", "--imgsize", "96,64", *extra])
    assert result.exit_code == 0, result.output
    frames = gif_frames(out)
    assert len(frames) == 3 and frames[0].shape == (64, 96, 3)
    assert frames[0].std() > 3        # there is a picture, not a blank


def test_same_seed_same_animation(tmp_path):
    args = ["animate", "boids", "--frames", "4", "--count", "80", "--imgsize", "80,80"]
    for name, seed in (("a", "1"), ("b", "1"), ("c", "2")):
        assert runner.invoke(app, [*args, "-o", str(tmp_path / f"{name}.gif"), "--seed", seed]).exit_code == 0
    a, b, c = (gif_frames(tmp_path / f"{n}.gif") for n in "abc")
    assert all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


def test_numbered_png_names(tmp_path):
    frames = [np.full((4, 5, 3), i * 40, np.uint8) for i in range(3)]
    written = save_animation(frames, tmp_path / "shot.png")
    assert [p.name for p in written] == ["shot_0000.png", "shot_0001.png", "shot_0002.png"]
    assert np.asarray(Image.open(written[2]))[0, 0, 0] == 80
    assert frame_paths(tmp_path / "dir", 12000)[-1].name == "frame_11999.png"


@pytest.mark.parametrize("args, message", [
    (["animate", "swarm", "-o", "x.gif"], "unknown animation 'swarm'"),
    (["animate", "life", "-o", "x.mp4"], "write .gif"),
    (["animate", "life", "-o", "x.gif", "--rule", "B9/S23"], "B/S notation"),
    (["animate", "life", "-o", "x.gif", "--frames", "0"], "--frames"),
    (["animate", "life", "-o", "x.gif", "--meshes", "m"], "2D and has no meshes"),
    (["animate", "boids", "-o", "x.gif", "--dims", "4"], "--dims"),
    (["animate", "blob", "-o", "x.gif", "--meshes", "m", "--mesh-format", "dae"], "--mesh-format .dae"),
    (["animate", "scad", "-o", "x.gif"], "needs a .scad file"),
])
def test_bad_input_raises_solidgen_errors(tmp_path, monkeypatch, args, message):
    monkeypatch.chdir(tmp_path)
    result = runner.invoke(app, [*args, "--imgsize", "32,32"])
    assert isinstance(result.exception, SolidgenError) and message in str(result.exception)
    assert not (tmp_path / "x.gif").exists()


@pytest.mark.parametrize("args, message", [
    (["animate", "life", "-o", "x.gif", "--rule", "B9/S23"], "B/S notation"),
    (["animate", "life", "-o", "x.gif", "--meshes", "m"], "2D and has no meshes"),
])
def test_the_command_prints_one_error_line(tmp_path, args, message):
    proc = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", *args, "--imgsize", "32,32"],
                          cwd=tmp_path, capture_output=True, text=True, check=False)
    assert proc.returncode == 1
    assert proc.stderr.startswith("ERROR: ") and message in proc.stderr
    assert "Traceback" not in proc.stderr and proc.stderr.count("\n") == 1
    assert not (tmp_path / "x.gif").exists()


def test_scad_model_animated_by_t(tmp_path):
    model = tmp_path / "grow.scad"
    model.write_text("rotate([0, 0, 360 * $t]) translate([10, 0, 0]) cube([4, 4, 4 + 8 * $t], center = true);\n"
                     "cylinder(h = 2, r = 3);\n")
    result = runner.invoke(app, ["animate", "scad", str(model), "-o", str(tmp_path / "grow.gif"), "--frames", "4",
                                 "--imgsize", "80,80", "--meshes", str(tmp_path / "m")])
    assert result.exit_code == 0, result.output
    volumes = [load(p).volume() for p in sorted((tmp_path / "m").glob("frame_*.stl"))]
    # $t = 0, 1/4, 2/4, 3/4: the cube grows by 4 * 4 * 8 / 4 = 32 a frame; the cylinder stays.
    assert np.diff(volumes) == pytest.approx([32, 32, 32], rel=1e-5)
    assert len(gif_frames(tmp_path / "grow.gif")) == 4


def test_boid_pictures_and_meshes_point_where_boids_fly():
    from solidgen.procedural.sim.frames import (
        boid_mesh,
        boids_image,
        grid_image,
        particle_mesh,
    )

    image = boids_image([[50.0, 50.0]], [[1.0, 0.0]], ((0, 0), (100, 100)), width=100, height=100, size=20)
    drawn = np.argwhere((image != np.array([238, 242, 248], np.uint8)).any(axis=2))
    assert len(drawn) > 40
    assert drawn[:, 1].max() - 50 > 50 - drawn[:, 1].min()     # the tip is ahead, on the right
    mesh = boid_mesh(np.array([[0.0, 0, 0], [5, 5, 5]]), np.array([[0.0, 0, 2], [1, 1, 0]]), size=2.0)
    assert mesh.n_faces == 12 and mesh.is_watertight() and mesh.volume() > 0
    tip = mesh.vertices[0]                                      # apex of the first boid
    assert tip == pytest.approx([0, 0, 1.2])
    assert particle_mesh(np.zeros((3, 3)), size=0.5).volume() == pytest.approx(3 * 4 / 3 * 0.125)
    cells = np.array([[0, 1], [2, 0]])
    picture = grid_image(cells, scale=3)
    assert picture.shape == (6, 6, 3) and len(np.unique(picture.reshape(-1, 3), axis=0)) == 3


def test_particles_write_point_clouds_per_frame(tmp_path):
    import trimesh

    result = runner.invoke(app, ["animate", "particles", "-o", str(tmp_path / "p.gif"), "--frames", "5",
                                 "--count", "300", "--imgsize", "64,48", "--points", str(tmp_path / "pts"),
                                 "--meshes", str(tmp_path / "drops")])
    assert result.exit_code == 0, result.output
    clouds = sorted((tmp_path / "pts").glob("frame_*.ply"))
    assert len(clouds) == 5
    counts = [len(trimesh.load(p).vertices) for p in clouds]
    # 300 particles a second for 5 frames at the default 15 fps; none has lived out its 4 s yet.
    assert counts == [20, 40, 60, 80, 100]
    drops = load(max((tmp_path / "drops").glob("frame_*.stl")))
    assert drops.n_faces == 8 * counts[-1]              # one octahedron per particle


def test_point_cloud_ply_layout():
    from solidgen.procedural.sim.frames import point_cloud_ply

    data = point_cloud_ply(np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]), colors=np.array([[255, 0, 0], [0, 0, 255]],
                                                                                        np.uint8))
    header, body = data.split(b"end_header\n")
    assert b"element vertex 2" in header and len(body) == 2 * 15
    assert np.frombuffer(body[:12], "<f4").tolist() == [1.0, 2.0, 3.0]
