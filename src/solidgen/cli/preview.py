"""`solidgen render --preview` and `--animate N`: ray-cast pictures of a model's CSG tree, no booleans evaluated."""

from __future__ import annotations

from pathlib import Path

from solidgen.errors import SolidgenError


def _frame_model(model: Path, params: dict[str, object], t: float | None):
    """The model's node with $t = t (.scad) or the parameter t (.py, read with `param("t", 0.0)`)."""
    from solidgen.cli.models import load_model

    if t is None:
        return load_model(model, params)
    if model.suffix.lower() == ".scad":  # each frame prints its ECHO lines, as openscad's animation does
        from solidgen.cli.models import run_scad

        return run_scad(model, params, preview=True, values={"$t": float(t)}).root
    if model.suffix.lower() == ".py":
        return load_model(model, {**params, "t": float(t)})
    raise SolidgenError(f"--animate needs a .scad or .py model (one that reads $t or param('t')), got {model}")


def write_preview(model: Path, output: Path, params: dict[str, object], *, camera: str | None,
                  width: int, height: int) -> None:
    """Ray-cast the model's tree to a PNG (OpenSCAD's F5 preview, `#` and `%` shown as there)."""
    from solidgen.csg.raycast import preview
    from solidgen.io.atomic import atomic_write
    from solidgen.render.camera import Camera
    from solidgen.render.files import png_bytes

    if output.suffix.lower() != ".png":
        raise SolidgenError(f"--preview draws a picture: the output must be .png, got {output.name}")
    if model.suffix.lower() == ".scad":
        if not model.exists():
            raise SolidgenError(f"{model}: no such file")
        value = _scad_preview_root(model, params)
    else:
        value = _frame_model(model, params, None)
    cam = Camera.from_openscad(camera) if camera else None
    # not durable (no fsync): a preview is made again in a moment, and openscad does not sync its picture either
    atomic_write(output, png_bytes(preview(value, width=width, height=height, camera=cam)), durable=False)


def _scad_preview_root(model: Path, params: dict[str, object]):
    """The file's tree evaluated as OpenSCAD's preview does ($preview true), its messages on stderr."""
    from solidgen.cli.models import run_scad

    return run_scad(model, params, preview=True).root


def write_animation(model: Path, output: Path, params: dict[str, object], *, frames: int,
                    camera: str | None, width: int, height: int, fps: float = 10.0) -> list[Path]:
    """Preview frames i = 0..frames-1 at $t = i / frames: one GIF (output .gif) or numbered PNGs (.png).

    The camera is fixed by the first frame (or `camera`), so the view does not jump. Returns the files written.
    """
    from rich.progress import Progress

    from solidgen.csg.nodes import Node
    from solidgen.csg.raycast import preview
    from solidgen.csg.raycast.preview import default_camera
    from solidgen.csg.raycast.scene import build_scene
    from solidgen.io.atomic import atomic_write
    from solidgen.render.camera import Camera
    from solidgen.render.files import png_bytes, save_gif

    if not 1 <= frames <= 10000:
        raise SolidgenError(f"--animate takes a number of frames from 1 to 10000, got {frames}")
    suffix = output.suffix.lower()
    if suffix not in (".gif", ".png"):
        raise SolidgenError(f"--animate writes a .gif, or numbered .png frames; got {output.name}")
    cam = Camera.from_openscad(camera) if camera else None
    pictures = []
    with Progress(transient=True) as progress:
        task = progress.add_task("frames", total=frames)
        for i in range(frames):
            value = _frame_model(model, params, i / frames)
            if cam is None and isinstance(value, Node) and value.dim != 2:
                cam = default_camera(build_scene(value), width=width, height=height)
            pictures.append(preview(value, width=width, height=height, camera=cam))
            progress.advance(task)
    if suffix == ".gif":
        save_gif(pictures, output, fps=fps)
        return [output]
    written = []
    for i, picture in enumerate(pictures):
        path = output.with_name(f"{output.stem}{i:05d}.png")
        atomic_write(path, png_bytes(picture))
        written.append(path)
    return written
