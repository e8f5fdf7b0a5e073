"""Scopes of the OpenSCAD evaluator: lexical variables, functions and modules; `$special` names dynamic."""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

from solidgen.scad import ast
from solidgen.scad.values import UNDEF, Value

MISSING: Any = object()

# the $ variables OpenSCAD 2021.01 defines before a file runs (render mode: $preview false; from the
# command line no view is set yet: $vpr [0, 0, 0], $vpd 500)
SPECIAL_DEFAULTS: dict[str, Value] = {
    "$fn": 0.0, "$fa": 12.0, "$fs": 2.0, "$t": 0.0, "$preview": False,
    "$vpr": (0.0, 0.0, 0.0), "$vpt": (0.0, 0.0, 0.0), "$vpd": 500.0, "$vpf": 22.5,
}


@dataclass(eq=False, slots=True)
class UserModule:
    """A module definition with the scope it was defined in."""

    definition: ast.ModuleDef
    scope: Scope


@dataclass(eq=False, slots=True)
class UserFunction:
    """A function definition with the scope it was defined in."""

    definition: ast.FunctionDef
    scope: Scope
    # the used library's file scope `scope` lies in (None: none), found on the first call
    library: Any = MISSING
    # its generated Python function (solidgen.scad.codegen; None: not generated), made once it is called often
    generated: Any = MISSING


class Scope:
    """One scope. Plain names resolve through `parent` (lexical); `$names` through
    `caller` where this scope is a call frame, else through `parent` (dynamic).

    A plain __slots__ class rather than a dataclass: the evaluator makes one per call,
    loop iteration and let(), so construction cost shows in function-heavy libraries.
    """

    __slots__ = ("caller", "children", "functions", "home", "modules", "parent", "vars")

    def __init__(self, parent: Scope | None = None, caller: Scope | None = None,
                 vars: dict[str, Value] | None = None, functions: dict[str, UserFunction] | None = None,
                 modules: dict[str, UserModule] | None = None, children: Any = None) -> None:
        self.parent = parent
        self.caller = caller
        self.vars: dict[str, Value] = {} if vars is None else vars
        self.functions: dict[str, UserFunction] = {} if functions is None else functions
        self.modules: dict[str, UserModule] = {} if modules is None else modules
        self.children = children  # for a module's frame: (statements, call-site scope)
        # where a search for a function starts (see LocalScope); None: this scope itself, not a
        # reference to self, which would make every scope a cycle only the garbage collector frees
        self.home: Scope | None = None

    def lookup(self, name: str) -> Value:
        """The variable's value, or MISSING when no scope defines it."""
        scope: Scope | None = self
        if name[:1] == "$":
            while scope is not None:
                value = scope.vars.get(name, MISSING)
                if value is not MISSING:
                    return value
                scope = scope.caller if scope.caller is not None else scope.parent
            return MISSING
        while scope is not None:
            value = scope.vars.get(name, MISSING)
            if value is not MISSING:
                return value
            scope = scope.parent
        return MISSING

    def special(self, name: str) -> Value:
        """A `$name` from the dynamic scope (undef when unset)."""
        value = self.lookup(name)
        return UNDEF if value is MISSING else value

    def specials(self, names: tuple[str, ...]) -> list[Value]:
        """Several `$names` from the dynamic scope in one walk (undef where unset): a primitive
        reads $fn, $fa and $fs, each to the top of a deep tree's chain of scopes."""
        found: list[Value] = [MISSING] * len(names)
        left = len(names)
        scope: Scope | None = self
        while scope is not None:
            variables = scope.vars
            if variables:
                for i, name in enumerate(names):
                    if found[i] is MISSING and name in variables:
                        found[i] = variables[name]
                        left -= 1
                if not left:
                    return found
            scope = scope.caller if scope.caller is not None else scope.parent
        return [UNDEF if value is MISSING else value for value in found]

    def function(self, name: str) -> UserFunction | None:
        scope: Scope | None = self.home or self
        while scope is not None:
            found = scope.functions.get(name)
            if found is not None:
                return found
            scope = scope.parent
        return None

    def module(self, name: str) -> UserModule | None:
        scope: Scope | None = self
        while scope is not None:
            found = scope.modules.get(name)
            if found is not None:
                return found
            scope = scope.parent
        return None

    def frame(self) -> Scope | None:
        """The lexically enclosing module frame (the one `children()` refers to)."""
        scope: Scope | None = self
        while scope is not None:
            if scope.children is not None:
                return scope
            scope = scope.parent
        return None


_NO_DEFINITIONS: Any = MappingProxyType({})  # read-only: a LocalScope never holds definitions


class LocalScope(Scope):
    """A scope of variables only: a function call's frame, a let(), a list comprehension's loop.

    It holds no definitions (its `functions` and `modules` are one shared read-only empty
    mapping, class attributes that cannot be assigned), and `home` is its nearest ancestor
    that can: a function's name resolves from there. Expressions make millions of these.
    """

    __slots__ = ()
    functions = _NO_DEFINITIONS
    modules = _NO_DEFINITIONS
    children = None

    def __init__(self, parent: Scope | None, vars: dict[str, Value], caller: Scope | None = None) -> None:
        self.parent = parent
        self.caller = caller
        self.vars = vars
        self.home = None if parent is None else parent.home or parent
