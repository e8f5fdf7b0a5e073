"""Where `solidgen render -o RELATIVE` writes, as openscad 2021.01 does (recorded from the binary):
from the current folder, except a .csg tree, which openscad writes from the input file's folder;
and a missing output folder stops the run before anything is evaluated."""

from __future__ import annotations

from pathlib import Path

import pytest


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    (tmp_path / "sub" / "o").mkdir(parents=True)
    (tmp_path / "o").mkdir()
    (tmp_path / "o2").mkdir()
    (tmp_path / "sub" / "rel.scad").write_text('cube(1);\necho("x");\n')
    return tmp_path


@pytest.mark.parametrize("suffix", ["stl", "off", "echo"])
def test_relative_output_is_from_the_current_folder(tree: Path, render_cli, suffix: str) -> None:
    code, _ = render_cli(["-o", f"o/r.{suffix}", "sub/rel.scad"], tree)
    assert code == 0 and (tree / "o" / f"r.{suffix}").is_file() and not (tree / "sub" / "o" / f"r.{suffix}").exists()


def test_relative_csg_is_from_the_input_files_folder(tree: Path, render_cli) -> None:
    code, _ = render_cli(["-o", "o/r.csg", "sub/rel.scad"], tree)
    assert code == 0 and (tree / "sub" / "o" / "r.csg").is_file() and not (tree / "o" / "r.csg").exists()
    assert (tree / "sub" / "o" / "r.csg").read_text() == "cube(size = [1, 1, 1], center = false);\n\n"
    code, err = render_cli(["-o", "o2/r.csg", "sub/rel.scad"], tree)
    assert code == 0 and err == 'ECHO: "x"\nCan\'t open file "o2/r.csg" for export\n'


@pytest.mark.parametrize("output", ["nodir/r.stl", "nodir/x/r.echo"])
def test_a_missing_output_folder_stops_first(tree: Path, render_cli, output: str) -> None:
    code, err = render_cli(["-o", output, "sub/rel.scad"], tree)
    folder = output.rsplit("/", 1)[0]
    assert code == 1 and err == f"\n'{folder}' is not a directory for output file {output} - Skipping\n\n"
