"""Fixtures of the .scad tests."""

from __future__ import annotations

from pathlib import Path

import pytest

from solidgen.scad import ast, loader
from solidgen.scad.parser import parse


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A fresh, empty parse-cache folder for the test (the cache on)."""
    folder = tmp_path / "cache"
    monkeypatch.setenv("SOLIDGEN_CACHE_DIR", str(folder))
    monkeypatch.delenv("SOLIDGEN_NO_CACHE", raising=False)
    return folder


@pytest.fixture
def parses(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The file names `parse` was called for through the loader (a cache hit parses nothing)."""
    calls: list[str] = []

    def counting(source: str, *, filename: str = "<string>") -> ast.File:
        calls.append(filename)
        return parse(source, filename=filename)

    monkeypatch.setattr(loader, "parse", counting)
    return calls
