"""OpenSCAD's own echo and dump regression tests, through `solidgen render` (scripts/openscad_regression.py).

The slow tests run every case whose input ships in Debian's openscad-testing-data
and fail when a case outside the script's KNOWN list fails, or when a KNOWN case
starts to pass (then take it off the list). The binary test runs the same cases
through openscad 2021.01 itself, which shows the runner compares as OpenSCAD's
runner does: the binary fails exactly KNOWN_BINARY.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

_SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "openscad_regression.py"
_spec = importlib.util.spec_from_file_location("openscad_regression", _SCRIPT)
regression = importlib.util.module_from_spec(_spec)
sys.modules.setdefault("openscad_regression", regression)
_spec.loader.exec_module(regression)

_MISSING = (f"OpenSCAD's regression data is not installed ({regression.ROOT / 'regression'} is absent): "
            "install Debian's openscad-testing-data to run these tests")


def _cases() -> list:
    if not (regression.ROOT / "regression").is_dir():
        pytest.skip(_MISSING)
    return regression.find_cases()


def _verdict(outcomes: list, known: dict[str, str]) -> tuple[list[str], list[str]]:
    new, fixed = regression.unexpected(outcomes, known)
    return ([f"{o.case.key}: {o.summary}" for o in new],
            [f"{o.case.key} passes; remove it from the known list ({known[o.case.key]})" for o in fixed])


def test_normalize_drops_timestamps_directories_and_line_endings() -> None:
    text = ('\r\nimport(file = "/usr/share/x/y.dxf", layer = "", timestamp = 1590623338);\r\n'
            'surface(file = "../a/b.dat", center = false, invert = false, timestamp = 7);\r\n\r\n')
    assert regression.normalize(text) == ('import(file = "y.dxf", layer = "");\n'
                                          'surface(file = "b.dat", center = false, invert = false);\n')
    assert regression.normalize("") == "\n"
    assert regression.normalize(regression.normalize(text)) == regression.normalize(text)


def test_summary_names_the_first_differing_line() -> None:
    summary, diff = regression.summarize("a\nb\nc\n", "a\nB\nc\nd\n")
    assert summary == "3 lines differ (3 expected, 4 got); line 2: expected 'b', got 'B'"
    assert "-b" in diff and "+B" in diff and "+d" in diff


def test_cases_are_the_expected_files_whose_inputs_ship() -> None:
    cases = _cases()
    by_suite = {s: [c for c in cases if c.suite == s] for s in ("echo", "dump")}
    assert len(by_suite["echo"]) == 101
    assert len(by_suite["dump"]) == 158
    keys = {c.key for c in cases}
    assert {"echotest/ord-tests", "dumptest/cube-tests", "dumptest-examples/example001"} <= keys
    # expected files whose inputs are gone (import-FileDoesNotExist) or live in examples/ only
    # while dumptest reads testdata/ (dumptest/projection) are not cases
    assert not {"echotest/import-FileDoesNotExist", "dumptest/projection", "dumptest/cube"} & keys
    for case in cases:
        assert case.source.is_file() and case.source.stem == case.name
        assert case.expected.name == f"{case.name}-expected.{case.suffix}"
    assert set(regression.KNOWN) <= keys and set(regression.KNOWN_BINARY) <= keys


@pytest.mark.slow
def test_solidgen_fails_only_the_known_cases() -> None:
    # forked from a server that has imported the CLI: a fresh process per case without the
    # interpreter start, which halves the run (the script's default starts `python -m solidgen...`)
    outcomes = regression.run_cases(_cases(), jobs=os.cpu_count() or 2, forkserver=True)
    print("\n".join(regression.report(outcomes, regression.KNOWN)))
    new, fixed = _verdict(outcomes, regression.KNOWN)
    assert new == [], "cases outside KNOWN fail"
    assert fixed == [], "KNOWN cases pass"


def _openscad_2021() -> str:
    binary = shutil.which("openscad")
    if binary is None:
        pytest.skip("no `openscad` on PATH: install Debian's openscad 2021.01 to check the runner against it")
    version = subprocess.run([binary, "--version"], capture_output=True, text=True, check=False)
    if "2021.01" not in version.stdout + version.stderr:
        pytest.skip(f"KNOWN_BINARY holds OpenSCAD 2021.01's failures; found {version.stderr.strip()!r}")
    return binary


@pytest.mark.slow
def test_openscad_2021_fails_only_its_known_cases() -> None:
    cases = _cases()
    outcomes = regression.run_cases(cases, binary=_openscad_2021(), jobs=os.cpu_count() or 2)
    assert regression.score_lines(outcomes) == ["echo: 99 passed, 2 failed", "dump: 153 passed, 5 failed"]
    new, fixed = _verdict(outcomes, regression.KNOWN_BINARY)
    assert new == [] and fixed == []


@pytest.mark.slow
def test_forkserver_runs_give_what_the_command_gives() -> None:
    """The test's fast mode and `python -m solidgen.cli.main render` agree, passes and failures alike."""
    cases = regression.select(_cases(), ["assert-fail1-test", "ord-tests", "dumptest/child-background",
                                         "dumptest/null-polygons", "dumptest-examples/example007"])
    plain = regression.run_cases(cases, jobs=2)
    forked = regression.run_cases(cases, jobs=2, forkserver=True)
    assert [(o.case.key, o.passed, o.summary) for o in forked] == [(o.case.key, o.passed, o.summary)
                                                                    for o in plain]
    assert [o.passed for o in plain] == [True, False, True, False, True]


# What openscad 2021.01 prints for this file with --check-parameter-ranges=true (recorded): more
# cases than builtin-invalid-range-test (which runs with that flag) holds, checked on the evaluator.
_RANGES = """cube(0); cube(-1); cube([1,1]); cube([0,0,0]);
sphere(d=-2); sphere(r=-1, d=4); sphere(d=0);
circle(d=-2);
cylinder(h=1, r1=-1, r2=1); cylinder(h=1, r1=0, r2=0); cylinder(h=1, d=-2); cylinder(h=-1, r=-1);
cylinder(h=1, r1=1/0, r2=1); cylinder(h=1, r1=-1, r2=0);
square(0); square([0,0]); square([1,-1], center=true);
scale([1,0,1]) cube(); scale([1,1]) cube(); scale(-1) cube(); scale([0,1]) cube(); scale([1,1/0,1]) cube();
scale(-0) cube();
"""
_RANGES_OPENSCAD = """\
WARNING: cube(size=0, ...) in file rc.scad, line 1
WARNING: cube(size=-1, ...) in file rc.scad, line 1
WARNING: Unable to convert cube(size=[1, 1], ...) parameter to a number or a vec3 of numbers in file rc.scad, line 1
WARNING: cube(size=[0, 0, 0], ...) in file rc.scad, line 1
WARNING: sphere(r=-1) in file rc.scad, line 2
WARNING: Ignoring radius variable 'r' as diameter 'd' is defined too. in file rc.scad, line 2
WARNING: sphere(r=0) in file rc.scad, line 2
WARNING: circle(r=-1) in file rc.scad, line 3
WARNING: cylinder(r1=-1, r2=1, ...) in file rc.scad, line 4
WARNING: cylinder(r1=0, r2=0, ...) in file rc.scad, line 4
WARNING: cylinder(r1=-1, r2=-1, ...) in file rc.scad, line 4
WARNING: cylinder(h=-1, ...) in file rc.scad, line 4
WARNING: cylinder(r1=-1, r2=-1, ...) in file rc.scad, line 4
WARNING: cylinder(r1=inf, r2=1, ...) in file rc.scad, line 5
WARNING: cylinder(r1=-1, r2=0, ...) in file rc.scad, line 5
WARNING: square(size=0, ...) in file rc.scad, line 6
WARNING: square(size=[0, 0], ...) in file rc.scad, line 6
WARNING: square(size=[1, -1], ...) in file rc.scad, line 6
WARNING: scale([1, 0, 1]) in file rc.scad, line 7
WARNING: scale([0, 1]) in file rc.scad, line 7
WARNING: scale([1, inf, 1]) in file rc.scad, line 7
WARNING: scale(0) in file rc.scad, line 8"""


@pytest.mark.parametrize("checked", [True, False])
def test_parameter_range_warnings_are_openscads(tmp_path: Path, checked: bool) -> None:
    from solidgen.scad.evaluator import Evaluator, _in_big_stack
    from solidgen.scad.loader import Loader
    from solidgen.scad.parser import parse

    source = tmp_path / "rc.scad"
    source.write_text(_RANGES)
    evaluator = Evaluator(Loader(search_path=[]), tmp_path, {}, main_file=str(source))
    evaluator.check_parameter_ranges = checked
    log = _in_big_stack(lambda: evaluator.run_file(parse(_RANGES, filename=str(source)))).log
    want = _RANGES_OPENSCAD.splitlines()
    # without the flag only the conversion and radius warnings, which openscad always prints
    assert list(log) == (want if checked else [want[2], want[5]])
