"""The model of libstdc++'s unordered_map that argument_order uses: against the real library (a
small C++ program built here, where a compiler is), and against calls recorded from openscad."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solidgen.scad.argument_order import iteration_order, match, string_hash

_ORACLE = r"""
#include <iostream>
#include <string>
#include <unordered_map>
int main(int argc, char **argv) {
    std::unordered_map<std::string, int> map;
    for (int i = 1; i < argc; ++i) {
        std::cout << std::hash<std::string>{}(argv[i]) << "\n";
        map[argv[i]] = i;
    }
    for (const auto &entry : map) std::cout << entry.first << "\n";
}
"""


@pytest.fixture(scope="module")
def oracle(tmp_path_factory: pytest.TempPathFactory) -> Path:
    compiler = shutil.which("g++")
    if compiler is None:
        pytest.skip("no g++ to build libstdc++'s own hash table with")
    folder = tmp_path_factory.mktemp("oracle")
    (folder / "map.cc").write_text(_ORACLE)
    subprocess.run([compiler, "-O1", "-o", str(folder / "map"), str(folder / "map.cc")], check=True)
    return folder / "map"


_NAMES = st.from_regex(r"[A-Za-z_$][A-Za-z0-9_]{0,24}", fullmatch=True)


@settings(max_examples=150, deadline=None)
@given(st.lists(_NAMES, min_size=1, max_size=70, unique=True))
def test_hashes_and_order_are_libstdcxx(oracle: Path, keys: list[str]) -> None:
    """Up to 70 keys: 13 buckets, then rehashes to 29, 59 and 127."""
    lines = subprocess.run([str(oracle), *keys], capture_output=True, text=True, check=True).stdout.splitlines()
    assert [string_hash(key) for key in keys] == [int(line) for line in lines[:len(keys)]]
    assert iteration_order(keys) == lines[len(keys):]


# calls as openscad 2021.01 evaluated them: (names written, the callee's parameters, keys in the
# order their arguments' echo() printed)
_RECORDED = [
    ((None, None), ("x", "y"), ["y", "x"]),
    ((None, "z", "$fn", "y"), ("x", "y"), ["y", "z", "$fn", "x"]),
    ((None, None, None, None, None), ("alpha", "beta", "gamma", "delta", "epsilon"),
     ["epsilon", "gamma", "beta", "delta", "alpha"]),
    ((None, None, None, None), ("h", "r1", "r2", "center"), ["center", "r2", "r1", "h"]),
    (("size", "center", "$fn"), ("size", "center"), ["$fn", "center", "size"]),
]


@pytest.mark.parametrize(("written", "params", "keys"), _RECORDED)
def test_recorded_orders(written: tuple, params: tuple, keys: list[str]) -> None:
    assert [key for key, _ in match(written, params).evaluate] == keys


def test_what_is_never_evaluated_and_what_is_said_first() -> None:
    superseded = match((None, "x"), ("x", "y"))  # f(p, x = n): n replaces p, which is never evaluated
    assert superseded.evaluate == (("x", 1),)
    assert superseded.warnings == ("argument x supplied more than once",)
    surplus = match((None, None, None, "q"), ("x", "y"))
    assert sorted(index for _, index in surplus.evaluate) == [0, 1, 3]
    assert surplus.warnings == ("Too many unnamed arguments supplied", "variable q not specified as parameter")
    assert match((None, None, None, "q"), ("x", "y"), quiet=True).warnings == ()
    # a positional argument taking a name given before replaces it without a word
    replaced = match(("x", None), ("x", "y"))
    assert replaced.evaluate == (("x", 1),) and replaced.warnings == ()
