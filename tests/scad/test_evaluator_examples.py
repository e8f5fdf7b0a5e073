"""OpenSCAD's own examples (/usr/share/openscad/examples): our .csg dump against the binary's, file by file.

Files whose trees hold text(), import() or surface() nodes cannot match yet:
solidgen makes no such nodes. They are listed with the reason, counted in the
report and left out of the score's denominator.
"""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from solidgen.scad.evaluator import evaluate_file

EXAMPLES = Path("/usr/share/openscad/examples")
FILES = sorted(EXAMPLES.rglob("*.scad")) if EXAMPLES.is_dir() else []

_TEXT = "uses text(): solidgen makes no text node yet"
_IMPORT = "uses import(): solidgen makes no import node yet"
_SURFACE = "uses surface(): solidgen makes no surface node yet"
UNSUPPORTED: dict[str, str] = {
    "Advanced/GEB.scad": _TEXT,
    "Advanced/children.scad": _TEXT,
    "Advanced/children_indexed.scad": _TEXT,
    "Advanced/surface_image.scad": _SURFACE,
    "Basics/LetterBlock.scad": _TEXT,
    "Basics/logo_and_text.scad": _TEXT,
    "Basics/projection.scad": _IMPORT,
    "Basics/rotate_extrude.scad": _TEXT,
    "Basics/text_on_cube.scad": _TEXT,
    "Functions/polygon_areas.scad": _TEXT,
    "Functions/recursion.scad": _TEXT,
    "Old/example007.scad": _IMPORT,
    "Old/example008.scad": _IMPORT,
    "Old/example009.scad": _IMPORT + "; dxf_dim() and dxf_cross() read the DXF too",
    "Old/example010.scad": _SURFACE,
    "Old/example012.scad": _IMPORT,
    "Old/example013.scad": _IMPORT,
    "Old/example015.scad": _IMPORT,
    "Old/example016.scad": _IMPORT,
    "Parametric/sign.scad": _TEXT,
}
KNOWN_DIFFERENT: dict[str, str] = {}  # supported files that still differ, with the reason


def binary_csg(path: Path, out: Path) -> str:
    subprocess.run(["openscad", "-o", str(out), str(path)], capture_output=True, text=True,
                   cwd=path.parent, timeout=120)
    return out.read_text().rstrip("\n") if out.exists() else ""


def ours(path: Path) -> str:
    try:
        return evaluate_file(path, preview=True).csg().rstrip("\n")
    except Exception as error:  # a failure to report in the score, not to hide
        return f"<{type(error).__name__}: {error}>"


@pytest.mark.slow
def test_examples_score(tmp_path: Path) -> None:
    if shutil.which("openscad") is None or not FILES:
        pytest.skip("openscad or its examples are not installed")
    names = {p: p.relative_to(EXAMPLES).as_posix() for p in FILES}
    scored = [p for p in FILES if names[p] not in UNSUPPORTED]
    differ = sorted(names[p] for p in scored if ours(p) != binary_csg(p, tmp_path / "out.csg"))
    print(f"identical .csg: {len(scored) - len(differ)} of {len(scored)} "
          f"({len(FILES) - len(scored)} more use text/import/surface)")
    assert differ == sorted(KNOWN_DIFFERENT), "files now differing (or newly matching): update KNOWN_DIFFERENT"


@pytest.mark.slow
def test_examples_evaluate_without_python_errors() -> None:
    if not FILES:
        pytest.skip("OpenSCAD's examples are not installed")
    for path in FILES:
        assert not ours(path).startswith("<") or "Scad" in ours(path), path
