"""The `solidgen` command: render, info, convert and demo; errors without tracebacks unless --debug."""

from __future__ import annotations

import sys
import warnings
from pathlib import Path
from typing import Annotated, Optional

import typer

app = typer.Typer(add_completion=False, no_args_is_help=True, rich_markup_mode=None,
                  pretty_exceptions_enable=False,
                  help="Procedural solid modeling: render, inspect and convert models.")
_state = {"debug": False}


def _version(value: bool) -> None:
    if value:
        from solidgen import __version__

        typer.echo(f"solidgen {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    debug: Annotated[bool, typer.Option("--debug", help="Show Python tracebacks for errors.")] = False,
    version: Annotated[Optional[bool], typer.Option("--version", callback=_version, is_eager=True,
                                                    help="Print the version and exit.")] = None,
) -> None:
    _state["debug"] = debug


@app.command()
def render(
    model: Annotated[Path, typer.Argument(help="A .py or .scad model, or a mesh file (.stl .obj .off .ply .3mf .glb .amf).")],
    output: Annotated[Path, typer.Option("-o", "--output", help="Output file; its suffix picks the format: "
                                         ".stl .obj .off .ply .3mf .glb .png .svg .dxf .csg")],
    define: Annotated[Optional[list[str]], typer.Option("-D", help="Model parameter name=value (repeatable).")] = None,
    camera: Annotated[Optional[str], typer.Option(help="OpenSCAD camera: tx,ty,tz,rx,ry,rz,dist or "
                                                  "ex,ey,ez,cx,cy,cz.")] = None,
    imgsize: Annotated[str, typer.Option(help="Picture size W,H.")] = "1024,768",
    edges: Annotated[bool, typer.Option(help="Draw feature edges in pictures.")] = False,
    axes: Annotated[bool, typer.Option(help="Draw the X, Y and Z axes in pictures.")] = False,
) -> None:
    """Evaluate MODEL and write it to OUTPUT (a mesh, a 2D drawing, a .csg tree or a PNG picture)."""
    from solidgen.cli.commands import render_model

    render_model(model, output, define or [], camera=camera, imgsize=imgsize, edges=edges, axes=axes)


@app.command()
def info(file: Annotated[Path, typer.Argument(help="A model or mesh file.")],
         define: Annotated[Optional[list[str]], typer.Option("-D", help="Model parameter name=value.")] = None) -> None:
    """Print volume, area, bounds, manifold status and triangle count."""
    from solidgen.cli.commands import print_info

    print_info(file, define or [])


@app.command()
def convert(source: Annotated[Path, typer.Argument(help="Input mesh or model file.")],
            target: Annotated[Path, typer.Argument(help="Output file; the suffix picks the format.")]) -> None:
    """Convert between mesh formats (open or messy meshes are kept as they are)."""
    from solidgen.cli.commands import convert_file

    convert_file(source, target)


@app.command()
def demo(folder: Annotated[Path, typer.Argument(help="Where to write the showcase.")] = Path("demo"),
         imgsize: Annotated[str, typer.Option(help="Picture size W,H.")] = "800,600") -> None:
    """Write a small showcase of models and their pictures into FOLDER."""
    from solidgen.cli.demo import write_demo

    write_demo(folder, imgsize)


def main() -> None:
    """Entry point: run the app, turning solidgen's errors into one-line messages and exit code 1."""
    from solidgen.errors import GeometryWarning, SolidgenError

    def show_warning(message, category, filename, lineno, file=None, line=None):  # noqa: ANN001
        if issubclass(category, GeometryWarning):
            print(f"WARNING: {message}", file=sys.stderr)
        else:
            print(warnings.formatwarning(message, category, filename, lineno, line), end="", file=sys.stderr)

    warnings.showwarning = show_warning
    try:
        app()  # standalone: click reports usage errors itself, with exit code 2
    except SolidgenError as err:
        if _state["debug"]:
            raise
        print(f"ERROR: {err}", file=sys.stderr)
        sys.exit(1)
    except Exception as err:  # a bug of ours: one line unless --debug
        if _state["debug"]:
            raise
        print(f"ERROR: internal error: {type(err).__name__}: {err} (run with --debug for the traceback)",
              file=sys.stderr)
        sys.exit(1)

if __name__ == "__main__":
    main()
