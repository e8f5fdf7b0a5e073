"""Load what the CLI is pointed at: a .py model script, a .scad file or a mesh file."""

from __future__ import annotations

import ast
from pathlib import Path

from solidgen.errors import SolidgenError


class ModelScriptError(SolidgenError):
    """A .py model raised an error or defined no model; the message shows the user's own frames."""


MESH_INPUTS = (".stl", ".obj", ".off", ".ply", ".3mf", ".glb", ".amf")


class Defines(dict):
    """`-D` values as Python literals (for .py models), keeping the texts they came from, which a
    .scad model reads as OpenSCAD assignments (`x=[1,2]*2` is an expression there, not a string)."""

    def __init__(self, values: dict[str, object], texts: list[str]) -> None:
        super().__init__(values)
        self.texts = texts


def parse_defines(defines: list[str]) -> Defines:
    """`-D name=value` pairs; values are Python literals where they parse, else strings."""
    out: dict[str, object] = {}
    for item in defines:
        name, sep, text = item.partition("=")
        name = name.strip()
        if not sep or not name.isidentifier():
            raise SolidgenError(f"-D expects name=value, got {item!r}")
        try:
            out[name] = ast.literal_eval(text.strip())
        except (ValueError, SyntaxError):
            out[name] = text.strip()
    return Defines(out, list(defines))


def _user_traceback(err: BaseException, script: Path) -> str:
    """The traceback from the script's first frame on (solidgen's frames left out)."""
    import traceback

    frames = traceback.extract_tb(err.__traceback__)
    start = next((i for i, f in enumerate(frames) if Path(f.filename).resolve() == script.resolve()), 0)
    lines = traceback.format_list(frames[start:])
    return "".join(lines) + "".join(traceback.format_exception_only(type(err), err))


def _script_line(err: BaseException, script: Path) -> str | None:
    """`file:line` of the script's innermost frame in the traceback, if the script is in it."""
    import traceback

    frames = [f for f in traceback.extract_tb(err.__traceback__)
              if Path(f.filename).resolve() == script.resolve()]
    return f"{script}:{frames[-1].lineno}" if frames else None


def run_script(path: Path, params: dict[str, object]):
    """Run a .py model and return its model: the `model` it sets, or what it passed to show()."""
    import runpy

    from solidgen import api
    from solidgen.csg.nodes import Node

    api._shown.clear()
    api._params.clear()
    api._params.update(params)
    try:
        scope = runpy.run_path(str(path), run_name="__solidgen_model__")
    except SolidgenError as err:
        where = _script_line(err, path)
        if where is None:
            raise
        raise ModelScriptError(f"{where}: {err}") from None
    except SyntaxError as err:
        raise ModelScriptError(
            f"{err.filename}:{err.lineno}:{err.offset}: syntax error: {err.msg}\n"
            f"    {(err.text or '').rstrip()}\n    {' ' * max((err.offset or 1) - 1, 0)}^") from None
    except Exception as err:  # the user's script failed: show their frames, not ours
        raise ModelScriptError(f"{path} raised an error:\n{_user_traceback(err, path)}") from None
    finally:
        api._params.clear()
    model = scope.get("model")
    if model is None and api._shown:
        model = api.group(*api._shown) if len(api._shown) > 1 else api._shown[0]
    api._shown.clear()
    if model is None:
        raise ModelScriptError(f"{path} defines no model: set `model = ...` or call solidgen.show(...)")
    if isinstance(model, Node):
        return model
    if hasattr(model, "to_mesh"):
        return model
    raise ModelScriptError(f"{path}: `model` is a {type(model).__name__}, not a solidgen node or solid")


def scad_value(value: object) -> object:
    """A `-D` value as an OpenSCAD value: numbers are doubles, lists are vectors."""
    from solidgen.scad.values import UNDEF

    if value is None:
        return UNDEF
    if isinstance(value, bool | str):
        return value
    if isinstance(value, int | float):
        return float(value)
    if isinstance(value, list | tuple):
        return tuple(scad_value(v) for v in value)
    return str(value)


def run_scad(path: Path, params: dict[str, object], *, preview: bool = False,
             values: dict[str, object] | None = None):
    """Evaluate a .scad file as `openscad` does, printing its ECHO and WARNING lines to stderr.

    `params` from `parse_defines` are applied as openscad applies `-D` (OpenSCAD expressions);
    others (a plain dict) as values. `preview` sets $preview (openscad sets it true when it
    writes a .csg tree); `values` are set before the file runs (an animation frame's $t). A run OpenSCAD would stop prints its ERROR and TRACE lines and exits 1.
    """
    import sys

    from solidgen.cli.scad_options import OpenScadFlags, run
    from solidgen.scad.utf8 import write_raw_bytes

    if isinstance(params, Defines):
        outcome = run(path, OpenScadFlags(defines=params.texts), preview=preview, values=values)
    else:
        defines = {name: scad_value(value) for name, value in params.items()}
        outcome = run(path, OpenScadFlags(), preview=preview, values={**defines, **(values or {})})
    if outcome.syntax_error is not None:
        raise outcome.syntax_error
    lines = outcome.lines
    if outcome.stopped is not None:
        from solidgen.cli.scad_options import ScadStopped

        stop = ScadStopped.from_lines(lines)
        lines = lines[:stop.printed]
    write_raw_bytes(sys.stderr)  # the source's invalid UTF-8 bytes printed as they are, as openscad does
    for line in lines:
        print(line, file=sys.stderr)
    if outcome.stopped is not None:
        raise stop
    return outcome.result


def load_model(path: str | Path, params: dict[str, object] | None = None):
    """A Node (for .py and .scad models and watertight meshes) or a Mesh (for open or messy mesh files)."""
    from solidgen import io
    from solidgen.api import geometry
    from solidgen.errors import GeometryError

    path = Path(path)
    suffix = path.suffix.lower()
    if not path.exists():
        raise SolidgenError(f"{path}: no such file")
    if suffix == ".py":
        return run_script(path, params or {})
    if suffix == ".scad":
        return run_scad(path, params or {}).root
    if suffix in MESH_INPUTS:
        mesh = io.load(path)
        try:
            return geometry(mesh.to_solid(), source=str(path))
        except GeometryError:
            return mesh
    raise SolidgenError(f"{path}: unknown model type {suffix!r}; expected .py, .scad or one of "
                        f"{', '.join(MESH_INPUTS)}")
