"""text() with an halign or valign openscad 2021.01 does not know: no warning, the default layout,
and the word kept in the tree (the dump text recorded from the binary, `openscad -o x.csg`)."""

from __future__ import annotations

from pathlib import Path

import pytest

from solidgen.scad.evaluator import evaluate_file

UNKNOWN = 'text("ab", halign="middle", valign="TOP");\ntext("ab", halign=5);\n'
UNKNOWN_CSG = (
    'text(text = "ab", size = 10, spacing = 1, font = "", direction = "ltr", language = "en", script = "Latn", '
    'halign = "middle", valign = "TOP", $fn = 0, $fa = 12, $fs = 2);\n'
    'text(text = "ab", size = 10, spacing = 1, font = "", direction = "ltr", language = "en", script = "Latn", '
    'halign = "left", valign = "baseline", $fn = 0, $fa = 12, $fs = 2);\n')


def _run(tmp_path: Path, source: str):
    path = tmp_path / "t.scad"
    path.write_text(source)
    return evaluate_file(path, preview=True)


def test_unknown_alignment_is_silent_and_kept_in_the_tree(tmp_path: Path) -> None:
    result = _run(tmp_path, UNKNOWN)
    assert list(result.log) == []
    assert result.csg() == UNKNOWN_CSG


@pytest.mark.parametrize(("halign", "valign"), [("middle", "baseline"), ("left", "centre"), ("RIGHT", "TOP")])
def test_unknown_alignment_lays_out_as_the_default(tmp_path: Path, halign: str, valign: str) -> None:
    default = _run(tmp_path, 'text("ab");').root.evaluate()
    shape = _run(tmp_path, f'text("ab", halign="{halign}", valign="{valign}");').root.evaluate()
    assert shape.area() == pytest.approx(default.area(), rel=1e-12) and shape.area() > 0
    assert [list(b) for b in shape.bounds()] == [list(b) for b in default.bounds()]
