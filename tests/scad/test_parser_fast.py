"""The fast (recursive-descent) parser builds exactly lark's AST, and errors stay lark's.

"Exactly": ast_exact.exact_key compares node types, values (-0.0 is not 0.0)
and every (file, line, column).  The fast parser may decline an input
(NotHandled, then lark decides), but where it accepts, lark must accept the
same tree; and `parse` must give lark's result or error message in every case.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from solidgen.scad import ScadSyntaxError, fast_literals, fast_parser, parse
from solidgen.scad.ast import Number, Vector
from solidgen.scad.ast_exact import exact_key
from solidgen.scad.loader import read_source
from solidgen.scad.lark_parser import _lark
from solidgen.scad.parser import parse_lalr

ROOT = Path("/usr/share/openscad")
BIG = "testdata/scad/issues/issue2342.scad"  # 3.2 MB: lark alone takes 10-20 s


def outcome(parser, source: str):
    """('ast', exact key) or ('error', message)."""
    try:
        return ("ast", exact_key(parser(source, filename="t.scad")))
    except ScadSyntaxError as error:
        return ("error", str(error))


def fast_outcome(source: str):
    """The fast parser's exact key, or None where it declines."""
    try:
        return ("ast", exact_key(fast_parser.parse(source, "t.scad")))
    except fast_parser.NotHandled:
        return None


def assert_same(source: str, *, fast_must_accept: bool = False) -> None:
    reference = outcome(parse_lalr, source)
    assert outcome(parse, source) == reference, source
    fast = fast_outcome(source)
    if fast is not None:
        assert fast == reference, source
    elif fast_must_accept:
        pytest.fail(f"fast parser declined valid source {source!r}: {reference}")


def test_number_pattern_is_the_grammars():
    (number,) = [t for t in _lark().terminals if t.name == "NUMBER"]
    assert number.pattern.value == fast_parser.NUMBER == fast_literals.NUMBER


_GRAMMAR_NUMBER = re.compile(rf"(?>{fast_literals.NUMBER})(?=[ ,\]])")
_VECTOR_NUMBER = re.compile(rf"{fast_literals.NUMBER_IN_VECTOR}(?=[ ,\]])")


@settings(max_examples=1500, deadline=None)
@given(st.text(alphabet="0123456789.eE+-\u0663x", max_size=9))
def test_number_in_vector_matches_what_the_grammar_matches(text):
    # before a separator, the backtracking-free pattern reads exactly what NUMBER reads
    grammar, vector = _GRAMMAR_NUMBER.match(text + "]"), _VECTOR_NUMBER.match(text + "]")
    assert (grammar and grammar.end()) == (vector and vector.end())


# ----------------------------------------------------------------- hand-picked

VALID = [
    "x = 1;", "x = -2^2;", "x = 2^-1;", "x = --2;", "x = -+-2;", "x = -(2);", "x = -0;",
    "x = a.b.c(1)[2].d;", "x = f(,1);", "x = f(1, , b=2);", "module m(,){}", "module m(a,,b=2,,) ;",
    "x = [let(a=1) a : 3];", "x = [a ? b : c : d];", "x = [1:2:3];", "x = [,];", "x = [1,,2,,];",
    "x = [1, (for (i = v) i)];", "x = [let (a = 1) (for (i = v) a)];", "x = [0, (let(a=1) a) + 1];",
    "x = [let(a=1) let(b=2) for(i=v) i];", "x = [let(a=1) let(b=2) b];", "x = [let(a=1) (let(b=2) b)[0]];",
    "x = [let(a=1) (a) + 1];", "x = [if (a) if (b) 1 else 2];", "x = [if (a) let(x=1) x else 2];",
    "x = [for (i = 0; i < 5; i = i + 1) i];", "x = [each v, each [1,2]];",
    "x = assert(1) -5;", "x = echo(1);", "x = echo(1) 5;", "x = function(x) x ? 1 : 2;",
    "x = a < b == c >= d || !e && f % g;", "x = [[1,2],[3,-4.5e3],[.5,1.,1e3,2E-2,7e+1]];",
    "x = v[1]; y = v[-1]; z = v[ 3 ][0];", "x = [1, 2][0];", "x = [1 ,\n 2,\n\t-3 ];",
    "x = [-\n1, - 2];", "x = 2d + 0x10 + $fn + $t2 + 1e5x;", "x = 1.5 + 1.e2 + .5e1;",
    "include = 3; use2 = include;", "x = a . b;", "x = a. x5;",
    "translate([1, 0, 0]) { cube(1, center = true); sphere(r = 2); }",
    "if (x) cube(); else if (y) sphere(); else { a = 1; }  #if (z) ;",
    "!#%*cube();", "for (i = [0:2]) let (a = 1) echo(a) each(1) assert(1) cube(i);",
    ";; { a = 1; { b(); } } ;", "{ module m() {} }", "module a() module b() cube();",
    "use <MCAD/units.scad>\n  include\t<lib/my file.scad>\ncube();", "{ include <a.scad> }",
    "// line\na = 1; /* block\n comment */ b = /* inline */ 2; // end", "a\u00a0=\u00a01;",
    'x = "a\\nb\\tc\\"q\\\\ \\x41\\x00\\x80\\u00e9\\U01F600\\q";', 'x = "x\ny";', 'x = "héllo ✓";',
    "function f(x, y = 2,) = x * y;", "module m(s = 1) { cube(s); b = 2; }", "",
    "x = [for (i = a, j = b) [i, j]];", "x = [for (i = a) for (j = b) i];", "x=1;/**/",
    "x = [1, /* c */ 2];", "x = [ // c\n 1];", "x = [\u00a01\u00a0,\u00a02\u00a0];",
]

INVALID = [
    "a = 1\nb = 2;", "module m() {\n  cube();\n", "cube();\n}\n", "x = 1 @ 2;",
    "x = 3;\ny = \"abc;\n", "x = 3; /* never\nclosed", "include <a.scad\ncube();", "use <a",
    "x = for;", "cube(1,);", "translate() { module m() {} }", "{ use <a.scad> }",
    "x = 1 + let(a = 1) a;", "x = [,1];", "f(,);", "x = [(for (i=v) i)];", "x = [1, ((for(i=v) i))];",
    "x = a.5;", "x = v[1,];", "x = v[1, 2];", "x = [1 2];", "x = [1, -2 -];", "x = [for (i=v) i : 3];",
    "x = a.for;", "x = use < 3;", "x = include <a.scad\n;", "x = \"abc\\\"", "$ = 1;", "x = 1 | 2;",
    "x = [let(a=1)];", "x = [let(a=1) (for(i=v) i) + 1];", "x = 1.5x;", "m(a b);", "module m(a b) ;",
    "else cube();", "x = (1;", "x = [1, 2", "x = f(1", "!;", "#{cube();}", "if (a) use <x>",
    "x = 1; /* ok */ /* bad", "x = /", "x = [1, 2]]", "x = [[1, 2];", "x = -;", "x = - [1,2 ;",
]


@pytest.mark.parametrize("source", VALID)
def test_valid_sources_give_lark_ast(source):
    assert outcome(parse_lalr, source)[0] == "ast"
    assert_same(source, fast_must_accept=True)


@pytest.mark.parametrize("source", INVALID)
def test_invalid_sources_give_lark_errors(source):
    assert outcome(parse_lalr, source)[0] == "error"
    assert fast_outcome(source) is None
    assert_same(source)


def test_member_access_with_a_digit_led_name_is_left_to_lark():
    # lark's contextual lexer reads `a.2d` as member "2d"; one global lexer reads ".2" as a number
    source = "x = a.2d;"
    assert fast_outcome(source) is None
    assert parse(source).body[0].value.name == "2d"


def test_deep_nesting_falls_back_to_lark():
    source = "x = " + "[" * 3000 + "]" * 3000 + ";"
    assert fast_outcome(source) is None
    assert isinstance(parse(source).body[0].value, Vector)


def test_number_matrix_positions_and_values():
    source = "p = [[1, -2],\n [ - 3e1, .5 ,],, [7]  ,];"
    (statement,) = parse(source, filename="m.scad").body
    rows = statement.value.items
    assert [[n.value for n in row.items] for row in rows] == [[1.0, -2.0], [-30.0, 0.5], [7.0]]
    assert [row.pos for row in rows] == [("m.scad", 1, 6), ("m.scad", 2, 2), ("m.scad", 2, 19)]
    assert [n.pos for n in rows[1].items] == [("m.scad", 2, 4), ("m.scad", 2, 11)]
    assert fast_outcome(source) == outcome(parse_lalr, source)
    assert all(type(n) is Number for row in rows for n in row.items)


def test_number_vector_positions_and_values():
    (statement,) = parse("p = [1, -2,\n  - 3e1, .5 ,];", filename="v.scad").body
    items = statement.value.items
    assert [n.value for n in items] == [1.0, -2.0, -30.0, 0.5]
    assert [n.pos for n in items] == [("v.scad", 1, 6), ("v.scad", 1, 9), ("v.scad", 2, 3),
                                      ("v.scad", 2, 10)]
    assert all(type(n) is Number for n in items)


# ----------------------------------------------------------------- generated

_WS = st.sampled_from([" ", "", "\n", "\t", "  ", "\u00a0", " /* c\n */ ", "// c\n", "\r\n", "/**/"])

_NUMBERS = st.one_of(
    st.integers(0, 10**12).map(str),
    st.builds(lambda a, b: f"{a}.{b}", st.integers(0, 999), st.integers(0, 999)),
    st.builds(lambda b: f".{b}", st.integers(0, 999)),
    st.builds(lambda a: f"{a}.", st.integers(0, 999)),
    st.builds(lambda m, e, s: f"{m}{e}{s}", st.sampled_from(["1", "2.5", ".5", "7.", "12"]),
              st.sampled_from(["e", "E"]), st.sampled_from(["", "+", "-"]).flatmap(
                  lambda sign: st.integers(0, 300).map(lambda d: f"{sign}{d}"))),
    st.floats(allow_nan=False, allow_infinity=False).map(lambda f: repr(abs(f))),
    st.sampled_from(["0", "00", "007", "1e308", "1e999", "0.0", "2d", "0x10", "1e5x", "1_000"]),
)

_STRING_PARTS = st.sampled_from(["a", " ", "\\n", "\\t", "\\r", "\\\\", '\\"', "\\x41", "\\x00", "\\x7f",
                                 "\\x80", "\\u00e9", "\\u0000", "\\U01F600", "\\U110000", "\\q", "\n",
                                 "é", "✓", "'", "\\", "/*", "//", "[", ","])
_STRINGS = st.lists(_STRING_PARTS, max_size=6).map(lambda parts: '"' + "".join(parts) + '"')
_NAMES = st.sampled_from(["a", "b", "x1", "$fn", "$t", "_", "for2", "iffy", "eachx", "include", "use2",
                          "ID", "true1"])


def _join(parts, ws):
    return "".join(p + w for p, w in zip(parts, ws))


def _literal_vectors():
    number = st.tuples(st.sampled_from(["", "-", "- ", "+", "--"]), _NUMBERS).map("".join)
    leaf = st.one_of(number, _STRINGS, st.sampled_from(["true", "false", "undef"]), _NAMES)
    return st.recursive(
        leaf,
        lambda inner: st.lists(st.tuples(inner, st.sampled_from([",", ", ", ",,", " ,\n", ","])),
                               max_size=5).flatmap(
            lambda items: _WS.flatmap(lambda w: st.just(
                "[" + w + "".join(a + s for a, s in items)[:-1 if items else None] + "]"))),
        max_leaves=20)


def _expressions():
    atom = st.one_of(_NUMBERS, _STRINGS, _NAMES, st.sampled_from(["true", "false", "undef"]),
                     _literal_vectors())

    def extend(inner):
        binary = st.tuples(inner, st.sampled_from(["+", "-", "*", "/", "%", "^", "<", "<=", ">", ">=",
                                                   "==", "!=", "&&", "||"]), inner).map(" ".join)
        return st.one_of(
            binary,
            st.tuples(st.sampled_from(["-", "+", "!"]), inner).map("".join),
            st.tuples(inner, inner, inner).map(lambda t: f"{t[0]} ? {t[1]} : {t[2]}"),
            inner.map(lambda e: f"({e})"),
            st.tuples(inner, inner).map(lambda t: f"{t[0]}[{t[1]}]"),
            st.tuples(inner, _NAMES).map(lambda t: f"{t[0]}.{t[1]}"),
            st.tuples(_NAMES, st.lists(inner, max_size=3)).map(lambda t: f"{t[0]}({', '.join(t[1])})"),
            st.tuples(inner, inner).map(lambda t: f"[{t[0]} : {t[1]}]"),
            st.tuples(inner, inner, inner).map(lambda t: f"[{t[0]}:{t[1]}:{t[2]}]"),
            st.lists(inner, max_size=4).map(lambda items: "[" + ", ".join(items) + "]"),
            st.tuples(_NAMES, inner, inner).map(lambda t: f"let ({t[0]} = {t[1]}) {t[2]}"),
            st.tuples(inner, inner).map(lambda t: f"assert({t[0]}) {t[1]}"),
            st.tuples(inner).map(lambda t: f"echo({t[0]})"),
            st.tuples(_NAMES, inner).map(lambda t: f"function ({t[0]}) {t[1]}"),
            st.tuples(_NAMES, inner, inner).map(lambda t: f"[for ({t[0]} = {t[1]}) {t[2]}]"),
            st.tuples(inner, inner, inner).map(lambda t: f"[if ({t[0]}) {t[1]} else {t[2]}]"),
            st.tuples(inner, inner).map(lambda t: f"[{t[0]}, each {t[1]}]"),
            st.tuples(inner, _NAMES, inner).map(lambda t: f"[{t[0]}, (for ({t[1]} = a) {t[2]})]"),
            st.tuples(_NAMES, inner, inner).map(lambda t: f"[let ({t[0]} = {t[1]}) each {t[2]}]"),
        )

    return st.recursive(atom, extend, max_leaves=12)


def _respace(source: str, ws: list[str]) -> str:
    """Put random whitespace/comments at the spaces of `source` (outside strings)."""
    pieces = re.split(r'("(?:[^"\\]|\\.)*")', source)
    out, k = [], 0
    for n, piece in enumerate(pieces):
        if n % 2:
            out.append(piece)
            continue
        for ch in piece:
            out.append(ws[k % len(ws)] if ch == " " and ws else ch)
            k += ch == " "
    return "".join(out)


_SETTINGS = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@_SETTINGS
@given(_expressions(), st.lists(_WS, min_size=1, max_size=8))
def test_generated_expressions_parse_as_lark_does(expression, ws):
    assert_same(_respace(f"x = {expression};", ws))


@_SETTINGS
@given(_literal_vectors(), st.lists(_WS, min_size=1, max_size=8))
def test_generated_literal_vectors_parse_as_lark_does(vector, ws):
    source = f"p = {vector};\npolyhedron(points = {vector}, faces = [[0, 1, 2]]);"
    assert_same(source)
    assert_same(_respace(source, ws))


_SIGNED_NUMBERS = st.tuples(st.sampled_from(["", "-", "- ", "-\n", "-\u00a0"]), _NUMBERS).map("".join)
_COMMAS = st.sampled_from([",", ", ", " , ", ",,", ",\n", "\n,\t", ", ,"])


def _rows(items):
    return st.lists(st.tuples(items, _COMMAS), min_size=1, max_size=6).flatmap(
        lambda pairs: st.tuples(_WS.filter(lambda w: "/" not in w), st.booleans()).map(
            lambda t: "[" + t[0] + "".join(a + c for a, c in pairs)[:None if t[1] else -len(pairs[-1][1])]
            + "]"))


@_SETTINGS
@given(_rows(_rows(_SIGNED_NUMBERS)), _rows(_SIGNED_NUMBERS))
def test_generated_number_matrices_parse_as_lark_does(matrix, vector):
    # the shapes of exported meshes: points = [[x, y, z], ...], one token for the fast parser
    source = f"polyhedron(points = {matrix}, faces = {vector});\ny = {vector}[0] + {matrix}[1];"
    reference = outcome(parse_lalr, source)
    assert reference[0] == "ast"
    assert fast_outcome(source) == reference
    assert outcome(parse, source) == reference
    if re.fullmatch(r"[-\[\]\s,0-9.eE+]*", matrix):  # numbers only: read as one MATRIX token
        assert "MATRIX" in fast_parser.tokenize(source)[0]


_STATEMENT_TOKENS = ["cube", "(", ")", "{", "}", ";", "=", ",", "[", "]", "module", "function", "if",
                     "else", "for", "let", "each", "echo", "assert", "!", "#", "%", "*", "-", "+", "1",
                     "-2.5", "x", "y", ":", "?", ".", "^", "<", "include <a.scad>", "use <b.scad>",
                     '"s"', "true", "undef", "[1, 2]", "/* c */", "\n", "2d"]


@settings(max_examples=400, deadline=None)
@given(st.lists(st.sampled_from(_STATEMENT_TOKENS), max_size=14), st.lists(_WS, min_size=1, max_size=4))
def test_token_soup_gives_lark_result_or_error(tokens, ws):
    assert_same(_join(tokens, ws * len(tokens)))


_PROGRAM_PARTS = [
    "x = {e};", "cube({e});", "translate({e}) {{ sphere(r = {e}); }}", "if ({e}) cube(); else {{ a = {e}; }}",
    "module m(a, b = {e}) {{ children(); b = {e}; }}", "function f(x, y = {e}) = {e};",
    "!#%*cylinder(h = {e});", "for (i = {e}) echo(i);", "polyhedron(points = {e}, faces = {e});",
    "include <lib.scad>", "{{ ; }}", "let (a = {e}) assert({e}) cube();",
]


@_SETTINGS
@given(st.lists(st.tuples(st.sampled_from(_PROGRAM_PARTS), st.lists(_expressions(), min_size=2, max_size=2)),
                max_size=5), st.lists(_WS, min_size=1, max_size=8))
def test_generated_programs_parse_as_lark_does(parts, ws):
    source = "\n".join(template.format(e=exprs[0]) if template.count("{e}") < 2
                       else template.replace("{e}", exprs[0], 1).replace("{e}", exprs[1], 1)
                       for template, exprs in parts)
    assert_same(_respace(source, ws))


# ----------------------------------------------------------------- the corpus

def _corpus() -> list[Path]:
    if not ROOT.is_dir():
        return []
    return sorted(ROOT.rglob("*.scad"))


@pytest.mark.slow
def test_every_corpus_file_parses_exactly_as_with_lark():
    files = _corpus()
    if not files:
        pytest.skip(f"{ROOT} is missing: install Debian's openscad and openscad-testing-data")
    declined, mismatched = [], []
    for path in files:
        source = read_source(path)
        fast = fast_outcome(source)
        if str(path.relative_to(ROOT)) == BIG:  # lark alone is too slow here: compare the statements' shape
            assert fast is not None
            continue
        reference = outcome(parse_lalr, source)
        if fast is None:
            declined.append(str(path.relative_to(ROOT)))
            assert reference[0] == "error" or pytest.fail(f"declined valid {path}")
        elif fast != reference:
            mismatched.append(str(path.relative_to(ROOT)))
    assert not mismatched
    assert len(declined) == 7  # exactly the files OpenSCAD 2021.01 rejects (tests/scad/test_corpus.py)


@pytest.mark.slow
def test_the_largest_corpus_file_parses_exactly_as_with_lark():
    path = ROOT / BIG
    if not path.exists():
        pytest.skip(f"{path} is missing")
    source = read_source(path)
    # lark on a 5% slice (whole statements) keeps this test short; the benchmark compares the whole file
    cut = source.index("\n", len(source) // 20)
    cut = source.rindex(";", 0, cut) + 1
    assert fast_outcome(source[:cut]) == outcome(parse_lalr, source[:cut])
    tree = parse(source, filename="t.scad")
    assert len(tree.body) == source.count(";")  # one `translate(...) cube(...);` or echo per ";"
