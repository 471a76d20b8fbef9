"""The book's tagged format (CGPP 3e section 3.5): good files, and one test per
kind of error, each checking the line that the message names."""

import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import durer_core as dc

from ..scenes import MODELS
from .files_helpers import error_as, load_as
from .files_helpers import write as write_file

FIXTURES = Path(__file__).resolve().parent / "fixtures"

CUBE_ROWS = """\
vertTable:
0  -0.5  -0.5  2.5
1  -0.5   0.5  2.5
2   0.5   0.5  2.5
3   0.5  -0.5  2.5
4  -0.5  -0.5  3.5
5  -0.5   0.5  3.5
6   0.5   0.5  3.5
7   0.5  -0.5  3.5
edgeTable:
0  0 1
1  1 2
2  2 3
3  3 0
4  0 4
5  1 5
6  2 6
7  3 7
8  4 5
9  5 6
10 6 7
11 7 4
"""


def write(tmp_path, text, name="m.durer"):
    return write_file(tmp_path, text, name)


def load(tmp_path, text, name="m.durer"):
    return load_as(tmp_path, text, name)


def error(tmp_path, text, name="m.durer"):
    return error_as(tmp_path, text, name)


# -- good files ---------------------------------------------------------------------
def test_shipped_cube_is_the_core_cube_with_faces():
    m = dc.load_model(MODELS / "cube.durer")
    assert m == dc.cube()
    assert len(m.faces) == 6


def test_minimal_file_without_counts_or_name(tmp_path):
    m = load(tmp_path, CUBE_ROWS)
    assert m.name == ""
    np.testing.assert_array_equal(m.vertices, dc.cube().vertices)
    np.testing.assert_array_equal(m.edges, dc.cube().edges)
    assert m.faces == ()


def test_edges_are_exactly_the_edge_table_in_order_and_orientation(tmp_path):
    m = load(tmp_path, "vertTable:\n0 0 0 1\n1 1 0 1\n2 0 1 1\nedgeTable:\n0 2 0\n1 0 2\n2 1 0\n"
                       "faceTable:\n0 0 1 2\n")
    assert m.edges.tolist() == [[2, 0], [0, 2], [1, 0]]     # duplicates kept, none added
    assert [f.tolist() for f in m.faces] == [[0, 1, 2]]


def test_bom_crlf_tabs_and_latin1_comment(tmp_path):
    text = ("# W\xfcrfel, a Latin-1 comment\r\nname:\tcube\t\r\nnVerts:\t8\r\n"
            + CUBE_ROWS.replace("\n", "\r\n").replace("  ", "\t"))
    data = b"\xef\xbb\xbf" + text.encode("latin-1")
    m = load(tmp_path, data)
    assert m.name == "cube"
    np.testing.assert_array_equal(m.vertices, dc.cube().vertices)
    np.testing.assert_array_equal(m.edges, dc.cube().edges)


def test_comments_anywhere_and_blank_lines(tmp_path):
    text = ("   # leading comment\n\nname: box   # trailing comment\nnVerts: 3 # three\n"
            "vertTable:   # the vertices\n0 0 0 1 # first\n\n# between rows\n1 1 0 1\n2 0 1 1\n"
            "nEdges: 1\nedgeTable:\n0 0 2   # only edge\n")
    m = load(tmp_path, text)
    assert m.name == "box"
    assert m.vertices.tolist() == [[0, 0, 1], [1, 0, 1], [0, 1, 1]]
    assert m.edges.tolist() == [[0, 2]]


def test_dots_only_file_loads(tmp_path):
    m = load(tmp_path, "vertTable:\n0 0 0 1\n")
    assert m.vertices.shape == (1, 3) and m.edges.shape == (0, 2)


def test_txt_extension_and_case_insensitive(tmp_path):
    assert load(tmp_path, CUBE_ROWS, "cube.TXT").edges.shape == (12, 2)
    assert load(tmp_path, CUBE_ROWS, "cube.Durer").edges.shape == (12, 2)


def test_utf8_name_and_number_forms(tmp_path):
    m = load(tmp_path, "name: W\u00fcrfel \u2014 3\u00d72\nvertTable:\n0 +1 -.5 2.5e0\n1 1. 0.25E+1 3\n")
    assert m.name == "W\u00fcrfel \u2014 3\u00d72"
    assert m.vertices.tolist() == [[1.0, -0.5, 2.5], [1.0, 2.5, 3.0]]


# -- the book's own sample ------------------------------------------------------------
def test_book_sample_as_printed_names_vertex_8_on_its_line():
    p = FIXTURES / "book-sample-as-printed.durer"
    with pytest.raises(dc.ModelFormatError) as info:
        dc.load_model(p)
    assert info.value.line == 26
    assert p.read_text().splitlines()[25] == "11  7  8"
    assert str(info.value) == (f"{p}:26: edge 11 names vertex 8, but the vertTable has "
                               f"8 vertices (0\u20137)")


def test_book_sample_corrected_is_a_unit_cube_about_the_eye():
    m = dc.load_model(MODELS / "book-sample.durer")
    v, e = m.vertices, m.edges
    assert sorted(map(tuple, v.tolist())) == [(x, y, z) for x in (-.5, .5) for y in (-.5, .5)
                                              for z in (-.5, .5)]
    assert np.linalg.norm(v[e[:, 0]] - v[e[:, 1]], axis=1).tolist() == [1.0] * 12
    assert len({frozenset(p) for p in e.tolist()}) == 12
    assert e[-1].tolist() == [7, 4]


# -- one test per kind of error, each with its line ----------------------------------
def test_unknown_tag(tmp_path):
    e = error(tmp_path, "# c\nname: x\nverts: 3\n" + CUBE_ROWS)
    assert e.line == 3
    assert "unknown tag 'verts:'" in e.reason


def test_tags_are_case_sensitive_with_a_hint(tmp_path):
    e = error(tmp_path, CUBE_ROWS.replace("edgeTable:", "EdgeTable:"))
    assert e.line == 10
    assert "unknown tag 'EdgeTable:' (did you mean 'edgeTable:'?" in e.reason


def test_tag_without_its_colon(tmp_path):
    e = error(tmp_path, CUBE_ROWS.replace("edgeTable:", "edgeTable"))
    assert e.line == 10
    assert e.reason == "'edgeTable' needs a colon (expected 'edgeTable:')"


def test_row_outside_a_table(tmp_path):
    e = error(tmp_path, "name: x\nnVerts: 1\n0 0 0 1\nvertTable:\n0 0 0 1\n")
    assert e.line == 3
    assert e.reason.startswith("the row '0 0 0 1' is outside any table")


def test_missing_vert_table_before_edges(tmp_path):
    e = error(tmp_path, "# no vertices\n\nedgeTable:\n0 0 1\n")
    assert e.line == 3
    assert "'edgeTable:' comes before the vertTable:" in e.reason


def test_missing_vert_table_at_end_of_file(tmp_path):
    e = error(tmp_path, "# only a name\nname: nothing\n\n")
    assert e.line == 3
    assert "no vertTable:" in e.reason


def test_empty_file_has_no_vert_table(tmp_path):
    e = error(tmp_path, b"")
    assert e.line == 1


def test_empty_vert_table_is_no_vertices(tmp_path):
    e = error(tmp_path, "name: x\nvertTable:\n\nedgeTable:\n")
    assert e.line == 2
    assert "no vertices" in e.reason


@pytest.mark.parametrize("row, expected", [
    ("3 0.5 -0.5", "a vertTable row has 3 fields (expected 4: index x y z)"),
    ("3 0.5 -0.5 2.5 1", "a vertTable row has 5 fields (expected 4: index x y z)"),
])
def test_wrong_number_of_vertex_fields(tmp_path, row, expected):
    e = error(tmp_path, CUBE_ROWS.replace("3   0.5  -0.5  2.5", row))
    assert (e.line, e.reason) == (5, expected)


def test_wrong_number_of_edge_fields(tmp_path):
    e = error(tmp_path, CUBE_ROWS.replace("5  1 5", "5  1 5 6"))
    assert (e.line, e.reason) == (16, "an edgeTable row has 4 fields (expected 3: index vertex vertex)")


def test_face_with_too_few_vertices(tmp_path):
    e = error(tmp_path, CUBE_ROWS + "faceTable:\n0 0 1 2 3\n1 4 5\n")
    assert (e.line, e.reason) == (25, "face 1 lists 2 vertices (expected at least 3 after the index)")


@pytest.mark.parametrize("old, new, line, table", [
    ("2   0.5   0.5  2.5", "3   0.5   0.5  2.5", 4, "vertTable"),
    ("7  3 7", "8  3 7", 18, "edgeTable"),
])
def test_row_index_out_of_order(tmp_path, old, new, line, table):
    e = error(tmp_path, CUBE_ROWS.replace(old, new))
    assert e.line == line
    assert f"the {table} row index" in e.reason and "out of order" in e.reason
    assert f"(expected {line - 2 if table == 'vertTable' else 7}:" in e.reason


def test_row_index_not_a_whole_number(tmp_path):
    e = error(tmp_path, CUBE_ROWS.replace("1  -0.5   0.5  2.5", "1.0  -0.5   0.5  2.5"))
    assert (e.line, e.reason) == (3, "the vertTable row index '1.0' is not a whole number (expected 1)")


@pytest.mark.parametrize("tag, value, line, what", [
    ("nVerts", 9, 1, "nVerts: 9, but the vertTable (lines 3\u201310) has 8 rows"),
    ("nEdges", 11, 1, "nEdges: 11, but the edgeTable (lines 12\u201323) has 12 rows"),
])
def test_count_that_disagrees_with_its_table(tmp_path, tag, value, line, what):
    e = error(tmp_path, f"{tag}: {value}\n" + CUBE_ROWS)
    assert e.line == line
    assert e.reason == what + " (expected the two to agree)"


def test_count_without_its_table(tmp_path):
    e = error(tmp_path, CUBE_ROWS + "nFaces: 6\n")
    assert (e.line, e.reason) == (23, "nFaces: 6, but there is no faceTable: (expected the two to agree)")


def test_count_that_is_not_a_number(tmp_path):
    e = error(tmp_path, "nVerts: eight\n" + CUBE_ROWS)
    assert e.line == 1 and "is not a count" in e.reason


def test_huge_count_fails_at_once(tmp_path):
    """Nothing is sized by the claimed count: the refusal allocates next to nothing."""
    tracemalloc.start()
    try:
        e = error(tmp_path, "# c\nnVerts: 100000000000000\n" + CUBE_ROWS)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 1_000_000                      # bytes; the claim would need ~2.4 PB
    assert e.line == 2
    assert e.reason == "nVerts: 100000000000000 claims more rows than the whole file has lines (24)"


def test_token_that_is_not_a_number(tmp_path):
    e = error(tmp_path, CUBE_ROWS.replace("4  -0.5  -0.5  3.5", "4  -0.5  abc  3.5"))
    assert e.line == 6
    assert e.reason.startswith("vertex 4: y 'abc' is not a number")


@pytest.mark.parametrize("token, problem", [
    ("nan", "is not finite"), ("-inf", "is not finite"), ("1e999", "is beyond 1e300 in magnitude"),
    ("1e301", "is beyond 1e300 in magnitude"), ("-Infinity", "is not finite"),
])
def test_non_finite_or_huge_coordinate(tmp_path, token, problem):
    e = error(tmp_path, CUBE_ROWS.replace("6   0.5   0.5  3.5", f"6   0.5   0.5  {token}"))
    assert e.line == 8
    assert e.reason.startswith(f"vertex 6: z '{token}' {problem}")


def test_edge_naming_a_vertex_that_does_not_exist(tmp_path):
    e = error(tmp_path, CUBE_ROWS.replace("9  5 6", "9  5 99999999999999999999999"))
    assert e.line == 20
    assert e.reason == ("edge 9 names vertex 99999999999999999999999, but the vertTable has "
                        "8 vertices (0\u20137)")


def test_negative_vertex_index(tmp_path):
    e = error(tmp_path, CUBE_ROWS.replace("9  5 6", "9  -1 6"))
    assert e.line == 20 and "edge 9 names vertex -1" in e.reason


def test_face_naming_a_vertex_that_does_not_exist(tmp_path):
    e = error(tmp_path, CUBE_ROWS + "faceTable:\n0 0 1 2 3\n1 4 5 6 8\n")
    assert (e.line, e.reason) == (25, "face 1 names vertex 8, but the vertTable has 8 vertices (0\u20137)")


def test_edge_joining_a_vertex_to_itself(tmp_path):
    e = error(tmp_path, CUBE_ROWS.replace("10 6 7", "10 6 6"))
    assert (e.line, e.reason) == (21, "edge 10 joins vertex 6 to itself (expected two different vertices)")


def test_non_utf8_byte_inside_a_field(tmp_path):
    data = CUBE_ROWS.encode().replace(b"5  -0.5   0.5  3.5", b"5  -0.5   0.\xe95  3.5")
    e = error(tmp_path, data)
    assert e.line == 7
    assert "'0.\\xe95' is not a number" in e.reason


def test_non_utf8_name(tmp_path):
    e = error(tmp_path, b"name: W\xfcrfel\n" + CUBE_ROWS.encode())
    assert e.line == 1 and "not valid UTF-8" in e.reason


def test_a_tag_given_twice(tmp_path):
    e = error(tmp_path, "name: a\n" + CUBE_ROWS + "name: b\n")
    assert (e.line, e.reason) == (24, "a second 'name:' (the first is on line 1; expected each tag once)")


def test_text_after_a_table_tag(tmp_path):
    e = error(tmp_path, CUBE_ROWS.replace("vertTable:", "vertTable: 8"))
    assert e.line == 1 and "unexpected '8' after 'vertTable:'" in e.reason


def test_nul_byte_in_a_field_and_in_a_comment(tmp_path):
    e = error(tmp_path, CUBE_ROWS.encode().replace(b"3  3 0", b"3  3\x00 0"))
    assert e.line == 14 and "'3\\x00'" in e.reason
    m = load(tmp_path, CUBE_ROWS.encode().replace(b"3  3 0", b"3  3 0 # \x00\xff"))
    assert m.edges[3].tolist() == [3, 0]


def test_a_file_is_never_executed(tmp_path):
    e = error(tmp_path, "vertTable:\n0 __import__('os').system('false') 0 1\n")
    assert e.line == 2 and "is not a number" in e.reason
