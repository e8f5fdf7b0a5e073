"""The README's snippets and every example model run, so the docs cannot rot."""

import re
from pathlib import Path

import pytest

from solidgen.cli.models import run_script

ROOT = Path(__file__).resolve().parent.parent
SNIPPETS = re.findall(r"```python\n(.*?)```", (ROOT / "README.md").read_text(), re.S)
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
SCAD_EXAMPLES = sorted((ROOT / "examples").glob("*.scad"))


@pytest.mark.parametrize("code", SNIPPETS, ids=[f"readme-{i}" for i in range(len(SNIPPETS))])
def test_readme_snippet_runs(code, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "README.md", "exec"), {})


def test_readme_tour_writes_its_files(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exec(compile(SNIPPETS[0], "README.md", "exec"), {})
    for name in ("plate.stl", "plate.3mf", "plate.png", "plate.csg"):
        assert (tmp_path / name).stat().st_size > 0


@pytest.mark.parametrize("script", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_example_builds_a_solid(script):
    model = run_script(script, {})
    solid = model.solid()
    assert not solid.is_empty() and solid.volume() > 0
    assert solid.to_mesh().is_watertight()


@pytest.mark.parametrize("script", SCAD_EXAMPLES, ids=[p.stem for p in SCAD_EXAMPLES])
def test_scad_example_builds_a_solid(script):
    from solidgen.scad.evaluator import evaluate_file

    result = evaluate_file(script)
    assert result.echo and not result.warnings
    solid = result.root.solid()
    assert solid.volume() > 0 and solid.to_mesh().is_watertight()
