"""Mutated model files: only a ModelFormatError (naming a real line) or a valid
Model may come out, and the bulk (numpy) paths agree exactly with the line-by-line
paths that define the formats."""

import struct
from contextlib import ExitStack
from pathlib import Path
from unittest import mock

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import durer_core as dc
from durer_core.files import Reading, common, obj, off, parse_bytes, ply

from ..scenes import MODELS

FIXTURES = Path(__file__).resolve().parent / "fixtures"


def _binary_ply(e):
    head = (f"ply\nformat binary_{'little' if e == '<' else 'big'}_endian 1.0\n"
            "element vertex 4\nproperty float x\nproperty float y\nproperty double z\n"
            "property uchar red\nelement face 2\nproperty list uchar int vertex_indices\n"
            "end_header\n").encode()
    body = b"".join(struct.pack(e + "ffdB", *v, 7) for v in
                    [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)])
    body += struct.pack(e + "B3i", 3, 0, 1, 2) + struct.pack(e + "B4i", 4, 0, 1, 2, 3)
    return head + body


SEEDS = [
    (".durer", (MODELS / "cube.durer").read_bytes()),
    (".durer", (MODELS / "book-sample.durer").read_bytes()),
    (".durer", (FIXTURES / "book-sample-as-printed.durer").read_bytes()),
    (".durer", b"\xef\xbb\xbfname: t\r\nvertTable:\r\n0\t0 0 1\r\n1 1 0 1 # \xe9\r\n2 0 1 1\r\n"
               b"nEdges: 2\r\nedgeTable:\r\n0 0 1\r\n1 1 2\r\nfaceTable:\r\n0 0 1 2\r\n"),
    (".obj", (MODELS / "octahedron.obj").read_bytes()),
    (".obj", b"o q\nv 0 0 1 1 0 0\nv 1 0 1\nv 1 1 1\nv 0 1 1\nvt 0 0\nf 1/1 2/1 3/1\n"
             b"f -4//1 -2 -1\nl 1 3 \\\n 2\ng x\n"),
    (".off", (MODELS / "icosahedron.off").read_bytes()),
    (".off", b"COFF 4 2 0\n0 0 1 255 0 0 255\n1 0 1 0 0 0 255\n1 1 1 0 0 0 255\n"
             b"0 1 1 0 0 0 255\n3 0 1 2 1.0 0 0\n4 0 1 2 3\n"),
    (".ply", (MODELS / "house.ply").read_bytes()),
    (".ply", _binary_ply("<")),
    (".ply", _binary_ply(">")),
]

INSERTS = [b"nan", b"1e999", b"-1e999", b"1e301", b"99999999999999999999999", b"-99999999999999999999",
           b"\x00", b"-", b"+", b"#", b"\n", b"\\\n", b"\r", b"\xff", b"\xef\xbb\xbf", b":", b"/",
           b"0", b"-0", b"-1", b"\t", b" ", b".", b"e", b"vertTable:", b"edgeTable:", b"nVerts: 9",
           b"v", b"f", b"l", b"3", b"OFF", b"end_header", b"element face 1"]


@st.composite
def mutated(draw):
    ext, data = draw(st.sampled_from(SEEDS))
    data = bytearray(data)
    for _ in range(draw(st.integers(1, 3))):
        op = draw(st.sampled_from(["flip", "insert", "insert", "delete_line", "dup_line", "cut"]))
        pos = draw(st.integers(0, max(len(data) - 1, 0)))
        if op == "flip" and data:
            data[pos] ^= 1 << draw(st.integers(0, 7))
        elif op == "insert":
            data[pos:pos] = draw(st.sampled_from(INSERTS))
        elif op == "cut":
            del data[pos:pos + draw(st.integers(1, 8))]
        else:
            lines = bytes(data).split(b"\n")
            k = draw(st.integers(0, len(lines) - 1))
            if op == "delete_line":
                del lines[k]
            else:
                lines.insert(k, lines[k])
            data = bytearray(b"\n".join(lines))
    return ext, bytes(data)


def outcome(ext, data):
    """("model", Model, notes) or ("error", message); anything else escapes and fails."""
    path = "fuzz" + ext
    # CRLF, LF and a bare CR each end a line
    lines = data.replace(b"\r\n", b"\n").replace(b"\r", b"\n").count(b"\n") + 1
    reading = Reading(path, len(data))
    try:
        m = parse_bytes(data, ext, path, reading)
    except dc.ModelFormatError as e:
        assert e.path == path
        # Only binary PLY data (and a PLY header with no end) has no line to name.
        assert e.line is not None or ext == ".ply", str(e)
        if e.line is None:
            assert str(e) == f"{path}: {e.reason}"
        else:
            assert 1 <= e.line <= lines, (e.line, str(e))
            assert str(e) == f"{path}:{e.line}: {e.reason}"
        return "error", str(e)
    assert isinstance(m, dc.Model)
    assert len(m.vertices) > 0
    for note in reading.notes:
        assert note.path == path and (note.line is None or 1 <= note.line <= lines), str(note)
    return "model", m, [str(n) for n in reading.notes]


def slow_only(ext, data):
    """The outcome with every bulk path switched off."""
    with ExitStack() as stack:
        for target in (mock.patch.object(common, "fast_float_rows", lambda text: None),
                       mock.patch.object(common, "fast_int_rows", lambda text: None),
                       mock.patch.object(obj, "_fast", lambda *a: None),
                       mock.patch.object(off, "_fast", lambda *a: None),
                       mock.patch.object(ply._BinaryBody, "_uniform", lambda *a: None)):
            stack.enter_context(target)
        return outcome(ext, data)


def test_seeds_are_valid_except_the_book_as_printed():
    for k, (ext, data) in enumerate(SEEDS):
        got = outcome(ext, data)
        assert got[0] == ("error" if k == 2 else "model"), got[1]
        assert got[2:] in ((), ([],))           # the seeds need no tolerance
        assert slow_only(ext, data) == got


@pytest.mark.slow
@settings(max_examples=2500, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_mutated_files_give_a_model_or_a_format_error_and_both_paths_agree(case):
    ext, data = case
    assert outcome(ext, data) == slow_only(ext, data)


# Rows of number-like tokens, to hold fromstring to the grammar of the slow path.
token = st.text(alphabet="0123456789+-.eE", min_size=1, max_size=5) | st.sampled_from(
    ["0", "1", "2", "-0.5", "1e5", "1.", ".5", "-", "+", "1-2", "1e+", "00", "+1"])
sep = st.sampled_from([" ", "  ", "\t", " \x0b", "\x0c"])


@st.composite
def tables(draw):
    rows = draw(st.lists(st.lists(token, min_size=0, max_size=5), min_size=1, max_size=6))
    body = "\n".join(draw(sep).join(r) + draw(st.sampled_from(["", " ", "\r"])) for r in rows)
    return draw(st.sampled_from(["vertTable:\n", "vertTable:\n0 0 0 1\n1 1 1 1\n2 2 2 2\nedgeTable:\n",
                                 "vertTable:\n0 0 0 1\n1 1 1 1\n2 2 2 2\nfaceTable:\n"])) + body + "\n"


@pytest.mark.slow
@settings(max_examples=1500, deadline=None)
@given(tables())
def test_bulk_numbers_read_exactly_as_the_slow_path(text):
    data = text.encode()
    assert outcome(".durer", data) == slow_only(".durer", data)


@pytest.mark.slow
@settings(max_examples=500, deadline=None)
@given(st.lists(st.lists(token, min_size=0, max_size=6), min_size=1, max_size=6),
       st.sampled_from(["v", "f", "l"]))
def test_bulk_obj_statements_read_exactly_as_the_slow_path(rows, kw):
    head = "v 0 0 1\nv 1 0 1\nv 0 1 1\nv 1 1 1\n" if kw != "v" else ""
    data = (head + "\n".join(f"{kw} " + " ".join(r) for r in rows) + "\n").encode()
    assert outcome(".obj", data) == slow_only(".obj", data)


def long_lines(ext, data, fast=True):
    """The outcome with every line longer than 8 bytes read as a long line (a
    common.LongRow, 4 bytes at a time; OBJ continuations joined 4 bytes at a time),
    and with the bulk parse of its pieces switched off when not `fast`."""
    with ExitStack() as stack:
        for target in (mock.patch.object(common, "LONG_LINE", 8), mock.patch.object(common, "PIECE", 4),
                       mock.patch.object(obj, "_STEP", 4)):
            stack.enter_context(target)
        return outcome(ext, data) if fast else slow_only(ext, data)


@pytest.mark.slow
@settings(max_examples=1500, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(mutated())
def test_long_lines_read_piece_by_piece_as_short_ones_are_read(case):
    """Issue 20: lines past common.LONG_LINE are never split whole but read in pieces,
    in bulk where the pieces allow; they give the same model or the same message."""
    ext, data = case
    expected = outcome(ext, data)
    assert long_lines(ext, data) == expected
    assert long_lines(ext, data, fast=False) == expected
