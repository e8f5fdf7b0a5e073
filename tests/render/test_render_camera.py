"""Camera: OpenSCAD's default view direction, framing, and the --camera string parser."""

import math

import numpy as np
import pytest

from solidgen.errors import InvalidArgument
from solidgen.render import Camera
from solidgen.render.raster import project


def pixel(camera: Camera, point, width=1024, height=768) -> np.ndarray:
    _, px = project(np.array([point], float), camera, width=width, height=height)
    return px[0]


def test_default_view_looks_from_front_right_top():
    camera = Camera.gimbal()
    direction = (camera.eye - camera.center) / camera.distance
    s55, c55 = math.sin(math.radians(55)), math.cos(math.radians(55))
    s25, c25 = math.sin(math.radians(25)), math.cos(math.radians(25))
    assert direction == pytest.approx([s55 * s25, -s55 * c25, c55])
    assert camera.distance == pytest.approx(140)


def test_default_view_axes_point_as_in_openscad():
    camera = Camera.gimbal((0, 0, 0), distance=50)
    origin = pixel(camera, (0, 0, 0))
    x, y, z = (pixel(camera, p) - origin for p in [(5, 0, 0), (0, 5, 0), (0, 0, 5)])
    # Pixel rows grow downward: X goes to the lower right, Y to the upper right, Z straight up.
    assert x[0] > 0 and x[1] > 0
    assert y[0] > 0 and y[1] < 0
    assert abs(z[0]) < 1e-9 and z[1] < 0


def test_center_projects_to_picture_middle():
    camera = Camera((3, -40, 20), (1, 2, 3))
    assert pixel(camera, (1, 2, 3), 640, 480) == pytest.approx([320, 240])


@pytest.mark.parametrize("projection", ["perspective", "ortho"])
@pytest.mark.parametrize("rotate", [(55, 0, 25), (0, 0, 0), (90, 0, 0), (70, 10, 200), (180, 0, 0)])
@pytest.mark.parametrize("size", [(800, 600), (300, 900)])
def test_frame_keeps_every_corner_inside(projection, rotate, size):
    lo, hi = np.array([-3.0, 5.0, 0.0]), np.array([40.0, 9.0, 12.0])
    width, height = size
    camera = Camera.frame(lo, hi, width=width, height=height, rotate=rotate, projection=projection)
    corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
    _, px = project(corners, camera, width=width, height=height)
    assert np.all(px >= 0) and np.all(px[:, 0] <= width) and np.all(px[:, 1] <= height)
    # ... and fits snugly: the box spans most of one side of the picture.
    span = (px.max(axis=0) - px.min(axis=0)) / [width, height]
    assert span.max() > 0.8


def test_frame_of_a_point_or_2d_bounds():
    camera = Camera.frame([1, 1, 1], [1, 1, 1], width=100, height=100)
    assert camera.center == pytest.approx([1, 1, 1])
    flat = Camera.frame([0, 0], [10, 5], width=100, height=100, rotate=(0, 0, 0), projection="ortho")
    assert flat.center == pytest.approx([5, 2.5, 0])
    assert flat.up == pytest.approx([0, 1, 0])


def test_gimbal_string_matches_openscad_default():
    camera = Camera.from_openscad("0,0,0,55,0,25,140")
    assert camera.eye == pytest.approx(Camera.gimbal().eye)
    assert camera.center == pytest.approx([0, 0, 0])


def test_gimbal_string_translates_and_looks_down():
    camera = Camera.from_openscad(" 1, 2, 3, 0, 0, 0, 10 ")
    assert camera.eye == pytest.approx([1, 2, 13])
    assert camera.center == pytest.approx([1, 2, 3])
    right, up, _ = camera.basis()
    assert up == pytest.approx([0, 1, 0]) and right == pytest.approx([1, 0, 0])


@pytest.mark.parametrize("eye", [(10, -20, 30), (-5, 7, -2), (0, 0, 50), (0, 0, -50), (3, 0, 0)])
def test_vector_string_puts_the_eye_there_without_roll(eye):
    spec = ",".join(str(v) for v in (*eye, 1, 2, 3))
    camera = Camera.from_openscad(spec, projection="ortho")
    assert camera.eye == pytest.approx(eye)
    assert camera.center == pytest.approx([1, 2, 3])
    assert camera.projection == "ortho"
    right, _, _ = camera.basis()
    assert abs(right[2]) < 1e-9  # no roll: the picture's horizontal stays horizontal


@pytest.mark.parametrize("spec", [
    "", "1,2,3", "1,2,3,4,5,6,7,8", "a,b,c,d,e,f", "1,,3,4,5,6", "1_0,2,3,4,5,6",
    "1,2,3,4,5,nan", "1,2,3,4,5,inf", "0,0,0,55,0,25,0", "0,0,0,55,0,25,-5", "1,1,1,1,1,1", "1;2;3;4;5;6",
])
def test_bad_camera_strings(spec):
    with pytest.raises(InvalidArgument) as error:
        Camera.from_openscad(spec)
    assert isinstance(error.value, ValueError)
    assert "camera" in str(error.value)


def test_bad_camera_values():
    with pytest.raises(InvalidArgument, match="differ"):
        Camera((1, 2, 3), (1, 2, 3))
    with pytest.raises(InvalidArgument, match="parallel"):
        Camera((0, 0, 10), (0, 0, 0), up=(0, 0, 1))
    with pytest.raises(InvalidArgument, match="projection"):
        Camera((0, 0, 10), (0, 0, 0), up=(0, 1, 0), projection="fisheye")
    with pytest.raises(InvalidArgument, match="fov"):
        Camera((0, 0, 10), (0, 0, 0), up=(0, 1, 0), fov=0)
    with pytest.raises(InvalidArgument):
        Camera.from_openscad(None)  # type: ignore[arg-type]


def test_matrices_map_eye_space_as_opengl():
    camera = Camera((0, -10, 0), (0, 0, 0))
    view = camera.view_matrix()
    assert view @ [0, 0, 0, 1] == pytest.approx([0, 0, -10, 1])
    proj = camera.projection_matrix(1.0, near=1, far=100)
    near_point = proj @ [0, 0, -1, 1]
    far_point = proj @ [0, 0, -100, 1]
    assert near_point[2] / near_point[3] == pytest.approx(-1)
    assert far_point[2] / far_point[3] == pytest.approx(1)
    ortho = Camera((0, -10, 0), (0, 0, 0), projection="ortho").projection_matrix(2.0)
    edge = ortho @ [camera.half_height(10) * 2.0, camera.half_height(10), -10, 1]
    assert edge[:2] == pytest.approx([1, 1])
