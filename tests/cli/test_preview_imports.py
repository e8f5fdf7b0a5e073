"""The `solidgen` command's preview fast path loads only what a ray-cast preview needs.

`solidgen render MODEL.scad --preview -o OUT.png` is meant to be quicker than OpenSCAD's own
preview as a whole process, so a module it loads but does not use is start-up time lost.
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from PIL import Image

# the command line (typer, click, rich, pydantic), the .scad reference parser (lark), the mesh kernel
# and mesh libraries (manifold3d, trimesh, shapely, scipy: analytic primitives are cast without a mesh),
# the JIT (numba: the analytic kernels are numpy), Pillow (the PNG is written by solidgen itself)
NOT_FOR_A_PREVIEW = ("typer", "click", "rich", "pydantic", "lark", "manifold3d", "trimesh", "shapely", "scipy",
                     "numba", "PIL",
                     # and standard modules of a few ms of start-up each: the bands' threads are plain threads
                     # (concurrent.futures loads logging), the atomic write names its own temp file, node keys
                     # use hashlib's blake2b without hashlib (which loads OpenSSL), and the parse cache's
                     # digests, -p's JSON and a .py model's traceback load only where they are used
                     "concurrent.futures", "logging", "tempfile", "hashlib", "json", "traceback", "runpy")


def _preview_process(model: Path, out: Path) -> list[str]:
    """Run the `solidgen` entry point on a plain preview command line; the heavy modules it loaded."""
    code = ("import sys\nfrom solidgen.cli.entry import main\n"
            f"sys.argv = ['solidgen', 'render', {str(model)!r}, '--preview', '--imgsize', '640,480', "
            f"'-o', {str(out)!r}]\n"
            "main()\n"
            f"print(sorted(m for m in {NOT_FOR_A_PREVIEW!r} if m in sys.modules))\n")
    done = subprocess.run([sys.executable, "-c", code], check=False, capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONWARNINGS": "ignore"})
    assert done.returncode == 0, done.stderr
    return ast.literal_eval(done.stdout.strip().splitlines()[-1])


def test_scad_preview_loads_no_heavy_module(tmp_path: Path) -> None:
    model = tmp_path / "part.scad"
    model.write_text("difference() { cube(10, center=true); sphere(6.5, $fn=24); }\n"
                     "translate([12, 0, 0]) cylinder(h=8, r1=3, r2=1, $fn=24);\n")
    out = tmp_path / "part.png"
    assert _preview_process(model, out) == []
    picture = np.asarray(Image.open(out).convert("RGB")).astype(int)
    assert picture.shape == (480, 640, 3)  # cast in bands side by side where there are cores for them
    background = picture[0, 0]
    assert (np.abs(picture - background).sum(axis=2) > 30).mean() > 0.1  # the model shows
