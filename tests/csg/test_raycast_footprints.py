"""The narrowed footprints cast no fewer pixels than the exact cast covers, the box kernel is the half-space
kernel's twin, and the walk of a root union of differences gives the interval sweep's pixels."""

from __future__ import annotations

import importlib

import numpy as np
import pytest

import solidgen as sg
from solidgen.csg.raycast import front as walk
from solidgen.csg.raycast import vector
from solidgen.csg.raycast.preview import default_camera
from solidgen.csg.raycast.rays import camera_rays
from solidgen.csg.raycast.scene import build_scene
from solidgen.csg.raycast.trace import footprints, trace_scene
from solidgen.render.camera import Camera

W, H = 96, 72


def _random_sphere(rng: np.random.Generator) -> sg.Node:
    """A sphere rotated, translated and now and then scaled unevenly or sheared (an ellipsoid)."""
    node = sg.sphere(float(rng.uniform(0.5, 6)))
    if rng.random() < 0.5:
        node = node.scale(list(rng.uniform(0.4, 1.8, size=3)))
    if rng.random() < 0.3:
        shear = np.eye(4)
        shear[0, 1], shear[1, 2] = rng.uniform(-0.5, 0.5, size=2)
        node = sg.multmatrix(shear.tolist(), node)
    return node.rotate(list(rng.uniform(-180, 180, size=3))).translate(list(rng.uniform(-12, 12, size=3)))


def _random_camera(rng: np.random.Generator) -> Camera:
    spec = ",".join(f"{v:.6g}" for v in (*rng.uniform(-4, 4, size=3), *rng.uniform(-180, 180, size=3),
                                         rng.uniform(15, 90)))
    return Camera.from_openscad(spec, fov=float(rng.uniform(10, 120)),
                                projection="ortho" if rng.random() < 0.4 else "perspective")


def _spans(scene, rays) -> tuple[set[int], int]:
    """The pixels the footprints cast (leaf 0 of the scene), and how many rows were narrowed to outlines."""
    feet = footprints(scene, rays)
    _, row, c0, c1 = vector.footprint_spans(feet.px, feet.py, feet.exact, feet.outline, feet.round, feet.rects,
                                            rays.sy)
    cast = {r * rays.width + c for r, a, b in zip(row, c0, c1) for c in range(a, b)}
    return cast, int(feet.round.sum())


def _exact_hits(scene, rays) -> set[int]:
    """Every pixel of the picture whose ray the sphere kernel counts as a hit (no footprint at all)."""
    frames = vector.leaf_frames(scene.leaves, rays)
    pixels = np.arange(rays.count)
    vx, vy = rays.screen(pixels)
    hit = frames.intervals(np.zeros(rays.count, np.int64), vx, vy)[0]
    return set(pixels[hit].tolist())


@pytest.mark.parametrize("seed", range(40))
def test_sphere_outline_never_misses_a_pixel_the_cast_covers(seed: int) -> None:
    rng = np.random.default_rng(seed)
    scene = build_scene(_random_sphere(rng))
    rays = camera_rays(_random_camera(rng), W, H)
    if seed % 3 == 0:  # a band of rows, as the threads cast them
        start = int(rng.integers(0, H // 2))
        rays = rays.band(start, start + int(rng.integers(1, H // 2)))
    cast, narrowed = _spans(scene, rays)
    hits = _exact_hits(scene, rays)
    assert hits <= cast, f"{len(hits - cast)} pixels missed"
    if narrowed and len(hits) > 200:  # and the outline is tight: about the disc, not the box's hull
        assert len(cast) < 1.25 * len(hits) + 4 * rays.height


def test_outline_of_a_sphere_grazing_a_row_of_pixel_centres() -> None:
    """Looking straight down at a sphere whose top and sides meet pixel centres (to rounding)."""
    for projection in ("ortho", "perspective"):
        camera = Camera(np.array([0.0, 0.0, 40.0]), np.zeros(3), np.array([0.0, 1.0, 0.0]), 2 * np.degrees(
            np.arctan(5 / 0.95 / 40)), projection)
        scene = build_scene(sg.sphere(5))
        rays = camera_rays(camera, 20, 20)
        cast, narrowed = _spans(scene, rays)
        assert narrowed == 1
        assert _exact_hits(scene, rays) <= cast


def test_numba_span_count_matches_the_numpy_spans() -> None:
    from solidgen.csg.raycast.kernels import span_count

    rng = np.random.default_rng(5)
    node = sg.union(*[_random_sphere(rng) for _ in range(6)], sg.cube([3, 4, 5]).rotate([20, 30, 40]))
    for camera in (_random_camera(rng) for _ in range(6)):
        scene = build_scene(node)
        rays = camera_rays(camera, W, H)
        feet = footprints(scene, rays)
        shape = (feet.px, feet.py, feet.exact, feet.outline, feet.round, feet.rects)
        _, _, c0, c1 = vector.footprint_spans(*shape, rays.sy)
        assert span_count(*shape, rays.sy).sum() == (c1 - c0).sum()


def test_box_kernel_gives_the_half_space_kernel_values() -> None:
    rng = np.random.default_rng(3)
    n = 20_000
    lo, hi = rng.uniform(-3, 0, size=(n, 3)), rng.uniform(0, 3, size=(n, 3))
    lo[: n // 4] = 0.0  # faces through the origin
    o = rng.uniform(-5, 5, size=(n, 3))
    o[n // 4: n // 2, 0] = lo[n // 4: n // 2, 0]  # origins on a face
    d = rng.normal(size=(n, 3))
    d[rng.random((n, 3)) < 0.2] = 0.0  # rays parallel to faces
    planes = np.stack([np.vstack([np.column_stack([-np.eye(3), -a]), np.column_stack([np.eye(3), b])])
                       for a, b in zip(lo, hi)])
    ray = (*o.T, *d.T)
    want = vector._poly(*ray, planes, np.full(n, 6), np.arange(n))
    got = vector._box(*ray, list(lo.T), list(hi.T))
    np.testing.assert_array_equal(got[0], want[0])
    for a, b in zip(got[1:], want[1:]):
        np.testing.assert_array_equal(a[want[0]], b[want[0]])
    assert want[0].mean() > 0.1


def _union_of_differences(seed: int, cuts: int) -> sg.Node:
    """Spheres minus cubes, cubes minus spheres, cylinders minus `cuts` boxes, and a few lone leaves."""
    rng = np.random.default_rng(seed)
    terms = []
    for i in range(8):
        at = list(rng.uniform(-10, 10, size=3))
        if i % 4 == 0:
            term = sg.sphere(float(rng.uniform(2, 4)), fn=24) - sg.cube(float(rng.uniform(2, 5)), center=True)
        elif i % 4 == 1:
            term = sg.cube(list(rng.uniform(3, 6, size=3)), center=True) - sg.sphere(float(rng.uniform(1.5, 3.5)))
        elif i % 4 == 2:
            holes = [sg.cube([0.8, 0.8, 9], center=True).translate([float(x), 0, 0]) for x in np.linspace(-2, 2, cuts)]
            term = sg.difference(sg.cylinder(h=5, r=3, center=True, fn=24), *holes)
        else:
            term = sg.cube(list(rng.uniform(1, 3, size=3)))
        terms.append(term.rotate(list(rng.uniform(0, 90, size=3))).translate(at))
    return sg.union(*terms)


@pytest.mark.parametrize("cuts", [2, walk.FEW_CUTS + 3])  # every pair intersected up front; the grid
@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize("projection", ["perspective", "ortho"])
def test_walk_of_a_union_of_differences_matches_the_interval_sweep(cuts: int, seed: int, projection: str,
                                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    node = _union_of_differences(seed, cuts)
    scene = build_scene(node)
    camera = default_camera(scene, width=W, height=H)
    if projection == "ortho":
        camera = Camera(camera.eye, camera.center, camera.up, camera.fov, "ortho")
    rays = camera_rays(camera, W, H)
    assert walk.applies(scene, footprints(scene, rays))
    walked = trace_scene(scene, rays, numba=False)
    monkeypatch.setattr(walk, "applies", lambda *args: False)
    swept = trace_scene(scene, rays, numba=False)
    assert swept.covered.sum() > 300
    for name in ("depth", "leaf", "face", "normal", "back"):
        np.testing.assert_array_equal(getattr(walked, name), getattr(swept, name))
    # The numba sweep sorts equal endpoints in another order, so where the faces of two cutters
    # coincide it may name the other one: the same depth, and the same plane.
    numba_swept = trace_scene(scene, rays, numba=True)
    np.testing.assert_array_equal(walked.depth, numba_swept.depth)
    np.testing.assert_array_equal(walked.back, numba_swept.back)
    np.testing.assert_allclose(walked.normal, numba_swept.normal, atol=1e-12)
    monkeypatch.setattr(importlib.import_module("solidgen.csg.raycast.preview"), "uses_numba", lambda *args: False)
    swept_picture = sg.preview(node, width=W, height=H, camera=camera)
    monkeypatch.undo()
    assert (sg.preview(node, width=W, height=H, camera=camera) == swept_picture).all()


def test_walk_takes_only_unions_of_convex_leaves_and_their_differences() -> None:
    leaves_only = sg.sphere(3) | sg.cube(2).translate([5, 0, 0])
    nested = (sg.sphere(3) - sg.cube(2)) | (sg.cube(4) - (sg.cube(2) & sg.sphere(1.5))).translate([9, 0, 0])
    with_torus = (sg.sphere(3) - sg.cube(2)) | sg.torus(4, 1)
    for node in (leaves_only, nested, with_torus):
        assert walk.terms(build_scene(node)) is None
    found = walk.terms(build_scene((sg.sphere(3) - sg.cube(2)) | sg.cube(1).translate([6, 0, 0])
                                   | (sg.cube(5) - sg.sphere(1) - sg.sphere(2)).translate([0, 9, 0])))
    assert found is not None
    assert len(found.minuend) == 2 and len(found.cutter) == 3 and len(found.alone) == 1 and found.most == 2
