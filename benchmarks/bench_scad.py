"""The same .scad files through `solidgen render` and `openscad`, whole process, side by side.

Models are bench_booleans' (written there as .scad for OpenSCAD): this measures
solidgen's OpenSCAD interpreter plus kernel against OpenSCAD 2021.01 end to end.

    python benchmarks/bench_scad.py [--repeat 3] [--openscad-timeout 300] [--no-openscad]
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))

from bench_booleans import MODELS  # noqa: E402

from solidgen.io import load  # noqa: E402


def timed(cmd: list[str], timeout: float) -> tuple[float | None, str]:
    start = time.perf_counter()
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return None, f"> {timeout:g} s timeout"
    elapsed = time.perf_counter() - start
    return (elapsed, "ok") if proc.returncode == 0 else (None, f"failed: {proc.stderr.strip()[-200:]}")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3, help="solidgen runs per model (median)")
    parser.add_argument("--openscad-timeout", type=float, default=300.0)
    parser.add_argument("--no-openscad", action="store_true")
    args = parser.parse_args()
    solidgen = [sys.executable, "-m", "solidgen.cli.entry"]
    openscad = None if args.no_openscad else shutil.which("openscad")
    print(f"{'model':18} {'solidgen s':>11} {'openscad s':>12} {'speed-up':>9}  volumes")
    failed = False
    with tempfile.TemporaryDirectory() as tmp:
        for model in MODELS:
            scad = Path(tmp) / f"{model.name}.scad"
            scad.write_text(model.scad)
            ours = Path(tmp) / f"{model.name}.stl"
            runs = [timed([*solidgen, "render", str(scad), "-o", str(ours)], 600)[0] for _ in range(args.repeat)]
            if any(r is None for r in runs):
                print(f"{model.name:18} solidgen failed")
                failed = True
                continue
            ours_s = statistics.median(runs)
            ours_v = load(ours).merged().volume()
            line = f"{model.name:18} {ours_s:11.3f}"
            if openscad:
                theirs = Path(tmp) / f"{model.name}_openscad.stl"
                theirs_s, status = timed([openscad, "-o", str(theirs), str(scad)], args.openscad_timeout)
                if theirs_s is None:
                    line += f" {status:>12}"
                else:
                    theirs_v = load(theirs).merged().volume()
                    line += f" {theirs_s:12.2f} {theirs_s / ours_s:8.3g}x  {ours_v:.6g} vs {theirs_v:.6g}"
            else:
                line += f" {'skipped':>12}"
            print(line, flush=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
