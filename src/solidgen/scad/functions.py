"""The builtin functions of OpenSCAD 2021.01 over solidgen.scad.values, in one table.

`FUNCTIONS[name](Call(...))` gives the value; warnings go to the call's
callback in OpenSCAD's words, without the location (the evaluator adds it).
`parent_module` and the `$`-dependent builtins belong to the evaluator.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

from solidgen.scad.functions_dxf import DXF_FUNCTIONS
from solidgen.scad.functions_lists import (
    LIST_FUNCTIONS,
    chr_,
    chr_values,
    concat,
    concat_values,
    str_,
    str_values,
)
from solidgen.scad.functions_math import MATH_FUNCTIONS
from solidgen.scad.functions_random import rands
from solidgen.scad.values import UNDEF, FunctionValue, Value

__all__ = ["EAGER", "FUNCTIONS", "TYPE_TESTS", "Call", "LazyArgs"]

_UNREAD = object()


class LazyArgs(Sequence):
    """Argument values computed when a builtin first reads them, as OpenSCAD's builtins do:
    an argument that is never read is never evaluated (and never warns).

    Each argument is a closure of the scope it is evaluated in (`bound`), or a thunk."""

    __slots__ = ("_closures", "_scope", "_values")

    def __init__(self, thunks: Sequence[Callable[[], Value]] = ()) -> None:
        self._closures = [lambda _scope, thunk=thunk: thunk() for thunk in thunks]
        self._scope = None
        self._values: list[object] = [_UNREAD] * len(self._closures)

    @classmethod
    def bound(cls, closures: Sequence[Callable[[object], Value]], scope: object) -> LazyArgs:
        """The arguments `closure(scope)` for each closure (the compiled evaluator's call path)."""
        args = cls.__new__(cls)
        args._closures = closures
        args._scope = scope
        args._values = [_UNREAD] * len(closures)
        return args

    def __len__(self) -> int:
        return len(self._closures)

    def __iter__(self) -> Iterator[Value]:
        """The values in order, each computed on first reading (Sequence's own goes through __getitem__)."""
        values, closures, scope = self._values, self._closures, self._scope
        for i, closure in enumerate(closures):
            value = values[i]
            if value is _UNREAD:
                value = values[i] = closure(scope)
            yield value

    def __getitem__(self, index):
        if isinstance(index, slice):
            return [self[i] for i in range(*index.indices(len(self)))]
        value = self._values[index]
        if value is _UNREAD:
            value = self._values[index] = self._closures[index](self._scope)
        return value


class Call:
    """One builtin call: its argument values, a warning sink and the source position."""

    # document_root: the main file's folder, where OpenSCAD looks next for a file missing beside
    # the call (None where the caller does not know it)
    __slots__ = ("_log", "_warn", "args", "directory", "document_root", "kwargs", "names", "pos")

    def __init__(self, args: Sequence[Value] = (), kwargs: dict[str, Value] | None = None,
                 *, warn: Callable[[str], None] | None = None, pos: object = None,
                 log: Callable[[str], None] | None = None, names: Sequence[str | None] = (),
                 directory: Path | None = None, document_root: Path | None = None) -> None:
        self.document_root = document_root
        self.args = args if isinstance(args, LazyArgs) else list(args)
        self.kwargs = dict(kwargs or {})
        self.pos = pos
        self.names = list(names)  # the name of each of all_args() (None: positional), when known
        self.directory = directory  # where relative file names start (OpenSCAD: the main file's folder)
        self._warn = warn
        self._log = log

    @classmethod
    def prepared(cls, args: Sequence[Value], warn: Callable[[str], None] | None, pos: object,
                 log: Callable[[str], None] | None, names: list[str | None], directory: Path | None,
                 document_root: Path | None = None) -> Call:
        """A call without copying its parts: `args` a LazyArgs or list, `names` not changed later."""
        call = cls.__new__(cls)
        call.args, call.kwargs, call.pos, call.names, call.directory = args, {}, pos, names, directory
        call._warn, call._log, call.document_root = warn, log, document_root
        return call

    def warn(self, message: str) -> None:
        """Record a warning (the text after `WARNING: `, before ` in file ...`)."""
        if self._warn is not None:
            self._warn(message)

    def log(self, message: str) -> None:
        """Record a warning OpenSCAD prints without a location (a follow-up line)."""
        if self._log is not None:
            self._log(message)
        else:
            self.warn(message)

    def all_args(self) -> Sequence[Value]:
        """The values as written (a Call made with `kwargs` lists those after the positional ones):
        OpenSCAD 2021.01's builtins read their arguments by index, names or not."""
        if not self.kwargs:
            return self.args
        return [*self.args, *self.kwargs.values()]

    def named_args(self) -> list[tuple[str, Value]]:
        """(name, value) for every argument in order; positional ones are named ''."""
        values = self.all_args()
        names = self.names or [None] * len(self.args) + list(self.kwargs)
        return [(name or "", values[i]) for i, name in enumerate(names)]

    def argcount_warning(self, name: str) -> None:
        self.warn(f"{name}() number of parameters does not match")

    def convert_warning(self, name: str) -> None:
        self.warn(f"{name}() parameter could not be converted")


def _type_test(name: str, test: Callable[[Value], bool]) -> Callable[[Call], Value]:
    def builtin(call: Call) -> Value:
        args = call.all_args()
        if len(args) != 1:
            call.argcount_warning(name)
            return UNDEF
        return test(args[0])
    builtin.__name__ = name
    builtin.__doc__ = f"`{name}(x)`."
    return builtin


def _is_num(v: Value) -> bool:
    return isinstance(v, float) and v == v  # not nan (a bool is no float)


TYPE_TESTS: dict[str, Callable[[Value], bool]] = {
    "is_undef": lambda v: v is UNDEF,
    "is_bool": lambda v: isinstance(v, bool),
    "is_num": _is_num,
    "is_string": lambda v: isinstance(v, str),
    "is_list": lambda v: isinstance(v, tuple),
    "is_function": lambda v: isinstance(v, FunctionValue),
}
"""The one-argument type tests, each as a function of the value (the compiled evaluator calls them directly)."""

EAGER: dict[Callable[[Call], Value], Callable[[list[Value]], Value]] = {
    str_: str_values, concat: concat_values, chr_: chr_values}
"""Builtins that read every argument once, in order, and never warn, each with its function of the
argument values: the compiled evaluator evaluates the arguments itself and calls that."""

FUNCTIONS: dict[str, Callable[[Call], Value]] = {
    **MATH_FUNCTIONS,
    **LIST_FUNCTIONS,
    **DXF_FUNCTIONS,
    "rands": rands,
    **{name: _type_test(name, test) for name, test in TYPE_TESTS.items()},
    "version": lambda call: (2021.0, 1.0, 0.0),
    "version_num": lambda call: 20210100.0,
}
