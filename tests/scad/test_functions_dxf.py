"""dxf_dim() and dxf_cross() on small drawings whose answers are worked out by hand."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from solidgen.scad.evaluator import evaluate_source


def _dxf(*entities: str) -> str:
    return "0\nSECTION\n2\nENTITIES\n" + "".join(entities) + "0\nENDSEC\n0\nEOF\n"


def _line(x1: float, y1: float, x2: float, y2: float, layer: str = "0") -> str:
    return f"0\nLINE\n8\n{layer}\n10\n{x1}\n20\n{y1}\n11\n{x2}\n21\n{y2}\n"


def _dimension(name: str, kind: int, points: dict[int, tuple[float, float]], angle: float = 0.0) -> str:
    groups = "".join(f"{10 + i}\n{x}\n{20 + i}\n{y}\n" for i, (x, y) in points.items())
    return f"0\nDIMENSION\n8\n0\n1\n{name}\n{groups}50\n{angle}\n70\n{kind}\n"


@pytest.fixture
def drawing(tmp_path: Path) -> Path:
    text = _dxf(
        _line(0, 0, 10, 10, "cross"), _line(0, 10, 10, 0, "cross"),
        _dimension("width", 0, {3: (1, 2), 4: (31, 42)}),            # horizontal: |dx| = 30
        _dimension("slant", 1, {3: (0, 0), 4: (3, 4)}),              # aligned: 5
        _dimension("rise", 0, {3: (0, 0), 4: (3, 4)}, angle=90.0),   # vertical: |dy| = 4
        _dimension("hole", 4, {0: (1, 1), 5: (4, 5)}),               # radius: 5
        _dimension("mark", 6 | 64, {3: (7, 8)}),                     # ordinate, x: 7
        "0\nLEADER\n8\n0\n",
    )
    path = tmp_path / "parts.dxf"
    path.write_text(text)
    return path


def _echo(path: Path, expr: str) -> list[str]:
    scad = path.parent / "main.scad"
    scad.write_text(f"echo({expr});\n")
    from solidgen.scad.evaluator import evaluate_file

    return evaluate_file(scad).log


def _shown(path: Path) -> str:
    # relative to the main file's folder (main.scad sits beside the drawing), as openscad 2021.01
    # names it whatever the working folder (its echotest dim-all expects "dim-all.dxf")
    return os.path.relpath(path, path.parent)


@pytest.mark.parametrize(("name", "value"), [("width", "30"), ("slant", "5"), ("rise", "4"),
                                             ("hole", "5"), ("mark", "7")])
def test_dxf_dim_measures_each_kind(drawing: Path, name: str, value: str) -> None:
    log = _echo(drawing, f'dxf_dim(file="parts.dxf", name="{name}")')
    assert log == ['WARNING: Unsupported DXF Entity \'LEADER\' (1) in "' + str(_shown(drawing)) + '".',
                   f"ECHO: {value}"]


def test_dxf_dim_origin_and_scale(drawing: Path) -> None:
    # the ordinate is moved by the origin and then scaled; a width only scaled
    log = _echo(drawing, 'dxf_dim(file="parts.dxf", name="mark", origin=[2, 0], scale=3), '
                         'dxf_dim(file="parts.dxf", name="width", origin=[2, 0], scale=3)')
    assert log[-1] == "ECHO: 15, 90"


def test_dxf_cross_of_two_lines(drawing: Path) -> None:
    assert _echo(drawing, 'dxf_cross(file="parts.dxf", layer="cross")')[-1] == "ECHO: [5, 5]"


def test_dxf_missing_things_warn_as_openscad(drawing: Path) -> None:
    log = _echo(drawing, 'dxf_dim(file="parts.dxf", name="nothing"), dxf_cross(file="nope.dxf")')
    assert "WARNING: Can't find dimension 'nothing' in 'parts.dxf', layer ''! in file main.scad, line 1" in log
    assert "WARNING: Can't open DXF file 'nope.dxf'! in file main.scad, line 1" in log
    assert log[-1] == "ECHO: undef, undef"


def test_repeated_warnings_stop_after_five() -> None:
    log = evaluate_source('for (i = [0:7]) echo(1 + "a");').log
    assert log.count("WARNING: undefined operation (number + string) in file <string>, line 1") == 5
    assert log.count("ECHO: undef") == 8
