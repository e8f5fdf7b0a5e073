"""Fixtures for the conformance suite: the real OpenSCAD, or a skip saying it is missing."""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

from openscad_runner import OpenSCAD  # noqa: E402


def _cache_dir(config: pytest.Config) -> Path:
    """$SOLIDGEN_OPENSCAD_CACHE, else pytest's cache folder, else a temp folder."""
    if os.environ.get("SOLIDGEN_OPENSCAD_CACHE"):
        return Path(os.environ["SOLIDGEN_OPENSCAD_CACHE"])
    cache = getattr(config, "cache", None)
    if cache is not None:
        return Path(cache.mkdir("openscad-conformance"))
    return Path(tempfile.gettempdir()) / "solidgen-openscad-conformance"


@pytest.fixture(scope="session")
def openscad(pytestconfig: pytest.Config) -> OpenSCAD:
    """The `openscad` binary (or $OPENSCAD) with a result cache; skips the test when there is none."""
    found = OpenSCAD.find(_cache_dir(pytestconfig))
    if found is None:
        pytest.skip("OpenSCAD is not installed (no `openscad` on PATH and $OPENSCAD unset): "
                    "install Debian's openscad 2021.01 to run the conformance tests")
    if "2021.01" not in found.version:
        pytest.skip(f"the conformance figures are OpenSCAD 2021.01's; found {found.version!r}")
    return found
