"""Strings holding invalid UTF-8 behave as in openscad 2021.01, which keeps the source's bytes.

The expected texts and counts were recorded from Debian's openscad 2021.01 binary
(`openscad -o x.echo x.scad`); its output holds the source's bytes unchanged.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from solidgen.cli import main as cli_main
from solidgen.scad import utf8
from solidgen.scad.loader import read_source

RAW = (b'// a Latin-1 comment: caf\xe9\n'
       b's = "a\xa4b\xc4\xd6c\xdc\xdfd";\n'
       b'echo(s, [for (c = s) c]);\n'
       b'echo([for (c = "\xc4a\xf8abcdef") c]);\n'
       b'echo([for (c = "\xe9t\xc3\xa9") ord(c)]);\n'
       b'echo(ord("a\xa4"), ord("\xc3\xa4"), ord("\xed\xa0\x80"));\n'
       b'echo(str(s, 1, ["\xa4"]), str("\xc3", "\xa4") == "\xc3\xa4", ord(str("\xc3", "\xa4")));\n'
       b'echo(search("\xa4d", s), search("\xc4", "\xc4\xd6"), '
       b'search("\xa4\xa4", [["\xa4x", 1], ["a", 2]], 0));\n'
       b'echo(s == "a\xa4b\xc4\xd6c\xdc\xdfd", "\xa4" < "\xc3\xa4", "\xff" < "\xf0\x9f\x98\x83", ["\xa4b"] < ["\xa4c"]);\n'
       b'echo(text = "\xa4");\n'
       b'assert(false, "x\xa4y");\n')

RAW_ECHO = (b'ECHO: "a\xa4b\xc4\xd6c\xdc\xdfd", ["a", "\xa4", "b", "\xc4\xd6", "c", "\xdc\xdf", "d"]\n'
            b'ECHO: ["\xc4a", "\xf8abcd", "e", "f"]\n'
            b"WARNING: ord() argument '\xe9t\xc3' is not a valid utf8 string in file raw.scad, line 5\n"
            b"WARNING: ord() argument '\xa9' is not a valid utf8 string in file raw.scad, line 5\n"
            b'ECHO: [undef, undef]\n'
            b"WARNING: ord() argument 'a\xa4' is not a valid utf8 string in file raw.scad, line 6\n"
            b"WARNING: ord() argument '\xed\xa0\x80' is not a valid utf8 string in file raw.scad, line 6\n"
            b'ECHO: undef, 228, undef\n'
            b'ECHO: "a\xa4b\xc4\xd6c\xdc\xdfd1["\xa4"]", true, 228\n'
            b'ECHO: [1, 6], [], [[0], [0]]\n'
            b'ECHO: true, true, false, true\n'
            b'ECHO: text = "\xa4"\n'
            b"ERROR: Assertion 'false' failed: \"x\xa4y\" in file raw.scad, line 11\n"
            b"TRACE: called by 'assert' in file raw.scad, line 11\n")


def _render(args: list[str], cwd: Path, monkeypatch) -> int:
    monkeypatch.chdir(cwd)
    monkeypatch.setattr(sys, "argv", ["solidgen", "render", *args])
    try:
        cli_main.main()
    except SystemExit as stop:
        return stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
    return 0


def test_echo_file_keeps_the_sources_bytes(tmp_path: Path, monkeypatch) -> None:
    (tmp_path / "raw.scad").write_bytes(RAW)
    _render(["raw.scad", "-o", "raw.echo"], tmp_path, monkeypatch)
    assert (tmp_path / "raw.echo").read_bytes() == RAW_ECHO


def test_terminal_messages_keep_the_sources_bytes(tmp_path: Path, monkeypatch, capfdbinary) -> None:
    (tmp_path / "m.scad").write_bytes(b'echo("\xa4", ord("\xc4\xd6"));\ncube(1);\n')
    assert _render(["m.scad", "-o", "m.stl"], tmp_path, monkeypatch) == 0
    err = capfdbinary.readouterr().err
    assert err.startswith(b"WARNING: ord() argument '\xc4\xd6' is not a valid utf8 string in file m.scad, line 1\n"
                          b'ECHO: "\xa4", undef\n')


def test_a_stray_latin1_byte_leaves_the_files_utf8_alone(tmp_path: Path) -> None:
    path = tmp_path / "c.scad"
    path.write_bytes(b'// r\xe9sum\xe9\nx = "abcdef\xc3\xa4\xc3\xb6\xc3\xbc\xc3\x9f";\n')
    text = read_source(path)
    assert text.splitlines()[1] == 'x = "abcdefäöüß";'
    assert utf8.encode(text) == path.read_bytes()


@pytest.mark.parametrize(("data", "count", "chars"), [
    # (bytes, len() and the characters `for (c = s)` gives in openscad 2021.01)
    (b"a\xa4b\xc4\xd6c\xdc\xdfd", 7, [b"a", b"\xa4", b"b", b"\xc4\xd6", b"c", b"\xdc\xdf", b"d"]),
    (b"\xc4a", 1, [b"\xc4a"]),
    (b"\xfe\xff", 2, [b"\xfe", b"\xff"]),
    (b"\xf8abcde", 2, [b"\xf8abcd", b"e"]),
    (b"\xfcabcdefg", 3, [b"\xfcabcde", b"f", b"g"]),
    (b"\xed\xa0\x80x", 2, [b"\xed\xa0\x80", b"x"]),
    (b"ab\xf0\x9f", 2, [b"a", b"b"]),  # a character the end cuts short is not counted
    ("abcdefäöüß".encode(), 10, [c.encode() for c in "abcdefäöüß"]),
])
def test_characters_step_as_glib_does(data: bytes, count: int, chars: list[bytes]) -> None:
    text = utf8.decode(data)
    assert utf8.length(text) == count
    assert [utf8.encode(c) for c in utf8.characters(text)] == chars


def test_joined_raw_bytes_are_one_spelling() -> None:
    joined = utf8.canonical(utf8.decode(b"\xc3") + utf8.decode(b"\xa4"))
    assert joined == "ä" and not utf8.has_raw_bytes(joined)
    assert utf8.has_raw_bytes(utf8.decode(b"x\xa4")) and not utf8.has_raw_bytes("x\u00a4")


ORD_TESTS = Path("/usr/share/openscad/testdata/scad/misc/ord-tests.scad")


def test_openscads_ord_tests_file(tmp_path: Path, monkeypatch) -> None:
    if not ORD_TESTS.is_file():
        pytest.skip("openscad-testing-data is not installed")
    _render([str(ORD_TESTS), "-o", "ord.echo"], tmp_path, monkeypatch)
    lines = (tmp_path / "ord.echo").read_bytes().splitlines()
    assert lines[26:] == [
        'ECHO: text = "abcdefäöüß", codepoints = [97, 98, 99, 100, 101, 102, 228, 246, 252, 223]'.encode(),
        'ECHO: text = "012345!§$%", codepoints = [48, 49, 50, 51, 52, 53, 33, 167, 36, 37]'.encode(),
        'ECHO: text = "←↑↓→🙀🂡🃑", codepoints = [8592, 8593, 8595, 8594, 128576, 127137, 127185]'.encode(),
        'ECHO: text = "😃", codepoints = [128515]'.encode(),
        b"ECHO: equals = true, len_input = 10, len_output = 10",
        b"ECHO: equals = true, len_input = 10, len_output = 10",
        b"ECHO: equals = true, len_input = 7, len_output = 7",
        b"ECHO: equals = true, len_input = 1, len_output = 1",
        b"WARNING: ord() argument '\xa4' is not a valid utf8 string in file ord-tests.scad, line 46",
        b"WARNING: ord() argument '\xc4\xd6' is not a valid utf8 string in file ord-tests.scad, line 46",
        b"WARNING: ord() argument '\xdc\xdf' is not a valid utf8 string in file ord-tests.scad, line 46",
        b"ECHO: [undef, undef, undef]",
    ]


def test_length_and_index_count_glib_characters(tmp_path: Path, monkeypatch) -> None:
    """len() and s[i] on a string with invalid bytes, directly and in a function called often
    enough to run as generated code (recorded from openscad 2021.01)."""
    (tmp_path / "len.scad").write_bytes(
        b'echo(len("\xc4a"), "\xc4a"[0], "\xc4a"[1]);\n'
        b'function f(x) = len(x);\n'
        b'function g(x) = x[0];\n'
        b'echo([for (i = [0:4]) f("\xc4a")], [for (i = [0:4]) g("\xc4a")]);\n'
        b'echo(len("abcdef\xc3\xa4\xc3\xb6"), "ab\xc3\xa4\xc3\xb6"[3]);\n')
    _render(["len.scad", "-o", "len.echo"], tmp_path, monkeypatch)
    assert (tmp_path / "len.echo").read_bytes() == (
        b'ECHO: 1, "\xc4a", undef\n'
        b'ECHO: [1, 1, 1, 1, 1], ["\xc4a", "\xc4a", "\xc4a", "\xc4a", "\xc4a"]\n'
        b'ECHO: 8, "\xc3\xb6"\n')
