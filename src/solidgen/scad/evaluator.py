"""The OpenSCAD 2021.01 evaluator: an ast.File to top-level CSG nodes, ECHO lines and WARNING lines.

`evaluate_file(path)` and `evaluate_source(text)` return a `Result`. Scoping
is OpenSCAD's: the last assignment in a scope wins and is visible from the
scope's start; `$special` names are dynamic; include splices text, use
imports modules and functions only.
"""

from __future__ import annotations

import math
import sys
import threading
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from solidgen import api
from solidgen.csg import dump as csg_dump
from solidgen.csg import nodes as N
from solidgen.scad import ast
from solidgen.scad.context import MISSING, SPECIAL_DEFAULTS, Scope, UserFunction, UserModule
from solidgen.scad.loader import Loader, read_source
from solidgen.scad.modules import BUILTIN_MODULES, BuiltinCall, instantiate
from solidgen.scad.parser import parse
from solidgen.scad.runtime_errors import ScadRuntimeError
from solidgen.scad.values import UNDEF, FunctionValue, Range, Value

MAX_DEPTH = 3000            # nested user module/function calls before "Recursion detected"
MAX_TAIL_CALLS = 1_000_000  # tail-recursive iterations of one call
MAX_RANGE = 10_000_000      # elements one range may expand to
_STACK_BYTES = 512 * 1024 * 1024
_CONTROL = {"for", "intersection_for", "let", "echo", "assert", "children"}


@dataclass
class Result:
    """What a run gives: top-level nodes, the ECHO and WARNING lines, and the modifiers.

    `log` holds every line in the order OpenSCAD prints them; `modifiers` maps
    id(node) to "#" or "%" for highlighted and background subtrees.
    """

    nodes: list[N.Node] = field(default_factory=list)
    log: list[str] = field(default_factory=list)
    modifiers: dict[int, str] = field(default_factory=dict)

    @property
    def root(self) -> N.Node:
        return api.group(self.nodes)

    @property
    def echo(self) -> list[str]:
        return [line for line in self.log if line.startswith("ECHO:")]

    @property
    def warnings(self) -> list[str]:
        return [line for line in self.log if not line.startswith("ECHO:")]

    def csg(self) -> str:
        """OpenSCAD's .csg text, with `#` and `%` in front of modified subtrees as OpenSCAD writes them."""
        if not self.modifiers:
            return csg_dump.dump(self.nodes) if self.nodes else ""
        out: list[str] = []
        for node in self.nodes:
            self._csg_lines(node, 0, out)
        return "".join(line + "\n" for line in out)

    def _marked(self, node: N.Node) -> bool:
        return id(node) in self.modifiers or any(self._marked(c) for c in node.children)

    def _csg_lines(self, node: N.Node, depth: int, out: list[str]) -> None:
        pad = "\t" * depth
        mark = self.modifiers.get(id(node), "")
        if not self._marked(node) or (mark and not any(self._marked(c) for c in node.children)):
            lines = csg_dump.dump(node).rstrip("\n").split("\n")
            out.extend((mark if i == 0 else "") + pad + line for i, line in enumerate(lines))
            return
        head = csg_dump.dump(replace(node, children=())).rstrip("\n").rstrip(";")
        out.append(f"{mark}{pad}{head} {{")  # OpenSCAD writes the modifier before the tabs
        for child in node.children:
            self._csg_lines(child, depth + 1, out)
        out.append(pad + "}")


@dataclass(eq=False)
class _Body:
    """A statement list made ready: definitions, assignments (last wins, first place), instantiations."""

    assignments: list[ast.Assignment]
    functions: list[ast.FunctionDef]
    modules: list[ast.ModuleDef]
    instances: list[ast.Statement]
    uses: list[tuple[ast.Use, Path | None]]


class _TailCall:
    __slots__ = ("function", "args", "pos")

    def __init__(self, function: UserFunction, args: tuple[ast.Argument, ...], pos: ast.Pos) -> None:
        self.function, self.args, self.pos = function, args, pos


def _ops() -> Any:
    from solidgen.scad import operators
    return operators


def _format() -> Any:
    from solidgen.scad import format as fmt
    return fmt


class Evaluator:
    """One run: the loader, the output lines, the module stack and the call depth."""

    def __init__(self, loader: Loader, main_dir: Path | None, defines: dict[str, Value],
                 preview: bool = False) -> None:
        self.preview = preview
        self.loader = loader
        self.main_dir = main_dir
        self.defines = defines
        self.result = Result()
        self.stack: list[str] = []
        self.depth = 0
        self.root_nodes: list[N.Node] | None = None
        self._bodies: dict[int, tuple[tuple, _Body]] = {}
        self._used: dict[Path, Scope] = {}
        self._fmt = _format()
        self._ops = _ops()

    # ------------------------------------------------------------------ messages

    def where(self, pos: ast.Pos | None) -> str:
        if pos is None or not pos[1]:
            return ""
        return f" in file {self.display(pos[0])}, line {pos[1]}"

    def display(self, filename: str) -> str:
        path = Path(filename)
        if self.main_dir is None or not path.is_absolute():
            return filename
        try:
            import os
            return os.path.relpath(path, self.main_dir)
        except ValueError:
            return filename

    def warn(self, message: str, pos: ast.Pos | None) -> None:
        self.result.log.append(f"WARNING: {message}{self.where(pos)}")

    def warner(self, pos: ast.Pos | None) -> Callable[[str], None]:
        return lambda message: self.warn(message, pos)

    def error(self, reason: str, pos: ast.Pos) -> ScadRuntimeError:
        source_line = None
        try:
            source_line = read_source(Path(pos[0])).split("\n")[pos[1] - 1]
        except (OSError, IndexError):
            pass
        return ScadRuntimeError(reason, self.display(pos[0]), pos[1], pos[2], source_line)

    # ------------------------------------------------------------------ bodies

    def body(self, statements: tuple, directory: Path | None) -> _Body:
        """The prepared body of a statement list (includes spliced), prepared once."""
        cached = self._bodies.get(id(statements))
        if cached is not None:
            return cached[1]
        assignments: list[ast.Assignment] = []
        where: dict[str, int] = {}
        made = _Body(assignments, [], [], [], [])
        for stmt in self._flatten(statements, directory):
            if isinstance(stmt, ast.Assignment):
                if stmt.name in where:
                    first = assignments[where[stmt.name]]
                    if stmt.name not in self.defines:
                        self.warn(f"{stmt.name} was assigned on line {first.pos[1]} but was overwritten", stmt.pos)
                    assignments[where[stmt.name]] = replace(stmt, pos=first.pos)
                else:
                    where[stmt.name] = len(assignments)
                    assignments.append(stmt)
            elif isinstance(stmt, ast.FunctionDef):
                made.functions.append(stmt)
            elif isinstance(stmt, ast.ModuleDef):
                made.modules.append(stmt)
                self.body(stmt.body, directory)
            elif isinstance(stmt, ast.Use):
                made.uses.append((stmt, self._resolve(stmt.path, stmt.pos, directory, "library")))
            else:
                made.instances.append(stmt)
                self._prepare_nested(stmt, directory)
        self._bodies[id(statements)] = (statements, made)
        return made

    def _prepare_nested(self, stmt: ast.Statement, directory: Path | None) -> None:
        if isinstance(stmt, ast.ModuleCall):
            self.body(stmt.children, directory)
        elif isinstance(stmt, ast.IfElse):
            self.body(stmt.then, directory)
            if stmt.otherwise is not None:
                self.body(stmt.otherwise, directory)
        elif isinstance(stmt, ast.Modifier):
            self._prepare_nested(stmt.statement, directory)

    def _flatten(self, statements: tuple, directory: Path | None) -> Iterator[ast.Statement]:
        for stmt in statements:
            if isinstance(stmt, ast.Block):
                yield from self._flatten(stmt.body, directory)
            elif isinstance(stmt, ast.Include):
                path = self._resolve(stmt.path, stmt.pos, directory, "include file")
                if path is not None:
                    yield from self._flatten(self.loader.load(path).body, path.parent)
            else:
                yield stmt

    def _resolve(self, name: str, pos: ast.Pos, directory: Path | None, what: str) -> Path | None:
        path = self.loader.resolve(name, directory)
        if path is None:
            self.warn(f"Can't open {what} '{name}'.", None if what == "library" else pos)
        return path

    def directory_of(self, pos: ast.Pos) -> Path | None:
        path = Path(pos[0])
        return path.parent if path.is_absolute() else self.main_dir

    def run_body(self, statements: tuple, scope: Scope, directory: Path | None,
                 defines: dict[str, Value] | None = None) -> list[N.Node]:
        """Define, assign, then instantiate: one scope's statements in OpenSCAD's order."""
        body = self.body(statements, directory)
        self.define(body, scope)
        for stmt in body.assignments:
            if defines is not None and stmt.name in defines:
                scope.vars[stmt.name] = defines[stmt.name]
            else:
                scope.vars[stmt.name] = self.expr(stmt.value, scope)
        if defines is not None:
            for name, value in defines.items():
                scope.vars.setdefault(name, value)
        nodes: list[N.Node] = []
        for stmt in body.instances:
            nodes.extend(self.statement(stmt, scope))
        return nodes

    def define(self, body: _Body, scope: Scope) -> None:
        for use, path in body.uses:
            if path is not None:
                library = self.used_scope(path)
                for name, fn in library.functions.items():
                    scope.functions.setdefault(name, fn)
                for name, mod in library.modules.items():
                    scope.modules.setdefault(name, mod)
        for f in body.functions:
            scope.functions[f.name] = UserFunction(f, scope)
        for m in body.modules:
            scope.modules[m.name] = UserModule(m, scope)

    def used_scope(self, path: Path) -> Scope:
        """A used file's own scope: its definitions, and its assignments evaluated there."""
        found = self._used.get(path)
        if found is None:
            found = Scope(parent=self.root_scope)
            self._used[path] = found
            body = self.body(self.loader.load(path).body, path.parent)
            self.define(body, found)
            for stmt in body.assignments:
                found.vars[stmt.name] = self.expr(stmt.value, found)
        return found

    # ------------------------------------------------------------------ statements

    def statement(self, stmt: ast.Statement, scope: Scope) -> list[N.Node]:
        if isinstance(stmt, ast.ModuleCall):
            return self.module_call(stmt, scope)
        if isinstance(stmt, ast.IfElse):
            branch = stmt.then if self._ops.is_true(self.expr(stmt.cond, scope)) else stmt.otherwise
            if branch is None:
                return [api.group()]
            return [api.group(self.run_body(branch, Scope(parent=scope), self.directory_of(stmt.pos)))]
        if isinstance(stmt, ast.Modifier):
            if stmt.op == "*":
                return []
            nodes = self.statement(stmt.statement, scope)
            if stmt.op == "!":
                if self.root_nodes is None:
                    self.root_nodes = nodes
            else:
                for node in nodes:
                    self.result.modifiers[id(node)] = stmt.op
            return nodes
        return []

    def module_call(self, call: ast.ModuleCall, scope: Scope) -> list[N.Node]:
        user = scope.module(call.name)
        if user is not None:
            return self.user_module(user, call, scope)
        if call.name in _CONTROL:
            return self.control(call, scope)
        if call.name in BUILTIN_MODULES:
            args, kwargs = self.arguments(call.args, scope)
            self.stack.append(call.name)
            try:
                inner = Scope(parent=scope, vars={k: v for k, v in kwargs.items() if k.startswith("$")})
                children = self.run_body(call.children, inner, self.directory_of(call.pos))
                node = instantiate(BuiltinCall(call.name, args, kwargs, tuple(children), inner.special,
                                               self.warner(call.pos), self._fmt.echo_repr))
            finally:
                self.stack.pop()
            return [] if node is None else [node]
        self.warn(f"Ignoring unknown module '{call.name}'", call.pos)
        return []

    def arguments(self, args: tuple[ast.Argument, ...], scope: Scope) -> tuple[list[Value], dict[str, Value]]:
        positional: list[Value] = []
        named: dict[str, Value] = {}
        for arg in args:
            value = self.expr(arg.value, scope)
            if arg.name is None:
                positional.append(value)
            else:
                named[arg.name] = value
        return positional, named

    def bind(self, params: tuple, args: tuple[ast.Argument, ...], caller: Scope, frame: Scope,
             pos: ast.Pos) -> None:
        """Bind call arguments to parameters in `frame` as OpenSCAD does, with its warnings."""
        positional, named = self.arguments(args, caller)
        names = [p[0] if isinstance(p, tuple) else p.name for p in params]
        if len(positional) > len(names):
            self.warn("Too many unnamed arguments supplied", pos)
        for name, value in zip(names, positional):
            frame.vars[name] = value
        for name, value in named.items():
            if name not in names and not name.startswith("$"):
                self.warn(f"variable {name} not specified as parameter", pos)
            frame.vars[name] = value
        for p in params:
            name, default = (p if isinstance(p, tuple) else (p.name, p.default))
            if name not in frame.vars:
                frame.vars[name] = UNDEF if default is None else self.expr(default, frame)

    def enter(self, kind: str, name: str, pos: ast.Pos) -> None:
        self.depth += 1
        if self.depth > MAX_DEPTH:
            self.depth = 0
            raise self.error(f"Recursion detected calling {kind} '{name}'", pos)

    def user_module(self, user: UserModule, call: ast.ModuleCall, scope: Scope) -> list[N.Node]:
        definition = user.definition
        frame = Scope(parent=user.scope, caller=scope, children=(call.children, scope, call.pos))
        self.bind(definition.params, call.args, scope, frame, call.pos)
        child_body = self.body(call.children, self.directory_of(call.pos))
        frame.vars["$children"] = float(len(child_body.instances))
        self.enter("module", definition.name, definition.pos)
        self.stack.append(call.name)
        try:
            nodes = self.run_body(definition.body, frame, self.directory_of(definition.pos))
        finally:
            self.stack.pop()
            self.depth -= 1
        return [api.group(nodes)]

    # ------------------------------------------------------------------ control modules

    def control(self, call: ast.ModuleCall, scope: Scope) -> list[N.Node]:
        name, directory = call.name, self.directory_of(call.pos)
        if name == "children":
            return self.children(call, scope)
        if name in ("for", "intersection_for"):
            nodes: list[N.Node] = []
            self.stack.append(name)
            try:
                for inner in self.loop_scopes(call.args, scope, call.pos):
                    nodes.extend(self.run_body(call.children, inner, directory))
            finally:
                self.stack.pop()
            return [api.intersection(nodes) if name == "intersection_for" else api.group(nodes)]
        if name == "let":
            inner = Scope(parent=scope)
            for arg in call.args:
                if arg.name is not None:
                    inner.vars[arg.name] = self.expr(arg.value, inner)
            return [api.group(self.run_body(call.children, inner, directory))]
        if name == "echo":
            self.echo(call.args, scope)
        else:
            self.check_assert(call.args, scope, call.pos)
        if not call.children:
            return []
        return [api.group(self.run_body(call.children, Scope(parent=scope), directory))]

    def children(self, call: ast.ModuleCall, scope: Scope) -> list[N.Node]:
        frame = scope.frame()
        if frame is None:
            return []
        statements, site, _ = frame.children
        body = self.body(statements, self.directory_of(call.pos))
        count = len(body.instances)
        args, _ = self.arguments(call.args, scope)
        inner = Scope(parent=site, caller=scope)
        self.define(body, inner)
        for stmt in body.assignments:
            inner.vars[stmt.name] = self.expr(stmt.value, inner)
        if not args:
            picked, single = list(range(count)), False
        elif isinstance(args[0], float):
            picked, single = [args[0]], True
        elif isinstance(args[0], tuple):
            picked, single = [v for v in args[0] if isinstance(v, float)], False
        elif isinstance(args[0], Range):
            picked, single = list(self.range_values(args[0], call.pos)), False
        else:
            self.warn(f"Bad parameter type ({self._fmt.echo_repr(args[0])}) for children, only accept: "
                      "empty, number, vector, range.", call.pos)
            return []
        nodes: list[N.Node] = []
        self.stack.append("children")
        try:
            for index in picked:
                i = int(index)
                if i < 0 or i >= count:
                    self.warn(f"Children index ({i}) out of bounds ({count} children)", None)
                    continue
                nodes.extend(self.statement(body.instances[i], inner))
        finally:
            self.stack.pop()
        if single:
            return nodes
        return [api.group(nodes)]

    def loop_scopes(self, args: tuple[ast.Argument, ...], scope: Scope, pos: ast.Pos) -> Iterator[Scope]:
        """One scope per iteration; several variables nest, the first outermost."""
        if not args:
            yield Scope(parent=scope)
            return
        first, rest = args[0], args[1:]
        for value in self.iterate(self.expr(first.value, scope), pos):
            inner = Scope(parent=scope)
            if first.name is not None:
                inner.vars[first.name] = value
            if rest:
                yield from self.loop_scopes(rest, inner, pos)
            else:
                yield inner

    def iterate(self, value: Value, pos: ast.Pos) -> Iterator[Value]:
        if isinstance(value, Range):
            return iter(self.range_values(value, pos))
        if isinstance(value, tuple):
            return iter(value)
        if isinstance(value, str):
            return iter(tuple(value))
        return iter((value,))

    def range_values(self, r: Range, pos: ast.Pos) -> list[float]:
        if r.step == 0 or math.isnan(r.step) or (r.end - r.start) / r.step < 0 \
                or any(math.isinf(x) for x in (r.start, r.step, r.end)):
            return []
        n = math.floor((r.end - r.start) / r.step) + 1
        if n > MAX_RANGE:
            self.warn(f"Bad range parameter in for statement: too many elements ({n}).", pos)
            return []
        return [r.start + i * r.step for i in range(n)]

    def echo(self, args: tuple[ast.Argument, ...], scope: Scope) -> None:
        items = [(a.name, self.expr(a.value, scope)) for a in args]
        self.result.log.append(self._fmt.echo_line(items))

    def check_assert(self, args: tuple[ast.Argument, ...], scope: Scope, pos: ast.Pos) -> None:
        if not args:
            return
        if self._ops.is_true(self.expr(args[0].value, scope)):
            return
        reason = f"Assertion '{self._fmt.expr_text(args[0].value)}' failed"
        if len(args) > 1:
            reason += f": {self._fmt.echo_repr(self.expr(args[1].value, scope))}"
        raise self.error(reason, pos)

    # ------------------------------------------------------------------ expressions

    def expr(self, e: Any, scope: Scope) -> Value:
        return _EXPR[type(e)](self, e, scope)

    def _number(self, e: ast.Number, scope: Scope) -> Value:
        return float(e.value)

    def _literal(self, e: Any, scope: Scope) -> Value:
        return e.value

    def _undef(self, e: ast.Undef, scope: Scope) -> Value:
        return UNDEF

    def _var(self, e: ast.Var, scope: Scope) -> Value:
        value = scope.lookup(e.name)
        if value is MISSING:
            if e.name == "$parent_modules":
                return float(len(self.stack))
            self.warn(f"Ignoring unknown variable '{e.name}'", e.pos)
            return UNDEF
        return value

    def _range(self, e: ast.Range, scope: Scope) -> Value:
        start = self.expr(e.start, scope)
        step = 1.0 if e.step is None else self.expr(e.step, scope)
        end = self.expr(e.end, scope)
        if not all(isinstance(v, float) for v in (start, step, end)):
            return UNDEF
        if e.step is None and start > end:
            self.result.log.append(
                "DEPRECATED: Using ranges of the form [begin:end] with begin value greater than the end value "
                f"is deprecated.{self.where(e.pos)}")
            start, end = end, start
        return Range(start, step, end)

    def _vector(self, e: ast.Vector, scope: Scope) -> Value:
        out: list[Value] = []
        for item in e.items:
            self.element(item, scope, out)
        return tuple(out)

    def element(self, item: Any, scope: Scope, out: list[Value]) -> None:
        """Append what one list element makes (comprehensions several, or none)."""
        kind = type(item)
        if kind is ast.LcFor:
            for inner in self.loop_scopes(item.args, scope, item.pos):
                self.element(item.body, inner, out)
        elif kind is ast.LcIf:
            if self._ops.is_true(self.expr(item.cond, scope)):
                self.element(item.then, scope, out)
            elif item.otherwise is not None:
                self.element(item.otherwise, scope, out)
        elif kind is ast.LcLet:
            self.element(item.body, self.let_scope(item.args, scope), out)
        elif kind is ast.LcEach:
            inner: list[Value] = []
            self.element(item.body, scope, inner)
            for value in inner:
                if isinstance(value, (tuple, str, Range)):
                    out.extend(self.iterate(value, item.pos))
                else:
                    out.append(value)
        elif kind is ast.LcForC:
            self.c_for(item, scope, out)
        else:
            out.append(self.expr(item, scope))

    def c_for(self, item: ast.LcForC, scope: Scope, out: list[Value]) -> None:
        current = self.let_scope(item.init, scope)
        for _ in range(MAX_RANGE):
            if not self._ops.is_true(self.expr(item.cond, current)):
                return
            self.element(item.body, current, out)
            following = Scope(parent=scope)
            for arg in item.update:
                following.vars[arg.name] = self.expr(arg.value, current)
            for name, value in current.vars.items():
                following.vars.setdefault(name, value)
            current = following
        self.warn("For loop counter exceeded limit", item.pos)

    def let_scope(self, args: tuple[ast.Argument, ...], scope: Scope) -> Scope:
        inner = Scope(parent=scope)
        for arg in args:
            if arg.name is not None:
                inner.vars[arg.name] = self.expr(arg.value, inner)
        return inner

    def _binary(self, e: ast.BinaryOp, scope: Scope) -> Value:
        left = self.expr(e.left, scope)
        if e.op == "&&":
            return self._ops.is_true(left) and self._ops.is_true(self.expr(e.right, scope))
        if e.op == "||":
            return self._ops.is_true(left) or self._ops.is_true(self.expr(e.right, scope))
        return self._ops.binary(e.op, left, self.expr(e.right, scope), self.warner(e.pos))

    def _unary(self, e: ast.UnaryOp, scope: Scope) -> Value:
        return self._ops.unary(e.op, self.expr(e.operand, scope), self.warner(e.pos))

    def _ternary(self, e: ast.Ternary, scope: Scope) -> Value:
        chosen = e.then if self._ops.is_true(self.expr(e.cond, scope)) else e.otherwise
        return self.expr(chosen, scope)

    def _index(self, e: ast.Index, scope: Scope) -> Value:
        value, index = self.expr(e.value, scope), self.expr(e.index, scope)
        if isinstance(value, (tuple, str)) and isinstance(index, float) and not math.isnan(index):
            i = math.floor(index) if math.isfinite(index) else -1
            return value[i] if 0 <= i < len(value) else UNDEF
        return UNDEF

    def _member(self, e: ast.Member, scope: Scope) -> Value:
        value = self.expr(e.value, scope)
        if isinstance(value, tuple):
            i = {"x": 0, "y": 1, "z": 2}.get(e.name, -1)
            return value[i] if 0 <= i < len(value) else UNDEF
        if isinstance(value, Range):
            return {"begin": value.start, "step": value.step, "end": value.end}.get(e.name, UNDEF)
        return UNDEF

    def _function_literal(self, e: ast.FunctionLiteral, scope: Scope) -> Value:
        return FunctionValue(tuple((p.name, p.default) for p in e.params), e.body, scope)

    def _let(self, e: ast.Let, scope: Scope) -> Value:
        return self.expr(e.body, self.let_scope(e.args, scope))

    def _assert(self, e: ast.Assert, scope: Scope) -> Value:
        self.check_assert(e.args, scope, e.pos)
        return UNDEF if e.body is None else self.expr(e.body, scope)

    def _echo(self, e: ast.Echo, scope: Scope) -> Value:
        self.echo(e.args, scope)
        return UNDEF if e.body is None else self.expr(e.body, scope)

    def _call(self, e: ast.Call, scope: Scope) -> Value:
        if isinstance(e.callee, ast.Var):
            name = e.callee.name
            user = scope.function(name)
            if user is not None:
                return self.call_user(user, e.args, scope, e.pos)
            value = scope.lookup(name)
            if isinstance(value, FunctionValue):
                return self.call_literal(value, e.args, scope, e.pos)
            if name == "parent_module":
                return self.parent_module(e, scope)
            builtin = self.builtin_function(name)
            if builtin is not None:
                args, kwargs = self.arguments(e.args, scope)
                from solidgen.scad.functions import Call
                return builtin(Call(args, kwargs, warn=self.warner(e.pos), pos=e.pos))
            self.warn(f"Ignoring unknown function '{name}'", e.pos)
            return UNDEF
        callee = self.expr(e.callee, scope)
        if isinstance(callee, FunctionValue):
            return self.call_literal(callee, e.args, scope, e.pos)
        self.warn(f"Can't call function on {self._fmt.echo_repr(callee)}", e.pos)
        return UNDEF

    def builtin_function(self, name: str) -> Callable[..., Value] | None:
        try:
            from solidgen.scad.functions import FUNCTIONS
        except ImportError:
            return None
        return FUNCTIONS.get(name)

    def parent_module(self, e: ast.Call, scope: Scope) -> Value:
        args, _ = self.arguments(e.args, scope)
        n = int(args[0]) if args and isinstance(args[0], float) else 0
        # the module whose body is running is stack[-1]; the call itself is not on the stack
        stack = self.stack
        if n < 0 or n >= len(stack):
            self.warn(f"Parent module index ({n}) greater than the number of modules on the stack", e.pos)
            return UNDEF
        return stack[len(stack) - 1 - n]

    def call_literal(self, fn: FunctionValue, args: tuple[ast.Argument, ...], scope: Scope,
                     pos: ast.Pos) -> Value:
        frame = Scope(parent=fn.scope, caller=scope)
        self.bind(fn.params, args, scope, frame, pos)
        self.enter("function", "function literal", pos)
        try:
            return self.expr(fn.body, frame)
        finally:
            self.depth -= 1

    def call_user(self, fn: UserFunction, args: tuple[ast.Argument, ...], scope: Scope, pos: ast.Pos) -> Value:
        definition = fn.definition
        self.enter("function", definition.name, definition.body.pos if hasattr(definition.body, "pos") else pos)
        try:
            for _ in range(MAX_TAIL_CALLS):
                frame = Scope(parent=fn.scope, caller=scope)
                self.bind(definition.params, args, scope, frame, pos)
                value = self.tail(definition.body, frame, fn)
                if not isinstance(value, _TailCall):
                    return value
                args, scope, pos = value.args, frame, value.pos
            raise self.error(f"Recursion detected calling function '{definition.name}'", definition.pos)
        finally:
            self.depth -= 1

    def tail(self, e: Any, scope: Scope, fn: UserFunction) -> Value | _TailCall:
        """Evaluate a function body; a ternary branch calling the same function comes back as a _TailCall."""
        while isinstance(e, ast.Ternary):
            e = e.then if self._ops.is_true(self.expr(e.cond, scope)) else e.otherwise
            if isinstance(e, ast.Call) and isinstance(e.callee, ast.Var) \
                    and scope.function(e.callee.name) is fn:
                return _TailCall(fn, e.args, e.pos)
        return self.expr(e, scope)

    # ------------------------------------------------------------------ a whole file

    def run_file(self, tree: ast.File) -> Result:
        self.root_scope = Scope(vars={**SPECIAL_DEFAULTS, "$preview": self.preview})
        top = Scope(parent=self.root_scope)
        directory = self.main_dir
        self.body(tree.body, directory)
        nodes = self.run_body(tree.body, top, directory, defines=self.defines)
        self.result.nodes = self.root_nodes if self.root_nodes is not None else nodes
        return self.result


_EXPR: dict[type, Callable[[Evaluator, Any, Scope], Value]] = {
    ast.Number: Evaluator._number, ast.String: Evaluator._literal, ast.Bool: Evaluator._literal,
    ast.Undef: Evaluator._undef, ast.Var: Evaluator._var, ast.Range: Evaluator._range,
    ast.Vector: Evaluator._vector, ast.BinaryOp: Evaluator._binary, ast.UnaryOp: Evaluator._unary,
    ast.Ternary: Evaluator._ternary, ast.Call: Evaluator._call, ast.Index: Evaluator._index,
    ast.Member: Evaluator._member, ast.FunctionLiteral: Evaluator._function_literal,
    ast.Let: Evaluator._let, ast.Assert: Evaluator._assert, ast.Echo: Evaluator._echo,
}


def _in_big_stack(work: Callable[[], Result]) -> Result:
    """Run `work` in a thread with a deep stack, so deep .scad recursion meets MAX_DEPTH, not the C stack."""
    box: dict[str, Any] = {}

    def target() -> None:
        try:
            box["result"] = work()
        except BaseException as error:  # handed to the caller's thread unchanged
            box["error"] = error

    old_limit = sys.getrecursionlimit()
    old_size = threading.stack_size()
    sys.setrecursionlimit(max(old_limit, 200_000))
    try:
        threading.stack_size(_STACK_BYTES)
        thread = threading.Thread(target=target, name="scad-evaluator")
        thread.start()
    finally:
        threading.stack_size(old_size)
    thread.join()
    sys.setrecursionlimit(old_limit)
    if "error" in box:
        error = box["error"]
        if isinstance(error, RecursionError):
            raise ScadRuntimeError("Recursion detected (the evaluator's stack is exhausted)") from None
        raise error
    return box["result"]


def evaluate_source(text: str, *, filename: str = "<string>", defines: dict[str, Value] | None = None,
                    search_path: list[Path] | None = None, preview: bool = False) -> Result:
    """Evaluate OpenSCAD source as `openscad` would.

    Args:
        text: the source.
        filename: its name, for messages; its folder is searched first by include/use.
        defines: `-D name=value` overrides of top-level assignments.
        search_path: folders after the file's own (default: OPENSCADPATH, then the built-in libraries).
        preview: the value of `$preview` (OpenSCAD's `-o x.csg` runs with true, a render with false).

    Raises:
        ScadSyntaxError: the source (or an included file) does not parse.
        ScadRuntimeError: OpenSCAD would stop with an ERROR (failed assertion, recursion).
    """
    loader = Loader() if search_path is None else Loader(search_path=list(search_path))
    path = Path(filename)
    main_dir = path.resolve().parent if path.suffix and filename != "<string>" else None
    tree = parse(text, filename=str(path.resolve()) if main_dir is not None else filename)
    evaluator = Evaluator(loader, main_dir, dict(defines or {}), preview)
    try:
        return _in_big_stack(lambda: evaluator.run_file(tree))
    except ScadRuntimeError as error:
        error.log = list(evaluator.result.log)  # the lines printed before OpenSCAD would stop
        raise


def evaluate_file(path: str | Path, *, defines: dict[str, Value] | None = None,
                  search_path: list[Path] | None = None, preview: bool = False) -> Result:
    """Evaluate a .scad file (UTF-8, or Latin-1 where that fails); see `evaluate_source`."""
    path = Path(path)
    return evaluate_source(read_source(path), filename=str(path), defines=defines, search_path=search_path,
                           preview=preview)
