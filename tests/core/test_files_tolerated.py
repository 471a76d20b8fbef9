"""Files as their writers write them (issue 12): what is read although a strict
reader would refuse it, and the notes that say so.  Each case has a small fixture in
tests/core/fixtures/tolerated/, named after the writer that makes such files."""

import struct
from pathlib import Path

import pytest

import durer_core as dc
from durer_core.files import common

from .files_helpers import error_as, write

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "tolerated"
SQUARE = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [1.0, 1.0, 1.0], [0.0, 1.0, 1.0]]
TRIANGLE = [[0.0, 0.0, 1.0], [1.0, 0.0, 1.0], [0.0, 1.0, 1.0]]


def read(name):
    """(model, [str(note)], [note.line]) for a fixture, after checking load_model
    gives the same model."""
    p = FIXTURES / name
    m, notes = dc.load_model_with_notes(p)
    assert dc.load_model(p) == m
    assert all(isinstance(n, dc.FileNote) and n.path == str(p) for n in notes)
    return m, [str(n)[len(str(p)):] for n in notes], [n.line for n in notes]


def faces(m):
    return [f.tolist() for f in m.faces]


# -- the six cases ----------------------------------------------------------------
def test_a_ply_with_bare_cr_line_ends_reads_without_a_note():
    m, notes, _ = read("rhino-bare-cr.ply")
    assert m.vertices.tolist() == SQUARE
    assert faces(m) == [[0, 1, 2, 3]]
    assert m.edges.tolist() == [[0, 1], [1, 2], [2, 3], [3, 0]]
    assert notes == []


def test_ply_elements_in_any_order_read_without_a_note():
    m, notes, _ = read("face-before-vertex.ply")
    assert m.vertices.tolist() == SQUARE
    assert faces(m) == [[0, 1, 2], [0, 2, 3]]
    assert m.edges.tolist() == [[0, 1], [1, 2], [2, 0], [2, 3], [3, 0]]
    assert notes == []


def test_extra_values_and_rows_past_the_counts_give_one_note_each():
    m, notes, lines = read("vcg-extra-values.ply")
    assert m.vertices.tolist() == SQUARE
    assert faces(m) == [[0, 1, 2], [0, 2, 3]]
    assert notes == [":11: 4 rows, from this one on, hold more values than the header "
                     "declares for the element: the extra values are ignored",
                     ":17: 2 lines, from this one on, after the last row the header counts "
                     "are ignored"]
    assert lines == [11, 17]


def test_a_two_vertex_obj_face_is_an_edge():
    m, notes, _ = read("two-vertex-face.obj")
    assert m.name == "wire"
    assert faces(m) == [[0, 1, 2]]
    assert m.edges.tolist() == [[0, 1], [1, 2], [2, 0], [2, 3], [3, 0]]
    assert notes == [":8: 'f' lists only 2 vertices, here and on 1 more line: each read as "
                     "an edge, as 'l' would be"]


def test_utf16_with_a_bom_is_decoded_with_a_note():
    m, notes, lines = read("notepad-utf16.obj")
    assert (m.name, m.vertices.tolist(), faces(m)) == ("caf\u00e9", TRIANGLE, [[0, 1, 2]])
    assert notes == [": the file is UTF-16 text (it starts with a byte-order mark): decoded "
                     "as such; most other programs want it saved as UTF-8"]
    assert lines == [None]


def test_an_unknown_ply_header_line_is_skipped_with_a_note_naming_it():
    m, notes, lines = read("blender-247-no-comment.ply")
    assert (m.vertices.tolist(), faces(m)) == (TRIANGLE, [[0, 1, 2]])
    assert notes == [":3: the header line 'Created by Blender3D 247 - www.blende...' starts "
                     "with no keyword: skipped, as a comment would be"]
    assert lines == [3]


# -- around them --------------------------------------------------------------------
PLY = ("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
       "0 0 1\n1 0 1\n0 1 1\n3 0 1 2\n")


def test_a_misspelt_element_line_is_still_the_error(tmp_path):
    e = error_as(tmp_path, PLY.replace("element vertex 3", "elment vertex 3"), "m.ply")
    assert (e.line, e.reason) == (3, "unknown header line 'elment vertex 3' (expected format, "
                                     "element, property, comment or end_header)")
    # a misspelt face element: its properties would go to the vertex element
    e = error_as(tmp_path, PLY.replace("element face 1", "elemnt face 1"), "m.ply")
    assert (e.line, e.reason) == (7, "unknown header line 'elemnt face 1' (expected format, "
                                     "element, property, comment or end_header)")
    e = error_as(tmp_path, PLY.replace("format ascii", "fromat ascii"), "m.ply")
    assert e.line == 2 and e.reason.startswith("unknown header line 'fromat ascii 1.0'")


def test_one_extra_row_and_one_extra_value_are_singular(tmp_path):
    p = write(tmp_path, PLY.replace("1 0 1\n", "1 0 1 9\n") + "3 0 2 1\n", "m.ply")
    m, notes = dc.load_model_with_notes(p)
    assert faces(m) == [[0, 1, 2]]
    assert [str(n) for n in notes] == [
        f"{p}:11: this row holds more values than the header declares for the element: "
        f"the extra values are ignored",
        f"{p}:14: a line after the last row the header counts is ignored"]


@pytest.mark.parametrize("ext, text", [
    (".durer", "name: t\nvertTable:\n0 0 0 1\n1 1 0 1 # x\n2 0 1 1\nedgeTable:\n0 0 1\n1 1 2\n"),
    (".obj", "o t\nv 0 0 1\nv 1 0 1 # x\nv 0 1 1\nl 1 2 \\\n 3\n"),
    (".off", "OFF\n3 1 0\n0 0 1\n1 0 1 # x\n0 1 1\n3 0 1 2\n"),
    (".ply", PLY),
])
def test_cr_crlf_and_lf_read_alike_in_every_text_format(tmp_path, ext, text):
    models = []
    for eol in ("\n", "\r\n", "\r"):
        m, notes = dc.load_model_with_notes(write(tmp_path, text.replace("\n", eol), "m" + ext))
        assert notes == []
        models.append(m)
    assert models[0] == models[1] == models[2] and len(models[0].edges) >= 2


def test_an_error_in_a_bare_cr_file_names_its_line(tmp_path):
    e = error_as(tmp_path, "vertTable:\r0 0 0 1\r1 1 0 1\redgeTable:\r0 0 7\r", "m.durer")
    assert (e.line, e.reason) == (5, "edge 0 names vertex 7, but the vertTable has 2 vertices (0\u20131)")


@pytest.mark.parametrize("eol", [b"\n", b"\r\n", b"\r"])
def test_a_binary_ply_header_in_any_line_end(tmp_path, eol):
    head = (b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
            b"property float y\nproperty float z\nelement face 1\n"
            b"property list uchar int vertex_indices\nend_header\n").replace(b"\n", eol)
    # the first vertex's x starts with the byte 0x0a: not a line end, whatever the header's
    x = struct.unpack("<f", b"\x0a\x00\x80\x3f")[0]
    body = struct.pack("<9f", x, 0, 1, 1, 0, 1, 0, 1, 1) + struct.pack("<B3i", 3, 0, 1, 2)
    m, notes = dc.load_model_with_notes(write(tmp_path, head + body, "m.ply"))
    assert m.vertices.tolist() == [[x, 0.0, 1.0]] + TRIANGLE[1:] and faces(m) == [[0, 1, 2]]
    assert notes == []


def test_utf16_big_endian_and_a_broken_one(tmp_path):
    text = "OFF\n3 1 0\n0 0 1\n1 0 1\n0 1 1\n3 0 1 2\n"
    m, notes = dc.load_model_with_notes(write(tmp_path, b"\xfe\xff" + text.encode("utf-16-be"),
                                              "m.off"))
    assert (m.vertices.tolist(), faces(m), len(notes)) == (TRIANGLE, [[0, 1, 2]], 1)
    e = error_as(tmp_path, b"\xff\xfev\x00 \x00\x00\xd8", "m.obj")      # a lone surrogate
    assert e.line == 1 and e.reason.startswith("the file starts with a UTF-16 byte-order mark "
                                               "but is not UTF-16 text")


def test_what_the_model_files_page_calls_ignored_stays_silent(tmp_path):
    obj = "mtllib a.mtl\nv 0 0 1 1 0 0\nv 1 0 1\nv 0 1 1\nvt 0 0\nvn 0 0 1\ng x\ns 1\nf 1/1/1 2/1/1 3/1/1\n"
    assert dc.load_model_with_notes(write(tmp_path, obj, "m.obj"))[1] == []
    off = "COFF\n3 1 3\n0 0 1 255 0 0\n1 0 1 0 255 0\n0 1 1 0 0 255\n3 0 1 2 1.0 0 0\n"
    assert dc.load_model_with_notes(write(tmp_path, off, "m.off"))[1] == []
    ply = PLY.replace("property float z\n", "property float z\nproperty uchar red\n").replace(
        "0 0 1\n1 0 1\n0 1 1\n", "0 0 1 9\n1 0 1 9\n0 1 1 9\n")
    assert dc.load_model_with_notes(write(tmp_path, ply, "m.ply"))[1] == []


def test_file_note_reads_like_an_error():
    assert str(dc.FileNote("a/m.obj", 8, "read as an edge")) == "a/m.obj:8: read as an edge"
    assert str(dc.FileNote("a/m.obj", None, "UTF-16")) == "a/m.obj: UTF-16"
    assert dc.FileNote("a", 1, "x") == dc.FileNote("a", 1, "x")


# -- progress and cancelling ----------------------------------------------------------
def test_progress_runs_from_0_to_the_file_size_once_per_element(tmp_path):
    p = write(tmp_path, PLY, "m.ply")
    calls = []
    m, _ = dc.load_model_with_notes(p, progress=lambda done, total: calls.append((done, total)))
    size = len(PLY)
    assert calls[0] == (0, size) and calls[-1] == (size, size)
    assert all(t == size for _, t in calls)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
    assert len(calls) >= 2 + 2                      # the two elements, and both ends
    assert dc.load_model(p, progress=lambda d, t: None) == m


@pytest.mark.parametrize("stop_at", [1, 2, 3])
def test_progress_returning_false_cancels(tmp_path, stop_at):
    p = write(tmp_path, PLY, "m.ply")
    calls = []

    def progress(done, total):
        calls.append(done)
        return len(calls) < stop_at
    with pytest.raises(dc.Cancelled):
        dc.load_model(p, progress=progress)
    assert len(calls) == stop_at
    assert not issubclass(dc.Cancelled, (ValueError, OSError))     # not a bad file


@pytest.mark.slow
@pytest.mark.parametrize("ext, head, row, bad", [
    (".durer", "vertTable:\n", "{i} 0 0 1", "{i} 0 0 x"),
    (".obj", "", "v 0 0 1", "v 0 0 x"),
    (".off", "OFF\n{n} 0 0\n", "0 0 1", "0 0 x"),
    (".ply", PLY.split("element face")[0].replace("3", "{n}") + "end_header\n", "0 0 1", "0 0 x"),
])
def test_the_line_by_line_paths_report_every_batch_of_rows(tmp_path, ext, head, row, bad):
    n = 2 * common.BATCH + 5
    # regular rows, then one the bulk path leaves to the line-by-line path, which refuses it
    text = (head.format(n=n) + "\n".join(row.format(i=i) for i in range(n - 1)) + "\n"
            + bad.format(i=n - 1) + "\n")
    calls = []
    with pytest.raises(dc.ModelFormatError) as info:
        dc.load_model(write(tmp_path, text, "m" + ext), progress=lambda d, t: calls.append(d))
    assert info.value.line == text.count("\n")
    assert len(calls) >= 1 + 2                      # the start, and one per batch of rows
