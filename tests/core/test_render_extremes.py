"""The numerical extremes: points at the eye, behind it, very near and very far,
segments lying in a side plane, zero-length edges, empty models.  None of them may
give NaN, inf or a numpy warning (pytest turns warnings into errors; the floating
point traps below catch what numpy would otherwise let pass silently)."""

from fractions import Fraction as F

import numpy as np
import pytest

import durer_core as dc

from . import oracle

ALL = [(p, s) for p in dc.PRECISIONS for s in dc.STRATEGIES]


def render_checked(model, view=None, **kw):
    with np.errstate(over="raise", divide="raise", invalid="raise"):
        d = dc.render(model, view, **kw)
    scale = (view or dc.View()).scale
    for a in (d.dots, d.segments):
        assert np.isfinite(a).all()
        assert (a >= 0).all() and (a <= scale).all()
    return d


def test_empty_models():
    for p, s in ALL:
        d = render_checked(dc.Model([], []), precision=p, strategy=s)
        assert d.dots.shape == (0, 2) and d.segments.shape == (0, 2, 2)
        d = render_checked(dc.Model([[0, 0, 2]], []), precision=p, strategy=s)
        assert d.dots.tolist() == [[50.0, 50.0]] and len(d.segments) == 0


@pytest.mark.parametrize("precision, strategy", ALL)
def test_everything_behind_the_eye(precision, strategy):
    m = dc.cube().translated((0, 0, -10))
    d = render_checked(m, precision=precision, strategy=strategy)
    assert len(d.dots) == 0 and len(d.segments) == 0


@pytest.mark.parametrize("precision, strategy", ALL)
def test_point_at_the_eye(precision, strategy):
    m = dc.Model([[0, 0, 0], [0, 0, 2], [0.1, 0.1, 0]], [[0, 1], [2, 0], [2, 1]])
    d = render_checked(m, precision=precision, strategy=strategy)
    assert d.dot_vertices.tolist() == [1]
    # edge 0 runs along the eye's ray: its visible part projects to the centre point
    j = d.segment_edges.tolist()
    if 0 in j:
        assert np.abs(d.segments[j.index(0)] - 50).max() < 1e-6
    assert 1 not in j                           # in z = 0 only: never visible
    k = j.index(2)                              # from beside the eye to (0, 0, 2)
    assert d.segment_clipped[k].tolist() == [True, False]
    assert np.abs(d.segments[k, 1] - 50).max() < 1e-4


@pytest.mark.parametrize("precision, strategy", ALL)
def test_edge_crossing_z0_is_cut_at_near_not_drawn_across(precision, strategy):
    """Inline Exercise 3.4: a segment through z = 0 would project to two pieces;
    only the part in front of the eye is drawn."""
    m = dc.Model([[0.1, 0.0, 1.0], [0.1, 0.0, -1.0]], [[0, 1]])
    d = render_checked(m, precision=precision, strategy=strategy)
    assert d.segment_edges.tolist() == [0]
    # from (0.1, 0, 1) to where x = 0.5 z, i.e. (0.1, 0, 0.2), X = 0
    tol = 0 if precision == "exact" else 1e-4
    assert np.abs(d.segments[0] - [[40, 50], [0, 50]]).max() <= tol
    assert d.segment_clipped.tolist() == [[False, True]]


@pytest.mark.parametrize("precision, strategy", ALL)
def test_edge_through_the_eye_is_cut_at_near(precision, strategy):
    m = dc.Model([[-0.1, -0.1, -1.0], [0.1, 0.1, 1.0], [0.3, -0.2, -2], [-0.3, 0.2, 2]],
                 [[0, 1], [2, 3]])
    d = render_checked(m, precision=precision, strategy=strategy)
    # each projects to one point (its ray), whatever is kept lies on it
    tol = 1e-2 if precision == "float32" else 1e-9   # near z = 0.001, 1/z magnifies
    for j, seg in zip(d.segment_edges, d.segments, strict=True):
        want = [[40, 60], [65, 60]][j]
        assert np.abs(seg - want).max() < tol


@pytest.mark.parametrize("precision, strategy", ALL)
def test_segment_lying_in_a_side_plane(precision, strategy):
    m = dc.Model([[1, 0, 2], [2, 0.5, 4], [-1, -1, 2], [-2, 3, 4]], [[0, 1], [2, 3]])
    d = render_checked(m, precision=precision, strategy=strategy)
    # x = 0.5 z is the left edge of the picture (X = 0): the boundary counts as inside
    # and (-1, -1, 2) is exactly the window's corner (xmin, ymin) at depth 2
    assert d.dot_vertices.tolist() == [0, 1, 2]
    assert 0 in d.segment_edges.tolist()
    seg = d.segments[d.segment_edges.tolist().index(0)]
    assert seg[:, 0].tolist() == [0.0, 0.0]
    assert seg[:, 1].tolist() == [50.0, 62.5]
    assert d.dots[2].tolist() == [100.0, 0.0]


@pytest.mark.parametrize("precision, strategy", ALL)
def test_zero_length_edges(precision, strategy):
    m = dc.Model([[0, 0, 2], [0, 0, 2], [5, 5, -1], [5, 5, -1]], [[0, 1], [2, 3]])
    d = render_checked(m, precision=precision, strategy=strategy)
    assert 1 not in d.segment_edges.tolist()
    if precision == "exact":
        assert len(d.segments) == 0            # no positive length, no segment
    for seg in d.segments:                     # float may keep it, at zero length
        assert seg.tolist() == [[50, 50], [50, 50]]


@pytest.mark.parametrize("precision, strategy", ALL)
@pytest.mark.parametrize("depth", [1e-300, 5e-324, 1e-310])
def test_tiny_depths(precision, strategy, depth):
    """Depths far below near, subnormal ones included."""
    m = dc.Model([[0, 0, depth], [depth, depth, depth], [0.2, 0.1, 2.0]],
                 [[0, 1], [0, 2], [1, 2]])
    d = render_checked(m, precision=precision, strategy=strategy)
    assert d.dot_vertices.tolist() == [2]
    assert len(d.segments) <= 2


@pytest.mark.parametrize("strategy", dc.STRATEGIES)
@pytest.mark.parametrize("precision", ["float64", "exact"])
def test_tiny_near_plane(precision, strategy):
    """With near itself tiny, points at tiny depths are in front and are drawn."""
    v = dc.View(near=1e-300)
    m = dc.Model([[1e-301, 2e-301, 1e-300], [0.2, -0.1, 1.0], [0, 0, -1]],
                 [[0, 1], [1, 2]])
    d = render_checked(m, v, precision=precision, strategy=strategy)
    assert d.dot_vertices.tolist() == [0, 1]
    assert np.abs(d.dots[0] - [40, 70]).max() < 1e-9
    assert d.segment_edges.tolist() == [0, 1]
    # edge 1 runs to behind the eye: cut at near, where x/z is far outside: at X = 0
    assert d.segment_clipped.tolist() == [[False, False], [False, True]]


@pytest.mark.parametrize("precision, strategy", [(p, s) for p in ["float64", "exact"]
                                                 for s in dc.STRATEGIES])
def test_huge_coordinates(precision, strategy):
    m = dc.Model([[1e300, 1e300, 1e300], [-1e300, -1e300, 1e300], [1e299, 0, 1e300],
                  [0, 0, -1e300], [3e299, 2e299, 1e300]],
                 [[0, 1], [2, 3], [2, 4], [0, 3]])
    d = render_checked(m, precision=precision, strategy=strategy)
    assert d.dot_vertices.tolist() == [2, 4]
    assert np.abs(d.dots - [[40, 50], [20, 70]]).max() < 1e-9
    e = dc.render(m, precision="exact")
    assert np.abs(d.segments - e.segments).max() < 1e-9 if len(e.segments) == len(d.segments) else True
    assert d.segment_edges.tolist() == e.segment_edges.tolist()


def test_huge_window_and_coordinates():
    """Rescaling by a power of two keeps x - xmax z from overflowing."""
    v = dc.View(xmin=-1e10, xmax=1e10, ymin=-1e10, ymax=1e10)
    m = dc.Model([[1e300, 0, 1e-5], [0, 0, 1e300]], [[0, 1]])
    d = render_checked(m, v)
    e = dc.render(m, v, precision="exact")
    assert d.dot_vertices.tolist() == e.dot_vertices.tolist() == [1]
    assert d.segment_edges.tolist() == e.segment_edges.tolist()
    assert np.abs(d.segments - e.segments).max() < 1e-9


def test_float32_refuses_what_overflows_it():
    m = dc.Model([[1e39, 0, 1], [0, 0, 1]], [[0, 1]])
    with pytest.raises(ValueError, match="float32"):
        dc.render(m, precision="float32")
    d = render_checked(dc.Model([[3e38, 0, 3e38], [0, 1e38, 3e38]], [[0, 1]]),
                       precision="float32")
    assert len(d.segments) == 1


@pytest.mark.parametrize("strategy", dc.STRATEGIES)
def test_float32_never_nan_near_its_limits(strategy):
    rng = np.random.default_rng(3)
    v = rng.uniform(-3e38, 3e38, (60, 3))
    v[::3] *= 1e-40                               # and some below float32's range
    e = np.stack([np.arange(60), (np.arange(60) + 7) % 60], axis=1)
    render_checked(dc.Model(v, e), precision="float32", strategy=strategy)


def test_far_plane():
    v = dc.View(near=1, far=3)
    m = dc.cube()                                  # z from 2.5 to 3.5
    d = render_checked(m, v, precision="exact")
    assert d.dot_vertices.tolist() == [0, 1, 2, 3]
    # the four depth edges are cut at z = 3, the back face is gone
    assert d.segment_edges.tolist() == [0, 1, 2, 3, 4, 5, 6, 7]
    assert d.segment_clipped[4:].tolist() == [[False, True]] * 4
    x = float(100 * (1 - (F(-1, 2) / 3 + F(1, 2))))
    assert d.segments[4, 1].tolist() == [x, float(100 * (F(-1, 6) + F(1, 2)))]
    f = render_checked(m, v)
    assert np.abs(f.segments - d.segments).max() < 1e-12


@pytest.mark.slow
def test_oracle_on_extreme_scene():
    """A scene mixing all of the above, float64 against the oracle."""
    rng = np.random.default_rng(11)
    v = np.concatenate([rng.uniform(-1, 1, (20, 3)) * 1e-5,      # around the eye
                        rng.uniform(-1, 1, (20, 3)) * 1e6,       # far away
                        rng.uniform(-3, 3, (20, 3))])
    e = rng.integers(0, 60, (300, 2))
    e = e[e[:, 0] != e[:, 1]]
    m = dc.Model(v, e)
    view = dc.View(near=1e-6)
    for s in dc.STRATEGIES:
        worst, checked = oracle.compare(m, view, dc.render(m, view, strategy=s), "float64")
        assert checked > 50


def test_float32_clipped_ends_stay_within_an_odd_scale():
    """The scale multiplies in float64: rounded to float32 it could pass scale."""
    m = dc.Model([(-1, 0, 1), (0, 0, 1)], [(0, 1)])
    v = dc.View(scale=46.985281273534724)
    d = render_checked(m, v, precision="float32")
    assert d.segments.max() <= v.scale


def test_float32_refuses_a_window_beyond_its_range():
    with pytest.raises(ValueError, match="float32"):
        dc.render(dc.cube(), dc.View(xmin=-2e38, xmax=2e38, ymin=-2e38, ymax=2e38),
                  precision="float32")


@pytest.mark.parametrize("precision", ["float32", "float64"])
@pytest.mark.parametrize("far, dots", [(1e39, 8), (1e300, 8), (1.7976931348623157e308, 8)])
def test_far_planes_beyond_every_coordinate_cut_nothing(precision, far, dots):
    d = render_checked(dc.cube(), dc.View(far=far), precision=precision)
    assert len(d.dots) == dots and len(d.segments) == 12


@pytest.mark.parametrize("precision", dc.PRECISIONS)
def test_near_plane_beyond_every_coordinate_leaves_nothing(precision):
    d = render_checked(dc.cube(), dc.View(near=1e39, far=1e300), precision=precision)
    assert len(d.dots) == 0 and len(d.segments) == 0


def test_far_near_the_largest_double_with_huge_depths():
    m = dc.Model([(0, 0, -1e300), (0.1, 0.1, 1), (0, 0, 1e300)], [(0, 1), (1, 2)])
    d = render_checked(m, dc.View(far=1.7976931348623157e308))
    assert d.dot_vertices.tolist() == [1, 2]


@pytest.mark.parametrize("precision", dc.PRECISIONS)
@pytest.mark.parametrize("k", [-500, -1000, -1060])
def test_whole_scenes_at_subnormal_sizes(precision, k):
    """The book's cube scaled by 2**k with near scaled alike: the same picture (the
    scene is rescaled up by a power of two before clipping)."""
    s = 2.0 ** k
    m = dc.Model(dc.cube().vertices * s, dc.cube().edges)
    assert (m.vertices != 0).all()               # 2**-1060 * 0.5 is still subnormal, not 0
    d = render_checked(m, dc.View(near=0.001 * s), precision=precision)
    book = dc.render(dc.cube())
    assert d.dot_vertices.tolist() == list(range(8)) and len(d.segments) == 12
    tol = 1e-4 if precision == "float32" else 1e-12
    if k == -1060:                  # the cube's corners themselves are subnormal here
        tol = 2.0
    assert np.abs(d.dots - book.dots).max() <= tol


@pytest.mark.parametrize("precision", dc.PRECISIONS)
def test_smallest_subnormal_depth_and_near(precision):
    m = dc.Model([(0, 0, 5e-324), (5e-324, 0, 5e-324)], [(0, 1)])
    d = render_checked(m, dc.View(near=5e-324), precision=precision)
    assert d.segments.tolist() == [[[50.0, 50.0], [0.0, 50.0]]]


@pytest.mark.parametrize("precision", dc.PRECISIONS)
def test_a_parameter_that_underflows_still_marks_the_end_clipped(precision):
    m = dc.Model([(0, 0, 1e-320 - 5e-324), (0, 0, 10)], [(0, 1)])
    d = render_checked(m, dc.View(near=1e-320), precision=precision)
    assert d.segments.tolist() == [[[50.0, 50.0], [50.0, 50.0]]]
    assert d.segment_clipped.tolist() == [[True, False]]


@pytest.mark.parametrize("width", [0.5, 1.0])
def test_subnormal_near_with_an_edge_through_the_eye(width):
    m = dc.Model([(0, 0, -1), (0, 0, 1)], [(0, 1)])
    v = dc.View(xmin=-width / 2, xmax=width / 2, ymin=-width / 2, ymax=width / 2, near=5e-324)
    d = render_checked(m, v)
    assert d.segments.tolist() in ([], [[[50.0, 50.0], [50.0, 50.0]]])


@pytest.mark.slow
@pytest.mark.parametrize("precision", ["float64", "float32", "exact"])
def test_render_reports_progress_and_can_be_cancelled(precision):
    from durer_core.progress import Cancelled
    rng = np.random.default_rng(2)
    e = rng.integers(0, 300, (600, 2))
    m = dc.Model(rng.uniform(-1, 1, (300, 3)) + [0, 0, 3], e[e[:, 0] != e[:, 1]])
    calls = []
    d = dc.render(m, precision=precision, progress=lambda done, total: calls.append((done, total)))
    total = len(m.vertices) + len(m.edges)
    assert calls[0] == (0, total) and calls[-1] == (total, total)
    assert all(a <= b for (a, _), (b, _) in zip(calls, calls[1:], strict=False))
    if precision == "exact":
        assert len(calls) > 3                       # batches, not only start and end
    ref = dc.render(m, precision=precision)
    assert np.array_equal(d.segments, ref.segments)
    stop_at = calls[len(calls) // 2][0]
    with pytest.raises(Cancelled):
        dc.render(m, precision=precision,
                  progress=lambda done, total: False if done >= stop_at else None)
