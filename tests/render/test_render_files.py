"""save_png and save_gif: readable files, written atomically."""

import os

import manifold3d as m3d
import numpy as np
import pytest
from PIL import Image

from solidgen.errors import InvalidArgument
from solidgen.geom.solid import Solid
from solidgen.render import Camera, render, save_gif, save_png


@pytest.fixture(scope="module")
def ball() -> Solid:
    return Solid(m3d.Manifold.sphere(10, 32)).color((1, 0, 0, 1))


def test_save_png_writes_the_rendered_picture(tmp_path, ball):
    path = tmp_path / "ball.png"
    save_png(ball, path, width=160, height=120, edges=True)
    with Image.open(path) as picture:
        assert picture.format == "PNG" and picture.size == (160, 120) and picture.mode == "RGB"
        pixels = np.asarray(picture)
    assert np.array_equal(pixels, render(ball, width=160, height=120, edges=True))
    assert os.listdir(tmp_path) == ["ball.png"]


def test_save_png_bad_options_leave_the_old_file(tmp_path, ball):
    path = tmp_path / "ball.png"
    path.write_bytes(b"old")
    with pytest.raises(InvalidArgument):
        save_png(ball, path, width=0)
    assert path.read_bytes() == b"old"


def test_save_png_into_a_missing_folder(tmp_path, ball):
    with pytest.raises(InvalidArgument, match="does not exist"):
        save_png(ball, tmp_path / "nowhere" / "ball.png", width=32, height=24)


def test_failed_write_removes_the_temporary_file(tmp_path, ball, monkeypatch):
    path = tmp_path / "ball.png"
    path.write_bytes(b"old")

    def broken_replace(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError, match="disk full"):
        save_png(ball, path, width=64, height=48)
    assert path.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["ball.png"]


def test_save_gif_writes_an_animation(tmp_path, ball):
    camera = Camera.gimbal(distance=120)
    frames = [render(ball.translate([x, 0, 0]), width=80, height=60, camera=camera) for x in (0, 5, 10)]
    path = tmp_path / "spin.gif"
    save_gif(frames, path, fps=20)
    with Image.open(path) as gif:
        assert gif.format == "GIF" and gif.size == (80, 60)
        assert gif.n_frames == 3
        assert gif.info["duration"] == 50
        assert gif.info.get("loop") == 0


@pytest.mark.parametrize("frames, fps", [
    ([], 10),
    ([np.zeros((10, 10, 3), np.uint8), np.zeros((10, 12, 3), np.uint8)], 10),
    ([np.zeros((10, 10), np.uint8)], 10),
    ([np.zeros((10, 10, 3), np.float64)], 10),
    ([np.zeros((10, 10, 3), np.uint8)], 0),
])
def test_save_gif_rejects_bad_input(tmp_path, frames, fps):
    with pytest.raises(InvalidArgument):
        save_gif(frames, tmp_path / "bad.gif", fps=fps)
    assert not os.listdir(tmp_path)
