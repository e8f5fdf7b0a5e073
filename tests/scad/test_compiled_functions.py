"""The compiled evaluator (solidgen.scad.compiled): name resolution, binding, tail calls, fast paths.

Expected lines are OpenSCAD 2021.01's output for the same source (run by hand with
`openscad -o x.echo`); the vector and random fast paths are checked against the
element-by-element implementations they stand in for.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solidgen.scad import operators as ops
from solidgen.scad.context import LocalScope, Scope
from solidgen.scad.evaluator import evaluate_source
from solidgen.scad.functions_random import MT19937
from solidgen.scad.runtime_errors import ScadRuntimeError


def _log(source: str) -> list[str]:
    return list(evaluate_source(source).log)


def test_parameter_holding_a_literal_hides_the_function_of_its_name() -> None:
    assert _log("function f(x) = x*2; function g(f) = f(3); echo(g(function(y) y+1));") == ["ECHO: 4"]


def test_assigned_literal_named_like_a_builtin_is_called() -> None:
    assert _log("len = function(x) 42; echo(len([1,2]));") == ["ECHO: 42"]


def test_let_bound_literal_hides_a_user_function() -> None:
    assert _log("function h() = 1; echo(let(h = function() 2) h());") == ["ECHO: 2"]


def test_named_argument_without_parameter_lands_in_the_frame() -> None:
    log = _log("function fa(a) = hh(); function hh() = 1; echo(fa(a=1, hh=function() 2));")
    assert log == ["WARNING: variable hh not specified as parameter in file <string>, line 1", "ECHO: 2"]


def test_special_variables_are_dynamic_through_compiled_calls() -> None:
    source = "$x = 3; function fx() = $x; function gx() = let($x = 5) fx(); echo(fx(), gx());"
    assert _log(source) == ["ECHO: 3, 5"]


def test_special_variable_passed_as_named_argument() -> None:
    source = "function e() = $q; module w() { echo(e()); } $q = 1; w($q = 2); echo(e());"
    assert _log(source) == ["ECHO: 2", "ECHO: 1"]


def test_function_literals_made_in_a_loop_share_its_variable() -> None:
    # OpenSCAD 2021.01 sets one loop scope anew each iteration: every literal sees the last value
    assert _log("fs = [for (i = [0:2]) function() i]; echo([for (q = fs) q()]);") == ["ECHO: [2, 2, 2]"]


def test_literal_captures_its_let_scope() -> None:
    assert _log("adders = let(k = 10) [function(x) x + k]; k = 1; echo(adders[0](5));") == ["ECHO: 15"]


def test_deep_tail_recursion_runs_as_a_loop() -> None:
    source = "function cnt(n, acc=0) = n == 0 ? acc : cnt(n - 1, acc + 1); echo(cnt(100000));"
    assert _log(source) == ["ECHO: 100000"]


def test_tail_call_through_let_assert_and_echo() -> None:
    source = 'function tl(n) = n <= 0 ? "done" : let(m = n - 1) assert(m >= 0) echo(m) tl(m); echo(tl(2));'
    assert _log(source) == ["ECHO: 1", "ECHO: 0", 'ECHO: "done"']


def test_tail_call_arguments_warn_once_per_call_site() -> None:
    log = _log("function tw(n) = n <= 0 ? 0 : tw(n - 1, 7); echo(tw(3));")
    assert log == ["WARNING: Too many unnamed arguments supplied in file <string>, line 1", "ECHO: 0"]


def test_non_tail_recursion_stops_with_openscads_error() -> None:
    with pytest.raises(ScadRuntimeError, match="Recursion detected calling function 'r'"):
        evaluate_source("function r(n) = n == 0 ? 0 : 1 + r(n - 1); echo(r(8596));")  # openscad's limit


def test_defaults_and_extra_arguments() -> None:
    log = _log("function d(a, b = 2) = a + b; function one(a) = a; echo(d(3), d(3, 1), one(1, 2));")
    assert log == ["WARNING: Too many unnamed arguments supplied in file <string>, line 1", "ECHO: 5, 4, 1"]


def test_unknown_variable_warns_once_per_evaluation() -> None:
    log = _log("function u() = nope; echo(u(), u());")
    assert log == ["WARNING: Ignoring unknown variable 'nope' in file <string>, line 1"] * 2 + ["ECHO: undef, undef"]


def test_comprehension_forms() -> None:
    source = ('echo([for (i = [0:4]) if (i % 2) i else -i]);'
              'echo([each [1,2], each "ab", for (i=[0:1]) let(j=i*2) j]);'
              'echo([for (i = 0, s = 0; i < 4; i = i + 1, s = s + i) s]);'
              'echo([for (i = [1, 2], j = [10, 20]) i * j]);')
    assert _log(source) == ["ECHO: [0, 1, -2, 3, -4]", 'ECHO: [1, 2, "a", "b", 0, 2]', "ECHO: [0, 1, 3, 6]",
                            "ECHO: [10, 20, 20, 40]"]


def test_vector_arithmetic_fast_paths_and_their_fallbacks() -> None:
    log = _log("echo([1,2,3] + [4,5,6], [[1,2],[3,4]] * [5,6], [5,6] * [[1,2],[3,4]], "
               "[[1,2],[3,4]] * [[5,6],[7,8]], 2 * [1,[2,3]], [1,2,3]/2, -[1,2]);"
               'echo([1,"a"] + [2,3], [[1,2],[3]] * [1,2]);')
    assert log == ["ECHO: [5, 7, 9], [17, 39], [23, 34], [[19, 22], [43, 50]], [2, [4, 6]], [0.5, 1, 1.5], [-1, -2]",
                   "WARNING: Matrix must be rectangular. Problem at row 1 in file <string>, line 1",
                   "ECHO: [3, undef], undef"]


def test_builtin_one_argument_fast_paths_keep_their_warnings() -> None:
    log = _log('echo(sqrt(16), sqrt("x"), len([1, 2]), len(3), is_num(0/0), is_list([]), abs(-2));')
    assert log == ["WARNING: sqrt() parameter could not be converted in file <string>, line 1",
                   "WARNING: len() parameter could not be converted in file <string>, line 1",
                   "ECHO: 4, undef, 2, undef, false, true, 2"]


def test_indexing_truncates_toward_zero() -> None:
    log = _log('echo([][-0.5], [1,2][-0.5], "ab"[-0.9], [1][0.99], [1][-1], [1][1], [1][0/0], [1][1/0]);')
    assert log == ['ECHO: undef, 1, "a", 1, undef, undef, undef, undef']


def test_local_scope_resolves_functions_from_its_home() -> None:
    top = Scope()
    frame = LocalScope(LocalScope(top, {}), {"x": 1.0})
    assert frame.home is top
    with pytest.raises(AttributeError):
        frame.functions = {}  # a LocalScope never holds definitions


_floats = st.floats(allow_nan=False, allow_infinity=False, width=64, min_value=-1e6, max_value=1e6)


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 4), m=st.integers(1, 4), data=st.data())
def test_matrix_products_equal_the_element_by_element_rules(n: int, m: int, data: st.DataObject) -> None:
    a = tuple(tuple(data.draw(_floats) for _ in range(m)) for _ in range(n))
    b = tuple(tuple(data.draw(_floats) for _ in range(n)) for _ in range(m))
    v = tuple(data.draw(_floats) for _ in range(m))
    w = tuple(data.draw(_floats) for _ in range(n))
    k = data.draw(_floats)
    ragged = (w, *a)  # rows n and m wide
    tall = (*a, *a, v)  # more rows than columns: a list of points
    square = tuple(tuple(data.draw(_floats) for _ in range(m)) for _ in range(m))
    for left, right in [(a, v), (w, a), (a, b), (v, v), (k, a), (a, k), (v, k), (k, ragged), (ragged, k),
                        (tall, square), (tall, b)]:
        assert ops.APPLY["*"](left, right) == ops._mul(left, right)
    assert ops.APPLY["+"](v, v) == ops._add_sub("+", v, v)
    assert ops.APPLY["-"](w, w[::-1]) == ops._add_sub("-", w, w[::-1])
    if k != 0:
        assert ops.APPLY["/"](v, k) == ops._div(v, k)


@pytest.mark.parametrize("seed", [0, 49, 2132, 2**32 - 1])
def test_bulk_rands_equal_one_by_one(seed: int) -> None:
    one, bulk = MT19937(seed), MT19937(seed)
    for n in (700, 3, 1300):
        assert tuple(one.uniform(-2.5, 7.0) for _ in range(n)) == bulk.uniforms(-2.5, 7.0, n)
    assert one.next_u32() == bulk.next_u32()
    assert all(0.0 <= x < 1.0 for x in bulk.uniforms(0.0, 1.0, 100)) and not math.isnan(bulk.canonical())


def test_ranges_of_a_million_elements_are_refused_as_openscad_refuses_them():
    # recorded with openscad 2021.01 (-o x.echo): 999,999 elements are iterated, 1,000,000 are not
    source = ("echo(len([for (i=[0:999998]) i]));\n"
              "echo(len([for (i=[0:999999]) i]));\n"
              "for (i=[0:2:2000000]) if (i == 0) echo(\"loop\");\n"
              "echo(len([0:5]), [0:999999][2]);\n")
    assert evaluate_source(source, filename="r.scad").log == [
        "ECHO: 999999",
        "WARNING: Bad range parameter in for statement: too many elements (1000000) in file r.scad, line 2",
        "ECHO: 0",
        "WARNING: Bad range parameter in for statement: too many elements (1000001) in file r.scad, line 3",
        "WARNING: len() parameter could not be converted in file r.scad, line 4",
        "ECHO: undef, 999999",
    ]


def test_parameter_defaults_are_evaluated_in_the_defining_scope():
    # recorded with openscad 2021.01: a default sees the definition's scope, not the other parameters
    # nor the caller's $ variables
    source = ("a = 10;\nfunction d(a, b = a*2) = b;\necho(d(3));\n"
              "module m(x, y = x + 1) echo(y);\nx = 100;\nm(1);\n"
              "function g(n, k = n) = k;\necho(g(5));\n"
              "function h(p, q = $fn) = q;\necho(h(1), h(1, $fn = 7));\n")
    assert evaluate_source(source, filename="d.scad").log == [
        "ECHO: 20",
        "ECHO: 101",
        "WARNING: Ignoring unknown variable 'n' in file d.scad, line 7",
        "ECHO: undef",
        "ECHO: 0, 0",
    ]
