"""text() with a font that is not installed: openscad 2021.01's fontconfig takes another font and
says nothing (recorded from the binary), even with --hardwarnings; the .scad render path is as quiet."""

from __future__ import annotations

from pathlib import Path

import pytest

from solidgen.io import load

pytest.importorskip("freetype")


@pytest.mark.parametrize("flags", [[], ["--hardwarnings"]])
def test_a_missing_font_is_replaced_quietly(tmp_path: Path, render_cli, flags: list[str]) -> None:
    (tmp_path / "nf.scad").write_text('linear_extrude(1) text("A", font="No Such Family Xyz");\n')
    code, err = render_cli([*flags, "-o", "nf.stl", "nf.scad"], tmp_path)
    assert (code, err) == (0, "")
    assert load(tmp_path / "nf.stl").volume() > 0
