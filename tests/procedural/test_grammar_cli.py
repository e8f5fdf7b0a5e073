"""The building, city and furniture commands, end to end in subprocesses."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from solidgen.io import load


def run(*args):
    return subprocess.run([sys.executable, "-m", "solidgen.cli.entry", *map(str, args)],
                          capture_output=True, text=True, timeout=300, check=False)


def test_building_from_preset_and_from_rule_file(tmp_path):
    out = tmp_path / "house.glb"
    proc = run("building", "residential", "--footprint", "14x10", "-o", out, "-p", "floors=2", "--seed", "3")
    assert proc.returncode == 0, proc.stderr
    mesh = load(out)
    _, hi = mesh.bounds()
    assert hi[2] > 6 and mesh.n_faces > 200
    rules = tmp_path / "box.cga"
    rules.write_text("Lot -> extrude(5) comp(f){ side: W | top: R }\nR -> roofhip(30)\n")
    solid_out = tmp_path / "box.stl"
    proc = run("building", rules, "--footprint", "0,0;10,0;10,6;0,6", "-o", solid_out, "--solid")
    assert proc.returncode == 0, proc.stderr
    assert load(solid_out).merged(1e-9).edge_report()['boundary'] == 0  # closed


def test_building_errors_point_at_the_rule(tmp_path):
    rules = tmp_path / "bad.cga"
    rules.write_text("Lot -> extrude(5)\n  split(q){ 1: A }\n")
    proc = run("building", rules, "-o", tmp_path / "x.glb")
    assert proc.returncode == 1
    assert "bad.cga:2:3: split() takes one of x, y, z" in proc.stderr
    assert "Traceback" not in proc.stderr
    proc = run("building", "office", "--footprint", "banana", "-o", tmp_path / "x.glb")
    assert proc.returncode == 1 and "cannot read footprint 'banana'" in proc.stderr


@pytest.mark.slow
def test_city_writes_its_files(tmp_path):
    outs = [tmp_path / "c.glb", tmp_path / "c.geojson", tmp_path / "c.svg"]
    args = ["city", "--size", "500", "--seed", "2", "--segments", "80"]
    for o in outs:
        args += ["-o", o]
    proc = run(*args)
    assert proc.returncode == 0, proc.stderr
    assert "buildings" in proc.stdout
    data = json.loads(outs[1].read_text())
    assert any(f["properties"]["kind"] == "building" for f in data["features"])
    assert load(outs[0]).n_faces > 1000


def test_furniture_generates_fabricates_and_parses_back(tmp_path):
    obj = tmp_path / "cab.obj"
    fab = tmp_path / "fab"
    proc = run("furniture", "--seed", "4", "-o", obj, "--fabricate", fab)
    assert proc.returncode == 0, proc.stderr
    derivation = proc.stdout.splitlines()[0]
    assert derivation.startswith("derivation: v ")
    assert (fab / "parts.txt").exists() and (fab / "top.dxf").exists() and (fab / "sheet_1.svg").exists()
    again = tmp_path / "again.obj"
    proc = run("furniture", "--parse", obj, "-o", again)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines()[0] == derivation
    a, b = load(obj), load(again)
    assert np.allclose(np.sort(a.vertices, axis=0), np.sort(b.vertices, axis=0), atol=1e-4)
