"""`--hardwarnings` meets a WARNING that comes while rendering (an import() of a missing file):
openscad 2021.01 prints the line and exits 1 without writing the file (recorded from the binary)."""

from __future__ import annotations

from pathlib import Path

import pytest


MISSING = 'echo("a");\nimport("nope.stl");\ncube(1);\necho("b");\n'


@pytest.mark.parametrize("output", ["hw.stl", "hw.png"])
def test_a_render_warning_stops_a_hardwarnings_run(tmp_path: Path, render_cli, output: str) -> None:
    (tmp_path / "hw.scad").write_text(MISSING)
    code, err = render_cli(["--hardwarnings", "-o", output, "hw.scad"], tmp_path)
    assert code == 1 and not (tmp_path / output).exists()
    assert err == ('ECHO: "a"\nECHO: "b"\n'
                   f"WARNING: Can't open import file '{tmp_path / 'nope.stl'}', import() at line 2\n")


def test_without_hardwarnings_the_render_goes_on(tmp_path: Path, render_cli) -> None:
    (tmp_path / "hw.scad").write_text(MISSING)
    code, err = render_cli(["-o", "hw.stl", "hw.scad"], tmp_path)
    assert code == 0 and (tmp_path / "hw.stl").exists()
    assert err.endswith(f"WARNING: Can't open import file '{tmp_path / 'nope.stl'}', import() at line 2\n")
