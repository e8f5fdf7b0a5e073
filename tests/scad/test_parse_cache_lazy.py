"""Deferred definition bodies in the disk parse cache (solidgen.scad.loader, ast._Deferred).

A tree read from the cache leaves its top-level functions' parameters and bodies (and its
modules' where preparing them shows nothing) as bytes until they are first read.  Such a tree must be the
tree a fresh parse gives, in every way a program can see: equality, positions, hash, repr,
pickling, `match`, and the output of programs that include it.  Whether a body was read is
seen through the AST nodes alive in the interpreter.
"""

from __future__ import annotations

import copy
import gc
import io
import pickle
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from solidgen.scad import ast, loader
from solidgen.scad.ast_exact import exact_key
from solidgen.scad.evaluator import evaluate_file
from solidgen.scad.parser import parse
from solidgen.scad.reference_libraries import MCAD, bosl2_folder

LIBRARY = """// a small library
function twice(x) = 2 * x;
function poly(x, c = [1, 2, 3]) = [for (i = [0:len(c) - 1]) c[i] * pow(x, i)];
module box(size = [1, 2, 3]) { cube(size); }
module quiet(n) { m = n + 1; if (m > 2) { k = m; sphere(k); } else { cube(m); } }
module loud() { a = 1;
  a = 2; cube(a); }
module reader() { include <missing.scad> cube(1); }
k = 3;
"""

BOSL2 = bosl2_folder()
REAL = (sorted(MCAD.glob("*.scad")) if MCAD.is_dir() else []) + (
    [BOSL2 / name for name in ("std.scad", "lists.scad", "shapes3d.scad", "rounding.scad", "threading.scad",
                               "bosl1compat.scad")] if BOSL2 else [])


def library(folder: Path, text: str = LIBRARY, name: str = "lib.scad") -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def cached(path: Path) -> ast.File:
    """The tree of `path` as the cache gives it: the first load writes the entry, the second reads it."""
    loader.parse_file(path)
    return loader.parse_file(path)


def live_nodes(filename: str) -> int:
    """How many AST nodes with a position in `filename` the interpreter holds."""
    return sum(1 for o in gc.get_objects() if isinstance(o, ast._Node) and o.pos[0] == filename)


def node_count(value: object) -> int:
    """The nodes of a tree (or a tuple of them), counted by walking their fields."""
    if isinstance(value, tuple):
        return sum(node_count(item) for item in value)
    if isinstance(value, ast._Node):
        return 1 + sum(node_count(getattr(value, name)) for name in value.__slots__[:-1])
    return 0


def definition(tree: ast.File, name: str) -> ast.FunctionDef | ast.ModuleDef:
    (found,) = [s for s in tree.body if isinstance(s, (ast.FunctionDef, ast.ModuleDef)) and s.name == name]
    return found


# ------------------------------------------------------------------ the tree is the parsed tree

@pytest.mark.parametrize("path", REAL, ids=[f"{p.parent.name}/{p.name}" for p in REAL])
def test_a_real_library_reads_back_as_its_parse(path: Path, cache: Path) -> None:
    want = parse(loader.read_source(path), filename=str(path))  # every one of them parses, as in openscad
    tree = cached(path)
    assert tree == want
    assert hash(tree) == hash(want)
    assert exact_key(tree) == exact_key(want)  # positions and -0.0 too
    assert repr(tree) == repr(want)


def test_the_library_reads_back_as_its_parse(tmp_path: Path, cache: Path) -> None:
    path = library(tmp_path)
    tree = cached(path)
    assert exact_key(tree) == exact_key(parse(LIBRARY, filename=str(path)))


# ------------------------------------------------------------------ bodies are read when used

def test_bodies_are_read_on_first_use_only(tmp_path: Path, cache: Path) -> None:
    path = library(tmp_path)
    fresh = parse(LIBRARY, filename=str(path))
    eager = sum(node_count(s) for s in fresh.body) + 1
    deferred = sum(node_count((definition(fresh, name).params, definition(fresh, name).body))
                   for name in ("twice", "poly", "box", "quiet"))
    del fresh
    gc.collect()
    before = live_nodes(str(path))
    tree = cached(path)
    gc.collect()
    assert live_nodes(str(path)) - before == eager - deferred  # loud() and reader() are read at once
    twice = definition(tree, "twice")
    assert ast.body_pending(twice)
    body = twice.body
    assert live_nodes(str(path)) - before == eager - deferred + node_count((twice.params, body))
    assert not ast.body_pending(twice)
    assert twice.body is body  # read once, kept
    poly = definition(tree, "poly")
    params = poly.params  # reads the body too
    assert not ast.body_pending(poly)
    assert poly.params is params
    assert live_nodes(str(path)) - before == eager - deferred + node_count((twice.params, body, params, poly.body))
    assert not ast.body_pending(definition(tree, "loud"))
    assert not ast.body_pending(definition(tree, "reader"))
    assert ast.body_pending(definition(tree, "quiet"))


def test_a_deferred_node_is_an_ordinary_node(tmp_path: Path, cache: Path) -> None:
    path = library(tmp_path)
    fresh = definition(parse(LIBRARY, filename=str(path)), "poly")
    tree = cached(path)
    poly = definition(tree, "poly")
    assert type(poly) is ast.FunctionDef
    assert poly.pos == fresh.pos and poly.name == "poly"
    assert ast.body_pending(poly)
    assert poly == fresh and hash(poly) == hash(fresh)
    assert not ast.body_pending(poly)
    for name in ("twice", "box"):
        assert ast.body_pending(definition(tree, name))
    copied = pickle.loads(pickle.dumps(definition(tree, "twice")))
    assert type(copied) is ast.FunctionDef and not ast.body_pending(copied)
    assert exact_key(copied) == exact_key(definition(parse(LIBRARY, filename=str(path)), "twice"))
    assert repr(copy.deepcopy(definition(tree, "box"))) == repr(definition(parse(LIBRARY, filename=str(path)), "box"))
    match definition(tree, "quiet"):
        case ast.ModuleDef(name, params, body):
            assert (name, len(params), len(body)) == ("quiet", 1, 2)
        case _:
            pytest.fail("a deferred ModuleDef does not match its class pattern")


def test_other_missing_attributes_stay_missing(tmp_path: Path, cache: Path) -> None:
    twice = definition(cached(library(tmp_path)), "twice")
    with pytest.raises(AttributeError, match="no attribute 'bod'"):
        twice.bod  # noqa: B018 - the read is the test
    assert ast.body_pending(twice)


def test_a_damaged_body_is_parsed_again_from_the_same_source(tmp_path: Path, cache: Path,
                                                             parses: list[str]) -> None:
    path = library(tmp_path)
    loader.parse_file(path)
    want = parse(LIBRARY, filename=str(path))
    poly = definition(want, "poly")
    buffer = io.BytesIO()  # poly's parameters and body as the entry holds them: pickled on their own
    loader._ast_pickling()[0](buffer, protocol=pickle.HIGHEST_PROTOCOL).dump((poly.params, poly.body))
    (entry,) = cache.glob("*.ast")
    data = entry.read_bytes()
    assert data.count(buffer.getvalue()) == 1
    at = data.index(buffer.getvalue())
    entry.write_bytes(data[:at] + b"\xff" + data[at + 1:])  # an opcode no pickle has
    del parses[:]
    tree = loader.parse_file(path)
    assert parses == []  # the entry is read: the damage is inside a body's bytes
    path.write_text(LIBRARY.replace("c[i]", "c[i] + 1"))  # what is parsed is the source the entry was made of
    assert exact_key(definition(tree, "twice").body) == exact_key(definition(want, "twice").body)
    assert parses == []
    assert exact_key(definition(tree, "poly")) == exact_key(poly)
    assert parses == [str(path)]


# ------------------------------------------------------------------ programs see no difference

def _both_ways(main: Path, monkeypatch: pytest.MonkeyPatch) -> list[tuple[list[str], str]]:
    """The log and .csg text of `main` with the cache off, then on (the first run may write entries),
    then on again (reading them)."""
    outputs = []
    for off in (True, False, False):
        if off:
            monkeypatch.setenv("SOLIDGEN_NO_CACHE", "1")
        else:
            monkeypatch.delenv("SOLIDGEN_NO_CACHE", raising=False)
        result = evaluate_file(main)
        outputs.append((result.log, result.csg()))
    return outputs


def test_a_program_logs_the_same_with_and_without_the_cache(tmp_path: Path, cache: Path,
                                                            monkeypatch: pytest.MonkeyPatch) -> None:
    library(tmp_path)
    main = library(tmp_path, "include <lib.scad>\necho(twice(k), poly(2));\nquiet(3);\nloud();\n", "main.scad")
    off, writing, reading = _both_ways(main, monkeypatch)
    assert off == writing == reading
    log = off[0]
    assert "ECHO: 6, [1, 4, 12]" in log
    # openscad 2021.01's words, at the include (reader() is never called)
    assert 'WARNING: a was assigned on line 6 of "lib.scad" but was overwritten in file lib.scad, line 7' in log
    assert "WARNING: Can't open include file 'missing.scad'." in log


BOSL2_PROGRAMS = [
    "include <BOSL2/std.scad>\necho(rot(30), path3d(square(3)), lerp(1, 5, 0.25));\n"
    "echo(vnf_volume(cube(2)), deduplicate([1, 1, 2, 3, 3]), str_join([\"a\", \"b\"], \"-\"));\n",
    "include <BOSL2/std.scad>\ncuboid(10, rounding=1, $fn=8);\nright(5) cyl(h=4, r=2, $fn=12);\n"
    "echo(bezier_points([[0, 0], [1, 2], [3, 0]], 0.5));\n",
    "include <BOSL2/std.scad>\necho(undefined_function(1));\ncube(\"no\");\necho(approx(1, 1.0000001));\n",
]


@pytest.mark.skipif(BOSL2 is None, reason="BOSL2 comes with solidpython2, which is not installed")
def test_bosl2_programs_log_the_same_with_and_without_the_cache(tmp_path: Path, cache: Path,
                                                                monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("OPENSCADPATH", str(BOSL2.parent))
    for number, program in enumerate(BOSL2_PROGRAMS):
        main = library(tmp_path, program, f"main{number}.scad")
        off, writing, reading = _both_ways(main, monkeypatch)
        assert off == writing == reading
        assert off[0]


# Generated libraries: module bodies with and without what makes their preparing show (reassigned
# names and includes, at any depth; the grammar takes `use` at the top level only), so that the
# evaluator's skipping of a pending body is checked against the loader's judgement of it.

_NAMES = st.sampled_from(["a", "b", "c"])
_LEAF = st.one_of(
    _NAMES.map(lambda n: f"{n} = 1;"),
    st.just("cube(1);"),
    st.just("include <missing.scad>"),
    st.just("include <part.scad>"),
    st.just("echo(\"x\");"),
)
_STATEMENTS = st.recursive(
    _LEAF,
    lambda inner: st.one_of(
        st.lists(inner, max_size=3).map(lambda body: "{ " + "\n".join(body) + " }"),
        st.lists(inner, max_size=3).map(lambda body: "if (true) { " + "\n".join(body) + " }"),
        st.tuples(st.lists(inner, max_size=2), st.lists(inner, max_size=2)).map(
            lambda pair: "if (false) { " + "\n".join(pair[0]) + " } else { " + "\n".join(pair[1]) + " }"),
        st.lists(inner, max_size=3).map(lambda body: "translate([1, 0, 0]) { " + "\n".join(body) + " }"),
        st.lists(inner, max_size=3).map(lambda body: "# union() { " + "\n".join(body) + " }"),
    ),
    max_leaves=5,
)
_MODULE_BODY = st.lists(st.one_of(
    _STATEMENTS,
    st.lists(_STATEMENTS, max_size=3).map(lambda body: "module inner() { " + "\n".join(body) + " }")), max_size=3)
_LIBRARIES = st.lists(_MODULE_BODY, min_size=1, max_size=3)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(modules=_LIBRARIES, called=st.lists(st.integers(0, 2), max_size=2))
def test_generated_libraries_log_the_same_with_and_without_the_cache(modules: list[list[str]], called: list[int],
                                                                     tmp_path: Path,
                                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    folder = tmp_path / f"case{len(list(tmp_path.iterdir()))}"
    monkeypatch.setenv("SOLIDGEN_CACHE_DIR", str(folder / "cache"))
    library(folder, "p = 1;\n", "part.scad")
    text = "".join(f"module m{i}() {{\n" + "\n".join(body) + f"\n}}\nfunction f{i}(x) = x + {i};\n"
                   for i, body in enumerate(modules))
    lib = library(folder, text)
    calls = "".join(f"m{i}();\n" for i in called if i < len(modules))
    main = library(folder, f"include <lib.scad>\necho(f0(1));\n{calls}", "main.scad")
    off, writing, reading = _both_ways(main, monkeypatch)
    assert off == writing == reading
    assert exact_key(loader.parse_file(lib)) == exact_key(parse(text, filename=str(lib)))
