"""`solidgen render` as a drop-in for the `openscad` command line on .scad files.

The expected texts were recorded from Debian's openscad 2021.01 binary (`openscad -o x.echo ...`);
the slow test at the end compares with the binary itself where it is installed.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from PIL import Image

from solidgen.cli import main as cli_main
from solidgen.cli.scad_options import (
    _customizer_number,
    _customizer_vector,
    command_line_text,
)
from solidgen.io import load
from solidgen.scad.reference_libraries import bosl2_folder

ASSERTS = """\
echo("before");
module m(v) { assert(v > 2, "too small"); cube(v); }
function f(n) = n <= 0 ? 0 : f(n - 1) + 1;
echo(u = undefined_var);
m(1);
echo("after");
"""
ASSERTS_ECHO = """\
ECHO: "before"
WARNING: Ignoring unknown variable 'undefined_var' in file a.scad, line 4
ECHO: u = undef
ERROR: Assertion '(v > 2)' failed: "too small" in file a.scad, line 2
TRACE: called by 'assert' in file a.scad, line 2
TRACE: called by 'm' in file a.scad, line 5
"""

EMPTY = "Current top level object is empty.\n"  # openscad's last line when a run stopped

VARS = 'x = 1;\ny = 2;\necho(x=x, y=y);\necho("hello", [1,2,3]);\ncube(x);\n'

WARNS = """\
echo("a");
assign(x=1) cube(x);
echo("b");
function f(x) = x + "s";
module mm() { echo(f(2)); }
mm();
echo("c");
"""
WARNS_ECHO = """\
ECHO: "a"
DEPRECATED: The assign() module will be removed in future releases. Use a regular assignment instead. \
in file d.scad, line 2
ECHO: "b"
WARNING: undefined operation (number + string) in file d.scad, line 4
ECHO: undef
ECHO: "c"
"""
WARNS_HARD_ECHO = """\
ECHO: "a"
DEPRECATED: The assign() module will be removed in future releases. Use a regular assignment instead. \
in file d.scad, line 2
ECHO: "b"
WARNING: undefined operation (number + string) in file d.scad, line 4
TRACE: called by 'f' in file d.scad, line 5
TRACE: called by 'echo' in file d.scad, line 5
TRACE: called by 'mm' in file d.scad, line 6
"""

PARAMS = """\
n = 1;
f = 1.5;
b = true;
s = "str";
v = [1, 2];
u = 3;
echo(n=n, f=f, b=b, s=s, v=v, u=u);
"""
PARAM_SETS = {
    "parameterSets": {
        "one": {"n": "7", "f": "2.25", "b": "false", "s": "hello world", "v": "[3, 4, 5]", "u": "1+2", "new": "9"},
        "two": {"n": "abc", "s": "12", "b": "yes", "v": "[1, \"a\"]", "f": "1e3"},
        "three": {"n": 5, "b": True, "s": 7, "v": [1, 2]},
        "four": {"v": "[1+1, true, \"q\", -2]", "n": "-4.5e-1", "f": "1.", "b": "0", "s": ""},
    },
    "fileFormatVersion": "1",
}
# openscad -o x.echo -p params.json -P <set> params.scad
PARAM_ECHO = {
    "one": 'ECHO: n = 7, f = 2.25, b = false, s = "hello world", v = [3, 4, 5], u = 3\n',
    "two": "ERROR: Cannot apply Parameter Set 'conversion of data to type \"b\" failed'\n"
           'ECHO: n = 1, f = 1000, b = true, s = "str", v = [1, 2], u = 3\n',
    "three": 'ECHO: n = 5, f = 1.5, b = true, s = "7", v = [1, 2], u = 3\n',
    "four": 'ECHO: n = -0.45, f = 1, b = false, s = "", v = ["1+1", "true", "q", -2], u = 3\n',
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
    captured = capsys.readouterr()
    return code, captured.err


@pytest.fixture
def models(tmp_path: Path) -> Path:
    folder = tmp_path / "models"
    folder.mkdir()
    for name, text in {"a.scad": ASSERTS, "t.scad": VARS, "d.scad": WARNS, "params.scad": PARAMS,
                       "bad.scad": "echo($preview);\nx=;\n"}.items():
        (folder / name).write_text(text)
    (folder / "params.json").write_text(json.dumps(PARAM_SETS))
    (tmp_path / "scratch").mkdir()
    return folder


# ---------------------------------------------------------------------- .echo


def test_echo_of_failed_assertion_is_openscads_text_and_exit_0(models, monkeypatch, capsys):
    scratch = models.parent / "scratch"
    code, err = solidgen(["render", "-o", "out.echo", models / "a.scad"], scratch, monkeypatch, capsys)
    assert code == 0 and err == ""
    assert (scratch / "out.echo").read_text() == ASSERTS_ECHO


def test_echo_order_of_arguments_either_way(models, monkeypatch, capsys):
    code, _ = solidgen(["render", "d.scad", "-o", "d.echo"], models, monkeypatch, capsys)
    assert code == 0
    assert (models / "d.echo").read_text() == WARNS_ECHO


def test_echo_of_parse_error_is_written_and_exits_1(models, monkeypatch, capsys):
    scratch = models.parent / "scratch"
    code, err = solidgen(["render", "-o", "p.echo", "../models/bad.scad"], scratch, monkeypatch, capsys)
    assert code == 1 and err == ""
    assert (scratch / "p.echo").read_text() == ("ERROR: Parser error: syntax error in file ../models/bad.scad, "
                                               "line 2\nCan't parse file '../models/bad.scad'!\n\n")


def test_echo_of_clean_file_is_empty_with_quiet_keeping_errors_only(models, monkeypatch, capsys):
    (models / "ok.scad").write_text("x = 1;\ncube(x);\n")
    assert solidgen(["render", "-o", "ok.echo", "ok.scad"], models, monkeypatch, capsys)[0] == 0
    assert (models / "ok.echo").read_text() == ""
    assert solidgen(["render", "-q", "-o", "q.echo", "a.scad"], models, monkeypatch, capsys)[0] == 0
    assert (models / "q.echo").read_text() == ("ERROR: Assertion '(v > 2)' failed: \"too small\" "
                                               "in file a.scad, line 2\n")


def test_hardwarnings_stop_at_first_warning_with_trace(models, monkeypatch, capsys):
    code, _ = solidgen(["render", "-o", "h.echo", "--hardwarnings", "d.scad"], models, monkeypatch, capsys)
    assert code == 0  # as openscad: the .echo run "succeeds"
    assert (models / "h.echo").read_text() == WARNS_HARD_ECHO
    code, err = solidgen(["render", "-o", "h.stl", "--hardwarnings", "d.scad"], models, monkeypatch, capsys)
    assert code == 1 and not (models / "h.stl").exists()
    assert err == WARNS_HARD_ECHO + EMPTY
    # without --hardwarnings the same file renders, with its lines on stderr
    code, err = solidgen(["render", "-o", "h.stl", "d.scad"], models, monkeypatch, capsys)
    assert code == 0 and err == WARNS_ECHO
    assert load(models / "h.stl").volume() == pytest.approx(1.0)


def test_bosl2_runner_command(monkeypatch, capsys, tmp_path):
    """BOSL2's run_tests.sh command line, with solidgen in place of openscad."""
    bosl = bosl2_folder(with_tests=True)
    if bosl is None or not (bosl / "tests" / "test_version.scad").is_file():
        pytest.skip("BOSL2 with its tests is not there (the test extra's solidpython2 ships it)")
    out = tmp_path / "out.echo"
    code, err = solidgen(["render", "-o", out, "--hardwarnings", "--check-parameters", "true",
                          "--check-parameter-ranges", "true", "tests/test_version.scad"], bosl, monkeypatch, capsys)
    assert (code, err, out.read_text()) == (0, "", "")


CHECKS = 'module m(a) { cube(a); }\nfunction f(a) = a;\nm(1, b=2);\nm(1, 2);\necho(f(1, c=3));\ncube(1, foo=3);\n'
CHECKS_FALSE = """\
WARNING: variable c not specified as parameter in file c.scad, line 5
ECHO: 1
WARNING: variable foo not specified as parameter in file c.scad, line 6
"""
CHECKS_TRUE = """\
WARNING: variable b not specified as parameter in file c.scad, line 3
WARNING: Too many unnamed arguments supplied in file c.scad, line 4
""" + CHECKS_FALSE


@pytest.mark.parametrize(("args", "expected"), [
    ([], CHECKS_TRUE), (["--check-parameters", "true"], CHECKS_TRUE), (["--check-parameters", "false"], CHECKS_FALSE),
    (["--check-parameters=false", "--check-parameter-ranges=true"], CHECKS_FALSE),
])
def test_check_parameters_false_quiets_user_module_arguments_only(models, monkeypatch, capsys, args, expected):
    (models / "c.scad").write_text(CHECKS)
    code, _ = solidgen(["render", "-o", "c.echo", *args, "c.scad"], models, monkeypatch, capsys)
    assert code == 0
    assert (models / "c.echo").read_text() == expected


# ---------------------------------------------------------------------- -D


@pytest.mark.parametrize(("defines", "expected"), [
    (["x=[1,2,3]*2", "y=x+1"],
     ("WARNING: undefined operation (vector + number) in file t.scad, line 9\n"
      "ECHO: x = [2, 4, 6], y = undef\nECHO: \"hello\", [1, 2, 3]\n")),
    (["x=y*10", 'y="text"'],
     ("WARNING: Ignoring unknown variable 'y' in file t.scad, line 8\n"
      "WARNING: undefined operation (undefined * number) in file t.scad, line 8\n"
      'ECHO: x = undef, y = "text"\nECHO: "hello", [1, 2, 3]\n')),
    (["z=5", "x=1", "x=2"], 'ECHO: x = 2, y = 2\nECHO: "hello", [1, 2, 3]\n'),
    (["y=x*3+len(\"ab\")"], 'ECHO: x = 1, y = 5\nECHO: "hello", [1, 2, 3]\n'),
])
def test_defines_are_openscad_assignments(models, monkeypatch, capsys, defines, expected):
    args = [a for d in defines for a in ("-D", d)]
    code, _ = solidgen(["render", "-o", "t.echo", *args, "t.scad"], models, monkeypatch, capsys)
    assert code == 0
    assert (models / "t.echo").read_text() == expected


def test_define_parse_error_names_the_line_past_the_file(models, monkeypatch, capsys):
    code, _ = solidgen(["render", "-o", "t.echo", "-D", "x=[1,", "t.scad"], models, monkeypatch, capsys)
    assert code == 1
    assert (models / "t.echo").read_text() == ("ERROR: Parser error: syntax error in file t.scad, line 8\n"
                                               "Can't parse file 't.scad'!\n\n")


def test_define_sizes_the_stl(models, monkeypatch, capsys):
    code, err = solidgen(["render", "-D", "x=[2,1,1]*2", "-o", "t.stl", "t.scad"], models, monkeypatch, capsys)
    assert code == 0 and "ECHO: x = [4, 2, 2], y = 2" in err
    mesh = load(models / "t.stl")
    assert mesh.volume() == pytest.approx(16.0) and mesh.is_watertight


def test_command_line_text_keeps_openscads_line_numbers():
    assert command_line_text("a;\nb;\n", ["x=1", "y=2"]) == "\n\n\n\nx=1;\ny=2;\n"  # x on line 5
    assert command_line_text("a;", ["x=1"]) == "\n\nx=1;\n"  # no final newline: line 3


# ---------------------------------------------------------------------- -p / -P


@pytest.mark.parametrize("name", sorted(PARAM_ECHO))
def test_parameter_sets_as_openscad_reads_them(models, monkeypatch, capsys, name):
    code, _ = solidgen(["render", "-o", "p.echo", "-p", "params.json", "-P", name, "params.scad"], models,
                       monkeypatch, capsys)
    assert code == 0
    assert (models / "p.echo").read_text() == PARAM_ECHO[name]


def test_parameter_set_wins_over_define(models, monkeypatch, capsys):
    code, _ = solidgen(["render", "-o", "p.echo", "-p", "params.json", "-P", "one", "-D", "n=100", "-D", "u=9",
                        "params.scad"], models, monkeypatch, capsys)
    assert code == 0
    assert (models / "p.echo").read_text() == 'ECHO: n = 7, f = 2.25, b = false, s = "hello world", ' \
                                              'v = [3, 4, 5], u = 9\n'


@pytest.mark.parametrize(("args", "words"), [
    (["-p", "nothere.json", "-P", "one"], "no such parameter file"),
    (["-p", "params.json", "-P", "nosuchset"], "no such parameter set"),
    (["-p", "broken.json", "-P", "one"], "not valid JSON"),
    (["-p", "params.json"], "go together"),
    (["--check-parameters", "maybe"], "expects true or false"),
])
def test_bad_parameter_input_is_one_error_line(models, monkeypatch, capsys, args, words):
    (models / "broken.json").write_text("{bad")
    code, err = solidgen(["render", "-o", "p.echo", *args, "params.scad"], models, monkeypatch, capsys)
    assert code == 1 and not (models / "p.echo").exists()
    assert err.startswith("ERROR: ") and words in err and err.count("\n") == 1


@given(st.floats(allow_nan=False, allow_infinity=False))
def test_customizer_reads_every_python_float_repr(x):
    assert _customizer_number(repr(x)) == x


@pytest.mark.parametrize("text", ["inf", "nan", "- 3", "0x10", "1e400", "\t4", "3;", "[3]", "2*3", "", "1e", "abc"])
def test_customizer_number_rejects_what_openscad_rejects(text):
    assert _customizer_number(text) is None


def test_customizer_number_edges():
    assert (_customizer_number("1."), _customizer_number(" 8 "), _customizer_number("1e-400")) == (1.0, 8.0, 0.0)


def test_customizer_vector():
    assert _customizer_vector("[ 1 , -2 ]") == (1.0, -2.0)
    assert _customizer_vector('[1+1, "a", true]') == ("1+1", "a", "true")
    for rejected in ("[]", "[[1,2],[3,4]]", "[1:3]", "[1,2,]", "5"):
        assert _customizer_vector(rejected) is None


# ---------------------------------------------------------------------- errors on the terminal


def test_runtime_error_prints_openscads_lines_and_leaves_no_file(models, monkeypatch, capsys):
    code, err = solidgen(["render", "a.scad", "-o", "a.stl"], models, monkeypatch, capsys)
    assert code == 1 and not (models / "a.stl").exists()
    assert err == ASSERTS_ECHO + EMPTY


def test_recursion_and_undefined_function(models, monkeypatch, capsys):
    (models / "r.scad").write_text("function f(n) = f(n + 1);\nx = f(0);\ncube(1);\n")
    code, err = solidgen(["render", "r.scad", "-o", "r.stl"], models, monkeypatch, capsys)
    assert code == 1 and not (models / "r.stl").exists()
    assert err == ("ERROR: Recursion detected calling function 'f' in file r.scad, line 1\n"
                   "TRACE: called by 'f' in file r.scad, line 2\n" + EMPTY)
    (models / "u.scad").write_text("x = g(1);\necho(x);\ncube(1);\n")
    code, err = solidgen(["render", "u.scad", "-o", "u.stl"], models, monkeypatch, capsys)
    assert code == 0 and (models / "u.stl").exists()
    assert err == "WARNING: Ignoring unknown function 'g' in file u.scad, line 1\nECHO: undef\n"


def test_csg_of_a_stopped_run_is_an_empty_tree(models, monkeypatch, capsys):
    code, err = solidgen(["render", "a.scad", "-o", "a.csg"], models, monkeypatch, capsys)
    assert code == 0 and err == ASSERTS_ECHO
    assert (models / "a.csg").read_text() == "\n"


def test_empty_top_level_object(models, monkeypatch, capsys):
    (models / "e.scad").write_text('echo("x");\n')
    code, err = solidgen(["render", "e.scad", "-o", "e.stl"], models, monkeypatch, capsys)
    assert code == 1 and not (models / "e.stl").exists()
    assert err == 'ECHO: "x"\n' + EMPTY


def test_no_traceback_from_a_subprocess(models):
    done = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", "render", "-o", "x.amf", "bad.scad"],
                          cwd=models, capture_output=True, text=True, timeout=120, check=False)
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert done.stderr.startswith("ERROR: ") and "bad.scad:2:3: syntax error" in done.stderr
    assert not (models / "x.amf").exists()


def test_scad_flags_on_a_python_model_are_refused(models, monkeypatch, capsys):
    (models / "m.py").write_text("from solidgen import api\nmodel = api.cube(1)\n")
    code, err = solidgen(["render", "-o", "m.stl", "--hardwarnings", "-d", "m.d", "m.py"], models, monkeypatch, capsys)
    assert code == 1 and "--hardwarnings, -d apply to .scad models" in err and not (models / "m.stl").exists()


# ---------------------------------------------------------------------- -d, formats, pictures


def test_deps_file_lists_what_was_read(models, monkeypatch, capsys):
    lib = models / "lib"
    lib.mkdir()
    (lib / "used.scad").write_text("module libm() { cube(1); }\n")
    (lib / "inc.scad").write_text("inc_var = 2;\n")
    (models / "deps.scad").write_text('use <lib/used.scad>\ninclude <lib/inc.scad>\nlibm();\n'
                                      'translate([3, 0, 0]) import("part.stl");\n')
    assert solidgen(["render", "-o", "part.stl", "t.scad"], models, monkeypatch, capsys)[0] == 0
    code, _ = solidgen(["render", "-o", "out.stl", "-d", "out.d", "deps.scad"], models, monkeypatch, capsys)
    assert code == 0
    # what openscad 2021.01 writes for these files (recorded in the same layout)
    real = models.resolve()
    assert (models / "out.d").read_text() == (f"out.stl: \\\n\t{real}/part.stl \\\n\t{real}/lib/inc.scad \\\n"
                                              f"\t{real}/lib/used.scad \\\n\tdeps.scad\n")
    assert load(models / "out.stl").volume() == pytest.approx(2.0)


def test_make_command_makes_missing_import(models, monkeypatch, capsys):
    (models / "mk.scad").write_text('import("made.stl");\n')
    maker = f"{sys.executable} -c \"import shutil, sys; shutil.copy('{models / 'part0.stl'}', sys.argv[1])\""
    assert solidgen(["render", "-o", "part0.stl", "t.scad"], models, monkeypatch, capsys)[0] == 0
    code, _ = solidgen(["render", "-o", "mk.off", "-d", "mk.d", "-m", maker, "mk.scad"], models, monkeypatch, capsys)
    assert code == 0 and (models / "made.stl").exists()
    assert load(models / "mk.off").volume() == pytest.approx(1.0)


@pytest.mark.parametrize("suffix", [".amf", ".3mf", ".off", ".obj", ".ply", ".glb"])
def test_3d_formats(models, monkeypatch, capsys, suffix):
    code, _ = solidgen(["render", "-o", f"t{suffix}", "-D", "x=2", "t.scad"], models, monkeypatch, capsys)
    assert code == 0
    assert load(models / f"t{suffix}").volume() == pytest.approx(8.0)


def test_export_format_overrides_suffix(models, monkeypatch, capsys):
    code, _ = solidgen(["render", "-o", "t.out", "--export-format", "binstl", "t.scad"], models, monkeypatch, capsys)
    assert code == 0
    assert (models / "t.out").read_bytes()[80:84] == (12).to_bytes(4, "little")  # binary STL, 12 triangles
    code, _ = solidgen(["render", "-o", "a.stl", "--export-format", "asciistl", "t.scad"], models, monkeypatch,
                       capsys)
    assert code == 0 and (models / "a.stl").read_text().startswith("solid ")
    assert load(models / "a.stl").volume() == pytest.approx(1.0)
    code, _ = solidgen(["render", "-o", "d.txt", "--export-format=echo", "d.scad"], models, monkeypatch, capsys)
    assert code == 0 and (models / "d.txt").read_text() == WARNS_ECHO


def test_view_and_projection_reach_the_picture(models, monkeypatch, capsys):
    (models / "box.scad").write_text("cube([3, 2, 1]);\n")
    size = "--imgsize=160,120"
    for name, extra in {"plain": [], "axes": ["--view=axes"], "ortho": ["--projection=o"]}.items():
        code, _ = solidgen(["render", "-o", f"{name}.png", size, *extra, "box.scad"], models, monkeypatch, capsys)
        assert code == 0
    plain, axes, ortho = (np.asarray(Image.open(models / f"{n}.png").convert("RGB"), dtype=int)
                          for n in ("plain", "axes", "ortho"))
    assert plain.shape == (120, 160, 3)
    red = (axes[..., 0] > 180) & (axes[..., 1] < 80) & (axes[..., 2] < 80)  # the red X axis
    assert red.sum() > 20 and ((plain[..., 0] > 180) & (plain[..., 1] < 80) & (plain[..., 2] < 80)).sum() == 0
    assert np.abs(ortho - plain).sum(axis=2).astype(bool).mean() > 0.01


def test_viewall_and_autocenter_move_a_gimbal_camera(models, monkeypatch, capsys):
    """openscad's --viewall --autocenter bring a box far from the camera's centre into the middle of
    the picture, filling about a third of it (openscad 2021.01's own picture of this: 0.35)."""
    (models / "far.scad").write_text("translate([40, 0, 0]) cube([10, 6, 4]);\n")
    cover = {}
    for name, extra in {"plain": [], "fit": ["--viewall", "--autocenter"]}.items():
        code, _ = solidgen(["render", "-o", f"{name}.png", "--imgsize=200,150", "--camera=0,0,0,55,0,25,140",
                            *extra, "far.scad"], models, monkeypatch, capsys)
        assert code == 0
        image = np.asarray(Image.open(models / f"{name}.png").convert("RGB"), dtype=int)
        model = np.abs(image - image[0, 0]).sum(axis=2) > 30
        cover[name] = model.mean()
        if name == "fit":
            rows, cols = np.nonzero(model)
            assert abs(rows.mean() - 75) < 12 and abs(cols.mean() - 100) < 12
    assert cover["plain"] < 0.01 and 0.3 < cover["fit"] < 0.4


def test_unknown_options_values_are_rejected(models, monkeypatch, capsys):
    for args, words in ((["--projection", "fisheye"], "--projection"), (["--view", "sparkles"], "--view"),
                        (["--colorscheme", "Neon"], "--colorscheme")):
        code, err = solidgen(["render", "-o", "x.png", *args, "t.scad"], models, monkeypatch, capsys)
        assert code == 1 and words in err and not (models / "x.png").exists()
    code, _ = solidgen(["render", "-o", "x.png", "--colorscheme", "Tomorrow Night", "--viewall", "--autocenter",
                        "--imgsize=64,48", "t.scad"], models, monkeypatch, capsys)
    assert code == 0 and Image.open(models / "x.png").size == (64, 48)


# ---------------------------------------------------------------------- against the binary


@pytest.mark.slow
def test_same_as_openscad_binary(models, tmp_path):
    """Each command gives the same exit code and .echo bytes as openscad 2021.01 does."""
    openscad = shutil.which("openscad")
    if openscad is None:
        pytest.skip("openscad is not installed")
    version = subprocess.run([openscad, "--version"], capture_output=True, text=True, check=False)
    if "2021.01" not in version.stderr + version.stdout:
        pytest.skip("the expected texts are openscad 2021.01's")
    commands = [["a.scad"], ["--hardwarnings", "a.scad"], ["--hardwarnings", "d.scad"], ["bad.scad"],
                ["-D", "x=[1,2,3]*2", "-D", "y=x+1", "t.scad"], ["-D", 'y=x*3+len("ab")', "t.scad"],
                ["-D", "x=y*10", "-D", 'y="text"', "t.scad"], ["-D", "x=[1,", "t.scad"], ["-q", "a.scad"],
                ["-p", "params.json", "-P", "one", "-D", "n=100", "-D", "u=9", "params.scad"],
                ["--check-parameters", "false", "d.scad"], ["--check-parameters", "false", "--hardwarnings", "a.scad"],
                *(["-p", "params.json", "-P", name, "params.scad"] for name in PARAM_ECHO)]
    for args in commands:
        theirs = subprocess.run([openscad, "-o", "theirs.echo", *args], cwd=models, capture_output=True,
                                timeout=60, check=False)
        ours = subprocess.run([sys.executable, "-m", "solidgen.cli.entry", "render", "-o", "ours.echo", *args],
                              cwd=models, capture_output=True, timeout=120, check=False)
        assert ours.returncode == theirs.returncode, args
        assert (models / "ours.echo").read_bytes() == (models / "theirs.echo").read_bytes(), args
