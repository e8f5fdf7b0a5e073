"""Start-up cost of the CLI on a tiny model: `solidgen render small.py -o x.stl` as a whole process.

Times, as separate processes (median of --runs, after one untimed warm-up):

* `python -c pass`               -- the interpreter alone, the floor;
* `python -c "import solidgen"`  -- the package import;
* `solidgen render small.py -o x.stl` -- the whole command (target: < 0.5 s);
* `openscad -o x.stl small.scad` -- the anchor, where OpenSCAD is installed;

and lists the costliest imports from `python -X importtime -c "import solidgen"`.

    python benchmarks/bench_startup.py [--runs N] [--no-openscad]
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
from pathlib import Path

TARGET_S = 0.5

SMALL_PY = "from solidgen import *\n\nmodel = cube(10) - sphere(6)\n"
SMALL_SCAD = "difference() {\n    cube(10);\n    sphere(6);\n}\n"


def solidgen_command() -> list[str]:
    """The venv's `solidgen` console script beside this interpreter, else `python -m solidgen.cli.entry`."""
    script = Path(sys.executable).with_name("solidgen")
    if script.exists() and os.access(script, os.X_OK):
        return [str(script)]
    found = shutil.which("solidgen")
    return [found] if found else [sys.executable, "-m", "solidgen.cli.entry"]


def time_process(cmd: list[str], runs: int, *, cwd: Path, output: Path | None = None,
                 timeout: float = 120.0) -> tuple[list[float], str | None]:
    """Wall times of `runs` runs after one warm-up; (times, None), or ([], why) when it fails."""
    times = []
    for i in range(runs + 1):
        if output is not None and output.exists():
            output.unlink()
        t0 = time.perf_counter()
        try:
            done = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=timeout)
        except subprocess.TimeoutExpired:
            return [], f"timed out after {timeout:g} s"
        elapsed = time.perf_counter() - t0
        if done.returncode != 0:
            lines = (done.stderr or done.stdout).strip().splitlines()
            return [], f"exit code {done.returncode}: " + (" | ".join(lines[-3:]) if lines else "no output")
        if output is not None and not output.exists():
            return [], f"exit code 0 but {output.name} was not written"
        if i:  # the first run warms the file cache and is not counted
            times.append(elapsed)
    return times, None


ImportRow = tuple[int, int, str]


def import_costs(top: int) -> tuple[list[ImportRow], list[ImportRow]]:
    """(self us, cumulative us, module) of the slowest imports of `import solidgen`: by cumulative, by self."""
    done = subprocess.run([sys.executable, "-X", "importtime", "-c", "import solidgen"],
                          capture_output=True, text=True)
    rows = []
    for line in done.stderr.splitlines():
        if not line.startswith("import time:") or "[us]" in line:
            continue
        self_us, cum_us, name = (part.strip() for part in line[len("import time:"):].split("|"))
        rows.append((int(self_us), int(cum_us), name))
    return sorted(rows, key=lambda r: -r[1])[:top], sorted(rows, key=lambda r: -r[0])[:top]


def openscad_command() -> list[str] | None:
    exe = shutil.which("openscad")
    return [exe] if exe else None


def describe(label: str, times: list[float], error: str | None) -> str:
    if error:
        return f"{label:<40} FAILED ({error})"
    return (f"{label:<40} median {statistics.median(times):.3f} s   min {min(times):.3f} s   "
            f"max {max(times):.3f} s")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=10, help="timed runs of each command (default 10)")
    parser.add_argument("--no-openscad", action="store_true", help="skip the OpenSCAD comparison")
    parser.add_argument("--top", type=int, default=12, help="imports to list (default 12)")
    args = parser.parse_args(argv)

    sg_cmd = solidgen_command()
    scad_cmd = None if args.no_openscad else openscad_command()
    print(f"Python {sys.version.split()[0]} at {sys.executable}")
    print(f"solidgen command: {' '.join(sg_cmd)}; {args.runs} timed runs each after one warm-up\n")

    status = 0
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        (folder / "small.py").write_text(SMALL_PY)
        (folder / "small.scad").write_text(SMALL_SCAD)
        stl = folder / "x.stl"

        floor, floor_err = time_process([sys.executable, "-c", "pass"], args.runs, cwd=folder)
        imp, imp_err = time_process([sys.executable, "-c", "import solidgen"], args.runs, cwd=folder)
        render, render_err = time_process([*sg_cmd, "render", "small.py", "-o", "x.stl"], args.runs,
                                          cwd=folder, output=stl)
        print(describe("python -c pass", floor, floor_err))
        print(describe('python -c "import solidgen"', imp, imp_err))
        print(describe("solidgen render small.py -o x.stl", render, render_err))
        scad = None
        if scad_cmd:
            scad, scad_err = time_process([*scad_cmd, "-o", "x.stl", "small.scad"], args.runs, cwd=folder,
                                          output=stl)
            print(describe("openscad -o x.stl small.scad", scad, scad_err))
            scad = None if scad_err else scad
        elif not args.no_openscad:
            print("openscad: not installed")

    print()
    if render_err:
        print(f"target < {TARGET_S} s: NOT MEASURED (solidgen render failed)")
        status = 1
    else:
        med = statistics.median(render)
        print(f"target < {TARGET_S} s: {'met' if med < TARGET_S else 'NOT met'} "
              f"(render median {med:.3f} s)")
        if not floor_err and not imp_err:
            base, impm = statistics.median(floor), statistics.median(imp)
            print(f"  interpreter {base:.3f} s + import solidgen {impm - base:.3f} s + "
                  f"CLI, model and write {med - impm:.3f} s")
        if scad:
            print(f"  openscad / solidgen: {statistics.median(scad) / med:.2f}")
        if med >= TARGET_S:
            status = 1

    by_cum, by_self = import_costs(args.top)
    print(f"\npython -X importtime -c \"import solidgen\": top {args.top} by cumulative time (one run, noisy)")
    print(f"{'cumulative ms':>14} {'self ms':>8}  module")
    for self_us, cum_us, name in by_cum:
        print(f"{cum_us / 1000:>14.1f} {self_us / 1000:>8.1f}  {name}")
    print(f"\ntop {args.top} by self time")
    print(f"{'self ms':>8} {'cumulative ms':>14}  module")
    for self_us, cum_us, name in by_self:
        print(f"{self_us / 1000:>8.1f} {cum_us / 1000:>14.1f}  {name.strip()}")
    return status


if __name__ == "__main__":
    sys.exit(main())
