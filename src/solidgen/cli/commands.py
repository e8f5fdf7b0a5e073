"""What the render, info and convert subcommands do (the typer layer only parses options)."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from solidgen.cli.models import load_model, parse_defines
from solidgen.cli.scad_options import OpenScadFlags
from solidgen.errors import SolidgenError

if TYPE_CHECKING:
    from solidgen.render.camera import Camera


def parse_imgsize(text: str) -> tuple[int, int]:
    try:
        w, h = (int(x) for x in text.replace("x", ",").split(","))
    except ValueError:
        raise SolidgenError(f"--imgsize expects W,H (two whole numbers), got {text!r}") from None
    if not (1 <= w <= 16384 and 1 <= h <= 16384):
        raise SolidgenError(f"--imgsize must be between 1 and 16384 pixels per side, got {w}x{h}")
    return w, h


def render_command(*, model: Path, output: Path, define: list[str], camera: str | None = None,
                   imgsize: str = "1024,768", edges: bool = False, axes: bool = False, preview: bool = False,
                   animate: int | None = None, param_file: Path | None = None, param_set: str | None = None,
                   hardwarnings: bool = False, check_parameters: str | None = None,
                   check_parameter_ranges: str | None = None, quiet: bool = False, deps_file: Path | None = None,
                   make_command: str | None = None, export_format: str | None = None, full_render: bool = False,
                   viewall: bool = False, autocenter: bool = False, colorscheme: str | None = None,
                   projection: str | None = None, view: str | None = None) -> None:
    """`solidgen render`, its options already read (by typer, or by cli.plain); the defaults are render's."""
    from solidgen.cli.scad_options import flags_from_options

    scad = flags_from_options(param_file=param_file, param_set=param_set, hardwarnings=hardwarnings,
                              check_parameters=check_parameters, check_parameter_ranges=check_parameter_ranges,
                              quiet=quiet, deps_file=deps_file, make_command=make_command, render=full_render,
                              preview=preview, viewall=viewall, autocenter=autocenter, colorscheme=colorscheme,
                              projection=projection, view=view)
    render_model(model, output, define, camera=camera, imgsize=imgsize, edges=edges, axes=axes,
                 preview=preview, animate=animate, scad=scad, export_format=export_format)


def render_model(model: Path, output: Path, defines: list[str], *, camera: str | None,
                 imgsize: str, edges: bool, axes: bool, preview: bool = False,
                 animate: int | None = None, scad: OpenScadFlags | None = None,
                 export_format: str | None = None) -> None:
    """Evaluate `model` and write `output`; a picture when the suffix is .png.

    With `preview` (or `animate`) the picture is ray cast from the CSG tree instead. A .scad
    model runs as `openscad` runs it with `scad`'s flags (-D values are OpenSCAD expressions).
    """
    suffix = output_suffix(output, export_format)
    width, height = parse_imgsize(imgsize)
    if scad is not None:
        edges, axes = edges or "edges" in scad.view, axes or "axes" in scad.view
    projection = scad.projection if scad is not None else None
    if model.suffix.lower() != ".scad" and scad is not None and scad.scad_only():
        raise SolidgenError(f"{', '.join(scad.scad_only())} apply to .scad models (OpenSCAD's flags), "
                            f"not to {model.name}")
    scad_run = model.suffix.lower() == ".scad" and scad is not None and scad.needs_own_run()
    if preview and animate is None and scad_run:  # a preview with -p/-P, --hardwarnings, -q or -d
        flags = replace(scad, defines=list(defines))
        _render_scad(model, output, suffix, flags, camera=camera, width=width, height=height, edges=edges,
                     axes=axes, ray_cast=True)
        return
    if animate is not None and scad_run:
        raise SolidgenError("--animate takes -D but not -p/-P, --hardwarnings, -q or -d")
    if preview or animate is not None:
        from solidgen.cli import preview as previewing

        if animate is not None:
            previewing.write_animation(model, output, parse_defines(defines), frames=animate, camera=camera,
                                       width=width, height=height)
        else:
            previewing.write_preview(model, output, parse_defines(defines), camera=camera, width=width,
                                     height=height)
        return
    if model.suffix.lower() == ".scad":
        flags = replace(scad or OpenScadFlags(), defines=list(defines))
        _render_scad(model, output, suffix, flags, camera=camera, width=width, height=height, edges=edges,
                     axes=axes, ascii_stl=_ascii_stl(export_format))
        return
    if suffix == ".echo":
        raise SolidgenError(f"{output}: .echo output is OpenSCAD's message text; it needs a .scad model, "
                            f"not {model.suffix or model.name}")
    from solidgen.csg.nodes import Node

    value = load_model(model, parse_defines(defines))
    if suffix == ".csg" and not isinstance(value, Node):
        raise SolidgenError(f"{model} is not a watertight solid, so it has no CSG tree to dump")
    _write(value, output, suffix, camera=camera, width=width, height=height, edges=edges, axes=axes,
           projection=projection, ascii_stl=_ascii_stl(export_format),
           fit=(scad.viewall, scad.autocenter) if scad is not None else (False, False))


def _ascii_stl(export_format: str | None) -> bool:
    """`--export-format asciistl` (openscad's default STL; solidgen writes binary unless asked)."""
    return export_format is not None and export_format.lower().lstrip(".") == "asciistl"


def output_suffix(output: Path, export_format: str | None) -> str:
    """The output format: `--export-format` (OpenSCAD's names) or else the file's suffix."""
    if export_format is None:
        return output.suffix.lower()
    name = export_format.lower().lstrip(".")
    name = {"binstl": "stl", "asciistl": "stl"}.get(name, name)
    return f".{name}"


def _write(value, output: Path, suffix: str, *, camera: str | None, width: int, height: int,
           edges: bool, axes: bool, projection: str | None = None, ascii_stl: bool = False,
           fit: tuple[bool, bool] = (False, False)) -> None:
    """Write a node or mesh in the format `suffix` names (which may differ from the file's own)."""
    from solidgen.csg.nodes import Node
    from solidgen.export import save

    target = output if output.suffix.lower() == suffix else output.with_name(output.name + suffix)
    if target != output:  # --export-format: write under the format's suffix, then take the asked name
        _write_renamed(value, output, target, suffix, camera=camera, width=width, height=height, edges=edges,
                       axes=axes, projection=projection, ascii_stl=ascii_stl, fit=fit)
        return
    if suffix == ".png":

        geometry = value.evaluate() if isinstance(value, Node) else value
        cam = picture_camera(camera, geometry, width=width, height=height, projection=projection,
                             viewall=fit[0], autocenter=fit[1])
        save(geometry, output, width=width, height=height, camera=cam, edges=edges, axes=axes)
        return
    if suffix == ".amf":  # solidgen.io reads AMF only; openscad's scripts ask for it
        from solidgen.cli.amf_output import save_amf

        save_amf(value.evaluate() if isinstance(value, Node) else value, output)
        return
    save(value, output, **({"ascii": True} if ascii_stl and suffix == ".stl" else {}))


def picture_camera(camera: str | None, geometry: object, *, width: int, height: int, projection: str | None,
                   viewall: bool = False, autocenter: bool = False) -> Camera | None:
    """The camera of a picture: `--camera` as given, changed by `--viewall` / `--autocenter` as
    openscad changes a gimbal camera (the distance whose sphere holds the model's bounding box;
    the model's centre looked at); None (solidgen's framing of the whole model) without one."""
    import math

    import numpy as np

    from solidgen.render import Camera
    from solidgen.render.camera import DEFAULT_FOV

    kind = projection or "perspective"
    lo, hi = (np.pad(np.asarray(b, dtype=float), (0, 3 - len(b))) for b in geometry.bounds())
    if not camera:
        return Camera.frame(lo, hi, width=width, height=height, projection=kind) if projection else None
    cam = Camera.from_openscad(camera, projection=kind)
    values = [float(v) for v in camera.split(",")]
    if len(values) != 7 or not (viewall or autocenter):
        return cam
    center, distance, middle = np.array(values[:3]), values[6], (lo + hi) / 2
    if autocenter:
        center = middle
    if viewall:
        radius = float(np.linalg.norm(middle - center) + np.linalg.norm(hi - lo) / 2)
        distance = max(radius, 1e-9) / math.sin(math.radians(DEFAULT_FOV / 2))
    return Camera.gimbal(center, values[3:6], distance, projection=kind)


def _write_renamed(value, output: Path, target: Path, suffix: str, **options) -> None:
    import os
    import tempfile

    with tempfile.TemporaryDirectory(dir=output.resolve().parent) as folder:
        temporary = Path(folder) / f"out{suffix}"
        _write(value, temporary, suffix, **options)
        os.replace(temporary, output)


def _render_scad(model: Path, output: Path, suffix: str, flags: OpenScadFlags, *, camera: str | None,
                 width: int, height: int, edges: bool, axes: bool, ray_cast: bool = False,
                 ascii_stl: bool = False) -> None:
    """A .scad file as `openscad -o OUTPUT` makes it: messages (or the .echo file), output, exit code."""
    import sys

    from solidgen.cli import scad_options
    from solidgen.io.atomic import atomic_write
    from solidgen.scad.utf8 import write_raw_bytes

    write_raw_bytes(sys.stderr)  # every message (an ERROR of ours too) prints the source's bytes, as openscad's
    known = (".echo", ".csg", ".png", ".stl", ".off", ".obj", ".3mf", ".amf", ".ply", ".glb", ".svg", ".dxf")
    if suffix not in known:
        raise SolidgenError(f"{output}: unknown output format {suffix!r}; expected one of {', '.join(known)}")
    if ray_cast and suffix != ".png":
        raise SolidgenError(f"--preview draws a picture: the output must be .png, got {output.name}")
    if not output.parent.is_dir():  # openscad checks this first, in these words, and stops
        print(f"\n'{output.parent}' is not a directory for output file {output} - Skipping\n", file=sys.stderr)
        raise SystemExit(1)
    run = scad_options.run_making(model, flags, preview=ray_cast or suffix in (".echo", ".csg"))
    lines = scad_options.quiet_lines(run.lines) if flags.quiet else run.lines
    if suffix == ".echo":
        atomic_write(output, scad_options.echo_text(lines))  # openscad writes it even for a parse error
        scad_options.write_deps(run, model, output, flags)
        if run.stopped == "syntax":
            raise SystemExit(1)
        return
    if run.syntax_error is not None:
        raise run.syntax_error  # file:line:column with the line and a caret (the .echo file has openscad's words)
    scad_options.print_lines(lines)
    # as a fresh openscad process: each render-time message is said, as often as openscad says it
    # (an evaluator not loaded yet has cached nothing, and an echo-only tree needs no numpy to load it)
    evaluate = sys.modules.get("solidgen.csg.evaluate")
    if evaluate is not None:
        evaluate.CACHE.clear()
    # the tree lives until the output is written: a full collection meanwhile would walk it all
    # again (the .csg dump of 10^4 module instances set one off: 0.1 s)
    with _render_warnings_stop(flags), scad_options.long_lived_frozen():
        _write_scad_output(run, model, output, suffix, flags, camera=camera, width=width, height=height,
                           edges=edges, axes=axes, ray_cast=ray_cast, ascii_stl=ascii_stl)
    scad_options.write_deps(run, model, output, flags)


# solidgen's word on a text() font that is not installed: openscad's fontconfig takes another one silently
_FONT_SUBSTITUTED = "Can't find font "


@contextlib.contextmanager
def _render_warnings_stop(flags: OpenScadFlags) -> Iterator[None]:
    """With `--hardwarnings`, a WARNING while rendering (a missing import() file) ends the run as
    openscad 2021.01 ends it: the line (unless -q), exit 1, no file written. Without it, every
    render-time message is shown each time it is given (the evaluator gives it as often as openscad)."""
    import sys
    import warnings

    from solidgen.errors import GeometryErrorWarning, GeometryWarning

    if not flags.hardwarnings:
        with warnings.catch_warnings():
            warnings.simplefilter("always", GeometryWarning)
            warnings.filterwarnings("ignore", _FONT_SUBSTITUTED, GeometryWarning)
            yield
        return

    with warnings.catch_warnings():
        warnings.simplefilter("error", GeometryWarning)
        warnings.simplefilter("always", GeometryErrorWarning)  # an ERROR openscad goes on after, even so
        warnings.filterwarnings("ignore", _FONT_SUBSTITUTED, GeometryWarning)
        try:
            yield
        except GeometryWarning as stop:
            if not flags.quiet:
                print(f"WARNING: {stop}", file=sys.stderr)
            raise SystemExit(1) from None


def _write_tree(output: Path, model: Path, text: str) -> None:
    """The .csg file: openscad 2021.01 writes it from the input file's folder, so a relative -o path
    names a file there; a folder missing there is its message, and exit 0."""
    import sys

    from solidgen.io.atomic import atomic_write
    from solidgen.scad.utf8 import encode

    target = output if output.is_absolute() else model.parent / output
    if not target.parent.is_dir():
        print(f'Can\'t open file "{output}" for export', file=sys.stderr)
        return
    atomic_write(target, encode(text))


def _write_scad_output(run, model: Path, output: Path, suffix: str, flags: OpenScadFlags, *, camera: str | None,
                       width: int, height: int, edges: bool, axes: bool, ray_cast: bool, ascii_stl: bool) -> None:
    """The geometry (or tree) of a finished .scad run, written as openscad writes it."""
    import sys

    from solidgen.io.atomic import atomic_write

    if suffix == ".csg":
        # openscad writes the tree of a stopped run as an empty one, and exits 0
        _write_tree(output, model, (run.result.csg() if run.stopped is None else "") + "\n")
    elif run.stopped is not None or not run.result.nodes:
        print(f"Current top level object is {_nothing_words(suffix)}.", file=sys.stderr)  # openscad's, exit 1
        raise SystemExit(1)
    elif ray_cast:
        from solidgen.csg.raycast import preview
        from solidgen.render.camera import Camera
        from solidgen.render.files import png_bytes

        cam = Camera.from_openscad(camera, projection=flags.projection or "perspective") if camera else None
        atomic_write(output, png_bytes(preview(run.result.root, width=width, height=height, camera=cam)))
    else:
        unfit = _unfit_geometry(run.result.root.evaluate(), suffix) if suffix != ".png" else ""
        if unfit:  # openscad's words, exit 1, no file
            print(f"Current top level object is {unfit}.", file=sys.stderr)
            raise SystemExit(1)
        _write(run.result.root, output, suffix, camera=camera, width=width, height=height, edges=edges,
               axes=axes, projection=flags.projection, ascii_stl=ascii_stl, fit=(flags.viewall, flags.autocenter))


def _solid_report(value) -> dict[str, str]:
    """Rows of the info table for an evaluated node or a mesh."""
    from solidgen.geom.mesh import Mesh
    from solidgen.geom.shape import Shape

    rows: dict[str, str] = {}
    if isinstance(value, Shape):
        lo, hi = value.bounds()
        rows["kind"] = "2D shape"
        rows["outlines"] = str(len(value.polygons()))
        rows["vertices"] = str(value.n_vertices)
        rows["area"] = f"{value.area():.6g}"
        rows["bounds"] = f"[{lo[0]:.6g}, {lo[1]:.6g}] -> [{hi[0]:.6g}, {hi[1]:.6g}]"
        return rows
    mesh = value if isinstance(value, Mesh) else value.to_mesh()
    lo, hi = mesh.bounds()
    report = mesh.merged().edge_report()
    watertight = report["boundary"] == 0 and report["non_manifold"] == 0 and report["misoriented"] == 0
    rows["kind"] = "solid" if not isinstance(value, Mesh) else "mesh (not a closed manifold)"
    rows["triangles"] = str(mesh.n_faces)
    rows["vertices"] = str(mesh.merged().n_vertices)
    rows["volume"] = f"{mesh.volume():.6g}"
    rows["area"] = f"{mesh.area():.6g}"
    rows["bounds"] = f"[{lo[0]:.6g}, {lo[1]:.6g}, {lo[2]:.6g}] -> [{hi[0]:.6g}, {hi[1]:.6g}, {hi[2]:.6g}]"
    rows["size"] = f"{hi[0] - lo[0]:.6g} x {hi[1] - lo[1]:.6g} x {hi[2] - lo[2]:.6g}"
    rows["watertight"] = "yes" if watertight else "no"
    rows["manifold"] = "yes" if not isinstance(value, Mesh) else (
        f"no: {report['boundary']} open edges, {report['non_manifold']} non-manifold edges, "
        f"{report['misoriented']} misoriented edges")
    if not isinstance(value, Mesh):
        rows["genus"] = str(value.genus())
    if mesh.face_colors is not None:
        import numpy as np

        rows["colours"] = str(len(np.unique(mesh.face_colors, axis=0)))
    return rows


def print_info(file: Path, defines: list[str]) -> None:
    from rich.console import Console
    from rich.table import Table

    from solidgen.csg.nodes import Node

    value = load_model(file, parse_defines(defines))
    geometry = value.evaluate() if isinstance(value, Node) else value
    table = Table(title=str(file), show_header=False, box=None)
    table.add_column(style="bold")
    table.add_column()
    for name, text in _solid_report(geometry).items():
        table.add_row(name, text)
    Console().print(table)


def convert_file(source: Path, target: Path) -> None:
    """Mesh to mesh keeps what the file holds; a model (.py) is evaluated first."""
    from solidgen import io
    from solidgen.export import save

    if source.suffix.lower() == ".py":
        save(load_model(source), target)
        return
    if not source.exists():
        raise SolidgenError(f"{source}: no such file")
    mesh = io.load(source)
    io.save(mesh, target)


_FLAT_FORMATS = (".svg", ".dxf")


def _nothing_words(suffix: str) -> str:
    """What openscad 2021.01 says of a top level with no geometry for the format `suffix`: "empty",
    or for a 2D format "not a 2D object" (it says so of an empty 2D result too)."""
    return "not a 2D object" if suffix in _FLAT_FORMATS else "empty"


def _unfit_geometry(geometry: object, suffix: str) -> str:
    """What openscad says is wrong with the top level object for the format `suffix` ("empty",
    "not a 3D object", "not a 2D object"), or "" when it fits."""
    from solidgen.geom.shape import Shape

    if geometry.is_empty():
        return _nothing_words(suffix)
    if isinstance(geometry, Shape) != (suffix in _FLAT_FORMATS):
        return f"not a {'2D' if suffix in _FLAT_FORMATS else '3D'} object"
    return ""
