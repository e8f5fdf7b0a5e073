"""Rendering a 100k-triangle model to a 1024x768 picture: solidgen.render, with OpenSCAD as the anchor.

The model is OpenSCAD's own `sphere(r=10, $fn=316)` (99,852 triangles), made
by solidgen's OpenSCAD-identical tessellation, passed to `render` as a Mesh
so that the timing is the renderer's alone. numba's cache is warmed by one
untimed render first. Timed, as the median (minimum in brackets) of --runs:

* `render(mesh)` with the defaults (2x2 supersampling), and variants:
  no antialiasing; with edges and axes;
* the stages of a 1x picture: rasterize, shade, feature lines;
* `openscad -o x.png --imgsize=1024,768 sphere.scad`, the whole process,
  once (under `xvfb-run -a` when there is no display), where installed.

Target: the default render under 1 s. Exit status 1 when it misses.

    python benchmarks/bench_render.py [--runs N] [--no-openscad]
"""

from __future__ import annotations

import argparse
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from solidgen.geom import primitives
from solidgen.render import render
from solidgen.render.edges import edge_mask
from solidgen.render.picture import default_camera
from solidgen.render.raster import rasterize
from solidgen.render.shading import eye_space_faces, shade

TARGET_S = 1.0
WIDTH, HEIGHT = 1024, 768
FRAGMENTS = 316
SCAD = f"sphere(r=10, $fn={FRAGMENTS});\n"


def timed(fn: Callable[[], object], runs: int) -> tuple[float, float]:
    """(median, minimum) wall time of `runs` calls."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), min(times)


def time_openscad(timeout: float) -> float | None:
    """Seconds for OpenSCAD to write the same sphere as a 1024x768 PNG, or None if it cannot."""
    openscad = shutil.which("openscad")
    if openscad is None:
        return None
    command = [openscad, "-o", "x.png", f"--imgsize={WIDTH},{HEIGHT}", "sphere.scad"]
    if not os.environ.get("DISPLAY") and shutil.which("xvfb-run"):
        command = ["xvfb-run", "-a", *command]
    with tempfile.TemporaryDirectory() as folder:
        Path(folder, "sphere.scad").write_text(SCAD)
        start = time.perf_counter()
        result = subprocess.run(command, cwd=folder, capture_output=True, timeout=timeout)
        elapsed = time.perf_counter() - start
        if result.returncode != 0 or not Path(folder, "x.png").stat().st_size:
            return None
    return elapsed


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=9)
    parser.add_argument("--no-openscad", action="store_true")
    args = parser.parse_args()

    mesh = primitives.sphere(10, FRAGMENTS).to_mesh()
    n = mesh.n_faces
    render(mesh, edges=True, axes=True)  # warm numba's cache (compiles on the very first run)

    print(f"model: sphere $fn={FRAGMENTS}, {n:,} triangles; picture {WIDTH}x{HEIGHT}; "
          f"median [min] of {args.runs} runs\n")
    rows = [
        ("render (default: antialias=2)", lambda: render(mesh)),
        ("render antialias=1", lambda: render(mesh, antialias=1)),
        ("render edges+axes (antialias=2)", lambda: render(mesh, edges=True, axes=True)),
    ]
    camera = default_camera(mesh, width=WIDTH, height=HEIGHT)
    raster = rasterize(mesh, camera, width=WIDTH, height=HEIGHT)
    faces = eye_space_faces(mesh, camera)
    stages = [
        ("  stage: rasterize 1x", lambda: rasterize(mesh, camera, width=WIDTH, height=HEIGHT)),
        ("  stage: eye-space faces + shade 1x",
         lambda: shade(mesh, raster, eye_space_faces(mesh, camera), background=(1.0, 1.0, 1.0))),
        ("  stage: feature lines 1x", lambda: edge_mask(raster, faces, camera)),
    ]
    print(f"{'what':38} {'seconds':>18} {'triangles/s':>14}")
    default_median = None
    for name, fn in rows + stages:
        median, low = timed(fn, args.runs)
        if default_median is None:
            default_median = median
        print(f"{name:38} {median:9.4f} [{low:.4f}] {n / median:14,.0f}")

    if not args.no_openscad:
        try:
            anchor = time_openscad(timeout=300)
        except subprocess.TimeoutExpired:
            anchor = None
        if anchor is None:
            print("\nopenscad: not run (not installed, or it failed)")
        else:
            print(f"\nopenscad -o x.png (whole process, once): {anchor:.3f} s; "
                  f"speed-up openscad / solidgen default render: {anchor / default_median:.1f}x")

    ok = default_median < TARGET_S
    print(f"\ntarget: default render < {TARGET_S} s: {'met' if ok else 'MISSED'} ({default_median:.3f} s)")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
