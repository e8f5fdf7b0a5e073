"""render(): framing, colours, depth order, 2D fill, edges, axes and options, by pixel statistics."""

import subprocess
import sys

import manifold3d as m3d
import numpy as np
import pytest

from solidgen.errors import InvalidArgument
from solidgen.geom.mesh import Mesh
from solidgen.geom.shape import Shape
from solidgen.geom.solid import Solid
from solidgen.render import Camera, colors, render
from solidgen.render.picture import default_camera
from solidgen.render.raster import project, rasterize

BACKGROUND = np.round(np.array(colors.BACKGROUND) * 255).astype(np.uint8)
W, H = 320, 240


def covered(image: np.ndarray, background=BACKGROUND) -> np.ndarray:
    return np.any(image != background, axis=2)


def cube(size, center=False) -> Solid:
    return Solid(m3d.Manifold.cube(tuple(float(s) for s in size), center))


def sphere(r=10.0, n=64) -> Solid:
    return Solid(m3d.Manifold.sphere(r, n))


MODELS = {
    "sphere": lambda: sphere(),
    "plate": lambda: cube((40, 20, 4)) | cube((4, 20, 30)),
    "bar": lambda: cube((100, 2, 2)).translate([-50, 30, 7]),
    "tower": lambda: cube((3, 3, 60)),
}


@pytest.mark.parametrize("name", MODELS)
@pytest.mark.parametrize("size", [(W, H), (200, 300)])
def test_model_is_framed(name, size):
    width, height = size
    image = render(MODELS[name](), width=width, height=height)
    assert image.shape == (height, width, 3) and image.dtype == np.uint8
    rows, cols = np.nonzero(covered(image))
    assert rows.min() > 0 and cols.min() > 0 and rows.max() < height - 1 and cols.max() < width - 1
    span = max((cols.max() - cols.min()) / width, (rows.max() - rows.min()) / height)
    assert span > 0.5


def test_uncoloured_model_is_openscad_yellow():
    image = render(sphere(), width=W, height=H)
    pixels = image[covered(image)].astype(float)
    r, g, b = pixels.mean(axis=0)
    assert r > g > b and b < 0.3 * r  # yellow: strong red and green, little blue


def test_red_solid_renders_red():
    image = render(sphere().color((1, 0, 0, 1)), width=W, height=H)
    pixels = image[covered(image)].astype(float)
    r, g, b = pixels.mean(axis=0)
    assert r > 3 * g and r > 3 * b


def test_parts_keep_their_colours():
    red = cube((10, 10, 10)).color((1, 0, 0, 1))
    blue = sphere(6, 32).translate([20, 0, 5]).color((0, 0, 1, 1))
    image = render(red | blue, width=W, height=H).astype(int)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    reds = (r > 2 * g + 10) & (r > 2 * b + 10)
    blues = (b > 2 * r + 10) & (b > 2 * g + 10)
    n = covered(image.astype(np.uint8)).sum()
    assert reds.sum() > 0.2 * n and blues.sum() > 0.2 * n
    # The red cube is left of the blue sphere in the default view.
    assert np.nonzero(reds)[1].mean() < np.nonzero(blues)[1].mean()


def test_uncoloured_parts_of_a_coloured_union_stay_yellow():
    blue = cube((10, 10, 10)).color((0, 0, 1, 1))
    plain = sphere(6, 32).translate([20, 0, 5])
    image = render(blue | plain, width=W, height=H).astype(int)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    yellows = (r > 2 * b + 10) & (g > 2 * b + 10)
    whites = (r > 200) & (g > 200) & (b > 200) & covered(image.astype(np.uint8))
    assert yellows.sum() > 1000 and whites.sum() == 0


def test_color_option_overrides_model_colours():
    image = render(sphere().color((1, 0, 0, 1)), width=W, height=H, color=(0, 1, 0))
    r, g, b = image[covered(image)].astype(float).mean(axis=0)
    assert g > 3 * r and g > 3 * b


@pytest.mark.parametrize("order", ["small_first", "small_last"])
def test_depth_test_nearer_cube_hides_farther(order):
    big = cube((20, 20, 20), center=True).to_mesh()
    small_solid = cube((4, 4, 4), center=True).translate([0, -25, 0])
    small = small_solid.to_mesh().with_color((0, 0, 1, 1))
    big = big.with_color((1, 0, 0, 1))
    mesh = Mesh.concatenate([small, big] if order == "small_first" else [big, small])
    camera = Camera((0, -80, 0), (0, 0, 0))  # the small cube sits between the eye and the big one
    image = render(mesh, width=W, height=H, camera=camera, antialias=1).astype(int)
    _, px = project(np.zeros((1, 3)) + [0, -25, 0], camera, width=W, height=H)
    col, row = np.floor(px[0]).astype(int)
    r, g, b = image[row, col]
    assert b > 2 * r + 20
    # Around it the big cube shows.
    r, g, b = image[row, col + 60]
    assert r > 2 * b + 20


def test_shape_renders_filled_from_above():
    disc = Shape(m3d.CrossSection.circle(10, 128))
    ring = disc - Shape(m3d.CrossSection.circle(4, 128))
    for shape in (disc, ring, Shape(m3d.CrossSection.square((30, 8)))):
        camera = default_camera(shape.to_mesh(), width=W, height=H)
        assert camera.projection == "ortho"
        image = render(shape, width=W, height=H, antialias=1)
        half = camera.half_height()
        expected = shape.area() / (2 * half * 2 * half * W / H)
        assert covered(image).mean() == pytest.approx(expected, rel=0.03)
        # Filled: the shape's own colour, lit flat and full.
        pixels = image[covered(image)].astype(float)
        assert pixels.std(axis=0).max() < 2


def test_ring_has_a_hole():
    ring = Shape(m3d.CrossSection.circle(10, 128)) - Shape(m3d.CrossSection.circle(4, 128))
    image = render(ring, width=W, height=H)
    assert not covered(image)[H // 2, W // 2]
    assert covered(image)[H // 2, W // 2 + int(0.35 * H)]


# Factories, not instances: pytest keeps parameters alive until exit, past the kernel's teardown.
@pytest.mark.parametrize("make_empty", [Solid, Mesh.empty, Shape], ids=["solid", "mesh", "shape"])
def test_empty_model_renders_background(make_empty):
    image = render(make_empty(), width=W, height=H)
    assert image.shape == (H, W, 3)
    assert np.all(image == BACKGROUND)


def test_background_option():
    image = render(sphere(), width=W, height=H, background="#000000")
    assert np.all(image[0, 0] == 0) and np.all(image[-1, -1] == 0)
    image = render(Solid(), width=8, height=8, background=(0, 0.5, 1))
    assert image[0, 0].tolist() == [0, 128, 255]


def test_back_faces_have_their_own_colour():
    inside_out = cube((10, 10, 10)).to_mesh()
    inside_out = Mesh(inside_out.vertices, inside_out.faces[:, ::-1])
    image = render(inside_out, width=W, height=H)
    r, g, b = image[covered(image)].astype(float).mean(axis=0)
    assert g > 2 * r and b > 2 * r  # OpenSCAD's green-blue back face tone, not yellow


def test_edges_outline_creases_but_not_smooth_surfaces():
    def dark(image):
        return image.astype(int).sum(axis=2) < 150

    box = cube((10, 10, 10))
    lined, plain = render(box, width=W, height=H, edges=True), render(box, width=W, height=H)
    assert dark(lined).sum() > 3 * dark(plain).sum() + 100
    # A smooth sphere: lines only at the silhouette, none inside.
    image = render(sphere(10, 96), width=W, height=H, edges=True, antialias=1)
    inside = covered(image)
    for _ in range(4):  # erode by 4 pixels
        inside = (inside & np.roll(inside, 1, 0) & np.roll(inside, -1, 0)
                  & np.roll(inside, 1, 1) & np.roll(inside, -1, 1))
    assert dark(image)[inside].mean() < 0.002
    outline = covered(image) & ~inside
    assert dark(image)[outline].mean() > 0.15


def test_edges_at_occlusion_of_parallel_faces():
    big = cube((20, 20, 20), center=True)
    small = cube((4, 4, 4), center=True).translate([0, -12, 0])
    camera = Camera((0, -80, 0), (0, 0, 0))
    plain = render(big | small, width=W, height=H, camera=camera, antialias=1)
    lined = render(big | small, width=W, height=H, camera=camera, antialias=1, edges=True)
    _, px = project(np.array([[2.0, -14, 0]]), camera, width=W, height=H)  # right side of the small cube
    col, row = np.floor(px[0]).astype(int)
    window = (slice(row - 2, row + 3), slice(col - 2, col + 3))
    assert (lined[window] != plain[window]).any()


def test_axes_are_drawn_in_their_colours():
    image = render(Solid(), width=W, height=H, axes=True, camera=Camera.gimbal(distance=40)).astype(int)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    assert ((r > 150) & (g < 80) & (b < 80)).sum() > 20
    assert ((g > 100) & (r < 80) & (b < 80)).sum() > 20
    assert ((b > 150) & (r < 80) & (g < 120)).sum() > 20


def test_axes_are_hidden_inside_the_model():
    ball = sphere(10)
    plain = render(ball, width=W, height=H)
    with_axes = render(ball, width=W, height=H, axes=True)
    changed = np.any(plain != with_axes, axis=2)
    assert changed.sum() > 50
    # The model's middle is untouched: the axes run inside it there.
    rows, cols = np.nonzero(covered(plain))
    r0, c0 = int(rows.mean()), int(cols.mean())
    assert not changed[r0 - 3:r0 + 4, c0 - 3:c0 + 4].any()


def test_near_plane_clips_a_ground_plane_through_the_eye():
    corners = [[-1000, -1000, 0], [1000, -1000, 0], [1000, 1000, 0], [-1000, 1000, 0]]
    ground = Mesh(corners, [[0, 1, 2], [0, 2, 3]])
    camera = Camera((0, 0, 1), (0, 10, 1))
    image = render(ground, width=W, height=H, camera=camera, antialias=1)
    seen = covered(image)
    assert seen[H // 2 + 2:].all()      # below the horizon: ground
    assert not seen[:H // 2 - 2].any()  # above: sky


def test_raster_depth_is_distance_along_the_view():
    camera = Camera((0, -50, 0), (0, 0, 0))
    wall = cube((20, 2, 20), center=True).translate([0, -10, 0]).to_mesh()  # front face at y = -11
    raster = rasterize(wall, camera, width=W, height=H)
    assert raster.face[H // 2, W // 2] >= 0
    assert raster.depth[H // 2, W // 2] == pytest.approx(39, rel=1e-5)
    assert raster.face[0, 0] == -1 and raster.depth[0, 0] == np.inf


def test_large_model_renders():
    ball = sphere(10, 448)  # 100,352 triangles
    assert ball.n_triangles > 100_000
    image = render(ball)
    assert image.shape == (768, 1024, 3)
    assert 0.1 < covered(image).mean() < 0.6


def test_antialias_keeps_coverage():
    one = covered(render(sphere(), width=W, height=H, antialias=1)).mean()
    three = covered(render(sphere(), width=W, height=H, antialias=3)).mean()
    assert three == pytest.approx(one, rel=0.05)


@pytest.mark.parametrize("kwargs", [
    {"width": 0}, {"height": 20000}, {"width": 10.5}, {"antialias": 0}, {"color": (2, 0, 0)},
    {"background": "yellow"}, {"color": "#12345"}, {"camera": "0,0,0,55,0,25,140"},
])
def test_bad_options(kwargs):
    with pytest.raises(InvalidArgument):
        render(sphere(), **kwargs)


def test_not_a_model():
    with pytest.raises(InvalidArgument, match="cannot render"):
        render([1, 2, 3])


def test_importing_render_does_not_import_numba():
    code = "import sys, solidgen.render; print('numba' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
