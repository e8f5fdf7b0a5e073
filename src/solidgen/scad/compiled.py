"""Expression closures for the OpenSCAD evaluator: each ast node becomes one Python closure, once.

Function-heavy libraries (BOSL2: list comprehensions, recursion, vector
arithmetic) spend their time in small expressions evaluated millions of times.
A tree walk pays a dispatch on the node type and attribute lookups at every
level; a closure built once per node calls its operands' closures directly.

What is decided once per node rather than per evaluation:
- a call site's argument closures, positional or named, and (per function
  definition) the parameter names and default closures, so binding a call is a
  `dict(zip(names, values))` where no argument is named;
- a function body's tail positions (through ternaries, let, assert and echo):
  a call there of the name the function was called by comes back as a
  `_TailCall`, and the call loops instead of recursing (OpenSCAD 2021.01's tail
  call elimination, by name);
- a builtin call's target, and for the one-argument type tests, math functions
  and len() the result straight from the evaluated argument (the builtin itself
  where the argument is not a number or list, for its exact warning); str(),
  concat() and chr(), which read every argument and never warn, get the values
  without a Call (functions.EAGER);
- let() bindings and list comprehension loops, as plain loops over prebuilt
  (name, closure) pairs in `LocalScope`s.
Semantics and messages stay those of `Expressions` (which handles the rare
forms: `$` calls, ranges, `$children`) and `solidgen.scad.operators`.

A user function called often, and a list comprehension evaluated at statement
level, go one step further: solidgen.scad.codegen writes Python source for them
(locals for parameters, inlined operators, direct calls), using these closures
for whatever it does not write itself.
"""

from __future__ import annotations

import functools
import math
import operator
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from solidgen.scad import ast
from solidgen.scad import operators as ops
from solidgen.scad import utf8
from solidgen.scad.argument_order import ASSERT_PARAMETERS, match
from solidgen.scad.codegen import Generator, loud_defaults, quiet_reads, silent
from solidgen.scad.context import MISSING, LocalScope, Scope
from solidgen.scad.limits import MAX_DEPTH, MAX_LOOP, MAX_TAIL_CALLS
from solidgen.scad.runtime_errors import add_frame
from solidgen.scad.values import UNDEF, FunctionValue, Range, Value, type_name

if TYPE_CHECKING:
    from solidgen.scad.expressions import Expressions

Closure = Callable[[Scope], Value]
Emitter = Callable[[Scope, list], None]  # appends what one list element makes

# number-number operators that cannot fail or warn (/ and ^ have OpenSCAD's own rules; % is C's fmod)
# (the operator module's functions: a third of the time of float.__add__ and the other slot wrappers)
FLOAT_OPS: dict[str, Callable[[float, float], Value]] = {
    "+": operator.add, "-": operator.sub, "*": operator.mul, "<": operator.lt, "<=": operator.le,
    ">": operator.gt, ">=": operator.ge, "==": operator.eq, "!=": operator.ne, "%": ops.fmod,
}
COMPREHENSIONS = frozenset({ast.LcFor, ast.LcIf, ast.LcLet, ast.LcEach, ast.LcForC})
_Undefined = ops.Undefined
is_true = ops.is_true


_TABLES: tuple | None = None


def _builtin_tables() -> tuple:
    """(TYPE_TESTS, Call, LazyArgs, the one-argument math functions, EAGER), imported on first use
    (solidgen.scad.functions imports the operators and values this module sits beside)."""
    global _TABLES
    if _TABLES is None:
        from solidgen.scad.functions import EAGER, TYPE_TESTS, Call, LazyArgs
        from solidgen.scad.functions_math import _UNARY
        _TABLES = (TYPE_TESTS, Call, LazyArgs, _UNARY, EAGER)
    return _TABLES


def _literal(e: object) -> bool:
    return isinstance(e, ast.Number) or (isinstance(e, ast.UnaryOp) and _literal(e.operand))


def _literal_range(e: ast.Range) -> bool:
    return all(_literal(part) for part in (e.start, e.step, e.end) if part is not None)


class _TailCall:
    """A call in tail position of the name being called: its call site and the scope it is in."""

    __slots__ = ("scope", "site")

    def __init__(self, site: Site, scope: Scope) -> None:
        self.site, self.scope = site, scope


class Site:
    """A call site made ready: its ast arguments, position and argument closures."""

    __slots__ = ("args", "closures", "last", "matchings", "order_free", "pos", "positional", "silent", "simple",
                 "values", "written")

    def __init__(self, compiler: Compiler, e: ast.Call) -> None:
        self.args = e.args
        self.pos = e.pos
        self.simple = all(a.name is None for a in e.args)  # no named argument
        # a named argument lands in the frame even when no parameter has its name
        compiler.ev.variable_names.update(a.name for a in e.args if a.name is not None)
        self.closures = [compiler(a.value) for a in e.args]  # source order
        self.positional = self.closures if self.simple else []
        self.values = _values_of(self.positional)  # scope -> the positional values, in order
        self.written = tuple(a.name for a in e.args)
        # at most one argument that could warn or echo: the order they are evaluated in cannot show
        noisy = sum(not silent(a.value) for a in e.args)
        self.order_free = noisy <= 1
        self.silent = noisy == 0  # none could: defaults may be evaluated after them
        self.matchings: dict[tuple[int, bool], tuple] = {}  # (id(params), quiet) -> see matching()
        self.last: tuple = (None, None, None)  # (params, quiet, values in order): the last ordered()

    def ordered(self, params: Params, quiet: bool) -> Callable[[Scope], list[Value]]:
        """scope -> the positional values evaluated in OpenSCAD's order for `params` (matching()'s
        fourth), the last one kept at hand: a site mostly calls one function."""
        last = self.last
        if last[0] is not params or last[1] is not quiet:
            last = self.last = (params, quiet, self.matching(params, quiet)[3])
        return last[2]

    def matching(self, params: Params, quiet: bool) -> tuple:
        """(params, the arguments' Matching against them, (name, closure) pairs in evaluation order,
        scope -> the positional values evaluated in that order but listed as written, the (name,
        default closure) pairs a call evaluates first, those a tail call leaves out)."""
        key = (id(params), quiet)
        found = self.matchings.get(key)
        if found is None:
            matched = match(self.written, params.names, None, quiet)
            closures = self.closures
            order = [index for _, index in matched.evaluate]
            given = {name for name, _ in matched.evaluate}
            noisy = set(params.noisy)
            found = self.matchings[key] = (
                params, matched, tuple((name, closures[index]) for name, index in matched.evaluate),
                self.values if self.order_free else _values_in(closures, order),
                # the defaults evaluated before the arguments: those left out, and the noisy ones
                tuple((name, default) for name, default in params.pairs if name not in given or name in noisy),
                # a tail call's: those it leaves out
                tuple((name, default) for name, default in params.pairs if name not in given))
        return found


def _values_in(closures: list[Closure], order: list[int]) -> Callable[[Scope], list[Value]]:
    """scope -> the values of the first len(order) closures, evaluated in `order` (indices), listed as written."""
    if order == sorted(order):
        return _values_of(closures[:len(order)])
    if order == [1, 0]:
        a, b = closures[:2]

        def two(scope: Scope) -> list[Value]:
            second = b(scope)
            return [a(scope), second]
        return two
    steps = [(index, closures[index]) for index in order]
    count = len(order)

    def values(scope: Scope) -> list[Value]:
        out: list[Value] = [None] * count  # type: ignore[list-item]
        for index, closure in steps:
            out[index] = closure(scope)
        return out
    return values


def _values_of(closures: list[Closure]) -> Callable[[Scope], list[Value]]:
    if not closures:
        return lambda scope: []
    if len(closures) == 1:
        a = closures[0]
        return lambda scope: [a(scope)]
    if len(closures) == 2:
        a, b = closures
        return lambda scope: [a(scope), b(scope)]
    if len(closures) == 3:
        a, b, c = closures
        return lambda scope: [a(scope), b(scope), c(scope)]
    return lambda scope: [c(scope) for c in closures]


class Params:
    """A parameter list made ready: names, (name, default closure or None) pairs."""

    __slots__ = ("count", "names", "nameset", "noisy", "pairs", "params", "unique")

    def __init__(self, compiler: Compiler, params: tuple) -> None:
        self.params = params  # kept alive: the cache is keyed by its id
        pairs = [(p if isinstance(p, tuple) else (p.name, p.default)) for p in params]
        self.names = tuple(name for name, _ in pairs)
        self.nameset = frozenset(self.names)
        self.count = len(self.names)
        self.unique = len(self.nameset) == self.count
        self.pairs = tuple((name, None if default is None else compiler(default)) for name, default in pairs)
        # the defaults that could warn or echo: OpenSCAD evaluates every default, given or not
        self.noisy = tuple(name for name, default in pairs if default is not None and not silent(default))
        compiler.ev.variable_names.update(self.names)


def _memo(table: dict[int, tuple[Any, Any]], node: Any, make: Callable[[Any], Any]) -> Any:
    """`make(node)` once per node, keyed by id; the node is kept in the table so its id stays its own."""
    entry = table.get(id(node))
    if entry is None:
        entry = table[id(node)] = (node, make(node))
    return entry[1]


def index_value(value: Value, i: Value) -> Value:
    """`value[i]` as OpenSCAD 2021.01 reads it: undef wherever it does not index."""
    if type(i) is not float:
        return UNDEF
    kind = type(value)
    if kind is str and not value.isascii():
        value = utf8.characters(value)  # glib's characters where the string holds invalid bytes
        kind = tuple
    if kind is tuple or kind is str:
        # OpenSCAD truncates toward zero: v[-0.5] is v[0]; nan and inf fail the test
        return value[int(i)] if value and -1.0 < i < len(value) else UNDEF
    if kind is not Range or not math.isfinite(i):
        return UNDEF
    n = int(i)
    # a range's [0], [1], [2] are its begin, step and end (BOSL2's is_range() relies on it)
    return (value.start, value.step, value.end)[n] if 0 <= n < 3 else UNDEF


def spread(ev: Expressions, out: list, inner: list, pos: ast.Pos) -> None:
    """Append what `each` makes of the values in `inner`: a vector's, string's or range's elements,
    nothing of undef, else the value."""
    for value in inner:
        kind = type(value)
        if kind is tuple:
            out.extend(value)
        elif kind is str or kind is Range:
            out.extend(ev.iterate(value, pos))
        elif value is not UNDEF:
            out.append(value)


_MEMBERS = {"x": 0, "y": 1, "z": 2}


def member_value(value: Value, name: str) -> Value:
    """`value.name`: .x .y .z of a vector, .begin .step .end of a range, else undef."""
    if type(value) is tuple:
        i = _MEMBERS.get(name, -1)
        return value[i] if 0 <= i < len(value) else UNDEF
    if type(value) is Range:
        return {"begin": value.start, "step": value.step, "end": value.end}.get(name, UNDEF)
    return UNDEF


class Compiler:
    """Builds and caches (by node identity) the closure of each expression node."""

    def __init__(self, ev: Expressions, handlers: dict[type, Callable[[Any, Any, Scope], Value]]) -> None:
        self.ev = ev
        self.handlers = handlers
        self.cache: dict[int, tuple[object, Closure]] = {}  # id(node) -> (node kept alive, closure)
        self.tails: dict[tuple[int, str], tuple[object, Closure]] = {}  # (id(body), name) -> tail closure
        self.emitters: dict[int, tuple[object, Emitter]] = {}
        self.sites: dict[int, tuple[object, Site]] = {}
        self.params: dict[int, Params] = {}  # id(parameter tuple) -> Params
        self.functions: dict[int, tuple[Any, Params, Closure]] = {}  # id(FunctionDef) -> its Params, body
        self.generator = Generator(self)  # Python code for the functions called often

    def __call__(self, e: Any) -> Closure:
        return _memo(self.cache, e, self._build)

    def _build(self, e: Any) -> Closure:
        kind = type(e)
        if kind is ast.Number:
            number = float(e.value)
            return lambda scope: number
        if kind is ast.String or kind is ast.Bool:
            constant = e.value
            return lambda scope: constant
        if kind is ast.Undef:
            return lambda scope: UNDEF
        if kind is ast.Var:
            return self._special(e) if e.name.startswith("$") else self._var(e)
        if kind is ast.BinaryOp:
            return self._binary(e)
        if kind is ast.UnaryOp:
            return self._unary(e)
        if kind is ast.Ternary:
            return self._ternary(e)
        if kind is ast.Index:
            return self._index(e)
        if kind is ast.Vector:
            return self._vector(e)
        if kind is ast.Range:
            return self._range(e)
        if kind is ast.Call:
            return self._call(e)
        if kind is ast.Let:
            build, body = self.let_builder(e.args, e.pos), self(e.body)
            return lambda scope: body(build(scope))
        if kind is ast.Member:
            return self._member(e)
        if kind is ast.FunctionLiteral:
            params, body = tuple((p.name, p.default) for p in e.params), e.body
            return lambda scope: FunctionValue(params, body, scope)
        if kind is ast.Assert:
            return self._assert(e)
        if kind is ast.Echo:
            return self._echo(e)
        handler, ev = self.handlers[kind], self.ev
        return lambda scope: handler(ev, e, scope)

    # ------------------------------------------------------------------ variables

    def _var(self, e: ast.Var) -> Closure:
        name, ev = e.name, self.ev

        def var(scope: Scope) -> Value:
            s: Scope | None = scope
            while s is not None:
                variables = s.vars
                if name in variables:
                    return variables[name]
                s = s.parent
            ev.warn(f"Ignoring unknown variable '{name}'", e.pos)
            return UNDEF
        return var

    def _special(self, e: ast.Var) -> Closure:
        """A `$` variable: dynamic, through each frame's caller."""
        ev, name = self.ev, e.name
        if name == "$children":
            handler = self.handlers[ast.Var]
            return lambda scope: handler(ev, e, scope)

        def special(scope: Scope) -> Value:
            s: Scope | None = scope
            while s is not None:
                value = s.vars.get(name, MISSING)
                if value is not MISSING:
                    return value
                s = s.caller if s.caller is not None else s.parent
            if name == "$parent_modules" and ev.stack:
                return float(len(ev.stack))  # see Expressions._var
            ev.warn(f"Ignoring unknown variable '{name}'", e.pos)
            return UNDEF
        return special

    # ------------------------------------------------------------------ operators

    def _binary(self, e: ast.BinaryOp) -> Closure:
        ev, op = self.ev, e.op
        left, right = self(e.left), self(e.right)
        if op == "&&":
            def both(scope: Scope) -> Value:
                a = left(scope)
                if not (a if type(a) is bool else is_true(a)):
                    return False
                b = right(scope)
                return b if type(b) is bool else is_true(b)
            return both
        if op == "||":
            def either(scope: Scope) -> Value:
                a = left(scope)
                if a if type(a) is bool else is_true(a):
                    return True
                b = right(scope)
                return b if type(b) is bool else is_true(b)
            return either
        fast, apply, pos = FLOAT_OPS.get(op), ops.APPLY[op], e.pos

        def undefined(result: Any, scope: Scope) -> Value:
            for message in result.logged:  # OpenSCAD logs these on the spot, without a place
                ev.unplaced_warning(message)
            ev.local_warner(pos, scope)(result.reason)
            return UNDEF

        # OpenSCAD 2021.01 (built with GCC) evaluates the right operand first: its warnings come first
        if fast is None:
            def other(scope: Scope) -> Value:
                b = right(scope)
                result = apply(left(scope), b)
                return undefined(result, scope) if type(result) is _Undefined else result
            return other

        def arithmetic(scope: Scope) -> Value:
            b = right(scope)
            a = left(scope)
            if type(a) is float and type(b) is float:
                return fast(a, b)
            result = apply(a, b)
            return undefined(result, scope) if type(result) is _Undefined else result
        return arithmetic

    def _unary(self, e: ast.UnaryOp) -> Closure:
        ev, op, operand = self.ev, e.op, self(e.operand)
        if op == "!":
            def negation(scope: Scope) -> Value:
                value = operand(scope)
                return not value if type(value) is bool else not is_true(value)
            return negation
        if op != "-":
            unary, pos = ops.unary, e.pos
            return lambda scope: unary(op, operand(scope), ev.local_warner(pos, scope))
        negate, pos = ops.negate, e.pos

        def minus(scope: Scope) -> Value:
            value = operand(scope)
            if type(value) is float:
                return -value
            result = negate(value)
            if type(result) is _Undefined:
                ev.local_warner(pos, scope)(result.reason)
                return UNDEF
            return result
        return minus

    def _ternary(self, e: ast.Ternary) -> Closure:
        cond, then, otherwise = self(e.cond), self(e.then), self(e.otherwise)

        def ternary(scope: Scope) -> Value:
            c = cond(scope)
            return then(scope) if (c if type(c) is bool else is_true(c)) else otherwise(scope)
        return ternary

    def _index(self, e: ast.Index) -> Closure:
        value_of, index_of = self(e.value), self(e.index)
        return lambda scope: index_value(value_of(scope), index_of(scope))

    def _range(self, e: ast.Range) -> Closure:
        """`[start:end]` or `[start:step:end]`, with OpenSCAD's complaints about its direction."""
        start_of, end_of = self(e.start), self(e.end)
        step_of = None if e.step is None else self(e.step)
        make = self.range_maker(e)
        if step_of is None:
            return lambda scope: make(start_of(scope), 1.0, end_of(scope))
        return lambda scope: make(start_of(scope), step_of(scope), end_of(scope))

    def range_maker(self, e: ast.Range) -> Callable[[Value, Value, Value], Value]:
        """The range `e` makes of its start, step (1 where `e` has none) and end values."""
        ev, pos, stepless = self.ev, e.pos, e.step is None
        literal = not stepless and _literal_range(e)  # OpenSCAD checks only literal ranges

        def make_range(start: Value, step: Value, end: Value) -> Value:
            if not (isinstance(start, float) and isinstance(step, float) and isinstance(end, float)):
                return UNDEF
            if stepless and start > end:
                # once per place, however often the range is evaluated (as OpenSCAD logs it)
                ev.deprecate("Using ranges of the form [begin:end] with begin value greater than the end value "
                             "is deprecated", pos)
                start, end = end, start
            elif literal:
                if step < 0 and start < end:
                    ev.warn("begin is smaller than the end, but step is negative", pos)
                elif step > 0 and start > end:
                    ev.warn("begin is greater than the end, but step is positive", pos)
            return Range(start, step, end)
        return make_range

    def _member(self, e: ast.Member) -> Closure:
        value_of, name = self(e.value), e.name
        return lambda scope: member_value(value_of(scope), name)

    # ------------------------------------------------------------------ vectors and comprehensions

    def _vector(self, e: ast.Vector) -> Closure:
        items = e.items
        if not any(type(item) in COMPREHENSIONS for item in items):
            closures = [self(item) for item in items]
            if not closures:
                return lambda scope: ()
            if len(closures) == 1:
                only = closures[0]
                return lambda scope: (only(scope),)
            if len(closures) == 2:
                a, b = closures
                return lambda scope: (a(scope), b(scope))
            if len(closures) == 3:
                a, b, c = closures
                return lambda scope: (a(scope), b(scope), c(scope))
            return lambda scope: tuple([c(scope) for c in closures])
        return self._statement_level(e, self._comprehension(items))

    def _comprehension(self, items: tuple) -> Closure:
        emitters = [self.emitter(item) for item in items]
        if len(emitters) == 1:
            emit = emitters[0]

            def single(scope: Scope) -> Value:
                out: list[Value] = []
                emit(scope, out)
                return tuple(out)
            return single

        def vector(scope: Scope) -> Value:
            out: list[Value] = []
            for emit in emitters:
                emit(scope, out)
            return tuple(out)
        return vector

    def _statement_level(self, e: ast.Vector, closure: Closure) -> Closure:
        """A list comprehension evaluated in a file's or module's scope (an assignment, an argument)
        runs as generated code: it is evaluated there once, its loop perhaps long. Inside a function
        body (a LocalScope) it stays a closure, generated with the function when that is called often."""
        generator = self.generator

        def comprehension(scope: Scope) -> Value:
            if type(scope) is not Scope:
                return closure(scope)
            generated = generator.expression(e)
            return closure(scope) if generated is None else generated(scope)
        return comprehension

    def emitter(self, item: Any) -> Emitter:
        return _memo(self.emitters, item, self._build_emitter)

    def _build_emitter(self, item: Any) -> Emitter:
        kind, ev = type(item), self.ev
        if kind not in COMPREHENSIONS:
            value = self(item)
            return lambda scope, out: out.append(value(scope))
        if kind is ast.LcFor:
            if len(item.args) == 1 and item.args[0].name is not None:
                return self._for_one(item)
            body, args, pos = self.emitter(item.body), item.args, item.pos

            def for_many(scope: Scope, out: list) -> None:
                for inner in ev.comprehension_scopes(args, scope, pos):
                    body(inner, out)
            return for_many
        if kind is ast.LcIf:
            cond, then = self(item.cond), self.emitter(item.then)
            if item.otherwise is None:
                def when(scope: Scope, out: list) -> None:
                    if is_true(cond(scope)):
                        then(scope, out)
                return when
            otherwise = self.emitter(item.otherwise)

            def either(scope: Scope, out: list) -> None:
                if is_true(cond(scope)):
                    then(scope, out)
                else:
                    otherwise(scope, out)
            return either
        if kind is ast.LcLet:
            build, body = self.let_builder(item.args, item.pos), self.emitter(item.body)
            return lambda scope, out: body(build(scope), out)
        if kind is ast.LcEach:
            body, pos = self.emitter(item.body), item.pos

            def each(scope: Scope, out: list) -> None:
                inner: list[Value] = []
                body(scope, inner)
                spread(ev, out, inner, pos)
            return each
        return self._c_for(item)

    def _for_one(self, item: ast.LcFor) -> Emitter:
        """`for (name = values) body`: one scope for the whole loop, its variable set anew each time
        (OpenSCAD 2021.01 does so: function literals made in the loop all see the last value)."""
        ev, pos, body = self.ev, item.pos, item.body
        name, values_of = item.args[0].name, self(item.args[0].value)
        ev.variable_names.add(name)
        iterate = ev.iterate

        def loop_values(scope: Scope) -> Any:
            values = values_of(scope)
            return values if type(values) is tuple else iterate(values, pos)

        body_kind = type(body)
        if body_kind not in COMPREHENSIONS:
            run = self(body)

            def for_each(scope: Scope, out: list) -> None:
                values = loop_values(scope)
                loop_vars: dict[str, Value] = {}
                inner = LocalScope(scope, loop_vars)
                append = out.append
                for value in values:
                    loop_vars[name] = value
                    append(run(inner))
            return for_each
        if body_kind is ast.LcIf and body.otherwise is None and type(body.then) not in COMPREHENSIONS:
            cond, then = self(body.cond), self(body.then)

            def for_filter(scope: Scope, out: list) -> None:
                values = loop_values(scope)
                loop_vars: dict[str, Value] = {}
                inner = LocalScope(scope, loop_vars)
                for value in values:
                    loop_vars[name] = value
                    c = cond(inner)
                    if c if type(c) is bool else is_true(c):
                        out.append(then(inner))
            return for_filter
        emit = self.emitter(body)

        def for_any(scope: Scope, out: list) -> None:
            values = loop_values(scope)
            loop_vars: dict[str, Value] = {}
            inner = LocalScope(scope, loop_vars)
            for value in values:
                loop_vars[name] = value
                emit(inner, out)
        return for_any

    def _c_for(self, item: ast.LcForC) -> Emitter:
        ev, pos = self.ev, item.pos
        init, cond, body = self.let_builder(item.init, None), self(item.cond), self.emitter(item.body)
        updates = [(arg.name, self(arg.value)) for arg in item.update]
        ev.variable_names.update(arg.name for arg in item.update if arg.name is not None)

        def c_for(scope: Scope, out: list) -> None:
            current = init(scope)
            for _ in range(MAX_LOOP):
                if not is_true(cond(current)):
                    return
                body(current, out)
                # the updates run in order, each one seeing those before it (as let() does)
                updated = LocalScope(current, {})
                for name, value in updates:
                    updated.vars[name] = value(updated)
                current.vars.update(updated.vars)  # one scope, updated in place (as OpenSCAD does)
            raise ev.error("For loop counter exceeded limit", pos)
        return c_for

    def let_builder(self, args: tuple[ast.Argument, ...], pos: ast.Pos | None) -> Callable[[Scope], Scope]:
        """let()'s scope: assignments in order, each seeing those before; OpenSCAD's warnings
        for a repeated name (the first wins) and a value without a name."""
        ev = self.ev
        ev.variable_names.update(arg.name for arg in args if arg.name is not None)
        plan: list[tuple[str, str | None, Closure]] = []
        seen: set[str] = set()
        for arg in args:
            value = self(arg.value)
            if arg.name is None:
                plan.append(("unnamed", None, value))
            elif arg.name in seen:
                plan.append(("duplicate", arg.name, value))
            else:
                seen.add(arg.name)
                plan.append(("set", arg.name, value))
        if len(plan) == 1 and plan[0][0] == "set":
            _, only, value = plan[0]

            def let_one(scope: Scope) -> Scope:
                inner = LocalScope(scope, {})
                inner.vars[only] = value(inner)
                return inner
            return let_one
        if all(step == "set" for step, _, _ in plan):
            pairs = [(name, value) for _, name, value in plan]

            def let_all(scope: Scope) -> Scope:
                inner = LocalScope(scope, {})
                variables = inner.vars
                for name, value in pairs:
                    variables[name] = value(inner)
                return inner
            return let_all

        def let_warning(scope: Scope) -> Scope:
            inner = LocalScope(scope, {})
            for step, name, value in plan:
                if step == "set":
                    inner.vars[name] = value(inner)  # type: ignore[index]
                    continue
                result = value(inner)
                if step == "unnamed":
                    ev.warn(f"Assignment without variable name {ev._fmt.echo_repr(result)}", pos)
                else:
                    ev.warn(f"Ignoring duplicate variable assignment {name} = {ev._fmt.echo_repr(result)}", pos)
            return inner
        return let_warning

    # ------------------------------------------------------------------ echo and assert

    def _assert(self, e: ast.Assert) -> Closure:
        check = self.assert_check(e)
        if e.body is None:
            def assertion(scope: Scope) -> Value:
                check(scope)
                return UNDEF
            return assertion
        body = self(e.body)

        def assert_then(scope: Scope) -> Value:
            check(scope)
            return body(scope)
        return assert_then

    def assert_parts(self, e: ast.Assert) -> tuple[Any, Callable[[Scope], None], Any] | None:
        """(the condition expression, a function raising the failure in a scope, the message
        expression where it must be evaluated when it could warn: see quiet_reads) of an assert
        whose message can wait for a failure, or None (ev.check_assert's case: a message that could
        echo or call a function, or arguments whose matching warns).

        OpenSCAD evaluates the message whether the condition holds or not. A literal, or `str()`
        of variables that are all there, can neither warn nor echo: evaluating it only on failure
        cannot show, and spares building BOSL2's `str("...", list)` on every call."""
        ev, args, pos = self.ev, e.args, e.pos
        matched = match(tuple(arg.name for arg in args), ASSERT_PARAMETERS)
        given = dict(matched.evaluate)
        if matched.warnings or "condition" not in given:
            return None
        message = args[given["message"]].value if "message" in given else None
        if message is not None and quiet_reads(message) is None:
            return None
        text = args[given["condition"]].value
        message_of = None if message is None else self(message)

        def fail(scope: Scope) -> None:
            reason = f"Assertion '{ev._fmt.expr_text(text)}' failed"
            if message_of is not None:
                reason += f": {ev._fmt.echo_repr(message_of(scope))}"
            raise ev.error(reason, pos)
        return text, fail, None if message is None or silent(message) else message

    def message_quiet(self, message: Any) -> Callable[[Scope], bool]:
        """scope -> whether assert message `message` (of quiet_reads' form) can neither warn nor
        echo there: `str` is the builtin, and every variable it reads is there."""
        ev, names = self.ev, quiet_reads(message)

        def quiet(scope: Scope) -> bool:
            if "str" in ev.function_names:
                return False  # a user function may answer to the name
            found = scope.lookup("str")  # so may a variable holding a function
            if found is not MISSING and type(found) is FunctionValue:
                return False
            return all(scope.lookup(name) is not MISSING for name in names)
        return quiet

    def assert_check(self, e: ast.Assert) -> Callable[[Scope], None]:
        parts = self.assert_parts(e)
        if parts is None:
            ev, args, pos = self.ev, e.args, e.pos
            return lambda scope: ev.check_assert(args, scope, pos)
        cond, fail, message = self(parts[0]), parts[1], parts[2]
        if message is None:
            def check(scope: Scope) -> None:
                if not is_true(cond(scope)):
                    fail(scope)
            return check
        quiet, message_of = self.message_quiet(message), self(message)

        def check_loud(scope: Scope) -> None:
            if not is_true(cond(scope)):
                fail(scope)
            elif not quiet(scope):
                message_of(scope)  # evaluated for what it says, as OpenSCAD evaluates it
        return check_loud

    def _echo(self, e: ast.Echo) -> Closure:
        ev, args = self.ev, e.args
        if e.body is None:
            def echo(scope: Scope) -> Value:
                ev.echo(args, scope)
                return UNDEF
            return echo
        body = self(e.body)

        def echo_then(scope: Scope) -> Value:
            ev.echo(args, scope)
            return body(scope)
        return echo_then

    # ------------------------------------------------------------------ calls

    def site(self, e: ast.Call) -> Site:
        return _memo(self.sites, e, lambda call: Site(self, call))

    def parameters(self, params: tuple) -> Params:
        found = self.params.get(id(params))
        if found is None:
            found = self.params[id(params)] = Params(self, params)
        return found

    def _call(self, e: ast.Call) -> Closure:
        ev = self.ev
        site = self.site(e)
        call_literal = self.call_literal
        if type(e.callee) is not ast.Var:
            callee, pos = self(e.callee), e.pos

            def call_value(scope: Scope) -> Value:
                fn = callee(scope)
                if type(fn) is FunctionValue:
                    return call_literal(fn, site, scope, None)
                ev.warn(f"Can't call function on {type_name(fn)}", pos)
                return UNDEF
            return call_value
        name = e.callee.name
        function_names, variable_names, call_user = ev.function_names, ev.variable_names, self.call_user
        builtin = self._builtin(e, name)
        if name.startswith("$"):
            def call_special(scope: Scope) -> Value:
                if type(scope.lookup(name)) is FunctionValue:
                    ev.warn("Can't call function on dynamically scoped variable", site.pos)
                    return UNDEF
                user = scope.function(name)
                return builtin(scope) if user is None else call_user(user, site, scope)
            return call_special

        def call(scope: Scope) -> Value:
            # OpenSCAD 2021.01 looks for a variable holding a function first: a parameter or
            # let() named like a function (BOSL2's `f(x)` with `f` an argument) hides the function
            s: Scope | None = scope if name in variable_names else None
            while s is not None:
                variables = s.vars
                if name in variables:
                    value = variables[name]
                    if type(value) is FunctionValue:
                        ev.calls.append((name, site.pos))
                        try:
                            return call_literal(value, site, scope, name)
                        finally:
                            ev.calls.pop()
                    break
                s = s.parent
            if name in function_names:  # some scope defines a function of this name
                s = scope.home or scope
                while s is not None:
                    functions = s.functions
                    if name in functions:
                        return call_user(functions[name], site, scope)
                    s = s.parent
            return builtin(scope)
        return call

    def _builtin(self, e: ast.Call, name: str) -> Closure:
        """The call of builtin `name` at `e` (or OpenSCAD's warning where there is none)."""
        ev, pos = self.ev, e.pos
        if name == "parent_module":
            return lambda scope: ev.parent_module(e, scope)
        if name == "is_undef" and len(e.args) == 1 and isinstance(e.args[0].value, ast.Var):
            # OpenSCAD looks the variable up without warning that it is unknown
            looked_up = e.args[0].value.name

            def is_undef(scope: Scope) -> Value:
                value = scope.lookup(looked_up)
                return value is MISSING or value is UNDEF
            return is_undef
        builtin = ev.builtin_function(name)
        if builtin is None:
            def unknown(scope: Scope) -> Value:
                ev.warn(f"Ignoring unknown function '{name}'", pos)
                return UNDEF
            return unknown
        # each closure below is a TRACE frame of OpenSCAD's: what stops inside it (an argument's
        # failed assertion, a hard warning of its own) names it on the way out (add_frame)
        TYPE_TESTS, _, LazyArgs, _UNARY, EAGER = _builtin_tables()
        # OpenSCAD 2021.01's builtins read their arguments by index, in the order written, names or not
        closures = [self(a.value) for a in e.args]
        calls, frame = ev.calls, (name, pos)

        def framed(answer: Callable[[Any], Value], arguments: Callable[[Scope], Any]) -> Closure:
            """`answer(arguments(scope))` as a call frame."""
            def builtin_call(scope: Scope) -> Value:
                try:
                    return answer(arguments(scope))
                except BaseException as stopped:
                    add_frame(stopped, len(calls), frame)
                    raise
            return builtin_call

        eager = EAGER.get(builtin)
        if eager is not None:  # every argument read, in order: evaluated here, no Call made
            return framed(eager, _values_of(closures))
        invoke = self.builtin_invoker(e, builtin)
        general = framed(invoke, functools.partial(LazyArgs.bound, closures))
        if len(closures) != 1:
            return general
        # one argument, which these builtins always read: evaluate it, answer directly
        argument = closures[0]
        test = TYPE_TESTS.get(name)
        if test is not None:
            return framed(test, argument)
        # these two answer a number or a vector inline (a call less), so they are frames of their own
        unary = _UNARY.get(name)
        if unary is not None:
            def math_call(scope: Scope) -> Value:
                try:
                    value = argument(scope)
                    return float(unary(value)) if type(value) is float else invoke([value])
                except BaseException as stopped:
                    add_frame(stopped, len(calls), frame)
                    raise
            return math_call
        if name == "len":
            def length(scope: Scope) -> Value:
                try:
                    value = argument(scope)
                    kind = type(value)
                    return float(len(value)) if kind is tuple or (kind is str and value.isascii()) else invoke([value])
                except BaseException as stopped:
                    add_frame(stopped, len(calls), frame)
                    raise
            return length
        return general

    def builtin_invoker(self, e: ast.Call, builtin: Callable[..., Value]) -> Callable[[Any], Value]:
        """Builtin `builtin` called at `e` with the argument values given (a list or LazyArgs),
        in the order written, its warnings placed at the call."""
        ev, pos = self.ev, e.pos
        Call = _builtin_tables()[1]
        names = [a.name for a in e.args]
        directory, warn, log = ev.call_directory(pos), ev.warner(pos), ev.unplaced_warning
        prepared, root = Call.prepared, ev.main_dir
        return lambda args: builtin(prepared(args, warn, pos, log, names, directory, root))

    def tail(self, e: Any, name: str | None) -> Closure:
        """A function body's closure: a call in tail position (through ternaries, let, assert and echo)
        that names `name`, the name the function was called by, gives a _TailCall.

        OpenSCAD 2021.01 eliminates tail calls by name, not by what the name means: a function
        literal called as `target_func` whose body tail-calls another `target_func` (BOSL2's
        f_2arg() factories inside ival()) loops on itself there, so it does here too.
        """
        if name is None:
            return self(e)
        key = (id(e), name)
        entry = self.tails.get(key)
        if entry is not None:
            return entry[1]
        made = self._build_tail(e, name)
        self.tails[key] = (e, made)
        return made

    def _build_tail(self, e: Any, name: str) -> Closure:
        kind = type(e)
        if kind is ast.Ternary:
            cond, then, otherwise = self(e.cond), self.tail(e.then, name), self.tail(e.otherwise, name)

            def ternary(scope: Scope) -> Value:
                c = cond(scope)
                return then(scope) if (c if type(c) is bool else is_true(c)) else otherwise(scope)
            return ternary
        if kind is ast.Let:
            build, body = self.let_builder(e.args, e.pos), self.tail(e.body, name)
            return lambda scope: body(build(scope))
        if kind is ast.Assert and e.body is not None:
            check, body = self.assert_check(e), self.tail(e.body, name)

            def assert_then(scope: Scope) -> Value:
                check(scope)
                return body(scope)
            return assert_then
        if kind is ast.Echo and e.body is not None:
            ev, args, body = self.ev, e.args, self.tail(e.body, name)

            def echo_then(scope: Scope) -> Value:
                ev.echo(args, scope)
                return body(scope)
            return echo_then
        if kind is ast.Call and type(e.callee) is ast.Var and e.callee.name == name:
            site = self.site(e)
            return lambda scope: _TailCall(site, scope)
        return self(e)

    def bind(self, params: Params, site: Site, caller: Scope, parent: Scope, quiet: bool) -> Scope:
        """A call's frame as OpenSCAD 2021.01 makes it: every parameter's default first (evaluated
        in the definition's scope; a literal one only where the call leaves it out), then the
        arguments matched to parameters (its warnings; none where `quiet`: a tail call bound
        before) and evaluated in OpenSCAD's order (see argument_order)."""
        ev = self.ev
        if ev.libraries and parent is not None:
            library = ev.file_scope(parent)
            if id(library) in ev.libraries and ev.file_scope(caller) is not library:
                # a call from outside into a used library sees the library's $ variables: the general path
                frame = Scope(parent=parent, caller=caller)
                ev.bind(params.params, site.args, caller, frame, site.pos, quiet)
                return frame
        _, matched, steps, _, defaults, _ = site.matching(params, quiet)
        variables = {name: UNDEF if default is None else default(parent) for name, default in defaults}
        if matched.warnings:
            self.ev.warn_matching(matched.warnings, site.pos, caller)
        for name, closure in steps:
            variables[name] = closure(caller)
        return LocalScope(parent, variables, caller)

    def tail_frame(self, params: Params, site: Site, caller: Scope, parent: Scope, quiet: bool) -> Scope:
        """The frame of a tail call, as OpenSCAD 2021.01's prepareTailCallContext makes it: the
        arguments matched once per call site (warning then), the parameters they leave out given
        defaults evaluated once per call site where the tail call is, then the arguments evaluated."""
        ev = self.ev
        _, matched, steps, _, _, left_out = site.matching(params, quiet)
        if matched.warnings:
            self.ev.warn_matching(matched.warnings, site.pos, caller)
        variables = ev.tail_defaults(site.args, left_out, caller)
        for name, closure in steps:
            variables[name] = closure(caller)
        return LocalScope(parent, variables, caller)

    def call_user(self, fn: Any, site: Site, caller: Scope) -> Value:
        """Call user function `fn` (a UserFunction) from `site`; tail calls of its name loop here."""
        ev, definition = self.ev, fn.definition
        ev.calls.append((definition.name, site.pos))
        try:
            ev.depth += 1
            if ev.depth > MAX_DEPTH:
                ev.depth = 0
                raise ev.recursion_error(definition.name, site.pos)
            try:
                ready = self.functions.get(id(definition))
                if ready is None:
                    ready = self.functions[id(definition)] = (
                        definition, self.parameters(definition.params), self.tail(definition.body, definition.name))
                _, params, body = ready
                parent, quiet = fn.scope, False
                library = self.library_of(fn)
                generated = fn.generated
                if generated is MISSING:
                    generated = self.generator.instance(fn)
                names, count = params.names, params.count
                for iteration in range(MAX_TAIL_CALLS):
                    if iteration:
                        frame = self.tail_frame(params, site, caller, parent, quiet)
                    elif site.simple and len(site.args) <= count and (
                            library is None or ev.file_scope(caller) is library):
                        # no parameter named, none too many: nothing to warn of
                        if generated is not None and (
                                site.silent or generated.quiet or not loud_defaults(generated, parent)):
                            # its frame is its Python locals, its caller `caller`; it gives the
                            # parameters left out their defaults, and evaluates the noisy ones
                            values = (site.values if site.order_free else site.ordered(params, quiet))(caller)
                            return generated(caller, ev.depth, *values)
                        if generated is None and not params.noisy:
                            # no default to evaluate first: those left out are literals
                            values = (site.values if site.order_free else site.ordered(params, quiet))(caller)
                            frame = LocalScope(parent, dict(zip(names, values)) if len(values) == count
                                               else self.defaults_after(params, values, parent), caller)
                        else:
                            frame = self.bind(params, site, caller, parent, quiet)
                    else:
                        frame = self.bind(params, site, caller, parent, quiet)
                    variables = frame.vars
                    if generated is not None and type(frame) is LocalScope and len(variables) == count:
                        # bound (and warned) here, every argument a parameter: the generated code runs it
                        return generated(caller, ev.depth, *[variables[name] for name in names], _n=iteration,
                                         _b=True)
                    value = body(frame)
                    if type(value) is not _TailCall:
                        return value
                    site, caller = value.site, value.scope
                    quiet = ev.tail_bound(site.args)
                    if generated is None and fn.generated is MISSING:  # each iteration counts as a call
                        generated = self.generator.instance(fn)
                raise ev.error(f"Recursion detected calling function '{definition.name}'", definition.pos)
            finally:
                ev.depth -= 1
        finally:
            ev.calls.pop()

    @staticmethod
    def defaults_after(params: Params, values: list[Value], parent: Scope) -> dict[str, Value]:
        """The variables of a call giving the first len(values) parameters, the rest their (literal) defaults."""
        variables = dict(zip(params.names, values))
        for name, default in params.pairs[len(values):]:
            if name not in variables:
                variables[name] = UNDEF if default is None else default(parent)
        return variables

    def library_of(self, fn: Any) -> Scope | None:
        """The used library's file scope user function `fn` lies in (None: none), found once:
        a library's scope is made before its functions."""
        library = fn.library
        if library is MISSING:
            ev = self.ev
            found = ev.file_scope(fn.scope) if ev.libraries else None
            library = fn.library = found if found is not None and id(found) in ev.libraries else None
        return library

    def call_literal(self, fn: FunctionValue, site: Site, caller: Scope, name: str | None) -> Value:
        """Call a function literal; `name` is the variable it was called through (None: an expression)."""
        ev = self.ev
        shown = name or "function literal"  # OpenSCAD's messages name the variable
        call_pos = site.pos
        ev.depth += 1
        if ev.depth > MAX_DEPTH:
            ev.depth = 0
            raise ev.recursion_error(shown, call_pos, call_on_stack=name is not None)
        try:
            params = self.parameters(fn.params)
            body = self.tail(fn.body, name)
            parent = fn.scope
            frame = self.bind(params, site, caller, parent, False)
            for _ in range(MAX_TAIL_CALLS):
                value = body(frame)
                if type(value) is not _TailCall:
                    return value
                site, caller = value.site, value.scope
                frame = self.tail_frame(params, site, caller, parent, ev.tail_bound(site.args))
            raise ev.error(f"Recursion detected calling function '{shown}'", call_pos)
        finally:
            ev.depth -= 1
