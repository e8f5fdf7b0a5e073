"""Generated Python code per user function (solidgen.scad.codegen) against the closures and openscad.

The recorded lines are OpenSCAD 2021.01's output for the same source (`openscad -o x.echo`);
the property tests run random function bodies both ways, the closures alone
(SOLIDGEN_NO_CODEGEN=1) and with code generated from the first or second call on, and
want the same echo/warning lines, the same values and the same ERROR and TRACE lines.
"""

from __future__ import annotations

import math

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from solidgen.scad import ast, codegen
from solidgen.scad.context import MISSING, UserFunction
from solidgen.scad.evaluator import evaluate_source
from solidgen.scad.functions import TYPE_TESTS
from solidgen.scad.runtime_errors import ScadRuntimeError
from solidgen.scad.values import UNDEF, FunctionValue, Range


def outcome(source: str) -> list[str]:
    """The lines `openscad -o x.echo` would write: messages, then any ERROR and its TRACE lines."""
    try:
        return list(evaluate_source(source, filename="t.scad").log)
    except ScadRuntimeError as error:
        return [*error.log, error.openscad_text, *error.trace]


def closures_only(source: str, monkeypatch: pytest.MonkeyPatch) -> list[str]:
    with monkeypatch.context() as m:
        m.setenv("SOLIDGEN_NO_CODEGEN", "1")
        return outcome(source)


def generated(source: str, monkeypatch: pytest.MonkeyPatch, after: int = 1) -> list[str]:
    with monkeypatch.context() as m:
        m.delenv("SOLIDGEN_NO_CODEGEN", raising=False)
        m.setattr(codegen, "GENERATE_AFTER", after)
        return outcome(source)


RECORDED = {
    "comparisons_in_loops": (  # a bool, or undef with its warning; the bound's type read once per loop
        'function lt(a, v) = [for (x = v) if (x < a) x];\n'
        'function ge(a, v) = [for (x = v) x >= a ? 1 : 0];\n'
        'echo(lt(2, [1, 3, "a", [0], undef, 1.5]), lt("b", ["a", "c", 1]), lt([1], [[0], [2], 1]));\n'
        'echo(ge(2, [1, 3, "a"]), ge(undef, [1]), ge(true, [false, true]));\n',
        ["WARNING: undefined operation (string < number) in file t.scad, line 1",
         "WARNING: undefined operation (vector < number) in file t.scad, line 1",
         "WARNING: undefined operation (undefined < number) in file t.scad, line 1",
         "WARNING: undefined operation (number < string) in file t.scad, line 1",
         "WARNING: undefined operation (number < vector) in file t.scad, line 1",
         'ECHO: [1, 1.5], ["a"], [[0]]',
         "WARNING: undefined operation (string >= number) in file t.scad, line 2",
         "WARNING: undefined operation (number >= undefined) in file t.scad, line 2",
         "ECHO: [0, 1, 0], [0], [0, 1]"]),
    "indexing_in_loops": (  # lengths of parameters read once before the loop; lists, strings, others
        'function pick(v, n) = [for (i = [0:n]) v[i]];\n'
        'function pick2(v) = [for (i = [0:0.5:2]) v[i]];\n'
        'function first(v, n) = [for (i = [0:n]) v[0]];\n'
        'function neg(v) = [for (i = [-1:1]) v[i]];\n'
        'function nested(v) = [for (i = [0:1], j = [0:1]) v[i][j]];\n'
        'echo(pick([1, 2, 3], 4), pick("abc", 3), pick(undef, 1), pick(5, 1), pick([[1], 2], 1));\n'
        'echo(pick2([1, 2, 3]), pick2("abc"));\n'
        'echo(first([7], 1), first("q", 1), first([], 1), first(undef, 0));\n'
        'echo(neg([1, 2]), neg("ab"));\n'
        'echo(nested([[1, 2], [3]]), nested("ab"), nested([["xy", 2]]));\n',
        ['ECHO: [1, 2, 3, undef, undef], ["a", "b", "c", undef], [undef, undef], [undef, undef], [[1], 2]',
         'ECHO: [1, 1, 2, 2, 3], ["a", "a", "b", "b", "c"]',
         'ECHO: [7, 7], ["q", "q"], [undef, undef], [undef]',
         'ECHO: [undef, 1, 2], [undef, "a", "b"]',
         'ECHO: [1, 2, 3, undef], ["a", undef, "b", undef], ["xy", 2, undef, undef]']),
    "warnings_in_loops_and_calls": (
        'function add(a, b) = a + b;\n'
        'function twice(x) = [for (i = [0:1]) add(x, i)];\n'
        'echo([for (k = [0:2]) add(k, "s")]);\n'
        'echo(twice(1), twice([1]), twice("a"));\n',
        ["WARNING: undefined operation (number + string) in file t.scad, line 1"] * 3
        + ["ECHO: [undef, undef, undef]"]
        + ["WARNING: undefined operation (vector + number) in file t.scad, line 1"] * 2
        + ["WARNING: undefined operation (string + number) in file t.scad, line 1"] * 2
        + ["ECHO: [1, 2], [undef, undef], [undef, undef]"]),
    "recursion_and_tail_calls": (
        'function fact(n) = n <= 1 ? 1 : n * fact(n - 1);\n'
        'echo(fact(5), fact(10), fact(3));\n'
        'function count(n, acc) = n == 0 ? acc : count(n - 1, acc + 1);\n'
        'echo(count(5000, 0));\n',
        ["ECHO: 120, 3.6288e+6, 6", "ECHO: 5000"]),
    "special_variables_through_direct_calls": (
        '$q = 7;\nfunction dyn(x) = x + $q;\nfunction outer(x) = dyn(x) + dyn(x);\n'
        'echo(outer(1), outer(2), outer(3));\n',
        ["ECHO: 16, 18, 20"]),
    "indexing": (
        'function pick(v, i) = v[i] * 2 + v.y;\n'
        'echo(pick([1, 2, 3], 0), pick([1, 2, 3], 5), pick("abc", 1), pick([4, 5], -0.5));\n',
        ["WARNING: undefined operation (undefined * number) in file t.scad, line 1",
         "WARNING: undefined operation (undefined + number) in file t.scad, line 1",
         "WARNING: undefined operation (string * number) in file t.scad, line 1",
         "WARNING: undefined operation (undefined + undefined) in file t.scad, line 1",
         "ECHO: 4, undef, undef, 13"]),
    "echo_inside": (
        'function e(x) = echo("in e", x) x * 2;\necho(e(1), e(2), e(3));\n',
        ['ECHO: "in e", 1', 'ECHO: "in e", 2', 'ECHO: "in e", 3', "ECHO: 2, 4, 6"]),
    "nested_comprehension": (
        'function nest(v) = [for (a = v, b = [0:a]) if (b % 2 == 0) each [a, b] else -b];\n'
        'echo(nest([1, 2, 3]), nest([4]), nest(5));\n',
        ["ECHO: [1, 0, -1, 2, 0, -1, 2, 2, 3, 0, -1, 3, 2, -3], [4, 0, -1, 4, 2, -3, 4, 4], "
         "[5, 0, -1, 5, 2, -3, 5, 4, -5]"]),
    "statement_level_comprehension": (
        'function sq(x) = x * x;\n'
        'w = [for (i = [0:3], j = [0:i]) let (k = i * 4 + j) if (k % 3 != 1) each [sq(k), [i, j]]];\n'
        'echo(len(w), w[0], w[len(w) - 1], [for (c = "ab") str(c, $fn)]);\n',
        ["ECHO: 14, 0, [3, 3], [\"a0\", \"b0\"]"]),
    "parameter_holding_a_function": (
        'function hid(f, x) = f(x);\necho(hid(function(y) y + 1, 2));\n', ["ECHO: 3"]),
    "unknown_variable_and_builtin_warning": (
        'function u(x) = len(x) + undefined_thing;\necho(u([1]), u("ab"), u(3));\n',
        ["WARNING: Ignoring unknown variable 'undefined_thing' in file t.scad, line 1",
         "WARNING: undefined operation (number + undefined) in file t.scad, line 1",
         "WARNING: Ignoring unknown variable 'undefined_thing' in file t.scad, line 1",
         "WARNING: undefined operation (number + undefined) in file t.scad, line 1",
         "WARNING: Ignoring unknown variable 'undefined_thing' in file t.scad, line 1",
         "WARNING: len() parameter could not be converted in file t.scad, line 1",
         "WARNING: undefined operation (undefined + undefined) in file t.scad, line 1",
         "ECHO: undef, undef, undef"]),
    "calls_written_in_place": (  # h and e run in place in g, f and k; the assertion's TRACE names them
        'function h(a, b = 2) = assert(a < 5, str("big ", a)) a + b;\n'
        'function g(a) = h(a) * 2 + h(a, 1);\n'
        'function f(v) = [for (x = v) g(x)];\n'
        'echo(f([1, 2, 3]));\necho(f([1, 2, 3]));\necho(f([1, 2, 3]));\n'
        'function e(a) = echo("in e", a) a;\n'
        'function k(v) = [for (x = v) e(x) + 1];\n'
        'echo(k([1, 2]), k([3]), k([4]));\n'
        'echo(f([1, 7]));\n',
        ["ECHO: [8, 11, 14]"] * 3
        + ['ECHO: "in e", 1', 'ECHO: "in e", 2', 'ECHO: "in e", 3', 'ECHO: "in e", 4', "ECHO: [2, 3], [4], [5]",
           "ERROR: Assertion '(a < 5)' failed: \"big 7\" in file t.scad, line 1",
           "TRACE: called by 'h' in file t.scad, line 2",
           "TRACE: called by 'g' in file t.scad, line 3",
           "TRACE: called by 'f' in file t.scad, line 10",
           "TRACE: called by 'echo' in file t.scad, line 10"]),
    "calls_not_written_in_place": (  # defined in another scope than the caller, or defined twice
        'function h(a, b = 2) = a + b;\n'
        'module m() {\n    function g(v) = [for (x = v) h(x) * 2];\n    echo(g([1, 2]), g([3]), g([4]));\n}\n'
        'm();\n'
        'function h2(a) = a * 10;\n'
        'module m2() {\n    function h2(a) = a * 100;\n    function g2(v) = [for (x = v) h2(x)];\n'
        '    echo(g2([1]), g2([2]), g2([3]));\n}\n'
        'm2();\n'
        'function g3(v) = [for (x = v) h2(x)];\n'
        'echo(g3([1]), g3([2]));\n',
        ["ECHO: [6, 8], [10], [12]", "ECHO: [100], [200], [300]", "ECHO: [10], [20]"]),
    "assertion_message_a_local": (
        'function chk(x) = let(m = str("bad ", x)) assert(x < 3, m) x;\n'
        'echo(chk(1), chk(2));\n'
        'echo(chk(5));\n',
        ["ECHO: 1, 2",
         "ERROR: Assertion '(x < 3)' failed: \"bad 5\" in file t.scad, line 1",
         "TRACE: called by 'chk' in file t.scad, line 3",
         "TRACE: called by 'echo' in file t.scad, line 3"]),
    "assertion_trace": (
        'function deep(n) = n == 0 ? 0 : 1 + deep(n - 1);\n'
        'echo(deep(10), deep(100), deep(1000));\n'
        'function chk(x) = assert(x < 3, "too big") x;\n'
        'function wrap(x) = chk(x) + 1;\n'
        'echo(wrap(1), wrap(2));\n'
        'echo(wrap(5));\n',
        ["ECHO: 10, 100, 1000", "ECHO: 2, 3",
         "ERROR: Assertion '(x < 3)' failed: \"too big\" in file t.scad, line 3",
         "TRACE: called by 'chk' in file t.scad, line 4",
         "TRACE: called by 'wrap' in file t.scad, line 6",
         "TRACE: called by 'echo' in file t.scad, line 6"]),
}


@pytest.mark.parametrize("name", sorted(RECORDED))
@pytest.mark.parametrize("after", [1, 2, 3])
def test_generated_code_matches_openscad(name: str, after: int, monkeypatch: pytest.MonkeyPatch) -> None:
    source, expected = RECORDED[name]
    assert generated(source, monkeypatch, after) == expected
    assert closures_only(source, monkeypatch) == expected


def test_recursion_limit_error_and_trace_are_the_closures(monkeypatch: pytest.MonkeyPatch) -> None:
    source = "function down(n) = n == 0 ? 0 : 1 + down(n - 1);\necho(down(2));\necho(down(20000));\n"
    expected = closures_only(source, monkeypatch)
    assert expected[0] == "ECHO: 2"
    assert expected[1] == "ERROR: Recursion detected calling function 'down' in file t.scad, line 1"
    assert expected[2:] == ["TRACE: called by 'down' in file t.scad, line 1"] * 5
    assert generated(source, monkeypatch) == expected


@pytest.mark.slow
def test_tail_loop_limit_is_the_closures(monkeypatch: pytest.MonkeyPatch) -> None:
    source = "function spin(n) = spin(n + 1);\necho(spin(0));\n"
    expected = closures_only(source, monkeypatch)
    assert expected == ["ERROR: Recursion detected calling function 'spin' in file t.scad, line 1",
                        "TRACE: called by 'spin' in file t.scad, line 2",
                        "TRACE: called by 'echo' in file t.scad, line 2"]
    assert generated(source, monkeypatch, after=2) == expected


def _definition_generated(source: str, name: str, monkeypatch: pytest.MonkeyPatch) -> bool:
    """Whether user function `name` got generated code when `source` ran (code from the first call)."""
    made: dict[str, object] = {}
    original = codegen.Generator.instance

    def spy(self: codegen.Generator, fn: UserFunction) -> object:
        result = original(self, fn)
        made[fn.definition.name] = result
        return result

    with monkeypatch.context() as m:
        m.delenv("SOLIDGEN_NO_CODEGEN", raising=False)
        m.setattr(codegen, "GENERATE_AFTER", 1)
        m.setattr(codegen.Generator, "instance", spy)
        outcome(source)
    return made.get(name) not in (None, MISSING)


def test_which_bodies_are_generated(monkeypatch: pytest.MonkeyPatch) -> None:
    assert _definition_generated("function f(x) = [for (i = [0:x]) let(y = i * i) y];\necho(f(3));", "f",
                                 monkeypatch)
    # a function literal would capture a scope of the locals: left to the closures
    assert not _definition_generated("function f(x) = function(y) x + y;\necho(f(3)(1));", "f", monkeypatch)
    assert not _definition_generated("function f($x) = $x;\necho(f(3));", "f", monkeypatch)
    assert not _definition_generated("function f(x, n = 0) = x > 0 ? f(x = x - 1) : n;\necho(f(3));", "f",
                                     monkeypatch)
    # a tail call may leave out parameters with defaults: the loop gives them their defaults
    assert _definition_generated("function f(x, n = 0) = x > 0 ? f(x - 1) : n;\necho(f(3));", "f", monkeypatch)
    # an assert whose message is a local already evaluated has nothing to run for the message
    assert _definition_generated('function f(x) = let(m = str("bad ", x)) assert(x < 3, m) x;\necho(f(1));', "f",
                                 monkeypatch)
    # a call naming an argument before positional ones, or naming one given by position, is the
    # closures' to bind; the body around it is generated
    for call in ("p(b = echo(1) x, echo(2) x)", "p(echo(1) x, a = echo(2) x)"):
        assert _definition_generated(f"function p(a, b) = [a, b];\nfunction f(x) = {call};\necho(f(3));", "f",
                                     monkeypatch)


def _written_in_place(source: str, monkeypatch: pytest.MonkeyPatch) -> set[tuple[str, str]]:
    """The (caller, callee) pairs whose callee's body was written in place when `source` ran."""
    pairs: set[tuple[str, str]] = set()
    original = codegen._Writer.inline

    def spy(self: codegen._Writer, e, env, depth, definition, result) -> None:  # type: ignore[no-untyped-def]
        pairs.add((self.definition.name if self.definition else "", definition.name))
        original(self, e, env, depth, definition, result)

    with monkeypatch.context() as m:
        m.delenv("SOLIDGEN_NO_CODEGEN", raising=False)
        m.setattr(codegen, "GENERATE_AFTER", 1)
        m.setattr(codegen._Writer, "inline", spy)
        outcome(source)
    return pairs


def test_which_calls_are_written_in_place(monkeypatch: pytest.MonkeyPatch) -> None:
    source = ("function nan(x) = x != x;\nfunction fin(x) = is_num(x) && !nan(0 * x);\n"
              "function vec(v) = [for (x = v) if (!fin(x)) 0] == [];\n"
              "function fact(n) = n <= 1 ? 1 : n * fact(n - 1);\nfunction twice(n) = fact(n) * 2;\n"
              "function sum(v) = [for (x = v) x];\nfunction use_sum(v) = sum(v);\n"
              "E = 1;\nfunction near(a, eps = E) = a < eps;\nfunction use_near(a) = near(a);\n"
              "echo(vec([1, 2]), twice(3), use_sum([1]), use_near(0));\n")
    pairs = _written_in_place(source, monkeypatch)
    assert ("vec", "fin") in pairs and ("vec", "nan") in pairs  # one inside another
    assert ("twice", "fact") in pairs and ("fact", "fact") not in pairs  # not into itself
    assert ("use_sum", "sum") not in pairs  # a loop
    assert ("use_near", "near") not in pairs  # a default that reads a variable


@pytest.mark.parametrize("name", sorted(codegen._TYPE_TESTS))
def test_written_type_tests_are_the_builtins(name: str) -> None:
    values = [0.0, -0.0, 1.5, math.nan, math.inf, True, False, "", "a", (), (1.0,), UNDEF, Range(0.0, 1.0, 2.0),
              FunctionValue((), ast.Number(1.0), None)]
    for v in values:
        written = eval(codegen._TYPE_TESTS[name].format(v="v"), {"_UNDEF": UNDEF, "v": v})  # noqa: S307
        assert written is TYPE_TESTS[name](v), (name, v)


# ---------------------------------------------------------------- random bodies, both ways

_PARAMS = ("a", "b")
_LEAVES = st.sampled_from(("a", "b", "a", "b", "v", "s", "undefined_name", "$fn", "PI", "0", "1", "-1", "2",
                           "0.5", "1e308", "(0/0)", '"ab"', '""', "undef", "true", "false", "[]", "[1, 2, 3]",
                           "[[1, 2], [3, 4]]", "[0 : 3]", "[2 : -1 : 0]"))
_OPS = ("+", "-", "*", "/", "%", "^", "<", ">", "<=", ">=", "==", "!=", "&&", "||")
_BUILTINS = ("len", "str", "concat", "max", "abs", "floor", "is_num", "norm", "sin", "is_undef", "cross",
             "search", "min")


def _bodies(calls: tuple[str, ...]) -> st.SearchStrategy[str]:
    """Expressions over parameters a and b that may call the user functions `calls` (arity 2)."""
    def extend(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
        args = st.lists(inner, min_size=0, max_size=3).map(", ".join)
        options = [
            st.tuples(inner, st.sampled_from(_OPS), inner).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
            st.tuples(st.sampled_from(("-", "!", "+")), inner).map(lambda t: f"{t[0]}{t[1]}"),
            st.tuples(inner, inner, inner).map(lambda t: f"({t[0]} ? {t[1]} : {t[2]})"),
            st.tuples(inner, inner).map(lambda t: f"({t[0]})[{t[1]}]"),
            st.tuples(inner, st.sampled_from(("x", "y", "z", "begin"))).map(lambda t: f"({t[0]}).{t[1]}"),
            st.lists(inner, max_size=3).map(lambda xs: f"[{', '.join(xs)}]"),
            st.tuples(inner, inner).map(lambda t: f"[{t[0]} : {t[1]}]"),
            st.tuples(st.sampled_from(_BUILTINS), args).map(lambda t: f"{t[0]}({t[1]})"),
            st.tuples(st.sampled_from(_PARAMS), inner, inner).map(lambda t: f"(let ({t[0]} = {t[1]}) {t[2]})"),
            st.tuples(inner, inner, inner).map(lambda t: f"(let (x = {t[0]}, y = x) [{t[1]}, y, {t[2]}])"),
            st.tuples(inner, inner).map(lambda t: f"[for (i = {t[0]}) {t[1]}]"),
            st.tuples(inner, inner, inner).map(lambda t: f"[for (i = {t[0]}) if ({t[1]}) {t[2]} else i]"),
            st.tuples(inner, inner).map(lambda t: f"[for (i = {t[0]}, a = [0 : 1]) let (c = i) each {t[1]}]"),
            st.tuples(inner, inner).map(lambda t: f"[for (j = 0; j < 2; j = j + 1) {t[0]}, {t[1]}]"),
            st.tuples(inner, inner).map(lambda t: f"(echo(a, {t[0]}) {t[1]})"),
            st.tuples(inner, inner).map(lambda t: f"(assert({t[0]} != 7) {t[1]})"),
            st.tuples(inner, inner, inner).map(lambda t: f"(assert({t[0]}, {t[1]}) {t[2]})"),
            st.tuples(inner).map(lambda t: f"is_undef(a) ? {t[0]} : a"),
        ]
        if calls:
            options.append(st.tuples(st.sampled_from(calls), inner, inner)
                           .map(lambda t: f"{t[0]}({t[1]}, {t[2]})"))
            options.append(st.tuples(st.sampled_from(calls), inner).map(lambda t: f"{t[0]}({t[1]})"))
            options.append(st.tuples(st.sampled_from(calls), inner).map(lambda t: f"{t[0]}(b = {t[1]})"))
        return st.one_of(options)
    return st.recursive(_LEAVES, extend, max_leaves=8)


@st.composite
def programs(draw) -> str:
    """Three functions (h calls nothing, g may call h, f may call both), a tail-recursive one whose
    tail call leaves a parameter to its default, and one whose defaults are not constants."""
    h = draw(_bodies(()))
    g = draw(_bodies(("h",)))
    f = draw(_bodies(("g", "h")))
    step = draw(_bodies(("g", "h")))
    d = draw(_bodies(("g", "h")))
    calls = draw(st.lists(st.sampled_from(("1, 2", "[1, 2], \"x\"", "-1, undef", "\"abc\", 0", "[0:2], [3]", "1")),
                          min_size=2, max_size=4))
    echoes = "\n".join(f"echo(f({args}), g({args}), r(3, [{args}]), d({args}), d(c = 1, a = [{args}]));"
                       for args in calls)
    # the same body once more as a list comprehension at the top level (generated as an expression)
    top = f"echo([for (a = [1, [2], \"c\", undef]) let (b = a) {f}]);"
    return (f'v = [1, 2, 3]; s = "ab";\nfunction h(a, b) = {h};\nfunction g(a, b = 2) = {g};\n'
            f"function f(a, b) = {f};\nfunction r(n, a, k = $fn) = n <= 0 ? [a, k] : r(n - 1, {step});\n"
            f"function d(a, b = v, c = len(s) + $fn) = [c, {d}];\n{echoes}\n{top}\n")


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(source=programs(), after=st.sampled_from((1, 2)))
def test_generated_code_agrees_with_the_closures(source: str, after: int) -> None:
    with pytest.MonkeyPatch.context() as monkeypatch:
        assert generated(source, monkeypatch, after) == closures_only(source, monkeypatch)
