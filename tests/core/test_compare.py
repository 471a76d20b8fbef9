"""dc.compare_drawings, dc.sample_edges and dc.error_levels: two drawings of one scene,
item by item (durer_core/compare.py)."""

import math
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import durer_core as dc

from .oracle import interval, picture, point


def _drawing(segments, edges, dots=(), vertices=(), sources=None):
    segments = np.asarray(segments, float).reshape(-1, 2, 2)
    return dc.Drawing(np.asarray(dots, float).reshape(-1, 2), np.asarray(vertices, int),
                      segments, np.asarray(edges, int), np.zeros((len(segments), 2), bool),
                      100.0, segment_sources=sources)


def test_error_levels_are_decades_from_1e_16_to_10_mm():
    e = np.array([0.0, 1e-17, 1e-16, 5e-16, 1e-15, 3.1e-5, 1e-4, 1.0, 9.99, 10.0, 1e9, np.nan])
    assert dc.ERROR_LEVELS == 17
    assert dc.error_levels(e).tolist() == [0, 0, 0, 0, 1, 11, 12, 16, 16, 16, 16, -1]


def test_matched_segments_are_hausdorff_apart_whatever_the_ends_order():
    a = _drawing([[[0, 0], [10, 0]], [[0, 5], [4, 5]], [[1, 1], [2, 2]]], [0, 1, 3])
    # edge 0 reversed and 3 mm longer; edge 1 the same; edge 2 only in b; 3 only in a
    b = _drawing([[[13, 0], [0, 0]], [[0, 5], [4, 5]], [[7, 7], [8, 8]]], [0, 1, 2])
    c = dc.compare_drawings(a, b)
    assert c.segment_error[:2].tolist() == [3.0, 0.0]
    assert math.isnan(c.segment_error[2])
    assert c.segment_only.tolist() == [False, False, True]
    assert c.segment_match.tolist() == [0, 1, -1]
    assert c.segment_missing.tolist() == [False, False, True]
    assert (c.worst, c.one_side, c.edges_checked) == (3.0, 2, 4)


def test_a_sample_leaves_the_other_edges_unchecked_not_missing():
    a = _drawing([[[0, 0], [1, 0]], [[0, 0], [0, 1]]], [0, 5])
    b = _drawing([[[0, 0], [1, 1e-3]]], [0])
    c = dc.compare_drawings(a, b, checked_edges=[[0, 0], [0, 7]])
    assert c.segment_error[0] == pytest.approx(1e-3)
    assert math.isnan(c.segment_error[1]) and not c.segment_only[1]
    assert c.edges_checked == 2


def test_models_are_told_apart_by_their_sources():
    a = _drawing([[[0, 0], [1, 0]], [[0, 0], [2, 0]]], [0, 0], sources=[0, 1])
    b = _drawing([[[0, 0], [2, 0]], [[0, 0], [1, 0]]], [0, 0], sources=[1, 0])
    c = dc.compare_drawings(a, b)
    assert c.segment_error.tolist() == [0.0, 0.0]
    assert c.segment_match.tolist() == [1, 0]


def test_dots_by_vertex():
    a = _drawing([], [], dots=[[1, 1], [5, 5]], vertices=[0, 2])
    b = _drawing([], [], dots=[[1, 1 + 3e-5], [9, 9]], vertices=[0, 1])
    c = dc.compare_drawings(a, b)
    assert c.dot_error[0] == pytest.approx(3e-5)
    assert c.dot_only.tolist() == [False, True]
    assert c.dot_missing.tolist() == [False, True]
    d = dc.compare_drawings(a, b, dots=False)
    assert np.isnan(d.dot_error).all() and not d.dot_missing.any()


def test_float32_against_exact_is_its_rounding_as_the_fraction_oracle_says():
    rng = np.random.default_rng(3)
    v = rng.uniform(-2, 2, (40, 3)) + [0, 0, 1.5]
    e = rng.integers(0, 40, (60, 2))
    m = dc.Model(v, e[e[:, 0] != e[:, 1]])
    view = dc.View()
    d32 = dc.render(m, view, precision="float32")
    c = dc.compare_drawings(d32, dc.render(m, view, precision="exact"))
    assert c.one_side == 0 and len(d32.segments) > 10
    for i, e in enumerate(d32.segment_edges.tolist()):
        a, b = (tuple(F(x) for x in m.vertices[k].tolist()) for k in m.edges[e])
        t = interval(view, a, b)
        ends = np.array([[float(c) for c in picture(view, point(a, b, s))] for s in t])
        want = dc.segment_distance(d32.segments[i:i + 1], ends[None])[0]
        assert c.segment_error[i] == pytest.approx(want, rel=1e-6, abs=1e-15)
    assert 1e-9 < c.worst < 1e-3


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 300), st.lists(st.integers(0, 299), max_size=80),
       st.integers(1, 120))
def test_a_sample_takes_the_clipped_edges_first(m, clipped, limit):
    s = dc.sample_edges(m, np.array(clipped, int), limit)
    assert len(s) == min(m, limit) and (np.diff(s) > 0).all()
    assert ((s >= 0) & (s < m)).all()
    first = {c for c in clipped if c < m}
    if m > limit and len(first) <= limit:
        assert first <= set(s.tolist())
    assert np.array_equal(s, dc.sample_edges(m, np.array(clipped, int), limit))


def test_read_segments_says_what_is_wrong():
    segs, edges = dc.read_segments(([[[0, 0], [1, 1]]], [0]), 1)
    assert segs.dtype == np.float64 and edges.tolist() == [0]
    with pytest.raises(ValueError, match=r"\(k, 2, 2\)"):
        dc.read_segments((np.zeros((3, 2)), [0, 0, 0]), 1)
    with pytest.raises(ValueError, match="NaN or inf.*edge 1"):
        dc.read_segments(([[[0, 0], [1, 1]], [[np.nan, 0], [1, 1]]], [0, 1]), 2)
    with pytest.raises(ValueError, match="not a Drawing or a pair"):
        dc.read_segments(42, 1)
