"""The numpy kernels and the grid walk give the very pixels of the numba kernels and the interval sweep,
and a plain `render --preview` process loads neither numba nor pydantic."""

from __future__ import annotations

import importlib
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import solidgen as sg
from solidgen.csg.raycast import front as walk
from solidgen.csg.raycast.preview import default_camera
from solidgen.csg.raycast.rays import camera_rays, pixel_rects
from solidgen.csg.raycast.scene import build_scene
from solidgen.csg.raycast.trace import trace_scene
from solidgen.render.camera import Camera

W, H = 96, 72


def _mixed_tree(seed: int) -> sg.Node:
    """Boxes, spheres, cylinders, cones and prisms, rotated and scaled, in unions, intersections and differences."""
    rng = np.random.default_rng(seed)
    parts = []
    for _ in range(6):
        kind = rng.integers(0, 4)
        s = rng.uniform(2, 6, size=3)
        node = (sg.cube(list(s), center=True) if kind == 0 else sg.sphere(s[0] / 1.5, fn=24) if kind == 1
                else sg.cylinder(h=s[0], r1=s[1] / 2, r2=float(rng.choice([0.0, s[2] / 2])), center=True, fn=24)
                if kind == 2 else sg.prism(5, s[0], r=s[1] / 2))
        node = node.scale(list(rng.uniform(0.7, 1.4, size=3))).rotate(list(rng.uniform(0, 90, size=3)))
        parts.append(node.translate(list(rng.uniform(-3, 3, size=3))))
    return (parts[0] | parts[1]) - (parts[2] & parts[3]) | (parts[4] - parts[5])


def _plate() -> sg.Node:
    holes = [sg.cylinder(h=6, r=1.2, fn=24).translate([4 * i + 2, 4 * j + 2, -1]) for i in range(5) for j in range(5)]
    return sg.difference(sg.cube([20, 20, 4]), *holes)


def _sponge() -> sg.Node:
    """A level-2 Menger sponge: a cube minus bars whose faces meet one another and the cube's own faces."""
    bars = []
    for size, step in ((9.0, 27.0), (3.0, 9.0)):
        for i in range(int(27 // step)):
            for j in range(int(27 // step)):
                a, b = i * step + size, j * step + size
                bars += [sg.cube([size, size, 27]).translate([a, b, 0]),
                         sg.cube([size, 27, size]).translate([a, 0, b]),
                         sg.cube([27, size, size]).translate([0, a, b])]
    return sg.difference(sg.cube(27), *bars)


CAMERAS = {
    "default": None,
    "ortho": Camera.from_openscad("0,0,0,55,0,25,60", projection="ortho"),
    "close": Camera.from_openscad("10,10,2,70,0,200,45"),
}


def _hits(node: sg.Node, camera: Camera | None, **kwargs):
    scene = build_scene(node)
    cam = camera or default_camera(scene, width=W, height=H)
    return trace_scene(scene, camera_rays(cam, W, H), **kwargs)


def _same(a, b) -> None:
    np.testing.assert_array_equal(a.depth, b.depth)
    np.testing.assert_array_equal(a.leaf, b.leaf)
    np.testing.assert_array_equal(a.face, b.face)
    np.testing.assert_array_equal(a.normal, b.normal)
    np.testing.assert_array_equal(a.back, b.back)


@pytest.mark.parametrize("seed", [1, 2, 3])
@pytest.mark.parametrize("camera", ["default", "ortho", "close"])
def test_numpy_kernels_match_numba_bit_for_bit(seed: int, camera: str) -> None:
    node = _mixed_tree(seed)
    numba_hits = _hits(node, CAMERAS[camera], numba=True)
    numpy_hits = _hits(node, CAMERAS[camera], numba=False)
    assert numba_hits.covered.sum() > 200
    _same(numba_hits, numpy_hits)


@pytest.mark.parametrize("model", [_plate, _sponge])
@pytest.mark.parametrize("camera", ["default", "ortho"])
def test_grid_walk_matches_the_interval_sweep(model, camera: str, monkeypatch: pytest.MonkeyPatch) -> None:
    node = model()
    scene = build_scene(node)
    cam = CAMERAS[camera] or default_camera(scene, width=W, height=H)
    rays = camera_rays(cam, W, H)
    assert walk.applies(scene, pixel_rects(np.stack([lf.corners for lf in scene.leaves]), rays))
    walked = trace_scene(scene, rays, numba=False)
    applies = walk.applies
    monkeypatch.setattr(walk, "applies", lambda *args: False)
    swept = trace_scene(scene, rays, numba=True)
    assert swept.covered.sum() > 1000
    _same(walked, swept)
    monkeypatch.setattr(importlib.import_module("solidgen.csg.raycast.preview"), "uses_numba", lambda *args: False)
    picture = sg.preview(node, width=W, height=H, camera=cam)  # numpy kernels and sweep
    monkeypatch.setattr(walk, "applies", applies)
    assert (sg.preview(node, width=W, height=H, camera=cam) == picture).all()  # the walk


def test_grid_walk_sees_through_the_sponge_holes() -> None:
    """Looking straight down the middle tunnel shows the background; off it, the cube's top face."""
    node = _sponge()
    top = Camera.from_openscad("13.5,13.5,13.5,0,0,0,100")
    hits = _hits(node, top)
    centre = hits.covered[H // 2, W // 2]
    assert not centre
    assert hits.covered.sum() > 0.2 * W * H


def test_walk_is_not_used_where_it_does_not_apply() -> None:
    union_root = sg.sphere(3) | sg.cube(2)
    nested = sg.cube(10) - (sg.cube(4) & sg.sphere(3))
    for node in (union_root, nested):
        scene = build_scene(node)
        rays = camera_rays(default_camera(scene, width=W, height=H), W, H)
        assert not walk.applies(scene, pixel_rects(np.stack([lf.corners for lf in scene.leaves]), rays))
    inside = build_scene(sg.cube(10, center=True) - sg.sphere(2))
    eye_inside = Camera.from_openscad("0,0,0,55,0,25,1")
    rays = camera_rays(eye_inside, W, H)
    assert not walk.applies(inside, pixel_rects(np.stack([lf.corners for lf in inside.leaves]), rays))


@pytest.mark.slow
def test_preview_process_loads_no_numba_nor_pydantic(tmp_path: Path) -> None:
    model = tmp_path / "plate.scad"
    model.write_text("difference() { cube([20, 20, 3]); for (i = [0:3]) translate([5 * i + 2.5, 10, -1])"
                     " cylinder(h=5, r=1.5, $fn=24); }\n")
    out = tmp_path / "plate.png"
    code = ("import sys; from solidgen.cli.main import main\n"
            f"sys.argv = ['solidgen', 'render', {str(model)!r}, '--preview', '--imgsize', '120,90', "
            f"'-o', {str(out)!r}]\n"
            "main()\n"
            "print(sorted(m for m in ('numba', 'pydantic', 'scipy', 'trimesh') if m in sys.modules))\n")
    done = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONWARNINGS": "ignore"})
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip().splitlines()[-1] == "[]"
    from PIL import Image

    picture = np.asarray(Image.open(out).convert("RGB"))
    assert picture.shape == (90, 120, 3)
    assert (np.abs(picture.astype(int) - [255, 255, 229]).sum(axis=2) > 30).mean() > 0.2  # the plate shows
