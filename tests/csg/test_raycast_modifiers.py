"""Modifiers in the tree (`#`, `%`, `*`, `!`) as OpenSCAD's preview and full render treat them, and the CLI."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image
from typer.testing import CliRunner

import solidgen as sg
from solidgen.cli.main import app
from solidgen.csg import nodes as N
from solidgen.csg.dump import dump
from solidgen.csg.raycast import preview, trace_node
from solidgen.csg.raycast.shade import HIGHLIGHT, MODIFIER_ALPHA
from solidgen.errors import InvalidArgument
from solidgen.render import colors
from solidgen.render.camera import Camera
from solidgen.scad.evaluator import evaluate_source

W, H = 120, 90
CAMERA = Camera.frame([-8, -8, -8], [8, 8, 8], width=W, height=H)
BG = np.round(np.array(colors.BACKGROUND) * 255)


def _reddish(image: np.ndarray) -> np.ndarray:
    r, g, b = (image[..., i].astype(int) for i in range(3))
    return (r - g > 60) & (r - b > 40)


def test_modifier_nodes_evaluate_as_openscad_renders_them() -> None:
    body = sg.cube(10, center=True)
    ball = sg.sphere(6, fn=32)
    assert (body - sg.highlight(ball)).solid().volume() == pytest.approx((body - ball).solid().volume())
    assert (body - sg.background(ball)).solid().volume() == pytest.approx(1000)
    assert sg.background(ball).dim == 0 and sg.highlight(ball).dim == 3
    with pytest.raises(InvalidArgument, match="'#' or '%'"):
        N.Modifier(kind="!", children=(ball,))
    assert dump(sg.union(sg.highlight(body))).splitlines()[1] == "#\tcube(size = [10, 10, 10], center = true);"


def test_scad_modifiers_become_nodes_and_dump_as_openscad() -> None:
    result = evaluate_source("difference() { cube(10, center=true); #cylinder(r=3, h=20, center=true); }\n"
                             "%translate([12, 0, 0]) sphere(4);\n*cube(50);\n")
    kinds = [type(n).__name__ for n in result.nodes]
    assert kinds == ["Difference", "Modifier"]
    assert isinstance(result.nodes[0].children[1], N.Modifier)
    text = result.csg()
    assert "#\tcylinder($fn = 0, $fa = 12, $fs = 2, h = 20, r1 = 3, r2 = 3, center = true);" in text
    assert text.splitlines()[4].startswith("%multmatrix(")
    assert "50" not in text


def test_highlight_is_subtracted_and_shown_red() -> None:
    """`#` in a difference: the hole is cut, and the cylinder shows translucent red where it is not hidden."""
    root = evaluate_source("difference() { cube(10, center=true); #cylinder(r=3, h=20, center=true); }").root
    image = preview(root, width=W, height=H, camera=CAMERA)
    plain = preview(sg.cube(10, center=True) - sg.cylinder(h=20, r=3, center=True), width=W, height=H,
                    camera=CAMERA)
    red = _reddish(image)
    assert red.sum() > 100 and not _reddish(plain).any()
    hits = trace_node(root, camera=CAMERA, width=W, height=H)
    plain_hits = trace_node(sg.cube(10, center=True) - sg.cylinder(h=20, r=3, center=True),
                            camera=CAMERA, width=W, height=H)
    assert (hits.covered == plain_hits.covered).all()
    # Over the background the cylinder is exactly HIGHLIGHT lit and blended at alpha 128/255.
    over_bg = red & ~hits.covered
    assert over_bg.any()
    blended = image[over_bg].astype(float)
    assert np.all(blended[:, 0] >= (1 - MODIFIER_ALPHA) * BG[0] - 1)
    assert np.all(blended[:, 0] <= (1 - MODIFIER_ALPHA) * BG[0] + MODIFIER_ALPHA * 255 * HIGHLIGHT[0] + 1)


def test_background_is_grey_and_not_part_of_the_model() -> None:
    root = evaluate_source("difference() { cube(10, center=true); %sphere(6); }").root
    hits = trace_node(root, camera=CAMERA, width=W, height=H)
    cube_hits = trace_node(sg.cube(10, center=True), camera=CAMERA, width=W, height=H)
    assert (hits.covered == cube_hits.covered).all()  # no hole: % is not subtracted
    assert np.allclose(hits.depth[hits.covered], cube_hits.depth[hits.covered])
    image = preview(root, width=W, height=H, camera=CAMERA)
    alone = preview(sg.cube(10, center=True), width=W, height=H, camera=CAMERA)
    changed = np.any(image != alone, axis=2)
    assert changed.sum() > 50  # the grey sphere pokes out of the cube's faces
    r, _, b = (image[changed].astype(int)[:, i] for i in range(3))
    assert np.all(np.abs(r - b) < np.abs(alone[changed].astype(int)[:, 0] - alone[changed].astype(int)[:, 2]) + 1)


def test_root_and_disable_modifiers() -> None:
    only = evaluate_source("cube(4); !translate([20, 0, 0]) sphere(2); *cube(30);").root
    camera = Camera.frame([18, -2, -2], [22, 2, 2], width=W, height=H)
    hits = trace_node(only, camera=camera, width=W, height=H)
    ball = trace_node(sg.sphere(2).translate([20, 0, 0]), camera=camera, width=W, height=H)
    assert (hits.covered == ball.covered).all()


def test_preview_falls_back_to_the_renderer_for_2d_and_finished_geometry() -> None:
    for obj in (sg.square(5) - sg.circle(2), (sg.cube(5) - sg.sphere(3)).solid()):
        image = preview(obj, width=W, height=H)
        assert image.shape == (H, W, 3) and (np.any(image != BG, axis=2)).sum() > 100


def test_preview_rejects_bad_arguments() -> None:
    with pytest.raises(InvalidArgument, match="width"):
        preview(sg.cube(1), width=0)
    with pytest.raises(InvalidArgument, match="camera"):
        preview(sg.cube(1), camera="front")


def test_cli_preview_and_animation(tmp_path) -> None:
    scad = tmp_path / "spin.scad"
    scad.write_text("angle = $t * 90;  // an assignment sees the frame's $t\nrotate([0, 0, angle]) difference() { cube(10, center=true); #sphere(6.5); }\n")
    runner = CliRunner()
    out = tmp_path / "p.png"
    done = runner.invoke(app, ["render", str(scad), "--preview", "-o", str(out), "--imgsize", "80,60"])
    assert done.exit_code == 0, done.output
    picture = np.asarray(Image.open(out))
    assert picture.shape == (60, 80, 3) and _reddish(picture).any()
    gif = tmp_path / "spin.gif"
    done = runner.invoke(app, ["render", str(scad), "--animate", "3", "-o", str(gif), "--imgsize", "80,60"])
    assert done.exit_code == 0, done.output
    with Image.open(gif) as animation:
        assert animation.n_frames == 3
        frames = []
        for i in range(3):
            animation.seek(i)
            frames.append(np.asarray(animation.convert("RGB")))
    assert not np.array_equal(frames[0], frames[1])  # $t turned the model
    frames_out = tmp_path / "f.png"
    done = runner.invoke(app, ["render", str(scad), "--animate", "2", "-o", str(frames_out), "--imgsize", "40,30"])
    assert done.exit_code == 0 and (tmp_path / "f00000.png").exists() and (tmp_path / "f00001.png").exists()
    bad = runner.invoke(app, ["render", str(scad), "--preview", "-o", str(tmp_path / "x.stl")])
    assert bad.exit_code != 0 and not (tmp_path / "x.stl").exists()


def test_background_inside_a_module_still_shows() -> None:
    """A module whose only child is `%` makes a group with no solid in it; its background still shows."""
    root = evaluate_source("module plate() %translate([0, 0, -1]) cube([16, 16, 0.5], center=true);\n"
                           "plate();\ncube(2, center=true);\n").root
    image = preview(root, width=W, height=H, camera=CAMERA)
    alone = preview(sg.cube(2, center=True), width=W, height=H, camera=CAMERA)
    changed = np.any(image != alone, axis=2)
    assert changed.sum() > 0.1 * W * H
    assert root.solid().volume() == pytest.approx(8)


@pytest.mark.parametrize("ortho", [False, True])
def test_bands_cast_side_by_side_give_the_same_picture(monkeypatch, ortho: bool) -> None:
    import importlib

    previewing = importlib.import_module("solidgen.csg.raycast.preview")
    source = ("difference() { cube(20, center=true); #sphere(12, $fn=48); }\n"
              "%translate([18, 0, 0]) cylinder(h=10, r=4);\n"
              "translate([0, 18, 0]) rotate([30, 0, 0]) cube([6, 3, 9]);")
    root = evaluate_source(source, preview=True).root
    camera = Camera.from_openscad("0,0,0,55,0,25,140")
    if ortho:
        import dataclasses

        camera = dataclasses.replace(camera, projection="ortho")
    whole = preview(root, width=160, height=123, camera=camera)
    monkeypatch.setattr(previewing, "_band_count", lambda rays, numba: 5)  # uneven bands of 123 rows
    banded = preview(root, width=160, height=123, camera=camera)
    np.testing.assert_array_equal(banded, whole)
