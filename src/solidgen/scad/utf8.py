"""Strings as OpenSCAD 2021.01 sees them: the source's bytes, stepped through as glib does.

OpenSCAD keeps a string's bytes as the file holds them, valid UTF-8 or not, and
counts, indexes and iterates its characters with glib's g_utf8_next_char, which
trusts each lead byte's length: a stray byte such as Latin-1's 0xA4 is one
character, a lead byte such as 0xC4 swallows the byte after it whatever it is,
and a character cut short by the end of the string is not counted.  solidgen
decodes source with `errors="surrogateescape"`, so such bytes are the code
points U+DC80..U+DCFF and every string still names its exact bytes; strings
free of them (all valid UTF-8) take Python's own per-code-point operations.
"""

from __future__ import annotations

import re
from typing import TextIO

__all__ = ["decode", "encode", "has_raw_bytes", "characters", "length", "canonical", "write_raw_bytes"]

_RAW = re.compile("[\udc80-\udcff]")

# g_utf8_skip: the bytes glib steps over for each lead byte
_SKIP = bytes([1] * 0xC0 + [2] * 0x20 + [3] * 0x10 + [4] * 0x08 + [5] * 0x04 + [6] * 0x02 + [1] * 0x02)


def decode(data: bytes) -> str:
    """A file's or argument's bytes as a string that keeps every invalid byte (surrogateescape)."""
    return data.decode("utf-8", "surrogateescape")


def encode(text: str) -> bytes:
    """The bytes a string stands for: invalid source bytes come back out as they went in."""
    return text.encode("utf-8", "surrogateescape")


def write_raw_bytes(stream: TextIO) -> None:
    """Have a text stream (stderr) write a string's invalid source bytes as those bytes, as
    OpenSCAD prints them, instead of escaping them as \\udcXX; the stream is changed in place."""
    reconfigure = getattr(stream, "reconfigure", None)  # a stand-in stream without it writes text as given
    if reconfigure is not None and getattr(stream, "errors", None) != "surrogateescape":
        reconfigure(errors="surrogateescape")


def has_raw_bytes(text: str) -> bool:
    """Whether the string holds bytes that are not valid UTF-8 (what ord() calls not valid utf8)."""
    return not text.isascii() and _RAW.search(text) is not None


def canonical(text: str) -> str:
    """One spelling per byte string: raw bytes that join into valid UTF-8 (str("\\xc3", "\\xa4"))
    become that character, so == stays byte equality."""
    return decode(encode(text)) if has_raw_bytes(text) else text


def _glib_characters(data: bytes) -> tuple[str, ...]:
    """The characters g_utf8_next_char steps through, without a last one the end cuts short."""
    out: list[str] = []
    i, size = 0, len(data)
    while i < size:
        step = _SKIP[data[i]]
        if i + step > size:
            break
        out.append(decode(data[i:i + step]))
        i += step
    return tuple(out)


def characters(text: str) -> tuple[str, ...]:
    """The string's characters as OpenSCAD iterates them (`for (c = s)`, search, s[i])."""
    if not has_raw_bytes(text):
        return tuple(text)
    return _glib_characters(encode(text))


def length(text: str) -> int:
    """`len(s)`: the characters g_utf8_strlen counts."""
    return len(text) if not has_raw_bytes(text) else len(_glib_characters(encode(text)))

