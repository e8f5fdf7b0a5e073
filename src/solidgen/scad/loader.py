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

A top-level definition's parameters and body are stored as their own pickle inside
the entry and read on first use (see `_defer`): a program calls a small part of the
~1160 functions and modules std.scad defines, which are 99% of its ~166k nodes.
"""

from __future__ import annotations

import dataclasses
import functools
import os
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

from solidgen._digest import blake2b
from solidgen.scad import ast
from solidgen.scad.parser import parse
from solidgen.scad.utf8 import decode

BUILTIN_LIBRARY = Path("/usr/share/openscad/libraries")

CACHE_FORMAT = 2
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
    import solidgen

    digest = blake2b(digest_size=16)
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
    stat = os.stat(path)
    data = path.read_bytes()
    key = "\0".join((parser_fingerprint(), str(path), os.path.abspath(path), str(len(data)),
                      str(stat.st_mtime_ns), blake2b(data, digest_size=16).hexdigest())
                     ).encode("utf-8", "surrogateescape")
    entry = folder / (blake2b(os.fsencode(os.path.abspath(path)) + b"\0" + os.fsencode(str(path)),
                              digest_size=16).hexdigest() + ".ast")
    cached = _read_entry(entry, key, (data, str(path)))
    if cached is not None:
        return cached
    tree = parse(decode(data), filename=str(path))
    _write_entry(entry, key, tree)
    return tree


Origin = tuple[bytes, str]  # a cached file's source bytes and its name, for a deferred definition's fallback


def _read_entry(entry: Path, key: bytes, origin: Origin) -> ast.File | None:
    """The cached tree, or None when the entry is missing, stale or unreadable in any way."""
    try:
        data = entry.read_bytes()
        header = len(_MAGIC) + 4
        if not data.startswith(_MAGIC):
            return None
        size = int.from_bytes(data[len(_MAGIC):header], "little")
        if data[header:header + size] != key:
            return None
        tree = _unpickle(memoryview(data)[header + size:], origin)
    except Exception:  # a corrupt or foreign entry is only a cache miss
        return None
    return tree if isinstance(tree, ast.File) else None


def _unpickle(data: bytes | memoryview, origin: Origin | None) -> object:
    """One pickle of AST nodes loaded, the cyclic collector paused (acyclic trees: it would only slow
    loading); `origin` is that of the entry's deferred definitions, None for a definition's own pickle."""
    import gc
    import io

    collecting = gc.isenabled()
    gc.disable()
    try:
        return _ast_pickling()[1](io.BytesIO(data), origin).load()
    finally:
        if collecting:
            gc.enable()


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
        _ast_pickling()[0](buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(_deferring(tree))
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
    import io
    import pickle

    reducers = _define_node_functions()

    class AstPickler(pickle.Pickler):
        dispatch_table: ClassVar[dict] = {**copyreg.dispatch_table, **reducers,
                                          _DeferredDef: lambda deferred: deferred.reduce(dumps)}

    def dumps(value: object) -> bytes:
        buffer = io.BytesIO()
        AstPickler(buffer, protocol=pickle.HIGHEST_PROTOCOL).dump(value)
        return buffer.getvalue()

    class AstUnpickler(pickle.Unpickler):
        """Loads only AST nodes (through their makers) and plain data: an entry cannot name other code.

        A file's own pickle may hold deferred definitions (`_defer`, given the file's `origin`);
        a definition's own pickle may not (`origin` None).
        """

        def __init__(self, file: io.BytesIO, origin: Origin | None) -> None:
            super().__init__(file)
            self.origin = origin

        def find_class(self, module: str, name: str) -> object:
            if module == __name__ and name in _MAKERS:
                return _MAKERS[name]
            if module == __name__ and name == _defer.__name__ and self.origin is not None:
                return functools.partial(_defer, self.origin)
            raise pickle.UnpicklingError(f"{module}.{name} is not part of a cached AST")

    return AstPickler, AstUnpickler


# -- deferred bodies.  A top-level definition's parameters and body are pickled on their own, and
# the node is made with those slots empty and a `_pending` reader of the bytes (ast._Deferred fills
# them on first use).  Every function's body is deferred; a module's where the evaluator's preparing of
# it when the file is included (Evaluator.body) would show nothing, which the evaluator then skips
# for a body still pending: no include or use in it, no name assigned twice in one statement list.

_DEFERRED_KINDS: dict[str, tuple[type, type]] = {  # kind -> (its class, the type of its body)
    "FunctionDef": (ast.FunctionDef, ast._Node), "ModuleDef": (ast.ModuleDef, tuple)}


class _DeferredDef:
    """A top-level definition as it is written to an entry: its parameters and body as separate bytes."""

    __slots__ = ("index", "node")

    def __init__(self, index: int, node: ast.FunctionDef | ast.ModuleDef) -> None:
        self.index = index  # its place in the file's top-level statements
        self.node = node

    def reduce(self, dumps: Callable[[object], bytes]) -> tuple[object, tuple[object, ...]]:
        node = self.node
        return _defer, (type(node).__name__, self.index, node.name, dumps((node.params, node.body)), node.pos)


def _deferring(tree: ast.File) -> ast.File:
    """`tree` to be written: its top-level definitions whose bodies are deferred wrapped as `_DeferredDef`."""
    body = tuple(_DeferredDef(index, stmt) if _deferrable(stmt) else stmt for index, stmt in enumerate(tree.body))
    return ast.File(tree.filename, body, pos=tree.pos)


def _deferrable(stmt: ast.Statement) -> bool:
    kind = type(stmt)
    return kind is ast.FunctionDef or (kind is ast.ModuleDef and _prepares_quietly(stmt.body))


def _prepares_quietly(body: tuple[ast.Statement, ...]) -> bool:
    """Whether preparing a module's `body` (Evaluator.body, which recurses into every statement list
    in it) can neither warn nor read a file: no include or use anywhere in it, and no name assigned
    twice in one list (Blocks flattened).  Looks at more lists than the evaluator does, never fewer."""
    lists = [body]
    while lists:
        assigned: set[str] = set()
        for stmt in _flattened(lists.pop()):
            kind = type(stmt)
            if kind is ast.Include or kind is ast.Use:
                return False
            if kind is ast.Assignment:
                if stmt.name in assigned:
                    return False
                assigned.add(stmt.name)
            elif kind is ast.ModuleCall:
                lists.append(stmt.children)
            elif kind is ast.IfElse:
                lists.extend(branch for branch in (stmt.then, stmt.otherwise) if branch is not None)
            elif kind is ast.Modifier:
                lists.append((stmt.statement,))
            elif kind is ast.ModuleDef:
                lists.append(stmt.body)
    return True


def _flattened(statements: tuple[ast.Statement, ...]) -> Iterator[ast.Statement]:
    """The statements, those of Blocks in their place (a Block is no scope: Evaluator._flatten)."""
    for stmt in statements:
        if type(stmt) is ast.Block:
            yield from _flattened(stmt.body)
        else:
            yield stmt


def _defer(origin: Origin, kind: str, index: int, name: str, parts: bytes, pos: ast.Pos) -> object:
    """A definition whose parameters and body are read from `parts` (a pickle) on first use: what a
    `_DeferredDef` loads as."""
    cls, body_type = _DEFERRED_KINDS[kind]
    node = object.__new__(cls)
    _set(node, "name", name)
    _set(node, "pos", pos)
    _set(node, "_pending", functools.partial(_read_parts, origin, index, parts, body_type))
    return node


_set = object.__setattr__  # past the nodes' frozen __setattr__


def _read_parts(origin: Origin, index: int, parts: bytes, body_type: type) -> tuple[tuple, object]:
    """A deferred definition's (params, body), loaded; where the bytes do not load (damage the read
    of the entry could not see), those of the same definition in a parse of the very source the
    entry was made from."""
    try:
        loaded = _unpickle(parts, None)
    except Exception:  # any failure to load is damage: parse instead
        loaded = None
    if type(loaded) is tuple and len(loaded) == 2 and type(loaded[0]) is tuple and isinstance(loaded[1], body_type):
        return loaded
    source, filename = origin
    fresh = parse(decode(source), filename=filename).body[index]
    return fresh.params, fresh.body
