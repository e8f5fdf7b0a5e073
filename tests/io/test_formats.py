"""Every mesh format round-trips a real solid; colours survive where the format holds them;
trimesh reads what we write and we read what trimesh writes; 2D exports are well formed."""

import io
import json
import struct
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from solidgen.errors import InvalidArgument
from solidgen.geom.mesh import Mesh
from solidgen.geom.solid import Solid
from solidgen.io import MESH_SUFFIXES, READ_SUFFIXES, SHAPE_SUFFIXES, glb, load, save, stl

FLOAT32 = {".stl", ".glb"}
WRITERS = [(".stl", {}), (".stl", {"ascii": True}), (".obj", {}), (".off", {}), (".ply", {}),
           (".3mf", {}), (".glb", {})]


def rel(suffix: str, options: dict) -> float:
    return 1e-5 if suffix in FLOAT32 and not options.get("ascii") else 1e-6


def color_areas(mesh: Mesh) -> dict[tuple, float]:
    """Surface area per distinct colour (in 0-255 steps), independent of face order."""
    t = mesh.triangles()
    areas = 0.5 * np.linalg.norm(np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]), axis=1)
    keys = [tuple(c) for c in np.round(mesh.face_colors * 255).astype(int).tolist()]
    result: dict[tuple, float] = {}
    for key, area in zip(keys, areas):
        result[key] = result.get(key, 0.0) + float(area)
    return result


# -- round trips ------------------------------------------------------------------------

@pytest.mark.parametrize("suffix, options", WRITERS)
def test_round_trip_keeps_volume_faces_and_topology(tmp_path, solid, suffix, options):
    path = tmp_path / f"model{suffix}"
    save(solid, path, **options)
    mesh = load(path)
    assert mesh.volume() == pytest.approx(solid.volume(), rel=rel(suffix, options))
    assert mesh.n_faces == solid.n_triangles
    welded = mesh.merged()
    assert welded.is_watertight()
    assert welded.genus() == solid.genus() == 0
    np.testing.assert_allclose(np.concatenate(mesh.bounds()), np.concatenate(solid.bounds()), atol=1e-5)


@pytest.mark.parametrize("suffix, options", WRITERS)
def test_round_trip_keeps_genus_one(tmp_path, torus, suffix, options):
    path = tmp_path / f"torus{suffix}"
    save(torus, path, **options)
    back = load(path).to_solid()
    assert back.genus() == 1
    assert back.volume() == pytest.approx(torus.volume(), rel=rel(suffix, options))


@pytest.mark.parametrize("suffix", [".3mf", ".glb", ".ply", ".off", ".obj"])
def test_colours_round_trip(tmp_path, colored, suffix):
    path = tmp_path / f"colored{suffix}"
    save(colored, path)
    mesh = load(path)
    want = color_areas(colored.to_mesh())
    got = color_areas(mesh)
    assert set(got) == set(want) == {(255, 0, 0, 255), (0, 0, 255, 255)}
    for key in want:
        assert got[key] == pytest.approx(want[key], rel=1e-5)
    assert mesh.to_solid().volume() == pytest.approx(colored.volume(), rel=1e-5)


def test_half_transparent_colour_round_trips_in_3mf_glb_and_ply(tmp_path, solid):
    glassy = solid.color((0.2, 0.4, 0.6, 0.5))
    for suffix in (".3mf", ".glb", ".ply"):
        save(glassy, tmp_path / f"glassy{suffix}")
        colors = load(tmp_path / f"glassy{suffix}").face_colors
        np.testing.assert_allclose(colors, np.tile([0.2, 0.4, 0.6, 0.5], (len(colors), 1)), atol=1 / 255)


def test_uncoloured_stays_uncoloured(tmp_path, solid):
    for suffix in MESH_SUFFIXES:
        save(solid, tmp_path / f"plain{suffix}")
        assert load(tmp_path / f"plain{suffix}").face_colors is None, suffix


def test_suffix_is_case_insensitive(tmp_path, solid):
    save(solid, tmp_path / "MODEL.STL")
    assert load(tmp_path / "MODEL.STL").volume() == pytest.approx(solid.volume(), rel=1e-5)


def test_mesh_and_solid_both_save(tmp_path, solid):
    save(solid.to_mesh(), tmp_path / "mesh.ply")
    save(solid, tmp_path / "solid.ply")
    assert (tmp_path / "mesh.ply").read_bytes() == (tmp_path / "solid.ply").read_bytes()


def test_suffix_constants():
    assert set(MESH_SUFFIXES) == {".stl", ".obj", ".off", ".ply", ".3mf", ".glb"}
    assert set(SHAPE_SUFFIXES) == {".svg", ".dxf"}
    assert set(READ_SUFFIXES) == set(MESH_SUFFIXES) | {".amf"}


def test_empty_mesh_round_trips(tmp_path):
    for suffix in (".stl", ".ply", ".off", ".3mf", ".glb"):
        save(Mesh.empty(), tmp_path / f"empty{suffix}")
        assert load(tmp_path / f"empty{suffix}").is_empty(), suffix


# -- STL ------------------------------------------------------------------------------------

def test_binary_stl_whose_header_starts_with_solid(tmp_path, solid):
    data = stl.encode(solid.to_mesh())
    tricky = b"solid this header lies about being ASCII".ljust(80) + data[80:]
    (tmp_path / "tricky.stl").write_bytes(tricky)
    mesh = load(tmp_path / "tricky.stl")
    assert mesh.n_faces == solid.n_triangles
    assert mesh.volume() == pytest.approx(solid.volume(), rel=1e-5)


def test_stl_ascii_is_text_and_binary_is_sized(solid):
    mesh = solid.to_mesh()
    text = stl.encode(mesh, ascii=True).decode("ascii")
    assert text.startswith("solid solidgen\n") and text.rstrip().endswith("endsolid solidgen")
    assert text.count("facet normal") == mesh.n_faces
    assert len(stl.encode(mesh)) == 84 + 50 * mesh.n_faces


def test_ascii_stl_with_several_solids_and_crlf(tmp_path):
    facet = ("facet normal 0 0 1\r\n outer loop\r\n  vertex 0 0 0\r\n  vertex 1 0 0\r\n"
             "  vertex 0 1 0\r\n endloop\r\nendfacet\r\n")
    text = f"solid a\r\n{facet}endsolid a\r\nsolid b\r\n{facet}{facet}endsolid b\r\n"
    (tmp_path / "two.stl").write_bytes(text.encode())
    mesh = load(tmp_path / "two.stl")
    assert mesh.n_faces == 3
    assert mesh.area() == pytest.approx(1.5)


# -- OBJ and OFF text details -------------------------------------------------------------

CUBE_QUADS = [(1, 2, 3, 4), (5, 8, 7, 6), (1, 5, 6, 2), (2, 6, 7, 3), (3, 7, 8, 4), (5, 1, 4, 8)]
CUBE_CORNERS = [(0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0), (0, 0, 1), (0, 1, 1), (1, 1, 1), (1, 0, 1)]


def test_obj_quads_negative_indices_and_slashes(tmp_path):
    lines = ["# a unit cube, faces in three index styles", "o cube"]
    lines += [f"v {x} {y} {z}" for x, y, z in CUBE_CORNERS]
    lines += ["vt 0 0", "vn 0 0 1"]
    styles = [lambda i: f"{i}", lambda i: f"{i}/1", lambda i: f"{i}/1/1", lambda i: f"{i}//1",
              lambda i: f"{i - 9}", lambda i: f"{i - 9}/1/1"]
    for quad, style in zip(CUBE_QUADS, styles):
        lines.append("f " + " ".join(style(i) for i in quad))
    (tmp_path / "cube.obj").write_text("\n".join(lines) + "\n")
    mesh = load(tmp_path / "cube.obj")
    assert mesh.n_faces == 12
    assert mesh.is_watertight()
    assert mesh.volume() == pytest.approx(1.0)


def test_obj_negative_index_counts_from_the_line_not_the_file(tmp_path):
    text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 9 9 9\nv 8 8 8\n"
    (tmp_path / "relative.obj").write_text(text)
    mesh = load(tmp_path / "relative.obj")
    np.testing.assert_array_equal(mesh.faces, [[0, 1, 2]])


def test_off_comments_polygons_and_float_colours(tmp_path):
    lines = ["OFF # header comment", "# a cube of quads", "8 6 12"]
    lines += [f"{x} {y} {z}" for x, y, z in CUBE_CORNERS]
    for k, quad in enumerate(CUBE_QUADS):
        color = " 1.0 0.5 0.0 1.0" if k == 0 else ""
        lines.append("4 " + " ".join(str(i - 1) for i in quad) + color)
    (tmp_path / "cube.off").write_text("\n\n".join(lines) + "\n")
    mesh = load(tmp_path / "cube.off")
    assert mesh.n_faces == 12 and mesh.is_watertight()
    assert mesh.volume() == pytest.approx(1.0)
    np.testing.assert_allclose(mesh.face_colors[:2], [[1, 0.5, 0, 1]] * 2)
    np.testing.assert_allclose(mesh.face_colors[2:], 1.0)


def test_off_integer_colours_and_counts_on_the_keyword_line(tmp_path):
    text = "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 255 0 0\n"
    (tmp_path / "tri.off").write_text(text)
    np.testing.assert_allclose(load(tmp_path / "tri.off").face_colors, [[1, 0, 0, 1]])


def test_coff_vertex_colours_become_face_colours(tmp_path):
    text = "COFF\n3 1 0\n0 0 0 255 0 0 255\n1 0 0 255 0 0 255\n0 1 0 255 0 0 255\n3 0 1 2\n"
    (tmp_path / "tri.off").write_text(text)
    np.testing.assert_allclose(load(tmp_path / "tri.off").face_colors, [[1, 0, 0, 1]])


# -- PLY variants ---------------------------------------------------------------------------

def _ply_cube(fmt: str, order: str = "<") -> bytes:
    header = (f"ply\nformat {fmt} 1.0\ncomment a cube of quads, one face coloured\n"
              "element vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
              "element face 6\nproperty list uchar int vertex_indices\n"
              "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n")
    colors = [(255, 0, 0)] + [(255, 255, 255)] * 5
    if fmt == "ascii":
        body = "".join(f"{x} {y} {z}\n" for x, y, z in CUBE_CORNERS)
        body += "".join(f"4 {' '.join(str(i - 1) for i in q)} {r} {g} {b}\n"
                        for q, (r, g, b) in zip(CUBE_QUADS, colors))
        return (header + body).encode()
    body = np.array(CUBE_CORNERS, dtype=order + "f4").tobytes()
    for q, c in zip(CUBE_QUADS, colors):
        body += struct.pack(f"{order}B4i3B", 4, *(i - 1 for i in q), *c)
    return header.encode() + body


@pytest.mark.parametrize("fmt, order", [("ascii", "<"), ("binary_little_endian", "<"),
                                        ("binary_big_endian", ">")])
def test_ply_encodings_with_quads_and_face_colours(tmp_path, fmt, order):
    (tmp_path / "cube.ply").write_bytes(_ply_cube(fmt, order))
    mesh = load(tmp_path / "cube.ply")
    assert mesh.n_faces == 12 and mesh.is_watertight()
    assert mesh.volume() == pytest.approx(1.0)
    np.testing.assert_allclose(mesh.face_colors[:2], [[1, 0, 0, 1]] * 2)


def test_ply_mixed_polygon_sizes_read_row_by_row(tmp_path):
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty double x\nproperty double y\n"
              "property double z\nelement face 2\nproperty list uchar uint vertex_indices\nend_header\n")
    points = np.array([(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (2, 0, 0)], "<f8").tobytes()
    faces = struct.pack("<B4I", 4, 0, 1, 2, 3) + struct.pack("<B3I", 3, 1, 4, 2)
    (tmp_path / "mixed.ply").write_bytes(header.encode() + points + faces)
    mesh = load(tmp_path / "mixed.ply")
    assert mesh.n_faces == 3
    assert mesh.area() == pytest.approx(1.5)


# -- GLB, 3MF and AMF structure ---------------------------------------------------------------

def _glb_json(data: bytes) -> dict:
    length, _ = struct.unpack_from("<II", data, 12)
    return json.loads(data[20:20 + length])


def test_glb_is_y_up_with_one_primitive_per_colour(colored):
    data = glb.encode(colored.to_mesh())
    gltf = _glb_json(data)
    assert len(gltf["meshes"][0]["primitives"]) == 2
    factors = sorted(m["pbrMetallicRoughness"]["baseColorFactor"] for m in gltf["materials"])
    assert factors == [[0, 0, 1, 1], [1, 0, 0, 1]]
    (x0, y0, z0), (x1, y1, z1) = colored.bounds()
    position = gltf["accessors"][0]
    np.testing.assert_allclose(position["min"], [x0, z0, -y1], atol=1e-6)
    np.testing.assert_allclose(position["max"], [x1, z1, -y0], atol=1e-6)


def test_glb_node_transforms_apply(tmp_path, solid):
    data = glb.encode(solid.to_mesh())
    gltf = _glb_json(data)
    gltf["nodes"] = [{"children": [1], "translation": [0, 0, 0]}, {"mesh": 0, "translation": [5, 0, 0],
                                                                   "scale": [2, 2, 2]}]
    gltf["scenes"] = [{"nodes": [0]}]
    text = json.dumps(gltf).encode()
    text += b" " * (-len(text) % 4)
    json_len = struct.unpack_from("<I", data, 12)[0]
    rest = data[20 + json_len:]
    chunks = struct.pack("<II", len(text), 0x4E4F534A) + text + rest
    (tmp_path / "moved.glb").write_bytes(struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks)
    mesh = load(tmp_path / "moved.glb")
    assert mesh.volume() == pytest.approx(8 * solid.volume(), rel=1e-5)
    assert mesh.bounds()[1][0] == pytest.approx(25.0)


def _zip(files: dict[str, str]) -> bytes:
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as z:
        for name, text in files.items():
            z.writestr(name, text)
    return buffer.getvalue()


TETRA_VERTICES = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)]
TETRA_FACES = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]


def _threemf_model(extra_triangle_attributes: str = "") -> str:
    vertices = "".join(f'<vertex x="{x}" y="{y}" z="{z}"/>' for x, y, z in TETRA_VERTICES)
    triangles = "".join(f'<triangle v1="{a}" v2="{b}" v3="{c}"{extra_triangle_attributes if k == 3 else ""}/>'
                        for k, (a, b, c) in enumerate(TETRA_FACES))
    return f"""<?xml version="1.0"?>
<model unit="centimeter" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02"
       xmlns:m="http://schemas.microsoft.com/3dmanufacturing/material/2015/02">
 <resources>
  <m:colorgroup id="5"><m:color color="#00FF00"/><m:color color="#0000FF80"/></m:colorgroup>
  <object id="1" type="model" pid="5" pindex="0"><mesh><vertices>{vertices}</vertices>
   <triangles>{triangles}</triangles></mesh></object>
  <object id="2" type="model"><components>
   <component objectid="1" transform="1 0 0 0 1 0 0 0 1 10 0 0"/>
   <component objectid="1" transform="2 0 0 0 2 0 0 0 2 0 0 0"/></components></object>
 </resources>
 <build><item objectid="2" transform="1 0 0 0 1 0 0 0 1 0 0 5"/></build>
</model>"""


def test_3mf_components_transforms_units_and_colorgroups(tmp_path):
    data = _zip({"3D/3dmodel.model": _threemf_model(' p1="1"')})
    (tmp_path / "parts.3mf").write_bytes(data)
    mesh = load(tmp_path / "parts.3mf")
    tetra = 1 / 6 * 1000  # centimetres to millimetres: 10^3 per unit volume
    assert mesh.volume() == pytest.approx(tetra * (1 + 8))
    assert mesh.bounds()[0][2] == pytest.approx(50.0)
    green, blue = (0, 255, 0, 255), (0, 0, 255, 128)
    colors = [tuple(c) for c in np.round(mesh.face_colors * 255).astype(int).tolist()]
    assert colors == [green, green, green, blue] * 2


def _amf(unit: str = "millimeter") -> str:
    vertices = "".join(f"<vertex><coordinates><x>{x}</x><y>{y}</y><z>{z}</z></coordinates></vertex>"
                       for x, y, z in TETRA_VERTICES)
    triangles = "".join(f"<triangle><v1>{a}</v1><v2>{b}</v2><v3>{c}</v3></triangle>"
                        for a, b, c in TETRA_FACES[:3])
    red = "<color><r>1</r><g>0</g><b>0</b><a>0.5</a></color>"
    last = f"<triangle>{red}<v1>1</v1><v2>2</v2><v3>3</v3></triangle>"
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<amf unit="{unit}"><material id="7"><color><r>0</r><g>1</g><b>0</b></color></material>
<object id="0"><color><r>0</r><g>0</g><b>1</b></color><mesh><vertices>{vertices}</vertices>
<volume materialid="7">{triangles}{last}</volume></mesh></object></amf>"""


@pytest.mark.parametrize("compressed", [False, True])
def test_amf_reads_plain_and_zipped_with_colours(tmp_path, compressed):
    text = _amf()
    data = _zip({"model.amf": text}) if compressed else text.encode()
    (tmp_path / "tetra.amf").write_bytes(data)
    mesh = load(tmp_path / "tetra.amf")
    assert mesh.is_watertight()
    assert mesh.volume() == pytest.approx(1 / 6)
    np.testing.assert_allclose(mesh.face_colors, [[0, 1, 0, 1]] * 3 + [[1, 0, 0, 0.5]])


def test_amf_units_become_millimetres(tmp_path):
    (tmp_path / "inch.amf").write_text(_amf("inch"))
    assert load(tmp_path / "inch.amf").volume() == pytest.approx(25.4 ** 3 / 6)


# -- interoperability with trimesh --------------------------------------------------------------

@pytest.mark.parametrize("suffix, options", WRITERS)
def test_trimesh_reads_what_we_write(tmp_path, solid, suffix, options):
    trimesh = pytest.importorskip("trimesh")
    if suffix == ".3mf":
        pytest.importorskip("lxml", reason="trimesh reads 3MF only with lxml")
    path = tmp_path / f"model{suffix}"
    save(solid, path, **options)
    loaded = trimesh.load(str(path), force="mesh", process=False)
    assert abs(loaded.volume) == pytest.approx(solid.volume(), rel=rel(suffix, options))
    assert len(loaded.faces) == solid.n_triangles


@pytest.mark.parametrize("file_type", ["stl", "stl_ascii", "obj", "off", "ply", "glb"])
def test_we_read_what_trimesh_writes(tmp_path, colored, file_type):
    trimesh = pytest.importorskip("trimesh")
    suffix = "." + file_type.split("_")[0]
    path = tmp_path / f"from_trimesh{suffix}"
    exported = trimesh.Scene(colored.to_trimesh()) if file_type == "glb" else colored.to_trimesh()
    data = exported.export(file_type=file_type)
    path.write_bytes(data.encode() if isinstance(data, str) else data)
    mesh = load(path)
    assert mesh.volume() == pytest.approx(colored.volume(), rel=1e-5)
    assert mesh.merged(1e-6).is_watertight()
    if file_type == "ply":
        assert color_areas(mesh).keys() == {(255, 0, 0, 255), (0, 0, 255, 255)}


# -- 2D exports -------------------------------------------------------------------------------

def test_svg_is_one_even_odd_path_upright_in_mm(tmp_path, shape):
    save(shape, tmp_path / "shape.svg")
    root = ET.parse(tmp_path / "shape.svg").getroot()
    ns = {"svg": "http://www.w3.org/2000/svg"}
    paths = root.findall("svg:path", ns)
    assert len(paths) == 1
    d = paths[0].get("d")
    assert d.count("M") == len(shape.polygons()) == 3
    assert d.count("Z") == 3
    assert paths[0].get("fill-rule") == "evenodd"
    (x0, y0), (x1, y1) = shape.bounds()
    assert [float(v) for v in root.get("viewBox").split()] == pytest.approx([x0, -y1, x1 - x0, y1 - y0])
    assert root.get("width") == f"{x1 - x0:g}mm" and root.get("height") == f"{y1 - y0:g}mm"
    # y is flipped: the small square at y in [0, 3] appears at y in [-3, 0].
    small = [s for s in d.split("M")[1:] if s.strip().startswith("30,") or " 30," in s][0]
    ys = [float(p.split(",")[1]) for p in small.replace("L", " ").replace("Z", " ").split()]
    assert min(ys) == pytest.approx(-3) and max(ys) == pytest.approx(0)


def test_dxf_has_one_line_per_edge_as_openscad_writes(tmp_path, shape):
    save(shape, tmp_path / "shape.dxf")
    lines = (tmp_path / "shape.dxf").read_text().split("\n")
    pairs = list(zip(lines[0::2], lines[1::2]))
    kinds = [value for code, value in pairs if code.strip() == "0"]
    assert kinds.count("LINE") == sum(len(p) for p in shape.polygons())
    assert ("  2", "ENTITIES") in pairs and kinds[-1] == "EOF"
    # Each outline's edges chain end to start, so the outline closes.
    xy = np.array([[float(v) for code, v in pairs if code.strip() in ("10", "20", "11", "21")]]).reshape(-1, 4)
    first = len(shape.polygons()[0])
    assert xy[first - 1, 2:] == pytest.approx(xy[0, :2])


def test_trimesh_reads_our_dxf(tmp_path, shape):
    trimesh = pytest.importorskip("trimesh")
    save(shape, tmp_path / "shape.dxf")
    path = trimesh.load_path(str(tmp_path / "shape.dxf"))
    assert len(path.paths) == 3  # the LINEs chain into the three closed outlines
    np.testing.assert_allclose(path.bounds, np.array(shape.bounds()), atol=1e-9)


# -- dispatch errors ----------------------------------------------------------------------------

def test_shape_to_mesh_format_says_extrude(tmp_path, shape):
    with pytest.raises(InvalidArgument, match="extrude"):
        save(shape, tmp_path / "flat.stl")


def test_solid_to_2d_format_says_projection(tmp_path, solid):
    with pytest.raises(InvalidArgument, match="projection"):
        save(solid, tmp_path / "solid.svg")


def test_unknown_suffix_lists_the_supported_ones(tmp_path, solid):
    with pytest.raises(InvalidArgument, match=r"\.xyz.*\.stl.*\.dxf"):
        save(solid, tmp_path / "solid.xyz")
    with pytest.raises(InvalidArgument, match=r"\.amf"):
        load(tmp_path / "solid.xyz")


def test_amf_is_read_only(tmp_path, solid):
    with pytest.raises(InvalidArgument, match="read but not written"):
        save(solid, tmp_path / "solid.amf")


def test_unknown_option_names_the_known_ones(tmp_path, solid):
    with pytest.raises(InvalidArgument, match="ascii"):
        save(solid, tmp_path / "solid.stl", binary=True)
    with pytest.raises(InvalidArgument, match="no options"):
        save(solid, tmp_path / "solid.obj", ascii=True)


def test_save_rejects_other_objects(tmp_path):
    with pytest.raises(InvalidArgument, match="Mesh, Solid or Shape"):
        save([1, 2, 3], tmp_path / "list.stl")


def test_solid_from_loaded_mesh(tmp_path, solid):
    save(solid, tmp_path / "again.3mf")
    assert isinstance(load(tmp_path / "again.3mf").to_solid(), Solid)


def test_3mf_bare_model_part_reads(tmp_path):
    """A .3mf holding only the model XML (no zip), as OpenSCAD's regression data keeps it."""
    from solidgen.geom.primitives import cube
    from solidgen.io import load, save

    packed = tmp_path / "box.3mf"
    save(cube([1, 2, 3]), packed)
    with zipfile.ZipFile(packed) as z:
        xml = z.read("3D/3dmodel.model")
    bare = tmp_path / "bare.3mf"
    bare.write_bytes(xml)
    assert load(bare).merged().volume() == pytest.approx(6)
