"""Malformed files raise FileFormatError naming the file, the place and the problem; never a bare traceback."""

import io
import json
import random
import struct
import zipfile

import numpy as np
import pytest

from solidgen.errors import FileFormatError
from solidgen.io import READ_SUFFIXES, glb, load, obj, off, ply, stl, threemf

TRIANGLE_OBJ = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
PLY_HEAD = ("ply\nformat {fmt} 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
            "element face 1\nproperty list uchar int vertex_indices\nend_header\n")


def _zip(files: dict[str, bytes | str]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as z:
        for name, data in files.items():
            z.writestr(name, data)
    return buffer.getvalue()


def _model(vertices: str, triangles: str) -> str:
    return ('<?xml version="1.0"?>\n<model unit="millimeter" '
            'xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">\n<resources>\n'
            f'<object id="1" type="model"><mesh><vertices>{vertices}</vertices>'
            f'<triangles>{triangles}</triangles></mesh></object>\n</resources>\n'
            '<build><item objectid="1"/></build>\n</model>\n')


VERTS_3MF = '<vertex x="0" y="0" z="0"/><vertex x="1" y="0" z="0"/><vertex x="0" y="1" z="0"/>'


def _glb(gltf: dict, binary: bytes = b"") -> bytes:
    text = json.dumps(gltf).encode()
    text += b" " * (-len(text) % 4)
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text
    if binary:
        chunks += struct.pack("<II", len(binary), 0x004E4942) + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def _glb_triangle(index_values=(0, 1, 2), index_count=3) -> bytes:
    positions = np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0)], "<f4").tobytes()
    indices = np.array(index_values, "<u4").tobytes()
    gltf = {"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
            "buffers": [{"byteLength": len(positions) + len(indices)}],
            "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": len(positions)},
                            {"buffer": 0, "byteOffset": len(positions), "byteLength": len(indices)}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"},
                          {"bufferView": 1, "componentType": 5125, "count": index_count, "type": "SCALAR"}]}
    return _glb(gltf, positions + indices)


def _binary_stl(facets: int, have: int) -> bytes:
    return b"\0" * 80 + struct.pack("<I", facets) + b"\0" * have


# (name, suffix, content, substrings the message must hold)
CASES = [
    ("stl truncated", ".stl", _binary_stl(100, 700),
     ["expected 5000 bytes of triangles for 100 facets, file has 700"]),
    ("stl too short", ".stl", b"\x00\x01garbage", ["too short", "84-byte header"]),
    ("stl garbage", ".stl", bytes(range(256)) * 3, ["binary STL", "facets"]),
    ("stl word not number", ".stl",
     b"solid t\nfacet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 zero 0\n  vertex 0 1 0\n"
     b" endloop\nendfacet\nendsolid t\n", [":5", "expected a number, found 'zero'"]),
    ("stl two vertices", ".stl",
     b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\nendfacet\nendsolid\n",
     [":2", "facet 0 has 2 vertices"]),
    ("stl short vertex", ".stl", b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0\n",
     [":4", "3 coordinates"]),
    ("stl no facets", ".stl", b"solid but nothing else\n", ["no facets"]),
    ("obj bad index", ".obj", TRIANGLE_OBJ + "f 1 2 7\n", [":4", "face 0 refers to vertex 7", "3 vertices"]),
    ("obj index zero", ".obj", TRIANGLE_OBJ + "\nf 0 1 2\n", [":5", "index 0", "counts vertices from 1"]),
    ("obj negative too far", ".obj", TRIANGLE_OBJ + "f -1 -2 -4\n", [":4", "-4", "only 3 vertices"]),
    ("obj word for coordinate", ".obj", "v 0 0 0\nv 1 x 0\n", [":2", "expected a number, found 'x'"]),
    ("obj float index", ".obj", TRIANGLE_OBJ + "f 1 2 3.5\n", [":4", "whole number", "'3.5'"]),
    ("obj two corners", ".obj", TRIANGLE_OBJ + "f 1 2\n", [":4", "2 corners", "at least 3"]),
    ("obj no vertices", ".obj", "# just a comment\nusemtl x\n", ["no vertices"]),
    ("off not off", ".off", "PLY\n3 1 0\n", [":1", "not an OFF file"]),
    ("off short vertex list", ".off", "OFF\n3 1 0\n0 0 0\n1 0 0\n",
     ["promises 3 vertex lines", "ends after 2"]),
    ("off bad index", ".off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
     [":6", "face 0 refers to vertex 3", "3 vertices"]),
    ("off word coordinate", ".off", "OFF\n# comment\n3 1 0\n0 0 0\n1 0 nan0\n0 1 0\n3 0 1 2\n",
     [":5", "expected a number, found 'nan0'"]),
    ("off short face", ".off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", [":6", "lists 4 corners"]),
    ("off bad counts", ".off", "OFF\nthree 1 0\n", [":2", "expected a whole number, found 'three'"]),
    ("ply not ply", ".ply", "solid\n", [":1", "not a PLY file"]),
    ("ply no end_header", ".ply", "ply\nformat ascii 1.0\nelement vertex 3\n", ["no 'end_header'"]),
    ("ply bad header line", ".ply", "ply\nformat ascii 1.0\nelemnt vertex 3\nend_header\n",
     [":3", "cannot read header line 'elemnt vertex 3'"]),
    ("ply no format", ".ply", "ply\nelement vertex 0\nend_header\n", ["no 'format"]),
    ("ply ascii word", ".ply", PLY_HEAD.format(fmt="ascii") + "0 0 0\n1 0 0\n0 one 0\n3 0 1 2\n",
     [":12", "expected a number, found 'one'"]),
    ("ply ascii bad index", ".ply", PLY_HEAD.format(fmt="ascii") + "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n",
     [":13", "face 0 refers to vertex 9", "3 vertices"]),
    ("ply ascii short body", ".ply", PLY_HEAD.format(fmt="ascii") + "0 0 0\n1 0 0\n",
     ["promises 3 vertex lines", "ends after 2"]),
    ("ply binary truncated", ".ply",
     PLY_HEAD.format(fmt="binary_little_endian").encode() + np.zeros(9, "<f4").tobytes() + b"\x03\0\0",
     ["truncated", "face 0 of 1", "(byte 206)"]),
    ("3mf not zip", ".3mf", b"PK\x03\x04 this is not really a zip", ["not a readable zip archive", "3MF"]),
    ("3mf no model", ".3mf", _zip({"readme.txt": "hello"}), ["no model part '3D/3dmodel.model'"]),
    ("3mf bad xml", ".3mf", _zip({"3D/3dmodel.model": "<model>\n<resources>\n</model>"}),
     ["bad XML", "3D/3dmodel.model, line 3, column"]),
    ("3mf bad index", ".3mf", _zip({"3D/3dmodel.model": _model(VERTS_3MF, '<triangle v1="0" v2="1" v3="3"/>')}),
     ["triangle 0 refers to vertex 3", "3 vertices", "object id=1"]),
    ("3mf word coordinate", ".3mf",
     _zip({"3D/3dmodel.model": _model(VERTS_3MF.replace('y="1"', 'y="one"'), "")}),
     ["expected a number, found 'one'", "vertex 2"]),
    ("3mf missing attribute", ".3mf",
     _zip({"3D/3dmodel.model": _model(VERTS_3MF, '<triangle v1="0" v2="1"/>')}), ["triangle 0 has no v3"]),
    ("glb bad magic", ".glb", b"glTX" + b"\0" * 20, ["bad magic", "b'glTF'", "(byte 0)"]),
    ("glb json text", ".glb", b'{"asset": {"version": "2.0"}}', ["bad magic", ".gltf JSON"]),
    ("glb truncated", ".glb", _glb_triangle()[:-10], ["truncated"]),
    ("glb chunk overrun", ".glb",
     b"glTF" + struct.pack("<II", 2, 40) + struct.pack("<II", 100, 0x4E4F534A) + b"{}" * 10,
     ["runs past the end", "(byte 12)"]),
    ("glb bad json", ".glb", _glb({}).replace(b"{}", b"{]"), ["not valid JSON"]),
    ("glb index out of range", ".glb", _glb_triangle((0, 1, 5)), ["index 5 is out of range", "primitives[0]"]),
    ("glb accessor past view", ".glb", _glb_triangle(index_count=30), ["accessors[1]", "needs bytes"]),
    ("glb missing accessor", ".glb",
     _glb({"asset": {}, "meshes": [{"primitives": [{"attributes": {"POSITION": 4}}]}]}),
     ["refers to accessors[4], but there are 0", "meshes[0].primitives[0].attributes.POSITION"]),
    ("amf bad xml", ".amf", "<amf>\n<object id='0'>\n<mesh>\n</amf>\n", [":4", "bad XML"]),
    ("amf not amf", ".amf", "<model/>", ["not an AMF document"]),
    ("amf zip corrupt", ".amf", b"PK\x03\x04 nothing after", ["not a readable zip archive"]),
    ("amf bad index", ".amf",
     "<amf><object id='3'><mesh><vertices><vertex><coordinates><x>0</x><y>0</y><z>0</z></coordinates></vertex>"
     "</vertices><volume><triangle><v1>0</v1><v2>0</v2><v3>1</v3></triangle></volume></mesh></object></amf>",
     ["triangle 0 refers to vertex 1", "1 vertices", "object id=3"]),
    ("amf word coordinate", ".amf",
     "<amf><object id='3'><mesh><vertices><vertex><coordinates><x>0</x><y>a</y><z>0</z></coordinates></vertex>"
     "</vertices></mesh></object></amf>", ["expected a number, found 'a'", "vertex 0 <y>"]),
]


@pytest.mark.parametrize("name, suffix, content, expected", CASES, ids=[c[0] for c in CASES])
def test_malformed_file_names_file_place_and_problem(tmp_path, name, suffix, content, expected):
    path = tmp_path / f"broken{suffix}"
    path.write_bytes(content.encode() if isinstance(content, str) else content)
    with pytest.raises(FileFormatError) as caught:
        load(path)
    message = str(caught.value)
    assert str(path) in message
    for part in expected:
        assert part in message, f"{part!r} not in {message!r}"


@pytest.mark.parametrize("suffix", READ_SUFFIXES)
@pytest.mark.parametrize("content", [b"", b"  \n\t\n"], ids=["empty", "blank"])
def test_empty_file_is_an_error(tmp_path, suffix, content):
    path = tmp_path / f"empty{suffix}"
    path.write_bytes(content)
    with pytest.raises(FileFormatError, match=r"empty\.\w+: the file is empty"):
        load(path)


def test_missing_file(tmp_path):
    with pytest.raises(FileFormatError, match=r"nothing\.stl: no such file"):
        load(tmp_path / "nothing.stl")


def test_folder_is_not_a_file(tmp_path):
    (tmp_path / "folder.obj").mkdir()
    with pytest.raises(FileFormatError, match="is a folder"):
        load(tmp_path / "folder.obj")


def test_error_carries_its_parts(tmp_path):
    path = tmp_path / "bad.obj"
    path.write_text(TRIANGLE_OBJ + "f 1 2 x\n")
    with pytest.raises(FileFormatError) as caught:
        load(path)
    assert caught.value.path == str(path)
    assert caught.value.line == 4
    assert "'x'" in caught.value.reason


def _samples():
    import manifold3d as m3d

    from solidgen.geom.solid import Solid

    base = Solid(m3d.Manifold.sphere(3, 8) - m3d.Manifold.cube((3, 3, 3)))
    mesh = (base.color((1, 0, 0, 1)) | Solid(m3d.Manifold.cube((2, 2, 2)).translate((2, 0, 0)))).to_mesh()
    return {".stl": stl.encode(mesh), ".stl ascii": stl.encode(mesh, ascii=True), ".obj": obj.encode(mesh),
            ".off": off.encode(mesh), ".ply": ply.encode(mesh), ".3mf": threemf.encode(mesh),
            ".glb": glb.encode(mesh)}


SPLICES = [b"-", b"99999999", b"x", b"\n", b"1e999", b"<", b"\0"]


@pytest.mark.parametrize("kind, data", list(_samples().items()))
def test_damaged_files_give_only_file_format_errors(tmp_path, kind, data):
    """Truncated, overwritten and spliced copies of good files: a mesh or a FileFormatError, nothing else."""
    rng = random.Random(kind)
    path = tmp_path / f"damaged{kind.split()[0]}"
    for _ in range(60):
        damaged = bytearray(data)
        how = rng.randrange(3)
        if how == 0:
            damaged = damaged[:rng.randrange(len(damaged))]
        elif how == 1:
            for _ in range(rng.randrange(1, 6)):
                damaged[rng.randrange(len(damaged))] = rng.randrange(256)
        else:
            at = rng.randrange(len(damaged))
            damaged[at:at + rng.randrange(40)] = rng.choice(SPLICES)
        path.write_bytes(bytes(damaged))
        try:
            load(path)
        except FileFormatError as e:
            assert str(path) in str(e)
