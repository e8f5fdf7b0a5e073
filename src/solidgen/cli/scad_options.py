"""OpenSCAD's command line for .scad models: -D, -p/-P, --hardwarnings, .echo text and -d files.

`solidgen render` takes the flags the `openscad` 2021.01 binary takes, so that scripts and
Makefiles written for OpenSCAD can call solidgen instead. What each flag does was checked
against that binary:

- `-D name=value` appends `name=value;` after the file's text (after a line break and a
  line of its own, so its messages name the file and the line past the end of the file it
  lands on); the last assignment of a name wins at the place of the first, so a define
  overrides the file's own and may refer to the file's variables and functions.
- `-p file.json -P set` replaces the value of each top-level assignment the set names, read
  from the set's string by the kind of the file's own value (see `apply_parameter_set`); a set's
  value wins over a `-D` of the same name.
- `--hardwarnings` stops at the first WARNING and prints the calls under way as TRACE lines.
- `-o x.echo` writes every ECHO, WARNING, DEPRECATED, ERROR and TRACE line; a failed assertion
  still exits 0 there (only a parse error exits 1).
"""

from __future__ import annotations

import contextlib
import math
import os
import re
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

from solidgen.errors import SolidgenError

if TYPE_CHECKING:
    from solidgen.scad.runtime_errors import CallTrace


@dataclass
class OpenScadFlags:
    """The OpenSCAD flags of one `solidgen render` of a .scad file.

    Args:
        defines: the `-D` texts, `name=value` with an OpenSCAD expression as the value.
        param_file, param_set: `-p` and `-P`, a customizer parameter set to apply.
        hardwarnings: stop at the first WARNING.
        check_parameters: openscad's default true; false silences the warnings about the
            arguments of user modules (not of functions or builtins), as in openscad 2021.01.
        check_parameter_ranges: openscad's default false; true adds range warnings for
            the sizes and radii of cube, square, sphere, circle and cylinder and the factors of
            scale (`WARNING: cube(size=-1, ...)`), as openscad 2021.01 makes them.
        quiet: `-q`: keep only the ERROR lines (no ECHO, WARNING or TRACE), on the terminal
            and in a .echo file alike.
        deps_file: `-d`: write a Makefile rule naming the files the model read.
        make_command: `-m`: run `CMD 'file'` for each imported file that is missing.
    """

    defines: list[str] = field(default_factory=list)
    param_file: Path | None = None
    param_set: str | None = None
    hardwarnings: bool = False
    check_parameters: bool = True
    check_parameter_ranges: bool = False
    quiet: bool = False
    deps_file: Path | None = None
    make_command: str | None = None
    projection: str | None = None  # "perspective" or "ortho" for pictures
    view: frozenset[str] = frozenset()  # --view: of axes, crosshairs, edges, scales, wireframe
    viewall: bool = False  # with a gimbal --camera: its distance fits the model, as openscad's
    autocenter: bool = False  # with a gimbal --camera: it looks at the model's centre

    def scad_only(self) -> list[str]:
        """The flags given that mean something for a .scad model only."""
        given = {"-p/-P": self.param_file is not None, "--hardwarnings": self.hardwarnings, "-q": self.quiet,
                 "-d": self.deps_file is not None, "-m": self.make_command is not None}
        return [name for name, on in given.items() if on]

    def needs_own_run(self) -> bool:
        """Whether these flags need more than -D (which every .scad path takes)."""
        return bool(self.scad_only()) or self.projection is not None


# openscad 2021.01's flagConvert: true/on/1 and false/off/0, any case (its ctest passes
# --check-parameter-ranges=on)
_TRUTH = {"true": True, "on": True, "1": True, "false": False, "off": False, "0": False}
_PROJECTIONS = {"o": "ortho", "ortho": "ortho", "orthogonal": "ortho", "p": "perspective",
                "perspective": "perspective"}
_VIEWS = frozenset({"axes", "crosshairs", "edges", "scales", "wireframe"})
_COLORSCHEMES = ("Cornfield", "Metallic", "Sunset", "Starnight", "BeforeDawn", "Nature", "DeepOcean", "Solarized",
                 "Tomorrow", "Tomorrow Night", "Monotone")


def _truth(option: str, text: str | None, default: bool) -> bool:
    if text is None:
        return default
    try:
        return _TRUTH[text.strip().lower()]
    except KeyError:
        raise SolidgenError(f"{option} expects true or false (or on/off, 1/0), got {text!r}") from None


def flags_from_options(*, param_file: Path | None = None, param_set: str | None = None, hardwarnings: bool = False,
                       check_parameters: str | None = None, check_parameter_ranges: str | None = None,
                       quiet: bool = False, deps_file: Path | None = None, make_command: str | None = None,
                       render: bool = False, preview: bool = False, viewall: bool = False,
                       autocenter: bool = False, colorscheme: str | None = None,
                       projection: str | None = None, view: str | None = None) -> OpenScadFlags:
    """The flags of `render`'s OpenSCAD options, checked as openscad checks them.

    `--viewall` and `--autocenter` change a gimbal `--camera` as openscad does (without one,
    solidgen frames the whole model, centred, anyway); `--colorscheme` must name one of
    OpenSCAD's schemes, though pictures keep solidgen's colours.
    """
    if render and preview:
        raise SolidgenError("--render and --preview exclude each other: a picture of the evaluated geometry, "
                            "or a ray-cast preview of the CSG tree")
    if colorscheme is not None and colorscheme not in _COLORSCHEMES:
        raise SolidgenError(f"--colorscheme {colorscheme!r} is not one of OpenSCAD's: {', '.join(_COLORSCHEMES)}")
    chosen = None
    if projection is not None:
        chosen = _PROJECTIONS.get(projection.strip().lower())
        if chosen is None:
            raise SolidgenError(f"--projection expects o (ortho) or p (perspective), got {projection!r}")
    if (param_file is None) != (param_set is None):
        raise SolidgenError("-p FILE and -P SET go together: a customizer parameter file and the set in it to use")
    views = frozenset(word.strip().lower() for word in (view or "").split(",") if word.strip())
    if views - _VIEWS:
        raise SolidgenError(f"--view {view!r}: expected a comma-separated list of {', '.join(sorted(_VIEWS))}")
    return OpenScadFlags(param_file=param_file, param_set=param_set, hardwarnings=hardwarnings,
                         check_parameters=_truth("--check-parameters", check_parameters, True),
                         check_parameter_ranges=_truth("--check-parameter-ranges", check_parameter_ranges, False),
                         quiet=quiet, deps_file=deps_file, make_command=make_command, projection=chosen,
                         view=views, viewall=viewall, autocenter=autocenter)


class HardWarningStop(BaseException):
    """`--hardwarnings` met a WARNING: the run stops there (a BaseException, so that no
    `except Exception` inside the evaluator takes it for one of its own errors)."""

    def __init__(self, call_trace: CallTrace) -> None:
        super().__init__("stopped at a warning (--hardwarnings)")
        self.call_trace = call_trace  # builtin calls it leaves add their frames (runtime_errors.add_frame)

    @property
    def trace(self) -> list[str]:
        """The TRACE lines openscad prints after the warning: the calls under way, innermost first."""
        return self.call_trace.lines()


class ScadStopped(SolidgenError):
    """A .scad run stopped where OpenSCAD stops (a parse error, a failed assertion, a hard warning).

    The message is OpenSCAD's text from its first ERROR line on, less that line's "ERROR: ", so
    that the CLI's `ERROR: <message>` prints OpenSCAD's own lines; `printed` is how many lines
    (ECHO, WARNING) come before it and are printed as they are.
    """

    def __init__(self, message: str, printed: int) -> None:
        super().__init__(message)
        self.printed = printed

    @classmethod
    def from_lines(cls, lines: list[str]) -> ScadStopped:
        at = next((i for i, line in enumerate(lines) if line.startswith("ERROR: ")), None)
        if at is None:  # --hardwarnings: the WARNING and its TRACE lines are the message
            at = next((i for i, line in enumerate(lines) if line.startswith("WARNING: ")), len(lines) - 1)
            return cls("stopped at the first warning (--hardwarnings):\n" + "\n".join(lines[at:]), at)
        return cls("\n".join(lines[at:])[len("ERROR: "):], at)


def _module_call_places(tree, into: set) -> set:
    """The (file, line, column) of every module instantiation in a parsed file."""
    from dataclasses import fields, is_dataclass

    from solidgen.scad import ast

    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, tuple | list):
            stack.extend(node)
        elif is_dataclass(node):
            if isinstance(node, ast.ModuleCall):
                into.add(node.pos)
            stack.extend(getattr(node, f.name) for f in fields(node) if f.name != "pos")
    return into


_ARGUMENT_WARNINGS = ("WARNING: Too many unnamed arguments supplied", "WARNING: variable ")


def _openscad_log(evaluator: object, loader: object, tree: object, flags: OpenScadFlags) -> list[str]:
    """The run's message log with openscad's flags applied as lines arrive.

    --hardwarnings: the first WARNING line ends the run, and the calls under way become its
    TRACE lines (innermost first, as for an ERROR). --check-parameters false: no warnings of
    the arguments of user modules (those of functions and builtins stay, as in openscad).
    """
    from solidgen.scad.messages import MessageLog
    from solidgen.scad.modules import BUILTIN_MODULES
    from solidgen.scad.runtime_errors import CallTrace

    places: set | None = None
    if not flags.check_parameters:
        places = _module_call_places(tree, set())
        loader.on_load = lambda parsed: _module_call_places(parsed, places)  # type: ignore[attr-defined]

    def user_module_argument_warning(line: str) -> bool:
        if places is None or not line.startswith(_ARGUMENT_WARNINGS) or not evaluator.calls:  # type: ignore[attr-defined]
            return False
        if line.startswith("WARNING: variable ") and " not specified as parameter" not in line:
            return False
        name, pos = evaluator.calls[-1]  # type: ignore[attr-defined]
        return pos in places and name not in BUILTIN_MODULES

    class OpenScadLog(MessageLog):
        def append(self, line: str) -> None:  # type: ignore[override]
            if user_module_argument_warning(line):
                return
            super().append(line)
            if flags.hardwarnings and line.startswith("WARNING:"):
                raise HardWarningStop(CallTrace(evaluator.calls.copy(), evaluator.where))  # type: ignore[attr-defined]

    return OpenScadLog()


# ---------------------------------------------------------------------- -D and -p/-P


def _define_name(text: str) -> str:
    name, sep, _ = text.partition("=")
    if not sep or not name.strip():
        raise SolidgenError(f"-D expects name=value (an OpenSCAD assignment), got {text!r}")
    return name.strip()


def read_parameter_set(param_file: Path, param_set: str) -> dict[str, str]:
    """The named set of a customizer parameter file (`-p FILE -P SET`): name -> value text.

    Raises:
        SolidgenError: no such file, not JSON, not the customizer's layout, or no such set
            (openscad 2021.01 prints an ERROR for the first three and carries on, and silently
            ignores a missing set; solidgen stops, so that a typo does not pass unseen).
    """
    if not param_file.is_file():
        raise SolidgenError(f"-p {param_file}: no such parameter file")
    import json

    try:
        data = json.loads(param_file.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as err:
        raise SolidgenError(f"-p {param_file}: not valid JSON ({err})") from None
    sets = data.get("parameterSets") if isinstance(data, dict) else None
    if not isinstance(sets, dict):
        raise SolidgenError(f"-p {param_file}: no \"parameterSets\" object (OpenSCAD's customizer format is "
                            '{"parameterSets": {"name": {"var": "value"}}, "fileFormatVersion": "1"})')
    chosen = sets.get(param_set)
    if not isinstance(chosen, dict):
        names = ", ".join(repr(n) for n in sets) or "none"
        raise SolidgenError(f"-P {param_set}: no such parameter set in {param_file} (it has {names})")
    return {name: _json_text(value) for name, value in chosen.items()}


def _json_text(value: object) -> str:
    """A set's value as the string the customizer reads (JSON numbers and booleans as written)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return value
    import json

    return json.dumps(value)


_NUMBER = re.compile(r" *[+-]?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][+-]?[0-9]+)? *")


def _customizer_number(text: str) -> float | None:
    """A number as the 2021.01 customizer reads one: plain decimal (spaces around it allowed), not
    overflowing (an underflow reads as 0), nothing else (no tabs, hex, inf, nan or expressions)."""
    if not _NUMBER.fullmatch(text):
        return None
    value = float(text)
    return value if math.isfinite(value) else None


def _customizer_vector(text: str) -> tuple | None:
    """A flat vector as the 2021.01 customizer reads one: numbers, and any other item as its text."""
    inner = text.strip()
    if not (inner.startswith("[") and inner.endswith("]")):
        return None
    items = [item.strip() for item in inner[1:-1].split(",")]
    if not items or any(not item or "[" in item or "]" in item or ":" in item for item in items):
        return None
    out: list[object] = []
    for item in items:
        number = _customizer_number(item)
        if number is not None:
            out.append(number)
        elif len(item) >= 2 and item[0] == item[-1] == '"':
            out.append(item[1:-1])
        else:
            out.append(item)
    return tuple(out)


def _default_kind(expr) -> str:
    """The type of an assignment's default as the customizer sees it (a literal's kind, else 'other')."""
    from solidgen.scad import ast

    if isinstance(expr, ast.UnaryOp) and expr.op == "-" and isinstance(expr.operand, ast.Number):
        return "number"
    return {ast.Number: "number", ast.String: "string", ast.Bool: "bool", ast.Vector: "vector"}.get(
        type(expr), "other")


def apply_parameter_set(tree, values: dict[str, str]):
    """The tree with a parameter set applied as openscad 2021.01 applies it, and its ERROR lines.

    Each top-level assignment named in the set (in the file's order) gets the set's value, read by
    the kind of the assignment's own value: a string as it is, a boolean as true/false/1/0, a
    number or a flat vector only where the text is one (else the file's value stays). A boolean
    that is none of those stops the applying with OpenSCAD's ERROR line.
    """
    from solidgen.scad import ast

    body = list(tree.body)
    errors: list[str] = []
    for i, stmt in enumerate(body):
        if not isinstance(stmt, ast.Assignment) or stmt.name not in values:
            continue
        text = values[stmt.name]
        kind = _default_kind(stmt.value)
        literal: object | None = None
        if kind == "string":
            literal = ast.String(text, pos=stmt.value.pos)
        elif kind == "bool":
            truth = {"true": True, "1": True, "false": False, "0": False}.get(text.strip())
            if truth is None:
                errors.append("ERROR: Cannot apply Parameter Set 'conversion of data to type \"b\" failed'")
                break
            literal = ast.Bool(truth, pos=stmt.value.pos)
        elif kind == "number":
            number = _customizer_number(text)
            literal = None if number is None else ast.Number(number, pos=stmt.value.pos)
        elif kind == "vector":
            vector = _customizer_vector(text)
            if vector is not None:
                literal = ast.Vector(tuple(ast.Number(v, pos=stmt.value.pos) if isinstance(v, float)
                                           else ast.String(v, pos=stmt.value.pos) for v in vector),
                                     pos=stmt.value.pos)
        if literal is not None:
            body[i] = replace(stmt, value=literal)
    return replace(tree, body=tuple(body)), errors


def command_line_text(source: str, defines: list[str]) -> str:
    """The text OpenSCAD parses after the file for `-D` (blank lines keep the file's line count)."""
    prefix = "\n" * (source.count("\n") + 2)
    return prefix + "".join(f"{text};\n" for text in defines)


def with_defines(tree, source: str, defines: list[str], main_file: str):
    """The file's tree with the `-D` statements after it, as OpenSCAD reads them.

    A define of a name the file assigns at top level takes the place of the file's last such
    assignment (OpenSCAD warns for a file's own reassignment but never for a define's).
    """
    from solidgen.scad import ast
    from solidgen.scad.parser import parse

    if not defines:
        return tree
    for text in defines:
        _define_name(text)
    extra = list(parse(command_line_text(source, defines), filename=main_file).body)
    last: dict[str, ast.Assignment] = {}
    others = []
    for stmt in extra:
        if isinstance(stmt, ast.Assignment):
            last[stmt.name] = stmt
        else:
            others.append(stmt)
    body = list(tree.body)
    own = {stmt.name: i for i, stmt in enumerate(body) if isinstance(stmt, ast.Assignment)}
    appended = []
    for name, stmt in last.items():
        if name in own:
            body[own[name]] = replace(body[own[name]], value=stmt.value)
        else:
            appended.append(stmt)
    return replace(tree, body=tuple(body + appended + others))


# ---------------------------------------------------------------------- a run


@dataclass
class ScadRun:
    """What a .scad run gave: the result (None when it stopped) and the lines OpenSCAD prints."""

    result: object | None
    lines: list[str]
    loader: object
    stopped: str | None = None  # why it stopped: "error", "hardwarning", "syntax"
    syntax_error: Exception | None = None  # the ScadSyntaxError, with its caret, for the terminal
    tree: object | None = None  # the main file's parsed tree (for the order of -d's files)


def _syntax_lines(err, given: Path) -> list[str]:
    """OpenSCAD's lines for a parse error: the file relative to the working folder."""
    try:
        shown = os.path.relpath(err.file)
    except ValueError:
        shown = err.file
    return [f"ERROR: Parser error: syntax error in file {shown}, line {err.line}", f"Can't parse file '{given}'!", ""]


def run(path: Path, flags: OpenScadFlags, *, preview: bool, values: dict[str, object] | None = None) -> ScadRun:
    """Evaluate a .scad file as `openscad` does with these flags; never raises for the model's own
    errors (they end up in `lines` with `stopped` set), only for bad flags."""
    from solidgen.scad.errors import ScadSyntaxError
    from solidgen.scad.evaluator import Evaluator, _in_big_stack
    from solidgen.scad.loader import read_source
    from solidgen.scad.parser import parse
    from solidgen.scad.runtime_errors import ScadRuntimeError

    if not path.is_file():
        raise SolidgenError(f"{path}: no such file")
    parameters: dict[str, str] | None = None
    if flags.param_file is not None or flags.param_set is not None:
        if flags.param_file is None or flags.param_set is None:
            raise SolidgenError("-p FILE and -P SET go together (a customizer parameter file and a set in it)")
        parameters = read_parameter_set(flags.param_file, flags.param_set)
    loader = _recording_loader()
    main_file = str(path.resolve())
    source = read_source(path)
    try:
        tree = with_defines(parse(source, filename=main_file), source, flags.defines, main_file)
    except ScadSyntaxError as err:
        return ScadRun(None, _syntax_lines(err, path), loader, "syntax", err)
    first: list[str] = []
    if parameters is not None:  # applied over the -D ones: a set's value wins, as in openscad
        tree, first = apply_parameter_set(tree, parameters)
    evaluator = Evaluator(loader, path.resolve().parent, dict(values or {}), preview, main_file=main_file)
    evaluator.check_parameter_ranges = flags.check_parameter_ranges
    if flags.hardwarnings or not flags.check_parameters:
        evaluator.result.log = _openscad_log(evaluator, loader, tree, flags)
    evaluator.result.log.extend(first)
    try:
        with long_lived_frozen(loader):
            result = _in_big_stack(lambda: evaluator.run_file(tree))
    except ScadRuntimeError as err:
        return ScadRun(None, [*evaluator.result.log, err.openscad_text, *err.trace], loader, "error", tree=tree)
    except HardWarningStop as stop:
        return ScadRun(None, [*evaluator.result.log, *stop.trace], loader, "hardwarning", tree=tree)
    except ScadSyntaxError as err:  # an included or used file that does not parse
        return ScadRun(None, _syntax_lines(err, path), loader, "syntax", err)
    return ScadRun(result, list(result.log), loader, tree=tree)


def echo_text(lines: list[str]) -> bytes:
    """The .echo file's bytes: one line each, as OpenSCAD writes it (a string's invalid UTF-8
    bytes come out as the source held them)."""
    from solidgen.scad.utf8 import encode

    return encode("".join(f"{line}\n" for line in lines))


def print_lines(lines: list[str]) -> None:
    """OpenSCAD's messages on stderr, byte for byte as `echo_text` writes them."""
    import sys

    stream = getattr(sys.stderr, "buffer", None)
    if stream is None:  # a text-only stand-in (an embedding program's): it takes the text as it is
        sys.stderr.write("".join(f"{line}\n" for line in lines))
        return
    sys.stderr.flush()
    stream.write(echo_text(lines))
    stream.flush()


def quiet_lines(lines: list[str]) -> list[str]:
    """What `-q` leaves of the messages: the ERROR lines only (no ECHO, WARNING or TRACE)."""
    return [line for line in lines if line.startswith("ERROR:")]


@contextlib.contextmanager
def long_lived_frozen(loader=None) -> Iterator[None]:
    """Keep the cyclic garbage collector off what lives through the whole run (or, with no
    loader, through writing its output: the tree the output is made of).

    The modules, and each library tree the run includes (BOSL2's std.scad: ~170k nodes), live
    until the run ends; every full collection would walk them again (measured on BOSL2's
    test_math.scad: 1.55 s of collections, 0.59 s with them frozen; `include <std.scad>` alone,
    whole process, 1.32 s to 0.77 s). `gc.freeze()` moves them out of the collector's sight; they
    are handed back when the run ends, so what dies afterwards is collected as usual. A host that
    froze objects itself is left alone.

    The tree the run builds lives to its end too: full collections come 100x rarer meanwhile
    (`FULL_COLLECTION_SPACING`); each walks that whole tree (0.5 s at 9x10^4 module instances,
    three of them at 10x rarer). Young cycles are still collected as usual, by the younger
    generations (measured: 10^4 module instances, 1.25 s to 0.96 s in process at 10x rarer; BOSL2's
    test_geometry, about 8%).
    """
    import gc

    if gc.get_freeze_count():
        yield
        return
    thresholds = gc.get_threshold()
    gc.freeze()
    gc.set_threshold(thresholds[0], thresholds[1], max(thresholds[2], FULL_COLLECTION_SPACING))
    if loader is not None:
        loader.freeze_loaded = True
    try:
        yield
    finally:
        if loader is not None:
            loader.freeze_loaded = False
        gc.set_threshold(*thresholds)
        gc.unfreeze()


FULL_COLLECTION_SPACING = 1000  # younger collections between two full ones during a run (Python's default: 10)


def _recording_loader():
    """A Loader that remembers the files include and use read, in order (for `-d`), and freezes
    each newly read tree during a run (see `long_lived_frozen`)."""
    from solidgen.scad.loader import Loader

    class RecordingLoader(Loader):
        def load(self, path: Path):
            first = path not in self.read
            if first:
                self.read.append(path)
            parsed = super().load(path)
            if first and self.freeze_loaded:
                import gc

                gc.freeze()
            if first and self.on_load is not None:
                self.on_load(parsed)
            return parsed

    loader = RecordingLoader()
    loader.read = []
    loader.freeze_loaded = False
    loader.on_load = None  # called with each newly read file's tree
    return loader


def dependencies(run: ScadRun) -> list[str]:
    """The files a run read besides the main file: imported meshes and drawings, surface() height
    maps, included and used files (absolute paths, as OpenSCAD lists them), in the order they
    were found."""
    from solidgen.csg import nodes as N

    found: list[str] = []
    seen: set[int] = set()

    def walk(node: object) -> None:
        if id(node) in seen:
            return
        seen.add(id(node))
        if isinstance(node, N.Import | N.Surface) and node.file:
            found.append(os.path.abspath(node.file))
        for child in getattr(node, "children", ()) or ():
            walk(child)

    if run.tree is not None:
        found.extend(str(path) for path in _written_order(run.tree, run.loader, set()))
    found.extend(str(path) for path in getattr(run.loader, "read", ()))
    if run.result is not None:
        for node in run.result.nodes:
            walk(node)
    return list(dict.fromkeys(found))


def _written_order(tree, loader, seen: set[Path]) -> list[Path]:
    """The files a tree's include and use statements name, in the order they are written, an
    included file's own in its place (the order openscad's parser meets them)."""
    from solidgen.scad import ast

    folder = Path(tree.filename).parent
    out: list[Path] = []
    for stmt in tree.body:
        if not isinstance(stmt, ast.Include | ast.Use):
            continue
        path = loader.resolve(stmt.path, folder)
        if path is None or path in seen:
            continue
        seen.add(path)
        out.append(path)
        if isinstance(stmt, ast.Include) and path in getattr(loader, "read", ()):
            out.extend(_written_order(loader.load(path), loader, seen))
    return out


def deps_text(target: Path, main: Path, files: list[str]) -> str:
    """OpenSCAD's `-d` Makefile rule: `target: \\`, a tab-indented line per file, the main file last."""
    return "".join([f"{target}: \\\n", *(f"\t{name} \\\n" for name in files), f"\t{main}\n"])


def write_deps(run: ScadRun, model: Path, output: Path, flags: OpenScadFlags) -> None:
    """`-d FILE`: the Makefile dependency rule of `output`: the same files openscad lists, newest
    first (openscad's order is its hash set's, which that matches for files in different buckets)."""
    if flags.deps_file is None:
        return
    from solidgen.io.atomic import atomic_write

    # openscad's set of names iterates newest first (for the few names a model has)
    atomic_write(flags.deps_file, deps_text(output, model, dependencies(run)[::-1]))


def run_making(path: Path, flags: OpenScadFlags, *, preview: bool) -> ScadRun:
    """`run`, and with `-m CMD` again after `CMD 'file'` has made each missing imported file
    (openscad runs the command as it meets the file; solidgen learns of it from the first run)."""
    outcome = run(path, flags, preview=preview)
    if not flags.make_command:
        return outcome
    missing = [name for name in dependencies(outcome) if not os.path.exists(name)]
    if not missing:
        return outcome
    import shlex
    import subprocess

    for name in missing:
        subprocess.run(f"{flags.make_command} {shlex.quote(name)}", shell=True, check=False)
    return run(path, flags, preview=preview)
