"""The OpenSCAD 2021.01 evaluator: an ast.File to top-level CSG nodes, ECHO lines and WARNING lines.

`evaluate_file(path)` and `evaluate_source(text)` return a `Result`. Scoping
is OpenSCAD's: the last assignment in a scope wins and is visible from the
scope's start; `$special` names are dynamic; include splices text, use
imports modules and functions only. Statements and module instantiation live
here; expressions in `expressions.py`.
"""

from __future__ import annotations

import functools
import math
import os
import sys
import threading
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from solidgen import api
from solidgen.csg import nodes as N
from solidgen.scad import ast
from solidgen.scad.argument_order import match
from solidgen.scad.context import MISSING, SPECIAL_DEFAULTS, Scope, UserFunction, UserModule
from solidgen.scad.errors import ScadSyntaxError
from solidgen.scad.expressions import Expressions, message_place
from solidgen.scad.loader import Loader, read_source
from solidgen.scad.messages import MessageLog
from solidgen.scad.modules import BUILTIN_MODULES, PARAMETERS, PRIMITIVES, BuiltinCall, BuiltinSite, instantiate
from solidgen.scad.parser import parse
from solidgen.scad.runtime_errors import ScadRuntimeError
from solidgen.scad.values import UNDEF, Range, Value

_STACK_BYTES = 512 * 1024 * 1024
_CONTROL = {"for", "intersection_for", "let", "echo", "assert", "children", "child", "assign"}


@dataclass
class Result:
    """What a run gives: top-level nodes and the ECHO and WARNING lines.

    `log` holds every line in the order OpenSCAD prints them; `#` and `%`
    marks are `Modifier` nodes in the tree.
    """

    nodes: list[N.Node] = field(default_factory=list)
    log: list[str] = field(default_factory=MessageLog)
    main_dir: Path | None = None  # the main file's folder: the .csg names files relative to it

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
        from solidgen.csg.dump import dump

        return dump(self.nodes, relative_to=self.main_dir) if self.nodes else ""


@dataclass(eq=False)
class _Body:
    """A statement list made ready: definitions, assignments (last wins, first place), instantiations."""

    assignments: list[ast.Assignment]
    functions: list[ast.FunctionDef]
    modules: list[ast.ModuleDef]
    instances: list[ast.Statement]
    uses: list[tuple[ast.Use, Path | None]]
    plain: bool = False  # instantiations only (most bodies): nothing to define or assign


class Evaluator(Expressions):
    """One run: the loader, the output lines, the module stack and the call depth."""

    def __init__(self, loader: Loader, main_dir: Path | None, defines: dict[str, Value],
                 preview: bool = False, main_file: str = "<string>") -> None:
        super().__init__()
        self.preview = preview
        self.main_file = main_file
        self.loader = loader
        self.main_dir = main_dir
        self.defines = defines
        self.result = Result()
        self.stack: list[str] = []
        self.depth = 0
        self.root_nodes: list[N.Node] | None = None
        self._bodies: dict[int, tuple[tuple, _Body]] = {}
        self._used: dict[Path, Scope] = {}
        self._including: list[Path] = []  # the include chain being spliced
        self._root_statement: ast.Statement | None = None
        self._one_child: list[N.Node] | None = None  # the last single child children(i) handed back
        self.check_parameter_ranges = False  # openscad's --check-parameter-ranges (set by the CLI)
        self._libraries: dict[Path, bool] = {}  # used files read: whether each parses
        self._literal_overwrites: dict[int, tuple] = {}  # id(module definition) -> (it, assignments)
        self.module_names: set[str] = set()  # every name some scope defines a module by (see define)
        self._builtin_sites: dict[int, tuple] = {}  # id(builtin module call) -> _builtin_site()
        self._caught: list | None = None  # the Python warnings recorded while run_file runs

    # ------------------------------------------------------------------ bodies

    def body(self, statements: tuple, directory: Path | None) -> _Body:
        """The prepared body of a statement list (includes spliced), prepared once."""
        cached = self._bodies.get(id(statements))
        if cached is not None:
            return cached[1]
        assignments: list[ast.Assignment] = []
        where: dict[str, int] = {}
        latest: dict[str, ast.Pos] = {}
        made = _Body(assignments, [], [], [], [])
        for stmt in self._flatten(statements, directory):
            if isinstance(stmt, ast.Assignment):
                self.variable_names.add(stmt.name)  # see Expressions.variable_names
                if stmt.name in where:
                    first = assignments[where[stmt.name]]
                    if stmt.name not in self.defines:
                        self._overwritten(stmt, latest[stmt.name])
                    assignments[where[stmt.name]] = replace(stmt, pos=first.pos)
                else:
                    where[stmt.name] = len(assignments)
                    assignments.append(stmt)
                latest[stmt.name] = stmt.pos
            elif isinstance(stmt, ast.FunctionDef):
                made.functions.append(stmt)
            elif isinstance(stmt, ast.ModuleDef):
                made.modules.append(stmt)
                if not ast.body_pending(stmt):  # the loader defers only bodies whose preparing shows nothing
                    self.body(stmt.body, directory)
            elif isinstance(stmt, ast.Use):
                # relative to the file the `use` is written in (an included file's own folder)
                found = self._resolve(stmt.path, stmt.pos, self.call_directory(stmt.pos) or directory, "library")
                if stmt.path.lower().endswith((".ttf", ".otf")):
                    # a font for text(), not a library: OpenSCAD registers it (text() here finds
                    # installed fonts only) and reads nothing from it
                    if found is None:
                        self.result.log.append(f"ERROR: Can't read font with path '{stmt.path}'")
                    continue
                made.uses.append((stmt, found))
            else:
                made.instances.append(stmt)
                self._prepare_nested(stmt, directory)
        # openscad reads the used files after the file itself, the last one named first (the order
        # its hash set of names gives for a few names)
        read = dict.fromkeys(found for _, found in made.uses if found is not None)
        for found in reversed(read):
            read[found] = self._library(found)
        made.uses = [(stmt, found if found is None else read[found]) for stmt, found in made.uses]
        made.plain = not (made.assignments or made.functions or made.modules or made.uses)
        self._bodies[id(statements)] = (statements, made)
        return made

    def _overwritten(self, stmt: ast.Assignment, previous: ast.Pos) -> None:
        """OpenSCAD's warning for a reassignment: within the main file; of a main-file assignment by
        an included file; within one other file on another line. None when the main file (or
        another file) overrides an included file's assignment."""
        if previous[0] == stmt.pos[0] == self.main_file:
            self.warn(f"{stmt.name} was assigned on line {previous[1]} but was overwritten", stmt.pos)
        elif previous[0] == self.main_file or (previous[0] == stmt.pos[0] and previous[1] != stmt.pos[1]):
            self.warn(f'{stmt.name} was assigned on line {previous[1]} of "{self.display(previous[0])}" '
                      "but was overwritten", stmt.pos)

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
                if path is not None and path in self._including:
                    # OpenSCAD refuses a file already open in the include chain (the main file is not
                    # in it: a file including itself is read once more, one level deep)
                    self.warn(f"Can't open include file '{stmt.path}'.", None)
                elif path is not None:
                    self._including.append(path)
                    try:
                        yield from self._flatten(self.loader.load(path).body, path.parent)
                    finally:
                        self._including.pop()
            else:
                yield stmt

    def _library(self, path: Path) -> Path | None:
        """A used file read as openscad 2021.01 reads it, once the using file is parsed: its path,
        its body prepared (so that its own used files are read in turn, depth first); None, with
        OpenSCAD's ERROR line (once per file), when it does not parse: openscad skips it and
        carries on."""
        known = self._libraries.get(path)
        if known is not None:  # read before (or being read: a cycle of uses)
            return path if known else None
        self._libraries[path] = True
        try:
            tree = self.loader.load(path)
        except ScadSyntaxError as error:
            self._libraries[path] = False
            self.result.log.append(f"ERROR: Parser error: syntax error in file {_shown(error.file)}, "
                                   f"line {error.line}")
            return None
        self.body(tree.body, path.parent)
        return path

    def _resolve(self, name: str, pos: ast.Pos, directory: Path | None, what: str) -> Path | None:
        path = self.loader.resolve(name, directory)
        if path is None:
            self.warn(f"Can't open {what} '{name}'.", None)
        return path

    def run_body(self, statements: tuple, scope: Scope, directory: Path | None,
                 defines: dict[str, Value] | None = None) -> list[N.Node]:
        """Define, assign, then instantiate: one scope's statements in OpenSCAD's order."""
        body = self.body(statements, directory)
        if not body.plain or defines is not None:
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
                # a library's own definitions only: what it uses in turn stays its own
                library = self.used_scope(path)
                own = self.body(self.loader.load(path).body, path.parent)
                for f in own.functions:
                    scope.functions.setdefault(f.name, library.functions[f.name])
                for m in own.modules:
                    scope.modules.setdefault(m.name, library.modules[m.name])
        for f in body.functions:
            scope.functions[f.name] = UserFunction(f, scope)
            self.function_names.add(f.name)  # calls of other names skip the search for a user function
            self.function_defs.setdefault(f.name, {})[id(f)] = f  # params not read: they may be still on disk
        for m in body.modules:
            scope.modules[m.name] = UserModule(m, scope)
            self.module_names.add(m.name)  # instantiations of other names skip the search for a user module

    def used_scope(self, path: Path) -> Scope:
        """A used file's own scope: its definitions, and its assignments evaluated there."""
        found = self._used.get(path)
        if found is None:
            found = Scope(parent=self.root_scope)
            self._used[path] = found
            self.libraries[id(found)] = path.parent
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
            self.calls.append(("if", stmt.pos))  # an instantiation in OpenSCAD: its TRACE lines name it
            try:
                branch = stmt.then if self._ops.is_true(self.expr(stmt.cond, scope)) else stmt.otherwise
                if branch is None:
                    return []  # a false `if` without `else` makes no node at all
                return [N.made_at(_group(self.run_body(branch, Scope(parent=scope), self.call_directory(stmt.pos))),
                                  functools.partial(message_place, stmt.pos, self.main_dir))]
            finally:
                self.calls.pop()
        if isinstance(stmt, ast.Modifier):
            if stmt.op == "*":
                return []
            nodes = self.statement(stmt.statement, scope)
            if stmt.op == "!":
                if self.root_nodes is None:
                    self.root_nodes, self._root_statement = nodes, stmt
                elif stmt is not self._root_statement:
                    self.warn("More than one Root Modifier (!)", stmt.pos)
            elif nodes is not self._one_child:  # OpenSCAD drops a mark on children(i): the node is the child's
                nodes = [N.made_at(N.Modifier(kind=stmt.op, children=(node,)), node.made_at) for node in nodes]
            return nodes
        return []

    def module_call(self, call: ast.ModuleCall, scope: Scope) -> list[N.Node]:
        self.calls.append((call.name, call.pos))
        try:
            nodes = self._module_call(call, scope)
        finally:
            self.calls.pop()
        if nodes:  # render-time messages name it (a child handed back as it is keeps its own)
            place = functools.partial(message_place, call.pos, self.main_dir)  # picklable, as the nodes are
            for node in nodes:
                N.made_at(node, place)
        return nodes

    def _module_call(self, call: ast.ModuleCall, scope: Scope) -> list[N.Node]:
        user = scope.module(call.name) if call.name in self.module_names else None
        if user is not None:
            return self.user_module(user, call, scope)
        if call.name in _CONTROL:
            return self.control(call, scope)
        if call.name in BUILTIN_MODULES:
            return self.builtin_module(call, scope)
        self.warn(f"Ignoring unknown module '{call.name}'", call.pos)
        return []

    def builtin_module(self, call: ast.ModuleCall, scope: Scope) -> list[N.Node]:
        """A builtin module's node: its arguments read (and warned of) before its children run, as
        OpenSCAD reads them."""
        site = self._builtin_sites.get(id(call))
        if site is None:
            site = self._builtin_sites[id(call)] = self._builtin_site(call)
        _, place, matching, steps, positional, specials = site
        warn = place.warn
        warn_args = self.local_warner(call.pos, scope) if self.libraries else warn
        bound = None
        if matching is None:  # solidgen's own modules: evaluated as written, bound by the module
            args, kwargs = self.arguments(call.args, scope, call.pos)
            specials = [key for key in kwargs if key[0] == "$"]
        else:  # matched first, then evaluated in OpenSCAD's order (see argument_order)
            for message in matching.warnings:
                (warn if message.startswith("argument ") else warn_args)(message)
            kwargs = {key: closure(scope) for key, closure in steps}
            args = [kwargs[key] for key in positional]
            bound = {key: value for key, value in kwargs.items() if key[0] != "$"} if specials else kwargs
        inner = Scope(parent=scope, vars={key: kwargs[key] for key in specials} if specials else None)
        log, later = self.result.log, None
        if call.name in PRIMITIVES:
            children = ()
            if call.children:  # OpenSCAD warns and never instantiates a primitive's children
                self.warn(f"module {call.name}() does not support child modules", call.pos)
        else:
            mark = len(log)
            children = tuple(self.run_body(call.children, inner, place.directory))
            if len(log) > mark:
                later = log[mark:]  # the children's messages come after the builtin's own
                del log[mark:]
        node = instantiate(self._caught, BuiltinCall(place, args, kwargs, children, inner, warn_args, bound))
        if later:
            log.extend(later)
        return [] if node is None else [node]

    def _builtin_site(self, call: ast.ModuleCall) -> tuple:
        """What a builtin instantiation needs of its place, made once per call site: (the call, kept
        alive for its id; its BuiltinSite; its arguments' matching to the module's PARAMETERS, or
        None for a module not there; the (key, closure) pairs in evaluation order; the positional
        arguments' keys as written; the `$` keys)."""
        pos = call.pos
        written = tuple(arg.name for arg in call.args)
        place = BuiltinSite(call.name, self.warner(pos), self._fmt.echo_repr, deprecate=self.deprecate,
                            note=self.result.log.append, deprecate_here=lambda message: self.deprecate(message, pos),
                            directory=self.call_directory(pos), document_root=self.main_dir,
                            check_ranges=self.check_parameter_ranges, line=pos[1], written=written)
        spec = PARAMETERS.get(call.name, MISSING)
        if spec is MISSING:
            return (call, place, None, (), (), ())
        # None: a module that never reads its arguments
        matching = match((), ()) if spec is None else match(written, spec[0], frozenset(spec[0] + spec[1]))
        steps = tuple((key, self.compiled(call.args[index].value)) for key, index in matching.evaluate)
        positional = tuple(key for key, index in sorted(matching.evaluate, key=lambda pair: pair[1])
                           if written[index] is None)
        specials = tuple(key for key, _ in matching.evaluate if key[0] == "$")
        return (call, place, matching, steps, positional, specials)

    def user_module(self, user: UserModule, call: ast.ModuleCall, scope: Scope) -> list[N.Node]:
        definition = user.definition
        frame = Scope(parent=user.scope, caller=scope, children=(call.children, scope, call.pos))
        # OpenSCAD's module name stack (parent_module, $parent_modules) holds the user modules
        # being instantiated, this one from before its arguments are evaluated
        self.stack.append(call.name)
        try:
            self.bind(definition.params, call.args, scope, frame, call.pos)
            child_body = self.body(call.children, self.call_directory(call.pos))
            frame.vars["$children"] = float(len(child_body.instances))
            for stmt in self._overwritten_parameters(definition):
                self.warn(f"Module {definition.name}: Parameter {stmt.name} is overwritten with a literal", stmt.pos)
            self.enter("module", definition.name, definition.pos)
            try:
                nodes = self.run_body(definition.body, frame, self.call_directory(definition.pos))
            finally:
                self.depth -= 1
        finally:
            self.stack.pop()
        return [_group(nodes)]

    def _overwritten_parameters(self, definition: ast.ModuleDef) -> tuple[ast.Assignment, ...]:
        """The module body's assignments of a literal to one of its parameters (OpenSCAD warns of each
        at every instantiation), found once per definition."""
        found = self._literal_overwrites.get(id(definition))
        if found is None:
            params = {p[0] if isinstance(p, tuple) else p.name for p in definition.params}
            found = self._literal_overwrites[id(definition)] = (definition, tuple(
                stmt for stmt in self.body(definition.body, self.call_directory(definition.pos)).assignments
                if stmt.name in params and _is_literal(stmt.value)))
        return found[1]

    # ------------------------------------------------------------------ control modules

    def control(self, call: ast.ModuleCall, scope: Scope) -> list[N.Node]:
        name, directory = call.name, self.call_directory(call.pos)
        if name == "children":
            return self.children(call, scope)
        if name == "child":
            self.deprecate("child() will be removed in future releases. Use children() instead.")
            return self.children(call, scope, deprecated_child=True)
        if name == "assign":
            self.deprecate("The assign() module will be removed in future releases. "
                           "Use a regular assignment instead.", call.pos)
            # unlike let(), every argument is evaluated in the caller's scope
            self.variable_names.update(arg.name for arg in call.args if arg.name is not None)
            inner = Scope(parent=scope, vars={arg.name: self.expr(arg.value, scope)
                                              for arg in call.args if arg.name is not None})
            return [_group(self.run_body(call.children, inner, directory))]
        if name in ("for", "intersection_for"):
            nodes: list[N.Node] = []
            for inner in self.loop_scopes(call.args, scope, call.pos):  # not on parent_module's stack
                nodes.extend(self.run_body(call.children, inner, directory))
            return [api.intersection(nodes) if name == "intersection_for" else _group(nodes)]
        if name == "let":
            inner = self.let_scope(call.args, scope, call.pos)
            return [_group(self.run_body(call.children, inner, directory))]
        if name == "echo":
            self.echo(call.args, scope)
        else:
            self.check_assert(call.args, scope, call.pos)
        if not call.children:
            return []
        return [_group(self.run_body(call.children, Scope(parent=scope), directory))]

    def _child_index(self, call: ast.ModuleCall, scope: Scope) -> int | None:
        """child(n)'s index (0 by default); None, with OpenSCAD's warning, when negative."""
        args, _ = self.arguments(call.args, scope)
        value = args[0] if args and isinstance(args[0], float) else 0.0
        index = math.trunc(value) if math.isfinite(value) else 0
        if index < 0:
            self.warn(f"Negative child index ({index}) not allowed", call.pos)
            return None
        return index

    def children(self, call: ast.ModuleCall, scope: Scope, deprecated_child: bool = False) -> list[N.Node]:
        """children(...) as OpenSCAD selects them; the deprecated child(n) is children(n), n 0 by default."""
        frame = scope.frame()
        if frame is None:
            if deprecated_child:
                self._child_index(call, scope)
            return []
        statements, site, _ = frame.children
        body = self.body(statements, self.call_directory(call.pos))
        count = len(body.instances)
        args, _ = self.arguments(call.args, scope)
        inner = Scope(parent=site, caller=scope)
        self.define(body, inner)
        for stmt in body.assignments:
            inner.vars[stmt.name] = self.expr(stmt.value, inner)
        if deprecated_child:
            index = self._child_index(call, scope)
            if index is None:
                return []
            picked, single = [index], True
        elif not args:
            picked, single = list(range(count)), False
        elif isinstance(args[0], float):
            picked, single = [args[0]], True
        elif isinstance(args[0], tuple):
            picked, single = [v for v in args[0] if isinstance(v, float)], False
        elif isinstance(args[0], Range):
            picked, single = list(self.range_values(args[0], call.pos)), False
            if len(picked) > 10000:
                self.warn(f"Bad range parameter for children: too many elements ({len(picked)})", call.pos)
                return []
        else:
            self.warn(f"Bad parameter type ({self._fmt.echo_repr(args[0])}) for children, only accept: "
                      "empty, number, vector, range", call.pos)
            return []
        nodes: list[N.Node] = []
        for index in picked:
            i = int(index)
            if deprecated_child and i >= count:
                self.warn(f"Child index ({i}) out of bounds ({count} children)", call.pos)
                continue
            if i < 0:
                self.warn(f"Negative children index ({i}) not allowed", None)
                continue
            if i >= count:
                self.warn(f"Children index ({i}) out of bounds ({count} children)", None)
                continue
            nodes.extend(self.statement(body.instances[i], inner))
        if single:
            self._one_child = nodes
            return nodes
        return [_group(nodes)]

    # ------------------------------------------------------------------ a whole file

    def run_file(self, tree: ast.File) -> Result:
        # $special defines ($t for an animation frame) are set before the file runs, as OpenSCAD sets $t
        specials = {name: value for name, value in self.defines.items() if name.startswith("$")}
        self.variable_names.update(self.defines)
        self.root_scope: Scope = Scope(vars={**SPECIAL_DEFAULTS, "$preview": self.preview, "PI": math.pi,
                                             **specials})
        top = Scope(parent=self.root_scope)
        directory = self.main_dir
        # one record of Python warnings for the whole run, not one per builtin instantiation (see
        # modules.instantiate: each builtin's own become its WARNING lines); any others are given on after
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            self._caught = caught
            try:
                self.body(tree.body, directory)
                nodes = self.run_body(tree.body, top, directory, defines=self.defines)
            finally:
                self._caught = None
        for item in caught:
            warnings.warn_explicit(item.message, item.category, item.filename, item.lineno)
        self.result.nodes = self.root_nodes if self.root_nodes is not None else nodes
        self.result.main_dir = self.main_dir
        self.check_viewport(top)
        return self.result

    def check_viewport(self, top: Scope) -> None:
        """OpenSCAD's words on a file's $vpr, $vpt, $vpd and $vpf (undef is not set): one that is not
        a view is a warning; one that is turns --viewall and --autocenter off, with a warning."""
        view = False
        for name, what in (("$vpr", "a vec3 or vec2 of numbers"), ("$vpt", "a vec3 or vec2 of numbers"),
                           ("$vpd", "a number"), ("$vpf", "a number")):
            value = top.vars.get(name, MISSING)
            if value is MISSING or value is UNDEF:
                continue
            ok = (isinstance(value, float) if what == "a number" else
                  isinstance(value, tuple) and len(value) in (2, 3) and all(isinstance(x, float) for x in value))
            view = view or ok
            if not ok:
                self.unplaced_warning(f"Unable to convert {name}={self._fmt.echo_repr(value)} to {what}")
        if view:
            self.unplaced_warning("Viewall and autocenter disabled in favor of $vp*")



def _group(nodes: list[N.Node]) -> N.Node:
    """api.group of the evaluator's own list of nodes, without api's flattening and checks."""
    return N.Group.frozen(tuple(nodes))


def _shown(file: str) -> str:
    """A file name as OpenSCAD's parse errors show it: relative to the working folder."""
    try:
        return os.path.relpath(file)
    except ValueError:  # another drive (Windows)
        return file


def _is_literal(e: Any) -> bool:
    """Whether an expression is a literal as OpenSCAD 2021.01 judges it (vectors of literals included)."""
    if isinstance(e, (ast.Number, ast.String, ast.Bool, ast.Undef)):
        return True
    return isinstance(e, ast.Vector) and all(_is_literal(item) for item in e.items)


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
    main_file = str(path.resolve()) if main_dir is not None else filename
    tree = parse(text, filename=main_file)
    evaluator = Evaluator(loader, main_dir, dict(defines or {}), preview, main_file=main_file)
    try:
        return _in_big_stack(lambda: evaluator.run_file(tree))
    except ScadRuntimeError as error:
        error.log = list(evaluator.result.log)  # the lines printed before OpenSCAD would stop
        raise


def evaluate_file(path: str | Path, *, defines: dict[str, Value] | None = None,
                  search_path: list[Path] | None = None, preview: bool = False) -> Result:
    """Evaluate a .scad file (UTF-8, its invalid bytes kept as OpenSCAD keeps them); see `evaluate_source`."""
    path = Path(path)
    return evaluate_source(read_source(path), filename=str(path), defines=defines, search_path=search_path,
                           preview=preview)
