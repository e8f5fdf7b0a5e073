"""Fast paths for BOSL2's heavy loops give what the general paths (and openscad 2021.01) give.

Generated code hoists a builtin's name resolution and the defining scope's variable reads
out of comprehension loops, expands `[a:b]` loops without a Range and reads `v[2]` without
the general index test; the operators multiply matrices column by column; concat() of two
values, search() of a plain value and ln() take shortcuts. Each is compared here with the
openscad binary's recorded output or with the general rule it shortcuts.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from solidgen.scad import codegen
from solidgen.scad import functions_lists as lists
from solidgen.scad import operators as ops
from solidgen.scad.evaluator import evaluate_source
from solidgen.scad.functions_math import _ln
from solidgen.scad.runtime_errors import ScadRuntimeError
from solidgen.scad.values import UNDEF, Range

# recorded with `openscad -o t.echo t.scad` (OpenSCAD 2021.01)
LOOPS = """E = 0.5;
function f(v) = [for (x = v) if (x > E) cos(x * 60) + len(v)];
function g(v) = [for (x = v) x + Q];
function h(v) = [for (i = [0:len(v) - 1]) [v[i], v[0], v[2]]];
function s(a, b) = [for (i = [a:b]) i];
function t(a, b) = [for (i = [a:1:b]) i];
function n(v) = [for (p = v, i = [0:1]) concat(p, i)];
echo(f([0, 1, 2]), f([]), f("ab"));
echo(g([1, 2]));
echo(h([1, 2, 3]), h([4, 5]), h("abc"), h([0:2]));
echo(s(0, 3), s(-0, 2), s(3, 1), s(0.5, 2), t(2, 0), t(0, 2.5), s(0, undef), t(true, 2), t(-2, 1));
echo(n([[1], [2, 3], 4, "x"]));
"""
LOOPS_RECORDED = [
    "WARNING: undefined operation (string > number) in file t.scad, line 2",
    "WARNING: undefined operation (string > number) in file t.scad, line 2",
    "ECHO: [3.5, 2.5], [], []",
    "WARNING: Ignoring unknown variable 'Q' in file t.scad, line 3",
    "WARNING: undefined operation (number + undefined) in file t.scad, line 3",
    "WARNING: Ignoring unknown variable 'Q' in file t.scad, line 3",
    "WARNING: undefined operation (number + undefined) in file t.scad, line 3",
    "ECHO: [undef, undef]",
    "WARNING: len() parameter could not be converted in file t.scad, line 4",
    "WARNING: undefined operation (undefined - number) in file t.scad, line 4",
    'ECHO: [[1, 1, 3], [2, 1, 3], [3, 1, 3]], [[4, 4, undef], [5, 4, undef]], '
    '[["a", "a", "c"], ["b", "a", "c"], ["c", "a", "c"]], []',
    "DEPRECATED: Using ranges of the form [begin:end] with begin value greater than the end value is "
    "deprecated in file t.scad, line 5",
    "ECHO: [0, 1, 2, 3], [0, 1, 2], [1, 2, 3], [0.5, 1.5], [], [0, 1, 2], [], [], [-2, -1, 0, 1]",
    'ECHO: [[1, 0], [1, 1], [2, 3, 0], [2, 3, 1], [4, 0], [4, 1], ["x", 0], ["x", 1]]',
]
# variables holding functions hide the builtins called in loops, at file and module level
HIDDEN = """cos = function (x) x * 10;
function f(v) = [for (x = v) cos(x) + len(v)];
echo(f([1, 2]));
module m() {
    len = function (x) 100;
    function k(v) = [for (x = v) len(v) + x];
    echo(k([1, 2]));
}
m();
"""
HIDDEN_RECORDED = ["ECHO: [12, 22]", "ECHO: [101, 102]"]
# a comprehension at statement level is generated as a function of its scope
STATEMENT = """E = 0.5;
w = [for (i = [0:2]) [len([i]) + E, i + R]];
echo(w);
"""
STATEMENT_RECORDED = [
    *["WARNING: Ignoring unknown variable 'R' in file t.scad, line 2",
      "WARNING: undefined operation (number + undefined) in file t.scad, line 2"] * 3,
    "ECHO: [[1.5, undef], [1.5, undef], [1.5, undef]]",
]


# arithmetic of range loop variables runs without type tests: division and modulo by zero, -0,
# comparisons; `each` of one value (recorded the same way)
NUMBERS = """function q(n) = [for (i = [0:n]) let(a = i / (i - 2), b = i % (i - 2), c = -(i - 2) * 0) [a, b, c, a < b, -i, i == 2]];
function e(n) = [for (i = [-2:n]) each [i / 0, -i, i * 1e308 * 10]];
function w(v) = [for (x = v) each x];
echo(q(4), q(4));
echo(e(2), e(2), e(2));
echo(w([[1, 2], "ab", 3, [0:2], undef]), w([[1], [2]]), w([[]]));
v = [for (i = [0:3], j = [0:1]) let(k = i * 2 + j) if (k % 3 != 1) each [k, -k / 4]];
echo(v);
"""
_Q = "[[0, 0, 0, false, 0, false], [-1, 0, 0, true, -1, false], [inf, nan, 0, false, -2, true], " \
     "[3, 0, 0, false, -3, false], [2, 0, 0, false, -4, false]]"
_E = "[-inf, 2, -inf, -inf, 1, -inf, nan, 0, 0, inf, -1, inf, inf, -2, inf]"
NUMBERS_RECORDED = [
    f"ECHO: {_Q}, {_Q}",
    f"ECHO: {_E}, {_E}, {_E}",
    'ECHO: [1, 2, "a", "b", 3, 0, 1, 2], [1, 2], []',
    "ECHO: [0, 0, 2, -0.5, 3, -0.75, 5, -1.25, 6, -1.5]",
]


def outcome(source: str) -> list[str]:
    try:
        return list(evaluate_source(source, filename="t.scad").log)
    except ScadRuntimeError as error:
        return [*error.log, error.openscad_text, *error.trace]


def run(source: str, mode: str, monkeypatch: pytest.MonkeyPatch) -> list[str]:
    with monkeypatch.context() as m:
        if mode == "closures":
            m.setenv("SOLIDGEN_NO_CODEGEN", "1")
        else:
            m.delenv("SOLIDGEN_NO_CODEGEN", raising=False)
            m.setattr(codegen, "GENERATE_AFTER", 1 if "first" in mode else 3)
        return outcome(source)


MODES = ["closures", "generated from the first call", "generated from the third"]


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("source, recorded", [(LOOPS, LOOPS_RECORDED), (HIDDEN, HIDDEN_RECORDED),
                                              (STATEMENT, STATEMENT_RECORDED), (NUMBERS, NUMBERS_RECORDED)],
                         ids=["loops", "hidden builtins", "statement level", "numbers"])
def test_loops_as_openscad(source: str, recorded: list[str], mode: str,
                           monkeypatch: pytest.MonkeyPatch) -> None:
    assert run(source, mode, monkeypatch) == recorded


_NUMBERS = st.one_of(st.integers(-40, 40).map(str), st.floats(-50, 50).map(repr),
                     st.sampled_from(["-0", "0/0", "1/0", "-1/0", "1e12", "-2147483649", "true", "undef", '"a"']))
_VALUES = st.sampled_from(["[1, 2, 3]", "[]", '"abc"', '"\u00e9x"', "[0:2]", "undef", "5", "[[1, 2]]", "[1, [2]]"])


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(a=_NUMBERS, b=_NUMBERS, value=_VALUES, k=st.integers(0, 4))
def test_range_loops_and_literal_indexes_agree_with_the_closures(a: str, b: str, value: str, k: int,
                                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    source = (f"function s(a, b) = [for (i = [a:b]) [i, 1 / i]];\n"
              f"function t(a, b) = [for (i = [a:1:b]) [i, s(0, i)]];\n"
              f"function x(v) = [for (j = [0:1]) v[{k}]];\n"
              f"echo(s({a}, {b}), t({a}, {b}), t({b}, {a}), x({value}));\n")
    expected = run(source, "closures", monkeypatch)
    assert run(source, "generated from the first call", monkeypatch) == expected


# ------------------------------------------------------------------ operators

_FLOAT = st.one_of(st.floats(), st.sampled_from((-0.0, 0.0, 1.0, math.nan, math.inf)))
_ODD = st.sampled_from((True, "s", UNDEF, (), (1.0,), Range(0.0, 1.0, 2.0)))


def _shape(result: object) -> Any:
    """A result in a form == compares exactly: NaN and -0 by repr, undef results by their reasons."""
    if isinstance(result, ops.Undefined):
        return ("undefined", result.reason, result.logged)
    if type(result) is tuple:
        return tuple(_shape(x) for x in result)
    return repr(result) if type(result) is float else result


@st.composite
def _matrices(draw: st.DrawFn, rows: int, columns: int) -> tuple:
    """A rows x columns matrix of floats, now and then with an element or a row of another kind."""
    m = [[draw(_FLOAT) for _ in range(columns)] for _ in range(rows)]
    if rows and columns and draw(st.integers(0, 4)) == 0:
        m[draw(st.integers(0, rows - 1))][draw(st.integers(0, columns - 1))] = draw(_ODD)
    if rows and draw(st.integers(0, 6)) == 0:
        m[draw(st.integers(0, rows - 1))] = draw(st.one_of(_ODD, st.lists(_FLOAT, max_size=4)))
    return tuple(tuple(row) if isinstance(row, list) else row for row in m)


@st.composite
def _products(draw: st.DrawFn) -> tuple:
    m, k, n = draw(st.integers(1, 7)), draw(st.integers(1, 4)), draw(st.integers(0, 4))
    if draw(st.booleans()):
        k2 = k
    else:
        k2 = draw(st.integers(1, 4))  # mismatched sizes: the general path's messages
    return draw(_matrices(m, k)), draw(_matrices(k2, n))


@given(_products())
def test_matrix_products_agree_with_the_general_rule(pair: tuple) -> None:
    a, b = pair
    assert _shape(ops.APPLY["*"](a, b)) == _shape(ops._mul(a, b))


@given(_products())
def test_matrix_vector_products_agree_with_the_general_rule(pair: tuple) -> None:
    a, b = pair
    vector = tuple(row[0] if type(row) is tuple and row else row for row in b)
    assert _shape(ops.APPLY["*"](a, vector)) == _shape(ops._mul(a, vector))
    transposed = tuple(zip(*a)) if all(type(row) is tuple for row in a) else a
    assert _shape(ops.APPLY["*"](vector, transposed)) == _shape(ops._mul(vector, transposed))


@given(_products(), _FLOAT)
def test_matrix_times_number_agrees_with_the_general_rule(pair: tuple, x: float) -> None:
    a = pair[0]
    assert _shape(ops.APPLY["*"](a, x)) == _shape(ops._mul(a, x))
    assert _shape(ops.APPLY["*"](x, a)) == _shape(ops._mul(x, a))


# ------------------------------------------------------------------ builtins


@given(_FLOAT)
def test_ln_is_c_log(x: float) -> None:
    """numpy's log is C's: -inf at ±0, nan below 0 and for nan, inf at inf."""
    with np.errstate(all="ignore"):
        assert repr(_ln(x)) == repr(float(np.log(x)))


_ELEMENT = st.one_of(_FLOAT, st.booleans(), st.sampled_from(("a", "", UNDEF, Range(0.0, 1.0, 1.0))),
                     st.lists(st.one_of(_FLOAT, st.booleans()), max_size=3).map(tuple))


@given(st.lists(_ELEMENT, max_size=4))
def test_concat_agrees_with_splicing_each_vector(values: list) -> None:
    spliced = [x for v in values for x in (v if type(v) is tuple else (v,))]
    assert _shape(lists.concat_values(values)) == _shape(tuple(spliced))


_PLAIN = st.recursive(st.one_of(st.sampled_from((0.0, -0.0, 1.0, 2.0, math.nan, math.inf)), st.booleans(),
                                st.sampled_from(("a", UNDEF, Range(0.0, 1.0, 1.0), Range(5.0, 1.0, 1.0)))),
                      lambda inner: st.lists(inner, max_size=3).map(tuple), max_leaves=6)


@given(_PLAIN, st.lists(_PLAIN, max_size=6).map(tuple), st.integers(0, 2), st.integers(0, 2))
def test_search_of_a_plain_value_agrees_with_equals_row_by_row(find: Any, rows: tuple, col: int,
                                                               per_match: int) -> None:
    expected = lists._find(lambda j: lists._matches(find, rows[j], col), len(rows), per_match)
    assert lists._scan(find, rows, col, per_match) == expected
