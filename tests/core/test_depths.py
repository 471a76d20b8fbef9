"""Drawings with distances (Exercise 3.1): dot_depths, segment_depths and the midpoint
depths, against an exact oracle (Fractions, and a square root rounded by decimal)."""

import math
from decimal import Decimal, localcontext
from fractions import Fraction as F

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import durer_core as dc
from durer_core.depths import norms, sqrt_fraction

from . import oracle


def decimal_sqrt(q: F) -> float:
    """float(sqrt(q)) through 80-digit decimals: written apart from sqrt_fraction."""
    with localcontext() as ctx:
        ctx.prec = 80
        return float((Decimal(q.numerator) / Decimal(q.denominator)).sqrt())


def exact_depth(p) -> float:
    return decimal_sqrt(sum((F(c) ** 2 for c in p), F(0)))


def test_the_book_cube_vertex_3_is_2_60_from_the_eye():
    d = dc.render(dc.cube())
    i = list(d.dot_vertices).index(3)
    assert d.dot_depths[i] == math.sqrt(0.5 ** 2 + 0.5 ** 2 + 2.5 ** 2)
    assert f"{d.dot_depths[i]:.2f}" == "2.60"
    # edge 2 joins vertices 2 and 3 (both 2.60 away), in every precision
    for precision in dc.PRECISIONS:
        d = dc.render(dc.cube(), precision=precision)
        j = list(d.segment_edges).index(2)
        a, b = dc.cube().edges[2]
        want = [exact_depth(dc.cube().vertices[a]), exact_depth(dc.cube().vertices[b])]
        np.testing.assert_allclose(d.segment_depths[j], want, rtol=1e-7 if
                                   precision == "float32" else 1e-15)


def test_depths_are_computed_only_when_asked_for():
    calls = []
    d = dc.render(dc.cube())
    inner = d.depths
    d2 = dc.Drawing(d.dots, d.dot_vertices, d.segments, d.segment_edges, d.segment_clipped,
                    depths=lambda: calls.append(1) or inner())
    assert calls == []
    got = (d2.dot_depths, d2.segment_depths, d2.segment_midpoint_depths)
    assert [len(a) for a in got] == [8, 12, 12]
    assert calls == [1]


def test_a_hand_made_drawing_has_unknown_depths_not_zeros():
    d = dc.render(dc.cube())
    bare = dc.Drawing(d.dots, d.dot_vertices, d.segments, d.segment_edges, d.segment_clipped)
    assert not bare.has_depths and d.has_depths
    assert np.isnan(bare.dot_depths).all() and np.isnan(bare.segment_depths).all()


def test_depths_are_read_only():
    d = dc.render(dc.cube())
    with pytest.raises(ValueError):
        d.dot_depths[0] = 1.0
    with pytest.raises(ValueError):
        d.segment_depths[0, 0] = 1.0


def test_a_clipped_end_is_as_far_as_the_exact_clipped_point():
    # an edge from in front of the eye through the near plane, and one through the
    # right side of the volume: the drawn ends are the exact crossings
    v = np.array([[0.1, 0.1, 2.0], [0.2, -0.1, -1.0], [0.0, 0.0, 3.0], [5.0, 0.3, 3.0]])
    m = dc.Model(v, [[0, 1], [2, 3]])
    view = dc.View()
    for precision in dc.PRECISIONS:
        d = dc.render(m, view, precision=precision)
        assert d.segment_clipped.tolist() == [[False, True], [False, True]]
        for j, e in enumerate(d.segment_edges):
            a, b = oracle.exact_scene(v[m.edges[e]])
            t0, t1 = oracle.interval(view, a, b)
            want = [exact_depth(oracle.point(a, b, t0)), exact_depth(oracle.point(a, b, t1))]
            mid = exact_depth([(p + q) / 2 for p, q in zip(oracle.point(a, b, t0),
                                                         oracle.point(a, b, t1), strict=True)])
            if precision == "exact":
                assert d.segment_depths[j].tolist() == want
                assert d.segment_midpoint_depths[j] == mid
            else:
                rtol = 1e-6 if precision == "float32" else 1e-14
                np.testing.assert_allclose(d.segment_depths[j], want, rtol=rtol)
                np.testing.assert_allclose(d.segment_midpoint_depths[j], mid, rtol=rtol)


# coordinates on a dyadic grid, so the clip's distances and the edges' differences are
# exact in float64 and only t's rounding and the interpolation are left: the float64
# depths must be within a few units in the last place of the exact ones
grid = st.integers(-32, 32).map(lambda k: k / 8)
zs = st.integers(-16, 64).map(lambda k: k / 8)


@st.composite
def grid_scenes(draw):
    n = draw(st.integers(2, 10))
    xy = draw(hnp.arrays(np.float64, (n, 2), elements=grid))
    z = draw(hnp.arrays(np.float64, (n, 1), elements=zs))
    m = draw(st.integers(1, 16))
    a = draw(hnp.arrays(np.int64, m, elements=st.integers(0, n - 1)))
    step = draw(hnp.arrays(np.int64, m, elements=st.integers(1, n - 1)))
    return dc.Model(np.concatenate([xy, z], axis=1), np.stack([a, (a + step) % n], axis=1))


views = st.builds(lambda x0, y0, w, near, far: dc.View(xmin=x0, xmax=x0 + w, ymin=y0,
                                                       ymax=y0 + w, near=near, far=far),
                  st.sampled_from([-1.0, -0.5, -0.25]), st.sampled_from([-1.0, -0.5]),
                  st.sampled_from([0.5, 1.0, 2.0]), st.sampled_from([0.125, 1.0]),
                  st.sampled_from([None, 6.0]))


@pytest.mark.slow
@settings(max_examples=150, deadline=None)
@given(grid_scenes(), views, st.sampled_from(dc.STRATEGIES))
def test_float64_depths_match_the_exact_oracle(model, view, strategy):
    d = dc.render(model, view, strategy=strategy)
    pts = oracle.exact_scene(model.vertices)
    for i, v in enumerate(d.dot_vertices):
        # two hypots, two roundings: within an ulp or so
        assert abs(d.dot_depths[i] - exact_depth(pts[v])) <= 3e-16 * exact_depth(pts[v])
    for j, e in enumerate(d.segment_edges):
        a, b = (pts[k] for k in model.edges[e])
        t0, t1 = oracle.interval(view, a, b)
        pa, pb = oracle.point(a, b, t0), oracle.point(a, b, t1)
        scale = float(norms(np.array([a, b], dtype=float)).sum())
        for k, p in enumerate((pa, pb)):
            assert abs(d.segment_depths[j, k] - exact_depth(p)) <= 1e-14 * scale
        mid = exact_depth([(p + q) / 2 for p, q in zip(pa, pb, strict=True)])
        assert abs(d.segment_midpoint_depths[j] - mid) <= 1e-14 * scale
        # an end that clipping did not move is its vertex's distance, to the bit, as
        # its dot has it
        for k in range(2):
            if not d.segment_clipped[j, k]:
                v = model.vertices[model.edges[e, k]]
                assert d.segment_depths[j, k] == norms(v[None])[0]


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(grid_scenes(), views)
def test_exact_precision_depths_are_correctly_rounded(model, view):
    d = dc.render(model, view, precision="exact")
    pts = oracle.exact_scene(model.vertices)
    assert d.dot_depths.tolist() == [exact_depth(pts[v]) for v in d.dot_vertices]
    for j, e in enumerate(d.segment_edges):
        a, b = (pts[k] for k in model.edges[e])
        t0, t1 = oracle.interval(view, a, b)
        assert d.segment_depths[j].tolist() == [exact_depth(oracle.point(a, b, t0)),
                                                exact_depth(oracle.point(a, b, t1))]


def test_exact_depths_of_non_dyadic_clipped_ends():
    # thirds and tenths: the clipped points have long denominators
    v = np.array([[0.1, 0.3, 1.7], [1.9, -0.2, 2.9], [-0.3, 0.1, 0.05], [0.2, 0.2, 2.2]])
    m = dc.Model(v, [[0, 1], [2, 3]])
    d = dc.render(m, dc.View(near=0.3), precision="exact")
    pts = oracle.exact_scene(v)
    assert d.n_clipped == 2
    for j, e in enumerate(d.segment_edges):
        a, b = (pts[k] for k in m.edges[e])
        t0, t1 = oracle.interval(dc.View(near=0.3), a, b)
        assert d.segment_depths[j].tolist() == [exact_depth(oracle.point(a, b, t0)),
                                                exact_depth(oracle.point(a, b, t1))]


def test_strategies_and_culling_keep_the_depths():
    m = dc.cube().transformed(dc.plane_rotation("xz", 0.3)).translated((0.6, 0, -0.5))
    a = dc.render(m, strategy="vertex")
    b = dc.render(m, strategy="edge")
    assert np.array_equal(a.segment_depths, b.segment_depths)
    assert np.array_equal(a.dot_depths, b.dot_depths)
    c = dc.render(m, cull_back_faces=True)
    keep = np.searchsorted(a.segment_edges, c.segment_edges)
    assert np.array_equal(c.segment_depths, a.segment_depths[keep])
    keep = np.searchsorted(a.dot_vertices, c.dot_vertices)
    assert np.array_equal(c.dot_depths, a.dot_depths[keep])


def test_huge_and_tiny_coordinates_have_finite_depths():
    for s in (3e299, 1e-300):
        v = np.array([[s, s, 2 * s], [-s, s, 3 * s]])
        view = dc.View(xmin=-2, xmax=2, ymin=-2, ymax=2, near=min(s, 1e-3))
        d = dc.render(dc.Model(v, [[0, 1]]), view)
        assert len(d.dots) == 2
        want = [exact_depth(p) for p in v]
        np.testing.assert_allclose(d.dot_depths, want, rtol=1e-15)
        np.testing.assert_allclose(d.segment_depths[0], want, rtol=1e-15)
        assert np.isfinite(d.segment_midpoint_depths).all()


@pytest.mark.slow
@given(st.floats(0, 1e308, allow_nan=False, allow_infinity=False))
def test_sqrt_fraction_agrees_with_the_correctly_rounded_math_sqrt(x):
    assert sqrt_fraction(F(x)) == math.sqrt(x)


@given(st.integers(1, 10 ** 40), st.integers(1, 10 ** 40))
def test_sqrt_fraction_of_rationals(n, d):
    assert sqrt_fraction(F(n, d)) == decimal_sqrt(F(n, d))


def test_sqrt_fraction_ties_go_to_even():
    # the midpoint between 1 and the next float, squared: its root is the midpoint
    m = F(1) + F(1, 2 ** 53)
    assert sqrt_fraction(m * m) == 1.0
    up = F(1) + 3 * F(1, 2 ** 53)               # between 1 + 2u and 1 + 4u: to 1 + 4u
    assert sqrt_fraction(up * up) == 1 + 2 * 2 ** -52
    assert sqrt_fraction(F(0)) == 0.0
    with pytest.raises(ValueError):
        sqrt_fraction(F(-1))


# -- compositing (Exercise 3.1(a)) -------------------------------------------------------
def test_composite_keeps_items_in_order_and_says_where_they_came_from():
    cube = dc.cube()
    far = cube.translated((0.2, 0.1, 3.0))
    a, b = dc.render(cube), dc.render(far)
    c = dc.composite([a, b])
    assert len(c.dots) == len(a.dots) + len(b.dots)
    assert np.array_equal(c.dots, np.concatenate([a.dots, b.dots]))
    assert np.array_equal(c.dot_vertices, np.concatenate([a.dot_vertices, b.dot_vertices]))
    assert np.array_equal(c.segment_edges, np.concatenate([a.segment_edges, b.segment_edges]))
    assert c.dot_sources.tolist() == [0] * len(a.dots) + [1] * len(b.dots)
    assert c.segment_sources.tolist() == [0] * len(a.segments) + [1] * len(b.segments)
    assert np.array_equal(c.segment_depths, np.concatenate([a.segment_depths,
                                                            b.segment_depths]))
    assert np.array_equal(c.dot_depths, np.concatenate([a.dot_depths, b.dot_depths]))
    # the far cube is farther: every one of its depths is larger than the near one's
    assert b.dot_depths.min() > a.dot_depths.max()
    assert a.dot_sources.tolist() == [0] * len(a.dots)


def test_composite_of_one_is_that_drawing_and_refuses_nonsense():
    a = dc.render(dc.cube())
    assert dc.composite([a]) is a
    with pytest.raises(ValueError, match="at least one"):
        dc.composite([])
    with pytest.raises(ValueError, match="scale"):
        dc.composite([a, dc.render(dc.cube(), dc.View(scale=50))])
    with pytest.raises(TypeError):
        dc.composite([a, dc.cube()])


def test_composite_of_drawings_without_depths_has_none():
    a = dc.render(dc.cube())
    bare = dc.Drawing(a.dots, a.dot_vertices, a.segments, a.segment_edges, a.segment_clipped)
    c = dc.composite([a, bare])
    assert not c.has_depths and np.isnan(c.dot_depths).all()


def test_concatenate_renumbers_edges_and_faces():
    a = dc.cube()
    b = dc.Model([[0, 0, 5], [1, 0, 5], [0, 1, 5]], [[0, 1], [1, 2]], [[0, 1, 2]], name="tri")
    c = dc.concatenate([a, b])
    assert c.name == "cube + tri"
    assert np.array_equal(c.vertices, np.concatenate([a.vertices, b.vertices]))
    assert c.edges[len(a.edges):].tolist() == [[8, 9], [9, 10]]
    assert len(c.faces) == len(a.faces) + 1 and c.faces[-1].tolist() == [8, 9, 10]
    assert dc.concatenate([a]) is a
    assert dc.concatenate([a, b], name="scene").name == "scene"


def test_scene_center_is_the_centre_of_all_models_together():
    a = dc.cube()                                    # z from 2.5 to 3.5
    b = a.translated((0, 0, 4))                      # z from 6.5 to 7.5
    assert dc.scene_center([a, b]).tolist() == [0.0, 0.0, 5.0]
    assert dc.scene_center([]).tolist() == [0.0, 0.0, 0.0]


@pytest.mark.slow
@given(hnp.arrays(np.float64, 3, elements=st.floats(-1e300, 1e300, allow_nan=False)),
       hnp.arrays(np.float64, 3, elements=st.floats(-1e300, 1e300, allow_nan=False)))
def test_the_integer_path_for_floats_agrees_with_fractions(p, q):
    from durer_core.depths import exact_distance, float_point_distance
    assert float_point_distance(p) == exact_distance([F(c) for c in p])
    mid = [(F(a) + F(b)) / 2 for a, b in zip(p, q, strict=True)]
    assert float_point_distance(p, q) == exact_distance(mid)


def _clipped_end_depth_errors(model, view, precision="float64"):
    """(relative errors of the clipped ends' depths against the exact clipped points,
    how many)."""
    d = dc.render(model, view, precision=precision)
    pts = oracle.exact_scene(model.vertices)
    errs = []
    for j, e in enumerate(d.segment_edges.tolist()):
        a, b = (pts[k] for k in model.edges[e])
        r = oracle.interval(view, a, b)
        for k in range(2):
            if d.segment_clipped[j, k]:
                want = exact_depth(oracle.point(a, b, r[k]))
                errs.append(abs(d.segment_depths[j, k] - want) / want)
    return np.array(errs)


@pytest.mark.slow
def test_refined_ends_are_as_far_as_their_positions_say():
    """Where the clip's parameter is ill-conditioned (edges nearly in a side plane,
    long edges cut right at the eye) the picture position is refined in
    double-double, and the depth with it: it is the distance of the point the position
    was computed at, within 1e-13 w / (1 + R) relative (what the position's own
    1e-13 of the picture allows) and a few units in the last place."""
    import sys
    from pathlib import Path

    from .test_render_refine import SIDES, VIEWS, nearly_in_plane
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
    from scenes import near_aperture_scene
    for view in VIEWS.values():
        w = view.xmax - view.xmin
        reach = max(abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))
        scenes = [nearly_in_plane(view, side, n=40) for side in SIDES]
        lv, le = near_aperture_scene(100, seed=3, view_x=(view.xmin, view.xmax),
                                     view_y=(view.ymin, view.ymax), near=view.near)
        scenes.append(dc.Model(lv, le))
        errs = np.concatenate([_clipped_end_depth_errors(m, view) for m in scenes])
        assert len(errs) > 200
        assert errs.max() <= 1e-13 * w / (1 + reach) + 4e-16, errs.max()


def test_float32_clipped_depths_come_from_a_float32_parameter():
    """float32 clips in float32: its clipped ends' depths are as far off as its picture
    positions, about 1e-6 relative (docs/core.md says so), not float64's 1e-15."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
    from scenes import straddle_scene
    v, e = straddle_scene(600)
    m = dc.Model(v, e)
    errs = _clipped_end_depth_errors(m, dc.View(), "float32")
    assert len(errs) > 500
    assert 1e-8 < errs.max() <= 4e-6, errs.max()


def test_block_by_block_depths_are_those_of_the_whole_arrays():
    # more segments than a block, many moved by clipping (some refined): every depth
    # is what the whole-array formula gives, bit for bit
    from durer_core import depths

    from ..scenes import generate
    m = generate.bowl(30000)
    view = dc.View(xmin=-0.15, xmax=0.15, ymin=-0.15, ymax=0.15)
    d = dc.render(m.rotated("yz", 0.4), view)
    vertices, edges, dot_v, seg_e, rows, t, flip, refined = d.depths.args
    assert len(seg_e) > depths.BLOCK and len(rows) > 100
    ends = edges.take(seg_e, axis=0)
    a, b = vertices[ends[:, 0]], vertices[ends[:, 1]]
    ar, br = a[rows], b[rows]
    for k, (own, other) in enumerate(((ar, br), (br, ar))):
        f = flip[:, k:k + 1]
        base = np.where(f, other, own)
        (a if k == 0 else b)[rows] = base + t[:, k:k + 1] * (np.where(f, own, other) - base)
    s, end, points = refined
    a[s[end == 0]] = points[end == 0]
    b[s[end == 1]] = points[end == 1]
    assert np.array_equal(d.dot_depths, norms(vertices[dot_v]))
    assert np.array_equal(d.segment_depths, np.stack([norms(a), norms(b)], axis=1))
    assert np.array_equal(d.segment_midpoint_depths, norms((a + b) * 0.5))


def test_the_midpoint_depths_alone_are_those_of_all_three():
    # a haloed drawing asks only for the midpoints: computed alone, they are the ones
    # the three together give, bit for bit, and the others are not computed for them
    from ..scenes import generate
    m = generate.grid(20000)
    view = dc.View(xmin=-0.2, xmax=0.2, ymin=-0.2, ymax=0.2)
    alone, both = dc.render(m, view), dc.render(m, view)
    mid = alone.segment_midpoint_depths
    assert not hasattr(alone, "_depth_arrays")
    assert both.segment_depths.shape == (len(both.segments), 2)     # all three made
    assert hasattr(both, "_depth_arrays")
    assert np.array_equal(mid, both.segment_midpoint_depths)
    assert np.array_equal(alone.segment_depths, both.segment_depths)
    assert np.array_equal(alone.segment_midpoint_depths, mid) and not mid.flags.writeable
    assert alone.segment_clipped.any()
