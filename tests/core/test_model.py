"""Model: conversion, refusals, immutability, transforms, the book's cube."""

import numpy as np
import pytest

import durer_core as dc

CUBE_V = [(-.5, -.5, 2.5), (-.5, .5, 2.5), (.5, .5, 2.5), (.5, -.5, 2.5),
          (-.5, -.5, 3.5), (-.5, .5, 3.5), (.5, .5, 3.5), (.5, -.5, 3.5)]
CUBE_E = [(0, 1), (1, 2), (2, 3), (3, 0), (0, 4), (1, 5), (2, 6), (3, 7),
          (4, 5), (5, 6), (6, 7), (7, 4)]


def test_cube_is_the_books_tables():
    m = dc.cube()
    assert m.vertices.tolist() == [list(v) for v in CUBE_V]
    assert m.edges.tolist() == [list(e) for e in CUBE_E]
    assert m.faces[0].tolist() == [0, 1, 2, 3]
    assert len(m.faces) == 6
    assert m.vertices.dtype == np.float64 and m.edges.dtype == np.int64


def test_cube_faces_wind_counter_clockwise_seen_from_outside():
    m = dc.cube()
    centre = m.vertices.mean(axis=0)
    seen = set()
    for f in m.faces:
        p = m.vertices[f]
        n = np.cross(p[1] - p[0], p[2] - p[0])
        assert np.dot(n, p.mean(axis=0) - centre) > 0, f.tolist()
        seen.add(tuple(np.sign(n).astype(int)))
    assert len(seen) == 6                       # one face per side
    # every face edge is a cube edge
    edges = {frozenset(e) for e in CUBE_E}
    for f in m.faces:
        for a, b in zip(f, np.roll(f, -1), strict=True):
            assert frozenset((int(a), int(b))) in edges


def test_conversion_and_read_only():
    m = dc.Model([[0, 0, 1], [1, 2, 3]], [[0, 1]], faces=None, name="pair")
    assert m.vertices.dtype == np.float64 and m.vertices.shape == (2, 3)
    assert m.edges.dtype == np.int64 and m.edges.shape == (1, 2)
    assert m.faces == () and m.name == "pair"
    with pytest.raises(ValueError):
        m.vertices[0, 0] = 5
    with pytest.raises(ValueError):
        m.edges[0, 0] = 1
    with pytest.raises(AttributeError):
        m.name = "other"


def test_input_arrays_are_copied():
    v = np.array([[0.0, 0, 1], [1, 1, 1]])
    m = dc.Model(v, [[0, 1]])
    v[0, 0] = 99
    assert m.vertices[0, 0] == 0


@pytest.mark.parametrize("edges", [[], np.zeros((0,), dtype=int), np.zeros((0, 2))])
def test_no_edges(edges):
    m = dc.Model([[0, 0, 1]], edges)
    assert m.edges.shape == (0, 2)


def test_empty_model():
    m = dc.Model([], [])
    assert m.vertices.shape == (0, 3) and m.edges.shape == (0, 2)
    assert m.rotated("xy", 0.3) is m


def test_duplicate_edges_are_kept():
    m = dc.Model([[0, 0, 1], [1, 0, 1]], [[0, 1], [1, 0], [0, 1]])
    assert m.edges.tolist() == [[0, 1], [1, 0], [0, 1]]


def test_faces_become_int_arrays():
    m = dc.Model([[0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1]], [], faces=[[0, 1, 2], (1, 3, 2)])
    assert all(f.dtype == np.int64 for f in m.faces)
    assert [f.tolist() for f in m.faces] == [[0, 1, 2], [1, 3, 2]]
    with pytest.raises(ValueError):
        m.faces[0][0] = 2


@pytest.mark.parametrize("vertices, edges, faces, words", [
    ([[0, 0]], [], None, "shape (n, 3)"),
    ([0, 0, 1], [], None, "shape (n, 3)"),
    ([[0, 0, 1], [0, np.nan, 1]], [], None, "vertex 1 has a non-finite"),
    ([[0, 0, 1], [np.inf, 0, 1]], [], None, "vertex 1 has a non-finite"),
    ([[0, 0, 1], [2e300, 0, 1]], [], None, "vertex 1 has a coordinate beyond"),
    ([[0, 0, 1]], [[0, 1, 2]], None, "shape (m, 2)"),
    ([[0, 0, 1], [1, 0, 1]], [[0, 1], [1, 2]], None, "edge 1 names vertex 2, but the model has 2 vertices"),
    ([[0, 0, 1], [1, 0, 1]], [[0, -1]], None, "edge 0 names vertex -1"),
    ([[0, 0, 1], [1, 0, 1]], [[0, 1], [1, 1]], None, "edge 1 joins vertex 1 to itself"),
    ([[0, 0, 1], [1, 0, 1]], [[0, 0.5]], None, "whole numbers"),
    ([[0, 0, 1], [1, 0, 1], [0, 1, 1]], [], [[0, 1]], "face 0 must list at least 3"),
    ([[0, 0, 1], [1, 0, 1], [0, 1, 1]], [], [[0, 1, 2], [0, 1, 3]], "face 1 names vertex 3"),
])
def test_refusals_say_what_and_which(vertices, edges, faces, words):
    with pytest.raises(ValueError) as info:
        dc.Model(vertices, edges, faces)
    assert words in str(info.value)


def test_magnitude_limit_is_inclusive():
    m = dc.Model([[1e300, -1e300, 1e300]], [])
    assert m.vertices[0, 0] == 1e300


def test_plane_rotation_matrices():
    c, s = np.cos(0.3), np.sin(0.3)
    assert np.array_equal(dc.plane_rotation("xy", 0.3), [[c, -s, 0], [s, c, 0], [0, 0, 1]])
    assert np.array_equal(dc.plane_rotation("yz", 0.3), [[1, 0, 0], [0, c, -s], [0, s, c]])
    assert np.array_equal(dc.plane_rotation("xz", 0.3), [[c, 0, -s], [0, 1, 0], [s, 0, c]])
    with pytest.raises(ValueError, match="plane"):
        dc.plane_rotation("zx", 0.1)
    with pytest.raises(ValueError, match="finite"):
        dc.plane_rotation("xy", float("nan"))


def test_rotated_xy_follows_the_formula_about_the_box_centre():
    m = dc.cube()
    t = 0.05
    r = m.rotated("xy", t)
    c = np.array([0.0, 0.0, 3.0])
    q = m.vertices - c
    want = np.stack([q[:, 0] * np.cos(t) - q[:, 1] * np.sin(t),
                     q[:, 0] * np.sin(t) + q[:, 1] * np.cos(t), q[:, 2]], axis=1) + c
    assert np.allclose(r.vertices, want, rtol=0, atol=1e-15)
    assert r.edges is not m.edges or np.array_equal(r.edges, m.edges)
    assert np.array_equal(r.edges, m.edges) and r.name == m.name
    assert np.array_equal(m.vertices, np.array(CUBE_V))       # the original is untouched


def test_rotated_about_a_given_centre():
    m = dc.Model([[1, 0, 5], [2, 0, 5]], [[0, 1]])
    r = m.rotated("xy", np.pi / 2, center=(0, 0, 0))
    assert np.allclose(r.vertices, [[0, 1, 5], [0, 2, 5]], atol=1e-15)


def test_transformed_with_any_matrix():
    m = dc.Model([[1, 2, 3], [3, 2, 1]], [[0, 1]])
    r = m.transformed(np.diag([2.0, 1.0, 1.0]))           # centre (2, 2, 2)
    assert r.vertices.tolist() == [[0, 2, 3], [4, 2, 1]]
    with pytest.raises(ValueError):
        m.transformed(np.eye(2))


def test_bounding_box_centre_cannot_overflow():
    m = dc.Model([[1e300, 1e300, 1e300], [9e299, -1e300, 1e300]], [])
    c = m.bounding_box_center()
    assert np.isfinite(c).all()
    assert c.tolist() == [9.5e299, 0.0, 1e300]
    # a turn that carries a vertex past the limit is refused, not overflowed
    with pytest.raises(ValueError, match="beyond"):
        m.rotated("xy", 0.01)
    r = dc.Model(m.vertices / 16, []).rotated("xy", 0.01)
    assert np.isfinite(r.vertices).all()


def test_equality():
    assert dc.cube() == dc.cube()
    assert dc.cube() != dc.cube().rotated("xy", 0.1)


def test_arrays_cannot_be_made_writable_again():
    m = dc.cube()
    for a in (m.vertices, m.edges, m.faces[0], m.faces[0].base):
        with pytest.raises(ValueError):
            a.setflags(write=True)
    with pytest.raises(AttributeError):
        del m.vertices


@pytest.mark.parametrize("vertices, edges", [
    (np.zeros((4, 0)), []), (np.zeros((0, 5)), []),
    ([[0, 0, 1]], np.zeros((5, 0))), ([[0, 0, 1]], np.zeros((0, 3))),
])
def test_empty_arrays_of_the_wrong_shape_are_refused(vertices, edges):
    with pytest.raises(ValueError, match="shape"):
        dc.Model(vertices, edges)


@pytest.mark.parametrize("edges", [[[0, 1e20]], [[0, 2 ** 63]], np.array([[0, 2 ** 64 - 1]], np.uint64)])
def test_huge_indices_are_refused_without_a_numpy_warning(edges):
    with pytest.raises(ValueError, match="far too large"):
        dc.Model([[0, 0, 1], [0, 1, 1]], edges)


@pytest.mark.parametrize("vertices", [[[10 ** 400, 0, 1]], np.array([[1j, 0, 1]]), [[1j, 0, 1]]])
def test_coordinates_that_are_not_real_floats_are_refused(vertices):
    with pytest.raises(ValueError):
        dc.Model(vertices, [])


def test_odd_but_valid_inputs():
    v = np.asfortranarray(np.array([[0, 0, 1], [1, 2, 3], [3, 2, 1]], dtype=np.float32))
    m = dc.Model(v[::1], np.array([[0, 1], [1, 2]], dtype=np.uint8))
    assert m.vertices.dtype == np.float64 and m.edges.dtype == np.int64
    assert m.vertices.flags.c_contiguous
    assert dc.Model([[True, False, True]], []).vertices.tolist() == [[1, 0, 1]]


def test_bounding_box_centre_of_subnormal_points():
    m = dc.Model([(5e-324, 5e-324, 5e-324)], [])
    assert m.bounding_box_center().tolist() == [5e-324] * 3
    assert m.rotated("xy", 1.0).vertices.tolist() == m.vertices.tolist()


def test_face_runs_give_the_same_model_as_a_list_of_faces():
    from durer_core.model import FaceRuns
    v = [[0, 0, 1], [1, 0, 1], [1, 1, 1], [0, 1, 1], [0.5, 0.5, 2]]
    runs = FaceRuns([0, 1, 2, 3, 0, 1, 4], [4, 3])
    assert [f.tolist() for f in runs] == [[0, 1, 2, 3], [0, 1, 4]] and len(runs) == 2
    a = dc.Model(v, [], runs)
    b = dc.Model(v, [], [[0, 1, 2, 3], [0, 1, 4]])
    assert a == b
    with pytest.raises(ValueError, match="face 1 must list at least 3"):
        dc.Model(v, [], FaceRuns([0, 1, 2, 0, 1], [3, 2]))
    with pytest.raises(ValueError, match="face 1 names vertex 5"):
        dc.Model(v, [], FaceRuns([0, 1, 2, 0, 1, 5], [3, 3]))
    with pytest.raises(ValueError, match="add up"):
        FaceRuns([0, 1, 2], [4])


def test_faces_may_come_from_a_generator():
    v = [[0, 0, 1], [1, 0, 1], [1, 1, 1]]
    m = dc.Model(v, [], (f for f in [[0, 1, 2], [2, 1, 0]]))
    assert [f.tolist() for f in m.faces] == [[0, 1, 2], [2, 1, 0]]


def test_a_moved_model_shares_the_validated_topology():
    """Rotating, transforming or translating checks the new coordinates only: the edges
    and faces are the source's own read-only arrays, not copies validated again."""
    m = dc.cube()
    for moved in (m.rotated("xy", 0.3), m.translated([1, 2, 3]),
                  m.transformed(np.diag([2.0, 1.0, 0.5]))):
        assert moved.edges is m.edges and moved.faces is m.faces
        assert moved.name == m.name and not moved.vertices.flags.writeable
        assert moved == dc.Model(moved.vertices, m.edges, m.faces, m.name)
        assert moved.max_abs == float(np.abs(moved.vertices).max())
    with pytest.raises(ValueError, match="beyond 1e\\+300"):
        dc.Model([[1e300, 0, 1], [0, 0, 1]], [[0, 1]]).translated([1e300, 0, 0])


def test_the_box_centre_is_computed_once_and_handed_out_as_a_copy():
    m = dc.cube().translated([1, 2, 3])
    c = m.bounding_box_center()
    assert np.array_equal(c, (m.vertices.min(axis=0) + m.vertices.max(axis=0)) / 2)
    c[:] = 99                                     # the caller's copy, not the model's
    assert np.array_equal(m.bounding_box_center(), [1, 2, 6])


def test_a_drawings_bounds_hold_everything_drawn():
    m = dc.cube()
    d = dc.render(m.rotated("yz", 0.4))
    lo, hi = d.bounds()
    pts = np.concatenate([d.dots, d.segments.reshape(-1, 2)])
    assert np.array_equal(lo, pts.min(axis=0)) and np.array_equal(hi, pts.max(axis=0))
    assert d.bounds() is d.bounds()
    assert d.fill() == float((hi - lo).max() / d.scale)
    assert dc.render(m.translated([0, 0, -10])).bounds() is None


def test_a_nan_anywhere_shows_in_the_bounds():
    for where in ("dots", "segments"):
        arrays = dict(dots=np.zeros((3, 2)), dot_vertices=np.arange(3),
                      segments=np.ones((2, 2, 2)), segment_edges=np.arange(2),
                      segment_clipped=np.zeros((2, 2), bool))
        arrays[where] = arrays[where].copy()
        arrays[where].reshape(-1)[-1] = np.nan      # the last y of the last one
        lo, hi = dc.Drawing(**arrays).bounds()
        assert np.isnan(lo[1]) and np.isnan(hi[1])


def test_transformed_in_blocks_is_one_product_bit_for_bit():
    # more rows than a block (model.TRANSFORM_ROWS), and a remainder: the same numbers
    # as (v - c) @ M.T + c in one product
    from durer_core import model as model_module
    rng = np.random.default_rng(3)
    n = 2 * model_module.TRANSFORM_ROWS + 123
    v = rng.normal(0, 50, (n, 3))
    m = dc.Model(v, np.array([[0, 1]]))
    r = np.array([[0.3, -0.2, 0.93], [0.1, 0.97, 0.2], [-0.95, 0.05, 0.31]])
    c = np.array([1.5, -2.0, 3.0])
    assert np.array_equal(m.transformed(r, center=c).vertices, (v - c) @ r.T + c)
    assert np.array_equal(m.rotated("yz", 0.7).vertices,
                          (v - m.bounding_box_center()) @ dc.plane_rotation("yz", 0.7).T
                          + m.bounding_box_center())
