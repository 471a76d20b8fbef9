"""The book's numbers: the cube in the default view, and Listing 3.5's corners."""

from fractions import Fraction as F

import numpy as np
import pytest

import durer_core as dc

# what the book's own C# program computes for its cube (Listing 3.6)
BOOK_DOTS = [(70, 30), (70, 70), (30, 70), (30, 30),
             (F(450, 7), F(250, 7)), (F(450, 7), F(450, 7)),
             (F(250, 7), F(450, 7)), (F(250, 7), F(250, 7))]


@pytest.mark.parametrize("strategy", dc.STRATEGIES)
def test_cube_dots_exact(strategy):
    d = dc.render(dc.cube(), precision="exact", strategy=strategy)
    assert d.dot_vertices.tolist() == list(range(8))
    assert d.dots.tolist() == [[float(x), float(y)] for x, y in BOOK_DOTS]


@pytest.mark.parametrize("precision, tol", [("float64", 1e-12), ("float32", 1e-4)])
@pytest.mark.parametrize("strategy", dc.STRATEGIES)
def test_cube_dots_float(precision, tol, strategy):
    d = dc.render(dc.cube(), precision=precision, strategy=strategy)
    want = np.array([[float(x), float(y)] for x, y in BOOK_DOTS])
    assert d.dots.dtype == np.float64
    assert np.abs(d.dots - want).max() <= tol


@pytest.mark.parametrize("precision", dc.PRECISIONS)
def test_cube_segments_join_the_dots(precision):
    m = dc.cube()
    d = dc.render(m, precision=precision)
    assert d.segment_edges.tolist() == list(range(12))
    assert not d.segment_clipped.any()
    assert d.segments.shape == (12, 2, 2)
    for (a, b), seg in zip(m.edges, d.segments, strict=True):
        assert seg[0].tolist() == d.dots[a].tolist()        # [0] toward the first vertex
        assert seg[1].tolist() == d.dots[b].tolist()


@pytest.mark.parametrize("precision", dc.PRECISIONS)
def test_listing_3_5_corners(precision):
    """(xmin, ymin, 1) lands at (scale, 0) and (xmax, ymax, 1) at (0, scale): the
    formula, not Inline Exercise 3.5's (0, 1) and (1, 0)."""
    v = dc.View(xmin=-1, xmax=3, ymin=2, ymax=6, scale=50)
    m = dc.Model([[-1, 2, 1], [3, 6, 1], [2, 8, 4]], [[0, 1]])
    d = dc.render(m, v, precision=precision)
    assert d.dots.tolist() == [[50.0, 0.0], [0.0, 50.0], [31.25, 0.0]]
    assert d.segments.tolist() == [[[50.0, 0.0], [0.0, 50.0]]]


def test_default_view_and_arguments():
    d1 = dc.render(dc.cube())
    d2 = dc.render(dc.cube(), dc.View(), precision="float64", strategy="vertex")
    assert np.array_equal(d1.dots, d2.dots) and np.array_equal(d1.segments, d2.segments)
    assert d1.scale == 100.0


@pytest.mark.parametrize("kwargs", [dict(precision="float16"), dict(precision="Exact"),
                                    dict(strategy="face"), dict(strategy=None)])
def test_unknown_options_are_refused(kwargs):
    with pytest.raises(ValueError):
        dc.render(dc.cube(), **kwargs)


def test_drawing_arrays_are_read_only_float64():
    d = dc.render(dc.cube())
    for a in (d.dots, d.segments, d.segment_clipped, d.dot_vertices, d.segment_edges):
        assert not a.flags.writeable
    assert d.dot_vertices.dtype == np.int64 and d.segment_edges.dtype == np.int64
    assert d.segment_clipped.dtype == bool


def test_rotated_cube_one_step():
    """Exercise 3.7: one 0.05 rad step in xy, checked against the exact oracle."""
    m = dc.cube().rotated("xy", 0.05)
    e = dc.render(m, precision="exact")
    f = dc.render(m)
    assert np.abs(e.dots - f.dots).max() <= 1e-12
    assert np.abs(e.segments - f.segments).max() <= 1e-12


def test_fill_is_the_drawn_span_over_the_picture_side():
    d = dc.render(dc.cube())
    assert d.fill() == pytest.approx(0.4)          # dots from 30 to 70 mm
    assert dc.render(dc.Model([[0, 0, -1]], [])).fill() == 0.0
    v = dc.View(scale=50)
    assert dc.render(dc.cube(), v).fill() == pytest.approx(0.4)
