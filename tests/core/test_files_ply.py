"""PLY, ASCII and binary of both byte orders, with the extra properties and
elements real exporters add."""

import struct

import pytest

import durer_core as dc

from ..scenes import MODELS
from .files_helpers import error_as, load_as

VERTS = [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1), (0.5, 0.5, 2)]
FACES = [(0, 1, 2, 3), (0, 1, 4), (1, 2, 4)]           # a quad and two triangles


HEADER = """ply
format {fmt} 1.0
comment made by a test
obj_info generated
element vertex {nv}
property float nx
property double x
property float y
property float z
property uchar red
property list uchar float uv
element material 1
property int id
property list ushort uchar tags
element face {nf}
property list uchar int vertex_indices
property uint flags
element edge 2
property int vertex1
property short weight
property int vertex2
end_header
"""


def ascii_ply(verts=VERTS, faces=FACES, nv=None, nf=None):
    head = HEADER.format(fmt="ascii", nv=len(verts) if nv is None else nv,
                         nf=len(faces) if nf is None else nf)
    rows = [f"nan {x} {y} {z} 255 2 0.5 0.25" for x, y, z in verts]
    rows += ["7 3 1 2 3"]
    rows += [f"{len(f)} " + " ".join(map(str, f)) + " 4294967295" for f in faces]
    rows += ["3 -1 4", "0 7 2"]
    return head + "\n".join(rows) + "\n"


def binary_ply(endian, faces=FACES, truncate=0):
    e = "<" if endian == "little" else ">"
    out = HEADER.format(fmt=f"binary_{endian}_endian", nv=len(VERTS), nf=len(faces)).encode()
    for x, y, z in VERTS:
        out += struct.pack(e + "fdffBBff", float("nan"), x, y, z, 255, 2, 0.5, 0.25)
    out += struct.pack(e + "iHBBB", 7, 3, 1, 2, 3)
    for f in faces:
        out += struct.pack(e + f"B{len(f)}iI", len(f), *f, 4294967295)
    out += struct.pack(e + "ihi", 3, -1, 4) + struct.pack(e + "ihi", 0, 7, 2)
    return out[:len(out) - truncate] if truncate else out


EXPECTED_EDGES = [[0, 1], [1, 2], [2, 3], [3, 0], [1, 4], [4, 0], [2, 4], [3, 4], [0, 2]]


def check(m, faces=FACES):
    assert m.vertices.tolist() == [list(map(float, v)) for v in VERTS]
    assert [f.tolist() for f in m.faces] == [list(f) for f in faces]


def load(tmp_path, data, name="m.ply"):
    return load_as(tmp_path, data, name)


def error(tmp_path, data):
    return error_as(tmp_path, data, "m.ply")


def test_ascii_with_extra_properties_and_elements(tmp_path):
    m = load(tmp_path, ascii_ply())
    check(m)
    assert m.edges.tolist() == EXPECTED_EDGES


@pytest.mark.parametrize("endian", ["little", "big"])
def test_binary_mixed_polygons_both_byte_orders(tmp_path, endian):
    m = load(tmp_path, binary_ply(endian))
    check(m)
    assert m.edges.tolist() == EXPECTED_EDGES


@pytest.mark.parametrize("endian", ["little", "big"])
def test_binary_all_triangles_both_byte_orders(tmp_path, endian):
    tris = [(0, 1, 4), (1, 2, 4), (2, 3, 4)]
    check(load(tmp_path, binary_ply(endian, faces=tris)), faces=tris)


def test_vertex_index_name_and_crlf_header(tmp_path):
    text = ("ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\n"
            "property float z\r\nelement face 1\r\nproperty list uint8 int32 vertex_index\r\n"
            "end_header\r\n0 0 1\r\n1 0 1\r\n0 1 1\r\n3 0 1 2\r\n")
    m = load(tmp_path, text)
    assert [f.tolist() for f in m.faces] == [[0, 1, 2]]


def test_vertices_only(tmp_path):
    text = ("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
            "property float z\nend_header\n0 0 1\n1 1 1\n")
    assert load(tmp_path, text).edges.shape == (0, 2)


def test_shipped_house():
    m = dc.load_model(MODELS / "house.ply")
    assert (len(m.vertices), len(m.edges), len(m.faces)) == (9, 16, 9)


# -- errors -------------------------------------------------------------------------
def test_not_a_ply_file(tmp_path):
    assert error(tmp_path, "plx\n").line == 1


def test_no_end_header(tmp_path):
    e = error(tmp_path, "ply\nformat ascii 1.0\nelement vertex 1\n")
    assert e.line is None and "end_header" in e.reason


def test_bad_property_type_names_its_line(tmp_path):
    e = error(tmp_path, ascii_ply().replace("property float y", "property real y"))
    assert e.line == 8 and "bad property line" in e.reason


def test_missing_coordinate_property(tmp_path):
    e = error(tmp_path, ascii_ply().replace("property float z\n", "property float w\n"))
    assert (e.line, e.reason) == (5, "the vertex element has no scalar 'z' property (expected x, y and z)")


def test_huge_element_count_fails_at_once(tmp_path):
    e = error(tmp_path, ascii_ply(nv=100000000000000))
    assert e.line == 5 and "claims more rows than the file can hold" in e.reason
    data = binary_ply("little").replace(b"element vertex 5", b"element vertex 99999999999")
    e = error(tmp_path, data)
    assert e.line == 5 and "bytes after the header" in e.reason


@pytest.mark.parametrize("endian", ["little", "big"])
def test_truncated_binary(tmp_path, endian):
    e = error(tmp_path, binary_ply(endian, truncate=12))
    assert e.line is None and "the file ends inside" in e.reason


def test_binary_face_naming_a_missing_vertex(tmp_path):
    e = error(tmp_path, binary_ply("little", faces=[(0, 1, 2, 3), (0, 1, 5), (1, 2, 4)]))
    assert e.line is None
    assert e.reason == ("face 1 names vertex 5, but the vertex element has 5 vertices (0\u20134) "
                        "(in the binary face data)")


def test_binary_non_finite_coordinate(tmp_path):
    data = binary_ply("big")
    bad = struct.pack(">d", 1.0)
    i = data.index(bad)                      # vertex 1's x (a double)
    e = error(tmp_path, data[:i] + struct.pack(">d", float("inf")) + data[i + 8:])
    assert e.line is None and "vertex 1 has the coordinates (inf, 0.0, 1.0)" in e.reason


def test_ascii_face_naming_a_missing_vertex(tmp_path):
    e = error(tmp_path, ascii_ply(faces=[(0, 1, 2, 3), (0, 1, 9)]))
    assert e.line == 30
    assert e.reason == "face 1 names vertex 9, but the vertex element has 5 vertices (0\u20134)"


def test_ascii_short_rows(tmp_path):
    e = error(tmp_path, ascii_ply().replace("nan 1 1 1 255 2 0.5 0.25", "nan 1 1 1 255"))
    assert (e.line, e.reason) == (25, "vertex 2 ends after 5 values, before its property 'uv' "
                                      "(expected a value for each of its 6 properties)")
    e = error(tmp_path, ascii_ply().replace("nan 1 1 1 255 2 0.5 0.25", "nan 1 1 1 255 2 0.5"))
    assert (e.line, e.reason) == (25, "vertex 2 says its list has 2 items but only 1 follow (expected 2)")


def test_ascii_bad_coordinate_but_odd_ignored_values_are_fine(tmp_path):
    e = error(tmp_path, ascii_ply().replace("nan 1 0 1 ", "nan 1 zero 1 "))
    assert e.line == 24 and e.reason.startswith("vertex 1: y 'zero' is not a number")


def test_ascii_too_few_rows(tmp_path):
    text = ascii_ply().rsplit("3 -1 4", 1)[0] + "\n\n"
    e = error(tmp_path, text)
    assert (e.line, e.reason) == (text.count("\n"), "the file ends after 0 of the 2 edge rows "
                                                    "(expected one line for each)")


def test_ascii_face_count_too_large_reads_the_next_element_as_a_face(tmp_path):
    e = error(tmp_path, ascii_ply(nf=4))
    assert (e.line, e.reason) == (32, "face 3 says its list has 3 items but only 2 follow (expected 3)")


def test_header_error_at_an_end_header_that_ends_the_file(tmp_path):
    e = error(tmp_path, "ply\nelement vertex 1\nproperty float x\nend_header")
    assert (e.line, e.reason) == (4, "the header has no 'format' line")


def test_ascii_huge_index_is_reported_as_written(tmp_path):
    e = error(tmp_path, ascii_ply(faces=[(0, 1, 2, 3), (0, 1, 99999999999999999999999)]))
    assert (e.line, e.reason) == (30, "face 1 names vertex 99999999999999999999999, but the vertex "
                                      "element has 5 vertices (0\u20134)")
