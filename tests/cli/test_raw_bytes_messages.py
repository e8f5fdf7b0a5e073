"""Messages holding the source's invalid UTF-8 bytes print those bytes, on every path that prints
user text (ECHO lines, render-time WARNINGs, a stopping ERROR; .echo file, stderr of a render
and of a preview), as openscad 2021.01 prints them (recorded from the binary), never \\udcXX."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from solidgen.cli import entry

MODEL = b'echo("a\xffb", str("p\xfe", 1));\ncube(1);\nimport("n\xe9.stl");\n'
ECHO = b'ECHO: "a\xffb", "p\xfe1"\n'
STOPPED = b'echo("a\xffb");\ncube(1);\nassert(false, "z\xfd");\n'
STOPPED_LINES = (b'ECHO: "a\xffb"\n'
                 b"ERROR: Assertion 'false' failed: \"z\xfd\" in file s.scad, line 3\n"
                 b"TRACE: called by 'assert' in file s.scad, line 3\n")


def _missing_import(folder: Path) -> bytes:
    return b"WARNING: Can't open import file '" + os.fsencode(folder) + b"/n\xe9.stl', import() at line 3\n"


def _messages(err: bytes) -> bytes:
    """The ECHO, WARNING, ERROR and TRACE lines of a run's stderr."""
    return b"".join(line for line in err.splitlines(keepends=True)
                    if line.startswith((b"ECHO:", b"WARNING:", b"ERROR:", b"TRACE:")))


def test_the_echo_file_keeps_the_bytes(tmp_path: Path, render_status) -> None:
    (tmp_path / "u.scad").write_bytes(MODEL)
    assert render_status(["-o", "u.echo", "u.scad"], tmp_path) == 0
    assert (tmp_path / "u.echo").read_bytes() == ECHO


@pytest.mark.parametrize("args", [["-o", "u.stl", "u.scad"], ["u.scad", "--preview", "-o", "u.png"]])
def test_render_and_preview_print_the_bytes(tmp_path: Path, render_status, capfdbinary, args) -> None:
    (tmp_path / "u.scad").write_bytes(MODEL)
    assert render_status(args, tmp_path) == 0
    assert _messages(capfdbinary.readouterr().err) == ECHO + _missing_import(tmp_path)


@pytest.mark.parametrize("args", [["-o", "s.stl", "s.scad"], ["s.scad", "--preview", "-o", "s.png"]])
def test_a_stopping_error_prints_the_bytes(tmp_path: Path, render_status, capfdbinary, args) -> None:
    (tmp_path / "s.scad").write_bytes(STOPPED)
    assert render_status(args, tmp_path) == 1
    assert _messages(capfdbinary.readouterr().err) == STOPPED_LINES


def test_a_warning_shown_by_the_command_keeps_the_bytes(capfdbinary) -> None:
    from solidgen.errors import GeometryWarning

    entry._show_warning("Can't open import file 'n\udce9.stl'", GeometryWarning, "x.py", 1)
    assert capfdbinary.readouterr().err == b"WARNING: Can't open import file 'n\xe9.stl'\n"
