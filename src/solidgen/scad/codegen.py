"""Python source generated per OpenSCAD user function, compiled once with `compile()` (and kept
compiled on disk for the next run: `code_cache`).

The closures of solidgen.scad.compiled still pay a Python call per ast node and
a dict lookup through a chain of scopes per variable. For a function called
often (GENERATE_AFTER calls of its definition, or the first where its body holds a
loop: that call may be the long one), this module writes one Python function
instead, in which

- parameters, let() bindings and comprehension loop variables are Python locals;
  a parameter a call leaves out gets its default (evaluated in the definition's
  scope, as Compiler.bind does) before the function's loop; a default that could
  warn or echo is evaluated whether given or not, as OpenSCAD evaluates every default,
  and a call whose arguments could warn or echo too goes through the closures
  (OpenSCAD evaluates the defaults first); a tail call's left-out defaults are
  evaluated once per call site, where it is, as OpenSCAD does;
  a variable of the defining scopes is read from the definition's scope dict
  (the closures' lookup, and its warning, where it is not there);
- operators are inlined behind a type guard, with the operators module's general
  path as fallback (the same values and warnings); the right operand is evaluated
  first, as OpenSCAD 2021.01 does;
- a call by name is resolved as the closures resolve it (a variable holding a
  function hides the function, then the user function, then the builtin), once
  per call site and definition scope, and a user function whose code is generated is
  called directly where no argument would warn (no more positional arguments than
  parameters; named ones, passed as Python keywords, each naming a parameter after
  the positional ones, none twice, none `$`); where two or more arguments could warn
  or echo, they are evaluated in OpenSCAD's order (argument_order); the recursion depth
  travels as an argument; a call's frame joins an error's TRACE lines as the error
  leaves it (the closures' call stack `ev.calls` stays as it is);
- a positional call of a small function without loops (BOSL2's is_finite, is_nan,
  default: most of the calls its code makes) runs that function's body written in
  place, its parameters the arguments' atoms; a guard read once per call site and
  definition scope checks that the name resolves there to that definition, defined
  in the same scope (so the body reads the same variables and calls the same
  functions); where it does not, the closures make the call;
- a call in tail position of the function's own name loops (OpenSCAD's tail call
  elimination by name);
- inside a comprehension loop, what a builtin's name resolves to and the reads of the
  definition scope's variables are done once, before the outermost loop (neither can
  change while the function runs); a loop over a range written in place, `[a:b]` or
  `[a:1:b]`, goes through its values without a Range made where they are whole numbers;
- assert()'s condition is code too; its failure (message, ERROR) is the closures'.

A list comprehension evaluated at statement level (a file's or module's scope: an
assignment, an argument) is generated the same way on its first evaluation, as a
function of that scope: it runs once there, over perhaps 10^6 elements.

Anything else (`$` variables, echo arguments, C-style for, calls whose arguments
warn, ...) runs the existing closure of the node in a LocalScope made of the
locals visible there, whose caller is the scope the function was called from: the
same lookups, lexical and dynamic, as the closures' chain of frames. A body that
holds a function literal (which would capture such a scope), `$` parameters, a
let() that warns, or a tail call with named or too many arguments is not generated.
"""

from __future__ import annotations

import math
import os
import warnings
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

from solidgen.scad import ast
from solidgen.scad import operators as ops
from solidgen.scad.argument_order import iteration_order
from solidgen.scad.code_cache import compiled
from solidgen.scad.context import MISSING, LocalScope, Scope, UserFunction
from solidgen.scad.limits import MAX_DEPTH, MAX_RANGE, MAX_TAIL_CALLS
from solidgen.scad.runtime_errors import add_frame
from solidgen.scad.values import UNDEF, FunctionValue

if TYPE_CHECKING:
    from solidgen.scad.compiled import Compiler

GENERATE_AFTER = 3  # calls of one function definition before its Python code is generated
MAX_SOURCE_LINES = 4000  # a bigger body stays with the closures (compile() time)
_FALLBACK: Any = object()  # a call site's target: the closure of the call
_BUILTIN: Any = object()  # a call site's target: the builtin, generated inline
_COUNTED = 4096  # loops over [a:b] within [0:_COUNTED-1] go through a slice of one tuple of those numbers
INLINE_NODES = 48  # the most ast nodes of a function body written in place of its calls
INLINE_DEPTH = 3  # the most bodies written in place one inside another
INLINE_BUDGET = 240  # the most ast nodes written in place in one generated function, all told
_INLINE_KINDS = frozenset((ast.Number, ast.String, ast.Bool, ast.Undef, ast.Var, ast.BinaryOp, ast.UnaryOp,
                           ast.Ternary, ast.Index, ast.Member, ast.Vector, ast.Range, ast.Call, ast.Argument,
                           ast.Let, ast.Assert, ast.Echo))
# functions.TYPE_TESTS written as expressions of the tested atom
_TYPE_TESTS = {"is_undef": "{v} is _UNDEF", "is_bool": "type({v}) is bool",
               "is_num": "isinstance({v}, float) and {v} == {v}", "is_string": "isinstance({v}, str)",
               "is_list": "isinstance({v}, tuple)"}
_FAST = frozenset(("+", "-", "*", "<", "<=", ">", ">="))
_COMPARISONS = frozenset(("<", "<=", ">", ">="))
_COMPREHENSIONS = (ast.LcFor, ast.LcIf, ast.LcLet, ast.LcEach, ast.LcForC)


def silent(e: Any) -> bool:
    """Whether evaluating `e` can neither warn nor echo (a literal), so when it is evaluated cannot show."""
    kind = type(e)
    if kind in (ast.Number, ast.String, ast.Bool, ast.Undef, ast.FunctionLiteral):
        return True
    if kind is ast.UnaryOp:
        return e.op in "+-" and type(e.operand) is ast.Number
    if kind is ast.Vector:
        return all(silent(item) for item in e.items)
    return False


def quiet_reads(e: Any) -> tuple[str, ...] | None:
    """The plain variables an expression made of literals, variables, vectors and `str()` calls
    reads (such an expression warns only of a variable that is not there, or where `str` is not
    the builtin); None for any other expression."""
    if silent(e):
        return ()
    kind = type(e)
    if kind is ast.Var:
        return None if e.name.startswith("$") else (e.name,)
    if kind is ast.Vector:
        items = e.items
    elif kind is ast.Call and type(e.callee) is ast.Var and e.callee.name == "str" and all(
            a.name is None for a in e.args):
        items = tuple(a.value for a in e.args)
    else:
        return None
    names: list[str] = []
    for item in items:
        found = quiet_reads(item)
        if found is None:
            return None
        names.extend(found)
    return tuple(dict.fromkeys(names))


def loud_defaults(target: Any, scope: Scope) -> bool:
    """Whether generated function `target`, defined in `scope`, has a default that can warn or echo
    there (OpenSCAD evaluates defaults before the arguments; the generated code after them). Once
    every variable its defaults read is there, that stays so: `target.quiet` then says so at once."""
    if target.loud:
        return True
    if any(scope.lookup(name) is MISSING for name in target.reads):
        return True
    target.quiet = True
    return False


class Unsupported(Exception):
    """A function body the generator leaves to the closures."""


def disabled() -> bool:
    """Whether SOLIDGEN_NO_CODEGEN=1 turns generation off (to compare with the closures alone)."""
    return os.environ.get("SOLIDGEN_NO_CODEGEN", "") not in ("", "0")


class Generator:
    """Generates, compiles and caches the Python function of each user function definition
    (and statement-level comprehension)."""

    def __init__(self, compiler: Compiler) -> None:
        self.compiler = compiler
        self.ev = compiler.ev
        self.enabled = not disabled()
        # id(function definition or expression) -> (it, its factory or None)
        self.templates: dict[int, tuple[Any, Callable | None]] = {}
        self.counts: dict[int, tuple[ast.FunctionDef, int]] = {}  # id(def) -> (def, calls so far)
        self.censuses: dict[int, tuple[ast.FunctionDef, frozenset[type], int]] = {}  # id(def) -> (def, census(body))
        self.small_censuses: dict[int, tuple[ast.FunctionDef, frozenset[type], int]] = {}  # see small_census
        self.globals: dict[str, Any] | None = None  # made on first use: the evaluator is still being set up

    def instance(self, fn: UserFunction) -> Callable | None:
        """`fn`'s generated function (set on `fn`), or None: declined, or not called often enough yet."""
        if not self.enabled:
            fn.generated = None
            return None
        definition = fn.definition
        key = id(definition)
        entry = self.templates.get(key)
        if entry is None:
            count = self.counts.get(key, (definition, 0))[1] + 1
            # a body with a loop is generated on its first call: that call may be the long one
            if count < GENERATE_AFTER and not (count == 1 and not _LOOPS.isdisjoint(self.census(definition)[0])):
                self.counts[key] = (definition, count)
                return None
            entry = self.templates[key] = (definition, self._template(definition))
        factory = entry[1]
        fn.generated = None if factory is None else factory(fn.scope)
        return fn.generated

    def census(self, definition: ast.FunctionDef) -> tuple[frozenset[type], int]:
        """census() of `definition`'s body, taken once."""
        entry = self.censuses.get(id(definition))
        if entry is None:
            entry = self.censuses[id(definition)] = (definition, *census(definition.body))
        return entry[1], entry[2]

    def small_census(self, definition: ast.FunctionDef) -> tuple[frozenset[type], int]:
        """census() of `definition`'s body up to INLINE_NODES nodes (all a call written in place
        needs to know), taken once."""
        entry = self.censuses.get(id(definition)) or self.small_censuses.get(id(definition))
        if entry is None:
            entry = self.small_censuses[id(definition)] = (definition, *census(definition.body, INLINE_NODES))
        return entry[1], entry[2]

    def expression(self, e: Any) -> Callable[[Scope], Any] | None:
        """Generated code of expression `e` as a closure of the scope it is evaluated in, or None."""
        entry = self.templates.get(id(e))
        if entry is None:
            entry = self.templates[id(e)] = (e, self._template(None, e) if self.enabled else None)
        factory, ev = entry[1], self.ev
        if factory is None:
            return None
        return lambda scope: factory(scope)(scope, ev.depth)

    def _template(self, definition: ast.FunctionDef | None, expression: Any = None) -> Callable | None:
        """The factory (definition scope -> generated function) of `definition` (or of `expression`,
        see _Writer), or None."""
        try:
            writer = _Writer(self.compiler, definition, expression)
            source = writer.source()
            if source.count("\n") > MAX_SOURCE_LINES:
                return None
            name = "expression" if definition is None else f"function {definition.name}"
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", SyntaxWarning)
                code = compiled(source, f"<scad {name}>")
        except (Unsupported, SyntaxError, RecursionError, MemoryError, ValueError):
            # compile() refuses nesting past its limits (blocks, indentation, parser stack): the closures run it
            return None
        if self.globals is None:
            self.globals = self._helpers()
        namespace = {**self.globals, **writer.consts}
        exec(code, namespace)  # noqa: S102 - source written by _Writer from the ast
        return namespace["_factory"]

    # ------------------------------------------------------------------ what generated code calls

    def _helpers(self) -> dict[str, Any]:
        from solidgen.scad.compiled import spread

        ev, compiler = self.ev, self.compiler
        undefined_type, apply_of, negate = ops.Undefined, ops.APPLY, ops.negate

        def run_in(closure: Callable, parent: Scope, variables: dict, dyn: Scope, depth: int) -> Any:
            """`closure` of a scope holding the visible locals, at the generated code's depth."""
            saved, ev.depth = ev.depth, depth
            try:
                return closure(LocalScope(parent, variables, dyn))
            finally:
                ev.depth = saved

        def emit_in(emitter: Callable, parent: Scope, variables: dict, dyn: Scope, depth: int, out: list) -> None:
            saved, ev.depth = ev.depth, depth
            try:
                emitter(LocalScope(parent, variables, dyn), out)
            finally:
                ev.depth = saved

        def default_in(closure: Callable, parent: Scope, depth: int) -> Any:
            """A parameter's default: its closure in the definition's scope, at the call's depth."""
            saved, ev.depth = ev.depth, depth
            try:
                return closure(parent)
            finally:
                ev.depth = saved

        def echo_in(args: tuple, parent: Scope, variables: dict, dyn: Scope, depth: int) -> None:
            saved, ev.depth = ev.depth, depth
            try:
                ev.echo(args, LocalScope(parent, variables, dyn))
            finally:
                ev.depth = saved

        def undefined(result: Any, pos: ast.Pos, parent: Scope) -> Any:
            for message in result.logged:  # OpenSCAD logs these on the spot, without a place
                ev.unplaced_warning(message)
            ev.local_warner(pos, parent)(result.reason)
            return UNDEF

        def binary(op: str, a: Any, b: Any, pos: ast.Pos, parent: Scope) -> Any:
            result = apply_of[op](a, b)
            return undefined(result, pos, parent) if type(result) is undefined_type else result

        def minus(value: Any, pos: ast.Pos, parent: Scope) -> Any:
            result = negate(value)
            return undefined(result, pos, parent) if type(result) is undefined_type else result

        def each(out: list, inner: list, pos: ast.Pos) -> None:
            spread(ev, out, inner, pos)

        iterate = ev.iterate
        counted = tuple(map(float, range(_COUNTED)))  # [s:e] for 0 <= s <= e < _COUNTED: a slice of it

        def span(make: Callable, start: Any, end: Any, pos: ast.Pos) -> Any:
            """What a loop over `[start:end]` (or `[start:1:end]`) goes through: for whole numbers
            in order, the values range_values gives, without the Range (make_range would neither
            warn nor swap them)."""
            if type(start) is float and type(end) is float and start <= end and start.is_integer() \
                    and end.is_integer() and -2.0**31 < start and end < 2.0**31 and end - start < MAX_RANGE:
                if math.copysign(1.0, start) == 1.0 or start != 0.0:
                    if 0.0 <= start and end < _COUNTED:
                        return counted[int(start):int(end) + 1]  # BOSL2's [0:1:len(p)-1] and [1:len(p)-1]
                    return map(float, range(int(start), int(end) + 1))  # made as the loop goes
                return (start, *map(float, range(1, int(end) + 1)))  # from -0 (the first is begin itself)
            return iterate(make(start, 1.0, end), pos)

        def hidden(parent: Scope, name: str) -> bool:
            """Whether a variable `name` of the defining scopes holds a function (it hides the function)."""
            s: Scope | None = parent
            while s is not None:
                variables = s.vars
                if name in variables:
                    return type(variables[name]) is FunctionValue
                s = s.parent
            return False

        def resolve(targets: list, k: int, site: tuple, parent: Scope) -> Any:
            """What call site `k` calls from `parent`: _BUILTIN where it was written for the builtin and
            no user function has the name, else the generated function (or _FALLBACK: the closures);
            kept in `targets` unless the user function found may be generated later."""
            name, count, builtin, named, expected, quiet = site
            s: Scope | None = parent.home or parent
            fn = None
            while s is not None and fn is None:
                fn = s.functions.get(name)
                s = s.parent
            if fn is None or builtin:
                target = _BUILTIN if fn is None and builtin else _FALLBACK
            else:
                target = fn.generated
                if target is MISSING:
                    target = self.instance(fn)
                    if target is None and fn.generated is MISSING:
                        return _FALLBACK  # not called often enough yet: ask again next time
                # positional arguments first; a named one must name a parameter after them
                if target is None or count > target.count or any(
                        target.index.get(n, -1) < count for n in named) or (
                        expected is not None and target.names[:count] != expected) or (
                        not quiet and not target.quiet and loud_defaults(target, fn.scope)):
                    target = _FALLBACK
                else:
                    library = compiler.library_of(fn)
                    if library is not None and ev.file_scope(parent) is not library:
                        target = _FALLBACK  # a call into a used library: its $ variables, the closures' path
            targets[k] = target
            return target

        def recursion(definition: ast.FunctionDef, pos: ast.Pos) -> None:  # pos: the call's, as OpenSCAD names it
            ev.depth = 0
            raise ev.recursion_error(definition.name, pos, call_on_stack=False)

        def inlinable(targets: list, k: int, name: str, definition: ast.FunctionDef, parent: Scope) -> bool:
            """Whether call site `k` may run `definition`'s body in place (see _Writer.inline): `name`
            resolves from `parent` to the function of that definition, defined in `parent` itself,
            so the body reads the variables and calls the functions the call would; kept in `targets`."""
            s: Scope | None = parent.home or parent
            fn = None
            while s is not None and fn is None:
                fn = s.functions.get(name)
                s = s.parent
            targets[k] = fn is not None and fn.definition is definition and fn.scope is parent
            return targets[k]

        def tail_defaults(args: tuple, left_out: tuple, parent: Scope, variables: dict, dyn: Scope,
                          depth: int) -> dict:
            """The defaults tail call `args` gives the parameters it leaves out, evaluated where it is."""
            saved, ev.depth = ev.depth, depth
            try:
                return ev.tail_defaults(args, left_out, LocalScope(parent, variables, dyn))
            finally:
                ev.depth = saved

        def tail_limit(definition: ast.FunctionDef) -> None:
            raise ev.error(f"Recursion detected calling function '{definition.name}'", definition.pos)

        from solidgen.scad.compiled import index_value, member_value
        from solidgen.scad.functions import LazyArgs
        bound = LazyArgs.bound
        return {
            "_fb": run_in, "_fbe": emit_in, "_dflt": default_in, "_echo": echo_in, "_bin": binary, "_neg": minus,
            "_each": each, "_span": span, "_hidden": hidden, "_resolve": resolve, "_inl": inlinable,
            "_recursion": recursion,
            "_tail_limit": tail_limit, "_TD": ev._tail_defaults, "_tdf": tail_defaults,
            "_truth": ops.is_true, "_fmod": ops.fmod, "_eq": ops.equals, "_index": index_value,
            "_member": member_value,
            "_iterate": ev.iterate, "_lazy": lambda thunks: bound(thunks, None), "_calls": ev.calls,
            "_add_frame": add_frame,
            "_VN": ev.variable_names, "_FN": ev.function_names, "_UNDEF": UNDEF, "_M": MISSING, "_MAXD": MAX_DEPTH,
            "_MAXT": MAX_TAIL_CALLS, "_BUILTIN": _BUILTIN, "_FALLBACK": _FALLBACK, "_float": float,
        }


# a class met in a walk -> its slots that may hold nodes (None: not a node)
_PARTS: dict[type, tuple[str, ...] | None] = {}
_LOOPS = frozenset((ast.LcFor, ast.LcForC))


def census(e: Any, limit: float = math.inf) -> tuple[frozenset[type], int]:
    """The ast node classes occurring anywhere in `e`, and how many nodes it has (a walk without
    recursion); past `limit` nodes, those seen so far and limit + 1."""
    found: set[type] = set()
    nodes = 0
    pending = [e]
    while pending and nodes <= limit:
        e = pending.pop()
        kind = type(e)
        if kind is tuple:
            pending.extend(e)
            continue
        parts = _PARTS.get(kind, MISSING)
        if parts is MISSING:
            parts = _PARTS[kind] = tuple(name for name in kind.__slots__ if name != "pos") \
                if issubclass(kind, ast._Node) else None
        if parts is not None:
            found.add(kind)
            nodes += 1
            pending.extend([getattr(e, name) for name in parts])
    return frozenset(found), nodes


def _plain_default(e: Any) -> bool:
    """A default whose evaluation can only warn of an unknown variable: none, a literal or a variable."""
    return e is None or silent(e) or (type(e) is ast.Var and not e.name.startswith("$"))


def _clean_let(args: tuple[ast.Argument, ...]) -> bool:
    """A let() the generator binds itself: every value named, each name once, none `$`."""
    names = [a.name for a in args]
    return None not in names and len(set(names)) == len(names) and not any(n.startswith("$") for n in names)


class _Writer:
    """Writes the Python source of one function definition (see the module docstring), or of one
    expression (`definition` None): a function of the scope it is evaluated in and the depth."""

    def __init__(self, compiler: Compiler, definition: ast.FunctionDef | None, expression: Any = None) -> None:
        self.compiler = compiler
        self.definition = definition
        self.body = expression if definition is None else definition.body
        self.lines: list[str] = []
        self.level = 0
        self.consts: dict[str, Any] = {}
        self.count = 0  # temporaries and constants named so far
        self.sites = 0  # call sites resolved at run time
        self.floats: set[str] = set()  # atoms known to be floats (literals, range loop variables, arithmetic of them)
        self.loops = 0  # comprehension loops open where code is being written
        self.hoist_at = 0  # where in self.lines the outermost open loop begins
        self.hoist_level = 0  # the indentation there
        self.bools: set[str] = {"True", "False"}  # atoms known to be bools (literals, !, ==, !=, && and ||)
        self.inlining: list[ast.FunctionDef] = []  # the definitions being written in place (see inline)
        self.budget = INLINE_BUDGET  # ast nodes that may still be written in place
        names = () if definition is None else compiler.parameters(definition.params).names
        if len(set(names)) != len(names) or any(name.startswith("$") for name in names):
            raise Unsupported("duplicate or $ parameters")
        kinds = census(self.body)[0] if definition is None else compiler.generator.census(definition)[0]
        if ast.FunctionLiteral in kinds:
            raise Unsupported("function literal")
        # Python parameters named after OpenSCAD's: a call with named arguments passes them by keyword
        self.params = [f"v_{name}" for name in names]
        if not all(p.isidentifier() for p in self.params):
            raise Unsupported("a parameter name Python cannot spell")
        self.env = dict(zip(names, self.params))
        # atoms set outside every comprehension loop (parameters, temporaries written there): they stay
        # as they are while a loop runs, so what is read of them is read once, before it (read_once)
        self.outer: set[str] = set(self.params)
        self.hoisted_reads: dict[str, str] = {}  # a read of an outer atom -> the atom holding it, before the loop
        self.comparisons: set[str] = set()  # atoms holding a comparison's value: a bool or undef
        # each parameter's default expression (None: none, undef); a call may leave out any parameter
        self.defaults = [] if definition is None else [
            p[1] if isinstance(p, tuple) else p.default for p in definition.params]

    def source(self) -> str:
        self.level = 2
        if self.definition is not None:
            self.fill_defaults()
        prologue, self.lines = self.lines, []
        self.level = 3
        if self.definition is None:
            self.line(f"return {self.expr(self.body, self.env, '_d')}")
        else:
            self.tail(self.body, self.env, "_d")
        body = self.lines
        self.lines, self.level = [], 0
        self.line("def _factory(_parent):")
        self.level = 1
        self.line("_pv = _parent.vars")
        self.line(f"_T = [None] * {self.sites}")
        # _n: the tail calls so far (a loop the closures began goes on here); _b: the closures bound
        # the arguments, defaults evaluated
        self.line(f"def _impl(_dyn, _d{''.join(f', {p}=_M' for p in self.params)}, *, _n=0, _b=False):")
        self.lines.extend(prologue)
        self.level = 2
        self.line("while True:")
        self.lines.extend(body)
        self.level = 1
        self.line(f"_impl.count = {len(self.params)}")
        self.line(f"_impl.names = {tuple(self.env)!r}")
        # a default other than a literal or a variable: a call whose arguments could warn or echo
        # binds through the closures, which evaluate defaults first, as OpenSCAD does
        loud = any(not _plain_default(d) for d in self.defaults)
        self.line(f"_impl.loud = {loud!r}")
        # the variables defaults read: one unknown warns, so such a call binds through the closures too
        reads = tuple(d.name for d in self.defaults if type(d) is ast.Var)
        self.line(f"_impl.reads = {reads!r}")
        self.line(f"_impl.quiet = {not loud and not reads!r}")  # no default can warn (see loud_defaults)
        self.line(f"_impl.index = {dict(zip(self.env, range(len(self.params))))!r}")
        self.line(f"_impl.definition = {self.const(self.definition)}")
        self.line("return _impl")
        return "\n".join(self.lines) + "\n"

    # ------------------------------------------------------------------ writing

    def line(self, text: str) -> None:
        self.lines.append("    " * self.level + text)

    def hoisted(self, text: str) -> None:
        """A line written before the outermost open loop, run once however often the loop goes round."""
        self.lines.insert(self.hoist_at, "    " * self.hoist_level + text)
        self.hoist_at += 1

    def temp(self, prefix: str = "_t") -> str:
        self.count += 1
        return f"{prefix}{self.count}"

    def const(self, value: Any) -> str:
        name = self.temp("_k")
        self.consts[name] = value
        return name

    def assign(self, text: str) -> str:
        """A temporary holding `text`'s value."""
        name = self.temp()
        self.line(f"{name} = {text}")
        if not self.loops:
            self.outer.add(name)
        return name

    def read_once(self, x: str, text: str) -> str | None:
        """Inside a loop, for an atom `x` set outside every loop, an atom holding `text` (a read of
        `x`), computed once before the outermost loop; None elsewhere."""
        if not self.loops or x not in self.outer:
            return None
        found = self.hoisted_reads.get(text)
        if found is None:
            found = self.hoisted_reads[text] = self.temp("_q")
            self.hoisted(f"{found} = {text}")
        return found

    def is_float(self, x: str) -> str:
        """The test that atom `x` holds a number (read once per loop where it can be)."""
        test = f"type({x}) is float"
        return self.read_once(x, test) or test

    def length_of(self, v: str) -> str | None:
        """Inside a loop, an atom holding len(v) (-1 where it holds no list) for a `v` set outside
        every loop; None elsewhere."""
        return self.read_once(v, f"len({v}) if type({v}) is tuple else -1")

    @staticmethod
    def scope_vars(env: dict[str, str]) -> str:
        return "{" + ", ".join(f"{name!r}: {py}" for name, py in env.items()) + "}"

    def fallback(self, e: Any, env: dict[str, str], depth: str) -> str:
        """`e`'s closure, run in a scope of the visible locals."""
        closure = self.const(self.compiler(e))
        return self.assign(f"_fb({closure}, _parent, {self.scope_vars(env)}, _dyn, {depth})")

    def run(self, closure: Any, env: dict[str, str], depth: str) -> None:
        """A closure run for what it does (assert's check), not its value."""
        self.line(f"_fb({self.const(closure)}, _parent, {self.scope_vars(env)}, _dyn, {depth})")

    def check(self, e: ast.Assert, env: dict[str, str], depth: str) -> None:
        """assert()'s check: its condition as code, its failure (and message) the closures'; a
        message that could warn is evaluated when it would (see Compiler.assert_parts)."""
        parts = self.compiler.assert_parts(e)
        if parts is None:
            self.run(self.compiler.assert_check(e), env, depth)
            return
        cond = self.expr(parts[0], env, depth)
        self.line(f"if not {self.truth(cond)}:")
        self.line(f"    _fb({self.const(parts[1])}, _parent, {self.scope_vars(env)}, _dyn, {depth})")
        message = parts[2]
        if message is None:
            return
        # the locals are always there; the rest is looked up (with `str` itself) by message_quiet
        if "str" not in env and all(name in env for name in quiet_reads(message)):
            self.line("elif 'str' in _FN or ('str' in _VN and _hidden(_parent, 'str')):")
        else:
            quiet = self.const(self.compiler.message_quiet(message))
            self.line(f"elif not _fb({quiet}, _parent, {self.scope_vars(env)}, _dyn, {depth}):")
        self.level += 1
        header = self.lines[-1]
        self.expr(message, env, depth)  # evaluated for what it says, as OpenSCAD evaluates it
        if self.lines[-1] is header:  # a message already evaluated (a local): nothing to run
            self.line("pass")
        self.level -= 1

    def truth(self, atom: str) -> str:
        if atom in self.bools:
            return atom
        if atom in self.comparisons:  # undef is false
            return f"({atom} is True)"
        return f"({atom} if type({atom}) is bool else _truth({atom}))"

    def boolean(self, text: str) -> str:
        """A temporary holding `text`'s value, a bool (its truth needs no test)."""
        name = self.assign(text)
        self.bools.add(name)
        return name

    def fill_defaults(self) -> None:
        """Code giving each parameter a call left out its default, evaluated in the definition's
        scope as Compiler.bind does (undef where it has none), at the call's depth. A default that
        could warn or echo is evaluated whether the call gives the parameter or not, as OpenSCAD
        evaluates every default (here after the arguments, there before them)."""
        for param, default in zip(self.params, self.defaults):
            if default is None or silent(default):
                value = "_UNDEF" if default is None else self.expr(default, {}, "_d")
                self.line(f"if {param} is _M: {param} = {value}")
                continue
            self.line("if not _b:")
            self.level += 1
            if type(default) is ast.Var and not default.name.startswith("$"):
                value = self.expr(default, {}, "_d")  # the definition scope's variable (warns where unknown)
            else:
                value = self.assign(f"_dflt({self.const(self.compiler(default))}, _parent, _d)")
            self.line(f"if {param} is _M: {param} = {value}")
            self.level -= 1

    # ------------------------------------------------------------------ tail positions

    def tail(self, e: Any, env: dict[str, str], depth: str) -> None:
        """Code that returns `e`'s value, or loops for a tail call of the function's own name."""
        kind = type(e)
        if kind is ast.Ternary:
            cond = self.expr(e.cond, env, depth)
            self.line(f"if {self.truth(cond)}:")
            self.level += 1
            self.tail(e.then, env, depth)
            self.level -= 1
            self.line("else:")
            self.level += 1
            self.tail(e.otherwise, env, depth)
            self.level -= 1
        elif kind is ast.Let:
            if not _clean_let(e.args):
                raise Unsupported("let() with warnings in tail position")
            self.tail(e.body, self.bind(e.args, env, depth), depth)
        elif kind is ast.Assert and e.body is not None:
            self.check(e, env, depth)
            self.tail(e.body, env, depth)
        elif kind is ast.Echo and e.body is not None:
            self.line(f"_echo({self.const(e.args)}, _parent, {self.scope_vars(env)}, _dyn, {depth})")
            self.tail(e.body, env, depth)
        elif kind is ast.Call and type(e.callee) is ast.Var and e.callee.name == self.definition.name:
            if any(a.name is not None for a in e.args) or len(e.args) > len(self.params):
                raise Unsupported("tail call not bound positionally")
            names = tuple(self.env)
            atoms = self.arguments(e.args, names[:len(e.args)], env, depth)
            left_out = names[len(e.args):]
            if left_out:  # their defaults, evaluated here once for good (see Expressions.tail_defaults)
                pairs = self.compiler.parameters(self.definition.params).pairs[len(e.args):]
                kept = self.temp("_c")
                self.line(f"{kept} = _TD.get({self.const(id(e.args))})")
                self.line(f"if {kept} is None: {kept} = _tdf({self.const(e.args)}, {self.const(pairs)}, "
                          f"_parent, {self.scope_vars(env)}, _dyn, {depth})")
                self.line(f"else: {kept} = {kept}[1]")
                atoms += [f"{kept}[{name!r}]" for name in left_out]
            self.line("_n += 1")
            self.line(f"if _n >= _MAXT: _tail_limit({self.const(self.definition)})")
            if atoms:
                self.line(f"{', '.join(self.params)} = {', '.join(atoms)}")
            self.line("continue")
        else:
            self.line(f"return {self.expr(e, env, depth)}")

    # ------------------------------------------------------------------ expressions

    def expr(self, e: Any, env: dict[str, str], depth: str) -> str:
        """Code computing `e`; returns an atom (a local name or a literal) holding its value."""
        kind = type(e)
        if kind is ast.Number:
            value = float(e.value)
            if not math.isfinite(value):
                return self.const(value)
            self.floats.add(repr(value))
            return repr(value)
        if kind is ast.String:
            return repr(e.value)
        if kind is ast.Bool:
            return "True" if e.value else "False"
        if kind is ast.Undef:
            return "_UNDEF"
        if kind is ast.Var:
            return self.variable(e, env, depth)
        if kind is ast.BinaryOp:
            return self.binary(e, env, depth)
        if kind is ast.UnaryOp:
            return self.unary(e, env, depth)
        if kind is ast.Ternary:
            return self.ternary(e, env, depth)
        if kind is ast.Index:
            v = self.expr(e.value, env, depth)
            if not v.isidentifier() or v in ("True", "False"):
                v = self.assign(v)  # a literal: subscripting one reads as a mistake to compile()
            literal = float(e.index.value) if type(e.index) is ast.Number else math.nan
            size = self.length_of(v)
            if literal.is_integer() and 0.0 <= literal < 2.0**31:  # a literal whole index: v[n] where v holds it
                n = int(literal)
                held = f"{size} > {n}" if size else f"type({v}) is tuple and len({v}) > {n}"
                return self.assign(f"{v}[{n}] if {held} else _index({v}, {literal!r})")
            i = self.expr(e.index, env, depth)
            number = "" if i in self.floats else f"type({i}) is float and "
            # -1 < i < 0 (v[0] where v is not empty) is left to _index
            within = f"0.0 <= {i} < {size}" if size else f"type({v}) is tuple and 0.0 <= {i} < len({v})"
            return self.assign(f"{v}[int({i})] if {number}{within} else _index({v}, {i})")
        if kind is ast.Member:
            return self.assign(f"_member({self.expr(e.value, env, depth)}, {e.name!r})")
        if kind is ast.Vector:
            return self.vector(e, env, depth)
        if kind is ast.Range:
            start = self.expr(e.start, env, depth)
            step = "1.0" if e.step is None else self.expr(e.step, env, depth)
            end = self.expr(e.end, env, depth)
            return self.assign(f"{self.const(self.compiler.range_maker(e))}({start}, {step}, {end})")
        if kind is ast.Call:
            return self.call(e, env, depth)
        if kind is ast.Let and _clean_let(e.args):
            return self.expr(e.body, self.bind(e.args, env, depth), depth)
        if kind is ast.Assert:
            self.check(e, env, depth)
            return "_UNDEF" if e.body is None else self.expr(e.body, env, depth)
        if kind is ast.Echo and e.body is not None:
            self.line(f"_echo({self.const(e.args)}, _parent, {self.scope_vars(env)}, _dyn, {depth})")
            return self.expr(e.body, env, depth)
        return self.fallback(e, env, depth)

    def variable(self, e: ast.Var, env: dict[str, str], depth: str) -> str:
        if e.name.startswith("$"):
            return self.fallback(e, env, depth)
        local = env.get(e.name)
        if local is not None:
            return local
        closure = self.const(self.compiler(e))
        if self.loops:  # the defining scopes' variables stay as they are while a loop runs
            found = self.temp("_p")
            self.hoisted(f"{found} = _pv.get({e.name!r}, _M)")
            return self.assign(f"{found} if {found} is not _M else {closure}(_parent)")  # unknown: warns each time
        name = self.assign(f"_pv.get({e.name!r}, _M)")
        self.line(f"if {name} is _M: {name} = {closure}(_parent)")
        return name

    def bind(self, args: tuple[ast.Argument, ...], env: dict[str, str], depth: str) -> dict[str, str]:
        """let()'s bindings in order, each seeing those before: the environment after them."""
        inner = dict(env)
        for arg in args:
            inner[arg.name] = self.expr(arg.value, inner, depth)  # an atom: a fresh temporary or literal
        return inner

    def binary(self, e: ast.BinaryOp, env: dict[str, str], depth: str) -> str:
        op = e.op
        if op == "&&" or op == "||":
            a = self.expr(e.left, env, depth)
            result = self.choose(f"{'not ' if op == '&&' else ''}{self.truth(a)}", lambda: str(op == "||"),
                                 lambda: self.truth(self.expr(e.right, env, depth)))
            self.bools.add(result)
            return result
        b = self.expr(e.right, env, depth)  # OpenSCAD 2021.01 evaluates the right operand first
        a = self.expr(e.left, env, depth)
        if a in self.floats and b in self.floats:
            return self.float_binary(op, a, b, e.pos)
        guard = " and ".join(self.is_float(x) for x in (a, b) if x not in self.floats) or "True"
        general = f"_bin({op!r}, {a}, {b}, {self.const(e.pos)}, _parent)"
        if op in _COMPARISONS:  # a bool, or undef where the operands do not compare
            result = self.assign(f"({a} {op} {b}) if {guard} else {general}")
            self.comparisons.add(result)
            return result
        if op in _FAST:
            return self.assign(f"({a} {op} {b}) if {guard} else {general}")
        if op == "==" or op == "!=":
            negation = "not " if op == "!=" else ""
            empty = [x for x, side in ((a, e.left), (b, e.right)) if type(side) is ast.Vector and not side.items]
            if empty:  # `v == []` (BOSL2's emptiness test): only the empty vector equals it
                other = b if empty[0] == a else a
                return self.boolean(f"{negation}(type({other}) is tuple and not {other})")
            return self.boolean(f"({a} {op} {b}) if {guard} else {negation}_eq({a}, {b})")
        if op == "/":
            return self.assign(f"({a} / {b}) if {guard} and {b} != 0.0 else {general}")
        if op == "%":  # C's fmod of two numbers (nan where it is undefined), as operators._mod
            return self.assign(f"_fmod({a}, {b}) if {guard} else {general}")
        return self.assign(general)

    def float_binary(self, op: str, a: str, b: str, pos: ast.Pos) -> str:
        """`a op b` where both are known to be numbers (literals, range loop variables and what
        arithmetic makes of them): no type test; an arithmetic result is known to be a number too."""
        if op in ("<", "<=", ">", ">=", "==", "!="):
            return self.boolean(f"{a} {op} {b}")
        if op in ("+", "-", "*"):
            result = self.assign(f"{a} {op} {b}")
        elif op == "/":  # by zero: the operators module's inf or nan
            result = self.assign(f"({a} / {b}) if {b} != 0.0 else _bin('/', {a}, {b}, {self.const(pos)}, _parent)")
        elif op == "%":
            result = self.assign(f"_fmod({a}, {b})")
        else:
            return self.assign(f"_bin({op!r}, {a}, {b}, {self.const(pos)}, _parent)")
        self.floats.add(result)
        return result

    def unary(self, e: ast.UnaryOp, env: dict[str, str], depth: str) -> str:
        v = self.expr(e.operand, env, depth)
        if e.op == "-" and v in self.floats:
            result = self.assign(f"-{v}")
            self.floats.add(result)
            return result
        if e.op == "-":
            return self.assign(f"-{v} if type({v}) is float else _neg({v}, {self.const(e.pos)}, _parent)")
        if e.op == "!":
            return self.boolean(f"not {self.truth(v)}")
        if e.op == "+":
            return v
        raise Unsupported(f"unary {e.op}")

    def ternary(self, e: ast.Ternary, env: dict[str, str], depth: str) -> str:
        cond = self.expr(e.cond, env, depth)
        return self.choose(self.truth(cond), lambda: self.expr(e.then, env, depth),
                           lambda: self.expr(e.otherwise, env, depth))

    def choose(self, test: str, first: Callable[[], str], second: Callable[[], str]) -> str:
        """A temporary set to `first()` if `test` else to `second()`, each arm's code written under
        its own branch, so only the chosen one runs (`&&`, `||` and `?:` short-circuit)."""
        result = self.temp()
        for keyword, arm in ((f"if {test}:", first), ("else:", second)):
            self.line(keyword)
            self.level += 1
            self.line(f"{result} = {arm()}")
            self.level -= 1
        return result

    def vector(self, e: ast.Vector, env: dict[str, str], depth: str) -> str:
        if not any(isinstance(item, _COMPREHENSIONS) for item in e.items):
            atoms = [self.expr(item, env, depth) for item in e.items]
            return self.assign(f"({', '.join(atoms)}{',' if len(atoms) == 1 else ''})")
        out = self.temp("_o")
        self.line(f"{out} = []")
        for item in e.items:
            self.emit(item, env, depth, out)
        return self.assign(f"tuple({out})")

    # ------------------------------------------------------------------ list comprehensions

    def emit(self, item: Any, env: dict[str, str], depth: str, out: str) -> None:
        """Code appending what list element `item` makes to the list `out`."""
        kind = type(item)
        if kind is ast.LcFor and all(a.name is not None and not a.name.startswith("$") for a in item.args):
            inner, pos = dict(env), self.const(item.pos)
            self.compiler.ev.variable_names.update(a.name for a in item.args)  # as comprehension_scopes does
            for arg in item.args:  # several variables nest, the first outermost
                variable = self.temp("_v")
                self.line(f"for {variable} in {self.loop_values(arg.value, inner, depth, pos)}:")
                if type(arg.value) is ast.Range:
                    self.floats.add(variable)  # a range's values are numbers
                self.level += 1
                self.loops += 1
                inner[arg.name] = variable
            self.emit(item.body, inner, depth, out)
            self.level -= len(item.args)
            self.loops -= len(item.args)
        elif kind is ast.LcIf:
            cond = self.expr(item.cond, env, depth)
            self.line(f"if {self.truth(cond)}:")
            self.level += 1
            self.emit(item.then, env, depth, out)
            self.level -= 1
            if item.otherwise is not None:
                self.line("else:")
                self.level += 1
                self.emit(item.otherwise, env, depth, out)
                self.level -= 1
        elif kind is ast.LcLet and _clean_let(item.args):
            self.emit(item.body, self.bind(item.args, env, depth), depth, out)
        elif kind is ast.LcEach and not isinstance(item.body, _COMPREHENSIONS):  # each of one value
            value = self.expr(item.body, env, depth)
            if type(item.body) is ast.Vector:
                self.line(f"{out}.extend({value})")
            else:
                self.line(f"if type({value}) is tuple: {out}.extend({value})")
                self.line(f"else: _each({out}, [{value}], {self.const(item.pos)})")
        elif kind is ast.LcEach:
            inner_out = self.temp("_o")
            self.line(f"{inner_out} = []")
            self.emit(item.body, env, depth, inner_out)
            self.line(f"_each({out}, {inner_out}, {self.const(item.pos)})")
        elif isinstance(item, _COMPREHENSIONS):
            emitter = self.const(self.compiler.emitter(item))
            self.line(f"_fbe({emitter}, _parent, {self.scope_vars(env)}, _dyn, {depth}, {out})")
        else:
            self.line(f"{out}.append({self.expr(item, env, depth)})")

    def loop_values(self, e: Any, env: dict[str, str], depth: str, pos: str) -> str:
        """The iterable a comprehension loop over `e` goes through; the mark for hoisting set where
        the loop is the outermost. A range written in place expands without a Range made
        (_span: whole numbers one apart, where make_range neither warns nor swaps)."""
        if type(e) is ast.Range and (e.step is None or type(e.step) is ast.Number and float(e.step.value) == 1.0):
            start = self.expr(e.start, env, depth)
            end = self.expr(e.end, env, depth)
            values = f"_span({self.const(self.compiler.range_maker(e))}, {start}, {end}, {pos})"
        else:
            values = self.expr(e, env, depth)
            values = f"({values} if type({values}) is tuple else _iterate({values}, {pos}))"
        if self.loops == 0:
            self.hoist_at, self.hoist_level = len(self.lines), self.level
            self.hoisted_reads = {}
        return values

    # ------------------------------------------------------------------ calls

    def call(self, e: ast.Call, env: dict[str, str], depth: str) -> str:
        """A call by name: the builtin where no function of its name was defined when the code was
        written, else the user function called directly; whatever the name resolves to at run time
        otherwise (or a variable holding a function), the closure of the call."""
        if type(e.callee) is not ast.Var or e.callee.name.startswith("$") or e.callee.name in env:
            return self.fallback(e, env, depth)  # a local may hold a function literal: the closures decide
        name = e.callee.name
        named = tuple(a.name for a in e.args if a.name is not None)
        builtin = name not in self.compiler.ev.function_names and self.inlines_builtin(e, env)
        count = len(e.args) - len(named)
        if not builtin and (len(set(named)) != len(named) or any(n.startswith("$") for n in named)
                            or any(a.name is not None for a in e.args[:count])):
            # warned of, dynamic, or a name before a positional argument: the closures bind it
            return self.fallback(e, env, depth)
        expected = None  # the parameter names the positional arguments are evaluated for, checked by _resolve
        if not builtin and sum(not self.pure(a.value, env) for a in e.args) > 1:
            guesses = {tuple(p[0] if isinstance(p, tuple) else p.name for p in definition.params)
                       for definition in self.compiler.ev.function_defs.get(name, {}).values()}
            params = next(iter(guesses)) if len(guesses) == 1 else ()
            if len(params) < count or set(named) & set(params[:count]):
                # which parameters they are decides their order; a name given by position too
                # replaces that argument, which is never evaluated
                return self.fallback(e, env, depth)
            expected = params[:count]
        result = self.temp()
        inlined = None if builtin or named else self.inline_candidate(name, count)
        if inlined is None:
            self.by_name(e, env, depth, result, builtin, expected)
            return result
        self.line(f"if {self.inline_guard(name, inlined)}:")
        self.level += 1
        self.inline(e, env, depth, inlined, result)
        self.level -= 1
        self.line("else:")  # seldom: the closures call it
        self.level += 1
        self.line(f"{result} = {self.fallback(e, env, depth)}")
        self.level -= 1
        return result

    def by_name(self, e: ast.Call, env: dict[str, str], depth: str, result: str, builtin: bool,
                expected: tuple[str, ...] | None) -> None:
        """Code setting `result` to call `e`'s value: what its name resolves to, once per call site
        and definition scope (see call)."""
        name = e.callee.name
        named = tuple(a.name for a in e.args if a.name is not None)
        count = len(e.args) - len(named)
        k = self.sites
        self.sites += 1
        quiet = all(self.pure(a.value, env) for a in e.args)  # defaults may be evaluated after these
        site = self.const((name, count, builtin, named, expected, quiet))
        target = self.temp("_g")
        resolution = [f"{target} = _T[{k}]", f"if {target} is None: {target} = _resolve(_T, {k}, {site}, _parent)"]
        closures = f"{target} is _FALLBACK or ({name!r} in _VN and _hidden(_parent, {name!r}))"
        if builtin and self.loops:
            # what a builtin's name resolves to cannot change while a loop runs: the defining scopes'
            # functions and variables stay as they are during a call, and _VN already holds the
            # name of every variable they have
            flag = self.temp("_h")
            for text in (*resolution, f"{flag} = {closures}"):
                self.hoisted(text)
            closures = flag
        else:
            for text in resolution:
                self.line(text)
        self.line(f"if {closures}:")
        self.line(f"    {result} = _fb({self.const(self.compiler(e))}, _parent, {self.scope_vars(env)}, _dyn, {depth})")
        self.line("else:")
        self.level += 1
        if builtin:
            with self.call_frame(e):
                self.line(f"{result} = {self.builtin(e, env, depth)}")
        else:
            self.direct(e, env, depth, target, result, expected or ())
        self.level -= 1

    def inline_candidate(self, name: str, count: int) -> ast.FunctionDef | None:
        """The definition whose body a positional call of `name` with `count` arguments may run in
        place, or None: the one definition of that name so far, small (INLINE_NODES, and within
        what INLINE_BUDGET leaves), without comprehension loops or function literals, its
        parameters' defaults literals, and neither the function being written nor one being
        written in place already (no recursion)."""
        definitions = self.compiler.ev.function_defs.get(name, {})
        if len(definitions) != 1 or len(self.inlining) >= INLINE_DEPTH:
            return None
        definition = next(iter(definitions.values()))
        if definition is self.definition or definition in self.inlining:
            return None
        kinds, size = self.compiler.generator.small_census(definition)
        if size > min(INLINE_NODES, self.budget) or not kinds <= _INLINE_KINDS:
            return None
        names = self.compiler.parameters(definition.params).names
        defaults = [p[1] if isinstance(p, tuple) else p.default for p in definition.params]
        if count > len(names) or len(set(names)) != len(names) or any(n.startswith("$") for n in names) \
                or not all(d is None or (silent(d) and type(d) is not ast.FunctionLiteral) for d in defaults):
            return None
        return definition

    def inline_guard(self, name: str, definition: ast.FunctionDef) -> str:
        """An atom: whether the call of `name` runs `definition` in place here (see inlinable; a
        variable holding a function may hide the name). Read once before a loop (as a builtin's
        resolution is: neither can change while the function runs)."""
        k = self.sites
        self.sites += 1
        found, flag = self.temp("_g"), self.temp("_h")
        write = self.hoisted if self.loops else self.line
        write(f"{found} = _T[{k}]")
        write(f"if {found} is None: {found} = _inl(_T, {k}, {name!r}, {self.const(definition)}, _parent)")
        write(f"{flag} = {found} and not ({name!r} in _VN and _hidden(_parent, {name!r}))")
        return flag

    def inline(self, e: ast.Call, env: dict[str, str], depth: str, definition: ast.FunctionDef,
               result: str) -> None:
        """`definition`'s body written in place of call `e`, setting `result`: its parameters the
        arguments' atoms (literal defaults for those left out), one level deeper, as the call of
        a generated function would run it (see direct), without the call."""
        names = self.compiler.parameters(definition.params).names
        self.line(f"if {depth} >= _MAXD: _recursion({self.const(definition)}, {self.const(e.pos)})")
        with self.call_frame(e):
            inner = self.assign(f"{depth} + 1")
            atoms = self.arguments(e.args, names[:len(e.args)], env, inner)
            for p in definition.params[len(atoms):]:
                default = p[1] if isinstance(p, tuple) else p.default
                atoms.append("_UNDEF" if default is None else self.expr(default, {}, inner))
            self.inlining.append(definition)
            self.budget -= self.compiler.generator.small_census(definition)[1]
            value = self.expr(definition.body, dict(zip(names, atoms)), inner)
            self.inlining.pop()
            self.line(f"{result} = {value}")

    def arguments(self, args: tuple[ast.Argument, ...], positional: tuple[str, ...], env: dict[str, str],
                  depth: str) -> list[str]:
        """The atoms of arguments `args` (positional ones naming `positional`), listed as written and
        evaluated in OpenSCAD's order (argument_order) where more than one could warn or echo."""
        if sum(not self.pure(a.value, env) for a in args) <= 1:
            return [self.expr(a.value, env, depth) for a in args]
        taken = iter(positional)
        keys = [next(taken) if a.name is None else a.name for a in args]
        atoms: list[str] = [""] * len(args)
        for key in iteration_order(keys):
            index = keys.index(key)
            atoms[index] = self.expr(args[index].value, env, depth)
        return atoms

    def direct(self, e: ast.Call, env: dict[str, str], depth: str, target: str, result: str,
               expected: tuple[str, ...]) -> None:
        """The call of a generated function, one level deeper before its arguments are evaluated (as
        the closures' call_user does). Its frame joins the TRACE of an error on the way out (as a
        builtin's does): the call stack is left as it is while all goes well."""
        self.line(f"if {depth} >= _MAXD: _recursion({target}.definition, {self.const(e.pos)})")
        with self.call_frame(e):
            inner = self.assign(f"{depth} + 1")
            atoms = self.arguments(e.args, expected, env, inner)
            passed = [atom if a.name is None else f"v_{a.name}={atom}" for a, atom in zip(e.args, atoms)]
            self.line(f"{result} = {target}(_dyn, {inner}{''.join(', ' + a for a in passed)})")

    @contextmanager
    def call_frame(self, e: ast.Call) -> Iterator[None]:
        """The code written inside runs as call `e`: what stops there names the call in its TRACE on
        the way out (an OpenSCAD call frame, the call stack left alone while all goes well)."""
        self.line("try:")
        self.level += 1
        yield
        self.level -= 1
        self.line("except BaseException as _stopped:")
        self.line(f"    _add_frame(_stopped, len(_calls), {self.const((e.callee.name, e.pos))})")
        self.line("    raise")

    def inlines_builtin(self, e: ast.Call, env: dict[str, str]) -> bool:
        """Whether the builtin of this name can run from generated code (the rest: the closures)."""
        name = e.callee.name
        if name == "parent_module" or self.compiler.ev.builtin_function(name) is None:
            return False
        if name == "is_undef" and len(e.args) == 1 and isinstance(e.args[0].value, ast.Var):
            return e.args[0].value.name in env
        return True

    def builtin(self, e: ast.Call, env: dict[str, str], depth: str) -> str:
        """Code calling the builtin of `e`'s name, as compiled.Compiler._builtin's closure does."""
        from solidgen.scad.compiled import _builtin_tables
        name, compiler = e.callee.name, self.compiler
        if name == "is_undef" and len(e.args) == 1 and isinstance(e.args[0].value, ast.Var):
            return self.assign(f"{env[e.args[0].value.name]} is _UNDEF")  # a local: never unknown
        builtin = compiler.ev.builtin_function(name)
        ordered = e.args  # read by index in the order written, names or not (see Compiler._builtin)
        type_tests, _, _, unary, eager = _builtin_tables()
        if builtin in eager:  # every argument read, in order: evaluated here
            atoms = [self.expr(a.value, env, depth) for a in ordered]
            return self.assign(f"{self.const(eager[builtin])}([{', '.join(atoms)}])")
        invoke = self.const(compiler.builtin_invoker(e, builtin))
        if len(ordered) == 1 and (name in type_tests or name in unary or name == "len"):
            v = self.expr(ordered[0].value, env, depth)
            if name in _TYPE_TESTS:  # written out: TYPE_TESTS' tests, without the call
                return self.boolean(_TYPE_TESTS[name].format(v=v))
            if name in type_tests:
                return self.boolean(f"{self.const(type_tests[name])}({v})")
            if name in unary:
                return self.assign(f"_float({self.const(unary[name])}({v})) if type({v}) is float "
                                   f"else {invoke}([{v}])")
            return self.assign(f"_float(len({v})) if type({v}) is tuple or (type({v}) is str and {v}.isascii()) else {invoke}([{v}])")
        if all(self.pure(a.value, env) for a in ordered):
            atoms = [self.expr(a.value, env, depth) for a in ordered]
            return self.assign(f"{invoke}([{', '.join(atoms)}])")
        thunks = []  # a builtin reads its arguments when it needs them (some never)
        for arg in ordered:
            thunk = self.temp("_a")
            self.line(f"def {thunk}(_s):")
            self.level += 1
            self.line(f"return {self.expr(arg.value, env, depth)}")
            self.level -= 1
            thunks.append(thunk)
        return self.assign(f"{invoke}(_lazy([{', '.join(thunks)}]))")

    def pure(self, e: Any, env: dict[str, str]) -> bool:
        """Whether evaluating `e` can neither warn nor fail (so it may be evaluated early)."""
        kind = type(e)
        if kind in (ast.Number, ast.String, ast.Bool, ast.Undef):
            return True
        if kind is ast.Var:
            return e.name in env
        if kind is ast.Index:
            return self.pure(e.value, env) and self.pure(e.index, env)
        if kind is ast.Member:
            return self.pure(e.value, env)
        if kind is ast.Vector:
            return all(not isinstance(item, _COMPREHENSIONS) and self.pure(item, env) for item in e.items)
        return False
