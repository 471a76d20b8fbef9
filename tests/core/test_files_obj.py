"""OBJ as Blender, MeshLab, CAD exporters and hand editors write it."""

import pytest

import durer_core as dc

from ..scenes import MODELS
from .files_helpers import error_as, load_as

QUAD = "v 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"


def load(tmp_path, data, name="m.obj"):
    return load_as(tmp_path, data, name)


def error(tmp_path, data):
    return error_as(tmp_path, data, "m.obj")


def test_blender_style_file(tmp_path):
    text = ("# Blender 4.1.1\n# www.blender.org\nmtllib cube.mtl\no Cube\n" + QUAD +
            "vn -0.0000 -0.0000 1.0000\nvt 0.625 0.5\nvt 0.875 0.5\nvt 0.875 0.75\n"
            "s 0\nusemtl Material\ng side\nf 1/1/1 2/2/1 3/3/1 4/1/1\n")
    m = load(tmp_path, text)
    assert m.name == "Cube"
    assert m.vertices.tolist() == [[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1]]
    assert [f.tolist() for f in m.faces] == [[0, 1, 2, 3]]          # a quad stays a quad
    assert m.edges.tolist() == [[0, 1], [1, 2], [2, 3], [3, 0]]     # four edges, no diagonal


def test_mixed_face_forms_and_negative_indices(tmp_path):
    m = load(tmp_path, QUAD + "vt 0 0\nvn 0 0 1\nf 1 2/1 3//1\nf -4/1/1 -2 -1//1\n")
    assert [f.tolist() for f in m.faces] == [[0, 1, 2], [0, 2, 3]]
    assert m.edges.tolist() == [[0, 1], [1, 2], [2, 0], [2, 3], [3, 0]]


def test_relative_indices_count_from_the_vertices_read_so_far(tmp_path):
    m = load(tmp_path, "v 0 0 1\nv 1 0 1\nv 0 1 1\nf -3 -2 -1\nv 5 5 5\nv 6 5 5\nf -3 -2 -1\n")
    assert [f.tolist() for f in m.faces] == [[0, 1, 2], [2, 3, 4]]


def test_vertex_colours_and_w_are_ignored_even_when_odd(tmp_path):
    m = load(tmp_path, "v 0 0 1 1.0 0.5 0.25\nv 1 0 1 nan nan nan\nv 0 1 1 0.5\nl 1 2 3\n")
    assert m.vertices.tolist() == [[0, 0, 1], [1, 0, 1], [0, 1, 1]]


def test_polylines_give_consecutive_pairs_and_union_keeps_first_orientation(tmp_path):
    m = load(tmp_path, QUAD + "l 1 2 3 4\nf 4 3 2 1\nl 3 1\n")
    # l gives 0-1 1-2 2-3; the face adds only 0-3 (as it first runs); the last l 2-0
    assert m.edges.tolist() == [[0, 1], [1, 2], [2, 3], [0, 3], [2, 0]]
    assert [f.tolist() for f in m.faces] == [[3, 2, 1, 0]]


def test_continuation_lines(tmp_path):
    m = load(tmp_path, "v 0 0 \\\n 1\nv 1 0 1\nv 0 1 1\nf 1 \\\r\n 2 \\\n 3\n")
    assert m.vertices.tolist() == [[0, 0, 1], [1, 0, 1], [0, 1, 1]]
    assert [f.tolist() for f in m.faces] == [[0, 1, 2]]


def test_unknown_statements_crlf_tabs_bom(tmp_path):
    data = (b"\xef\xbb\xbfcall other.obj\r\nmaplib x\r\nv\t0 0 1\r\nv 1\t0 1\r\nv 0 1 1\r\n"
            b"\tf 1 2 3\r\nfo 1 2 3\r\n")
    m = load(tmp_path, data)
    assert len(m.vertices) == 3 and [f.tolist() for f in m.faces] == [[0, 1, 2]]


def test_vertices_only_is_dots(tmp_path):
    m = load(tmp_path, "v 0 0 1\nv 1 1 2\n")
    assert m.edges.shape == (0, 2) and m.faces == ()


def test_degenerate_face_side_is_not_an_edge(tmp_path):
    m = load(tmp_path, "v 0 0 1\nv 1 0 1\nv 0 1 1\nf 1 2 2 3\n")
    assert m.edges.tolist() == [[0, 1], [1, 2], [2, 0]]


def test_shipped_octahedron():
    m = dc.load_model(MODELS / "octahedron.obj")
    assert (len(m.vertices), len(m.edges), len(m.faces)) == (6, 12, 8)
    assert m.name == "octahedron"


def test_mtllib_is_never_opened(tmp_path):
    m = load(tmp_path, "mtllib /nonexistent/dir/evil.mtl\n" + QUAD + "f 1 2 3 4\n")
    assert len(m.faces) == 1


# -- errors name the line ------------------------------------------------------------
def test_index_zero(tmp_path):
    e = error(tmp_path, QUAD + "f 1 2 3\nf 0 1 2\n")
    assert e.line == 6
    assert e.reason == "'f' names vertex 0 (expected 1\u20134 or -1\u2013-4: OBJ counts vertices from 1)"


def test_index_past_the_vertices_read_so_far(tmp_path):
    e = error(tmp_path, "v 0 0 1\nv 1 0 1\nf 1 2 3\nv 0 1 1\n")
    assert e.line == 3
    assert e.reason == "'f' names vertex 3, but only 2 vertices are defined above this line"


def test_relative_index_too_far_back(tmp_path):
    e = error(tmp_path, QUAD + "l -5 -1\n")
    assert e.line == 5 and "'l' names vertex -5" in e.reason


def test_bad_coordinate(tmp_path):
    e = error(tmp_path, "v 0 0 1\nv 1 zero 1\n")
    assert e.line == 2 and e.reason.startswith("vertex 2: y 'zero' is not a number")


@pytest.mark.parametrize("token", ["nan", "inf", "1e999", "-2e300"])
def test_non_finite_or_huge_coordinate(tmp_path, token):
    e = error(tmp_path, f"v 0 0 1\n\nv 1 0 {token}\n")
    assert e.line == 3 and e.reason.startswith(f"vertex 2: z '{token}'")


def test_too_few_values(tmp_path):
    assert error(tmp_path, "v 0 0 1\nv 1 0\n").line == 2
    e = error(tmp_path, QUAD + "f 1\n")     # two are an edge (test_files_tolerated.py)
    assert (e.line, e.reason) == (5, "'f' lists 1 vertex (expected at least 3)")
    assert error(tmp_path, QUAD + "l 1\n").line == 5


def test_index_that_is_not_a_number(tmp_path):
    e = error(tmp_path, QUAD + "f 1 2 x/1\n")
    assert e.line == 5 and "'x/1', which is not a whole number" in e.reason
    assert error(tmp_path, QUAD + "f 1 2 /3\n").line == 5


def test_continued_line_reports_its_first_line(tmp_path):
    e = error(tmp_path, QUAD + "f 1 2 \\\n 9\n")
    assert e.line == 5


def test_no_vertices(tmp_path):
    e = error(tmp_path, "# empty\no nothing\n")
    assert e.line == 2 and e.reason.startswith("no vertices")
