"""Finding and reading .scad files for include/use: the search path, byte-keeping decoding, a parse cache.

Parsed library files are cached twice: in memory per `Loader`, and on disk across
processes (`parse_file`), so a program that includes BOSL2 does not parse its
77k lines again on every run.  A disk entry is one pickle per source file, keyed
by the file's path, size and mtime_ns and by a fingerprint of solidgen's version
and its parser and AST modules (a changed parser invalidates every entry).  The
folder is `$SOLIDGEN_CACHE_DIR`, else `$XDG_CACHE_HOME/solidgen/scad`, else
`~/.cache/solidgen/scad`; `SOLIDGEN_CACHE_DIR=` (empty) or `SOLIDGEN_NO_CACHE=1`
turns the disk cache off.  Any problem with the cache (corrupt, unreadable,
unwritable) falls back to parsing, silently: the cache only ever saves time.
"""

from __future__ import annotations

import dataclasses
import functools
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from solidgen.scad import ast
from solidgen.scad.parser import parse
from solidgen.scad.utf8 import decode

BUILTIN_LIBRARY = Path("/usr/share/openscad/libraries")

CACHE_FORMAT = 1
_MAGIC = b"solidgen-scad-ast\n"


def default_search_path() -> list[Path]:
    """OPENSCADPATH's entries, then OpenSCAD's built-in library folder where it exists."""
    entries = [Path(p) for p in os.environ.get("OPENSCADPATH", "").split(os.pathsep) if p]
    if BUILTIN_LIBRARY.is_dir():
        entries.append(BUILTIN_LIBRARY)
    return entries


def read_source(path: Path) -> str:
    """A file's text as UTF-8 whose invalid bytes stay bytes (OpenSCAD reads bytes; see scad.utf8)."""
    return decode(path.read_bytes())


@dataclass
class Loader:
    """Resolves include/use names against the including file's folder, then `search_path`."""

    search_path: list[Path] = field(default_factory=default_search_path)
    _parsed: dict[Path, ast.File] = field(default_factory=dict)

    def resolve(self, name: str, including_dir: Path | None) -> Path | None:
        """The file `include <name>` / `use <name>` means, or None when there is none."""
        candidate = Path(name)
        if candidate.is_absolute():
            return candidate if candidate.is_file() else None
        folders = ([including_dir] if including_dir is not None else []) + list(self.search_path)
        for folder in folders:
            path = folder / candidate
            if path.is_file():
                return path.resolve()
        return None

    def load(self, path: Path) -> ast.File:
        """The parsed file: parsed once per loader, and read from the disk cache where it is fresh."""
        found = self._parsed.get(path)
        if found is None:
            found = parse_file(path)
            self._parsed[path] = found
        return found


# ------------------------------------------------------------------ the disk cache

def cache_dir() -> Path | None:
    """The folder of the parse cache, or None when the environment turns it off."""
    if os.environ.get("SOLIDGEN_NO_CACHE", "") not in ("", "0"):
        return None
    if "SOLIDGEN_CACHE_DIR" in os.environ:
        chosen = os.environ["SOLIDGEN_CACHE_DIR"]
        return Path(chosen) if chosen else None
    base = os.environ.get("XDG_CACHE_HOME", "")
    if base and Path(base).is_absolute():
        return Path(base) / "solidgen" / "scad"
    try:
        return Path.home() / ".cache" / "solidgen" / "scad"
    except RuntimeError:  # no home folder to be found: no cache
        return None


_PARSER_SOURCES = ("ast.py", "build.py", "fast_literals.py", "fast_parser.py", "literals.py", "parser.py",
                   "lark_parser.py", "loader.py", "utf8.py", "grammar.lark")


@functools.cache
def parser_fingerprint() -> str:
    """A digest of what decides the shape of a parsed tree: solidgen's version, Python's, the parser's sources."""
    import hashlib

    import solidgen

    digest = hashlib.blake2b(digest_size=16)
    digest.update(f"{CACHE_FORMAT}|{getattr(solidgen, '__version__', '?')}|{sys.version}".encode())
    here = Path(__file__).parent  # read as files, not imported: lark's import is not needed for a cache hit
    for name in _PARSER_SOURCES:
        digest.update((here / name).read_bytes())
    return digest.hexdigest()


def parse_file(path: Path) -> ast.File:
    """`parse` of the file at `path`, from the disk cache where an entry for this very file is there.

    The key holds a digest of the file's bytes too (a few ms for all of BOSL2): an
    edit that keeps the size within the file system's timestamp resolution is seen.

    Raises:
        ScadSyntaxError: the file does not parse (such files are never cached).
        OSError: the source file cannot be read.
    """
    folder = cache_dir()
    if folder is None:
        return parse(read_source(path), filename=str(path))
    import hashlib

    stat = os.stat(path)
    data = path.read_bytes()
    key = "\0".join((parser_fingerprint(), str(path), os.path.abspath(path), str(len(data)),
                      str(stat.st_mtime_ns), hashlib.blake2b(data, digest_size=16).hexdigest())
                     ).encode("utf-8", "surrogateescape")
    entry = folder / (hashlib.blake2b(os.fsencode(os.path.abspath(path)) + b"\0" + os.fsencode(str(path)),
                                      digest_size=16).hexdigest() + ".ast")
    cached = _read_entry(entry, key)
    if cached is not None:
        return cached
    tree = parse(decode(data), filename=str(path))
    _write_entry(entry, key, tree)
    return tree


def _read_entry(entry: Path, key: bytes) -> ast.File | None:
    """The cached tree, or None when the entry is missing, stale or unreadable in any way."""
    import gc
    import io

    try:
        data = entry.read_bytes()
        header = len(_MAGIC) + 4
        if not data.startswith(_MAGIC):
            return None
        size = int.from_bytes(data[len(_MAGIC):header], "little")
        if data[header:header + size] != key:
            return None
        collecting = gc.isenabled()
        gc.disable()  # an acyclic tree of ~10^5 nodes: the collector would only slow loading
        try:
            tree = _ast_pickling()[1](io.BytesIO(memoryview(data)[header + size:])).load()
        finally:
            if collecting:
                gc.enable()
    except Exception:  # a corrupt or foreign entry is only a cache miss
        return None
    return tree if isinstance(tree, ast.File) else None


_unwritable: set[Path] = set()


def _write_entry(entry: Path, key: bytes, tree: ast.File) -> None:
    """Store `tree` atomically; a folder that cannot be written is skipped for the rest of the process."""
    import io
    import pickle

    from solidgen.io.atomic import atomic_write

    folder = entry.parent
    if folder in _unwritable:
        return
    try:
        folder.mkdir(parents=True, exist_ok=True)
        if not os.access(folder, os.W_OK):
            raise PermissionError(folder)
        buffer = io.BytesIO()
        buffer.write(_MAGIC + len(key).to_bytes(4, "little") + key)
        _ast_pickling()[0](buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(tree)
        atomic_write(entry, buffer.getvalue())
    except (OSError, RecursionError, pickle.PicklingError, ValueError):
        if not folder.is_dir() or not os.access(folder, os.W_OK):
            _unwritable.add(folder)


# -- pickling AST nodes fast: each node class gets a maker and a reducer.
# The dataclasses' own pickle support restores a frozen slotted node through a
# Python __setstate__ that calls fields() for every node.  A maker sets the
# node's slots through their descriptors, one fixed call per slot; it is
# generated source, as dataclasses generates __init__, so it has no loop.
# Measured on BOSL2's 56 files (parsing them takes 0.6 s): 0.12 s to unpickle
# with makers, 0.21 s with one generic maker looping over the slots, 0.37 s
# with the dataclasses' default, 0.38 s for marshal of nested tuples rebuilt
# into nodes.  They are generated on the cache's first use, not at import
# (~8 ms that a file without include or use would pay for nothing).

_MAKERS: dict[str, object] = {}


def _define_node_functions() -> dict[type, object]:
    """Generate every AST node class's maker (also a global of this module, where pickle finds it by
    name) and reducer; returns the reducers by class."""
    reducers: dict[type, object] = {}
    namespace: dict[str, object] = {"__name__": __name__, "_new": object.__new__}
    for cls in [c for c in vars(ast).values() if isinstance(c, type) and dataclasses.is_dataclass(c)]:
        name = cls.__name__
        names = [f.name for f in dataclasses.fields(cls)]
        namespace[name] = cls
        sets = []
        for slot in names:
            namespace[f"_set_{name}_{slot}"] = cls.__dict__[slot].__set__
            sets.append(f"    _set_{name}_{slot}(node, {slot})\n")
        values = "".join(f"node.{slot}, " for slot in names)
        exec(f"def _make_{name}({', '.join(names)}):\n    node = _new({name})\n{''.join(sets)}    return node\n"
             f"def _reduce_{name}(node):\n    return _make_{name}, ({values})\n", namespace)
        maker = namespace[f"_make_{name}"]
        maker.__qualname__ = maker.__name__
        globals()[maker.__name__] = maker
        _MAKERS[maker.__name__] = maker
        reducers[cls] = namespace[f"_reduce_{name}"]
    return reducers


@functools.cache
def _ast_pickling() -> tuple[type, type]:
    """(pickler, unpickler) classes of cached trees, made once, on the disk cache's first use."""
    import copyreg
    import pickle

    reducers = _define_node_functions()

    class AstPickler(pickle.Pickler):
        dispatch_table: ClassVar[dict] = {**copyreg.dispatch_table, **reducers}

    class AstUnpickler(pickle.Unpickler):
        """Loads only AST nodes (through their makers) and plain data: an entry cannot name other code."""

        def find_class(self, module: str, name: str) -> object:
            if module == __name__ and name in _MAKERS:
                return _MAKERS[name]
            raise pickle.UnpicklingError(f"{module}.{name} is not part of a cached AST")

    return AstPickler, AstUnpickler
