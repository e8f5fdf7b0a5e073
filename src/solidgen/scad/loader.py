"""Finding and reading .scad files for include/use: the search path, the Latin-1 fallback, a parse cache."""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from solidgen.scad import ast
from solidgen.scad.parser import parse

BUILTIN_LIBRARY = Path("/usr/share/openscad/libraries")


def default_search_path() -> list[Path]:
    """OPENSCADPATH's entries, then OpenSCAD's built-in library folder where it exists."""
    entries = [Path(p) for p in os.environ.get("OPENSCADPATH", "").split(os.pathsep) if p]
    if BUILTIN_LIBRARY.is_dir():
        entries.append(BUILTIN_LIBRARY)
    return entries


def read_source(path: Path) -> str:
    """A file's text: UTF-8, or Latin-1 where that fails (OpenSCAD reads bytes)."""
    data = path.read_bytes()
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError:
        return data.decode("latin-1")


@dataclass
class Loader:
    """Resolves include/use names against the including file's folder, then `search_path`."""

    search_path: list[Path] = field(default_factory=default_search_path)
    _parsed: dict[Path, ast.File] = field(default_factory=dict)

    def resolve(self, name: str, including_dir: Path | None) -> Path | None:
        """The file `include <name>` / `use <name>` means, or None when there is none."""
        candidate = Path(name)
        if candidate.is_absolute():
            return candidate if candidate.is_file() else None
        folders = ([including_dir] if including_dir is not None else []) + list(self.search_path)
        for folder in folders:
            path = folder / candidate
            if path.is_file():
                return path.resolve()
        return None

    def load(self, path: Path) -> ast.File:
        """The parsed file (parsed once per loader)."""
        found = self._parsed.get(path)
        if found is None:
            found = parse(read_source(path), filename=str(path))
            self._parsed[path] = found
        return found
