"""Ray-cast preview against full evaluation + render, and against OpenSCAD's own preview (OpenCSG).

For each boolean-heavy model, in one process, at 800x600:

* preview: `solidgen.preview(node)` -- the CSG tree ray cast, no booleans evaluated
  (median of --repeat runs after one warm-up, which also loads numba's cache);
* full: evaluate the tree with manifold3d (geometry cache cleared first) and
  rasterize the mesh with the same picture size (`render(..., antialias=1)`);
  the ratio full / preview is the speed-up;

then, for the models OpenSCAD's preview anchor was given for (the 400-hole
plate, the Menger sponge, the 8x8 sphere grid), the whole processes side by
side: `solidgen render model.scad --preview --imgsize 800,600 -o x.png`
against `xvfb-run openscad --preview --imgsize=800,600 -o x.png model.scad`.

Both processes get one untimed warm-up run first (OS file cache, and for solidgen the byte-code
cache: the subprocess writes its .pyc files under a private PYTHONPYCACHEPREFIX, as an installed
package has them, even where PYTHONDONTWRITEBYTECODE is set); the timed runs alternate between the
two, so a change in the machine's load falls on both.

Checks (exit 1 when one fails): preview under 0.5 s for trees of up to ~1,000
primitives; preview faster than full evaluation wherever that takes over a
second; the whole `solidgen render --preview` process faster than OpenSCAD's
preview of the same file. The machine is shared: absolute times vary with its load, ratios
measured side by side less so.

    python benchmarks/bench_preview.py [--quick] [--no-openscad] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))

from bench_booleans import (
    MINKOWSKI_SCAD,
    PLATE_SCAD,
    SPHERE_GRID_SCAD,
    menger_bars,
    menger_scad,
    menger_sg,
    minkowski_sg,
    plate_sg,
    sphere_grid_sg,
)

import solidgen as sg
from solidgen.csg.evaluate import CACHE
from solidgen.render.picture import render

WIDTH, HEIGHT = 800, 600
INTERACTIVE_S = 0.5


# -- models of our own -------------------------------------------------------------------------


def sphere_cube_grid_sg(n: int = 8) -> sg.Node:
    """An n x n x n grid of spheres each minus a cube (their corners cut off)."""
    cell = sg.sphere(5, fn=32) - sg.cube(7.4, center=True)
    return sg.union(*[cell.translate([12 * i, 12 * j, 12 * k]) for i in range(n) for j in range(n) for k in range(n)])


def sphere_cube_grid_scad(n: int = 8) -> str:
    return (f"for (i = [0:{n - 1}], j = [0:{n - 1}], k = [0:{n - 1}]) translate([12 * i, 12 * j, 12 * k])\n"
            f"    difference() {{ sphere(5, $fn=32); cube(7.4, center=true); }}\n")


def overlapping_tree_sg(count: int = 2000, seed: int = 7) -> sg.Node:
    """A tree of `count` overlapping spheres and boxes: a union of small differences and intersections."""
    rng = np.random.default_rng(seed)
    parts = []
    for g in range(count // 4):
        centre = rng.uniform(0, 100, size=3)
        ball = sg.sphere(float(rng.uniform(3, 6)), fn=24).translate(list(centre))
        box = sg.cube(list(rng.uniform(3, 8, size=3)), center=True).rotate(list(rng.uniform(0, 90, size=3)))
        box = box.translate(list(centre + rng.uniform(-2, 2, size=3)))
        other = sg.sphere(float(rng.uniform(2, 4)), fn=24).translate(list(centre + rng.uniform(-4, 4, size=3)))
        core = sg.cube(list(rng.uniform(4, 9, size=3)), center=True).translate(list(centre))
        if g % 2:
            parts.append(sg.difference(sg.union(ball, box), other) | core)
        else:
            parts.append(sg.intersection(ball, core) | sg.difference(box, other))
    return sg.union(*parts)


@dataclass
class Model:
    name: str
    note: str
    build: Callable[[], sg.Node]
    primitives: int
    scad: str | None = None  # given for the models with an OpenSCAD preview anchor


MODELS = [
    Model("plate_400_holes", "cube minus 400 cylinders $fn=32", plate_sg, 401, PLATE_SCAD),
    Model("menger_3", f"cube minus {len(menger_bars())} bars", menger_sg, 1 + len(menger_bars()), menger_scad()),
    Model("sphere_grid", "union of 8x8 spheres $fn=32", sphere_grid_sg, 64, SPHERE_GRID_SCAD),
    Model("sphere_cube_8x8x8", "union of 512 (sphere - cube)", sphere_cube_grid_sg, 1024, sphere_cube_grid_scad()),
    Model("minkowski_star", "minkowski(star prism, sphere): a mesh leaf", minkowski_sg, 2, MINKOWSKI_SCAD),
    Model("overlap_2000", "2,000 overlapping spheres and boxes", overlapping_tree_sg, 2000),
]


def time_preview(node: sg.Node, repeat: int) -> tuple[float, np.ndarray]:
    image = sg.preview(node, width=WIDTH, height=HEIGHT)  # warm-up (numba cache, first allocations)
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        image = sg.preview(node, width=WIDTH, height=HEIGHT)
        times.append(time.perf_counter() - t0)
    return statistics.median(times), image


def time_full(node: sg.Node, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        CACHE.clear()
        t0 = time.perf_counter()
        render(node.solid(), width=WIDTH, height=HEIGHT, antialias=1)
        times.append(time.perf_counter() - t0)
    return statistics.median(times)


def openscad_command() -> list[str] | None:
    exe = shutil.which("openscad")
    if exe is None:
        return None
    return ["xvfb-run", "-a", exe] if shutil.which("xvfb-run") else [exe]


def _children_cpu() -> float:
    used = resource.getrusage(resource.RUSAGE_CHILDREN)
    return used.ru_utime + used.ru_stime


def run_once(cmd: list[str], output: Path, env: dict[str, str] | None, timeout: float = 300.0
             ) -> tuple[float, float] | None:
    """Wall time and CPU time (user + system, its children included) of one whole process, or None
    when it fails. On a loaded machine the CPU time says more: the wall time adds the waits for a core."""
    output.unlink(missing_ok=True)
    cpu0 = _children_cpu()
    t0 = time.perf_counter()
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, check=False, env=env)
    except subprocess.TimeoutExpired:
        return None
    if done.returncode != 0 or not output.exists():
        print(f"    failed: {' '.join(cmd[:3])}...: {(done.stderr or done.stdout).strip()[-300:]}")
        return None
    return time.perf_counter() - t0, _children_cpu() - cpu0


def time_processes(commands: list[tuple[list[str], Path, dict[str, str] | None]], runs: int
                   ) -> list[tuple[float, float] | None]:
    """Median (wall, CPU) time of each command, after one untimed warm-up each, the runs interleaved."""
    times: list[list[tuple[float, float]] | None] = [[] for _ in commands]
    for round_ in range(runs + 1):
        for i, (cmd, output, env) in enumerate(commands):
            if times[i] is None:
                continue
            took = run_once(cmd, output, env)
            if took is None:
                times[i] = None
            elif round_ > 0:
                times[i].append(took)  # type: ignore[union-attr]
    return [(statistics.median(w for w, _ in t), statistics.median(c for _, c in t)) if t else None
            for t in times]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    parser.add_argument("--no-openscad", action="store_true", help="skip the whole-process comparison")
    parser.add_argument("--only", nargs="*", default=None, help="run only these models")
    args = parser.parse_args(argv)
    repeat = 2 if args.quick else 5
    models = [m for m in MODELS if not args.only or m.name in args.only]
    print(f"{WIDTH}x{HEIGHT}; preview median of {repeat} after a warm-up; full = manifold evaluation "
          f"(cache cleared) + rasterized render, median of {max(1, repeat // 2)}")
    print(f"{'model':20} {'prims':>6} {'preview s':>10} {'full s':>9} {'full/preview':>13}  note")
    failed = []
    for model in models:
        node = model.build()
        preview_s, _ = time_preview(node, repeat)
        full_s = time_full(node, max(1, repeat // 2))
        print(f"{model.name:20} {model.primitives:6d} {preview_s:10.3f} {full_s:9.3f} {full_s / preview_s:12.1f}x"
              f"  {model.note}", flush=True)
        if model.primitives <= 1100 and preview_s > INTERACTIVE_S:
            failed.append(f"{model.name}: preview {preview_s:.3f} s is not interactive (< {INTERACTIVE_S} s)")
        if full_s > 1.0 and preview_s >= full_s:
            failed.append(f"{model.name}: preview {preview_s:.3f} s is not faster than full {full_s:.3f} s")
    cmd = None if args.no_openscad else openscad_command()
    if cmd is not None:
        print()
        print("whole process, 800x600 picture: solidgen render --preview vs xvfb-run openscad --preview "
              f"(median of {repeat}, interleaved, after a warm-up)")
        print(f"{'model':20} {'solidgen s':>11} {'openscad s':>11} {'openscad/solidgen':>18}"
              f" {'solidgen cpu s':>15} {'openscad cpu s':>15}")
        solidgen = [str(Path(sys.executable).with_name("solidgen"))]
        if not Path(solidgen[0]).exists():
            solidgen = [sys.executable, "-m", "solidgen.cli.entry"]
        with tempfile.TemporaryDirectory() as tmp:
            env = {**os.environ, "PYTHONPYCACHEPREFIX": str(Path(tmp, "pycache"))}
            env.pop("PYTHONDONTWRITEBYTECODE", None)
            for model in models:
                if model.scad is None:
                    continue
                scad = Path(tmp, f"{model.name}.scad")
                scad.write_text(model.scad)
                ours_png, theirs_png = Path(tmp, "ours.png"), Path(tmp, "theirs.png")
                ours_t, theirs_t = time_processes([
                    ([*solidgen, "render", str(scad), "--preview", "--imgsize", f"{WIDTH},{HEIGHT}", "-o",
                      str(ours_png)], ours_png, env),
                    ([*cmd, "--preview", f"--imgsize={WIDTH},{HEIGHT}", "-o", str(theirs_png), str(scad)],
                     theirs_png, None),
                ], repeat)
                ours, theirs = (None if t is None else t[0] for t in (ours_t, theirs_t))
                ours_cpu, theirs_cpu = (float("nan") if t is None else t[1] for t in (ours_t, theirs_t))
                ratio = f"{theirs / ours:17.2f}x" if ours and theirs else f"{'-':>18}"
                print(f"{model.name:20} {ours or float('nan'):11.3f} {theirs or float('nan'):11.3f} {ratio}"
                      f" {ours_cpu:15.3f} {theirs_cpu:15.3f}", flush=True)
                if ours is None:
                    failed.append(f"{model.name}: solidgen render --preview failed")
                elif theirs is not None and ours >= theirs:
                    failed.append(f"{model.name}: whole process {ours:.3f} s is not faster than OpenSCAD's "
                                  f"preview {theirs:.3f} s")
    print()
    for line in failed:
        print("CHECK FAILED:", line)
    print("all checks hold" if not failed else f"{len(failed)} check(s) failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
