"""Every .scad file of OpenSCAD's regression data evaluates without a Python error, within a time budget.

(The echo regression tests themselves, all 101 of them, run through the CLI as
OpenSCAD's own runner runs them in tests/conformance/test_regression_suite.py.)
"""

from __future__ import annotations

import os
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import pytest

ROOT = Path("/usr/share/openscad")

_CORPUS_WORKER = """
import sys
from solidgen.scad.errors import ScadSyntaxError
from solidgen.scad.evaluator import evaluate_file
from solidgen.scad.runtime_errors import ScadRuntimeError
try:
    evaluate_file(sys.argv[1], preview=True)
except (ScadSyntaxError, ScadRuntimeError):
    pass
"""
CORPUS_BUDGET_S = 60  # issues/issue2342.scad (176,419 lines) takes about 20 s


def _corpus_problem(source: Path) -> tuple[str, str]:
    """'' when the file evaluates (or stops with a Scad error) within the budget, else what happened."""
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2] / "src")}
    try:
        done = subprocess.run([sys.executable, "-c", _CORPUS_WORKER, str(source)], capture_output=True,
                              text=True, cwd=source.parent, timeout=CORPUS_BUDGET_S, env=env, check=False)
    except subprocess.TimeoutExpired:
        return str(source), f"over the {CORPUS_BUDGET_S} s budget"
    lines = done.stderr.strip().splitlines()
    return str(source), "" if done.returncode == 0 else (lines[-1] if lines else f"exit {done.returncode}")


@pytest.mark.slow
def test_testdata_corpus_evaluates() -> None:
    """Every testdata/scad file evaluates, or stops as OpenSCAD would, with no Python error, in time."""
    files = sorted((ROOT / "testdata" / "scad").rglob("*.scad"))
    if not files:
        pytest.skip("OpenSCAD's regression data is not installed")
    with ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        problems = {name: why for name, why in pool.map(_corpus_problem, files) if why}
    print(f"testdata/scad: {len(files) - len(problems)} of {len(files)} evaluate cleanly")
    assert problems == {}
