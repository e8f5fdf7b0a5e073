"""Boolean-heavy models timed three ways in one process: solidgen, raw manifold3d, OpenSCAD 2021.01.

For each model this measures

* solidgen: the whole pipeline -- build the node tree with the public API,
  evaluate it (`node.solid()`) and force the lazy kernel with `.volume()`;
  the geometry cache is cleared before every repetition so each one really
  evaluates;
* manifold3d: the same boolean work written directly against the kernel.
  Its input meshes are OpenSCAD's tessellation (primitives, and the
  extrusions with OpenSCAD's side triangles), made once *outside* the timed
  region by solidgen itself and handed over as (vertices, triangles) arrays,
  so both sides cut exactly the same triangles. Inside the timed region it
  builds each distinct mesh once with ``Manifold(Mesh64(...))`` (as
  solidgen's cache does), transforms it, runs batch_boolean / minkowski_sum
  and calls ``.volume()``. manifold3d's own ``Manifold.sphere``/``cylinder``
  are not used: their vertex placement differs from OpenSCAD's. For the
  extrusions, manifold3d's own ``CrossSection.extrude`` is timed as well and
  shown below the table: it is what a kernel user would write, but it splits
  twisted side quads along other diagonals, so its volume differs;
* OpenSCAD: the same model as a .scad file through ``openscad -o x.stl``,
  the whole process, once, with a timeout.

The ratio solidgen / manifold3d is our overhead on top of the kernel (target
<= 1.3); the speed-up is OpenSCAD's time over solidgen's. Volumes of
solidgen and manifold3d must agree to 1e-6 relative; OpenSCAD's (read back
from its STL, which rounds coordinates) is shown for reference.

    python benchmarks/bench_booleans.py [--quick] [--no-openscad] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import gc
import math
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

import manifold3d as m3d
import numpy as np

import solidgen as sg
from solidgen.csg.evaluate import CACHE
from solidgen import showcase
from solidgen.geom import primitives
from solidgen.geom.solid import Solid

TARGET_RATIO = 1.3
VOLUME_RTOL = 1e-6


# -- kernel inputs prepared outside the timed region ----------------------------------------


def mesh_arrays(solid: Solid) -> tuple[np.ndarray, np.ndarray]:
    """(vertices, triangles) of a primitive, as writeable C arrays the kernel's Mesh64 accepts."""
    mesh = solid.manifold.to_mesh64()
    verts = np.array(np.asarray(mesh.vert_properties)[:, :3], dtype=np.float64, order="C")
    tris = np.array(mesh.tri_verts, dtype=np.uint64, order="C")
    return verts, tris


def kernel_solid(arrays: tuple[np.ndarray, np.ndarray]) -> m3d.Manifold:
    """A manifold from prepared arrays: the kernel work of building one primitive."""
    verts, tris = arrays
    return m3d.Manifold(m3d.Mesh64(vert_properties=verts, tri_verts=tris))


# -- the models ------------------------------------------------------------------------------


@dataclass
class Model:
    name: str
    note: str
    build: Callable[[], sg.Node]                  # solidgen: returns the node tree (timed)
    prepare: Callable[[], Callable[[], m3d.Manifold]]  # raw: untimed set-up -> timed kernel work
    scad: str
    # What a manifold3d user would write without OpenSCAD's triangles (CrossSection.extrude):
    # shown for reference; its triangulation, so possibly its volume, differs.
    native: Callable[[], Callable[[], m3d.Manifold]] | None = None


def star(points: int, outer: float, inner: float) -> list[tuple[float, float]]:
    out = []
    for i in range(2 * points):
        a = math.pi * i / points
        r = outer if i % 2 == 0 else inner
        out.append((r * math.cos(a), r * math.sin(a)))
    return out


def scad_points(points: list[tuple[float, float]]) -> str:
    return "[" + ", ".join(f"[{x!r}, {y!r}]" for x, y in points) + "]"


# 1. union of an 8x8 grid of overlapping spheres, $fn=32

GRID_N, GRID_R, GRID_STEP, GRID_FN = 8, 6.0, 10.0, 32


def sphere_grid_sg() -> sg.Node:
    return sg.union(*[sg.sphere(GRID_R, fn=GRID_FN).translate([i * GRID_STEP, j * GRID_STEP, 0])
                      for i in range(GRID_N) for j in range(GRID_N)])


def sphere_grid_raw() -> Callable[[], m3d.Manifold]:
    ball = mesh_arrays(primitives.sphere(GRID_R, GRID_FN))

    def run() -> m3d.Manifold:
        s = kernel_solid(ball)
        parts = [s.translate((i * GRID_STEP, j * GRID_STEP, 0.0)) for i in range(GRID_N) for j in range(GRID_N)]
        return m3d.Manifold.batch_boolean(parts, m3d.OpType.Add)
    return run


SPHERE_GRID_SCAD = f"""
union() for (i = [0:{GRID_N - 1}], j = [0:{GRID_N - 1}])
    translate([i * {GRID_STEP}, j * {GRID_STEP}, 0]) sphere({GRID_R}, $fn={GRID_FN});
"""

# 2. a plate with 20 x 20 cylindrical holes

HOLES_N, HOLES_STEP, HOLE_R, HOLE_FN, PLATE_T = 20, 10.0, 3.0, 32, 5.0
PLATE = (HOLES_N * HOLES_STEP, HOLES_N * HOLES_STEP, PLATE_T)


def _hole_at(i: int, j: int) -> tuple[float, float, float]:
    return (HOLES_STEP / 2 + i * HOLES_STEP, HOLES_STEP / 2 + j * HOLES_STEP, -1.0)


def plate_sg() -> sg.Node:
    holes = [sg.cylinder(h=PLATE_T + 2, r=HOLE_R, fn=HOLE_FN).translate(_hole_at(i, j))
             for i in range(HOLES_N) for j in range(HOLES_N)]
    return sg.difference(sg.cube(list(PLATE)), *holes)


def plate_raw() -> Callable[[], m3d.Manifold]:
    plate = mesh_arrays(primitives.cube(PLATE))
    hole = mesh_arrays(primitives.cylinder(PLATE_T + 2, HOLE_R, HOLE_R, HOLE_FN))

    def run() -> m3d.Manifold:
        h = kernel_solid(hole)
        parts = [kernel_solid(plate)] + [h.translate(_hole_at(i, j)) for i in range(HOLES_N) for j in range(HOLES_N)]
        return m3d.Manifold.batch_boolean(parts, m3d.OpType.Subtract)
    return run


PLATE_SCAD = f"""
difference() {{
    cube([{PLATE[0]}, {PLATE[1]}, {PLATE[2]}]);
    for (i = [0:{HOLES_N - 1}], j = [0:{HOLES_N - 1}])
        translate([{HOLES_STEP / 2} + i * {HOLES_STEP}, {HOLES_STEP / 2} + j * {HOLES_STEP}, -1])
            cylinder(h={PLATE_T + 2}, r={HOLE_R}, $fn={HOLE_FN});
}}
"""

# 3. minkowski of a non-convex (star) prism with a sphere

STAR5 = star(5, 20.0, 8.0)
MINK_H, MINK_R, MINK_FN = 10.0, 2.0, 24


def minkowski_sg() -> sg.Node:
    return sg.minkowski(sg.linear_extrude(MINK_H, sg.polygon(STAR5)), sg.sphere(MINK_R, fn=MINK_FN))


def minkowski_raw() -> Callable[[], m3d.Manifold]:
    prism = mesh_arrays(sg.linear_extrude(MINK_H, sg.polygon(STAR5)).solid())
    ball = mesh_arrays(primitives.sphere(MINK_R, MINK_FN))

    def run() -> m3d.Manifold:
        return kernel_solid(prism).minkowski_sum(kernel_solid(ball))
    return run


def minkowski_native() -> Callable[[], m3d.Manifold]:
    outline = np.array(STAR5, dtype=np.float64)
    ball = mesh_arrays(primitives.sphere(MINK_R, MINK_FN))

    def run() -> m3d.Manifold:
        prism = m3d.CrossSection([outline], m3d.FillRule.EvenOdd).extrude(MINK_H)
        return prism.minkowski_sum(kernel_solid(ball))
    return run


MINKOWSKI_SCAD = f"""
minkowski() {{
    linear_extrude({MINK_H}) polygon({scad_points(STAR5)});
    sphere({MINK_R}, $fn={MINK_FN});
}}
"""

# 4. a twisted extrusion with 200 slices

STAR12 = star(12, 20.0, 12.0)
TWIST_H, TWIST, TWIST_SLICES = 60.0, 360.0, 200


def twist_sg() -> sg.Node:
    return sg.linear_extrude(TWIST_H, sg.polygon(STAR12), twist=TWIST, slices=TWIST_SLICES)


def twist_raw() -> Callable[[], m3d.Manifold]:
    # OpenSCAD's side triangles (each twisted quad split along its shorter diagonal), made by solidgen.
    mesh = mesh_arrays(twist_sg().solid())

    def run() -> m3d.Manifold:
        return kernel_solid(mesh)
    return run


def twist_native() -> Callable[[], m3d.Manifold]:
    outline = np.array(STAR12, dtype=np.float64)

    def run() -> m3d.Manifold:
        # OpenSCAD's twist is clockwise; manifold's n_divisions counts the layers between the ends.
        return m3d.CrossSection([outline], m3d.FillRule.EvenOdd).extrude(TWIST_H, TWIST_SLICES - 1, -TWIST)
    return run


TWIST_SCAD = f"""
linear_extrude(height={TWIST_H}, twist={TWIST}, slices={TWIST_SLICES}) polygon({scad_points(STAR12)});
"""

# 5. a depth-3 Menger sponge: a cube minus the cross of square tunnels at every level

MENGER_DEPTH = 3


def menger_bars() -> list[tuple[tuple[float, float, float], tuple[float, float, float]]]:
    """(size, offset) of every tunnel, the same list for solidgen and the kernel."""
    return showcase.menger_bars(MENGER_DEPTH)


def menger_sg() -> sg.Node:
    size = 3.0 ** MENGER_DEPTH
    return sg.difference(sg.cube(size), *[sg.cube(list(s)).translate(o) for s, o in menger_bars()])


def menger_raw() -> Callable[[], m3d.Manifold]:
    size = 3.0 ** MENGER_DEPTH
    bars = menger_bars()
    shapes = {s: mesh_arrays(primitives.cube(s)) for s in {s for s, _ in bars}}
    body = mesh_arrays(primitives.cube((size, size, size)))

    def run() -> m3d.Manifold:
        built = {s: kernel_solid(a) for s, a in shapes.items()}
        parts = [kernel_solid(body)] + [built[s].translate(o) for s, o in bars]
        return m3d.Manifold.batch_boolean(parts, m3d.OpType.Subtract)
    return run


def menger_scad() -> str:
    size = 3.0 ** MENGER_DEPTH
    lines = [f"difference() {{\n    cube({size});"]
    for s, o in menger_bars():
        lines.append(f"    translate([{o[0]}, {o[1]}, {o[2]}]) cube([{s[0]}, {s[1]}, {s[2]}]);")
    lines.append("}")
    return "\n".join(lines) + "\n"


MODELS = [
    Model("sphere_grid", f"union of {GRID_N}x{GRID_N} spheres $fn={GRID_FN}", sphere_grid_sg, sphere_grid_raw,
          SPHERE_GRID_SCAD),
    Model("plate_400_holes", f"plate minus {HOLES_N}x{HOLES_N} cylinders $fn={HOLE_FN}", plate_sg, plate_raw,
          PLATE_SCAD),
    Model("minkowski_star", f"minkowski(star prism, sphere $fn={MINK_FN})", minkowski_sg, minkowski_raw,
          MINKOWSKI_SCAD, minkowski_native),
    Model("twisted_extrude", f"12-point star, twist={TWIST:g}, slices={TWIST_SLICES}", twist_sg, twist_raw,
          TWIST_SCAD, twist_native),
    Model("menger_3", f"Menger sponge depth {MENGER_DEPTH} (1 cube - {len(menger_bars())} bars)", menger_sg,
          menger_raw, menger_scad()),
]


# -- timing ----------------------------------------------------------------------------------


def time_solidgen(model: Model) -> tuple[float, float]:
    CACHE.clear()
    gc.collect()
    t0 = time.perf_counter()
    volume = model.build().solid().volume()
    return time.perf_counter() - t0, volume


def time_kernel(run: Callable[[], m3d.Manifold]) -> tuple[float, float]:
    gc.collect()
    t0 = time.perf_counter()
    volume = float(run().volume())
    return time.perf_counter() - t0, volume


def openscad_command() -> list[str] | None:
    """How to call OpenSCAD here: plainly, or under xvfb-run when it wants a display; None if absent."""
    exe = shutil.which("openscad")
    if exe is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        src = Path(tmp, "probe.scad")
        src.write_text("cube(1);\n")
        candidates = [[exe]]
        if shutil.which("xvfb-run"):
            candidates.append(["xvfb-run", "-a", exe])
        for cmd in candidates:
            try:
                done = subprocess.run([*cmd, "-o", str(Path(tmp, "probe.stl")), str(src)],
                                      capture_output=True, timeout=60)
            except subprocess.TimeoutExpired:
                continue
            if done.returncode == 0 and Path(tmp, "probe.stl").exists():
                return cmd
    return None


def stl_volume(path: Path) -> float:
    """Signed volume of an STL (ASCII, as OpenSCAD writes it, or binary)."""
    data = path.read_bytes()
    if data[:5] == b"solid" and b"facet" in data[:1024]:
        nums = re.findall(rb"vertex\s+(\S+)\s+(\S+)\s+(\S+)", data)
        tri = np.array(nums, dtype=np.float64).reshape(-1, 3, 3)
    else:
        count = int(np.frombuffer(data[80:84], np.uint32)[0])
        rec = np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")])
        tri = np.frombuffer(data[84:84 + 50 * count], rec)["v"].astype(np.float64)
    return float(np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6.0)


def time_openscad(cmd: list[str], model: Model, folder: Path,
                  timeout: float) -> tuple[float | None, float | None, str]:
    """(seconds, volume, status) of one whole `openscad -o x.stl x.scad` run."""
    src = folder / f"{model.name}.scad"
    out = folder / f"{model.name}.stl"
    src.write_text(model.scad)
    t0 = time.perf_counter()
    try:
        done = subprocess.run([*cmd, "-o", str(out), str(src)], capture_output=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, None, f"> {timeout:g} s timeout"
    elapsed = time.perf_counter() - t0
    if done.returncode != 0 or not out.exists():
        tail = done.stderr.decode(errors="replace").strip().splitlines()[-1:] or ["no output"]
        return None, None, f"failed: {tail[0]}"
    return elapsed, stl_volume(out), "ok"


# -- report ----------------------------------------------------------------------------------


def package_version(name: str) -> str:
    try:
        return version(name)
    except PackageNotFoundError:
        return "?"


def fmt_s(x: float | None) -> str:
    """Seconds to 4 decimals below 10 s, else 2."""
    if x is None:
        return "-"
    return f"{x:.4f}" if x < 10 else f"{x:.2f}"


@dataclass
class Row:
    model: Model
    sg_times: list[float]
    raw_times: list[float]
    sg_volume: float
    raw_volume: float
    scad_s: float | None = None
    scad_volume: float | None = None
    scad_status: str = "skipped"
    native_times: list[float] | None = None
    native_volume: float | None = None

    @property
    def sg_median(self) -> float:
        return statistics.median(self.sg_times)

    @property
    def raw_median(self) -> float:
        return statistics.median(self.raw_times)

    @property
    def ratio(self) -> float:
        return self.sg_median / self.raw_median

    @property
    def same_volume(self) -> bool:
        return math.isclose(self.sg_volume, self.raw_volume, rel_tol=VOLUME_RTOL)


def measure(model: Model, repeat: int) -> Row:
    """Median-ready timings of solidgen and the kernel, interleaved so drift hits both alike."""
    run = model.prepare()
    native = model.native() if model.native else None
    # One untimed warm-up each: first-call costs (imports, the kernel's thread pool) are not the model's.
    time_solidgen(model)
    time_kernel(run)
    sg_times, raw_times, native_times = [], [], []
    sg_volume = raw_volume = native_volume = math.nan
    for _ in range(repeat):
        t, sg_volume = time_solidgen(model)
        sg_times.append(t)
        t, raw_volume = time_kernel(run)
        raw_times.append(t)
        if native is not None:
            t, native_volume = time_kernel(native)
            native_times.append(t)
    row = Row(model, sg_times, raw_times, sg_volume, raw_volume)
    if native is not None:
        row.native_times, row.native_volume = native_times, native_volume
    return row


def print_table(rows: list[Row]) -> None:
    head = (f"{'model':<17} {'solidgen s':>18} {'manifold3d s':>18} {'ratio':>6} {'<=1.3':>5} "
            f"{'openscad s':>16} {'speed-up':>9}")
    print(head)
    print("-" * len(head))
    for row in rows:
        if row.scad_s is not None:
            up = row.scad_s / row.sg_median
            scad_col, speed = fmt_s(row.scad_s), (f"{up:.0f}x" if up >= 10 else f"{up:.1f}x")
        elif row.scad_status.startswith(">"):
            limit = float(row.scad_status.split()[1])
            scad_col, speed = f"> {limit:g} timeout", f"> {limit / row.sg_median:.0f}x"
        else:
            scad_col, speed = ("-" if row.scad_status == "skipped" else "failed"), "-"
        print(f"{row.model.name:<17} {fmt_s(row.sg_median):>8} [{fmt_s(min(row.sg_times)):>7}] "
              f"{fmt_s(row.raw_median):>8} [{fmt_s(min(row.raw_times)):>7}] {row.ratio:>6.2f} "
              f"{'yes' if row.ratio <= TARGET_RATIO else 'NO':>5} {scad_col:>16} {speed:>9}")
    print()
    print(f"{'model':<17} {'solidgen volume':>18} {'manifold3d volume':>18} {'same':>5} "
          f"{'openscad volume':>16}  description")
    for row in rows:
        scad_v = "-" if row.scad_volume is None else f"{row.scad_volume:.6f}"
        print(f"{row.model.name:<17} {row.sg_volume:>18.6f} {row.raw_volume:>18.6f} "
              f"{'yes' if row.same_volume else 'NO':>5} {scad_v:>16}  {row.model.note}")
    print(f"(same: solidgen and manifold3d volumes agree to {VOLUME_RTOL:g} relative; OpenSCAD's is read back "
          "from its STL, whose coordinates are rounded)")
    for row in rows:
        if row.native_times:
            same = math.isclose(row.native_volume, row.sg_volume, rel_tol=VOLUME_RTOL)
            print(f"{row.model.name}: manifold3d's own CrossSection.extrude instead of OpenSCAD's triangles: "
                  f"{fmt_s(statistics.median(row.native_times))} s (solidgen / that "
                  f"{row.sg_median / statistics.median(row.native_times):.2f}), volume {row.native_volume:.6f}"
                  + ("" if same else f" ({row.native_volume / row.sg_volume - 1:+.2%}: it splits the side "
                                     "quads along other diagonals)"))
    for row in rows:
        if row.scad_status.startswith("failed"):
            print(f"OpenSCAD {row.model.name}: {row.scad_status}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="3 repetitions instead of 9")
    parser.add_argument("--repeat", type=int, default=None, help="repetitions per timing (overrides --quick)")
    parser.add_argument("--no-openscad", action="store_true", help="skip the OpenSCAD runs")
    parser.add_argument("--openscad-timeout", type=float, default=300.0, help="seconds per OpenSCAD run")
    parser.add_argument("--only", nargs="*", default=None, help="run only these models")
    args = parser.parse_args(argv)
    repeat = args.repeat or (3 if args.quick else 9)
    models = [m for m in MODELS if not args.only or m.name in args.only]

    cmd = None if args.no_openscad else openscad_command()
    print(f"solidgen {sg.__version__}, manifold3d {package_version('manifold3d')}, numpy {np.__version__}, "
          f"Python {sys.version.split()[0]}")
    print(f"{repeat} repetitions per timing (median; min in brackets), solidgen and manifold3d interleaved; "
          f"geometry cache cleared before each solidgen run")
    print("manifold3d baseline: primitives (and extrusions) meshed once outside the timing with solidgen's "
          "OpenSCAD tessellation, timed from Manifold(Mesh64) on")
    if args.no_openscad:
        print("OpenSCAD: skipped (--no-openscad)")
    elif cmd is None:
        print("OpenSCAD: not found (or not runnable), column left empty")
    else:
        version = subprocess.run([*cmd, "--version"], capture_output=True, text=True)
        print(f"OpenSCAD: {' '.join(cmd)} ({(version.stderr or version.stdout).strip()}), one run each, "
              f"timeout {args.openscad_timeout:g} s, whole process")
    print()

    rows: list[Row] = []
    with tempfile.TemporaryDirectory() as tmp:
        for model in models:
            row = measure(model, repeat)
            if cmd is not None:
                row.scad_s, row.scad_volume, row.scad_status = time_openscad(
                    cmd, model, Path(tmp), args.openscad_timeout)
            rows.append(row)
            print(f"  {model.name}: solidgen {fmt_s(row.sg_median)} s, manifold3d {fmt_s(row.raw_median)} s, "
                  f"ratio {row.ratio:.2f}, openscad {fmt_s(row.scad_s) if row.scad_s else row.scad_status}",
                  flush=True)
    print()
    print_table(rows)
    all_ok = all(row.same_volume for row in rows)
    return 0 if all_ok else 1


if __name__ == "__main__":
    sys.exit(main())
