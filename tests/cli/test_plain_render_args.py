"""cli.plain reads render's command lines as typer does, and hands every other line to typer."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
import typer
from typer.core import TyperOption

from solidgen.cli.main import app
from solidgen.cli.plain import OPTIONS, render_args


def _typer_render_params() -> dict[str, object]:
    render = typer.main.get_command(app).commands["render"]
    return {name: p for p in render.params for name in p.opts}


def test_options_are_exactly_renders() -> None:
    params = _typer_render_params()
    assert set(OPTIONS) == {name for name, p in params.items() if isinstance(p, TyperOption)
                            and name.startswith("-") and not name.startswith("--no-")} - {"--help"}
    for name, (param, kind) in OPTIONS.items():
        assert params[name].name == param, name
        assert (kind == "flag") == params[name].is_flag, name
        assert (kind == "list") == params[name].multiple, name


def _typer_args(argv: list[str]) -> dict[str, object]:
    """What typer would call render() with for `argv`."""
    render = typer.main.get_command(app).commands["render"]
    ctx = render.make_context("render", list(argv[1:]))
    return {k: v for k, v in ctx.params.items()}


@pytest.mark.parametrize("argv", [
    ["render", "m.scad", "-o", "x.stl"],
    ["render", "-o", "out.echo", "in.scad", "-D", "x=[1,2]*2", "-Dy=3"],
    ["render", "m.scad", "--preview", "--imgsize=800,600", "--output=x.png", "--camera", "0,0,0,55,0,25,100"],
    ["render", "m.scad", "-o", "x.echo", "--hardwarnings", "--check-parameters", "true",
     "--check-parameter-ranges=true", "-q"],
    ["render", "m.scad", "-ox.png", "--render", "--projection", "o", "--view", "axes,edges", "--edges"],
    ["render", "m.scad", "-o", "f.gif", "--animate", "4", "-p", "p.json", "-P", "set1", "-d", "deps.mk"],
    ["render", "m.scad", "-o", "x.off", "--export-format", "binstl", "-m", "make", "--viewall", "--autocenter",
     "--colorscheme", "Cornfield", "--axes"],
])
def test_reads_what_typer_reads(argv: list[str]) -> None:
    ours = render_args(argv)
    assert ours is not None
    theirs = _typer_args(argv)
    for param, value in theirs.items():
        expected = list(value or []) if param == "define" else value
        assert ours.get(param, _default(param)) == expected, param


def _default(param: str) -> object:
    render = typer.main.get_command(app).commands["render"]
    return next(p.default for p in render.params if p.name == param)


@pytest.mark.parametrize("argv", [
    ["render", "m.scad", "--help"],
    ["render", "m.scad", "--no-edges", "-o", "x.stl"],
    ["render", "a.scad", "b.scad", "-o", "x.stl"],
    ["render", "m.scad", "-o"],
    ["render", "m.scad"],
    ["render", "m.scad", "-o", "x.gif", "--animate", "many"],
    ["render", "m.scad", "--preview=yes", "-o", "x.png"],
    ["render", "m.scad", "-x", "-o", "x.stl"],
    ["--debug", "render", "m.scad", "-o", "x.stl"],
    ["info", "m.scad"],
    [],
])
def test_other_lines_are_typers(argv: list[str]) -> None:
    assert render_args(argv) is None


def test_a_plain_render_process_skips_typer(tmp_path: Path) -> None:
    model = tmp_path / "m.scad"
    model.write_text('echo("hi"); cube(2);\n')
    code = ("import sys, runpy; sys.argv = ['solidgen', 'render', sys.argv[1], '-o', sys.argv[2]]\n"
            "from solidgen.cli.entry import main\n"
            "try:\n    main()\nfinally:\n"
            "    print(sorted(m for m in ('typer', 'click', 'rich', 'pydantic') if m in sys.modules))\n")
    out = subprocess.run([sys.executable, "-c", code, str(model), str(tmp_path / "m.echo")],
                         capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    assert (tmp_path / "m.echo").read_text() == 'ECHO: "hi"\n'
