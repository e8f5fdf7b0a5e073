"""Parse every .scad file Debian's openscad and openscad-testing-data install.

Every file must parse except those OpenSCAD 2021.01 itself rejects with a
parser error.  That list was found by running `openscad -o x.ast FILE` on all
551 files (exit status 1 and "Parser error" on the file's own text).
"""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from solidgen.scad import ScadSyntaxError, parse
from solidgen.scad.loader import read_source

ROOT = Path("/usr/share/openscad")

# OpenSCAD 2021.01: "Parser error" in the file itself
OPENSCAD_REJECTS = {
    "testdata/manual/issue214/bad-synerr.scad",
    "testdata/manual/issue214/syntax-error-in-line-2.scad",
    "testdata/modulecache-tests/error.scad",
    "testdata/scad/issues/issue1890-comment.scad",   # unterminated comment
    "testdata/scad/issues/issue1890-include.scad",   # unterminated include
    "testdata/scad/issues/issue1890-string.scad",    # unterminated string
    "testdata/scad/issues/issue1890-use.scad",       # unterminated use
}
# OpenSCAD also rejects these, but only because they textually `include` a
# file above; on their own text they are valid, and include is only recorded here.
REJECTED_THROUGH_INCLUDE = {
    "testdata/manual/issue214/bad-include-synerr.scad",
    "testdata/modulecache-tests/mainincludingerror.scad",
}


@pytest.mark.slow
def test_every_installed_scad_file_parses_as_openscad_decides():
    if not ROOT.is_dir():
        pytest.skip(f"{ROOT} is missing: install Debian's openscad and openscad-testing-data")
    files = sorted(ROOT.rglob("*.scad"))
    if not files:
        pytest.skip(f"no .scad files under {ROOT}")
    failures: dict[str, str] = {}
    start = time.perf_counter()
    for path in files:
        try:
            parse(read_source(path), filename=str(path))
        except ScadSyntaxError as error:
            failures[str(path.relative_to(ROOT))] = str(error).splitlines()[0]
    elapsed = time.perf_counter() - start
    parsed = len(files) - len(failures)
    unexpected = {k: v for k, v in failures.items() if k not in OPENSCAD_REJECTS}
    assert not unexpected, f"{parsed} of {len(files)} parse; unexpected failures: {unexpected}"
    present = {p for p in OPENSCAD_REJECTS if (ROOT / p).exists()}
    assert set(failures) == present, f"accepted files OpenSCAD rejects: {present - set(failures)}"
    assert elapsed < 60, f"corpus took {elapsed:.1f} s"
