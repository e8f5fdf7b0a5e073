"""The disk cache of parsed library files (solidgen.scad.loader.parse_file).

Each test points the cache at its own folder through the environment, so the
user's ~/.cache is never touched; `parse` is replaced by a counting wrapper
to tell a cache hit (no parse) from a miss.
"""

from __future__ import annotations

import os
import pickle
from pathlib import Path

import pytest

from solidgen.scad import loader
from solidgen.scad.ast_exact import exact_key
from solidgen.scad.errors import ScadSyntaxError
from solidgen.scad.evaluator import evaluate_source
from solidgen.scad.parser import parse

LIBRARY = """// a small library
function twice(x) = 2 * x;
function norm2(v) = sqrt(v * v);
module box(size = [1, 2, 3], center = false) { cube(size, center = center); }
pi_ish = 355 / 113;
vals = [for (i = [0:4]) if (i % 2 == 0) let(j = i * i) each [j, -j, -0.0, 1e300, "s\\t\\"q\\""]];
"""


def library(tmp_path: Path, text: str = LIBRARY) -> Path:
    path = tmp_path / "lib" / "shapes.scad"
    path.parent.mkdir(exist_ok=True)
    path.write_text(text)
    return path


def test_second_load_is_a_hit_with_the_identical_tree(tmp_path: Path, cache: Path, parses: list[str]) -> None:
    path = library(tmp_path)
    first = loader.Loader().load(path)
    assert parses == [str(path)]
    assert len(list(cache.glob("*.ast"))) == 1
    second = loader.Loader().load(path)
    assert parses == [str(path)]  # no second parse
    assert second is not first
    assert exact_key(second) == exact_key(first) == exact_key(parse(LIBRARY, filename=str(path)))


def test_positions_name_the_file_after_a_hit(tmp_path: Path, cache: Path) -> None:
    path = library(tmp_path)
    loader.parse_file(path)
    tree = loader.parse_file(path)
    assert tree.body[1].pos == (str(path), 3, 1)


def test_an_edit_invalidates_the_entry(tmp_path: Path, cache: Path, parses: list[str]) -> None:
    path = library(tmp_path)
    loader.parse_file(path)
    stat = path.stat()
    path.write_text(LIBRARY.replace("2 * x", "3 * x"))  # same size
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # and the same mtime: the digest tells
    tree = loader.parse_file(path)
    assert len(parses) == 2
    assert exact_key(tree) == exact_key(parse(path.read_text(), filename=str(path)))
    assert loader.parse_file(path) == tree
    assert len(parses) == 2
    assert len(list(cache.glob("*.ast"))) == 1  # one entry per file, replaced


def test_a_touch_alone_invalidates_too(tmp_path: Path, cache: Path, parses: list[str]) -> None:
    path = library(tmp_path)
    loader.parse_file(path)
    stat = path.stat()
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1_000_000_000))
    loader.parse_file(path)
    assert len(parses) == 2


def test_a_changed_parser_invalidates_every_entry(tmp_path: Path, cache: Path, parses: list[str],
                                                  monkeypatch: pytest.MonkeyPatch) -> None:
    path = library(tmp_path)
    loader.parse_file(path)
    monkeypatch.setattr(loader, "parser_fingerprint", lambda: "another parser")
    loader.parse_file(path)
    assert len(parses) == 2


def test_the_fingerprint_covers_the_parser_sources() -> None:
    assert len(loader.parser_fingerprint()) == 32
    assert loader.parser_fingerprint() == loader.parser_fingerprint()


@pytest.mark.parametrize("damage", ["garbage", "truncated", "empty", "foreign_pickle", "wrong_type"])
def test_a_corrupt_entry_falls_back_to_parsing(tmp_path: Path, cache: Path, parses: list[str],
                                               damage: str) -> None:
    path = library(tmp_path)
    want = loader.parse_file(path)
    (entry,) = cache.glob("*.ast")
    data = entry.read_bytes()
    header = data[:data.index(b"\x80", len(loader._MAGIC) + 4)]  # magic, key length and key
    marker = tmp_path / "executed"
    replaced = {
        "garbage": header + b"\x00not a pickle at all",
        "truncated": data[: len(data) // 2],
        "empty": b"",
        # an entry naming other code is refused, never run
        "foreign_pickle": header + pickle.dumps(_Evil(str(marker))),
        "wrong_type": header + pickle.dumps([1, 2, 3]),
    }[damage]
    entry.write_bytes(replaced)
    tree = loader.parse_file(path)
    assert not marker.exists()
    assert exact_key(tree) == exact_key(want)
    assert len(parses) == 2
    loader.parse_file(path)  # the parse rewrote a good entry
    assert len(parses) == 2


class _Evil:
    def __init__(self, path: str) -> None:
        self.path = path

    def __reduce__(self):
        return (Path.touch, (Path(self.path),))


@pytest.mark.parametrize("env", [{"SOLIDGEN_CACHE_DIR": ""}, {"SOLIDGEN_NO_CACHE": "1"}])
def test_the_environment_turns_it_off(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, parses: list[str],
                                      env: dict[str, str]) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    monkeypatch.delenv("SOLIDGEN_CACHE_DIR", raising=False)
    for name, value in env.items():
        monkeypatch.setenv(name, value)
    assert loader.cache_dir() is None
    path = library(tmp_path)
    loader.parse_file(path)
    loader.parse_file(path)
    assert len(parses) == 2
    assert not (tmp_path / "xdg").exists() and not (tmp_path / "home").exists()


def test_default_folders(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SOLIDGEN_CACHE_DIR", raising=False)
    monkeypatch.delenv("SOLIDGEN_NO_CACHE", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert loader.cache_dir() == tmp_path / "xdg" / "solidgen" / "scad"
    monkeypatch.setenv("XDG_CACHE_HOME", "")
    monkeypatch.setenv("HOME", str(tmp_path / "home"))
    assert loader.cache_dir() == tmp_path / "home" / ".cache" / "solidgen" / "scad"
    monkeypatch.setenv("SOLIDGEN_NO_CACHE", "0")
    assert loader.cache_dir() == tmp_path / "home" / ".cache" / "solidgen" / "scad"


def test_a_cache_folder_that_cannot_be_made_is_skipped(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                       parses: list[str]) -> None:
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    monkeypatch.setenv("SOLIDGEN_CACHE_DIR", str(blocker / "cache"))
    path = library(tmp_path)
    trees = [loader.parse_file(path) for _ in range(3)]
    assert len(parses) == 3
    assert exact_key(trees[0]) == exact_key(parse(LIBRARY, filename=str(path)))


@pytest.mark.skipif(hasattr(os, "geteuid") and os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_cache_folder_is_skipped(tmp_path: Path, cache: Path, parses: list[str]) -> None:
    cache.mkdir()
    cache.chmod(0o555)
    try:
        path = library(tmp_path)
        loader.parse_file(path)
        loader.parse_file(path)
        assert len(parses) == 2
        assert list(cache.iterdir()) == []
    finally:
        cache.chmod(0o755)


def test_a_read_only_entry_is_still_read(tmp_path: Path, cache: Path, parses: list[str]) -> None:
    path = library(tmp_path)
    loader.parse_file(path)
    for entry in cache.iterdir():
        entry.chmod(0o444)
    cache.chmod(0o555)
    try:
        loader.parse_file(path)
        assert len(parses) == 1
    finally:
        cache.chmod(0o755)


def test_parse_errors_keep_file_line_and_column_and_are_not_cached(tmp_path: Path, cache: Path) -> None:
    path = library(tmp_path, "function ok(x) = x;\nfunction bad(x) = x +;\n")
    for _ in range(2):
        with pytest.raises(ScadSyntaxError) as caught:
            loader.parse_file(path)
        assert (caught.value.file, caught.value.line, caught.value.column) == (str(path), 2, 22)
        assert f"{path}:2:22: syntax error" in str(caught.value)
    assert not cache.exists() or list(cache.glob("*.ast")) == []


def test_include_and_use_evaluate_the_same_from_the_cache(tmp_path: Path, cache: Path,
                                                          parses: list[str]) -> None:
    library(tmp_path)
    main = tmp_path / "main.scad"
    main.write_text("include <lib/shapes.scad>\necho(twice(21), pi_ish, vals);\n"
                    "use <lib/shapes.scad>\necho(norm2([3, 4]));\n")
    runs = [evaluate_source(main.read_text(), filename=str(main)).log for _ in range(2)]
    item = '"s\t"q""'  # openscad 2021.01 prints strings inside vectors unescaped
    assert runs[0] == runs[1] == [
        f"ECHO: 42, 3.14159, [0, 0, 0, 1e+300, {item}, 4, -4, 0, 1e+300, {item}, 16, -16, 0, 1e+300, {item}]",
        "ECHO: 5"]
    assert parses.count(str((tmp_path / "lib" / "shapes.scad").resolve())) == 1
