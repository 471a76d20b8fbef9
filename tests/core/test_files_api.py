"""load_model / save_model / ModelFormatError as the app sees them: extensions,
file-system errors, the save round trip (bit for bit) and atomic saving."""

import os
import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import durer_core as dc
from durer_core.files import tagged

from ..scenes import MODELS
from .solids import closed_parts


def test_exported_from_the_core():
    assert {"load_model", "save_model", "ModelFormatError"} <= set(dc.__all__)
    assert issubclass(dc.ModelFormatError, ValueError)


def test_error_attributes_message_and_pickle():
    e = dc.ModelFormatError("a/cube.durer", 27, "edge 11 names vertex 8 (expected 0\u20137)")
    assert (e.path, e.line) == ("a/cube.durer", 27)
    assert str(e) == "a/cube.durer:27: edge 11 names vertex 8 (expected 0\u20137)"
    assert str(dc.ModelFormatError("x.ply", None, "truncated")) == "x.ply: truncated"
    e2 = pickle.loads(pickle.dumps(e))
    assert (type(e2), e2.path, e2.line, str(e2)) == (dc.ModelFormatError, e.path, e.line, str(e))


def test_unknown_extension_names_the_known_ones(tmp_path):
    p = tmp_path / "cube.stl"
    p.write_text("solid cube\n")
    with pytest.raises(dc.ModelFormatError) as info:
        dc.load_model(p)
    assert info.value.line is None
    for ext in (".durer", ".txt", ".obj", ".off", ".ply"):
        assert ext in str(info.value)


def test_missing_file_directory_and_permission_are_os_errors(tmp_path):
    with pytest.raises(FileNotFoundError):
        dc.load_model(tmp_path / "nothing.durer")
    (tmp_path / "dir.obj").mkdir()
    with pytest.raises(IsADirectoryError):
        dc.load_model(tmp_path / "dir.obj")


def test_no_permission_is_a_permission_error(tmp_path, monkeypatch):
    p = tmp_path / "secret.off"
    p.write_text("OFF\n1 0 0\n0 0 1\n")
    # CI runs as root, who may read anything: make the open refuse as the OS would
    import builtins
    real_open = builtins.open

    def refusing_open(file, *args, **kwargs):
        if os.fspath(file) == str(p):
            raise PermissionError(13, "Permission denied", str(p))
        return real_open(file, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", refusing_open)
    with pytest.raises(PermissionError):
        dc.load_model(p)


def test_path_may_be_str_or_pathlike(tmp_path):
    p = tmp_path / "c.durer"
    dc.save_model(dc.cube(), str(p))
    assert dc.load_model(str(p)) == dc.load_model(p) == dc.cube()


# -- save_model ---------------------------------------------------------------------
def test_save_refuses_other_extensions_and_empty_models(tmp_path):
    with pytest.raises(ValueError, match=r"\.durer or \.txt"):
        dc.save_model(dc.cube(), tmp_path / "cube.obj")
    with pytest.raises(ValueError, match="no vertices"):
        dc.save_model(dc.Model(np.zeros((0, 3)), np.zeros((0, 2), int)), tmp_path / "e.durer")
    assert list(tmp_path.iterdir()) == []


def test_saved_cube_reads_like_the_book(tmp_path):
    p = tmp_path / "cube.durer"
    dc.save_model(dc.cube(), p)
    lines = p.read_text().splitlines()
    assert lines[1:5] == ["name: cube", "nVerts: 8", "vertTable:", "0 -0.5 -0.5 2.5"]
    assert "11 7 4" in lines and "faceTable:" in lines
    assert dc.load_model(p) == dc.cube()


def test_save_and_load_round_trip_is_bit_for_bit(tmp_path):
    v = np.array([[0.1, -0.0, 5e-324], [1e300, -1e300, 2.5], [1 / 3, np.nextafter(1, 2), 3.0]])
    m = dc.Model(v, [(0, 1), (2, 1), (1, 0)], [(0, 1, 2), (2, 1, 0)],
                 name="  #1 \\ cube\nwith\ttab \u2028 \ud800 \U0001F600 ")
    p = tmp_path / "m.txt"
    dc.save_model(m, p)
    text = p.read_bytes()
    assert text.count(b"\n") == len(text.splitlines())          # the name is one line
    assert b"#1" not in text
    back = dc.load_model(p)
    assert back == m and back.name == m.name
    assert back.vertices.view(np.int64).tolist() == m.vertices.view(np.int64).tolist()


names = st.text(st.characters(codec=None), max_size=20)
coords = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e300, max_value=1e300)


@st.composite
def models(draw):
    n = draw(st.integers(1, 6))
    v = draw(st.lists(st.tuples(coords, coords, coords), min_size=n, max_size=n))
    pair = st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)).filter(lambda p: p[0] != p[1])
    e = draw(st.lists(pair, max_size=8)) if n > 1 else []
    faces = draw(st.lists(st.lists(st.integers(0, n - 1), min_size=3, max_size=5), max_size=3))
    return dc.Model(v, np.array(e, dtype=np.int64).reshape(-1, 2), faces, name=draw(names))


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(models())
def test_round_trip_property(m):
    data = tagged.write(m)
    from durer_core.files import parse_bytes
    back = parse_bytes(data, ".durer", "m.durer")
    assert back == m
    assert back.vertices.view(np.int64).tolist() == m.vertices.view(np.int64).tolist()


@pytest.mark.slow
@settings(max_examples=200, deadline=None)
@given(st.text(max_size=30))
def test_name_escaping_is_one_line_without_hash_and_inverts(name):
    esc = tagged.escape_name(name)
    assert "\n" not in esc and "\r" not in esc and "#" not in esc
    assert esc == esc.strip()
    assert tagged.unescape_name(esc) == name


def test_failed_save_leaves_the_old_file(tmp_path, monkeypatch):
    p = tmp_path / "cube.durer"
    dc.save_model(dc.cube(), p)
    before = p.read_bytes()

    def full_disk(fd):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(os, "fsync", full_disk)
    other = dc.cube().translated((1, 0, 0))
    with pytest.raises(OSError, match="No space"):
        dc.save_model(other, p)
    assert p.read_bytes() == before
    assert sorted(x.name for x in tmp_path.iterdir()) == ["cube.durer"]     # no temp left


def test_save_replaces_and_keeps_a_normal_file_mode(tmp_path):
    p = tmp_path / "cube.durer"
    dc.save_model(dc.cube(), p)
    umask = os.umask(0)
    os.umask(umask)
    assert p.stat().st_mode & 0o777 == 0o666 & ~umask
    dc.save_model(dc.cube().translated((0, 0, 1)), p)
    assert dc.load_model(p).vertices[0].tolist() == [-0.5, -0.5, 3.5]


def test_save_into_a_missing_directory_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        dc.save_model(dc.cube(), tmp_path / "no" / "cube.durer")


# -- the shipped models ------------------------------------------------------------
SHIPPED = sorted(p for p in MODELS.iterdir() if p.suffix.lower() in dc.MODEL_SUFFIXES)


def test_models_directory_has_the_exercise_models():
    names = {p.name for p in SHIPPED}
    assert {"cube.durer", "book-sample.durer", "prism.durer", "tetrahedron.durer",
            "box-1x2x3.durer"} <= names
    assert {p.suffix for p in SHIPPED} >= {".durer", ".obj", ".off", ".ply"}


@pytest.mark.slow
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_every_shipped_model_loads_and_sits_in_front_of_the_eye(path):
    m = dc.load_model(path)
    assert len(m.vertices) and len(m.edges)
    if path.name in ("book-sample.durer", "spot.obj"):
        # eye-centred, as printed or as distributed: the window places them
        assert m.vertices[:, 2].min() < 0 < m.vertices[:, 2].max()
    else:
        assert m.vertices[:, 2].min() > 0
    # Faces wind counter-clockwise seen from outside: every face-bearing part is
    # closed, each edge once each way, and encloses a positive volume (shapes that
    # are not convex, like the lute, are why a centroid test would not do)
    for part in closed_parts(m):
        assert part.unpaired == [], (path.name, part.unpaired[:3])
        assert part.volume > 0, (path.name, part.volume)


def test_box_is_1_by_2_by_3():
    m = dc.load_model(MODELS / "box-1x2x3.durer")
    v = m.vertices
    assert (v.max(axis=0) - v.min(axis=0)).tolist() == [1.0, 2.0, 3.0]
    assert len(m.edges) == 12 and len(m.faces) == 6


def test_a_missing_or_folder_path_without_a_known_extension_is_an_os_error(tmp_path):
    with pytest.raises(FileNotFoundError):
        dc.load_model(tmp_path / "cub")              # a mistyped name, no extension
    with pytest.raises(FileNotFoundError):
        dc.load_model(tmp_path / "cube.stl")
    with pytest.raises(IsADirectoryError):
        dc.load_model(tmp_path)
