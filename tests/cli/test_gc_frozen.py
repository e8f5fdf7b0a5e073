"""A render keeps the garbage collector off long-lived objects for the run only (cli.scad_options)."""

from __future__ import annotations

import gc
from pathlib import Path

import pytest

from solidgen.cli import scad_options
from solidgen.cli.scad_options import flags_from_options


@pytest.fixture
def library_model(tmp_path: Path) -> Path:
    (tmp_path / "lib.scad").write_text("function twice(x) = 2 * x;\nmodule plate() cube([twice(2), 3, 1]);\n")
    model = tmp_path / "model.scad"
    model.write_text("include <lib.scad>\necho(twice(21));\nplate();\n")
    return model


def _frozen_during_loads(monkeypatch: pytest.MonkeyPatch) -> list[tuple[int, bool]]:
    """For each library file read, right after (through the loader's on_load): the freeze count,
    and whether its tree is out of the collector's generations (frozen)."""
    seen: list[tuple[int, bool]] = []
    make = scad_options._recording_loader

    def frozen(tree) -> bool:
        assert gc.is_tracked(tree)
        return all(o is not tree for o in gc.get_objects())  # the frozen generation is not listed

    def recording():
        loader = make()
        loader.on_load = lambda tree: seen.append((gc.get_freeze_count(), frozen(tree)))
        return loader

    monkeypatch.setattr(scad_options, "_recording_loader", recording)
    return seen


def test_included_trees_are_frozen_during_the_run_and_handed_back_after(
        library_model: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    seen = _frozen_during_loads(monkeypatch)
    assert gc.get_freeze_count() == 0
    run = scad_options.run(library_model, flags_from_options(), preview=False)
    assert run.lines == ["ECHO: 42"]
    assert len(seen) == 1 and seen[0][0] > 0 and seen[0][1]
    assert gc.get_freeze_count() == 0
    assert run.result is not None and run.result.nodes


def test_a_run_that_stops_hands_the_frozen_objects_back(tmp_path: Path) -> None:
    model = tmp_path / "stop.scad"
    model.write_text('assert(false, "stop here");\n')
    run = scad_options.run(model, flags_from_options(), preview=False)
    assert run.stopped == "error"
    assert gc.get_freeze_count() == 0


def test_a_host_that_froze_objects_keeps_them_frozen(library_model: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    seen = _frozen_during_loads(monkeypatch)
    gc.freeze()
    try:
        before = gc.get_freeze_count()
        run = scad_options.run(library_model, flags_from_options(), preview=False)
        assert run.lines == ["ECHO: 42"]
        assert seen == [(before, False)]  # nothing more frozen: the host owns the frozen generation
        assert gc.get_freeze_count() == before
    finally:
        gc.unfreeze()


def test_full_collections_are_rarer_during_the_run_only(library_model: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    seen = []
    make = scad_options._recording_loader

    def recording():
        loader = make()
        loader.on_load = lambda tree: seen.append(gc.get_threshold())
        return loader

    monkeypatch.setattr(scad_options, "_recording_loader", recording)
    before = gc.get_threshold()
    scad_options.run(library_model, flags_from_options(), preview=False)
    assert seen == [(before[0], before[1], max(before[2], scad_options.FULL_COLLECTION_SPACING))]
    assert gc.get_threshold() == before


def test_the_tree_stays_frozen_while_the_output_is_written(library_model: Path, render_status,
                                                          monkeypatch: pytest.MonkeyPatch) -> None:
    from solidgen.cli import commands

    seen = []
    write = commands._write_scad_output

    def writing(run, *args, **kwargs):
        frozen_nodes = all(o is not run.result.nodes for o in gc.get_objects())
        seen.append((gc.get_freeze_count() > 0, frozen_nodes, gc.get_threshold()[2]))
        return write(run, *args, **kwargs)

    monkeypatch.setattr(commands, "_write_scad_output", writing)
    before = gc.get_threshold()
    assert render_status(["model.scad", "-o", "model.csg"], library_model.parent) == 0
    assert seen == [(True, True, max(before[2], scad_options.FULL_COLLECTION_SPACING))]
    assert "cube(size = [4, 3, 1]" in (library_model.parent / "model.csg").read_text()
    assert gc.get_freeze_count() == 0 and gc.get_threshold() == before
