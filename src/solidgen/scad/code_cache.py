"""The code objects of generated Python source, kept on disk between runs.

`codegen` writes Python source for the user functions a program calls often;
`compile()` of it was an eighth of BOSL2's test suite (2 to 3.5 ms a function, a few
hundred functions a file), the same functions again in every run. Here each
compiled source is stored once, marshalled, under the digest of its text, in the
parse cache's folder (`loader.cache_dir()`, turned off as it is); a run that
generates the same source loads it (0.13 ms) instead.

An entry is named by the digest of the file name given to `compile()`, the source
and the Python's bytecode magic number; its content carries a digest of itself.
A missing, damaged or foreign entry is a miss, and a folder that cannot be written
is skipped: the cache only ever saves time. The folder holds at most `MAX_ENTRIES`:
past that, the first write of a process removes the older half (by modification time).

marshal is imported with the first generated function, not with the
interpreter (a preview or an echo-only run never needs them).
"""

from __future__ import annotations

import os
from pathlib import Path
from types import CodeType

from solidgen._digest import blake2b
from solidgen.scad.loader import cache_dir

_MAGIC = b"solidgen-code\n"
_DIGEST = 16
MAX_ENTRIES = 10_000  # some 130 MB at BOSL2's ~13 kB an entry (its whole test suite makes 593)
_unwritable: set[Path] = set()
_pruned: set[Path] = set()  # folders this process has looked at the size of


def compiled(source: str, filename: str) -> CodeType:
    """`compile(source, filename, "exec")`, from the disk cache where this source was compiled before.

    Raises what `compile()` raises (such sources are not stored).
    """
    folder = _folder()
    if folder is None:
        return compile(source, filename, "exec")
    import importlib.util

    name = blake2b(b"\0".join((importlib.util.MAGIC_NUMBER, filename.encode("utf-8", "surrogatepass"),
                               source.encode("utf-8", "surrogatepass"))), digest_size=_DIGEST).hexdigest()
    entry = folder / f"{name}.code"
    code = _read(entry)
    if code is None:
        code = compile(source, filename, "exec")
        _write(entry, code)
    return code


def _folder() -> Path | None:
    base = cache_dir()
    return None if base is None else base / "code"


def _read(entry: Path) -> CodeType | None:
    """The code stored in `entry`, or None where it is missing or not whole."""
    import marshal

    try:
        data = entry.read_bytes()
    except OSError:
        return None
    head = len(_MAGIC) + _DIGEST
    body = data[head:]
    if data[:len(_MAGIC)] != _MAGIC or data[len(_MAGIC):head] != blake2b(body, digest_size=_DIGEST).digest():
        return None
    try:
        code = marshal.loads(body)
    except (EOFError, ValueError, TypeError):
        return None
    return code if isinstance(code, CodeType) else None


def _write(entry: Path, code: CodeType) -> None:
    """Store `code` atomically (without fsync: a lost entry is compiled again)."""
    import marshal

    from solidgen.io.atomic import atomic_write

    folder = entry.parent
    if folder in _unwritable:
        return
    body = marshal.dumps(code)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        if not os.access(folder, os.W_OK):
            raise PermissionError(folder)
        atomic_write(entry, _MAGIC + blake2b(body, digest_size=_DIGEST).digest() + body, durable=False)
    except OSError:
        _unwritable.add(folder)
        return
    if folder not in _pruned:
        _pruned.add(folder)
        _prune(folder)


def _prune(folder: Path) -> None:
    """Remove the older half of the entries when there are more than MAX_ENTRIES."""
    try:
        with os.scandir(folder) as found:
            entries = [item for item in found if item.name.endswith(".code")]
        if len(entries) <= MAX_ENTRIES:
            return
        aged = sorted(entries, key=lambda item: item.stat().st_mtime_ns)
    except OSError:
        return
    for item in aged[:len(aged) // 2]:
        try:
            os.unlink(item.path)
        except OSError:  # removed meanwhile by another process, or not ours to remove
            pass
