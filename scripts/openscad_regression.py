"""OpenSCAD's own echo and dump regression tests, run against `solidgen render` (or a real openscad).

The cases are Debian's openscad-testing-data (OpenSCAD 2021.01): every
expected file under regression/echotest, regression/dumptest and
regression/dumptest-examples whose input ships. OpenSCAD's tests/CMakeLists.txt
names a test `<group>_<basename of the input>` and its expected file
`regression/<group>/<basename>-expected.<suffix>`, so an expected file is
matched to the input of the same basename: dumptest and echotest inputs come
from testdata/scad (echotest also from examples/, where its `echo` case finds
its only candidate), dumptest-examples inputs from examples/.

These are all 101 echo and 158 dump expected files with an input, including
the few inputs 2021.01's own ctest does not dump (their expected files are
stale, see STALE). A few cases get the extra flags 2021.01's ctest passes
(CASE_ARGS).

Each case runs as OpenSCAD's runner (tests/test_cmdline_tool.py) runs it: a
fresh process in a scratch folder, given the input's absolute path,
`-o <scratch>/<name>-actual.<suffix>`; a non-zero exit fails the case; the
output and the expected file are compared after its normalisation
(`, timestamp = N` removed, directories stripped from `file = "..."`,
surrounding newlines stripped, CRLF -> LF). One deliberate difference: that
runner reads a file that is not UTF-8 as '' (a bare `except`), so against
ord-tests-expected.echo (which holds Latin-1 bytes) any output that is not
UTF-8 either would pass; here undecodable bytes become U+FFFD on both sides.

    python scripts/openscad_regression.py [--binary openscad] [--side-by-side] [--jobs N]
                                          [--only NAME ...] [--json report.json] [--timeout S]
                                          [--forkserver] [--diff] [--root DIR]

Prints one line per failing case with a short diff summary, then exactly
`echo: P passed, F failed` and `dump: P passed, F failed` (with --side-by-side
the binary's two lines follow, prefixed `openscad `). Exits 0 when every
failing case is in KNOWN (KNOWN_BINARY for --binary), whose entries name the
cause; a known case that passes is reported as such.
"""

from __future__ import annotations

import argparse
import difflib
import json
import multiprocessing
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import asdict, dataclass, field
from multiprocessing.connection import wait
from pathlib import Path

ROOT = Path("/usr/share/openscad")
SUITES = {"echotest": "echo", "dumptest": "dump", "dumptest-examples": "dump"}
SUFFIX = {"echo": "echo", "dump": "csg"}
DEFAULT_TIMEOUT_S = 180.0  # issues/issue2342.scad (176,419 lines) is the slowest case

# Extra arguments OpenSCAD's ctest passes for a case ("group/name" -> args), after the input path.
# OpenSCAD 2021.01's ctest runs builtin-invalid-range-test with the parameter checks on: the
# expected file holds the range WARNINGs they add (measured: without them the binary fails it).
CASE_ARGS: dict[str, tuple[str, ...]] = {
    "echotest/builtin-invalid-range-test": ("--check-parameters=true", "--check-parameter-ranges=true"),
}

# Expected files that no OpenSCAD 2021.01 run of the shipped input writes (2021.01 fails them too).
# The stale dumps are of inputs 2021.01's ctest does not dump (it dumps 2D/features, 3D/features,
# 3D/deprecated and a list of misc/ files); they carry the pre-2019 format, the file's nodes inside
# one top-level `group() { ... }`.
_OLD_FORMAT = "stale expected file, the pre-2019 dump format (the nodes inside a top-level group())"
STALE: dict[str, str] = {
    "echotest/echo": ("the expected file belongs to another input: one empty `ECHO: ` line, while "
                      "examples/Functions/echo.scad (the only input of that name) echoes 14 lines"),
    "echotest/ord-tests": ("the expected file is a later OpenSCAD's: its ord() warnings have a comma before "
                           "' in file' that 2021.01 does not print, and 'is not valid utf8 string' where "
                           "2021.01 says 'is not a valid utf8 string' (solidgen prints 2021.01's words, as "
                           "tests/scad/recorded_functions.py records them)"),
    "dumptest/circle": f"{_OLD_FORMAT}, of another input: a circle(r = 1), where dxf/circle.scad imports "
                       "circle.dxf twice",
    "dumptest/group": f"{_OLD_FORMAT}, of another input: an empty group(), where customizer/group.scad makes "
                      "no node at all",
    "dumptest/null-polygons": f"{_OLD_FORMAT}, of an older input (height = 100, $fs = 1, where the shipped "
                              "file has height=1 and 2021.01's default is $fs = 2)",
    "dumptest/polygon-illegal-winding": f"{_OLD_FORMAT}, and `triangles =` where 2021.01 writes `faces =`",
    "dumptest/polyset-reduce-crash": f"{_OLD_FORMAT}, and the old default $fs = 1 (2021.01: $fs = 2)",
}

# Cases solidgen fails, each with its cause ("group/name" -> cause).
KNOWN: dict[str, str] = dict(STALE)

# Cases the openscad 2021.01 binary fails, each with its cause.
KNOWN_BINARY: dict[str, str] = dict(STALE)


@dataclass(frozen=True)
class Case:
    """One regression test: its group, the input it runs and the file its output must match."""

    group: str
    name: str
    source: Path
    expected: Path
    args: tuple[str, ...] = ()

    @property
    def key(self) -> str:
        return f"{self.group}/{self.name}"

    @property
    def suite(self) -> str:
        return SUITES[self.group]

    @property
    def suffix(self) -> str:
        return SUFFIX[self.suite]


@dataclass
class Outcome:
    """What one case gave: passed or not, a one-line diff summary, and how long it took."""

    case: Case
    passed: bool
    summary: str = ""
    seconds: float = 0.0
    diff: list[str] = field(default_factory=list)

    def as_json(self) -> dict:
        data = asdict(self)
        data["case"] = {"key": self.case.key, "suite": self.case.suite, "source": str(self.case.source),
                        "expected": str(self.case.expected), "args": list(self.case.args)}
        return data


def _inputs(folder: Path) -> dict[str, Path]:
    """basename -> input path, for every .scad file under `folder` (first in sorted order wins)."""
    found: dict[str, Path] = {}
    for path in sorted(folder.rglob("*.scad")):
        found.setdefault(path.stem, path)
    return found


def find_cases(root: Path = ROOT) -> list[Case]:
    """Every echo/dump expected file under `root`/regression whose input ships, in a stable order."""
    testdata = _inputs(root / "testdata" / "scad")
    examples = _inputs(root / "examples")
    where = {"echotest": (testdata, examples), "dumptest": (testdata,), "dumptest-examples": (examples,)}
    cases = []
    for group, folders in where.items():
        suffix = SUFFIX[SUITES[group]]
        for expected in sorted((root / "regression" / group).glob(f"*-expected.{suffix}")):
            name = expected.name[: -len(f"-expected.{suffix}")]
            source = next((f[name] for f in folders if name in f), None)
            if source is not None:
                cases.append(Case(group, name, source, expected, CASE_ARGS.get(f"{group}/{name}", ())))
    return cases


def normalize(text: str) -> str:
    """test_cmdline_tool.py's normalisation of an expected or actual text file."""
    text = re.sub(r", timestamp = [0-9]+", "", text)
    text = re.sub(r'(file = ")([^"/]*/)*([^"]*")', lambda m: m.group(1) + m.group(3), text)
    return text.strip("\r\n").replace("\r\n", "\n") + "\n"


def read_text(path: Path) -> str:
    """A file's text as the runner reads it (UTF-8; undecodable bytes replaced)."""
    return path.read_bytes().decode("utf-8", "replace")


def _clip(line: str, width: int = 90) -> str:
    return line if len(line) <= width else line[: width - 3] + "..."


def summarize(expected: str, actual: str) -> tuple[str, list[str]]:
    """A one-line summary of how `actual` differs from `expected`, and the unified diff."""
    want, got = expected.splitlines(), actual.splitlines()
    diff = list(difflib.unified_diff(want, got, "expected", "actual", lineterm="", n=1))
    changed = sum(1 for line in diff[2:] if line[:1] in "+-")
    first = next((i for i, (a, b) in enumerate(zip([*want, None], [*got, None])) if a != b), 0)
    was = repr(_clip(want[first])) if first < len(want) else "end of file"
    now = repr(_clip(got[first])) if first < len(got) else "end of file"
    return (f"{changed} lines differ ({len(want)} expected, {len(got)} got); "
            f"line {first + 1}: expected {was}, got {now}"), diff


def command(case: Case, output: Path, binary: str | None) -> list[str]:
    """The command line that runs `case`: openscad's as ctest builds it, or `solidgen render`."""
    if binary:
        return [binary, str(case.source), *case.args, "-o", str(output)]
    return [sys.executable, "-m", "solidgen.cli.entry", "render", "-o", str(output), str(case.source),
            *case.args]


def _environment(binary: str | None) -> dict[str, str]:
    env = dict(os.environ)
    if not binary:
        # solidgen from this checkout, whatever the caller's working folder.
        src = str(Path(__file__).resolve().parents[1] / "src")
        env["PYTHONPATH"] = os.pathsep.join(p for p in (src, env.get("PYTHONPATH")) if p)
    return env


# --forkserver: what a case's process runs. The process is forked from a server that has imported
# solidgen's CLI once, so a case costs no interpreter start (about 0.3 s) and still runs in a fresh
# process of its own, in its scratch folder, through `solidgen.cli.entry.main` as the command does.
# (It is exec'd source, so that the process needs nothing from this script, which is no module.)
_CHILD = """
import os, sys
os.chdir(CWD)
log = os.open(LOG, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
os.dup2(log, 1)
os.dup2(log, 2)
sys.argv = ["solidgen", *ARGV]
code = 0
try:
    from solidgen.cli.entry import main
    main()
except SystemExit as stop:
    code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
except BaseException:
    import traceback
    traceback.print_exc()
    code = 1
sys.stdout.flush()
sys.stderr.flush()
os._exit(code)
"""
_PRELOAD = ["solidgen.cli.entry", "solidgen.cli.main", "solidgen.cli.commands", "solidgen.cli.models",
            "solidgen.cli.scad_options", "solidgen.scad.evaluator", "solidgen.csg.dump", "solidgen.export"]


def _forkserver() -> multiprocessing.context.ForkServerContext:
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload(_PRELOAD)
    return context


# A forked process's exit status is 8 bytes the forkserver writes once to a pipe, and whichever
# thread reads it first keeps it: Process.start() reads those of the other processes still
# running (multiprocessing's clean-up of finished children), so two threads could read one pipe
# at once and the loser saw its case exit 255. Starting and joining hold this lock; a thread
# waits for its process to end without it.
_STATUS_LOCK = threading.Lock()


def _run_forked(argv: list[str], scratch: str, timeout: float) -> tuple[int | None, str]:
    """(exit code, or None past `timeout`; stdout and stderr) of the CLI on `argv` in a forked process."""
    log = os.path.join(scratch, "output.log")
    process = _forkserver().Process(target=exec, args=(_CHILD, {"CWD": scratch, "LOG": log, "ARGV": argv}))
    with _STATUS_LOCK:
        process.start()
    ended = wait([process.sentinel], timeout)
    with _STATUS_LOCK:
        if not ended:
            process.kill()
        process.join()
    if not ended:
        return None, ""
    return process.exitcode, (Path(log).read_bytes().decode("utf-8", "replace") if os.path.exists(log) else "")


def run_case(case: Case, *, binary: str | None = None, timeout: float = DEFAULT_TIMEOUT_S,
             forkserver: bool = False) -> Outcome:
    """Run one case in its own scratch folder and compare its output as OpenSCAD's runner does.

    `forkserver` (solidgen only): start the process from a server that has imported the CLI.
    """
    start = time.perf_counter()
    with tempfile.TemporaryDirectory(prefix=f"regression-{case.name}-") as scratch:
        output = Path(scratch) / f"{case.name}-actual.{case.suffix}"
        if forkserver and not binary:
            code, errors = _run_forked(command(case, output, None)[3:], scratch, timeout)
        else:
            try:
                done = subprocess.run(command(case, output, binary), cwd=scratch, env=_environment(binary),
                                      capture_output=True, timeout=timeout, check=False)
                code, errors = done.returncode, done.stderr.decode("utf-8", "replace")
            except subprocess.TimeoutExpired:
                code, errors = None, ""
        seconds = time.perf_counter() - start
        if code is None:
            return Outcome(case, False, f"over the {timeout:g} s limit", seconds)
        if code != 0:
            last = next((line for line in reversed(errors.strip().splitlines()) if line.strip()), "")
            return Outcome(case, False, f"exit {code}: {_clip(last.strip(), 120)}", seconds)
        if not output.is_file():
            return Outcome(case, False, "exit 0 but no output file was written", seconds)
        actual = normalize(read_text(output))
    expected = normalize(read_text(case.expected))
    if actual == expected:
        return Outcome(case, True, "", seconds)
    summary, diff = summarize(expected, actual)
    return Outcome(case, False, summary, seconds, diff)


def run_cases(cases: Sequence[Case], *, binary: str | None = None, jobs: int | None = None,
              timeout: float = DEFAULT_TIMEOUT_S, forkserver: bool = False) -> list[Outcome]:
    """Run `cases` on a thread pool (one process per case), largest inputs first; results in input order."""
    order = sorted(cases, key=lambda c: c.source.stat().st_size, reverse=True)
    with ThreadPoolExecutor(max_workers=jobs or os.cpu_count() or 2) as pool:
        done = dict(zip(order, pool.map(
            lambda c: run_case(c, binary=binary, timeout=timeout, forkserver=forkserver), order)))
    return [done[c] for c in cases]


def select(cases: Iterable[Case], only: Sequence[str] | None) -> list[Case]:
    """The cases named in `only` (by name or group/name); all of them when `only` is empty."""
    if not only:
        return list(cases)
    wanted = set(only)
    picked = [c for c in cases if c.name in wanted or c.key in wanted]
    unknown = wanted - {c.name for c in picked} - {c.key for c in picked}
    if unknown:
        raise SystemExit(f"no such case: {', '.join(sorted(unknown))} (cases are named like "
                         f"'ord-tests' or 'dumptest/cube-tests')")
    return picked


def totals(outcomes: Iterable[Outcome]) -> dict[str, tuple[int, int]]:
    """suite -> (passed, failed)."""
    counts = {"echo": [0, 0], "dump": [0, 0]}
    for o in outcomes:
        counts[o.case.suite][0 if o.passed else 1] += 1
    return {suite: (p, f) for suite, (p, f) in counts.items()}


def score_lines(outcomes: Sequence[Outcome], prefix: str = "") -> list[str]:
    """`echo: P passed, F failed` and `dump: P passed, F failed`."""
    return [f"{prefix}{suite}: {p} passed, {f} failed" for suite, (p, f) in totals(outcomes).items()]


def unexpected(outcomes: Sequence[Outcome], known: dict[str, str]) -> tuple[list[Outcome], list[Outcome]]:
    """(failures not in `known`, cases in `known` that passed)."""
    new = [o for o in outcomes if not o.passed and o.case.key not in known]
    fixed = [o for o in outcomes if o.passed and o.case.key in known]
    return new, fixed


def report(outcomes: Sequence[Outcome], known: dict[str, str], *, prefix: str = "") -> list[str]:
    """One line per failing case (its diff summary, and its known cause), then the two score lines."""
    lines = []
    for o in outcomes:
        if not o.passed:
            cause = f"  [known: {known[o.case.key]}]" if o.case.key in known else "  [NEW]"
            lines.append(f"{prefix}FAIL {o.case.key}: {o.summary}{cause}")
        elif o.case.key in known:
            lines.append(f"{prefix}PASS {o.case.key}: listed as known ({known[o.case.key]}); remove it")
    return [*lines, *score_lines(outcomes, prefix)]


def _parse(argv: Sequence[str] | None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--binary", metavar="OPENSCAD", help="run the cases through this openscad binary "
                        "instead of solidgen")
    parser.add_argument("--side-by-side", action="store_true", help="run solidgen, then the --binary "
                        "(default openscad), and print both scores")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 2, help="cases at once (default: cores)")
    parser.add_argument("--only", nargs="+", metavar="NAME", help="run only these cases (name or group/name)")
    parser.add_argument("--json", type=Path, metavar="REPORT", help="write every outcome to this JSON file")
    parser.add_argument("--timeout", type=float, default=DEFAULT_TIMEOUT_S, help="seconds per case")
    parser.add_argument("--root", type=Path, default=ROOT, help="where openscad-testing-data lives")
    parser.add_argument("--diff", action="store_true", help="print the unified diff of each failing case")
    parser.add_argument("--forkserver", action="store_true", help="start solidgen's processes from a server "
                        "that has imported the CLI once (no interpreter start per case)")
    return parser.parse_args(argv)


def main(argv: Sequence[str] | None = None) -> int:
    args = _parse(argv)
    if not (args.root / "regression").is_dir():
        print(f"{args.root / 'regression'} is missing: install Debian's openscad-testing-data", file=sys.stderr)
        return 2
    binary = args.binary or ("openscad" if args.side_by_side else None)
    if binary and shutil.which(binary) is None:
        print(f"no openscad binary {binary!r} (install Debian's openscad 2021.01)", file=sys.stderr)
        return 2
    cases = select(find_cases(args.root), args.only)
    runs = [(args.binary, KNOWN_BINARY if args.binary else KNOWN, "")]
    if args.side_by_side:
        runs = [(None, KNOWN, ""), (args.binary or "openscad", KNOWN_BINARY, "openscad ")]
    status = 0
    every = []
    for binary, known, prefix in runs:
        outcomes = run_cases(cases, binary=binary, jobs=args.jobs, timeout=args.timeout,
                             forkserver=args.forkserver)
        every += [{"runner": binary or "solidgen", **o.as_json()} for o in outcomes]
        for line in report(outcomes, known, prefix=prefix):
            print(line, flush=True)
        if args.diff:
            for o in outcomes:
                if o.diff:
                    print("\n".join([f"--- {o.case.key}", *o.diff[2:]]))
        new, _ = unexpected(outcomes, known)
        status = status or (1 if new else 0)
    if args.json:
        args.json.write_text(json.dumps(every, indent=1) + "\n")
    return status


if __name__ == "__main__":
    sys.exit(main())
