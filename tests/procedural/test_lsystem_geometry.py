"""Geometry: tube volumes, watertight joints and solids, leaves, drawings, CLI and .scad use."""

import math
import subprocess
import sys

import numpy as np
import pytest
from typer.testing import CliRunner

from solidgen.cli.main import app
from solidgen.geom.mesh import Mesh
from solidgen.procedural.lsystem import (
    LSystem,
    derive,
    interpret,
    interpret_2d,
    interpret_3d,
    lsystem,
    preset,
    render_drawing,
    svg_text,
    to_mesh,
    to_solid,
    tubes,
)


def drawing(text, dimension=3, **settings):
    system = LSystem.parse(f"axiom: {text}\nX -> X").with_(**settings)
    return interpret(system, derive(system, 0), dimension=dimension)


def prism_volume(sides, radius, length):
    return 0.5 * sides * radius ** 2 * math.sin(2 * math.pi / sides) * length


def test_single_tube_volume_is_a_prism():
    mesh = tubes(drawing("F(3)", width=1.0), sides=12)
    assert mesh.is_watertight()
    assert mesh.volume() == pytest.approx(prism_volume(12, 0.5, 3))


def test_mitred_joints_share_rings_without_cracks():
    mesh = tubes(drawing("F+(30)F-(60)F/(77)F&(40)F", width=0.4), sides=10)
    report = mesh.edge_report()
    assert report["boundary"] == 0 and report["non_manifold"] == 0 and report["misoriented"] == 0
    assert mesh.n_faces == 5 * 2 * 10 + 2 * 10  # one axis: shared rings, two caps
    # a mitred joint keeps the tube's cross-section: the volume is close to straight tubes of equal length
    assert mesh.volume() == pytest.approx(prism_volume(10, 0.2, 5), rel=0.03)


def test_width_decay_tapers_rings():
    mesh = tubes(drawing("!(1)F!F!F", width_decay=0.5), sides=8)
    lo, hi = mesh.bounds()
    assert hi[0] - lo[0] == pytest.approx(1.0 * math.cos(math.pi / 8) * 2 * 0.5 / math.cos(math.pi / 8), rel=0.1)
    assert mesh.volume() < prism_volume(8, 0.5, 3) * 0.6


def test_plant_solid_is_watertight():
    system = preset("fractal_plant").with_(width=0.4)
    d = interpret_3d(system, derive(system, 3))
    solid = to_solid(d, sides=6)
    assert solid.is_watertight() and solid.volume() > 0
    assert solid.volume() < to_mesh(d, sides=6).volume()  # overlaps are unioned away


def test_leaves_are_closed_plates_and_coloured():
    system = preset("bush_3d")
    d = interpret_3d(system, derive(system, 3))
    assert len(d.polygons) > 0
    mesh = to_mesh(d)
    assert mesh.face_colors is not None
    greens = np.isclose(mesh.face_colors[:, 1], 0.55).sum()
    assert greens > 0
    solid = to_solid(d)
    assert solid.is_watertight()


def test_svg_and_png_of_a_drawing():
    d = interpret_2d(preset("koch_island"), derive(preset("koch_island"), 2))
    svg = svg_text(d)
    assert svg.startswith("<svg") and svg.count("<polyline") == len(d.polylines()) == 1
    image = render_drawing(d, width=200, height=200)
    assert image.shape == (200, 200, 3)
    ink = (image.astype(int).sum(axis=2) < 500).mean()
    assert 0.01 < ink < 0.5


def test_lsystem_node_combines_with_other_solids():
    from solidgen.api import cube

    tree = lsystem("hilbert_3d", scale=4)
    block = cube(12) - tree
    solid = block.solid()
    assert solid.is_watertight() and 0 < solid.volume() < 12 ** 3


def test_scad_module():
    from solidgen.scad.evaluator import evaluate_source

    result = evaluate_source('union() { cube(1); lsystem("binary_tree", n=3); }')
    assert not result.warnings
    assert result.root.solid().is_watertight()
    result = evaluate_source('lsystem("no_such_preset");')
    assert any("neither a preset" in w for w in map(str, result.warnings))


@pytest.mark.parametrize("suffix", [".txt", ".svg", ".png", ".stl"])
def test_cli_outputs(tmp_path, suffix):
    out = tmp_path / f"plant{suffix}"
    args = ["lsystem", "fractal_plant", "-n", "2", "-o", str(out)] + (["--solid"] if suffix == ".stl" else [])
    result = CliRunner().invoke(app, args)
    assert result.exit_code == 0, result.output
    if suffix == ".txt":
        assert out.read_text().strip() == str(derive(preset("fractal_plant"), 2))
    elif suffix == ".stl":
        from solidgen.io import load

        assert load(out).merged().is_watertight()
    else:
        assert out.stat().st_size > 100


def test_cli_list_and_errors(tmp_path):
    runner = CliRunner()
    listed = runner.invoke(app, ["lsystem", "--list"])
    assert listed.exit_code == 0 and "hilbert_3d" in listed.output and "abop_1_24f" in listed.output
    bad = tmp_path / "bad.lsys"
    bad.write_text("axiom: F\nF -> F(1,\n")
    proc = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", "lsystem", str(bad), "-o",
                           str(tmp_path / "x.txt")], capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 1
    assert f"ERROR: {bad}:2:7: unclosed '('" in proc.stderr + proc.stdout
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "x.txt").exists()


def test_example_files_derive(tmp_path):
    from pathlib import Path

    from solidgen.procedural.lsystem import load_lsystem

    examples = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.lsys"))
    assert examples
    for path in examples:
        system = load_lsystem(str(path))
        word = derive(system, min(system.n, 4))
        assert len(word) > 0
        assert isinstance(to_mesh(interpret_3d(system, word)), Mesh)


def test_tube_rings_do_not_twist_at_3d_corners():
    d = interpret_3d(preset("hilbert_3d"))
    assert len(set(d.chains.tolist())) == 1  # 90-degree corners are mitred joints of one axis
    sides = 8
    mesh = tubes(d, sides=sides)
    rings = d.n_segments + 1
    ring = mesh.vertices[:rings * sides].reshape(rings, sides, 3)
    spokes = ring - ring.mean(axis=1, keepdims=True)
    heading = (d.ends - d.starts)[:, None, :]
    # seen along each segment, the spokes at both of its ends point the same way (no twist)
    a = spokes[:-1] - np.sum(spokes[:-1] * heading, axis=2, keepdims=True) * heading
    b = spokes[1:] - np.sum(spokes[1:] * heading, axis=2, keepdims=True) * heading
    cosine = np.sum(a * b, axis=2) / np.linalg.norm(a, axis=2) / np.linalg.norm(b, axis=2)
    assert cosine.min() > 0.999


def test_callback_instances_join_the_solid():
    from solidgen.api import sphere

    ball = sphere(r=0.3, fn=12).solid().color((0.9, 0.3, 0.4, 1.0))
    system = LSystem.parse("axiom: F[+FK]F[-FK]FK\nX -> X").with_(width=0.2)
    d = interpret(system, derive(system, 0), dimension=3, callbacks={"K": lambda state, params: ball})
    assert len(d.instances) == 3
    tops = np.array([state.position for state, _ in d.instances])
    assert np.allclose(tops[-1], d.ends[-1])
    solid = to_solid(d)
    assert solid.is_watertight()
    assert solid.volume() > 3 * ball.volume() * 0.5
    assert solid.bounds()[1][2] == pytest.approx(3 + 0.3, abs=0.02)
