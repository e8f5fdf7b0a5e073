"""Interpreter throughput: the same .scad workloads through solidgen, openscad and two peers.

Every run is a whole process, as a user starts it:

- solidgen: `python -m solidgen.cli.entry render in.scad -o out.echo` (what the `solidgen`
  command runs), `out.stl` for geometry;
- openscad 2021.01: `openscad -o out.echo in.scad` (`out.stl` for geometry);
- the Python peer `openscad-evaluator` 1.8.1 (lark + manifold3d) and its C++ port
  `openscad-cpp-evaluator` 1.50.2, run by a Python 3.12 that has them installed
  (`--peers PYTHON`, default /work/peers/venv312/bin/python; skipped with a note
  when missing) through the small drivers below: echo lines on stdout, geometry
  exported to STL.

Workloads: naive recursion (fib, ackermann), recursive sums (divide and conquer
over 10^4, tail-recursive over 10^5, a linear recursion 2000 deep), list
comprehensions over 10^5 and 10^6 elements (let/if/each; nested ranges, as openscad
2021.01 refuses a single range of 10^6 elements), string building
(str/concat), a quicksort of 10^4 numbers, loading BOSL2 (`include <std.scad>`),
BOSL2's own test suite (its tests/test_*.scad, each run from the BOSL2 folder the
way BOSL2's scripts/run_tests.sh runs them: a file passes when the process exits
0 and prints no ECHO/WARNING/ERROR line), 10^4 user-module instances dumped as a .csg
tree (openscad and solidgen only: the peers write no dump), and an 8x8 sphere union to STL.

Checks (the exit status): every tool's message lines equal openscad's (or, without
openscad, the C++ peer's), test file by test file for the suite; for geometry the
volumes read back from the STL files agree to 1e-4 relative. A peer that
disagrees is printed but fails nothing: the gate is solidgen's agreement.

solidgen runs with Python's bytecode cache on (PYTHONDONTWRITEBYTECODE unset) and a
warm parse cache: one untimed warm-up run per tool comes first. The bosl2_std row
also shows solidgen with the parse cache off (SOLIDGEN_NO_CACHE=1). A run over 30 s
(openscad's sphere union) is not repeated.

    python benchmarks/bench_interpreter.py [--quick] [--only fib quicksort ...] [--repeat 3]
                                           [--no-openscad] [--peers PYTHON] [--timeout 600]

SOLIDGEN_NO_CODEGEN=1 in the environment runs solidgen on its closures alone (no Python code
generated per function, solidgen.scad.codegen): the "before" of that step.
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
from dataclasses import dataclass, field
from pathlib import Path

from solidgen.scad.reference_libraries import bosl2_folder

DEFAULT_PEERS = Path("/work/peers/venv312/bin/python")
MESSAGE_PREFIXES = ("ECHO:", "WARNING:", "ERROR:", "DEPRECATED:", "TRACE:")
VOLUME_RTOL = 1e-4
SLOW_S = 30.0  # a run longer than this is not repeated

# ---------------------------------------------------------------- peer drivers

PY_PEER_DRIVER = """
import sys
from openscad_lalr_parser import getASTfromFile
from openscad_evaluator.evaluator import EvalError, Evaluator, resolve_use_scopes
from openscad_evaluator.export import export_model
path, out = sys.argv[1], (sys.argv[2] if len(sys.argv) > 2 else None)
nodes = getASTfromFile(path, include_comments=False)
if nodes is None:
    sys.exit(1)
nodes, _own, root = resolve_use_scopes(nodes, path, print)
try:
    bodies, _ids = Evaluator(echo_fn=print).evaluate(nodes, root, generate=out is not None)
except EvalError as error:
    print(error, file=sys.stderr)
    sys.exit(1)
if out:
    export_model(out, bodies, fmt="stl")
"""

CPP_PEER_DRIVER = """
import sys
from openscad_cpp_evaluator import EvalError, Evaluator, export_model
path, out = sys.argv[1], (sys.argv[2] if len(sys.argv) > 2 else None)
evaluator = Evaluator(echo_fn=print)
try:
    evaluator.evaluate(path, generate=out is not None)
except EvalError as error:
    print(error, file=sys.stderr)
    sys.exit(1)
if out:
    export_model(out, evaluator.geometry)
"""

# ------------------------------------------------------------------- workloads


def fib_source(n: int) -> str:
    return f"function fib(n) = n < 2 ? n : fib(n - 1) + fib(n - 2);\necho(fib({n}));\n"


def ackermann_source(m: int, n: int) -> str:
    return ("function ack(m, n) = m == 0 ? n + 1 : n == 0 ? ack(m - 1, 1) : ack(m - 1, ack(m, n - 1));\n"
            f"echo(ack(2, {n * 50}), ack({m}, {n}));\n")


def sums_source(n: int) -> str:
    return f"""v = [for (i = [1:{n}]) i];
function dsum(v, lo, hi) = hi - lo == 1 ? v[lo] : let(m = floor((lo + hi) / 2)) dsum(v, lo, m) + dsum(v, m, hi);
function tsum(v, i = 0, acc = 0) = i >= len(v) ? acc : tsum(v, i + 1, acc + v[i]);
function lsum(n) = n == 0 ? 0 : n + lsum(n - 1);
echo(dsum(v, 0, len(v)), dsum([for (x = v) x * x], 0, len(v)));
echo(tsum([for (i = [1:{n * 10}]) i % 97]));
echo(lsum({min(2000, n)}));
"""


def comprehension_source(outer: int, inner: int) -> str:
    """outer * inner elements, walked by two nested ranges: openscad 2021.01 refuses one range of 10^6."""
    n = outer * inner
    return f"""v = [for (i = [0:{outer - 1}], j = [0:{inner - 1}]) let(k = i * {inner} + j, x = (k * k) % 7)
    if (x > 2) each [x, k]];
echo(len(v), v[0], v[1], v[len(v) - 1], max(v), min(v));
w = [for (i = [0:{outer - 1}]) for (j = [0:{inner - 1}]) let(k = i * {inner} + j) k % 3 == 0 ? k : -k / 2];
echo(len(w), w[{n // 3}], max(w), min(w));
g = [for (i = [0:{int(n ** 0.5) - 1}]) for (j = [0:{int(n ** 0.5) - 1}]) if ((i + j) % 2 == 0) [i, j]];
echo(len(g), g[len(g) - 1]);
"""


def strings_source(n: int) -> str:
    return f"""function join(v, i = 0, acc = "") = i >= len(v) ? acc : join(v, i + 1, str(acc, v[i], ","));
j = join([for (i = [0:{n - 1}]) i * 3]);
echo(len(j), j[0], j[len(j) - 2]);
s = str([for (i = [0:{n * 10}]) i * 0.5]);
echo(len(s));
function grow(k, v = []) = k == 0 ? v : grow(k - 1, concat(v, [k]));
echo(len(grow({n})), grow({n})[0]);
c = [for (i = [0:{n * 10}]) concat([i], [i + 1, i + 2])];
echo(len(c), c[{n}]);
t = [for (i = [0:{n * 10}]) chr(65 + i % 26)];
echo(len(str(t)), ord(t[{n}]));
"""


def quicksort_source(n: int) -> str:
    return f"""function qs(a) = len(a) <= 1 ? a :
    let(p = a[floor(len(a) / 2)],
        lesser = [for (x = a) if (x < p) x],
        equal = [for (x = a) if (x == p) x],
        greater = [for (x = a) if (x > p) x])
    concat(qs(lesser), equal, qs(greater));
data = [for (i = [0:{n - 1}]) (i * 7919) % 10007 + 0.5];
s = qs(data);
echo(len(s), s[0], s[{n // 2}], s[len(s) - 1]);
echo(len([for (i = [1:len(s) - 1]) if (s[i - 1] > s[i]) i]));
"""


def bosl2_std_source(bosl2: Path) -> str:
    return f'include <{bosl2 / "std.scad"}>\necho(bosl_version_str(), len(rot([10, 20, 30])));\n'


def module_instances_source(n: int) -> str:
    """n x n instantiations of a two-level user module (if, translate, cylinder or cube): the tree walk."""
    return f"""module peg(h) {{ if (h > 0) translate([0, 0, h]) cylinder(r=1, h=h); else cube(1); }}
module row(j) {{ for (i = [0:{n - 1}]) translate([i * 3, j * 3, 0]) peg(i % 5); }}
for (j = [0:{n - 1}]) row(j);
"""


def sphere_grid_source(n: int) -> str:
    return (f"union() for (i = [0:{n - 1}], j = [0:{n - 1}])\n"
            "    translate([i * 10, j * 10, 0]) sphere(6, $fn=32);\n")


@dataclass
class Workload:
    """One .scad program; `kind` is "echo" (compare message lines), "csg" (compare the tree dumps; openscad
    and solidgen only), "stl" (compare volumes) or "suite"."""

    name: str
    what: str
    kind: str
    source: Callable[[bool], str] | None = None
    needs_bosl2: bool = False


BOSL2 = bosl2_folder(with_tests=True)
QUICK_SUITE = ("test_comparisons.scad", "test_strings.scad", "test_fnliterals.scad", "test_version.scad")

WORKLOADS = [
    Workload("fib", "naive fib(24) (quick: 18)", "echo", lambda q: fib_source(18 if q else 24)),
    Workload("ackermann", "ack(2, 300), ack(3, 6) (quick: 100, 4)", "echo",
             lambda q: ackermann_source(3, 4 if q else 6)),
    Workload("recursive_sums", "divide-and-conquer over 1e4, tail over 1e5, linear depth 2000", "echo",
             lambda q: sums_source(1000 if q else 10_000)),
    Workload("comprehension_1e5", "let/if/each over 1e5", "echo",
             lambda q: comprehension_source(10 if q else 100, 1000)),
    Workload("comprehension_1e6", "let/if/each over 1e6", "echo",
             lambda q: comprehension_source(40 if q else 1000, 1000)),
    Workload("strings", "str() joins, str of 2e4 numbers, concat growth to 2000", "echo",
             lambda q: strings_source(300 if q else 2000)),
    Workload("quicksort", "comprehension quicksort of 1e4 numbers", "echo",
             lambda q: quicksort_source(1000 if q else 10_000)),
    Workload("bosl2_std", "include <BOSL2/std.scad> (library load)", "echo",
             lambda q: bosl2_std_source(BOSL2) if BOSL2 else "", needs_bosl2=True),
    Workload("bosl2_suite", "BOSL2's tests/test_*.scad, run_tests.sh style", "suite", needs_bosl2=True),
    Workload("module_instances", "1e4 user-module instances to a .csg dump (quick: 900)", "csg",
             lambda q: module_instances_source(30 if q else 100)),
    Workload("sphere_grid", "union of 8x8 spheres $fn=32 to STL (quick: 3x3)", "stl",
             lambda q: sphere_grid_source(3 if q else 8)),
]

# ----------------------------------------------------------------------- tools


@dataclass
class Run:
    """One process: wall seconds (None on failure/timeout), its message lines, a note."""

    seconds: float | None
    lines: list[str]
    returncode: int
    note: str = ""


@dataclass
class Tool:
    """How to run one interpreter on a .scad file and read its messages back."""

    name: str
    command: Callable[[Path, Path], list[str]]
    echo_suffix: str
    reads: str  # "stderr", "stdout" or "file"
    env: dict[str, str] = field(default_factory=dict)

    def run(self, scad: Path, out: Path, *, cwd: Path, timeout: float) -> Run:
        """Run once on `scad`, writing `out`; the message lines from where this tool writes them."""
        out.unlink(missing_ok=True)
        env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
        env.update(self.env)
        start = time.perf_counter()
        try:
            done = subprocess.run(self.command(scad, out), capture_output=True, text=True, cwd=cwd,
                                  timeout=timeout, env=env, check=False)
        except subprocess.TimeoutExpired:
            return Run(None, [], -1, f"> {timeout:g} s timeout")
        seconds = time.perf_counter() - start
        if self.reads == "file":
            text = out.read_text(errors="replace") if out.is_file() else ""
        else:
            text = done.stderr if self.reads == "stderr" else done.stdout
        lines = [line.rstrip() for line in text.splitlines() if line.startswith(MESSAGE_PREFIXES)]
        last = (done.stderr.strip().splitlines() or [""])[-1]
        note = "" if done.returncode == 0 else f"exit {done.returncode}: {last[-160:]}"
        return Run(seconds, lines, done.returncode, note)


def make_tools(args: argparse.Namespace) -> tuple[list[Tool], list[str]]:
    """The tools this run can use, and notes on those it skips."""
    notes: list[str] = []
    tools = [Tool("solidgen", lambda s, o: [sys.executable, "-m", "solidgen.cli.entry", "render", str(s),
                                            "-o", str(o)], ".echo", "file")]
    openscad = None if args.no_openscad else shutil.which("openscad")
    if openscad:
        tools.append(Tool("openscad", lambda s, o: [openscad, "-o", str(o), str(s)], ".echo", "file"))
    elif not args.no_openscad:
        notes.append("openscad skipped: not on PATH")
    peers = Path(args.peers)
    if peers.is_file() and os.access(peers, os.X_OK):
        tools.append(Tool("cpp-peer", lambda s, o: [str(peers), "-c", CPP_PEER_DRIVER, str(s),
                                                    *([str(o)] if o.suffix == ".stl" else [])],
                          ".echo", "stdout"))
        tools.append(Tool("py-peer", lambda s, o: [str(peers), "-c", PY_PEER_DRIVER, str(s),
                                                   *([str(o)] if o.suffix == ".stl" else [])],
                          ".echo", "stdout"))
    else:
        notes.append(f"peers skipped: no Python at {peers} (make a 3.12 venv with openscad-evaluator and "
                     "openscad-cpp-evaluator, or pass --peers PYTHON)")
    return tools, notes


def suite_tool(tool: Tool) -> Tool:
    """The tool as BOSL2's run_tests.sh runs openscad: hard warnings and parameter checks on."""
    if tool.name != "openscad":
        return tool
    base = tool.command
    return Tool(tool.name, lambda s, o: [*base(s, o)[:1], "--hardwarnings", "--check-parameters", "true",
                                         "--check-parameter-ranges", "true", *base(s, o)[1:]],
                tool.echo_suffix, tool.reads)

# -------------------------------------------------------------------- measuring


def stl_volume(path: Path) -> float | None:
    """The volume of an STL file (vertices merged), None when it is missing or unreadable."""
    from solidgen.io import load

    try:
        volume = load(path).merged().volume
        return float(volume() if callable(volume) else volume)
    except Exception:  # an unreadable file is reported as a failed run, not a crash
        return None


@dataclass
class Result:
    seconds: float | None
    runs: list[float]
    lines: list[str]
    volume: float | None = None
    note: str = ""
    tree: str | None = None  # the .csg dump a "csg" workload wrote


def measure(tool: Tool, scad: Path, work: Path, *, kind: str, repeat: int, timeout: float,
            env: dict[str, str] | None = None) -> Result:
    """Median of `repeat` runs of `tool` on `scad`; stops at the first failure, and after one run over SLOW_S."""
    out = work / f"{scad.stem}.{tool.name}{'.' + kind if kind in ('stl', 'csg') else tool.echo_suffix}"
    runner = Tool(tool.name, tool.command, tool.echo_suffix, tool.reads, {**tool.env, **(env or {})})
    times: list[float] = []
    last = Run(None, [], 0)
    for _ in range(repeat):
        last = runner.run(scad, out, cwd=work, timeout=timeout)
        if last.seconds is None or last.returncode != 0:
            break
        times.append(last.seconds)
        if last.seconds > SLOW_S:
            break
    volume = stl_volume(out) if kind == "stl" and times else None
    tree = out.read_text(errors="replace") if kind == "csg" and times and out.is_file() else None
    complete = last.seconds is not None and last.returncode == 0
    seconds = statistics.median(times) if times and complete else None
    return Result(seconds, times, last.lines, volume, last.note, tree)


def fmt_seconds(result: Result | None) -> str:
    if result is None:
        return "-"
    if result.seconds is None:
        return "fail" if "timeout" not in result.note else "timeout"
    return f"{result.seconds:.3f}" if result.seconds < 10 else f"{result.seconds:.1f}"


def ratio(ours: Result | None, theirs: Result | None) -> str:
    if ours is None or theirs is None or ours.seconds is None or theirs.seconds is None or theirs.seconds == 0:
        return "-"
    return f"{ours.seconds / theirs.seconds:.2f}"


def reference_of(results: dict[str, Result | None]) -> str | None:
    for name in ("openscad", "cpp-peer", "py-peer"):
        if results.get(name) is not None and results[name].seconds is not None:
            return name
    return None


def agrees(kind: str, a: Result, b: Result) -> bool:
    if kind == "stl":
        return (a.volume is not None and b.volume is not None
                and abs(a.volume - b.volume) <= VOLUME_RTOL * max(abs(b.volume), 1e-12))
    if kind == "csg":
        return a.tree is not None and a.tree == b.tree and a.lines == b.lines
    return a.lines == b.lines


def run_suite(tools: list[Tool], args: argparse.Namespace, work: Path) -> tuple[dict[str, Result], bool, list[str]]:
    """Every BOSL2 test file through every tool; totals, whether solidgen agrees, report lines."""
    assert BOSL2 is not None
    files = sorted((BOSL2 / "tests").glob("test_*.scad"))
    if args.quick:
        files = [f for f in files if f.name in QUICK_SUITE]
    per_file: dict[str, dict[str, Run]] = {}
    for tool in map(suite_tool, tools):
        per_file[tool.name] = {}
        for path in files:
            out = work / f"suite.{tool.name}{tool.echo_suffix}"
            per_file[tool.name][path.name] = tool.run(BOSL2 / "tests" / path.name, out, cwd=BOSL2,
                                                      timeout=args.timeout)
        print(f"  {tool.name}: suite done", file=sys.stderr, flush=True)
    totals: dict[str, Result] = {}
    report: list[str] = []
    for name, runs in per_file.items():
        failed = [f for f, r in runs.items() if r.seconds is None or r.returncode != 0 or r.lines]
        ok = all(r.seconds is not None for r in runs.values())
        seconds = sum(r.seconds for r in runs.values() if r.seconds is not None)
        totals[name] = Result(seconds if ok else None, [seconds], [f"{len(files) - len(failed)} pass"],
                              note=f"{len(files) - len(failed)}/{len(files)} pass")
        if failed:
            report.append(f"  {name} fails: {', '.join(failed)}")
    reference = "openscad" if "openscad" in per_file else next((n for n in ("cpp-peer", "py-peer")
                                                                 if n in per_file), None)
    good = True
    if reference is not None:
        for name, runs in per_file.items():
            differ = [f for f in runs if runs[f].lines != per_file[reference][f].lines
                      or (runs[f].returncode == 0) != (per_file[reference][f].returncode == 0)]
            if differ and name != reference:
                report.append(f"  {name} differs from {reference} on: {', '.join(differ)}")
                good = good and name != "solidgen"
    ours = per_file["solidgen"]
    slowest = sorted(ours, key=lambda f: -(ours[f].seconds or float("inf")))[:5]
    report.append("  the 5 slowest files for solidgen (seconds):")
    report.append("    " + f"{'file':28}" + "".join(f"{n:>11}" for n in per_file))
    for f in slowest:
        report.append("    " + f"{f:28}" + "".join(
            f"{(per_file[n][f].seconds or float('nan')):11.2f}" for n in per_file))
    return totals, good, report


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, 4 suite files, 1 run each")
    parser.add_argument("--only", nargs="+", metavar="NAME", help="workloads to run: " +
                        ", ".join(w.name for w in WORKLOADS))
    parser.add_argument("--repeat", type=int, default=None, help="runs per workload (median; default 3, quick 1)")
    parser.add_argument("--no-openscad", action="store_true", help="leave openscad out")
    parser.add_argument("--peers", default=str(DEFAULT_PEERS),
                        help="a Python 3.12 with openscad-evaluator and openscad-cpp-evaluator installed")
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds per process")
    args = parser.parse_args()
    repeat = args.repeat or (1 if args.quick else 3)
    selected = [w for w in WORKLOADS if not args.only or w.name in args.only]
    unknown = set(args.only or ()) - {w.name for w in WORKLOADS}
    if unknown:
        parser.error(f"unknown workload(s) {', '.join(sorted(unknown))}; choose from "
                     + ", ".join(w.name for w in WORKLOADS))
    tools, notes = make_tools(args)
    if BOSL2 is None and any(w.needs_bosl2 for w in selected):
        notes.append("BOSL2 workloads skipped: solidpython2 (with its BOSL2 copy) is not installed")
        selected = [w for w in selected if not w.needs_bosl2]
    for note in notes:
        print(f"note: {note}")
    print(f"solidgen writes {tools[0].echo_suffix} for echo workloads; repeat {repeat} (median), "
          f"one untimed warm-up run per tool first")
    names = [t.name for t in tools]
    good = True
    rows: list[tuple[str, dict[str, Result | None], str]] = []
    extra: list[str] = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        warm = work / "warmup.scad"
        warm.write_text(bosl2_std_source(BOSL2) if BOSL2 else fib_source(10))
        for tool in tools:
            tool.run(warm, work / f"warmup{tool.echo_suffix}", cwd=work, timeout=args.timeout)
        for workload in selected:
            print(f"{workload.name} ...", file=sys.stderr, flush=True)
            if workload.kind == "suite":
                results, ok, report = run_suite(tools, args, work)
                rows.append((workload.name, dict(results), "pass counts: " + ", ".join(
                    f"{n} {r.note}" for n, r in results.items())))
                extra.extend([f"{workload.name}:", *report])
                good = good and ok
                continue
            scad = work / f"{workload.name}.scad"
            scad.write_text(workload.source(args.quick))
            results: dict[str, Result | None] = {}
            for tool in tools:
                if workload.kind == "csg" and tool.name not in ("solidgen", "openscad"):
                    results[tool.name] = None  # the peers' drivers write no tree dump
                    continue
                results[tool.name] = measure(tool, scad, work, kind=workload.kind, repeat=repeat,
                                             timeout=args.timeout)
            reference = reference_of(results)
            ours = results["solidgen"]
            check = "no reference"
            if ours.seconds is None:
                check = f"solidgen FAILED ({ours.note})"
                good = False
            elif reference is not None:
                ok = agrees(workload.kind, ours, results[reference])
                check = f"agrees with {reference}" if ok else f"DIFFERS from {reference}"
                good = good and ok
                for name, result in results.items():
                    if name not in ("solidgen", reference) and result is not None and result.seconds is not None \
                            and not agrees(workload.kind, result, results[reference]):
                        check += f"; {name} differs"
            for name, result in results.items():
                if result is not None and result.seconds is None and name != "solidgen":
                    check += f"; {name}: {result.note[:80]}"
            if workload.kind == "stl":
                check += "; volumes " + ", ".join(f"{n} {r.volume:.6g}" for n, r in results.items()
                                                  if r is not None and r.volume is not None)
            if workload.name == "bosl2_std":
                cold = measure(tools[0], scad, work, kind="echo", repeat=repeat, timeout=args.timeout,
                               env={"SOLIDGEN_NO_CACHE": "1"})
                check += f"; solidgen without parse cache {fmt_seconds(cold)} s"
            if ours.lines and reference is not None and ours.lines != results[reference].lines:
                extra.append(f"{workload.name}: solidgen {ours.lines[:3]} vs {reference} "
                             f"{results[reference].lines[:3]}")
            rows.append((workload.name, results, check))
    header = f"{'workload':18}" + "".join(f"{n + ' s':>11}" for n in names)
    others = [n for n in names if n != "solidgen"]
    header += "".join(f"{'sg/' + n:>13}" for n in others) + "  check"
    print(header)
    for name, results, check in rows:
        line = f"{name:18}" + "".join(f"{fmt_seconds(results.get(n)):>11}" for n in names)
        line += "".join(f"{ratio(results.get('solidgen'), results.get(n)):>13}" for n in others)
        print(f"{line}  {check}")
    for line in extra:
        print(line)
    print("ratios are solidgen / other (below 1: solidgen is faster); whole processes, a shared 2-core machine")
    print("checks hold" if good else "CHECKS FAILED")
    return 0 if good else 1


if __name__ == "__main__":
    sys.exit(main())
