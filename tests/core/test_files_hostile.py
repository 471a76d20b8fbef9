"""Files made to hurt (issue 20): numbers that backtrack, headers that compare each
element with all before it, integers past Python's int-from-text limit, binary list
lengths past the end, signalling NaNs.  Every one is read or refused with a
ModelFormatError naming its line (or, in binary PLY data, its element and row), in
time linear in the file's size."""

import struct
import time
import tracemalloc

import pytest

import durer_core as dc
from durer_core.files import Reading, common, parse_bytes

# -- adversarial numbers: time linear in the size ------------------------------------
#: Each family: its name and a token of about n bytes that a number parser may chew on.
FAMILIES = {
    "digits then a letter": lambda n: b"1" * n + b"x",
    "digits": lambda n: b"1" * n,
    "point and digits then a letter": lambda n: b"1." + b"1" * n + b"x",
    "signs": lambda n: b"+-" * (n // 2),
    "points": lambda n: b"." * n,
    "long exponent": lambda n: b"1e" + b"1" * n,
    "long exponent then a letter": lambda n: b"1e" + b"1" * n + b"x",
    "all parts then a letter": lambda n: (b"1" * (n // 3) + b"." + b"1" * (n // 3) + b"e"
                                          + b"1" * (n // 3) + b"x"),
    "letters": lambda n: b"a" * n,
    "digits and signs": lambda n: b"1-" * (n // 2),
}

TRI = b"3 0 1 2"


def _ply(rows: bytes, face: bytes) -> bytes:
    return (b"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            b"property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
            + rows + face + b"\n")


#: Each place a number is read: (extension, the file with the token at that place).
PLACES = {
    "obj v": (".obj", lambda t: b"v 0 " + t + b" 1\nv 1 0 1\nv 0 1 1\nf 1 2 3\n"),
    "obj f": (".obj", lambda t: b"v 0 0 1\nv 1 0 1\nv 0 1 1\nf 1 2 " + t + b"\n"),
    "off vertex": (".off", lambda t: b"OFF\n3 1 0\n0 " + t + b" 1\n1 0 1\n0 1 1\n" + TRI + b"\n"),
    "off face": (".off", lambda t: b"OFF\n3 1 0\n0 0 1\n1 0 1\n0 1 1\n3 0 1 " + t + b"\n"),
    "off counts": (".off", lambda t: b"OFF\n3 " + t + b" 0\n0 0 1\n1 0 1\n0 1 1\n"),
    "ply vertex": (".ply", lambda t: _ply(b"0 " + t + b" 1\n1 0 1\n0 1 1\n", TRI)),
    "ply face": (".ply", lambda t: _ply(b"0 0 1\n1 0 1\n0 1 1\n", b"3 0 1 " + t)),
    "tagged vertex": (".durer", lambda t: b"vertTable:\n0 0 " + t + b" 1\n"),
    "tagged edge": (".durer", lambda t: b"vertTable:\n0 0 0 1\n1 1 0 1\nedgeTable:\n0 0 " + t + b"\n"),
    "tagged count": (".durer", lambda t: b"nVerts: " + t + b"\nvertTable:\n0 0 0 1\n"),
}


def outcome(data: bytes, ext: str) -> str:
    """"model" or the message; anything but a ModelFormatError escapes and fails."""
    try:
        parse_bytes(data, ext, "h" + ext)
    except dc.ModelFormatError as e:
        assert e.line is not None
        return str(e)
    return "model"


def best_time(fn, repeat=5) -> float:
    """The least CPU time of this process over `repeat` calls: on a shared machine,
    time spent waiting for a core is not the reader's."""
    times = []
    for _ in range(repeat):
        t = time.process_time()
        fn()
        times.append(time.process_time() - t)
    return min(times)


def test_every_family_at_every_place_is_read_or_refused_with_a_line():
    for ext, make in PLACES.values():
        for family in FAMILIES.values():
            outcome(make(family(5000)), ext)


@pytest.mark.slow
@pytest.mark.parametrize("place", PLACES)
def test_adversarial_numbers_take_time_linear_in_their_length(place):
    """Four times the bytes may take at most eight times as long (quadratic: 16x);
    the old pattern took 5 s for 4000 digits."""
    ext, make = PLACES[place]
    for name, family in FAMILIES.items():
        small, big = make(family(100_000)), make(family(400_000))
        t_small = best_time(lambda d=small: outcome(d, ext))
        t_big = best_time(lambda d=big: outcome(d, ext))
        assert t_big <= 8 * t_small + 0.02, (name, t_small, t_big)


def ply_header_of_empty_elements(n: int) -> bytes:
    return (b"ply\nformat ascii 1.0\n" + b"".join(b"element e%d 0\nproperty int a\n" % k for k in range(n))
            + b"element vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
              b"end_header\n0 0 1\n")


@pytest.mark.slow
def test_a_ply_header_of_many_elements_is_read_and_a_second_element_of_a_name_refused():
    assert outcome(ply_header_of_empty_elements(2000), ".ply") == "model"
    data = ply_header_of_empty_elements(2000).replace(b"element e1999 0", b"element e7 0")
    assert outcome(data, ".ply") == "h.ply:4001: a second element 'e7' (expected each element once)"


@pytest.mark.slow
def test_a_ply_header_takes_time_linear_in_its_elements():
    """15 000 empty elements took 7 s when each was compared with all before it."""
    small, big = ply_header_of_empty_elements(5_000), ply_header_of_empty_elements(20_000)
    t_small = best_time(lambda: outcome(small, ".ply"))
    t_big = best_time(lambda: outcome(big, ".ply"))
    assert t_big <= 8 * t_small + 0.02, (t_small, t_big)


# -- integers past Python's 4300-digit limit on int(text) ----------------------------
LONG = b"7" * 5000
SHOWN = "77777777777777777777... (5000 digits)"


@pytest.mark.parametrize("ext, data, line, reason", [
    (".obj", b"v 0 0 1\nv 1 0 1\nv 0 1 1\nf 1 2 " + LONG + b"\n", 4,
     f"'f' names vertex {SHOWN}, but only 3 vertices are defined above this line"),
    (".obj", b"v 0 0 1\nv 1 0 1\nv 0 1 1\nl 1 -" + LONG + b"\n", 4,
     f"'l' names vertex -{SHOWN}, but only 3 vertices are defined above this line"),
    (".off", b"OFF\n" + LONG + b" 1 0\n0 0 1\n", 2,
     f"the counts claim {SHOWN} vertices and 1 face, but only 1 line follow (expected one line "
     f"for each)"),
    (".off", b"OFF\n3 1 0\n0 0 1\n1 0 1\n0 1 1\n3 0 1 " + LONG + b"\n", 6,
     f"face 0 names vertex {SHOWN}, but there are 3 vertices (0\u20132)"),
    (".off", b"OFF\n3 1 0\n0 0 1\n1 0 1\n0 1 1\n" + LONG + b" 0 1 2\n", 6,
     f"face 0 says {SHOWN} vertices but lists 3 (expected {SHOWN} indices)"),
    (".ply", b"ply\nformat ascii 1.0\nelement vertex " + LONG + b"\nproperty float x\n"
             b"property float y\nproperty float z\nend_header\n0 0 1\n", 3,
     f"element vertex {SHOWN} claims more rows than the file can hold (2 lines after the header)"),
    (".ply", _ply(b"0 0 1\n1 0 1\n0 1 1\n", b"3 0 1 " + LONG), 13,
     f"face 0 names vertex {SHOWN}, but the vertex element has 3 vertices (0\u20132)"),
    (".ply", _ply(b"0 0 1\n1 0 1\n0 1 1\n", LONG + b" 0 1 2"), 13,
     f"face 0 says its list has {SHOWN} items but only 3 follow (expected {SHOWN})"),
    (".durer", b"nVerts: " + LONG + b"\nvertTable:\n0 0 0 1\n", 1,
     f"nVerts: {SHOWN} claims more rows than the whole file has lines (3)"),
    (".durer", b"vertTable:\n" + LONG + b" 0 0 1\n", 2,
     f"the vertTable row index {SHOWN} is out of order (expected 0: rows are numbered 0, 1, 2, ... "
     f"in order)"),
    (".durer", b"vertTable:\n0 0 0 1\n1 1 0 1\nedgeTable:\n0 0 " + LONG + b"\n", 5,
     f"edge 0 names vertex {SHOWN}, but the vertTable has 2 vertices (0\u20131)"),
])
def test_an_integer_of_5000_digits_is_a_format_error_naming_its_line(ext, data, line, reason):
    assert outcome(data, ext) == f"h{ext}:{line}: {reason}"


def test_leading_zeros_do_not_count_as_digits():
    """int(text) counts them against its limit; a number is as long as its value."""
    m = parse_bytes(b"v 0 0 1\nv 1 0 1\nv 0 1 1\nf 1 2 " + b"0" * 5000 + b"3\n", ".obj")
    assert m.faces[0].tolist() == [0, 1, 2]
    assert common.parse_int(b"-" + b"0" * 5000) == 0
    assert common.parse_int(b"+" + b"0" * 10 + b"9" * 40) == int("9" * 40)
    big = common.parse_int(b"-" + b"9" * 41)
    assert big < -int("9" * 40) and str(big) == f"-{'9' * 20}... (41 digits)"


# -- binary PLY list lengths past the end --------------------------------------------
def _binary_face_ply(count_type: str, fmt: str, n: int) -> bytes:
    head = (f"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
            f"property float y\nproperty float z\nelement face 1\n"
            f"property list {count_type} int vertex_indices\nend_header\n").encode()
    return head + struct.pack("<9f", 0, 0, 1, 1, 0, 1, 0, 1, 1) + struct.pack("<" + fmt + "3i", n, 0, 1, 2)


@pytest.mark.parametrize("count_type, fmt, n", [("uint", "I", 0x20000000), ("uint", "I", 0xFFFFFFFF),
                                                ("int", "i", 0x7FFFFFFF), ("ushort", "H", 0xFFFF)])
def test_a_binary_list_longer_than_the_file_names_the_element_and_row(count_type, fmt, n):
    with pytest.raises(dc.ModelFormatError) as info:
        parse_bytes(_binary_face_ply(count_type, fmt, n), ".ply", "h.ply")
    assert info.value.line is None
    assert info.value.reason == "the file ends inside face 0 (expected 1 face rows)"


# -- signalling NaNs in binary PLY ---------------------------------------------------
SNAN32 = struct.pack("<I", 0x7F800001)       # float32 bits that numpy warns about in a cast


def test_a_signalling_nan_coordinate_is_a_clean_error():
    """Found by fuzzing: casting float32 bits of a signalling NaN to float64 gave
    'RuntimeWarning: invalid value encountered in cast' from ply.py."""
    data = _binary_face_ply("uchar", "B", 3)
    i = data.index(b"end_header\n") + len(b"end_header\n") + 4        # vertex 0's y
    with pytest.raises(dc.ModelFormatError) as info:
        parse_bytes(data[:i] + SNAN32 + data[i + 4:], ".ply", "h.ply")
    assert info.value.reason == ("vertex 0 has the coordinates (0.0, nan, 1.0) (expected finite "
                                 "numbers of magnitude at most 1e300) (in the binary vertex data)")


def test_a_signalling_nan_vertex_index_is_a_clean_error():
    data = _binary_face_ply("uchar", "B", 3).replace(b"uchar int vertex", b"uchar float vertex")
    end = len(data) - 12
    data = data[:end] + struct.pack("<2f", 0, 1) + SNAN32
    with pytest.raises(dc.ModelFormatError) as info:
        parse_bytes(data, ".ply", "h.ply")
    assert info.value.reason == ("the face element holds a vertex index that is not a whole number "
                                 "(in the binary face data)")


# -- very long lines -----------------------------------------------------------------
MB = 1 << 20
LINE = 16 * MB
TRI_OBJ = b"v 0 0 1\nv 1 0 1\nv 0 1 1\n"
TRI_OFF = b"OFF\n3 1 0\n0 0 1\n1 0 1\n0 1 1\n"
PLY_HEAD = (b"ply\nformat ascii 1.0\n%belement vertex 3\nproperty float x\nproperty float y\n"
            b"property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n"
            b"0 0 1\n1 0 1\n0 1 1\n")


def _indices(n_bytes: int) -> bytes:
    """" 0 1 2 0 1 2 ..." of about n_bytes: the worst case for memory, 2 bytes an index."""
    return b" 0 1 2" * (n_bytes // 6)


#: A 16 MB line of each kind the issue names, and what reading the file gives.
N_FACE = 3 * (LINE // 6) + 1                 # the indices of _indices(LINE), and one more
LONG_LINES = {
    "obj f, refused at its end": (
        ".obj", TRI_OBJ + b"f" + _indices(LINE).replace(b"0", b"3") + b" 4\n",
        "h.obj:4: 'f' names vertex 4, but only 3 vertices are defined above this line"),
    "obj continuations": (
        ".obj", TRI_OBJ + b"f 1 2 3" + b" \\\n" * (LINE // 3) + b"\n", "model"),
    "tagged face row, refused at its end": (
        ".durer", b"vertTable:\n0 0 0 1\n1 1 0 1\n2 0 1 1\nfaceTable:\n0" + _indices(LINE) + b" 3\n",
        "h.durer:6: face 0 names vertex 3, but the vertTable has 3 vertices (0\u20132)"),
    "tagged vertTable row": (
        ".durer", b"vertTable:\n0 0 0 1" + b" 1" * (LINE // 2) + b"\n",
        f"h.durer:2: a vertTable row has {4 + LINE // 2} fields (expected 4: index x y z)"),
    "off face, refused at its end": (
        ".off", TRI_OFF + b"%d" % N_FACE + _indices(LINE) + b" 3\n",
        "h.off:6: face 0 names vertex 3, but there are 3 vertices (0\u20132)"),
    "ply comment": (
        ".ply", PLY_HEAD % (b"comment" + b" a" * (LINE // 2) + b"\n") + b"3 0 1 2\n", "model"),
    "ply face, refused at its end": (
        ".ply", PLY_HEAD % b"" + b"%d" % N_FACE + _indices(LINE) + b" 3\n",
        "h.ply:13: face 0 names vertex 3, but the vertex element has 3 vertices (0\u20132)"),
}


@pytest.mark.slow
@pytest.mark.parametrize("kind", LONG_LINES)
def test_a_16_mb_line_reports_progress_can_be_cancelled_and_takes_little_memory(kind):
    """At least one progress call per 8 MB, Cancel honoured inside the line, and a
    traced peak of at most 4 times the line (a 100 MB OFF face took 1.4 GB)."""
    ext, data, expected = LONG_LINES[kind]
    calls = []
    reading = Reading("h" + ext, len(data), lambda done, total: calls.append(done))
    tracemalloc.start()
    try:
        try:
            parse_bytes(data, ext, "h" + ext, reading)
            got = "model"
        except dc.ModelFormatError as e:
            got = str(e)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert got == expected
    assert peak <= 4 * LINE, peak / LINE
    assert len(calls) >= 2 + len(data) // (8 * MB), calls
    # the second call cancels, and it comes while the line is being read
    stops = []

    def stop(done, total):
        stops.append(done)
        return len(stops) < 2
    with pytest.raises(dc.Cancelled):
        parse_bytes(data, ext, "h" + ext, Reading("h" + ext, len(data), stop))
    assert len(stops) == 2 and stops[1] < len(data)
