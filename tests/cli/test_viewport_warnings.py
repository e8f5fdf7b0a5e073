"""A file's $vpr, $vpt, $vpd and $vpf: openscad 2021.01 warns of one that is not a view and, when
one is, that --viewall and --autocenter are off, after the file's own lines (recorded from the
binary); undef counts as not set, and so does an assignment inside a module."""

from __future__ import annotations

from pathlib import Path

import pytest

VIEWALL = "WARNING: Viewall and autocenter disabled in favor of $vp*\n"

CASES = [
    ("$vpr=[1,2]; echo(1);", "ECHO: 1\n" + VIEWALL),
    ("$vpd=0/0;", VIEWALL),
    ("$vpr=\"x\";", "WARNING: Unable to convert $vpr=\"x\" to a vec3 or vec2 of numbers\n"),
    ("$vpf=\"q\"; $vpr=[1,1,1];", "WARNING: Unable to convert $vpf=\"q\" to a number\n" + VIEWALL),
    ("$vpt=5; $vpd=[1]; $vpf=true; $vpr=[1,2,3,4];",
     "WARNING: Unable to convert $vpr=[1, 2, 3, 4] to a vec3 or vec2 of numbers\n"
     "WARNING: Unable to convert $vpt=5 to a vec3 or vec2 of numbers\n"
     "WARNING: Unable to convert $vpd=[1] to a number\n"
     "WARNING: Unable to convert $vpf=true to a number\n"),
    ("$vpd=undef;", ""),
    ("module m() { $vpr=[1,2,3]; cube(1); } m();", ""),
]


@pytest.mark.parametrize(("source", "expected"), CASES)
def test_viewport_variables(tmp_path: Path, render_cli, source: str, expected: str) -> None:
    (tmp_path / "vp.scad").write_text(source + " cube(1);\n")
    code, _ = render_cli(["-o", "vp.echo", "vp.scad"], tmp_path)
    assert code == 0 and (tmp_path / "vp.echo").read_text() == expected


def test_an_included_files_view_counts(tmp_path: Path, render_cli) -> None:
    (tmp_path / "inc.scad").write_text("$vpt=[0,0,1];\n")
    (tmp_path / "vp.scad").write_text("include <inc.scad>\ncube(1);\n")
    code, _ = render_cli(["-o", "vp.echo", "vp.scad"], tmp_path)
    assert code == 0 and (tmp_path / "vp.echo").read_text() == VIEWALL
