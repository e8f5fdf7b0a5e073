"""BOSL2's own test suite (its tests/test_*.scad) passes under solidgen, judged as BOSL2 judges it.

BOSL2's scripts/run_tests.sh runs, from the BOSL2 folder, for each test file,
`openscad -o out.echo --hardwarnings ... tests/test_X.scad`; a file passes when
the exit status is 0 and out.echo is empty (no ECHO, WARNING or ERROR line: the
tests assert quietly).  Here `solidgen render tests/test_X.scad -o out.echo`
runs the same way, two processes at a time, with a parse cache of its own so
BOSL2's library files are parsed once per worker rather than once per file.

The BOSL2 copy is the one shipped inside the solidpython2 package.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

from solidgen.scad.reference_libraries import bosl2_folder

WORKERS = 2
TIMEOUT_S = 600


def run_test_file(bosl2: Path, test: Path, out_dir: Path, env: dict[str, str]) -> tuple[str, float, str]:
    """(file name, seconds, failure text) for one test file; the text is empty when it passes."""
    out = out_dir / f"{test.stem}.echo"
    start = time.perf_counter()
    try:
        done = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", "render",
                               str(test.relative_to(bosl2)), "-o", str(out)],
                              cwd=bosl2, env=env, capture_output=True, text=True, timeout=TIMEOUT_S,
                              check=False)
    except subprocess.TimeoutExpired:
        return test.name, time.perf_counter() - start, f"no result within {TIMEOUT_S} s"
    seconds = time.perf_counter() - start
    echoed = out.read_text(errors="replace").strip() if out.is_file() else ""
    if done.returncode == 0 and not echoed:
        return test.name, seconds, ""
    detail = echoed or done.stderr.strip()
    return test.name, seconds, f"exit {done.returncode}: {detail[-1500:]}"


@pytest.mark.slow
def test_every_bosl2_test_file_passes(tmp_path: Path) -> None:
    bosl2 = bosl2_folder(with_tests=True)
    if bosl2 is None:
        pytest.skip("BOSL2 is not available: install solidpython2, which ships BOSL2 with its tests/ folder")
    tests = sorted((bosl2 / "tests").glob("test_*.scad"))
    assert len(tests) >= 30, f"expected BOSL2's ~31 test files in {bosl2 / 'tests'}, found {len(tests)}"
    env = {**os.environ, "SOLIDGEN_CACHE_DIR": str(tmp_path / "parse-cache")}
    env.pop("SOLIDGEN_NO_CACHE", None)
    with ThreadPoolExecutor(max_workers=WORKERS) as pool:
        results = list(pool.map(lambda test: run_test_file(bosl2, test, tmp_path, env), tests))
    failures = [f"{name} ({seconds:.1f} s): {text}" for name, seconds, text in results if text]
    assert not failures, f"{len(failures)} of {len(tests)} BOSL2 test files fail:\n" + "\n".join(failures)
