"""Which arguments and defaults openscad 2021.01 evaluates, in what order, and when it warns of
binding: every default first (given or not), then the binding warnings, then the arguments in
the iteration order of the hash map they were matched into (see solidgen.scad.argument_order);
a superseded or surplus argument never; a tail call's left-out defaults once per call site,
where the call is. A builtin function reads its arguments by index, in the order written, names
or not. assert() evaluates its condition, then its message, whether the condition holds or not
(a message that cannot warn or echo waits for a failure, which cannot show). Every expected text
below is what the binary printed for the same file."""

from __future__ import annotations

from pathlib import Path

import pytest

CASES = {
    'direct_calls': (
        'function p(a, b, c = 1) = [a, b, c];\n'
        'echo([for (i = [0:1]) p(echo("pa") i, echo("pb") i)]);\n'
        'function q(v) = p(b = echo("qb") v, a = echo("qa") v);\n'
        'echo(q(1), q(2));\n'
        'echo([for (i = [0:1]) p(echo("x") i, echo("y") i, echo("z") i)]);\n'
        'function long(alpha, beta, gamma, delta, epsilon) = alpha;\n'
        'echo([for (i = [0:0]) long(echo(1) 1, echo(2) 2, echo(3) 3, echo(4) 4, echo(5) 5)]);\n',
        'ECHO: "pb"\n'
        'ECHO: "pa"\n'
        'ECHO: "pb"\n'
        'ECHO: "pa"\n'
        'ECHO: [[0, 0, 1], [1, 1, 1]]\n'
        'ECHO: "qa"\n'
        'ECHO: "qb"\n'
        'ECHO: "qa"\n'
        'ECHO: "qb"\n'
        'ECHO: [1, 1, 1], [2, 2, 1]\n'
        'ECHO: "z"\n'
        'ECHO: "y"\n'
        'ECHO: "x"\n'
        'ECHO: "z"\n'
        'ECHO: "y"\n'
        'ECHO: "x"\n'
        'ECHO: [[0, 0, 0], [1, 1, 1]]\n'
        'ECHO: 5\n'
        'ECHO: 3\n'
        'ECHO: 2\n'
        'ECHO: 4\n'
        'ECHO: 1\n'
        'ECHO: [1]\n'),
    'defaults_first': (
        'function f(x = echo("default x") 1, y = echo("default y") 2) = x + y;\n'
        'echo(f(echo("arg 1") 10));\n'
        'echo(f(y = echo("arg y") 20));\n'
        'echo(f(echo("a1") 1, echo("a2") 2));\n'
        'echo(f(echo("a1") 1, echo("a2") 2, echo("a3") 3));\n'
        'echo(f(y = echo("ny") 1, x = echo("nx") 2));\n'
        'echo([for (i = [0:1]) f(echo("loop x") i, echo("loop y") i)]);\n',
        'ECHO: "default x"\n'
        'ECHO: "default y"\n'
        'ECHO: "arg 1"\n'
        'ECHO: 12\n'
        'ECHO: "default x"\n'
        'ECHO: "default y"\n'
        'ECHO: "arg y"\n'
        'ECHO: 21\n'
        'ECHO: "default x"\n'
        'ECHO: "default y"\n'
        'ECHO: "a2"\n'
        'ECHO: "a1"\n'
        'ECHO: 3\n'
        'ECHO: "default x"\n'
        'ECHO: "default y"\n'
        'WARNING: Too many unnamed arguments supplied in file defaults_first.scad, line 5\n'
        'ECHO: "a2"\n'
        'ECHO: "a1"\n'
        'ECHO: 3\n'
        'ECHO: "default x"\n'
        'ECHO: "default y"\n'
        'ECHO: "nx"\n'
        'ECHO: "ny"\n'
        'ECHO: 3\n'
        'ECHO: "default x"\n'
        'ECHO: "default y"\n'
        'ECHO: "loop y"\n'
        'ECHO: "loop x"\n'
        'ECHO: "default x"\n'
        'ECHO: "default y"\n'
        'ECHO: "loop y"\n'
        'ECHO: "loop x"\n'
        'ECHO: [0, 2]\n'),
    'modules': (
        'module m(x = echo("mdefault x") 1, y = echo("mdefault y") 2) { echo(x, y); }\n'
        'm(echo("m arg 1") 10);\n'
        'm(echo("m1") 1, echo("m2") 2);\n'
        'm(echo("m1") 1, b = echo("mb") 2, $fn = echo("mfn") 3) echo("child");\n'
        'module s($fn = echo("dfn") 3, a = echo("da") 1) { echo($fn, a); }\n'
        's(a = echo("aa") 2);\n',
        'ECHO: "mdefault x"\n'
        'ECHO: "mdefault y"\n'
        'ECHO: "m arg 1"\n'
        'ECHO: 10, 2\n'
        'ECHO: "mdefault x"\n'
        'ECHO: "mdefault y"\n'
        'ECHO: "m2"\n'
        'ECHO: "m1"\n'
        'ECHO: 1, 2\n'
        'ECHO: "mdefault x"\n'
        'ECHO: "mdefault y"\n'
        'WARNING: variable b not specified as parameter in file modules.scad, line 4\n'
        'ECHO: "mb"\n'
        'ECHO: "mfn"\n'
        'ECHO: "m1"\n'
        'ECHO: 1, 2\n'
        'ECHO: "dfn"\n'
        'ECHO: "da"\n'
        'ECHO: "aa"\n'
        'ECHO: 3, 2\n'),
    'builtins': (
        'cube(size = echo("s") 1, center = echo("c") true, $fn = echo("fn") 3);\n'
        'cube(echo("p") 1, size = echo("s") 2);\n'
        'cylinder(echo("h") 1, echo("r1") 2, echo("r2") 3, echo("c") true);\n'
        'sphere(echo("r") 1, d = echo("d") 2);\n'
        'rotate(echo("a") 1, echo("v") [0,0,1]) cube();\n'
        'color(echo("c") "red", echo("alpha") 0.5) cube();\n'
        'translate(echo("t") [1,0,0], echo("extra") 1) cube();\n'
        'translate(v = echo("t") [1,0,0], w = echo("w") 1) cube();\n'
        'linear_extrude(echo("h") 1, echo("c") true, echo("convexity") 2, echo("twist") 0) square();\n'
        'polyhedron(echo("pp") [[0,0,0],[1,0,0],[0,1,0],[0,0,1]],\n'
        '           echo("pf") [[0,1,2],[0,3,1],[0,2,3],[1,3,2]], echo("pc") 1);\n'
        'union(echo("u") 1, $fn = echo("ufn") 8) cube();\n'
        'difference(echo("d") 1) cube();\n'
        'intersection(echo("i") 1) cube();\n'
        'group(echo("g") 1) cube();\n'
        'hull(echo("h") 1) cube();\n'
        'render(echo("rc") 1) cube();\n',
        'ECHO: "fn"\n'
        'ECHO: "c"\n'
        'ECHO: "s"\n'
        'WARNING: argument size supplied more than once in file builtins.scad, line 2\n'
        'ECHO: "s"\n'
        'ECHO: "c"\n'
        'ECHO: "r2"\n'
        'ECHO: "r1"\n'
        'ECHO: "h"\n'
        'ECHO: "d"\n'
        'ECHO: "r"\n'
        "WARNING: Ignoring radius variable 'r' as diameter 'd' is defined too. in file builtins.scad, line 4\n"
        'ECHO: "v"\n'
        'ECHO: "a"\n'
        'ECHO: "alpha"\n'
        'ECHO: "c"\n'
        'WARNING: Too many unnamed arguments supplied in file builtins.scad, line 7\n'
        'ECHO: "t"\n'
        'WARNING: variable w not specified as parameter in file builtins.scad, line 8\n'
        'ECHO: "w"\n'
        'ECHO: "t"\n'
        'ECHO: "twist"\n'
        'ECHO: "convexity"\n'
        'ECHO: "c"\n'
        'ECHO: "h"\n'
        'WARNING: linear_extrude(..., origin=0) could not be converted in file builtins.scad, line 9\n'
        'WARNING: linear_extrude(..., scale=undef) could not be converted in file builtins.scad, line 9\n'
        'ECHO: "pf"\n'
        'ECHO: "pc"\n'
        'ECHO: "pp"\n'
        'WARNING: Too many unnamed arguments supplied in file builtins.scad, line 16\n'
        'ECHO: "rc"\n'),
    'builtin_functions': (
        'echo(rands(0, 10, value_count = 2, 5));\n'
        'echo(lookup(table = [[0, 0], [2, 2]], 1));\n'
        'echo(search("a", string = "abc"));\n'
        'echo(cross(b = [0, 1, 0], [1, 0, 0]));\n'
        'echo(chr(a = 65, 66));\n'
        'echo(pow(exponent = 2, 3));\n'
        'echo(atan2(x = 1, 0));\n'
        'echo(min(a = 3, 1, 2));\n'
        'echo(concat(x = [1], y = [2], [3]));\n'
        'echo(str(p = "a", "b", q = "c"));\n'
        'echo(len(x = "abc"), len("ab", v = 3));\n'
        'echo(sign(v = -2), floor(q = 1.5), sqrt(a = 4), exp(w = 0), ln(e = 1));\n'
        'echo(norm(a = [1, 0], [3, 4]));\n'
        'echo(ord(a = "A"), is_num(x = 1), is_list(x = [1]));\n'
        'echo(max(a = echo("ma") 1, echo("mb") 2));\n'
        'echo(str(a = echo("sa") "x", echo("sb") "y"));\n'
        'function bf(i) = [str(p = "a", "b", q = i), concat(x = [i], [3]),\n'
        '                  max(a = echo("fa") i, echo("fb") 2), chr(a = 65 + i, 66)];\n'
        'echo([for (i = [0:1]) bf(i)]);\n',
        'ECHO: [0.551801, 8.31328]\n'
        'WARNING: lookup([[0, 0], [2, 2]], ...) first argument is not a number in file builtin_functions.scad, line 2\n'
        'ECHO: undef\n'
        'ECHO: [0]\n'
        'ECHO: [0, 0, -1]\n'
        'ECHO: "AB"\n'
        'ECHO: 8\n'
        'ECHO: 90\n'
        'ECHO: 1\n'
        'ECHO: [1, 2, 3]\n'
        'ECHO: "abc"\n'
        'WARNING: len() number of parameters does not match in file builtin_functions.scad, line 11\n'
        'ECHO: 3, undef\n'
        'ECHO: -1, 1, 2, 1, 0\n'
        'WARNING: norm() number of parameters does not match in file builtin_functions.scad, line 13\n'
        'ECHO: undef\n'
        'ECHO: 65, true, true\n'
        'ECHO: "ma"\n'
        'ECHO: "mb"\n'
        'ECHO: 2\n'
        'ECHO: "sa"\n'
        'ECHO: "sb"\n'
        'ECHO: "xy"\n'
        'ECHO: "fa"\n'
        'ECHO: "fb"\n'
        'ECHO: "fa"\n'
        'ECHO: "fb"\n'
        'ECHO: [["ab0", [0, 3], 2, "AB"], ["ab1", [1, 3], 2, "BB"]]\n'),
    'binding': (
        'function f(x, y) = [x, y];\n'
        'echo(f(echo("p") 1, x = echo("n") 2));\n'
        'echo(f(x = echo("n1") 1, x = echo("n2") 2));\n'
        'echo(f(echo("p1") 1, z = echo("z") 5, $fn = echo("fn") 3, y = echo("y") 2));\n'
        'echo(f(1, 2, echo("extra") 3));\n'
        'echo(f(x = echo("n") 1, echo("p") 2));\n'
        'h = function(x = echo("ld") 1, y = echo("ly") 2) x + y;\n'
        'echo(h(echo("l1") 5, echo("l2") 6));\n',
        'WARNING: argument x supplied more than once in file binding.scad, line 2\n'
        'ECHO: "n"\n'
        'ECHO: [2, undef]\n'
        'WARNING: argument x supplied more than once in file binding.scad, line 3\n'
        'ECHO: "n2"\n'
        'ECHO: [2, undef]\n'
        'WARNING: variable z not specified as parameter in file binding.scad, line 4\n'
        'ECHO: "y"\n'
        'ECHO: "z"\n'
        'ECHO: "fn"\n'
        'ECHO: "p1"\n'
        'ECHO: [1, 2]\n'
        'WARNING: Too many unnamed arguments supplied in file binding.scad, line 5\n'
        'ECHO: [1, 2]\n'
        'ECHO: "p"\n'
        'ECHO: [2, undef]\n'
        'ECHO: "ld"\n'
        'ECHO: "ly"\n'
        'ECHO: "l2"\n'
        'ECHO: "l1"\n'
        'ECHO: 11\n'),
    'tail_defaults': (
        'function g(n, acc = echo("d") 0) = n <= 0 ? acc : g(n - 1);\n'
        'echo(g(1)); echo(g(3));\n'
        'function q(n, acc = echo("qd", n) n) = n <= 0 ? acc : q(n - 1);\n'
        'echo(q(3));\n'
        'function r(n, acc = echo("rd") 0, b = echo("rb") 1) = n <= 0 ? [acc, b] : r(n - 1, b = n);\n'
        'echo(r(3));\n'
        'function k(n, acc = echo("kd") 0) = n <= 0 ? acc : k(n - 1, echo("ka") acc + 1);\n'
        'echo(k(2));\n'
        'function w(a, b, c) = a <= 0 ? [a, b, c] : w(echo("wa") a - 1, echo("wb") b + 1, echo("wc") c);\n'
        'echo(w(2, 0, 0));\n',
        'ECHO: "d"\n'
        'ECHO: "d"\n'
        'ECHO: 0\n'
        'ECHO: "d"\n'
        'ECHO: 0\n'
        "WARNING: Ignoring unknown variable 'n' in file tail_defaults.scad, line 3\n"
        'ECHO: "qd", undef\n'
        "WARNING: Ignoring unknown variable 'n' in file tail_defaults.scad, line 3\n"
        'ECHO: "qd", 3\n'
        'ECHO: 3\n'
        'ECHO: "rd"\n'
        'ECHO: "rb"\n'
        'ECHO: "rd"\n'
        'ECHO: [0, 1]\n'
        'ECHO: "kd"\n'
        'ECHO: "ka"\n'
        'ECHO: "ka"\n'
        'ECHO: 2\n'
        'ECHO: "wc"\n'
        'ECHO: "wb"\n'
        'ECHO: "wa"\n'
        'ECHO: "wc"\n'
        'ECHO: "wb"\n'
        'ECHO: "wa"\n'
        'ECHO: [0, 2, 0]\n'),
    'unknown_default': (
        'function f(x, e = nope) = [x, e];\n'
        'echo(f(echo("a") 1));\n'
        'echo(f(echo("b") 2, 3));\n'
        'echo([for (i = [0:1]) f(echo("c") i, echo("d") i)]);\n'
        'function g(v) = f(echo("g1") v, echo("g2") v);\n'
        'echo(g(1), g(2));\n',
        "WARNING: Ignoring unknown variable 'nope' in file unknown_default.scad, line 1\n"
        'ECHO: "a"\n'
        'ECHO: [1, undef]\n'
        "WARNING: Ignoring unknown variable 'nope' in file unknown_default.scad, line 1\n"
        'ECHO: "b"\n'
        'ECHO: [2, 3]\n'
        "WARNING: Ignoring unknown variable 'nope' in file unknown_default.scad, line 1\n"
        'ECHO: "d"\n'
        'ECHO: "c"\n'
        "WARNING: Ignoring unknown variable 'nope' in file unknown_default.scad, line 1\n"
        'ECHO: "d"\n'
        'ECHO: "c"\n'
        'ECHO: [[0, 0], [1, 1]]\n'
        "WARNING: Ignoring unknown variable 'nope' in file unknown_default.scad, line 1\n"
        'ECHO: "g2"\n'
        'ECHO: "g1"\n'
        'ECHO: "g2"\n'
        'ECHO: "g1"\n'
        'ECHO: [1, 1], [2, 2]\n'),
    'assert_matching': (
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
        'WARNING: Too many unnamed arguments supplied in file assert_matching.scad, line 7\n'
        'ECHO: "c6"\n'
        'ECHO: "m6"\n'
        'WARNING: variable zz not specified as parameter in file assert_matching.scad, line 8\n'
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
        'WARNING: Too many unnamed arguments supplied in file assert_matching.scad, line 2\n'
        'ECHO: "c2"\n'
        'ECHO: "m2"\n'
        'WARNING: variable zz not specified as parameter in file assert_matching.scad, line 3\n'
        'ECHO: "c3"\n'
        'WARNING: argument condition supplied more than once in file assert_matching.scad, line 4\n'
        'ECHO: "c4b"\n'
        "WARNING: Ignoring unknown variable 'condition' in file assert_matching.scad, line 5\n"
        'ERROR: Assertion failed in file assert_matching.scad, line 5\n'
        "TRACE: called by 'assert' in file assert_matching.scad, line 5\n"),
    'assert_messages': (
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
        "WARNING: Ignoring unknown variable 'nope' in file assert_messages.scad, line 2\n"
        "WARNING: Ignoring unknown variable 'nope' in file assert_messages.scad, line 2\n"
        "WARNING: Ignoring unknown variable 'nope' in file assert_messages.scad, line 2\n"
        "WARNING: Ignoring unknown variable 'nope' in file assert_messages.scad, line 2\n"
        'ECHO: [1, 2, 3, 4]\n'
        "WARNING: Ignoring unknown variable 'nope2' in file assert_messages.scad, line 3\n"
        "WARNING: Ignoring unknown variable 'nope2' in file assert_messages.scad, line 3\n"
        "WARNING: Ignoring unknown variable 'nope2' in file assert_messages.scad, line 3\n"
        "WARNING: Ignoring unknown variable 'nope2' in file assert_messages.scad, line 3\n"
        'ECHO: [1, 2, 3, 4]\n'
        "WARNING: Ignoring unknown variable 'undef_vec' in file assert_messages.scad, line 4\n"
        "WARNING: Ignoring unknown variable 'undef_vec' in file assert_messages.scad, line 4\n"
        "WARNING: Ignoring unknown variable 'undef_vec' in file assert_messages.scad, line 4\n"
        "WARNING: Ignoring unknown variable 'undef_vec' in file assert_messages.scad, line 4\n"
        'ECHO: [1, 2, 3, 4]\n'
        'ECHO: [1, 2, 3, 4]\n'
        'ECHO: [1, 2, 3, 4]\n'
        "WARNING: Ignoring unknown variable 'nope3' in file assert_messages.scad, line 14\n"
        "WARNING: Ignoring unknown variable 'nope3' in file assert_messages.scad, line 14\n"
        "WARNING: Ignoring unknown variable 'nope4' in file assert_messages.scad, line 16\n"
        'ERROR: Assertion \'(x > 0)\' failed: "bad x -1 in 2" in file assert_messages.scad, line 1\n'
        "TRACE: called by 'f' in file assert_messages.scad, line 17\n"
        "TRACE: called by 'echo' in file assert_messages.scad, line 17\n"),
    'assert_user_str': (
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
        'WARNING: Too many unnamed arguments supplied in file assert_user_str.scad, line 4\n'
        'ECHO: "user str"\n'
        'WARNING: Too many unnamed arguments supplied in file assert_user_str.scad, line 4\n'
        'ECHO: "user str"\n'
        'WARNING: Too many unnamed arguments supplied in file assert_user_str.scad, line 4\n'
        'ECHO: "user str"\n'
        'WARNING: Too many unnamed arguments supplied in file assert_user_str.scad, line 4\n'
        'ECHO: "user str"\n'
        'ECHO: [1, 2, 3, 4]\n'
        'WARNING: Too many unnamed arguments supplied in file assert_user_str.scad, line 6\n'
        'ECHO: "called"\n'
        'WARNING: Too many unnamed arguments supplied in file assert_user_str.scad, line 6\n'
        'ECHO: "called"\n'
        'WARNING: Too many unnamed arguments supplied in file assert_user_str.scad, line 6\n'
        'ECHO: "called"\n'
        'WARNING: Too many unnamed arguments supplied in file assert_user_str.scad, line 6\n'
        'ECHO: "called"\n'
        'ECHO: [1, 2, 3, 4]\n'
        'ECHO: "let str"\n'
        'ECHO: "let str"\n'
        'ECHO: "let str"\n'
        'ECHO: "let str"\n'
        'ECHO: [1, 2, 3, 4]\n'),
    'assert_literal_str': (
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
def test_the_order_openscad_evaluates_in(echo_text, name: str, codegen: str) -> None:
    source, expected = CASES[name]
    assert echo_text(name, source, codegen) == expected


def test_csg_operations_read_no_argument(tmp_path: Path, render_cli) -> None:
    """union(), difference(), intersection() and group() never evaluate their arguments, so a `$fn`
    given to them reaches no child (openscad's tree: sphere($fn = 0, ...))."""
    (tmp_path / "ops.scad").write_text("union($fn = 8) sphere(1);\ngroup($fn = 3) sphere(1);\n"
                                       "translate([1, 0, 0], $fn = 8) sphere(1);\n")
    code, _ = render_cli(["-o", "ops.csg", "ops.scad"], tmp_path)
    spheres = [line.strip() for line in (tmp_path / "ops.csg").read_text().splitlines() if "sphere" in line]
    assert code == 0 and spheres == ["sphere($fn = 0, $fa = 12, $fs = 2, r = 1);",
                                     "sphere($fn = 0, $fa = 12, $fs = 2, r = 1);",
                                     "sphere($fn = 8, $fa = 12, $fs = 2, r = 1);"]
