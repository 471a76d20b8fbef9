"""OFF and its variants as MeshLab, Geomview and CAD exporters write them."""

import pytest

import durer_core as dc

from ..scenes import MODELS
from .files_helpers import error_as, load_as

VERTS = ["0 0 1", "1 0 1", "1 1 1", "0 1 1"]


def off(header, verts, faces, counts="4 2 0"):
    return "\n".join([header, counts] + verts + faces) + "\n"


def load(tmp_path, data, name="m.off"):
    return load_as(tmp_path, data, name)


def error(tmp_path, data):
    return error_as(tmp_path, data, "m.off")


def test_plain_off_with_counts_on_their_own_line(tmp_path):
    m = load(tmp_path, off("OFF", VERTS, ["3 0 1 2", "3 0 2 3"]))
    assert m.vertices.tolist() == [[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]
    assert [f.tolist() for f in m.faces] == [[0, 1, 2], [0, 2, 3]]
    assert m.edges.tolist() == [[0, 1], [1, 2], [2, 0], [2, 3], [3, 0]]


def test_counts_on_the_header_line_and_comments(tmp_path):
    m = load(tmp_path, "OFF 4 1 4   # a square\n# vertices\n" + "\n".join(VERTS) + "\n4 0 1 2 3\n")
    assert [f.tolist() for f in m.faces] == [[0, 1, 2, 3]]
    assert len(m.edges) == 4


@pytest.mark.parametrize("header, extra", [
    ("COFF", " 255 0 0 255"), ("COFF", " 0.5 0.5 0.5"), ("NOFF", " 0 0 1"),
    ("STOFF", " 0.25 0.75"), ("CNOFF", " 0 0 1 1 0 0 1"), ("STCNOFF", " 0 0 -1 nan 0 0 1 0.5 0.5"),
])
def test_variants_with_extra_per_vertex_values(tmp_path, header, extra):
    m = load(tmp_path, off(header, [v + extra for v in VERTS], ["3 0 1 2", "3 0 2 3"]))
    assert m.vertices.tolist() == [[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]


def test_polygon_faces_of_any_size_with_face_colours(tmp_path):
    verts = ["0 0 1", "1 0 1", "1.5 1 1", "0.5 1.7 1", "-0.5 1 1", "0 0 3"]
    m = load(tmp_path, off("OFF", verts, ["5 0 1 2 3 4 1.0 0.0 0.0", "3 0 1 5 255 0 0 255"],
                           counts="6 2 0"))
    assert [f.tolist() for f in m.faces] == [[0, 1, 2, 3, 4], [0, 1, 5]]
    assert len(m.edges) == 7


def test_blank_lines_and_crlf(tmp_path):
    m = load(tmp_path, b"\xef\xbb\xbfOFF\r\n\r\n4 1 0\r\n" + b"\r\n\r\n".join(v.encode() for v in VERTS)
             + b"\r\n\t4 0 1 2 3\r\n\r\n")
    assert len(m.faces) == 1


def test_vertices_only(tmp_path):
    m = load(tmp_path, off("OFF", VERTS, [], counts="4 0 0"))
    assert m.edges.shape == (0, 2)


def test_shipped_icosahedron():
    m = dc.load_model(MODELS / "icosahedron.off")
    assert (len(m.vertices), len(m.edges), len(m.faces)) == (12, 30, 20)


# -- errors ----------------------------------------------------------------------------
def test_bad_header(tmp_path):
    e = error(tmp_path, "# x\nOFX\n4 2 0\n")
    assert (e.line, e.reason) == (2, "'OFX' is not an OFF header (expected OFF, COFF, NOFF, STOFF, ...)")


def test_4d_and_binary_are_refused_clearly(tmp_path):
    assert "4-D" in error(tmp_path, "4OFF\n1 0 0\n0 0 1 1\n").reason
    assert "binary OFF" in error(tmp_path, "OFF BINARY\n").reason


def test_bad_counts(tmp_path):
    e = error(tmp_path, "OFF\nfour 2 0\n")
    assert e.line == 2 and "are not 'vertices faces edges'" in e.reason


def test_counts_that_claim_more_than_the_file_holds(tmp_path):
    e = error(tmp_path, off("OFF", VERTS, ["3 0 1 2"], counts="100000000000000 1 0"))
    assert e.line == 2
    assert e.reason == ("the counts claim 100000000000000 vertices and 1 face, but only 5 lines "
                        "follow (expected one line for each)")


def test_fewer_rows_than_the_counts(tmp_path):
    e = error(tmp_path, "OFF\n4 2 0\n" + "\n".join(VERTS) + "\n\n\n3 0 1 2\n\n")
    assert (e.line, e.reason) == (10, "the file ends after 1 of the 2 faces announced on line 2")


def test_more_rows_than_the_counts(tmp_path):
    e = error(tmp_path, off("OFF", VERTS, ["3 0 1 2", "3 0 2 3", "3 1 2 3"]))
    assert e.line == 9 and "after the last of the 2 faces" in e.reason


def test_short_face_row(tmp_path):
    e = error(tmp_path, off("OFF", VERTS, ["3 0 1 2", "4 0 2 3"]))
    assert (e.line, e.reason) == (8, "face 1 says 4 vertices but lists 3 (expected 4 indices)")


def test_face_with_fewer_than_three_vertices(tmp_path):
    e = error(tmp_path, off("OFF", VERTS, ["3 0 1 2", "2 0 2"]))
    assert e.line == 8 and "expected its number of vertices, 3 or more" in e.reason


def test_face_index_out_of_range(tmp_path):
    e = error(tmp_path, off("OFF", VERTS, ["3 0 1 2", "3 0 2 4"]))
    assert (e.line, e.reason) == (8, "face 1 names vertex 4, but there are 4 vertices (0\u20133)")


def test_bad_coordinate(tmp_path):
    e = error(tmp_path, off("OFF", ["0 0 1", "1 0 inf", "1 1 1", "0 1 1"], ["3 0 1 2", "3 0 2 3"]))
    assert e.line == 4 and e.reason.startswith("vertex 1: z 'inf' is not finite")


def test_zero_vertices(tmp_path):
    e = error(tmp_path, "OFF\n0 0 0\n")
    assert e.line == 2 and "no vertices" in e.reason
