"""Cut faces in OpenSCAD's preview colours: a subtracted object's surface shows in the colour scheme's
back colour (Cornfield: #9dcb51) unless it has a colour of its own.

Checked against `xvfb-run openscad --preview` (2021.01) of `difference() { cube(10, center=true);
sphere(6.5, $fn=48); }`: the cube's faces are shades of #f9d72c, the dents the sphere cuts shades of
#9dcb51 (e.g. 68,88,35 and 105,136,54); with `color("red")` on the sphere the dents are red; with
`color("blue")` around the whole difference everything is blue; in `A - (B - C)` the surface of
C (subtracted twice: (A - B) | (A & C)) shows in the face colour, B's in the back colour; and under
`render()` the difference is one mesh, all of it in the face colour.
"""

from __future__ import annotations

import numpy as np
import pytest

import solidgen as sg
from solidgen.api import render
from solidgen.csg.raycast import trace_node
from solidgen.csg.raycast.preview import default_camera
from solidgen.csg.raycast.scene import build_scene

W, H = 240, 180


def _picture_and_leaves(node: sg.Node) -> tuple[np.ndarray, np.ndarray]:
    camera = default_camera(build_scene(node), width=W, height=H)
    image = sg.preview(node, width=W, height=H, camera=camera).astype(int)
    return image, trace_node(node, camera=camera, width=W, height=H).leaf


def _greenish(pixels: np.ndarray) -> np.ndarray:
    """#9dcb51 lit: green above red above blue."""
    return (pixels[:, 1] > pixels[:, 0]) & (pixels[:, 0] > pixels[:, 2])


def _yellowish(pixels: np.ndarray) -> np.ndarray:
    """#f9d72c lit: red at least green, blue far below."""
    return (pixels[:, 0] >= pixels[:, 1]) & (pixels[:, 1] > pixels[:, 2] + 40)


def test_a_cut_shows_in_the_back_colour() -> None:
    image, leaf = _picture_and_leaves(sg.cube(10, center=True) - sg.sphere(6.5, fn=48))
    cut, face = image[leaf == 1], image[leaf == 0]
    assert len(cut) > 500 and len(face) > 500
    assert _greenish(cut).mean() > 0.95
    assert _yellowish(face).mean() > 0.95


def test_a_coloured_cutter_keeps_its_colour() -> None:
    image, leaf = _picture_and_leaves(sg.cube(10, center=True) - sg.sphere(6.5, fn=48).color("red"))
    cut = image[leaf == 1]
    assert len(cut) > 500
    assert ((cut[:, 0] > cut[:, 1] + 40) & (cut[:, 0] > cut[:, 2] + 40)).mean() > 0.95


def test_a_colour_around_the_difference_colours_its_cuts() -> None:
    image, leaf = _picture_and_leaves((sg.cube(10, center=True) - sg.sphere(6.5, fn=48)).color("blue"))
    seen = image[leaf >= 0]
    assert ((seen[:, 2] > seen[:, 0] + 40) & (seen[:, 2] > seen[:, 1] + 40)).mean() > 0.95


@pytest.mark.parametrize("inner", [6.0, 6.2])
def test_subtracted_twice_is_a_face_again(inner: float) -> None:
    node = sg.cube(10, center=True) - (sg.sphere(6.5, fn=48) - sg.sphere(inner, fn=48))
    assert [leaf.cut for leaf in build_scene(node).leaves] == [False, True, False]
    image, leaf = _picture_and_leaves(node)
    assert (leaf == 2).sum() > 100
    assert _yellowish(image[leaf == 2]).mean() > 0.95
    assert _greenish(image[leaf == 1]).mean() > 0.95


def test_a_rendered_difference_has_no_cuts() -> None:
    image, leaf = _picture_and_leaves(render(sg.cube(10, center=True) - sg.sphere(6.5, fn=48)))
    assert (leaf == 1).sum() > 500
    assert _yellowish(image[leaf >= 0]).mean() > 0.95


def test_a_rendered_cutter_is_all_cut() -> None:
    """A - render(B - C): the rendered mesh is subtracted whole, so C's surface in it is a cut too."""
    node = sg.cube(10, center=True) - render(sg.sphere(6.5, fn=48) - sg.sphere(6.0, fn=48))
    assert [leaf.cut for leaf in build_scene(node).leaves] == [False, True, True]
