"""Expression evaluation for the OpenSCAD evaluator: messages, argument binding, loops, echo/assert.

`Expressions` is the half of `Evaluator` that turns an ast expression into a
Value in a Scope. Expressions themselves run as closures built once per node
(solidgen.scad.compiled); this class holds the evaluator state they share
(messages, the call stack and depth, the names in use) and the binding and
looping the module half (evaluator.py) uses too.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from solidgen.scad import ast, utf8
from solidgen.scad.argument_order import ASSERT_PARAMETERS, match
from solidgen.scad.compiled import Compiler
from solidgen.scad.context import MISSING, Scope
from solidgen.scad.limits import MAX_MODULE_DEPTH, MAX_RANGE
from solidgen.scad.loader import read_source
from solidgen.scad.runtime_errors import CallTrace, ScadRuntimeError
from solidgen.scad.values import UNDEF, Range, Value, c_int, range_count


def _ops() -> Any:
    from solidgen.scad import operators
    return operators


def _format() -> Any:
    from solidgen.scad import format as fmt
    return fmt


def message_place(pos: ast.Pos | None, root: Path | None) -> str:
    """The place OpenSCAD's messages name: " in file f.scad, line 3" (the file relative to `root`), or ""."""
    if pos is None or not pos[1]:
        return ""
    return f" in file {display(pos[0], root)}, line {pos[1]}"


def display(filename: str, root: Path | None) -> str:
    """A file as OpenSCAD names it in messages: relative to `root` where it is absolute."""
    path = Path(filename)
    if root is None or not path.is_absolute():
        return filename
    try:
        return os.path.relpath(path, root)
    except ValueError:
        return filename


class Expressions:
    """Evaluates expressions; the `Evaluator` subclass supplies `result`, `stack`, `depth` and `main_dir`."""

    result: Any
    stack: list[str]
    depth: int
    main_dir: Path | None

    def __init__(self) -> None:
        self._fmt = _format()
        self._ops = _ops()
        self.libraries: dict[int, Path] = {}  # id(used library's file scope) -> its folder
        self.deprecations: set[str] = set()
        self.calls: list[tuple[str, ast.Pos]] = []  # module instantiations and function calls under way
        self._directories: dict[str, Path | None] = {}  # file name -> call_directory()
        self._builtins: dict[str, Callable[..., Value]] | None = None
        self._tail_calls: dict[int, tuple] = {}  # id(args) of tail calls bound once (see tail_bound)
        self._tail_defaults: dict[int, tuple] = {}  # id(args) -> (args, the defaults it leaves out)
        self.compiled = Compiler(self, _EXPR)  # node -> closure (solidgen.scad.compiled)
        self._closures = self.compiled.cache
        self._bindings: dict[tuple, tuple] = {}  # (id(args), id(params), quiet) -> bind()'s matching of them
        self.function_names: set[str] = set()  # every name some scope defines a function by (see define)
        self.function_defs: dict[str, dict[int, ast.FunctionDef]] = {}  # such a name -> its definitions by id
        # every plain name some scope may hold a variable of, added before any scope can bind it
        # (assignments, parameters, named arguments, let and loop variables, -D defines): a call
        # of another name need not look for a variable holding a function literal
        self.variable_names: set[str] = {"PI"}

    # ------------------------------------------------------------------ messages

    def where(self, pos: ast.Pos | None, root: Path | None = None) -> str:
        return message_place(pos, self.main_dir if root is None else root)

    def display(self, filename: str, root: Path | None = None) -> str:
        """A file as OpenSCAD names it in messages: relative to `root` (default: the main file's folder)."""
        return display(filename, self.main_dir if root is None else root)

    def warn(self, message: str, pos: ast.Pos | None, root: Path | None = None) -> None:
        self.result.log.append(f"WARNING: {message}{self.where(pos, root)}")

    def call_directory(self, pos: ast.Pos | None) -> Path | None:
        """The folder of the file a call is written in (files it names start there)."""
        if pos is None:
            return self.main_dir
        try:
            return self._directories[pos[0]]
        except KeyError:
            path = Path(pos[0])
            found = self._directories[pos[0]] = path.parent if path.is_absolute() else self.main_dir
            return found

    def unplaced_warning(self, message: str) -> None:
        """A warning OpenSCAD prints without a location (a follow-up line of another)."""
        self.result.log.append(f"WARNING: {message}")

    def warner(self, pos: ast.Pos | None) -> Callable[[str], None]:
        return lambda message: self.warn(message, pos)

    def local_warner(self, pos: ast.Pos | None, scope: Scope) -> Callable[[str], None]:
        """Warnings OpenSCAD places relative to the folder of the used library whose code runs
        (operators, argument binding); elsewhere relative to the main file's folder."""
        return lambda message: self.warn(message, pos, self.library_dir(scope))

    def library_dir(self, scope: Scope) -> Path | None:
        """The folder of the used library `scope` lies in lexically, or None in the main file."""
        if not self.libraries:
            return None
        return self.libraries.get(id(self.file_scope(scope)))

    def file_scope(self, scope: Scope) -> Scope:
        """The file-level scope `scope` lies in (the main file's or a used library's)."""
        while scope.parent is not None and scope.parent.parent is not None:
            scope = scope.parent
        return scope

    def deprecate(self, message: str, pos: ast.Pos | None = None) -> None:
        """A DEPRECATED line, printed once per text (and place) as OpenSCAD does."""
        line = f"DEPRECATED: {message}{self.where(pos)}"
        if line not in self.deprecations:
            self.deprecations.add(line)
            self.result.log.append(line)

    def error(self, reason: str, pos: ast.Pos) -> ScadRuntimeError:
        source_line = None
        try:
            source_line = read_source(Path(pos[0])).split("\n")[pos[1] - 1]
        except (OSError, IndexError):
            pass
        error = ScadRuntimeError(reason, self.display(pos[0]), pos[1], pos[2], source_line)
        error.call_trace = CallTrace(self.calls.copy(), self.where)
        return error

    def recursion_error(self, name: str, pos: ast.Pos, *, call_on_stack: bool = True) -> ScadRuntimeError:
        """OpenSCAD's error for a function call past the depth limit, at the call's `pos`. The call
        itself is no frame of its TRACE lines (openscad checks the depth before it enters the call):
        `call_on_stack` says it was pushed on the call stack already, and is left out."""
        error = self.error(f"Recursion detected calling function '{name}'", pos)
        if call_on_stack:
            del error.call_trace.frames[-1:]
        return error

    # ------------------------------------------------------------------ arguments

    def arguments(self, args: tuple[ast.Argument, ...], scope: Scope,
                  pos: ast.Pos | None = None) -> tuple[list[Value], dict[str, Value]]:
        """Argument values; a name given twice keeps its last value, with OpenSCAD's warning at `pos`."""
        positional: list[Value] = []
        named: dict[str, Value] = {}
        for arg in args:
            value = self.expr(arg.value, scope)
            if arg.name is None:
                positional.append(value)
            else:
                if arg.name in named and pos is not None:
                    self.warn(f"argument {arg.name} supplied more than once", pos)
                named[arg.name] = value
        return positional, named

    def bind(self, params: tuple, args: tuple[ast.Argument, ...], caller: Scope, frame: Scope,
             pos: ast.Pos, quiet: bool = False) -> None:
        """Bind call arguments to parameters in `frame` as OpenSCAD 2021.01 does: every parameter's
        default first (evaluated in the definition's scope), then the arguments matched (with its
        warnings; none where `quiet`: a tail call bound before) and evaluated in its order."""
        key = (id(args), id(params), quiet)
        ready = self._bindings.get(key)
        if ready is None:  # matched once per call site and definition
            ready_params = self.compiled.parameters(params)
            matched = match(tuple(arg.name for arg in args), ready_params.names, None, quiet)
            steps = tuple((name, self.compiled(args[index].value)) for name, index in matched.evaluate)
            self.variable_names.update(name for name, _ in steps)
            ready = self._bindings[key] = (args, params, ready_params.pairs, matched.warnings, steps)
        _, _, pairs, warnings, steps = ready
        home = frame.parent if frame.parent is not None else frame  # defaults see the definition's scope
        defaults = [(name, UNDEF if default is None else default(home)) for name, default in pairs]
        self.warn_matching(warnings, pos, caller)
        values = [(name, closure(caller)) for name, closure in steps]
        if self.libraries and frame.parent is not None:
            self.enter_library(frame, frame.parent, caller)
        frame.vars.update(defaults)
        frame.vars.update(values)

    def warn_matching(self, warnings: tuple[str, ...], pos: ast.Pos, caller: Scope) -> None:
        """A call's argument-matching warnings (argument_order.match) where OpenSCAD gives each:
        "supplied more than once" at the call, the others named after the caller's library too."""
        for message in warnings:
            if message.startswith("argument "):
                self.warn(message, pos)
            else:
                self.warn(message, pos, self.library_dir(caller))

    def tail_defaults(self, args: tuple[ast.Argument, ...], left_out: tuple, scope: Scope) -> dict[str, Value]:
        """The values of the parameters tail call `args` leaves out ((name, default closure or None)
        pairs), evaluated in `scope`, where the call is, the first time it runs and kept for good
        (OpenSCAD 2021.01's FunctionCall::defaultArguments); a fresh dict each time."""
        entry = self._tail_defaults.get(id(args))
        if entry is None:
            values = {name: UNDEF if default is None else default(scope) for name, default in left_out}
            entry = self._tail_defaults[id(args)] = (args, values)  # args: keeps the id its own
        return dict(entry[1])

    def enter_library(self, frame: Scope, definition: Scope, caller: Scope) -> None:
        """A call from outside into a used library sees the library's top-level `$` variables
        before the caller's (OpenSCAD puts a fresh context of the library on top of the stack)."""
        library = self.file_scope(definition)
        if id(library) in self.libraries and self.file_scope(caller) is not library:
            for name, value in library.vars.items():
                if name.startswith("$"):
                    frame.vars[name] = value

    def enter(self, kind: str, name: str, pos: ast.Pos) -> None:
        self.depth += 1
        if self.depth > MAX_MODULE_DEPTH:
            self.depth = 0
            raise self.error(f"Recursion detected calling {kind} '{name}'", pos)

    # ------------------------------------------------------------------ loops, echo, assert

    def loop_scopes(self, args: tuple[ast.Argument, ...], scope: Scope, pos: ast.Pos) -> Iterator[Scope]:
        """One scope per iteration; several variables nest, the first outermost (none: no iteration)."""
        if not args:
            return
        self.variable_names.update(arg.name for arg in args if arg.name is not None)
        first, rest = args[0], args[1:]
        if not rest and first.name is not None:
            name = first.name
            for value in self.iterate(self.expr(first.value, scope), pos):
                yield Scope(parent=scope, vars={name: value})
            return
        for value in self.iterate(self.expr(first.value, scope), pos):
            inner = Scope(parent=scope)
            if first.name is not None:
                inner.vars[first.name] = value
            if rest:
                yield from self.loop_scopes(rest, inner, pos)
            else:
                yield inner

    def comprehension_scopes(self, args: tuple[ast.Argument, ...], scope: Scope,
                             pos: ast.Pos) -> Iterator[Scope]:
        """A list comprehension's iterations: like loop_scopes, but one scope per variable level,
        set anew each iteration (as OpenSCAD 2021.01 evaluates `[for (...) ...]`)."""
        if not args:
            return
        self.variable_names.update(arg.name for arg in args if arg.name is not None)
        first, rest = args[0], args[1:]
        inner = Scope(parent=scope)
        for value in self.iterate(self.expr(first.value, scope), pos):
            if first.name is not None:
                inner.vars[first.name] = value
            if rest:
                yield from self.comprehension_scopes(rest, inner, pos)
            else:
                yield inner

    def iterate(self, value: Value, pos: ast.Pos) -> Iterator[Value]:
        if isinstance(value, Range):
            return iter(self.range_values(value, pos))
        if isinstance(value, tuple):
            return iter(value)
        if isinstance(value, str):
            return iter(utf8.characters(value))
        return iter(() if value is UNDEF else (value,))

    def range_values(self, r: Range, pos: ast.Pos) -> list[float]:
        start, end = r.start, r.end
        if r.step == 1.0 and start.is_integer() and end.is_integer() and -2.0**31 < start <= end < 2.0**31 \
                and end - start < MAX_RANGE:
            # whole numbers one apart (most loops): begin + i * 1.0 is exactly the integer begin + i
            values = list(map(float, range(int(start), int(end) + 1)))
            values[0] = start  # the first is begin itself (-0 stays -0)
            return values
        n = range_count(r)
        if n > MAX_RANGE:
            self.warn(f"Bad range parameter in for statement: too many elements ({n})", pos)
            return []
        return [r.start + i * r.step if i else r.start for i in range(n)]  # the first is begin itself

    def echo(self, args: tuple[ast.Argument, ...], scope: Scope) -> None:
        items = [(a.name, self.expr(a.value, scope)) for a in args]
        self.result.log.append(self._fmt.echo_line(items))

    def check_assert(self, args: tuple[ast.Argument, ...], scope: Scope, pos: ast.Pos) -> None:
        """assert() as OpenSCAD 2021.01 runs it: the arguments matched to (condition, message), with
        the matching's warnings; then both evaluated, in that order, the message whether or not the
        condition holds (another argument never); then the condition tested."""
        matched = match(tuple(arg.name for arg in args), ASSERT_PARAMETERS)
        self.warn_matching(matched.warnings, pos, scope)
        given = dict(matched.evaluate)  # parameter -> the index of the argument giving it
        values = {key: self.expr(args[given[key]].value, scope) for key in ASSERT_PARAMETERS if key in given}
        if "condition" not in values:
            # OpenSCAD looks up the missing parameter as a variable
            self.warn("Ignoring unknown variable 'condition'", pos)
            reason = "Assertion failed"
        elif self._ops.is_true(values["condition"]):
            return
        else:
            reason = f"Assertion '{self._fmt.expr_text(args[given['condition']].value)}' failed"
        if "message" in values:
            reason += f": {self._fmt.echo_repr(values['message'])}"
        raise self.error(reason, pos)

    # ------------------------------------------------------------------ expressions

    def expr(self, e: Any, scope: Scope) -> Value:
        entry = self._closures.get(id(e))
        if entry is not None:
            return entry[1](scope)
        literal = _literal_value(e)  # a statement's literal argument: evaluated once, not worth a closure
        return self.compiled(e)(scope) if literal is None else literal

    def _var(self, e: ast.Var, scope: Scope) -> Value:
        """A `$` variable (plain names are closures in solidgen.scad.compiled)."""
        if e.name == "$children":
            # the lexically enclosing module's count, also inside the children it passes on
            frame = scope.frame()
            if frame is not None and "$children" in frame.vars:
                return frame.vars["$children"]
        value = scope.lookup(e.name)
        if value is MISSING:
            if e.name == "$parent_modules" and self.stack:
                # openscad sets it in each module's frame to the stack's size, also seen by the
                # arguments of the module being instantiated: the size now is that
                return float(len(self.stack))
            self.warn(f"Ignoring unknown variable '{e.name}'", e.pos)
            return UNDEF
        return value

    def let_scope(self, args: tuple[ast.Argument, ...], scope: Scope, pos: ast.Pos | None = None) -> Scope:
        """let()'s scope: assignments in order, each seeing those before; OpenSCAD's warnings
        for a repeated name (the first wins) and a value without a name."""
        inner = Scope(parent=scope)
        self.variable_names.update(arg.name for arg in args if arg.name is not None)
        for arg in args:
            if arg.name is None:
                value = self.expr(arg.value, inner)
                self.warn(f"Assignment without variable name {self._fmt.echo_repr(value)}", pos)
            elif arg.name in inner.vars:
                value = self.expr(arg.value, inner)
                self.warn(f"Ignoring duplicate variable assignment {arg.name} = {self._fmt.echo_repr(value)}", pos)
            else:
                inner.vars[arg.name] = self.expr(arg.value, inner)
        return inner

    def builtin_function(self, name: str) -> Callable[..., Value] | None:
        if self._builtins is None:
            from solidgen.scad.functions import FUNCTIONS
            self._builtins = FUNCTIONS
        return self._builtins.get(name)

    def parent_module(self, e: ast.Call, scope: Scope) -> Value:
        args, named = self.arguments(e.args, scope)
        values = [*args, *named.values()]
        if len(values) > 1 or (values and not isinstance(values[0], float)):
            return UNDEF  # openscad answers these without a word
        n = c_int(values[0]) if values else 1  # parent_module() is the parent
        if n < 0:
            self.warn(f"Negative parent module index ({n}) not allowed", e.pos)
            return UNDEF
        # the module whose body is running is stack[-1]; the call itself is not on the stack
        stack = self.stack
        if n >= len(stack):
            self.warn(f"Parent module index ({n}) greater than the number of modules on the stack", e.pos)
            return UNDEF
        return stack[len(stack) - 1 - n]

    def tail_bound(self, args: tuple[ast.Argument, ...]) -> bool:
        """Whether a tail call with these (ast) arguments was bound before. OpenSCAD 2021.01 matches
        a tail call's arguments to parameters once per call in the source, warning only then."""
        if id(args) in self._tail_calls:
            return True
        self._tail_calls[id(args)] = args  # the value keeps the id from being reused
        return False

def _number(e: Any) -> float | None:
    """The value of a number literal, or of a negated one (as the compiled closures compute it)."""
    kind = type(e)
    if kind is ast.Number:
        return float(e.value)
    if kind is ast.UnaryOp and e.op == "-" and type(e.operand) is ast.Number:
        return -float(e.operand.value)
    return None


def _literal_value(e: Any) -> Value | None:
    """The value of a number, or of a vector of numbers, written out; None for anything else."""
    number = _number(e)
    if number is not None or type(e) is not ast.Vector:
        return number
    values = []
    for item in e.items:
        number = _number(item)
        if number is None:
            return None
        values.append(number)
    return tuple(values)


# the handlers of the nodes solidgen.scad.compiled leaves to the evaluator: `$children`
_EXPR: dict[type, Callable[[Expressions, Any, Scope], Value]] = {ast.Var: Expressions._var}
