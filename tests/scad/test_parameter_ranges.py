"""Three of openscad 2021.01's soft behaviours that `solidgen render` copies line for line:

- `--check-parameter-ranges true` (`=on` in openscad's own ctest of
  builtin-invalid-range-test.scad): warnings of sizes, radii and scale factors out of range;
- a `use <f.scad>` whose file does not parse: an ERROR line, and the run goes on without it;
- a missing `import("f.stl")` on a mesh render: a WARNING, and the render goes on without it.

The expected texts were recorded from Debian's openscad 2021.01 binary; the slow test at the
end compares with the binary itself where it is installed.
"""

from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solidgen import api
from solidgen.cli import main as cli_main
from solidgen.errors import FileFormatError
from solidgen.io import load
from solidgen.scad.evaluator import Evaluator, _in_big_stack, evaluate_file
from solidgen.scad.format import echo_repr
from solidgen.scad.loader import Loader
from solidgen.scad.parser import parse

RANGES = """\
cube(size=-1, center=true);
cube([1, 0, 2]);
sphere(r=0);
sphere(d=-2);
cylinder(h=0, r=1);
cylinder(r1=0, r2=0, h=1);
cylinder(r1=-1);
cylinder(r=1, r1=-2);
cylinder(d1=-2, h=1);
cylinder(h="a", r=-1);
circle(r=0);
circle(d=1/0);
square(size=[1, 0], center=true);
square(0);
scale([1, 0]) cube();
scale(-1) cube();
cube(size="a");
linear_extrude(height=0) square(1);
rotate_extrude(angle=0) translate([2, 0]) square(1);
cylinder(r1=1, r2=0, h=10);
"""
# openscad -o x.echo --check-parameter-ranges true ranges.scad
RANGES_CHECKED = """\
WARNING: cube(size=-1, ...) in file ranges.scad, line 1
WARNING: cube(size=[1, 0, 2], ...) in file ranges.scad, line 2
WARNING: sphere(r=0) in file ranges.scad, line 3
WARNING: sphere(r=-1) in file ranges.scad, line 4
WARNING: cylinder(h=0, ...) in file ranges.scad, line 5
WARNING: cylinder(r1=0, r2=0, ...) in file ranges.scad, line 6
WARNING: cylinder(r1=-1, r2=undef, ...) in file ranges.scad, line 7
WARNING: Cylinder parameters ambiguous in file ranges.scad, line 8
WARNING: cylinder(r1=-2, r2=1, ...) in file ranges.scad, line 8
WARNING: cylinder(r1=-1, r2=undef, ...) in file ranges.scad, line 9
WARNING: cylinder(r1=-1, r2=-1, ...) in file ranges.scad, line 10
WARNING: circle(r=0) in file ranges.scad, line 11
WARNING: circle(r=inf) in file ranges.scad, line 12
WARNING: square(size=[1, 0], ...) in file ranges.scad, line 13
WARNING: square(size=0, ...) in file ranges.scad, line 14
WARNING: scale([1, 0]) in file ranges.scad, line 15
WARNING: Unable to convert cube(size="a", ...) parameter to a number or a vec3 of numbers in file ranges.scad, \
line 17
"""
# openscad -o x.echo ranges.scad (the default), and with --check-parameter-ranges false
RANGES_UNCHECKED = """\
WARNING: Cylinder parameters ambiguous in file ranges.scad, line 8
WARNING: Unable to convert cube(size="a", ...) parameter to a number or a vec3 of numbers in file ranges.scad, \
line 17
"""

LIBRARIES = {
    "bad.scad": "module m() { cube(; }\nfunction f() = 1;\n",
    "lib/bad2.scad": "module m() { cube(; }\n",
    "lib/good.scad": "use <bad2.scad>\nmodule ok() { sphere(1); }\n",
    "main.scad": 'echo("before");\nuse <bad.scad>\necho("after");\ncube(2);\nm();\n',
    "three.scad": "use <lib/bad2.scad>\nuse <lib/good.scad>\nuse <bad.scad>\nuse <bad.scad>\nok();\n",
}
# openscad -o x.echo main.scad (its terminal shows the same lines for -o x.stl, and exit code 0)
MAIN_ECHO = """\
ERROR: Parser error: syntax error in file bad.scad, line 1
ECHO: "before"
ECHO: "after"
WARNING: Ignoring unknown module 'm' in file main.scad, line 5
"""
# openscad -o x.echo three.scad: each file that does not parse once, the last used first
THREE_ECHO = """\
ERROR: Parser error: syntax error in file bad.scad, line 1
ERROR: Parser error: syntax error in file lib/bad2.scad, line 1
"""
# ... and from the folder lib: the files are named relative to the working folder
THREE_FROM_LIB_ECHO = """\
ERROR: Parser error: syntax error in file ../bad.scad, line 1
ERROR: Parser error: syntax error in file bad2.scad, line 1
"""

IMPORTS = {
    "imp.scad": 'echo("a");\nimport("nofile.stl");\ncube(2);\n',
    "twice.scad": 'import("nofile.stl");\nimport("nofile.stl");\ntranslate([1,0,0]) import("nofile.stl");\ncube();\n',
    "kinds.scad": 'import("no.off");\nimport("no.amf");\nimport("no.3mf");\nimport(file="n.stl", center=true);\n'
                  "cube();\n",
    "sub/lib.scad": 'module m() import("sub.stl");\n',
    "nested.scad": "use <sub/lib.scad>\nm();\ncube();\n",
    "loop.scad": 'for (i=[0:2]) translate([i*3,0,0]) import("nofile.stl");\ncube();\n',
    "extruded.scad": 'linear_extrude(1) import("no.dxf");\n',
    "file.scad": 'linear_extrude(height=1, file="no.dxf");\ncube();\n',
}


def imports_stderr(folder: Path) -> dict[str, str]:
    """The message lines of `openscad -o x.stl NAME` (besides its cache and timing statistics)."""
    return {
        "imp.scad": f"ECHO: \"a\"\nWARNING: Can't open import file '{folder}/nofile.stl', import() at line 2\n",
        "twice.scad": "".join(f"WARNING: Can't open import file '{folder}/nofile.stl', import() at line {n}\n"
                              for n in (1, 2, 3)),
        "kinds.scad": f"WARNING: Can't open import file '{folder}/no.off', import() at line 1\n"
                      f"WARNING: Can't open import file '{folder}/no.amf', import() at line 2\n"
                      f"WARNING: Could not read file '{folder}/no.3mf', import() at line 3\n"
                      f"WARNING: Can't open import file '{folder}/n.stl', import() at line 4\n",
        "nested.scad": f"WARNING: Can't open import file '{folder}/sub/sub.stl', import() at line 1\n",
        "loop.scad": f"WARNING: Can't open import file '{folder}/nofile.stl', import() at line 1\n",
        "extruded.scad": f"WARNING: Can't open DXF file '{folder}/no.dxf'.\n",
        "file.scad": "DEPRECATED: Support for reading files in linear_extrude will be removed in future releases. "
                     f"Use a child import() instead.\nWARNING: Can't open DXF file '{folder}/no.dxf'.\n",
    }


def solidgen(args: list[object], cwd: Path, monkeypatch, capsys) -> tuple[int, str]:
    """Run `solidgen ARGS` in this process from `cwd`: (exit code, stderr)."""
    monkeypatch.chdir(cwd)
    monkeypatch.setattr(sys, "argv", ["solidgen", *map(str, args)])
    code = 0
    try:
        cli_main.main()
    except SystemExit as stop:
        code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
    return code, capsys.readouterr().err


def write_files(folder: Path, files: dict[str, str]) -> Path:
    for name, text in files.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        (folder / name).write_text(text)
    return folder


@pytest.fixture
def ranges(tmp_path: Path) -> Path:
    return write_files(tmp_path, {"ranges.scad": RANGES})


@pytest.fixture
def libraries(tmp_path: Path) -> Path:
    return write_files(tmp_path, LIBRARIES)


@pytest.fixture
def imports(tmp_path: Path) -> Path:
    return write_files(tmp_path.resolve(), IMPORTS)


# ---------------------------------------------------------------------- --check-parameter-ranges


@pytest.mark.parametrize(("flag", "expected"), [
    ([], RANGES_UNCHECKED), (["--check-parameter-ranges", "false"], RANGES_UNCHECKED),
    (["--check-parameter-ranges", "true"], RANGES_CHECKED), (["--check-parameter-ranges=on"], RANGES_CHECKED),
    (["--check-parameter-ranges=1"], RANGES_CHECKED), (["--check-parameter-ranges=OFF"], RANGES_UNCHECKED),
])
def test_range_warnings_only_with_the_flag(ranges, monkeypatch, capsys, flag, expected):
    code, err = solidgen(["render", "-o", "out.echo", *flag, "ranges.scad"], ranges, monkeypatch, capsys)
    assert (code, err) == (0, "")
    assert (ranges / "out.echo").read_text() == expected


def test_range_warnings_on_the_terminal_and_the_model_still_renders(ranges, monkeypatch, capsys):
    (ranges / "one.scad").write_text("cube(size=[2, 0, 2]);\ntranslate([5, 0, 0]) cube(2);\n")
    code, err = solidgen(["render", "-o", "out.stl", "--check-parameter-ranges", "true", "one.scad"], ranges,
                         monkeypatch, capsys)
    assert code == 0
    assert err == "WARNING: cube(size=[2, 0, 2], ...) in file one.scad, line 1\n"
    assert load(ranges / "out.stl").volume() == pytest.approx(8.0)


def test_a_bad_flag_value_says_what_would_do(ranges, monkeypatch, capsys):
    code, err = solidgen(["render", "-o", "out.echo", "--check-parameter-ranges", "yes", "ranges.scad"], ranges,
                         monkeypatch, capsys)
    assert code == 1 and "--check-parameter-ranges expects true or false (or on/off, 1/0), got 'yes'" in err


def _checked_lines(source: str, x: float) -> list[str]:
    """The warnings of `source` run with --check-parameter-ranges and x defined as given."""
    tree = parse(source, filename="p.scad")
    evaluator = Evaluator(Loader(search_path=[]), None, {"x": x}, main_file="p.scad")
    evaluator.check_parameter_ranges = True
    return [line.split(" in file ")[0] for line in _in_big_stack(lambda: evaluator.run_file(tree)).log]


NUMBERS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.sampled_from([0.0, -0.0, 1e-300, -1.0]))


@settings(max_examples=60, deadline=None)
@given(x=NUMBERS)
def test_sizes_and_radii_warn_exactly_when_not_positive_and_finite(x):
    shown = echo_repr(x)
    bad = not (math.isfinite(x) and x > 0)
    assert _checked_lines("sphere(r=x);", x) == ([f"WARNING: sphere(r={shown})"] if bad else [])
    r = 2 * x / 2  # a diameter is halved (and 2 * x may overflow to inf)
    assert _checked_lines("circle(d=2*x);", x) == (
        [f"WARNING: circle(r={echo_repr(r)})"] if not (math.isfinite(r) and r > 0) else [])
    assert _checked_lines("cube([1, x, 1]);", x) == ([f"WARNING: cube(size=[1, {shown}, 1], ...)"] if bad else [])
    assert _checked_lines("cylinder(h=x, r=1);", x) == ([f"WARNING: cylinder(h={shown}, ...)"] if bad else [])
    scale_bad = not math.isfinite(x) or x == 0  # a negative factor mirrors: openscad lets it pass
    assert _checked_lines("scale(x) cube();", x) == ([f"WARNING: scale({shown})"] if scale_bad else [])


def test_openscads_own_regression_test(tmp_path, monkeypatch, capsys):
    """builtin-invalid-range-test.scad as openscad's ctest runs it (--check-parameter-ranges=on):
    its expected file, and without the flag the same less the range warnings."""
    data = Path("/usr/share/openscad")
    source = data / "testdata/scad/misc/builtin-invalid-range-test.scad"
    expected = data / "regression/echotest/builtin-invalid-range-test-expected.echo"
    if not (source.is_file() and expected.is_file()):
        pytest.skip("openscad-testing-data is not installed")
    shutil.copy(source, tmp_path / source.name)
    code, _ = solidgen(["render", "-o", "on.echo", "--check-parameter-ranges=on", source.name], tmp_path,
                       monkeypatch, capsys)
    assert code == 0 and (tmp_path / "on.echo").read_text() == expected.read_text()
    code, _ = solidgen(["render", "-o", "off.echo", source.name], tmp_path, monkeypatch, capsys)
    kept = [line for line in expected.read_text().splitlines(keepends=True)
            if line.startswith("ECHO:") or "Unable to convert" in line or "Problem converting" in line]
    assert code == 0 and (tmp_path / "off.echo").read_text() == "".join(kept)


# ---------------------------------------------------------------------- use of a file that does not parse


def test_a_used_file_that_does_not_parse_is_an_error_line_and_the_run_goes_on(libraries, monkeypatch, capsys):
    code, err = solidgen(["render", "-o", "out.echo", "main.scad"], libraries, monkeypatch, capsys)
    assert (code, err) == (0, "")
    assert (libraries / "out.echo").read_text() == MAIN_ECHO
    code, err = solidgen(["render", "-o", "out.stl", "main.scad"], libraries, monkeypatch, capsys)
    assert (code, err) == (0, MAIN_ECHO)
    assert load(libraries / "out.stl").volume() == pytest.approx(8.0)


def test_each_unparsable_used_file_once_named_from_the_working_folder(libraries, monkeypatch, capsys):
    code, _ = solidgen(["render", "-o", "out.echo", "three.scad"], libraries, monkeypatch, capsys)
    assert code == 0 and (libraries / "out.echo").read_text() == THREE_ECHO
    code, _ = solidgen(["render", "-o", "../out2.echo", "../three.scad"], libraries / "lib", monkeypatch, capsys)
    assert code == 0 and (libraries / "out2.echo").read_text() == THREE_FROM_LIB_ECHO
    code, err = solidgen(["render", "-o", "out.stl", "three.scad"], libraries, monkeypatch, capsys)
    assert (code, err) == (0, THREE_ECHO)  # good.scad's ok() still makes its sphere
    assert load(libraries / "out.stl").volume() == pytest.approx(api.sphere(1.0).volume(), rel=1e-6)


def test_an_included_file_that_does_not_parse_still_stops_the_run(libraries, monkeypatch, capsys):
    (libraries / "inc.scad").write_text('echo("a");\ninclude <bad.scad>\ncube();\n')
    code, _ = solidgen(["render", "-o", "out.echo", "inc.scad"], libraries, monkeypatch, capsys)
    assert code == 1
    assert (libraries / "out.echo").read_text() == ("ERROR: Parser error: syntax error in file bad.scad, line 1\n"
                                                    "Can't parse file 'inc.scad'!\n\n")


# ---------------------------------------------------------------------- import() of a missing file


@pytest.mark.parametrize("name", ["imp.scad", "twice.scad", "kinds.scad", "nested.scad", "loop.scad", "file.scad"])
def test_a_missing_import_warns_and_the_render_goes_on(imports, monkeypatch, capsys, name):
    code, err = solidgen(["render", "-o", "out.stl", name], imports, monkeypatch, capsys)
    assert (code, err) == (0, imports_stderr(imports)[name])
    solid = load(imports / "out.stl")
    assert solid.is_watertight() and solid.volume() == pytest.approx(8.0 if name == "imp.scad" else 1.0)


def test_a_missing_dxf_import_warns_in_openscads_words(imports, monkeypatch, capsys):
    code, err = solidgen(["render", "-o", "out.echo", "extruded.scad"], imports, monkeypatch, capsys)
    assert (code, err) == (0, "")
    with pytest.warns(UserWarning) as caught:
        evaluate_file(imports / "extruded.scad").root.evaluate()
    assert [str(w.message) for w in caught] == [imports_stderr(imports)["extruded.scad"].removeprefix(
        "WARNING: ").rstrip("\n")]


def test_missing_imports_warn_on_a_render_only_and_a_file_made_later_is_read(imports, monkeypatch, capsys):
    code, err = solidgen(["render", "-o", "out.echo", "imp.scad"], imports, monkeypatch, capsys)
    assert (code, err) == (0, "") and (imports / "out.echo").read_text() == 'ECHO: "a"\n'
    code, err = solidgen(["render", "-o", "out.csg", "imp.scad"], imports, monkeypatch, capsys)
    assert (code, err) == (0, 'ECHO: "a"\n')
    assert (imports / "out.csg").read_text() == (  # openscad -o x.csg imp.scad
        'import(file = "nofile.stl", layer = "", origin = [0, 0], scale = 1, convexity = 1, $fn = 0, $fa = 12, '
        "$fs = 2, timestamp = 0);\ncube(size = [2, 2, 2], center = false);\n\n")
    with pytest.warns(UserWarning, match="Can't open import file .*nofile.stl', import\\(\\) at line 2"):
        assert evaluate_file(imports / "imp.scad").root.evaluate().volume() == pytest.approx(8.0)
    # a file that appears later is read: the node's key holds the file's timestamp (0 while missing)
    api.translate((10, 0, 0), [api.cube(1)]).save(imports / "nofile.stl")
    assert evaluate_file(imports / "imp.scad").root.evaluate().volume() == pytest.approx(9.0)


def test_the_python_api_still_raises_for_a_missing_file(tmp_path):
    with pytest.raises(FileFormatError, match="no such file"):
        api.load(tmp_path / "nofile.stl").solid()


# ---------------------------------------------------------------------- against the binary


@pytest.mark.slow
def test_same_as_openscad_binary(tmp_path):
    """The recorded texts above are what openscad 2021.01 prints for the same files."""
    openscad = shutil.which("openscad")
    if openscad is None:
        pytest.skip("openscad is not installed")
    version = subprocess.run([openscad, "--version"], capture_output=True, text=True, check=False)
    if "2021.01" not in version.stderr + version.stdout:
        pytest.skip("the expected texts are openscad 2021.01's")

    def echo(folder: Path, *args: str) -> str:
        subprocess.run([openscad, "-o", "x.echo", *args], cwd=folder, capture_output=True, timeout=60, check=True)
        return (folder / "x.echo").read_text()

    def messages(folder: Path, name: str) -> str:
        done = subprocess.run([openscad, "-o", "x.stl", name], cwd=folder, capture_output=True, text=True,
                              timeout=60, check=False)
        return "".join(line + "\n" for line in done.stderr.splitlines()
                       if line.startswith(("ECHO:", "WARNING:", "ERROR:", "DEPRECATED:")))

    ranges = write_files(tmp_path / "ranges", {"ranges.scad": RANGES})
    assert echo(ranges, "--check-parameter-ranges", "true", "ranges.scad") == RANGES_CHECKED
    assert echo(ranges, "--check-parameter-ranges=on", "ranges.scad") == RANGES_CHECKED
    assert echo(ranges, "ranges.scad") == RANGES_UNCHECKED
    libraries = write_files(tmp_path / "libraries", LIBRARIES)
    assert echo(libraries, "main.scad") == MAIN_ECHO
    assert messages(libraries, "main.scad") == MAIN_ECHO
    assert echo(libraries, "three.scad") == THREE_ECHO
    assert echo(libraries / "lib", "../three.scad") == THREE_FROM_LIB_ECHO
    imports = write_files((tmp_path / "imports").resolve(), IMPORTS)
    for name, expected in imports_stderr(imports).items():
        assert messages(imports, name) == expected, name
