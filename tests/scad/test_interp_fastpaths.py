"""The interpreter's fast paths give what the general paths (and openscad 2021.01) give.

Generated code now calls user functions directly with defaults left out and named
arguments, and checks assert() conditions itself; numbers print, vectors compare,
ranges expand and min/max pick through shortcuts. Each is compared here with the
openscad binary's recorded output or with the general rule it shortcuts.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from solidgen.csg.dump import number, number_by_decimal
from solidgen.scad import codegen
from solidgen.scad import operators as ops
from solidgen.scad.evaluator import Evaluator, evaluate_source
from solidgen.scad.functions import FUNCTIONS, Call
from solidgen.scad.loader import Loader
from solidgen.scad.runtime_errors import ScadRuntimeError
from solidgen.scad.values import Range, range_count

# recorded with `openscad -o t.echo t.scad` (OpenSCAD 2021.01)
SOURCE = """v = [1, 2, 3]; s = "ab";
function d(a, b = v, c = len(s) + $fn, e) = [a, b, c, e];
function u(x) = [d(x), d(x, c = x), d(c = x, a = 2), d(x, x, e = 1, c = 2), d(x, q = 1), d(x, c = 1, c = 2), \
d(x, $fn = 4), d(1, 2, 3, 4, 5)];
function r(n, acc = 0, k = $fn) = n <= 0 ? [acc, k] : r(n - 1, acc + n);
function big(n) = assert(n < 3, str("too big: ", n)) n;
echo(u(1)); echo(u(2)); echo(u(3)); echo(u(4));
echo(r(3), r(4, 1), r(n = 5), r(2, k = 7));
echo([for (i = [0:3]) big(i % 3)]);
echo(max([3, 1, 0/0]), min([0/0, 1]), [1, 0/0] == [1, 0/0], str(0.5, 1e6, 123456.5, -0, 1e-5, [1/3]));
echo(big(5));
"""
_CALL_WARNINGS = ["WARNING: variable q not specified as parameter in file t.scad, line 3",
                  "WARNING: argument c supplied more than once in file t.scad, line 3",
                  "WARNING: Too many unnamed arguments supplied in file t.scad, line 3"]
RECORDED = [
    *_CALL_WARNINGS,
    "ECHO: [[1, [1, 2, 3], 2, undef], [1, [1, 2, 3], 1, undef], [2, [1, 2, 3], 1, undef], [1, 1, 2, 1], "
    "[1, [1, 2, 3], 2, undef], [1, [1, 2, 3], 2, undef], [1, [1, 2, 3], 2, undef], [1, 2, 3, 4]]",
    *_CALL_WARNINGS,
    "ECHO: [[2, [1, 2, 3], 2, undef], [2, [1, 2, 3], 2, undef], [2, [1, 2, 3], 2, undef], [2, 2, 2, 1], "
    "[2, [1, 2, 3], 2, undef], [2, [1, 2, 3], 2, undef], [2, [1, 2, 3], 2, undef], [1, 2, 3, 4]]",
    *_CALL_WARNINGS,
    "ECHO: [[3, [1, 2, 3], 2, undef], [3, [1, 2, 3], 3, undef], [2, [1, 2, 3], 3, undef], [3, 3, 2, 1], "
    "[3, [1, 2, 3], 2, undef], [3, [1, 2, 3], 2, undef], [3, [1, 2, 3], 2, undef], [1, 2, 3, 4]]",
    *_CALL_WARNINGS,
    "ECHO: [[4, [1, 2, 3], 2, undef], [4, [1, 2, 3], 4, undef], [2, [1, 2, 3], 4, undef], [4, 4, 2, 1], "
    "[4, [1, 2, 3], 2, undef], [4, [1, 2, 3], 2, undef], [4, [1, 2, 3], 2, undef], [1, 2, 3, 4]]",
    "ECHO: [6, 0], [11, 0], [15, 0], [3, 0]",
    "ECHO: [0, 1, 2, 0]",
    'ECHO: 3, nan, false, "0.51e+612345700.00001[0.333333]"',
    "ERROR: Assertion '(n < 3)' failed: \"too big: 5\" in file t.scad, line 5",
    "TRACE: called by 'big' in file t.scad, line 10",
    "TRACE: called by 'echo' in file t.scad, line 10",
]


def outcome(source: str) -> list[str]:
    try:
        return list(evaluate_source(source, filename="t.scad").log)
    except ScadRuntimeError as error:
        return [*error.log, error.openscad_text, *error.trace]


@pytest.mark.parametrize("mode", ["closures", "generated from the first call", "generated from the third"])
def test_defaults_named_arguments_and_asserts_as_openscad(mode: str, monkeypatch: pytest.MonkeyPatch) -> None:
    if mode == "closures":
        monkeypatch.setenv("SOLIDGEN_NO_CODEGEN", "1")
    else:
        monkeypatch.delenv("SOLIDGEN_NO_CODEGEN", raising=False)
        monkeypatch.setattr(codegen, "GENERATE_AFTER", 1 if "first" in mode else 3)
    assert outcome(SOURCE) == RECORDED


_SHORT = st.builds(lambda n, places: round(n / 10 ** places, places), st.integers(-10**8, 10**8), st.integers(0, 7))


@given(st.one_of(st.floats(), _SHORT, st.integers(-2 * 10**6, 2 * 10**6).map(float),
                 st.integers(-10**7, 10**7).map(lambda n: n / 2)))
def test_number_shortcuts_agree_with_the_decimal_rule(x: float) -> None:
    assert number(x) == number_by_decimal(x)


_ELEMENTS = st.one_of(st.floats(), st.sampled_from((0.0, 1.0, math.nan)), st.booleans())


@given(st.lists(_ELEMENTS, max_size=8), st.lists(_ELEMENTS, max_size=8))  # both sides of the loop's length
def test_vector_equality_shortcut_is_elementwise_equality(a: list, b: list) -> None:
    elementwise = len(a) == len(b) and all(ops.equals(x, y) for x, y in zip(a, b))
    assert ops.equals(tuple(a), tuple(b)) is elementwise
    assert ops.equals(tuple(a), tuple(a)) is (not any(type(x) is float and math.isnan(x) for x in a))


@given(st.integers(-50, 50), st.integers(-50, 60), st.sampled_from((-0.0, 0.0)))
def test_whole_number_ranges_expand_as_begin_plus_i_steps(start: int, end: int, zero: float) -> None:
    r = Range(float(start) if start else zero, 1.0, float(end))
    expected = [r.start + i * r.step if i else r.start for i in range(range_count(r))]
    values = Evaluator(Loader(), None, {}, False, main_file="t.scad").range_values(r, ("t.scad", 1, 1))
    assert values == expected
    assert [math.copysign(1.0, v) for v in values] == [math.copysign(1.0, v) for v in expected]


@given(st.lists(st.one_of(st.floats(), st.sampled_from((math.nan, -0.0, 0.0, 1.0))), min_size=1, max_size=6))
def test_min_max_of_numbers_keep_the_first_best_as_the_loop_does(values: list[float]) -> None:
    for name, better in (("min", lambda a, b: a < b), ("max", lambda a, b: b < a)):
        best = values[0]
        for v in values[1:]:
            if better(v, best):
                best = v
        got = FUNCTIONS[name](Call([tuple(values)]))
        assert got is best or (got == best and math.copysign(1.0, got) == math.copysign(1.0, best))


# recorded with openscad 2021.01: `== []` as generated code tests it, cross()'s checks
EMPTY_AND_CROSS = (
    'function e(x) = [x == [], [] == x, x != [], [] != [], x == [[]]];\n'
    'echo(e([]), e(0), e(""), e([1]), e(undef), e([[]]));echo(e([]), e(0), e(""), e([1]), e(undef), e([[]]));\n'
    'echo(cross([1,2,3],[4,5,6]), cross([1,2],[3,4]), cross([1,0/0,3],[1,2,3]), cross([1,1/0,3],[1,2,3]), '
    'cross([1,"a",3],[1,2,3]));\n')
_E = ("ECHO: [true, true, false, false, false], [false, false, true, false, false], [false, false, true, false, false], "
      "[false, false, true, false, false], [false, false, true, false, false], [false, false, true, false, true]")
EMPTY_AND_CROSS_RECORDED = [
    _E, _E,
    "WARNING: Invalid value (NaN) in parameter vector for cross() in file t.scad, line 3",
    "WARNING: Invalid value (INF) in parameter vector for cross() in file t.scad, line 3",
    "WARNING: Invalid value in parameter vector for cross() in file t.scad, line 3",
    "ECHO: [-3, 6, -3], -2, undef, undef, undef",
]


@pytest.mark.parametrize("after", [1, 3])
def test_empty_vector_equality_and_cross_as_openscad(after: int, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("SOLIDGEN_NO_CODEGEN", raising=False)
    monkeypatch.setattr(codegen, "GENERATE_AFTER", after)
    assert outcome(EMPTY_AND_CROSS) == EMPTY_AND_CROSS_RECORDED


_PRODUCT_TERMS = st.one_of(st.floats(), st.sampled_from((0.0, -0.0, 1.0, -1.0, math.inf, math.nan)))


@given(st.integers(1, 6).flatmap(lambda n: st.tuples(*[st.lists(_PRODUCT_TERMS, min_size=n, max_size=n)] * 3)))
def test_dot_products_add_left_to_right_from_zero(vectors: tuple) -> None:
    # the written-out 2, 3 and 4 wide products against the rule: from 0.0, left to right (-0.0 sums to 0)
    a, b, v = map(tuple, vectors)

    def rule(x: tuple, y: tuple) -> str:
        total = 0.0
        for p, q in zip(x, y):
            total += p * q
        return repr(total)

    assert repr(ops.dot(a, v)) == rule(a, v)
    assert [repr(x) for x in ops._dots((a, b), v)] == [rule(a, v), rule(b, v)]
    assert [repr(x) for x in ops._dots(iter((b,)), a)] == [rule(b, a)]
