"""assert() as openscad 2021.01 runs it (every expected text below is what the binary printed for the
same file): its arguments matched to (condition, message) first, with the matching's warnings; then
both evaluated, in that order, the message whether the condition holds or not, a surplus or unknown
argument never; then the condition tested. A message that cannot warn or echo (a literal, `str()` of
variables that are there) is evaluated only on failure, which cannot show; one naming a missing
variable, or calling a `str` of the user's, is evaluated every time."""

from __future__ import annotations

import pytest

CASES = {
    'matching': (
        'assert(message = echo("m1") "x", condition = echo("c1") true);\n'
        'assert(echo("c2") true, echo("m2") "y", echo("extra2") 3);\n'
        'assert(echo("c3") true, zz = echo("zz3") 1);\n'
        'assert(echo("c4") true, condition = echo("c4b") true);\n'
        'assert();\n'
        'a = assert(message = echo("m5") "x", condition = echo("c5") true) 5;\n'
        'b = assert(echo("c6") true, echo("m6") "y", echo("extra6") 3) 6;\n'
        'c = assert(echo("c7") true, zz = echo("zz7") 1) 7;\n'
        'function f(x) = assert(echo("fc") x > 0, echo("fm") "neg") x;\n'
        'd = [for (i = [1:4]) f(i)];\n'
        'echo(a, b, c, d);\n',
        'ECHO: "c5"\n'
        'ECHO: "m5"\n'
        'WARNING: Too many unnamed arguments supplied in file matching.scad, line 7\n'
        'ECHO: "c6"\n'
        'ECHO: "m6"\n'
        'WARNING: variable zz not specified as parameter in file matching.scad, line 8\n'
        'ECHO: "c7"\n'
        'ECHO: "fc"\n'
        'ECHO: "fm"\n'
        'ECHO: "fc"\n'
        'ECHO: "fm"\n'
        'ECHO: "fc"\n'
        'ECHO: "fm"\n'
        'ECHO: "fc"\n'
        'ECHO: "fm"\n'
        'ECHO: "c1"\n'
        'ECHO: "m1"\n'
        'WARNING: Too many unnamed arguments supplied in file matching.scad, line 2\n'
        'ECHO: "c2"\n'
        'ECHO: "m2"\n'
        'WARNING: variable zz not specified as parameter in file matching.scad, line 3\n'
        'ECHO: "c3"\n'
        'WARNING: argument condition supplied more than once in file matching.scad, line 4\n'
        'ECHO: "c4b"\n'
        "WARNING: Ignoring unknown variable 'condition' in file matching.scad, line 5\n"
        'ERROR: Assertion failed in file matching.scad, line 5\n'
        "TRACE: called by 'assert' in file matching.scad, line 5\n"),
    'messages': (
        'function f(x, v) = assert(x > 0, str("bad x ", x, " in ", v)) x;\n'
        'function g(x) = assert(x > 0, str("bad ", nope)) x;\n'
        'function h(x) = assert(x > 0, nope2) x;\n'
        'function k(x) = assert(x > 0, [x, str(x), "s", undef_vec]) x;\n'
        'function m(x) = assert(x > 0, str("m", -1, [1, 2])) x;\n'
        'w = 3;\n'
        'function n(x) = assert(x > 0, str("n", w)) x;\n'
        'echo([for (i = [1:4]) f(i, [i])]);\n'
        'echo([for (i = [1:4]) g(i)]);\n'
        'echo([for (i = [1:4]) h(i)]);\n'
        'echo([for (i = [1:4]) k(i)]);\n'
        'echo([for (i = [1:4]) m(i)]);\n'
        'echo([for (i = [1:4]) n(i)]);\n'
        'module mm(x) { assert(x > 0, str("mod ", x, nope3)); }\n'
        'mm(1); mm(2);\n'
        'assert(true, str("top ", nope4));\n'
        'echo(f(-1, 2));\n',
        'ECHO: [1, 2, 3, 4]\n'
        "WARNING: Ignoring unknown variable 'nope' in file messages.scad, line 2\n"
        "WARNING: Ignoring unknown variable 'nope' in file messages.scad, line 2\n"
        "WARNING: Ignoring unknown variable 'nope' in file messages.scad, line 2\n"
        "WARNING: Ignoring unknown variable 'nope' in file messages.scad, line 2\n"
        'ECHO: [1, 2, 3, 4]\n'
        "WARNING: Ignoring unknown variable 'nope2' in file messages.scad, line 3\n"
        "WARNING: Ignoring unknown variable 'nope2' in file messages.scad, line 3\n"
        "WARNING: Ignoring unknown variable 'nope2' in file messages.scad, line 3\n"
        "WARNING: Ignoring unknown variable 'nope2' in file messages.scad, line 3\n"
        'ECHO: [1, 2, 3, 4]\n'
        "WARNING: Ignoring unknown variable 'undef_vec' in file messages.scad, line 4\n"
        "WARNING: Ignoring unknown variable 'undef_vec' in file messages.scad, line 4\n"
        "WARNING: Ignoring unknown variable 'undef_vec' in file messages.scad, line 4\n"
        "WARNING: Ignoring unknown variable 'undef_vec' in file messages.scad, line 4\n"
        'ECHO: [1, 2, 3, 4]\n'
        'ECHO: [1, 2, 3, 4]\n'
        'ECHO: [1, 2, 3, 4]\n'
        "WARNING: Ignoring unknown variable 'nope3' in file messages.scad, line 14\n"
        "WARNING: Ignoring unknown variable 'nope3' in file messages.scad, line 14\n"
        "WARNING: Ignoring unknown variable 'nope4' in file messages.scad, line 16\n"
        'ERROR: Assertion \'(x > 0)\' failed: "bad x -1 in 2" in file messages.scad, line 1\n'
        "TRACE: called by 'f' in file messages.scad, line 17\n"
        "TRACE: called by 'echo' in file messages.scad, line 17\n"),
    'user_str': (
        'function str(x) = echo("user str") "S";\n'
        'function f(x) = assert(x > 0, str(x)) x;\n'
        'echo([for (i = [1:4]) f(i)]);\n'
        'function sf(str, x) = assert(x > 0, str("sf ", str, nope)) x;\n'
        'echo([for (i = [1:4]) sf("a", i)]);\n'
        'function sg(str, x) = assert(x > 0, str("sg ", x)) x;\n'
        'echo([for (i = [1:4]) sg(function(y) echo("called") "F", i)]);\n'
        'function sh(x) = let(str = function(y) echo("let str") "L") assert(x > 0, str(x)) x;\n'
        'echo([for (i = [1:4]) sh(i)]);\n',
        'ECHO: "user str"\n'
        'ECHO: "user str"\n'
        'ECHO: "user str"\n'
        'ECHO: "user str"\n'
        'ECHO: [1, 2, 3, 4]\n'
        'WARNING: Too many unnamed arguments supplied in file user_str.scad, line 4\n'
        'ECHO: "user str"\n'
        'WARNING: Too many unnamed arguments supplied in file user_str.scad, line 4\n'
        'ECHO: "user str"\n'
        'WARNING: Too many unnamed arguments supplied in file user_str.scad, line 4\n'
        'ECHO: "user str"\n'
        'WARNING: Too many unnamed arguments supplied in file user_str.scad, line 4\n'
        'ECHO: "user str"\n'
        'ECHO: [1, 2, 3, 4]\n'
        'WARNING: Too many unnamed arguments supplied in file user_str.scad, line 6\n'
        'ECHO: "called"\n'
        'WARNING: Too many unnamed arguments supplied in file user_str.scad, line 6\n'
        'ECHO: "called"\n'
        'WARNING: Too many unnamed arguments supplied in file user_str.scad, line 6\n'
        'ECHO: "called"\n'
        'WARNING: Too many unnamed arguments supplied in file user_str.scad, line 6\n'
        'ECHO: "called"\n'
        'ECHO: [1, 2, 3, 4]\n'
        'ECHO: "let str"\n'
        'ECHO: "let str"\n'
        'ECHO: "let str"\n'
        'ECHO: "let str"\n'
        'ECHO: [1, 2, 3, 4]\n'),
    'literal_str': (
        'str = function(x) echo("literal str") "L";\n'
        'function f5(x) = assert(x > 0, str(x)) x;\n'
        'echo([for (i = [1:4]) f5(i)]);\n',
        'ECHO: "literal str"\n'
        'ECHO: "literal str"\n'
        'ECHO: "literal str"\n'
        'ECHO: "literal str"\n'
        'ECHO: [1, 2, 3, 4]\n'),
}


@pytest.mark.parametrize("codegen", ["closures", "generated"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_assert_as_openscad_runs_it(echo_text, name: str, codegen: str) -> None:
    source, expected = CASES[name]
    assert echo_text(name, source, codegen) == expected
