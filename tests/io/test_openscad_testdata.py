"""Real files: every mesh in OpenSCAD's test data reads, or fails with a located error where it is broken."""

from pathlib import Path

import pytest

from solidgen.errors import FileFormatError
from solidgen.io import READ_SUFFIXES, load

ROOT = Path("/usr/share/openscad")
FILES = sorted(p for p in ROOT.rglob("*") if p.suffix.lower() in READ_SUFFIXES) if ROOT.is_dir() else []

# Deliberately broken files in OpenSCAD's test data, and the words our error must use.
BROKEN = {
    "testdata/stl/unparseable.stl": "truncated",
    "testdata/stl/toomanyvertices.stl": "facet 12 has 4 vertices",
    "testdata/stl/empty.stl": "empty",
    "testdata/stl/invalidvertex.stl": ":89: expected a number, found 'blah'",
    "testdata/amf/amf_broken.amf": "expected a number, found 'a'",
}


@pytest.mark.slow
@pytest.mark.skipif(not FILES, reason="OpenSCAD's test data (Debian openscad-testing-data) is not installed")
@pytest.mark.parametrize("path", FILES, ids=[str(p.relative_to(ROOT)) for p in FILES])
def test_openscad_mesh_file(path):
    name = str(path.relative_to(ROOT))
    if name in BROKEN:
        with pytest.raises(FileFormatError, match=BROKEN[name]) as err:
            load(path)
        assert str(path) in str(err.value)
        return
    mesh = load(path)
    assert mesh.n_faces == 0 or mesh.area() > 0
