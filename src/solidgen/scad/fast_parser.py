"""A recursive-descent parser for the OpenSCAD source that grammar.lark accepts.

Why: lark's LALR driver costs ~10 us per token in Python, so a 3 MB file of
exported geometry took 15 s.  This parser follows grammar.lark rule for rule
and builds the same AST as build.AstBuilder (same nodes, same positions), but
it only ever *accepts*: on anything else (a syntax error, or input it leaves
to lark, such as very deep nesting or `a.2d`, which only lark's contextual
lexer reads as a member access) it raises NotHandled, and parser.py runs the
lark parser, which remains the reference and the one source of error messages.

The tokenizer is one regular expression; whitespace and comments are skipped
inside each match.  A vector of plain number literals (`[1, -2.5, 3e2]`, the
bulk of exported meshes) is one token, NUMVEC, and a vector of those one
MATRIX token, whose nodes fast_literals builds straight from the text.
"""

from __future__ import annotations

import functools
import re
from typing import Any

from solidgen.scad import ast
from solidgen.scad.fast_literals import (
    MATRIX,
    NUMBER,
    NUMVEC,
    WS,
    Positions,
    matrix,
    numbers,
)
from solidgen.scad.literals import decode_string, directive_path


class NotHandled(Exception):
    """The source is not accepted here: parse it with lark (which may accept it, or says why not)."""


# possessive: a token that fails after a comment must not be retried inside the comment
_SKIP = rf"(?:{WS}++|//[^\n]*+|/\*[\s\S]*?\*/)*+"

_KEYWORDS = frozenset(
    ["module", "function", "if", "else", "let", "for", "each", "assert", "echo", "true", "false", "undef"])

# one alternative per token kind, the frequent ones first; where two could
# match, the order is lark's: number vectors before "[", numbers before "."
# and words, include/use directives before words. A MATRIX (a vector of
# NUMVECs) is tried where this gives "[", with its own expression (`_matrix`):
# compiled into this one it more than doubled the compile, which every run
# that parses a file pays, while only files with `[[` need it.
_TOKEN = re.compile(
    _SKIP + "(?:"
    rf"(?P<NUMVEC>{NUMVEC})"
    rf"|(?P<NUMBER>{NUMBER})"
    r"|(?P<OP>==|!=|<=|>=|\|\||&&|[-+*%^!#?:.,;=<>()\[\]{}]|/(?!\*))"
    r"|(?P<INCLUDE>include[ \t\r\n]*<[^\t\r\n>]*>)"
    r"|(?P<USE>use[ \t\r\n]*<[^\t\r\n>]*>)"
    # an unterminated directive or block comment: left to lark to report
    r"|(?P<BAD>(?:include|use)[ \t\r\n]*<|/\*)"
    r"|(?P<WORD>\$?[A-Za-z0-9_]+)"
    r'|(?P<STRING>"(?:[^"\\]++|\\[\s\S])*+")'
    r"|(?P<END>\Z))"
)
_GROUP = _TOKEN.groupindex
_G_INCLUDE, _G_USE, _G_BAD = _GROUP["INCLUDE"], _GROUP["USE"], _GROUP["BAD"]
_G_NUMVEC, _G_NUMBER, _G_WORD = _GROUP["NUMVEC"], _GROUP["NUMBER"], _GROUP["WORD"]
_G_STRING, _G_OP, _G_END = _GROUP["STRING"], _GROUP["OP"], _GROUP["END"]
_WS_CHARS = frozenset(" \t\r\n\u00a0\udca0")  # what WS matches


@functools.cache
def _matrix() -> re.Pattern[str]:
    """MATRIX, compiled on the first "[" that may start one."""
    return re.compile(MATRIX)

# tokens an expression can start with (FIRST(expr) in grammar.lark)
_EXPR_START = frozenset({"ID", "NUMBER", "STRING", "NUMVEC", "MATRIX", "true", "false", "undef",
                         "(", "[", "+", "-", "!", "function", "let", "assert", "echo"})
# tokens that can follow a whole expression but never continue one
_EXPR_END = frozenset({",", ")", "]", ";", ":"})
_LC_START = frozenset({"for", "each", "if"})
_LC_NODES = (ast.LcFor, ast.LcForC, ast.LcIf, ast.LcLet, ast.LcEach)
_MODULE_ID = frozenset({"ID", "for", "let", "assert", "echo", "each"})
_MODIFIERS = frozenset("!#%*")
# binary operators and their precedence (higher binds tighter), all left-associative
_BINARY = {"||": 1, "&&": 2, "==": 3, "!=": 3, "<": 4, "<=": 4, ">": 4, ">=": 4,
           "+": 5, "-": 5, "*": 6, "/": 6, "%": 6}


def tokenize(source: str) -> tuple[list[str], list[str], list[int]]:
    """Token kinds, texts and start offsets, ending with '$END'.

    Kinds are 'ID', 'NUMBER', 'STRING', 'NUMVEC', 'MATRIX', 'INCLUDE', 'USE', or the
    text itself for keywords and punctuation.

    Raises:
        NotHandled: at a character no token starts with, or an unterminated
            string, comment or include/use directive.
    """
    kinds: list[str] = []
    texts: list[str] = []
    starts: list[int] = []
    add_kind, add_text, add_start = kinds.append, texts.append, starts.append
    keywords = _KEYWORDS
    match = _TOKEN.scanner(source).match
    while True:
        m = match()
        if m is None:
            raise NotHandled("no token here")
        group = m.lastindex
        text = m.group(group)
        if group == _G_OP:
            if text == "[" and _may_start_matrix(source, m.end(group)):
                start = m.start(group)
                vector = _matrix().match(source, start)
                if vector is not None:  # the token the one expression with MATRIX first gives here
                    add_kind("MATRIX")
                    add_text(vector.group())
                    add_start(start)
                    match = _TOKEN.scanner(source, vector.end()).match
                    continue
            add_kind(text)
        elif group == _G_WORD:
            add_kind(text if text in keywords else "ID")
        elif group == _G_NUMBER:
            add_kind("NUMBER")
        elif group == _G_NUMVEC:
            add_kind("NUMVEC")
        elif group == _G_STRING:
            add_kind("STRING")
        elif group == _G_END:
            add_kind("$END")
            add_text("")
            add_start(len(source))
            return kinds, texts, starts
        elif group == _G_INCLUDE:
            add_kind("INCLUDE")
        elif group == _G_USE:
            add_kind("USE")
        else:
            raise NotHandled("unterminated directive or comment")
        add_text(text)
        add_start(m.start(group))


def _may_start_matrix(source: str, after: int) -> bool:
    """Whether the next character past whitespace at `after` (just past a "[") is "[" too."""
    end = len(source)
    while after < end and source[after] in _WS_CHARS:
        after += 1
    return after < end and source[after] == "["


def parse(source: str, filename: str) -> ast.File:
    """The AST lark's parser (with build.AstBuilder) gives for `source`.

    Raises:
        NotHandled: where that parser might not accept the source as this one
            reads it; lark then decides.
    """
    try:
        return _Parser(source, filename).file()
    except RecursionError:
        raise NotHandled("nested too deeply for recursive descent") from None
    except IndexError:  # ran past '$END' on truncated input
        raise NotHandled("unexpected end of input") from None


def _is_lc(node: Any) -> bool:
    return isinstance(node, _LC_NODES)


def _body(child: Any) -> tuple[Any, ...]:
    """A child statement as a tuple: `;` gives (), `{...}` its contents (as build._body)."""
    if child is None:
        return ()
    if isinstance(child, ast.Block):
        return child.body
    return (child,)


class _Parser:
    """One parse: the token lists and a cursor `i`; a method per grammar rule."""

    def __init__(self, source: str, filename: str) -> None:
        self.kinds, self.texts, self.starts = tokenize(source)
        self.filename = filename
        self.positions = Positions(source, filename)
        self.pos_at = self.positions.at
        self.i = 0

    def pos(self) -> ast.Pos:
        """The position of the token at the cursor."""
        return self.pos_at(self.starts[self.i])

    def expect(self, kind: str) -> None:
        if self.kinds[self.i] != kind:
            raise NotHandled(f"expected {kind!r}")
        self.i += 1

    def name(self) -> str:
        if self.kinds[self.i] != "ID":
            raise NotHandled("expected an identifier")
        self.i += 1
        return self.texts[self.i - 1]

    # ------------------------------------------------------------ statements
    def file(self) -> ast.File:
        body = []
        kinds = self.kinds
        while kinds[self.i] != "$END":
            if kinds[self.i] == "USE":
                body.append(ast.Use(directive_path(self.texts[self.i]), pos=self.pos()))
                self.i += 1
                continue
            statement = self.statement()
            if statement is not None:
                body.append(statement)
        return ast.File(self.filename, tuple(body), pos=(self.filename, 1, 1))

    def statement(self) -> Any:
        """`statement` of grammar.lark: None for `;`."""
        kind = self.kinds[self.i]
        if kind == "ID" and self.kinds[self.i + 1] == "=":
            return self.assignment()
        if kind == ";":
            self.i += 1
            return None
        if kind == "{":
            pos = self.pos()
            self.i += 1
            body = []
            while self.kinds[self.i] != "}":
                statement = self.statement()
                if statement is not None:
                    body.append(statement)
            self.i += 1
            return ast.Block(tuple(body), pos=pos)
        if kind == "module":
            pos = self.pos()
            self.i += 1
            name = self.name()
            self.expect("(")
            params = self.parameters()
            self.expect(")")
            return ast.ModuleDef(name, params, _body(self.statement()), pos=pos)
        if kind == "function":
            pos = self.pos()
            self.i += 1
            name = self.name()
            self.expect("(")
            params = self.parameters()
            self.expect(")")
            self.expect("=")
            body = self.expr()
            self.expect(";")
            return ast.FunctionDef(name, params, body, pos=pos)
        if kind == "INCLUDE":
            return self.include()
        return self.module_instantiation()

    def child_statement(self) -> Any:
        """`child_statement`: no definitions; a block holds child statements and assignments."""
        kind = self.kinds[self.i]
        if kind == ";":
            self.i += 1
            return None
        if kind == "{":
            pos = self.pos()
            self.i += 1
            body = []
            kinds = self.kinds
            while kinds[self.i] != "}":
                if kinds[self.i] == "ID" and kinds[self.i + 1] == "=":
                    body.append(self.assignment())
                    continue
                statement = self.child_statement()
                if statement is not None:
                    body.append(statement)
            self.i += 1
            return ast.Block(tuple(body), pos=pos)
        if kind == "INCLUDE":
            return self.include()
        return self.module_instantiation()

    def include(self) -> ast.Include:
        node = ast.Include(directive_path(self.texts[self.i]), pos=self.pos())
        self.i += 1
        return node

    def assignment(self) -> ast.Assignment:
        pos = self.pos()
        name = self.texts[self.i]
        self.i += 2  # the name and "="
        value = self.expr()
        self.expect(";")
        return ast.Assignment(name, value, pos=pos)

    def module_instantiation(self) -> Any:
        kind = self.kinds[self.i]
        pos = self.pos()
        if kind in _MODULE_ID:
            i = self.i
            if self.kinds[i + 1] != "(":
                raise NotHandled("expected '('")
            self.i = i + 2
            args = self.arguments()
            self.expect(")")
            return ast.ModuleCall(self.texts[i], args, _body(self.child_statement()), pos=pos)
        if kind in _MODIFIERS:
            self.i += 1
            return ast.Modifier(kind, self.module_instantiation(), pos=pos)
        if kind == "if":
            self.i += 1
            self.expect("(")
            cond = self.expr()
            self.expect(")")
            then = _body(self.child_statement())
            otherwise = None
            if self.kinds[self.i] == "else":  # dangling else: the innermost if takes it
                self.i += 1
                otherwise = _body(self.child_statement())
            return ast.IfElse(cond, then, otherwise, pos=pos)
        raise NotHandled(f"no statement starts with {kind!r}")

    # -------------------------------------------- parameters and arguments
    def parameters(self) -> tuple[ast.Parameter, ...]:
        """Parameters and commas in any order, no two parameters adjacent."""
        params = []
        kinds = self.kinds
        after_param = False
        while True:
            kind = kinds[self.i]
            if kind == ",":
                self.i += 1
                after_param = False
            elif kind == "ID" and not after_param:
                pos = self.pos()
                name = self.texts[self.i]
                self.i += 1
                default = None
                if kinds[self.i] == "=":
                    self.i += 1
                    default = self.expr()
                params.append(ast.Parameter(name, default, pos=pos))
                after_param = True
            else:
                return tuple(params)

    def arguments(self) -> tuple[ast.Argument, ...]:
        """Arguments and commas, no two arguments adjacent, no comma last (grammar.lark's _argument_list)."""
        args = []
        kinds = self.kinds
        last = ""  # "", "arg" or ","
        while True:
            kind = kinds[self.i]
            if kind == ",":
                self.i += 1
                last = ","
            elif kind in _EXPR_START:
                if last == "arg":
                    raise NotHandled("two arguments without a comma")
                i = self.i
                if kind in _ATOMS and kinds[i + 1] in _EXPR_END:  # `f(1, x)`: one token each
                    self.i = i + 1
                    value = self.atom(kind, i)
                    args.append(ast.Argument(None, value, pos=value.pos))
                elif kind == "ID" and kinds[i + 1] == "=":
                    pos = self.pos()
                    name = self.texts[self.i]
                    self.i += 2
                    args.append(ast.Argument(name, self.expr(), pos=pos))
                else:
                    value = self.expr()
                    args.append(ast.Argument(None, value, pos=value.pos))
                last = "arg"
            elif last == ",":
                raise NotHandled("a comma after the last argument")
            else:
                return tuple(args)

    # ----------------------------------------------------------- expressions
    def expr(self) -> Any:
        """`expr`: the lowest precedence level (function literal, let, assert, echo, ternary)."""
        i = self.i
        kind = self.kinds[i]
        if kind in _ATOMS and self.kinds[i + 1] in _EXPR_END:
            self.i = i + 1
            return self.atom(kind, i)
        if kind == "function":
            pos = self.pos()
            self.i += 1
            self.expect("(")
            params = self.parameters()
            self.expect(")")
            return ast.FunctionLiteral(params, self.expr(), pos=pos)
        if kind == "let":
            pos = self.pos()
            args = self.keyword_arguments()
            return ast.Let(args, self.expr(), pos=pos)
        if kind == "assert" or kind == "echo":
            pos = self.pos()
            args = self.keyword_arguments()
            body = self.expr() if self.kinds[self.i] in _EXPR_START else None
            if kind == "assert":
                return ast.Assert(args, body, pos=pos)
            return ast.Echo(args, body, pos=pos)
        return self.ternary(self.binary(1, self.unary()))

    def keyword_arguments(self) -> tuple[ast.Argument, ...]:
        """`kw ( arguments )`, the keyword at the cursor."""
        self.i += 1
        self.expect("(")
        args = self.arguments()
        self.expect(")")
        return args

    def ternary(self, cond: Any) -> Any:
        if self.kinds[self.i] != "?":
            return cond
        self.i += 1
        then = self.expr()
        self.expect(":")
        return ast.Ternary(cond, then, self.expr(), pos=cond.pos)

    def binary(self, min_precedence: int, left: Any) -> Any:
        """Precedence climbing over `left` (already parsed) for the left-associative operators."""
        kinds = self.kinds
        while True:
            op = kinds[self.i]
            precedence = _BINARY.get(op)
            if precedence is None or precedence < min_precedence:
                return left
            self.i += 1
            right = self.binary(precedence + 1, self.unary())
            left = ast.BinaryOp(op, left, right, pos=left.pos)

    def unary(self) -> Any:
        kind = self.kinds[self.i]
        if kind == "-":
            pos = self.pos()
            self.i += 1
            operand = self.unary()
            if isinstance(operand, ast.Number):  # parser.y folds -literal into a literal
                return ast.Number(-operand.value, pos=pos)
            return ast.UnaryOp("-", operand, pos=pos)
        if kind == "+":
            self.i += 1
            return self.unary()  # unary plus is the identity, as in parser.y
        if kind == "!":
            pos = self.pos()
            self.i += 1
            return ast.UnaryOp("!", self.unary(), pos=pos)
        return self.exponent(self.postfix(self.primary()))

    def exponent(self, base: Any) -> Any:
        """`call "^" unary`: right-associative, and binds tighter than a unary minus on its left."""
        if self.kinds[self.i] != "^":
            return base
        self.i += 1
        return ast.BinaryOp("^", base, self.unary(), pos=base.pos)

    def postfix(self, value: Any) -> Any:
        """Calls, indexing and member access after a primary."""
        kinds = self.kinds
        while True:
            kind = kinds[self.i]
            if kind == "(":
                self.i += 1
                args = self.arguments()
                self.expect(")")
                value = ast.Call(value, args, pos=value.pos)
            elif kind == "[":
                self.i += 1
                index = self.expr()
                self.expect("]")
                value = ast.Index(value, index, pos=value.pos)
            elif kind == "NUMVEC" or kind == "MATRIX":  # `v[3]`, `v[[1, 2]]`: an index
                text = self.texts[self.i]
                index = self.atom(kind, self.i)
                # the one item of `[item]`, no comma (for MATRIX: none after its row)
                if len(index.items) != 1 or "," in text[text.index("]") if kind == "MATRIX" else 0:]:
                    raise NotHandled("not one index in brackets")
                self.i += 1
                value = ast.Index(value, index.items[0], pos=value.pos)
            elif kind == ".":
                self.i += 1
                value = ast.Member(value, self.name(), pos=value.pos)
            else:
                return value

    def primary(self) -> Any:
        i = self.i
        kind = self.kinds[i]
        if kind in _ATOMS:
            self.i = i + 1
            return self.atom(kind, i)
        if kind == "(":
            self.i += 1
            value = self.expr()
            self.expect(")")
            return value
        if kind == "[":
            return self.vector_or_range()
        raise NotHandled(f"no expression starts with {kind!r}")

    def atom(self, kind: str, i: int) -> Any:
        """The node of the one-token primary at index `i`."""
        if kind == "NUMBER":
            return ast.Number(float(self.texts[i]), pos=self.pos_at(self.starts[i]))
        if kind == "ID":
            return ast.Var(self.texts[i], pos=self.pos_at(self.starts[i]))
        if kind == "NUMVEC":
            return ast.Vector(numbers(self.texts[i], self.starts[i], self.positions),
                              pos=self.pos_at(self.starts[i]))
        if kind == "MATRIX":
            return matrix(self.texts[i], self.starts[i], self.positions)
        if kind == "STRING":
            return ast.String(decode_string(self.texts[i]), pos=self.pos_at(self.starts[i]))
        if kind == "true":
            return ast.Bool(True, pos=self.pos_at(self.starts[i]))
        if kind == "false":
            return ast.Bool(False, pos=self.pos_at(self.starts[i]))
        return ast.Undef(pos=self.pos_at(self.starts[i]))

    # -------------------------------------------------- vectors and ranges
    def vector_or_range(self) -> Any:
        """`[` ... `]` (the "[" token at the cursor): a vector, range or list comprehension."""
        pos = self.pos()
        kinds = self.kinds
        self.i += 1
        kind = kinds[self.i]
        if kind == "]" or kind == ",":  # "[" _opt_commas "]"
            while kinds[self.i] == ",":
                self.i += 1
            self.expect("]")
            return ast.Vector((), pos=pos)
        # the first element is an expression or a comprehension, never a parenthesized one
        if kind in _LC_START:
            first = self.lc_elements()
        elif kind == "let":
            first = self.let_either()
        else:
            first = self.expr()
        if kinds[self.i] == ":" and not _is_lc(first):  # also `[let (a = 1) a : 3]`
            return self.range_after(first, pos)
        items = [first]
        while True:
            kind = kinds[self.i]
            if kind == "]":
                break
            if kind != ",":
                raise NotHandled("expected ',' or ']' in a vector")
            self.i += 1
            while kinds[self.i] == ",":
                self.i += 1
            i = self.i
            kind = kinds[i]
            if kind in _ATOMS and kinds[i + 1] in _EXPR_END:
                self.i = i + 1
                items.append(self.atom(kind, i))
            elif kind != "]":
                items.append(self.lc_or_expr())
        self.i += 1
        return ast.Vector(tuple(items), pos=pos)

    def range_after(self, first: Any, pos: ast.Pos) -> ast.Range:
        """`[first : end]` or `[first : step : end]`, the cursor on the first ':'."""
        self.i += 1
        second = self.expr()
        if self.kinds[self.i] == ":":
            self.i += 1
            third = self.expr()
            self.expect("]")
            return ast.Range(first, second, third, pos=pos)
        self.expect("]")
        return ast.Range(first, None, second, pos=pos)

    # --------------------------------------------------- list comprehensions
    def lc_or_expr(self) -> Any:
        """`_lc_or_expr`: a comprehension element, a parenthesized one, or an expression."""
        kinds = self.kinds
        kind = kinds[self.i]
        if kind in _LC_START:
            return self.lc_elements()
        if kind == "let":
            return self.let_either()
        if kind == "(" and (kinds[self.i + 1] in _LC_START or kinds[self.i + 1] == "let"):
            return self.parenthesized_either()
        return self.expr()

    def parenthesized_either(self) -> Any:
        """`( lc_elements )`, or a parenthesized let expression and what follows it."""
        self.i += 1
        if self.kinds[self.i] in _LC_START:
            inner = self.lc_elements()
            self.expect(")")
            return inner
        inner = self.let_either()
        self.expect(")")
        if _is_lc(inner):
            return inner
        # `(let (...) e)` is a primary: go on with postfix and binary operators
        return self.ternary(self.binary(1, self.exponent(self.postfix(inner))))

    def let_either(self) -> Any:
        """`let (args)` then a comprehension (an LcLet) or an expression (a Let expression)."""
        pos = self.pos()
        args = self.keyword_arguments()
        kinds = self.kinds
        kind = kinds[self.i]
        if kind in _LC_START:
            return ast.LcLet(args, self.lc_elements(), pos=pos)
        if kind == "let" or (kind == "(" and (kinds[self.i + 1] in _LC_START
                                               or kinds[self.i + 1] == "let")):
            body = self.let_either() if kind == "let" else self.parenthesized_either()
            if _is_lc(body):
                return ast.LcLet(args, body, pos=pos)
            return ast.Let(args, body, pos=pos)
        return ast.Let(args, self.expr(), pos=pos)

    def lc_elements(self) -> Any:
        """`lc_elements` starting with for, each or if."""
        kind = self.kinds[self.i]
        pos = self.pos()
        self.i += 1
        if kind == "each":
            return ast.LcEach(self.lc_or_expr(), pos=pos)
        if kind == "for":
            self.expect("(")
            args = self.arguments()
            if self.kinds[self.i] == ";":
                self.i += 1
                cond = self.expr()
                self.expect(";")
                update = self.arguments()
                self.expect(")")
                return ast.LcForC(args, cond, update, self.lc_or_expr(), pos=pos)
            self.expect(")")
            return ast.LcFor(args, self.lc_or_expr(), pos=pos)
        # if
        self.expect("(")
        cond = self.expr()
        self.expect(")")
        then = self.lc_or_expr()
        otherwise = None
        if self.kinds[self.i] == "else":  # dangling else: the innermost if takes it
            self.i += 1
            otherwise = self.lc_or_expr()
        return ast.LcIf(cond, then, otherwise, pos=pos)


_ATOMS = frozenset({"NUMBER", "ID", "NUMVEC", "MATRIX", "STRING", "true", "false", "undef"})
