"""Messages a student meets: they read as a person would write them."""

import pytest

import durer_core as dc
from durer_core.files import parse_bytes


def error(data: bytes, ext: str) -> dc.ModelFormatError:
    with pytest.raises(dc.ModelFormatError) as info:
        parse_bytes(data, ext, "m" + ext)
    return info.value


@pytest.mark.parametrize("data, ext", [
    ("v 0 0 1\n".encode("utf-16-le"), ".obj"),                   # without a BOM (with one
    ("OFF\n1 0 0\n0 0 1\n".encode("utf-16-be"), ".off"),        # it is read: see
    ("vertTable:\n0 0 0 1\n".encode("utf-16-le"), ".durer"),     # test_files_tolerated.py)
])
def test_utf16_files_without_a_bom_are_named_as_such(data, ext):
    e = error(data, ext)
    assert e.line == 1 and "UTF-16" in str(e) and "UTF-8" in str(e)


def test_one_vertex_is_singular():
    e = error(b"vertTable:\n0 0 0 1\nedgeTable:\n0 0 1\n", ".durer")
    assert str(e) == ("m.durer:4: edge 0 names vertex 1, but the vertTable has 1 vertex (0)")
    e = error(b"v 0 0 1\nl 1\n", ".obj")
    assert "'l' lists 1 vertex (expected at least 2)" in str(e)
    e = error(b"OFF\n4 1 0\n0 0 1\n1 0 1\n0 1 1\n1 1 1\n3 0 1 7\n", ".off")
    assert "but there are 4 vertices (0\u20133)" in str(e)


def test_a_stray_word_after_a_table_reads_well():
    e = error(b"vertTable:\n0 0 0 1\n1 1 0 1\nedgeTable:\n0 0 1\ngarbage\n", ".durer")
    assert e.line == 6
    assert "'garbage' is neither a row of the edgeTable nor a known tag" in str(e)


def test_saving_another_format_says_why(tmp_path):
    with pytest.raises(ValueError) as info:
        dc.save_model(dc.cube(), tmp_path / "cube.obj")
    assert "tagged" in str(info.value) and ".durer" in str(info.value)
    assert "save_model" not in str(info.value)


def test_one_vertex_defined_above_reads_in_the_singular():
    e = error(b"v 0 0 1\nl 1 2\n", ".obj")
    assert "but only 1 vertex is defined above this line" in str(e)
    with pytest.raises(ValueError) as info:
        dc.Model([[0, 0, 1]], [[0, 1]])
    assert str(info.value) == "edge 0 names vertex 1, but the model has 1 vertex (0)"
