"""Generated code kept compiled on disk between runs (solidgen.scad.code_cache).

A second run of a program compiles none of the functions the first generated, and says
exactly what the first said; a damaged entry, an unwritable folder or the cache turned
off only cost compiling again.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from solidgen.scad import code_cache
from solidgen.scad.evaluator import evaluate_source

PROGRAM = """
function poly(x, c) = [for (i = [0:len(c) - 1]) c[i] * pow(x, i)];
function total(v, i = 0) = i >= len(v) ? 0 : v[i] + total(v, i + 1);
function f(x) = x < 0 ? -x : total(poly(x, [1, 2, 3]));
echo([for (x = [-2:3]) f(x)]);
echo(total([1, 2, 3, 4]), f(0.5), f("s"));
"""

OPENSCAD = [  # openscad 2021.01's lines for PROGRAM (-o x.echo)
    "ECHO: [2, 1, 1, 6, 17, 34]",
    "WARNING: undefined operation (string < number) in file t.scad, line 4",
    "WARNING: pow() parameter could not be converted in file t.scad, line 2",
    "WARNING: undefined operation (number * undefined) in file t.scad, line 2",
    "WARNING: pow() parameter could not be converted in file t.scad, line 2",
    "WARNING: undefined operation (number * undefined) in file t.scad, line 2",
    "WARNING: pow() parameter could not be converted in file t.scad, line 2",
    "WARNING: undefined operation (number * undefined) in file t.scad, line 2",
    "WARNING: undefined operation (undefined + number) in file t.scad, line 3",
    "WARNING: undefined operation (undefined + undefined) in file t.scad, line 3",
    "WARNING: undefined operation (undefined + undefined) in file t.scad, line 3",
    "ECHO: 10, 2.75, undef",
]


@pytest.fixture
def compiles(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The file names `compile()` was called for by the code cache (a hit compiles nothing)."""
    calls: list[str] = []

    def counting(source: str, filename: str, mode: str):
        calls.append(filename)
        return compile(source, filename, mode)

    monkeypatch.setattr(code_cache, "compile", counting, raising=False)
    return calls


def lines() -> list[str]:
    return list(evaluate_source(PROGRAM, filename="t.scad").log)


def entries(cache: Path) -> list[Path]:
    return sorted((cache / "code").glob("*.code"))


def test_a_second_run_compiles_nothing_and_says_the_same(cache: Path, compiles: list[str]) -> None:
    first = lines()
    assert first == OPENSCAD
    # f runs written in place in the comprehension (and total once in f)
    assert {"<scad expression>", "<scad function poly>", "<scad function total>"} <= set(compiles)
    assert len(entries(cache)) == len(compiles)
    compiles.clear()
    assert lines() == first
    assert compiles == []


def test_a_damaged_entry_is_compiled_again_and_replaced(cache: Path, compiles: list[str]) -> None:
    first = lines()
    stored = {path: path.read_bytes() for path in entries(cache)}
    victim, data = next(iter(stored.items()))
    victim.write_bytes(data[:-7] + bytes(b ^ 0x5A for b in data[-7:]))  # same size, last bytes flipped
    for path, whole in stored.items():
        if path != victim:
            path.write_bytes(whole[: len(whole) // 2])  # cut short
    compiles.clear()
    assert lines() == first
    assert len(compiles) == len(stored)
    assert {path: path.read_bytes() for path in entries(cache)} == stored


def test_an_unwritable_folder_costs_only_compiling(cache: Path, compiles: list[str],
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    cache.mkdir(parents=True)
    (cache / "code").write_text("a file where the folder would be")
    monkeypatch.setattr(code_cache, "_unwritable", set())
    first = lines()
    count = len(compiles)
    assert count >= 3
    assert lines() == first
    assert len(compiles) == 2 * count


def test_the_cache_turned_off_writes_nothing(cache: Path, compiles: list[str],
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("SOLIDGEN_NO_CACHE", "1")
    lines()
    lines()
    assert compiles and not cache.exists()


def test_past_the_limit_the_older_half_goes(cache: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    folder = cache / "code"
    folder.mkdir(parents=True)
    for i in range(10):
        path = folder / f"{i:032x}.code"
        path.write_bytes(b"old")
        os.utime(path, ns=(i * 10**9, i * 10**9))
    monkeypatch.setattr(code_cache, "MAX_ENTRIES", 9)
    monkeypatch.setattr(code_cache, "_pruned", set())
    code_cache.compiled("x = 1\n", "<one more>")
    left = sorted(path.name for path in folder.glob("*.code"))
    assert len(left) == 6  # 11 entries: the 5 oldest removed
    assert [f"{i:032x}.code" for i in range(5)] == sorted(set(f"{i:032x}.code" for i in range(10)) - set(left))
