"""Fuzzing the whole .scad pipeline: parse, evaluate, geometry and the output files.

Mutated real OpenSCAD files (openscad-testing-data and openscad's examples) and
generated programs go through `evaluate_source`, the CSG evaluation and the
writers (.stl or .svg, .csg, .echo). The property: the only exceptions are
solidgen's own (SolidgenError subclasses with a message), never a TypeError,
IndexError, RecursionError, ... from inside solidgen. A run past its time
budget is stopped (its worker process killed) and skipped: this checks crashes,
not speed.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from solidgen.scad.loader import read_source

pytestmark = [pytest.mark.filterwarnings("ignore::solidgen.errors.GeometryWarning"),
              pytest.mark.filterwarnings("ignore::RuntimeWarning")]

_DATA = Path("/usr/share/openscad")
_REAL_FILES = sorted(p for folder in (_DATA / "testdata" / "scad", _DATA / "examples") if folder.is_dir()
                     for p in folder.rglob("*.scad"))
_BUDGET_S = 2.0  # a mutant that runs longer is stopped and skipped

# -- the pipeline, in a worker process with a time budget ------------------------------------------


@dataclass
class Outcome:
    """What came of one run. `error` is (type name, message, innermost solidgen file, traceback text)."""

    kind: str  # "ok", "error" (a SolidgenError), "crash" (anything else), "timeout"
    error: tuple[str, str, str, str] | None = None

    def describe(self) -> str:
        return self.kind if self.error is None else self.error[3]


# The worker: a Python process reading one JSON job a line, answering one JSON outcome a line.
_WORKER_SOURCE = r"""
import json, sys, tempfile, traceback, warnings
from pathlib import Path

from solidgen.cli.scad_options import echo_text
from solidgen.csg.evaluate import CACHE
from solidgen.errors import SolidgenError
from solidgen.export import save
from solidgen.io.atomic import atomic_write
from solidgen.scad.evaluator import evaluate_source


def pipeline(source, filename, folder, suffix):
    # what `solidgen render FILE -o out.SUFFIX` does: evaluate, then write the output file
    result = evaluate_source(source, filename=filename, preview=suffix in (".echo", ".csg"))
    if suffix == ".echo":
        atomic_write(folder / "out.echo", echo_text(result.log))
    elif suffix == ".csg":
        atomic_write(folder / "out.csg", result.csg() + "\n")
    else:
        root = result.root
        save(root, folder / ("out.svg" if root.dim == 2 else "out.stl"))


def innermost(error):
    frames = [f for f in traceback.extract_tb(error.__traceback__) if "/solidgen/" in f.filename]
    return Path(frames[-1].filename).name if frames else ""


def judged(source, filename, suffix):
    with tempfile.TemporaryDirectory() as tmp, warnings.catch_warnings():
        warnings.simplefilter("ignore")
        error = None
        try:
            pipeline(source, filename, Path(tmp), suffix)
        except Exception as caught:
            error = caught
        finally:
            CACHE.clear()
        left = sorted(p.name for p in Path(tmp).iterdir())
    if error is None:
        return ["ok", None] if left else ["crash", ["AssertionError", "no output file", "",
                                                   "the pipeline ran to its end but wrote no output file"]]
    described = [type(error).__name__, str(error), innermost(error),
                 "".join(traceback.format_exception(error, limit=-8))]
    if isinstance(error, SolidgenError) and str(error).strip():
        if left and left != ["out.echo"]:
            return ["crash", ["AssertionError", f"a failed run left {left} behind", "", described[3]]]
        return ["error", described]
    return ["crash", described]


answers, sys.stdout = sys.stdout, sys.stderr  # whatever a run prints stays off the answers' channel
print("ready", file=answers, flush=True)
for line in sys.stdin:
    print(json.dumps(judged(*json.loads(line))), file=answers, flush=True)
"""


class _Worker:
    """One long-lived Python process that runs the pipeline; killed and started anew when a run is
    past its budget, so a runaway model can neither hang nor poison the test process."""

    def __init__(self) -> None:
        self.process: subprocess.Popen | None = None

    def _start(self) -> None:
        self.process = subprocess.Popen([sys.executable, "-c", _WORKER_SOURCE], stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        ready = self._line(120)
        assert ready == "ready", f"the fuzz worker did not start: {ready!r}"

    def _line(self, budget_s: float) -> str | None:
        import select

        assert self.process is not None and self.process.stdout is not None
        readable, _, _ = select.select([self.process.stdout], [], [], budget_s)
        return self.process.stdout.readline().strip() if readable else None

    def run(self, job: tuple[str, str, str], budget_s: float) -> Outcome:
        if self.process is None or self.process.poll() is not None:
            self._start()
        assert self.process is not None and self.process.stdin is not None
        self.process.stdin.write(json.dumps(job) + "\n")
        self.process.stdin.flush()
        answer = self._line(budget_s)
        if answer:
            kind, error = json.loads(answer)
            return Outcome(kind, tuple(error) if error else None)
        self.process.kill()  # past its budget, or dead (a fatal error in the interpreter: say so)
        died = answer == ""
        self.close()
        return Outcome("crash", ("WorkerDied", "the worker process died", "", "the worker died")) if died \
            else Outcome("timeout")

    def close(self) -> None:
        """End the worker (it leaves its loop when its input closes), or kill it."""
        if self.process is None:
            return
        for stream in (self.process.stdin, self.process.stdout):
            if stream is not None:
                stream.close()
        try:
            self.process.wait(10)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self.process = None


_WORKER = _Worker()


@pytest.fixture(scope="module", autouse=True)
def _worker_ends_with_the_module():
    yield
    _WORKER.close()


def run_pipeline(source: str, filename: str = "<string>", suffix: str = ".stl",
                 budget_s: float = _BUDGET_S) -> Outcome:
    """Run the pipeline on `source` in the worker process; a run past `budget_s` is a timeout."""
    return _WORKER.run((source, filename, suffix), budget_s)


def check_property(source: str, filename: str = "<string>", suffix: str = ".stl") -> Outcome:
    """Fail on a crash (a timeout is not one: this checks crashes, not speed)."""
    outcome = run_pipeline(source, filename, suffix)
    assert outcome.kind != "crash", f"crash on\n{source}\n{outcome.describe()}"
    return outcome


# -- mutations of real files ------------------------------------------------------------------------

_TOKEN = re.compile(r"""
    (?P<ws>\s+) | (?P<comment>//[^\n]*|/\*.*?\*/) | (?P<string>"(?:\\.|[^"\\])*")
  | (?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?) | (?P<name>\$?[A-Za-z_][A-Za-z0-9_]*)
  | (?P<op><=|>=|==|!=|&&|\|\||[-+*/%^<>!?:=]) | (?P<punct>[()\[\]{},;.#]) | (?P<other>.)
""", re.DOTALL | re.VERBOSE)

BUILTIN_MODULE_NAMES = ("cube", "sphere", "cylinder", "polyhedron", "polygon", "square", "circle",
                        "linear_extrude", "rotate_extrude", "offset", "hull", "minkowski", "projection",
                        "text", "surface", "import", "resize", "mirror", "multmatrix", "color", "render",
                        "children", "translate", "rotate", "scale", "union", "difference", "intersection",
                        "group", "echo", "assert", "for", "intersection_for", "let")
_BINARY_OPS = ("+", "-", "*", "/", "%", "^", "<", ">", "<=", ">=", "==", "!=", "&&", "||")
_WEIRD_VALUES = ("0", "-1", "1e308", "-1e308", "(1e308*10)", "(0/0)", "(1/0)", "(-1/0)", "acos(2)", "sqrt(-1)",
                 '"text"', '""', "undef", "[1, 2, 3]", "[]", "[[0, 0], [1, 0], [0, 1]]", "[0 : 0.5 : 3]",
                 "[-1 : 2]", "true", "1e-300", "2147483648", "9007199254740993", "-0.5", "0.5", "3", "[undef]",
                 "[[1, 2, 3], [4, 5]]", "[1e308, 1e308, 1e308]", '["a", 1]')
_FN_VALUES = ("-1", "-1e9", "0", "1", "2.5", "3", "1e308", "(1/0)", "(0/0)", "undef", '"8"', "[8]", "1000",
              "1e7")


@dataclass
class Token:
    kind: str
    text: str


def tokens_of(source: str) -> list[Token]:
    return [Token(m.lastgroup or "other", m.group()) for m in _TOKEN.finditer(source)]


def text_of(tokens: list[Token]) -> str:
    return "".join(t.text for t in tokens)


def _significant(tokens: list[Token], kinds: tuple[str, ...] | None = None) -> list[int]:
    return [i for i, t in enumerate(tokens) if t.kind not in ("ws", "comment") and (kinds is None or t.kind in kinds)]


def _pick(draw, indices: list[int]) -> int | None:
    return draw(st.sampled_from(indices)) if indices else None


def _call_sites(tokens: list[Token], names: tuple[str, ...] | None = None) -> list[int]:
    """Indices of name tokens followed by '(' (calls and definitions)."""
    sig = _significant(tokens)
    out = []
    for a, b in itertools.pairwise(sig):
        if tokens[a].kind == "name" and tokens[b].text == "(" and (names is None or tokens[a].text in names):
            out.append(a)
    return out


def _after_open(tokens: list[Token], name_index: int) -> int:
    """The index just past the '(' that follows the name at `name_index`."""
    i = name_index + 1
    while tokens[i].text != "(":
        i += 1
    return i + 1


def _mutate_tokens(draw, tokens: list[Token]) -> list[Token]:
    """One mutation of a token list, chosen by hypothesis."""
    kind = draw(st.sampled_from(("delete", "duplicate", "swap", "number", "fn", "operator", "closer",
                                 "recursion", "nest", "rename_module", "rename_function", "name_value")))
    tokens = list(tokens)
    sig = _significant(tokens)
    if not sig:
        return tokens
    if kind == "delete":
        del tokens[draw(st.sampled_from(sig))]
    elif kind == "duplicate":
        i = draw(st.sampled_from(sig))
        tokens.insert(i, Token(tokens[i].kind, tokens[i].text + " "))
    elif kind == "swap":
        i, j = draw(st.sampled_from(sig)), draw(st.sampled_from(sig))
        tokens[i], tokens[j] = tokens[j], tokens[i]
    elif kind == "number":
        i = _pick(draw, _significant(tokens, ("number",)))
        if i is not None:
            tokens[i] = Token("other", draw(st.sampled_from(_WEIRD_VALUES)))
    elif kind == "fn":
        i = _pick(draw, _call_sites(tokens, BUILTIN_MODULE_NAMES))
        if i is not None:
            name = draw(st.sampled_from(("$fn", "$fa", "$fs")))
            tokens.insert(_after_open(tokens, i), Token("other", f"{name}={draw(st.sampled_from(_FN_VALUES))}, "))
    elif kind == "operator":
        i = _pick(draw, [k for k in _significant(tokens, ("op",)) if tokens[k].text in _BINARY_OPS])
        if i is not None:
            tokens[i] = Token("op", draw(st.sampled_from(_BINARY_OPS)))
    elif kind == "closer":
        i = _pick(draw, [k for k in sig if tokens[k].text in (")", "]", "}")])
        if i is not None:
            del tokens[i]
    elif kind == "recursion":
        tokens = _recursion(draw, tokens)
    elif kind == "nest":
        # name(args) child;  ->  name(args) name(args) child;
        i = _pick(draw, _call_sites(tokens, BUILTIN_MODULE_NAMES))
        if i is not None:
            depth, j = 0, _after_open(tokens, i) - 1
            while j < len(tokens):
                depth += {"(": 1, ")": -1}.get(tokens[j].text, 0)
                j += 1
                if depth == 0:
                    break
            tokens[i:i] = [Token("other", text_of(tokens[i:j]) + " ")]
    elif kind == "rename_module":
        i = _pick(draw, _call_sites(tokens))
        if i is not None:
            tokens[i] = Token("name", draw(st.sampled_from(BUILTIN_MODULE_NAMES)))
    elif kind == "rename_function":
        i = _pick(draw, _call_sites(tokens))
        if i is not None:
            tokens[i] = Token("name", draw(st.sampled_from(BUILTIN_FUNCTION_NAMES)))
    else:  # a variable's use replaced by a weird value
        i = _pick(draw, [k for k in _significant(tokens, ("name",)) if k not in set(_call_sites(tokens))])
        if i is not None:
            tokens[i] = Token("other", draw(st.sampled_from(_WEIRD_VALUES)))
    return tokens


def _recursion(draw, tokens: list[Token]) -> list[Token]:
    """A module or function made to call itself: `module m() { m(); ... }`, `function f(x) = f(x) + ...`."""
    sig = _significant(tokens)
    defs = [(a, b) for a, b in itertools.pairwise(sig) if tokens[a].text in ("module", "function")
            and tokens[b].kind == "name"]
    if not defs:
        return tokens
    keyword, name = draw(st.sampled_from(defs))
    target = "{" if tokens[keyword].text == "module" else "="
    after = next((k for k in sig if k > name and tokens[k].text == target), None)
    if after is None:
        return tokens
    call = f" {tokens[name].text}();" if target == "{" else f" {tokens[name].text}() + "
    tokens.insert(after + 1, Token("other", call))
    return tokens


def _mutate_lines(draw, source: str) -> str:
    lines = source.split("\n")
    kind = draw(st.sampled_from(("delete", "duplicate", "swap")))
    i = draw(st.integers(0, len(lines) - 1))
    if kind == "delete":
        del lines[i]
    elif kind == "duplicate":
        lines.insert(i, lines[i])
    else:
        j = draw(st.integers(0, len(lines) - 1))
        lines[i], lines[j] = lines[j], lines[i]
    return "\n".join(lines)


@st.composite
def mutants(draw) -> tuple[Path, str]:
    """A real .scad file and a source made from it by one to three mutations."""
    path = draw(st.sampled_from(_REAL_FILES))
    source = read_source(path)
    for _ in range(draw(st.integers(1, 3))):
        if draw(st.integers(0, 4)) == 0:
            source = _mutate_lines(draw, source)
        else:
            source = text_of(_mutate_tokens(draw, tokens_of(source)))
    return path, source


def _builtin_function_names() -> tuple[str, ...]:
    from solidgen.scad.functions import FUNCTIONS, TYPE_TESTS

    return tuple(sorted({*FUNCTIONS, *TYPE_TESTS, "parent_module"}))


BUILTIN_FUNCTION_NAMES = _builtin_function_names()
_SUFFIXES = st.sampled_from((".stl", ".stl", ".csg", ".echo"))
_FUZZ = {"deadline": None, "derandomize": True, "database": None, "print_blob": False,
         "suppress_health_check": [HealthCheck.too_slow, HealthCheck.filter_too_much, HealthCheck.data_too_large]}
needs_files = pytest.mark.skipif(not _REAL_FILES, reason="openscad-testing-data / openscad examples not installed")


@needs_files
@settings(max_examples=300, **_FUZZ)
@given(mutants(), _SUFFIXES)
def test_mutated_real_files_never_crash(mutant: tuple[Path, str], suffix: str) -> None:
    path, source = mutant
    check_property(source, str(path), suffix)


@needs_files
@pytest.mark.slow
@settings(max_examples=800, **_FUZZ)
@given(mutants(), _SUFFIXES)
def test_mutated_real_files_never_crash_long(mutant: tuple[Path, str], suffix: str) -> None:
    path, source = mutant
    check_property(source, str(path), suffix)


# -- generated programs -----------------------------------------------------------------------------

_NAMES = ("a", "b", "c", "v", "s", "undefined_name", "PI", "$fn", "$t", "$children")
_NUMBERS = st.sampled_from(("0", "1", "-1", "2", "0.5", "3", "10", "1e308", "1e-300", "360", "-0", "1e9",
                            "2147483648", "(0/0)", "(1/0)", "(-1/0)"))
_STRINGS = st.sampled_from(('""', '"a"', '"abc"', '"\\u2603x"', '"10"', '"%s"', '"\\t"', '"red"', '"#ff0000"',
                            '"nonexistent.stl"'))
_DATA_FILES = tuple(f'"{p}"' for p in (_DATA / "testdata" / "stl" / "cube.stl", _DATA / "testdata" / "dxf" / "circle.dxf",
                                       _DATA / "testdata" / "image" / "smiley.png",
                                       _DATA / "examples" / "Advanced" / "surface_image.dat") if p.is_file())
_LEAVES = st.one_of(_NUMBERS, _STRINGS, st.sampled_from(("undef", "true", "false", *_NAMES, *_DATA_FILES)),
                    st.sampled_from(("[1, 2, 3]", "[[1, 0, 0], [0, 1, 0], [0, 0, 1]]", "[0 : 3]", "[1 : -1 : 0]",
                                     "[0 : 0 : 1]", "[[0, 0], [1, 0], [0, 1]]", "[[0, 1, 2]]", "[]", "[[]]")))
_UNARY = ("-", "!", "+")


def _expressions() -> st.SearchStrategy[str]:
    def extend(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
        args = st.lists(st.one_of(inner, st.tuples(st.sampled_from(("x", "y", "r", "v", "$fn")), inner)
                                  .map(lambda kv: f"{kv[0]}={kv[1]}")), max_size=4).map(", ".join)
        return st.one_of(
            st.tuples(inner, st.sampled_from(_BINARY_OPS), inner).map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
            st.tuples(st.sampled_from(_UNARY), inner).map(lambda t: f"{t[0]}{t[1]}"),
            st.tuples(inner, inner, inner).map(lambda t: f"({t[0]} ? {t[1]} : {t[2]})"),
            st.tuples(inner, inner).map(lambda t: f"({t[0]})[{t[1]}]"),
            st.tuples(inner, st.sampled_from(("x", "y", "z", "w"))).map(lambda t: f"({t[0]}).{t[1]}"),
            st.lists(inner, max_size=4).map(lambda xs: f"[{', '.join(xs)}]"),
            st.tuples(inner, inner, inner).map(lambda t: f"[{t[0]} : {t[1]} : {t[2]}]"),
            st.tuples(st.sampled_from(BUILTIN_FUNCTION_NAMES), args).map(lambda t: f"{t[0]}({t[1]})"),
            st.tuples(st.sampled_from(("f", "g", "undefined_function")), args).map(lambda t: f"{t[0]}({t[1]})"),
            st.tuples(inner, inner).map(lambda t: f"[for (i = {t[0]}) {t[1]}]"),
            st.tuples(inner, inner, inner).map(lambda t: f"[for (i = {t[0]}) if ({t[1]}) {t[2]}]"),
            st.tuples(inner, inner).map(lambda t: f"[for (i = 0; i < {t[0]}; i = i + 1) {t[1]}]"),
            st.tuples(inner, inner).map(lambda t: f"[each {t[0]}, {t[1]}]"),
            st.tuples(inner, inner).map(lambda t: f"(let (a = {t[0]}) {t[1]})"),
            st.tuples(inner, inner).map(lambda t: f"(function (x) {t[0]})({t[1]})"),
            st.tuples(inner, inner).map(lambda t: f"(assert({t[0]}) {t[1]})"),
            st.tuples(inner, inner).map(lambda t: f"(echo({t[0]}) {t[1]})"),
        )
    return st.recursive(_LEAVES, extend, max_leaves=12)


EXPRESSIONS = _expressions()
_MODULE_PARAMS = {
    "cube": ("size", "center"), "sphere": ("r", "d"), "cylinder": ("h", "r", "r1", "r2", "d", "d1", "d2", "center"),
    "polyhedron": ("points", "faces", "triangles", "convexity"), "polygon": ("points", "paths", "convexity"),
    "square": ("size", "center"), "circle": ("r", "d"),
    "linear_extrude": ("height", "center", "convexity", "twist", "slices", "scale", "segments", "file", "origin"),
    "rotate_extrude": ("angle", "convexity", "file"), "offset": ("r", "delta", "chamfer"), "hull": (),
    "minkowski": ("convexity",), "projection": ("cut",),
    "text": ("text", "size", "font", "halign", "valign", "spacing", "direction", "language", "script"),
    "surface": ("file", "center", "invert", "convexity"),
    "import": ("file", "layer", "convexity", "center", "dpi", "origin", "scale"), "resize": ("newsize", "auto"),
    "mirror": ("v",), "multmatrix": ("m",), "color": ("c", "alpha"), "render": ("convexity",),
    "children": ("index",), "translate": ("v",), "rotate": ("a", "v"), "scale": ("v",), "difference": (),
    "intersection": (), "union": (), "m": ("x",), "for": ("i",), "if": (),
}
_SPECIALS = ("$fn", "$fa", "$fs")
# well-typed values, so that more runs reach the geometry
_PLAIN_VALUES = st.sampled_from(("1", "2", "0.5", "10", "45", "-3", "0", "true", "false", '"abc"', "[1, 2, 3]",
                                 "[2, 2]", "[0, 0, 1]", "[[0, 0], [1, 0], [0, 1]]", "[[0, 1, 2]]",
                                 "[[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]]",
                                 "[[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]", "[[1, 0, 0, 1], [0, 1, 0, 0], [0, 0, 1, 0]]",
                                 "[0, 0, 0]", "[1, 0]", "1e6", "-1e6", "360", "[10, 0]", *_DATA_FILES))


@st.composite
def _arguments(draw, module: str) -> str:
    names = _MODULE_PARAMS[module]
    out = []
    for _ in range(draw(st.integers(0, 3))):
        value = draw(st.one_of(EXPRESSIONS, _PLAIN_VALUES))
        how = draw(st.integers(0, 3))
        if how == 0 or not names:
            out.append(value)
        elif how == 3:
            out.append(f"{draw(st.sampled_from(_SPECIALS))}={value}")
        else:
            out.append(f"{draw(st.sampled_from(names))}={value}")
    return ", ".join(out)


_ASSIGNMENTS = st.tuples(st.sampled_from(_NAMES[:5]), EXPRESSIONS).map(lambda t: f"{t[0]} = {t[1]};")


def _statements() -> st.SearchStrategy[str]:
    """Module instantiations: builtin and user module calls, for, if, let, echo, modifiers."""
    simple = st.one_of(
        EXPRESSIONS.map(lambda e: f"echo({e});"),
        st.sampled_from(tuple(_MODULE_PARAMS)).filter(lambda m: m not in ("for", "if")).flatmap(
            lambda m: _arguments(m).map(lambda a: f"{m}({a});")),
    )

    def extend(inner: st.SearchStrategy[str]) -> st.SearchStrategy[str]:
        body = st.lists(st.one_of(inner, inner, _ASSIGNMENTS), max_size=3).map(" ".join)
        call = st.sampled_from(tuple(_MODULE_PARAMS)).flatmap(
            lambda m: st.tuples(st.just(m), _arguments(m) if m not in ("for", "if") else EXPRESSIONS, body))
        return st.one_of(
            call.map(lambda t: f"for (i = {t[1]}) {{ {t[2]} }}" if t[0] == "for" else
                     f"if ({t[1]}) {{ {t[2]} }} else {{ {t[2]} }}" if t[0] == "if" else f"{t[0]}({t[1]}) {{ {t[2]} }}"),
            st.tuples(st.sampled_from("#%!*"), inner).map(lambda t: t[0] + t[1]),
            st.tuples(EXPRESSIONS, inner).map(lambda t: f"let (a = {t[0]}) {t[1]}"),
        )
    return st.recursive(simple, extend, max_leaves=8)


_STATEMENTS = _statements()


@st.composite
def programs(draw) -> str:
    """A small OpenSCAD program: definitions of f, g and m, then statements."""
    parts = []
    if draw(st.booleans()):
        parts.append(f"function f(x, y = {draw(EXPRESSIONS)}) = {draw(EXPRESSIONS)};")
    if draw(st.booleans()):
        parts.append(f"function g(x) = x > 0 ? g(x - 1) + {draw(EXPRESSIONS)} : {draw(EXPRESSIONS)};")
    if draw(st.booleans()):
        parts.append(f"module m(x = {draw(EXPRESSIONS)}) {{ {draw(_STATEMENTS)} children(); }}")
    parts.extend(draw(st.lists(st.one_of(_STATEMENTS, _STATEMENTS, _ASSIGNMENTS), min_size=1, max_size=5)))
    return "\n".join(parts) + "\n"


_ODD_ARGUMENTS = st.one_of(st.sampled_from(_WEIRD_VALUES), _PLAIN_VALUES, _LEAVES)
_CHILDREN = ("", "cube(1);", "square(2);", "{ cube(1); square(1); }", "circle(1);", "sphere(1);",
             "polygon([[0, 0], [1, 0], [0, 1]]);", "text(\"a\");", "{}")


@st.composite
def builtin_calls(draw) -> str:
    """One builtin function call and one builtin module call, each with odd arguments of odd types."""
    def arguments(names: tuple[str, ...]) -> str:
        out = []
        for _ in range(draw(st.integers(0, 4))):
            value = draw(_ODD_ARGUMENTS)
            named = draw(st.integers(0, 2)) if names else 0
            out.append(value if named == 0 else f"{draw(st.sampled_from(names + _SPECIALS))}={value}")
        return ", ".join(out)

    function = draw(st.sampled_from(BUILTIN_FUNCTION_NAMES))
    module = draw(st.sampled_from(tuple(m for m in _MODULE_PARAMS if m not in ("m", "for", "if"))))
    child = draw(st.sampled_from(_CHILDREN))
    return (f"echo({function}({arguments(('x', 'y', 'v', 'seed', 'num_returns_per_match', 'index_col_num'))}));\n"
            f"{module}({arguments(_MODULE_PARAMS[module])}) {child or ';'}\n")


@settings(max_examples=500, **_FUZZ)
@given(builtin_calls(), _SUFFIXES)
def test_builtin_calls_with_odd_arguments_never_crash(source: str, suffix: str) -> None:
    check_property(source, "<string>", suffix)


@settings(max_examples=150, **_FUZZ)
@given(programs(), _SUFFIXES)
def test_generated_programs_never_crash(source: str, suffix: str) -> None:
    check_property(source, "<string>", suffix)


@pytest.mark.slow
@settings(max_examples=600, **_FUZZ)
@given(programs(), _SUFFIXES)
def test_generated_programs_never_crash_long(source: str, suffix: str) -> None:
    check_property(source, "<string>", suffix)


# -- regressions: crashes these tests found, fixed -------------------------------------------------


def _evaluated(source: str, filename: str = "<string>"):
    from solidgen.scad.evaluator import evaluate_source

    result = evaluate_source(source, filename=filename)
    return result, result.root.evaluate()


def test_infinite_sizes_make_nothing_as_in_openscad() -> None:
    # square-tests.scad has square(1/0): openscad draws nothing for it (and for cube(1/0)), silently
    result, shape = _evaluated("square(1/0); square([1, 0/0]); translate([2, 0]) square(1);")
    assert result.log == [] and shape.area() == pytest.approx(1.0)
    result, solid = _evaluated("cube(1/0); cube([1, 1, -1/0]); translate([3, 0, 0]) cube(1);")
    assert result.log == [] and solid.volume() == pytest.approx(1.0)


def test_fragments_with_zero_or_nan_fa_fs_follow_c_arithmetic() -> None:
    # calc.cc: 360/$fa with $fa=0 is inf, and fmin/fmax pass over nan; openscad prints nothing and
    # makes 32 segments for r=10, $fs=2 (34 facets: 32 sides and two caps)
    from solidgen.geom.tessellation import get_fragments_from_r

    assert get_fragments_from_r(10, 0, 2, 0) == 32
    assert get_fragments_from_r(10, 0, 2, math.nan) == 32
    assert get_fragments_from_r(10, 0, math.nan, math.nan) == 5
    assert get_fragments_from_r(10, 0, 0, 12) == 30
    result, solid = _evaluated("cylinder(r=10, h=1, $fa=0/0);")
    assert result.log == []
    assert len(solid.to_mesh().merged().vertices) == 64


@pytest.mark.skipif(not (_DATA / "testdata" / "dxf" / "arc.dxf").is_file(), reason="openscad-testing-data not installed")
def test_import_with_fa_zero_reads_the_arc() -> None:
    # dxf/arc.scad with import($fa=0, ...): openscad reads it (one contour) and prints nothing
    where = str(_DATA / "testdata" / "scad" / "dxf" / "arc.scad")
    result, shape = _evaluated('import($fa=0, "../../dxf/arc.dxf");', where)
    _, reference = _evaluated('import($fa=0.01, "../../dxf/arc.dxf");', where)
    assert result.log == [] and len(shape.polygons()) == 1
    assert shape.area() == pytest.approx(reference.area())


@pytest.mark.parametrize("source, error, words", [
    # openscad 2021.01 aborts on each of these (std::length_error, Clipper's range exception): solidgen
    # refuses with its own error instead of running out of memory or raising a Python one
    ("sphere(1, $fn=1e308);", "InvalidArgument", "at most 1000000 are made"),
    ("circle(1, $fn=1e9);", "InvalidArgument", "at most 1000000 are made"),
    ("sphere(1, $fn=100000);", "InvalidArgument", "vertices; at most 20000000 are made"),
    ("offset(-1e308) square(10);", "GeometryError", "offset(r=-1e+308) reaches outside the range"),
    ("offset(delta=1e15) square(10);", "GeometryError", "reaches outside the range of the 2D kernel"),
    ("square([9007199254740993, 1], true);", "GeometryError", "outside the 2D kernel's range"),
    ("scale(1e20) square(1); square(1);", "GeometryError", "outside the 2D kernel's range"),
])
def test_out_of_range_geometry_is_a_solidgen_error(source: str, error: str, words: str) -> None:
    outcome = run_pipeline(source, budget_s=60)
    assert outcome.kind == "error", outcome.describe()
    assert outcome.error is not None and outcome.error[0] == error and words in outcome.error[1]


# -- the command line -------------------------------------------------------------------------------

_CLI_CASES = [
    # (source, what stderr says, openscad 2021.01's exit code)
    ("cube(1", "syntax error", 1),
    ("function f(x) = f(x); echo(f(1)); cube(1);", "ERROR: Recursion detected calling function 'f'", 1),
    ("module m() m(); m(); cube(1);", "ERROR: Recursion detected calling module 'm'", 1),
    ("assert(false); cube(1);", "ERROR: Assertion 'false' failed", 1),
    ("sphere(1, $fn=1e308);", "at most 1000000 are made", 134),
    ("offset(-1e308) square(10); translate([30, 0]) square(1);", "reaches outside the range", 134),
    ("scale(1e20) square(1); square(1);", "outside the 2D kernel's range", 134),
    ("square(1);", "Current top level object is not a 3D object.", 1),
    ("cube(0);", "Current top level object is empty.", 1),
    ("difference() { cube(1); cube(2, center=true); }", "Current top level object is empty.", 1),
]


@pytest.mark.parametrize("source, says, openscad_code", _CLI_CASES)
def test_cli_fails_cleanly(tmp_path: Path, source: str, says: str, openscad_code: int) -> None:
    (tmp_path / "bad.scad").write_text(source + "\n")
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    run = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", "render", "bad.scad", "-o", "out.stl"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=120, env=env, check=False)
    assert run.returncode != 0 and openscad_code != 0
    assert "Traceback" not in run.stderr and "internal error" not in run.stderr, run.stderr
    assert says in run.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.scad"]  # no out.stl, no temporary left


def test_offset_by_almost_nothing_keeps_the_outline() -> None:
    # a miter or square offset by under 1/8 of Clipper's unit took math.acos out of its domain;
    # openscad gives the outlines back (as Clipper's NEAR_ZERO does)
    for delta in ("1e-300", "1e-7", "-1e-7"):
        result, shape = _evaluated(f"offset(delta={delta}) polygon([[0, 0], [1, 0], [0, 1]]);"
                                   f"offset(delta={delta}, chamfer=true) translate([2, 0]) square(1);")
        assert result.log == [] and shape.area() == pytest.approx(1.5, abs=1e-4)


def test_text_of_infinite_size_draws_nothing() -> None:
    # openscad: nothing drawn, nothing said (it was InvalidArgument, which stopped the run)
    result, shape = _evaluated('text("a", size=1/0); square(1);')
    assert result.log == [] and shape.area() == pytest.approx(1.0)


def test_outlines_with_infinite_points_are_dropped() -> None:
    # text(spacing=-1/0) puts every glyph after the first at -inf: openscad keeps the first glyph
    # ("a": two contours) and says nothing; it was a GeometryError from the 2D kernel's range check
    result, shape = _evaluated('text("abc", spacing=-1/0);')
    _, first = _evaluated('text("a");')
    assert result.log == [] and len(shape.polygons()) == 2
    assert shape.area() == pytest.approx(first.area())


def test_surface_of_a_missing_file_warns_and_goes_on(tmp_path: Path) -> None:
    # openscad 2021.01 (while rendering): WARNING: The file '/abs/path/a.png' couldn't be opened.
    (tmp_path / "s.scad").write_text('surface("a.png"); cube(1);\n')
    run = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", "render", "s.scad", "-o", "out.stl"],
                         cwd=tmp_path, capture_output=True, text=True, timeout=120, check=False)
    assert run.returncode == 0, run.stderr
    assert f"WARNING: The file '{tmp_path.resolve() / 'a.png'}' couldn't be opened." in run.stderr.splitlines()
    from solidgen.io import load

    assert load(tmp_path / "out.stl").volume() == pytest.approx(1.0)


# -- found in expressions.py (being rewritten; fixed there since) -----------------------------------

_PARENT = "module m() echo(parent_module({})); m();"
PARENT_MODULE_CASES = [
    # openscad 2021.01 converts the index with C's (int): nan, inf and past-int values are INT_MIN
    (_PARENT.format("0/0"), ["WARNING: Negative parent module index (-2147483648) not allowed in file pm.scad, "
                             "line 1", "ECHO: undef"]),
    (_PARENT.format("1/0"), ["WARNING: Negative parent module index (-2147483648) not allowed in file pm.scad, "
                             "line 1", "ECHO: undef"]),
    (_PARENT.format("1e10"), ["WARNING: Negative parent module index (-2147483648) not allowed in file pm.scad, "
                              "line 1", "ECHO: undef"]),
    (_PARENT.format("-1"), ["WARNING: Negative parent module index (-1) not allowed in file pm.scad, line 1",
                            "ECHO: undef"]),
]


@pytest.mark.parametrize("source, lines", PARENT_MODULE_CASES)
def test_parent_module_index_as_openscad_converts_it(source: str, lines: list[str]) -> None:
    from solidgen.scad.evaluator import evaluate_source

    assert evaluate_source(source, filename="pm.scad").log == lines
