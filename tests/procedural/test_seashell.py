"""Seashells: the general sweep, the preset family, and `solidgen shell`."""

import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solidgen.errors import InvalidArgument
from solidgen.io import load
from solidgen.procedural.seashell import (
    PRESETS,
    ellipse,
    general_sweep,
    helico_spiral,
    per_ten_degrees,
    seashell,
    shell_parameters,
)


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_every_preset_is_a_watertight_solid(preset):
    solid = seashell(preset, steps_per_turn=24, curve_samples=20).solid()
    assert solid.volume() > 0
    assert solid.to_mesh().is_watertight()
    lo, hi = solid.bounds()
    if PRESETS[preset].z0 >= 1:
        # The apex is at the origin, on top: a spired shell hangs below it.
        assert abs(hi[2]) < 0.2 * (hi[2] - lo[2])


def test_overlapping_whorls_are_merged_into_one_solid():
    raw = seashell("nautilus", steps_per_turn=24, curve_samples=20, resolve="none").solid()
    merged = seashell("nautilus", steps_per_turn=24, curve_samples=20).solid()
    # Each whorl lies partly inside the next: the union counts that space once.
    assert merged.volume() < 0.985 * raw.volume()
    assert merged.to_mesh().is_watertight()


def test_presets_differ_in_shape():
    def aspect(name):
        lo, hi = seashell(name, steps_per_turn=24, curve_samples=16).solid().bounds()
        size = hi - lo
        return size[2] / max(size[0], size[1])
    assert aspect("turritella") > 1.5        # a tall spire
    assert aspect("nautilus") < 0.8          # a flat coil
    assert aspect("ammonite") < 0.5


def test_general_sweep_with_a_polyline_curve_and_a_function_curve():
    spine = helico_spiral(per_ten_degrees(1.02), 1.0, r0=5)
    theta = np.linspace(-4 * np.pi, 0, 97)
    square = [[-0.3, -0.3], [0.3, -0.3], [0.3, 0.3], [-0.3, 0.3]]
    a = general_sweep(spine, square, theta, radius=lambda t: 5 * np.exp(per_ten_degrees(1.02) * t)).solid()
    b = general_sweep(spine, ellipse(0.3, 0.3), theta, radius=lambda t: 5 * np.exp(per_ten_degrees(1.02) * t),
                      curve_samples=32).solid()
    assert a.to_mesh().is_watertight() and b.to_mesh().is_watertight()
    # The square's area 0.36 exceeds the circle's 0.28 by 4/pi; so does the swept volume (no overlaps).
    assert a.volume() / b.volume() == pytest.approx(0.36 / (0.5 * 32 * 0.09 * np.sin(2 * np.pi / 32)), rel=0.02)


def test_frenet_frames_of_the_helico_spiral_do_not_flip():
    from solidgen.procedural.frames import frenet_frames
    from solidgen.procedural.seashell import _derivatives

    theta = np.linspace(-6 * np.pi, 0, 400)
    p, d1, d2 = _derivatives(helico_spiral(0.1, 1.5), theta)
    f = frenet_frames(p, d1, d2)
    assert np.einsum("ij,ij->i", f.normals[1:], f.normals[:-1]).min() > 0.98
    # u points toward the shell axis, v along it (up, toward the apex).
    radial = p[:, :2] / np.linalg.norm(p[:, :2], axis=1, keepdims=True)
    assert (np.einsum("ij,ij->i", f.normals[:, :2], radial) < 0).all()
    assert (f.binormals[:, 2] > 0.5).all()


def test_seed_and_variation_are_reproducible():
    a = seashell("nautilus", steps_per_turn=16, curve_samples=16, seed=5, variation=0.2).solid().volume()
    b = seashell("nautilus", steps_per_turn=16, curve_samples=16, seed=5, variation=0.2).solid().volume()
    c = seashell("nautilus", steps_per_turn=16, curve_samples=16, seed=6, variation=0.2).solid().volume()
    assert a == b and a != c


def test_bad_shell_parameters_are_refused():
    with pytest.raises(InvalidArgument, match="unknown seashell preset 'clam'"):
        seashell("clam")
    with pytest.raises(InvalidArgument, match="unknown seashell parameter 'colour'"):
        shell_parameters("natica", colour=1)
    with pytest.raises(InvalidArgument, match="turns must be positive"):
        seashell("natica", turns=0)
    with pytest.raises(InvalidArgument, match="increasing"):
        general_sweep(helico_spiral(0.1, 1), ellipse(), [0, 0])


def test_shell_command_writes_meshes_and_pictures(tmp_path):
    stl, png = tmp_path / "s.stl", tmp_path / "s.png"
    proc = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", "shell", "nautilus", "-o", stl, "-o", png,
                           "--turns", "2", "--steps", "16", "--imgsize", "120,100", "--seed", "1"],
                          capture_output=True, text=True, timeout=120, check=False)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("nautilus: ")
    assert load(stl).merged().is_watertight()
    from PIL import Image

    image = np.asarray(Image.open(png))
    assert image.shape == (100, 120, 3)
    assert (np.abs(image.astype(int) - image[0, 0]).sum(axis=2) > 30).mean() > 0.05  # a shell is drawn
    bad = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", "shell", "clam", "-o", stl],
                         capture_output=True, text=True, timeout=120, check=False)
    assert bad.returncode == 1 and bad.stderr.startswith("ERROR: unknown preset 'clam'")


@settings(max_examples=8, deadline=None)
@given(st.floats(0.03, 0.3), st.floats(0, 4), st.floats(1, 3.5), st.floats(0.1, 1.0), st.floats(0.1, 1.0),
       st.floats(-30, 30))
def test_any_shell_of_the_family_is_a_valid_solid(growth, z0, turns, a, b, tilt):
    solid = seashell("natica", steps_per_turn=16, curve_samples=12, growth=growth, z0=z0, turns=turns,
                     a=a, b=b, tilt=tilt).solid()
    assert solid.volume() > 0
    assert solid.to_mesh().is_watertight()
