"""The OpenSCAD 2021.01 parser: AST shapes, literals, positions and syntax errors."""

from __future__ import annotations

import pytest

from solidgen.errors import SolidgenError
from solidgen.scad import ScadSyntaxError, parse
from solidgen.scad.ast import (
    Argument,
    Assert,
    Assignment,
    BinaryOp,
    Block,
    Bool,
    Call,
    Echo,
    File,
    FunctionDef,
    FunctionLiteral,
    IfElse,
    Include,
    Index,
    LcEach,
    LcFor,
    LcForC,
    LcIf,
    LcLet,
    Let,
    Member,
    Modifier,
    ModuleCall,
    ModuleDef,
    Number,
    Parameter,
    Range,
    String,
    Ternary,
    UnaryOp,
    Undef,
    Use,
    Var,
    Vector,
)


def expr(source: str):
    """The expression of `x = <source>;`."""
    (statement,) = parse(f"x = {source};").body
    return statement.value


def n(value: float) -> Number:
    return Number(float(value))


def b(op: str, left, right) -> BinaryOp:
    return BinaryOp(op, left, right)


def arg(value, name: str | None = None) -> Argument:
    return Argument(name, value)


# ------------------------------------------------- precedence and associativity

@pytest.mark.parametrize("source, tree", [
    ("1+2*3^2", b("+", n(1), b("*", n(2), b("^", n(3), n(2))))),
    ("-2^2", UnaryOp("-", b("^", n(2), n(2)))),          # -(2^2) = -4 in OpenSCAD
    ("2^-1", b("^", n(2), n(-1))),
    ("2^3^2", b("^", n(2), b("^", n(3), n(2)))),          # right-associative
    ("!a&&b||c", b("||", b("&&", UnaryOp("!", Var("a")), Var("b")), Var("c"))),
    ("a||b&&c", b("||", Var("a"), b("&&", Var("b"), Var("c")))),
    ("a?b:c?d:e", Ternary(Var("a"), Var("b"), Ternary(Var("c"), Var("d"), Var("e")))),
    ("a?b?c:d:e", Ternary(Var("a"), Ternary(Var("b"), Var("c"), Var("d")), Var("e"))),
    ("1-2-3", b("-", b("-", n(1), n(2)), n(3))),         # left-associative
    ("8/4/2", b("/", b("/", n(8), n(4)), n(2))),
    ("7%4*2", b("*", b("%", n(7), n(4)), n(2))),
    ("a==b!=c", b("!=", b("==", Var("a"), Var("b")), Var("c"))),
    ("a<b==c>=d", b("==", b("<", Var("a"), Var("b")), b(">=", Var("c"), Var("d")))),
    ("1+2<3*4", b("<", b("+", n(1), n(2)), b("*", n(3), n(4)))),
    ("-a*b", b("*", UnaryOp("-", Var("a")), Var("b"))),
    ("+a", Var("a")),                                    # unary plus vanishes, as in parser.y
    ("--2", n(2)),                                       # -literal folds into the literal
    ("!!a", UnaryOp("!", UnaryOp("!", Var("a")))),
    ("-a^b", UnaryOp("-", b("^", Var("a"), Var("b")))),
    ("a[1]^2", b("^", Index(Var("a"), n(1)), n(2))),
    ("(1+2)*3", b("*", b("+", n(1), n(2)), n(3))),
    ("f(x)(y)", Call(Call(Var("f"), (arg(Var("x")),)), (arg(Var("y")),))),
    ("a[0][1]", Index(Index(Var("a"), n(0)), n(1))),
    ("p.x + q.foo", b("+", Member(Var("p"), "x"), Member(Var("q"), "foo"))),
    ("v[0].y(2)", Call(Member(Index(Var("v"), n(0)), "y"), (arg(n(2)),))),
])
def test_precedence_and_associativity(source, tree):
    assert expr(source) == tree


def test_ternary_else_branch_is_a_whole_expression():
    assert expr("a ? 1 : 2 + 3") == Ternary(Var("a"), n(1), b("+", n(2), n(3)))


def test_function_literal_body_takes_the_ternary():
    assert expr("function(x) x ? 1 : 2") == FunctionLiteral(
        (Parameter("x", None),), Ternary(Var("x"), n(1), n(2)))


# ------------------------------------------------------------ expression forms

@pytest.mark.parametrize("source, tree", [
    ("true", Bool(True)), ("false", Bool(False)), ("undef", Undef()),
    ("$fn", Var("$fn")), ("$t2", Var("$t2")), ("2d", Var("2d")), ("0x10", Var("0x10")),
    ("[1:3]", Range(n(1), None, n(3))),
    ("[0:0.5:2]", Range(n(0), n(0.5), n(2))),
    ("[]", Vector(())), ("[,]", Vector(())),
    ("[1, 2, 3]", Vector((n(1), n(2), n(3)))),
    ("[1,,2,,]", Vector((n(1), n(2)))),
    ("[[1], []]", Vector((Vector((n(1),)), Vector(())))),
    ("function(x, y=2) x + y", FunctionLiteral(
        (Parameter("x", None), Parameter("y", n(2))), b("+", Var("x"), Var("y")))),
    ("function() 1", FunctionLiteral((), n(1))),
    ("let(a=1, b=a) a+b", Let((arg(n(1), "a"), arg(Var("a"), "b")), b("+", Var("a"), Var("b")))),
    ("assert(x > 0, \"neg\") x", Assert((arg(b(">", Var("x"), n(0))), arg(String("neg"))), Var("x"))),
    ("assert(true)", Assert((arg(Bool(True)),), None)),
    ("echo(\"hi\", v=1) 5", Echo((arg(String("hi")), arg(n(1), "v")), n(5))),
    ("echo(1)", Echo((arg(n(1)),), None)),
    ("f(1, , b=2)", Call(Var("f"), (arg(n(1)), arg(n(2), "b")))),
    ("f()", Call(Var("f"), ())),
])
def test_expression_forms(source, tree):
    assert expr(source) == tree


# -------------------------------------------------------- list comprehensions

def test_for_comprehension():
    r = Range(n(0), None, n(3))
    assert expr("[for (i = [0:3]) i]") == Vector((LcFor((arg(r, "i"),), Var("i")),))


def test_for_with_several_variables_and_nested_for():
    assert expr("[for (i = a, j = b) [i, j]]") == Vector((LcFor(
        (arg(Var("a"), "i"), arg(Var("b"), "j")), Vector((Var("i"), Var("j")))),))
    assert expr("[for (i = a) for (j = b) i]") == Vector((LcFor(
        (arg(Var("a"), "i"),), LcFor((arg(Var("b"), "j"),), Var("i"))),))


def test_c_style_for():
    assert expr("[for (i = 0; i < 5; i = i + 1) i]") == Vector((LcForC(
        (arg(n(0), "i"),), b("<", Var("i"), n(5)), (arg(b("+", Var("i"), n(1)), "i"),),
        Var("i")),))


def test_if_else_each_let_in_lists():
    tree = expr("[each v, if (c) 1, if (c) 2 else 3, let (a = 1) each [a], 4]")
    assert tree == Vector((
        LcEach(Var("v")),
        LcIf(Var("c"), n(1), None),
        LcIf(Var("c"), n(2), n(3)),
        LcLet((arg(n(1), "a"),), LcEach(Vector((Var("a"),)))),
        n(4),
    ))


def test_dangling_else_binds_to_the_inner_if():
    assert expr("[if (a) if (b) 1 else 2]") == Vector((LcIf(Var("a"), LcIf(Var("b"), n(1), n(2)), None),))


def test_else_is_a_whole_word():
    # OpenSCAD reads "elseundef" as one name, so after a comprehension's `if` it is a syntax error
    with pytest.raises(ScadSyntaxError) as info:
        parse("v = [for (i = [0:2]) if (i > 0) i elseundef];")
    assert "unexpected 'elseundef'" in str(info.value) and "'else'" in str(info.value)
    assert expr("[if (c) 1 else(2)]") == Vector((LcIf(Var("c"), n(1), n(2)),))
    parse("if (true) cube(); elsecube();")  # a module call named elsecube


def test_let_then_expression_is_a_let_expression():
    assert expr("[let (a = 1) a]") == Vector((Let((arg(n(1), "a"),), Var("a")),))


def test_parenthesized_comprehension_elements():
    assert expr("[1, (for (i = v) i)]") == Vector((n(1), LcFor((arg(Var("v"), "i"),), Var("i"))))
    assert expr("[let (a = 1) (for (i = v) a)]") == Vector(
        (LcLet((arg(n(1), "a"),), LcFor((arg(Var("v"), "i"),), Var("a"))),))


# ------------------------------------------------------------------ statements

def test_assignment_module_and_function_definitions():
    body = parse("""
        a = 1;
        function f(x, y = 2,) = x * y;
        module m(s = 1) { cube(s); b = 2; }
        module single() sphere();
    """).body
    assert body[0] == Assignment("a", n(1))
    assert body[1] == FunctionDef("f", (Parameter("x", None), Parameter("y", n(2))),
                                  b("*", Var("x"), Var("y")))
    assert body[2] == ModuleDef("m", (Parameter("s", n(1)),), (
        ModuleCall("cube", (arg(Var("s")),), ()), Assignment("b", n(2))))
    assert body[3] == ModuleDef("single", (), (ModuleCall("sphere", (), ()),))


def test_module_instantiation_children():
    (call,) = parse("translate([1, 0, 0]) { cube(1, center = true); sphere(r = 2); }").body
    assert call == ModuleCall("translate", (arg(Vector((n(1), n(0), n(0)))),), (
        ModuleCall("cube", (arg(n(1)), arg(Bool(True), "center")), ()),
        ModuleCall("sphere", (arg(n(2), "r"),), ()),
    ))
    (chain,) = parse("rotate(45) translate([1, 0]) square();").body
    assert chain.children[0].children[0].name == "square"
    (empty,) = parse("group();").body
    assert empty.children == ()


@pytest.mark.parametrize("stack, ops", [("!", "!"), ("#", "#"), ("%", "%"), ("*", "*"), ("!#%*", "!#%*")])
def test_modifiers_stack(stack, ops):
    (statement,) = parse(f"{stack}cube();").body
    seen = ""
    while isinstance(statement, Modifier):
        seen += statement.op
        statement = statement.statement
    assert seen == ops
    assert statement == ModuleCall("cube", (), ())


def test_if_else_statements():
    (a, c) = parse("if (x) cube(); else if (y) sphere(); else { a = 1; }  #if (z) ;").body
    assert a == IfElse(Var("x"), (ModuleCall("cube", (), ()),), (
        IfElse(Var("y"), (ModuleCall("sphere", (), ()),), (Assignment("a", n(1)),)),))
    assert c == Modifier("#", IfElse(Var("z"), (), None))


@pytest.mark.parametrize("name", ["for", "intersection_for", "let", "echo", "assert", "each", "children"])
def test_keyword_like_modules_are_module_calls(name):
    (statement,) = parse(f"{name}(i = [0:2]) cube(i);").body
    assert statement == ModuleCall(name, (arg(Range(n(0), None, n(2)), "i"),),
                                   (ModuleCall("cube", (arg(Var("i")),), ()),))


def test_blocks_and_empty_statements():
    body = parse(";; { a = 1; { b(); } } ;").body
    assert body == (Block((Assignment("a", n(1)), Block((ModuleCall("b", (), ()),)))),)


def test_include_and_use_are_recorded_with_position():
    f = parse("use <MCAD/units.scad>\n  include\t<lib/my file.scad>\ncube();", filename="main.scad")
    assert f == File("main.scad", (Use("MCAD/units.scad"), Include("lib/my file.scad"),
                                   ModuleCall("cube", (), ())))
    assert f.body[0].pos == ("main.scad", 1, 1)
    assert f.body[1].pos == ("main.scad", 2, 3)


def test_include_inside_a_block():
    (block,) = parse("{ include <a.scad> }").body
    assert block == Block((Include("a.scad"),))


def test_comments_are_ignored():
    body = parse("// line\na = 1; /* block\n comment */ b = /* inline */ 2; // end").body
    assert body == (Assignment("a", n(1)), Assignment("b", n(2)))


# -------------------------------------------------------------------- literals

@pytest.mark.parametrize("source, value", [
    ("0", 0), ("42", 42), ("3.25", 3.25), (".5", 0.5), ("1.", 1.0), ("1e3", 1000),
    ("2.5E-2", 0.025), ("1.e2", 100), (".5e1", 5), ("7e+1", 70), ("-3", -3),
])
def test_numbers(source, value):
    assert expr(source) == Number(value)


@pytest.mark.parametrize("source, value", [
    (r'"plain"', "plain"),
    (r'"a\nb\tc\rd"', "a\nb\tc\rd"),
    (r'"q\"q \\ end"', 'q"q \\ end'),
    (r'"\x41\x7a"', "Az"),
    (r'"\x00"', " "),                      # \x00 becomes a space
    (r'"\x80"', "x80"),                    # only \x01-\x7f: otherwise the backslash is dropped
    (r'"\u00e9\U01F600"', "é😀"),
    (r'"\u0000"', " "),
    (r'"\q"', "q"),                        # unknown escapes lose the backslash
    ('"x\ny"', "xy"),                      # raw newlines inside strings are dropped
    ('"héllo wörld ✓"', "héllo wörld ✓"),
    ('""', ""),
])
def test_strings(source, value):
    assert expr(source) == String(value)


def test_non_breaking_space_is_whitespace():
    assert parse("a\u00a0=\u00a01;").body == (Assignment("a", n(1)),)


# ------------------------------------------------------------------- positions

def test_positions_are_file_line_column_of_the_first_token():
    f = parse("a = 1;\nmodule m() {\n  translate([1, 2]) cube(b + 3);\n}\n", filename="p.scad")
    assignment, module = f.body
    assert assignment.pos == ("p.scad", 1, 1)
    assert assignment.value.pos == ("p.scad", 1, 5)
    assert module.pos == ("p.scad", 2, 1)
    translate = module.body[0]
    assert translate.pos == ("p.scad", 3, 3)
    vector = translate.args[0].value
    assert vector.pos == ("p.scad", 3, 13)
    assert vector.items[1].pos == ("p.scad", 3, 17)
    cube = translate.children[0]
    assert cube.pos == ("p.scad", 3, 21)
    addition = cube.args[0].value
    assert addition.pos == ("p.scad", 3, 26)
    assert addition.right.pos == ("p.scad", 3, 30)


def test_positions_do_not_affect_equality():
    assert parse("a=1;").body == parse("\n\n   a = 1 ;").body


def test_nodes_are_immutable_and_hashable():
    node = expr("[1, 2]")
    with pytest.raises(AttributeError):
        node.items = ()
    assert hash(node) == hash(expr("[ 1,2 ]"))


def test_deep_nesting_does_not_recurse():
    assert isinstance(expr("+".join(["1"] * 5000)), BinaryOp)
    deep = expr("[" * 2000 + "]" * 2000)
    assert isinstance(deep, Vector)


# ---------------------------------------------------------------- syntax errors

@pytest.mark.parametrize("source, line, column, reason", [
    ("a = 1\nb = 2;", 2, 1, "unexpected 'b'; expected one of"),                    # missing ;
    ("module m() {\n  cube();\n", 3, 1, "unexpected end of input"),                # unbalanced {
    ("cube();\n}\n", 2, 1, "unexpected '}'"),                                       # unbalanced }
    ("x = 1 @ 2;", 1, 7, "unexpected character '@'"),                              # bad token
    ("x = 3;\ny = \"abc;\n", 2, 5, "unterminated string"),
    ("x = 3; /* never\nclosed", 1, 8, "unterminated comment"),
    ("include <a.scad\ncube();", 1, 1, "unterminated include statement"),
    ("x = for;", 1, 5, "unexpected 'for'"),                                         # keywords are reserved
    ("cube(1,);", 1, 8, "unexpected ')'"),                                          # no trailing comma in 2021.01
    ("translate() { module m() {} }", 1, 15, "unexpected 'module'"),
    ("{ use <a.scad> }", 1, 3, "unexpected 'use <a.scad>'"),
    ("x = 1 + let(a = 1) a;", 1, 9, "unexpected 'let'"),
])
def test_syntax_errors(source, line, column, reason):
    with pytest.raises(ScadSyntaxError) as info:
        parse(source, filename="bad.scad")
    error = info.value
    assert isinstance(error, SolidgenError)
    assert (error.file, error.line, error.column) == ("bad.scad", line, column)
    message = str(error)
    assert message.startswith(f"bad.scad:{line}:{column}: syntax error: {reason}")
    source_line = source.split("\n")[line - 1]
    assert message.splitlines()[1] == "    " + source_line
    assert message.splitlines()[2] == "    " + " " * (column - 1) + "^"


def test_syntax_error_lists_what_was_expected():
    with pytest.raises(ScadSyntaxError) as info:
        parse("x = 3 +;")
    assert "expected one of" in str(info.value)
    assert "number" in str(info.value) and "identifier" in str(info.value)
    assert "';'" not in str(info.value).splitlines()[0].split("; expected")[1]


def test_syntax_error_is_not_chained_to_lark():
    with pytest.raises(ScadSyntaxError) as info:
        parse("cube(")
    assert info.value.__cause__ is None and info.value.__suppress_context__
