"""The whole domain the constructors accept (issue 21, items 5-7): coordinates to
1e300, windows to 1e300, near planes to 1e-300, every precision (exact on tiny models)
and strategy, culling on and off, and render_squares at small n.  Each call either
raises the documented ValueError or returns finite numbers inside the picture square
(render_squares: finite where a square has a hit, NaN point and inf depth where none),
and emits no numpy warning (pytest runs with warnings as errors; the floating-point
traps below also catch what numpy would let pass silently)."""

import math
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

import durer_core as dc
from durer_core import ddouble as dd
from durer_core.triangulate import ear_clip

#: what numpy warns of (underflow it never does, and it is harmless here)
TRAPS = {"over": "raise", "divide": "raise", "invalid": "raise"}


# -- coordinates near 1e300 render instead of recursing ------------------------------------
def test_the_issues_scene_renders_instead_of_recursing():
    m = dc.Model([[-6e10, -6e10, -1e10], [4e9, 6e9, 4e9]], [[0, 1]])
    v = dc.View(-2e299, 0, -1e299, 1e299, near=1e-300)
    for strategy in dc.STRATEGIES:
        d = _checked_render(m, v, precision="float64", strategy=strategy)
        assert len(d.segments) == 1
    assert len(_checked_render(m, v, precision="exact").segments) == 1


def test_split_passes_a_non_finite_number_through():
    a = np.array([np.inf, -np.inf, 1.5, 2.0 ** 1000, np.nan])
    hi, lo = dd.split(a)
    assert hi[:2].tolist() == [np.inf, -np.inf] and lo[:2].tolist() == [0.0, 0.0]
    assert np.isnan(hi[4])
    assert hi[2] + lo[2] == 1.5 and hi[3] + lo[3] == 2.0 ** 1000    # finite: as before
    assert (hi[2], lo[2]) == tuple(dd.split(np.array([1.5]))[0].tolist() + [0.0])


def test_a_quotient_that_overflows_is_float64s_and_the_rest_keep_106_bits():
    with np.errstate(over="ignore"):
        q = dd.div((np.array([1e300, 1.0]), np.zeros(2)), (np.array([1e-300, 3.0]), np.zeros(2)))
    assert q[0][0] == np.inf and q[1][0] == 0.0
    third = dd.div(dd.from_float(np.array([1.0])), dd.from_float(np.array([3.0])))
    assert q[0][1] == third[0][0] and q[1][1] == third[1][0]


# -- items 6: the warnings and non-finite numbers of render_squares and float32 -----------
def test_float32_refuses_a_wide_window_even_for_an_empty_model():
    for m in (dc.Model([], []), dc.Model([[0, 0, 0]], [])):
        with np.errstate(**TRAPS), pytest.raises(ValueError, match="float32"):
            dc.render(m, dc.View(-1e150, 1e150, -1e150, 1e150), precision="float32")


L_SHAPE = [[0, 0, 0], [2, 0, 0], [2, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0]]   # reflex at 3


@pytest.mark.parametrize("size", [1e154, 1e200, 1e300 / 3])
def test_a_nonconvex_face_near_the_limit_is_clipped_without_overflow(size):
    big = np.array(L_SHAPE, dtype=float) * size
    with np.errstate(**TRAPS):
        tris = ear_clip(big)
    assert tris.tolist() == ear_clip(np.array(L_SHAPE, dtype=float)).tolist()
    def squares_of(s):
        m = dc.Model(np.array(L_SHAPE, dtype=float) * s + [-s, -s, 3 * s], [], [list(range(6))])
        return _checked_squares(m, dc.View(), 4)
    sq, small = squares_of(size), squares_of(1.0)
    assert sq.face.tolist() == small.face.tolist()
    assert sq.face[1, 1] == 0 and sq.face[2, 1] == -1            # the L, and its notch
    assert sq.grey.tolist() == small.grey.tolist()


def test_a_face_in_a_line_that_rounding_lets_a_ray_hit_is_lit_as_facing_the_eye():
    line = [[-0.23717638027338422, -0.28383402885175485, 1.1664412144592666],
            [-0.5966442370720227, -0.7140168738730762, 2.934315920026341],
            [-0.9561120938706612, -1.1441997188943975, 4.702190625593415]]
    v = dc.View(-0.37, 0.63, -0.41, 0.59)
    sq = _checked_squares(dc.Model(line, [], [[0, 1, 2]]), v, 3)
    hit = np.argwhere(sq.face >= 0)
    assert len(hit) == 1                       # (the old code divided 0 by 0 here)
    i, j = hit[0]
    d = np.array([v.xmin + v.width * (1 - (j + 0.5) / 3), v.ymin + v.width * (i + 0.5) / 3, 1])
    lamp = dc.lamp_direction(dc.DEFAULT_LIGHT)
    assert sq.grey[i, j] == pytest.approx(0.2 + 0.8 * max(0.0, -d @ lamp / np.linalg.norm(d)))


def test_depths_along_rays_of_a_window_of_3e299_are_finite_and_right():
    m = dc.Model([[-1, -1, 1e-300], [1, -1, 1e-300], [1, 1, 1e-300], [-1, 1, 1e-300]], [],
                 [[0, 1, 2, 3]])
    for w in (3.3e299, 1e200, 1e155):
        sq = _checked_squares(m, dc.View(-w, w, -w, w, near=1e-301), 2)
        assert (sq.face == 0).all()
        x = w / 2 * 1e-300
        assert np.allclose(np.abs(sq.point[..., :2]), x, rtol=1e-15)
        assert np.allclose(sq.depth, math.hypot(x, x, 1e-300), rtol=1e-15)


def test_a_hit_whose_point_overflows_is_dropped_not_reported(monkeypatch):
    """What the ray test gives when rounding has gone past float64's range (a depth
    far beyond any face) is not a hit: the square stays empty."""
    import durer_core.squares as squares_module
    real_cast = squares_module.cast

    def far_off(corners, rank, rays, accelerate, progress):
        t, tri = real_cast(corners, rank, rays, accelerate, progress)
        t = t.copy()
        t[0] = 1e300                           # scaled z: x' z overflows
        return t, tri

    monkeypatch.setattr(squares_module, "cast", far_off)
    m = dc.Model(np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]]) * 1e10 + [0, 0, 1],
                 [], [[0, 1, 2, 3]])
    sq = _checked_squares(m, dc.View(-1e10, 1e10, -1e10, 1e10, near=1e-20), 2)
    assert sq.face[0, 0] == -1 and sq.grey[0, 0] == 1
    assert (sq.face.ravel()[1:] == 0).all()


def _checked_render(model, view, **kw):
    with np.errstate(**TRAPS):
        d = dc.render(model, view, **kw)
        depths = (d.dot_depths, d.segment_depths, d.segment_midpoint_depths)
    for a in (d.dots, d.segments):
        assert np.isfinite(a).all(), a
        assert (a >= 0).all() and (a <= view.scale).all(), a
    for a in depths:
        assert np.isfinite(a).all() and (a >= 0).all(), a
    return d


def _checked_squares(models, view, n, **kw):
    with np.errstate(**TRAPS):
        sq = dc.render_squares(models, view, n=n, **kw)
    hit = sq.face >= 0
    assert ((sq.model >= 0) == hit).all()
    assert np.isfinite(sq.grey).all() and (sq.grey >= 0).all() and (sq.grey <= 1).all()
    assert (sq.grey[~hit] == 1).all()
    assert np.isnan(sq.point[~hit]).all() and (sq.depth[~hit] == np.inf).all()
    assert np.isfinite(sq.point[hit]).all(), sq.point[hit]
    assert np.isfinite(sq.depth[hit]).all() and (sq.depth[hit] > 0).all(), sq.depth[hit]
    return sq


# -- floats over the whole range, as a property ------------------------------------------
def _spread(lo_exp, hi_exp, signed=True, top=1e300):
    """Floats spread evenly over the decimal exponents lo_exp..hi_exp, with the
    extremes themselves (0 only when signed, the largest clamped to `top`)."""
    signs = [-1.0, 1.0] if signed else [1.0]

    def build(sign, e, mant):
        return sign * min(top, mant * 10.0 ** e)
    extremes = [top, 5e-324, 2.0 ** -1022, 1.0] + ([0.0, -top] if signed else [])
    # the ends of the range as often as the middle: that is where things overflow
    exponent = st.one_of(st.integers(lo_exp, hi_exp), st.integers(hi_exp - 12, hi_exp),
                         st.integers(lo_exp, lo_exp + 12))
    return st.one_of(st.builds(build, st.sampled_from(signs), exponent,
                               st.floats(1.0, 9.999999)),
                     st.sampled_from(extremes))


COORD = _spread(-320, 299)


@st.composite
def coherent(draw):
    """A coordinate of a model of one size 10**e: within 10**-4 of it, most often."""
    e = draw(st.integers(-300, 299))
    return st.one_of(st.builds(lambda sign, d, mant: sign * min(1e300, mant * 10.0 ** (e - d)),
                               st.sampled_from([-1.0, 1.0]), st.integers(0, 4),
                               st.floats(1.0, 9.999999)),
                     st.just(0.0), COORD)


@st.composite
def models(draw, max_vertices=6, faces=True):
    n = draw(st.integers(1, max_vertices))
    c = draw(st.one_of(st.just(COORD), coherent()))
    v = draw(st.lists(st.tuples(c, c, c), min_size=n, max_size=n))
    pairs = [(a, b) for a in range(n) for b in range(n) if a != b]
    edges = draw(st.lists(st.sampled_from(pairs), max_size=8)) if pairs else []
    polys = []
    if faces and n >= 3:
        polys = draw(st.lists(st.lists(st.integers(0, n - 1), min_size=3, max_size=n,
                                       unique=True), max_size=3))
    return dc.Model(v, edges, polys or None)


@st.composite
def views(draw):
    """Square windows with bounds to 1e300, from 1e-300 wide to 2e300, off centre by
    up to a million widths; near planes from 1e-300 to 1e300, far planes or none."""
    w = draw(_spread(-300, 300, signed=False, top=2e300))
    off = draw(st.one_of(st.just(0.0), _spread(-3, 6)))
    cx = max(-1e300, min(1e300, off * w))
    cy = max(-1e300, min(1e300, draw(st.one_of(st.just(0.0), _spread(-3, 6))) * w))
    xmin = max(-1e300, cx - w / 2)
    ymin = max(-1e300, cy - w / 2)
    xmax, ymax = min(1e300, xmin + w), min(1e300, ymin + w)
    side = min(xmax - xmin, ymax - ymin)
    xmax, ymax = xmin + side, ymin + side
    near = draw(_spread(-300, 299, signed=False))
    far = draw(st.one_of(st.none(), st.floats(1.0, 1e10).map(lambda f: near * f)))
    try:
        return dc.View(xmin, xmax, ymin, ymax, near=near,
                       far=far if far is None or math.isfinite(far) else None)
    except ValueError:
        assume(False)


SLOW = settings(max_examples=int(os.environ.get("DURER_DOMAIN_EXAMPLES", 80)), deadline=None,
                suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow])


@pytest.mark.slow
@SLOW
@given(m=models(), v=views(), precision=st.sampled_from(["float32", "float64"]),
       strategy=st.sampled_from(dc.STRATEGIES), cull=st.booleans())
def test_render_is_finite_in_the_square_or_a_documented_refusal(m, v, precision, strategy,
                                                                 cull):
    try:
        _checked_render(m, v, precision=precision, strategy=strategy, cull_back_faces=cull)
    except ValueError as e:
        assert precision == "float32" and "float32" in str(e), e


@st.composite
def eye_crossings(draw):
    """The corner of the domain where the refinement meets overflow (issue 21's
    RecursionError was 15 in 1,500 of these): edges of one size 10**e through the
    eye's plane, windows 1e280 to 2e300 wide anywhere within 1e300, near planes
    from 1e-300 to 1e-280."""
    e = draw(st.integers(-10, 299))
    c = st.floats(-10, 10).map(lambda x: max(-1e300, min(1e300, x * 10.0 ** e)))
    n = draw(st.integers(2, 4))
    v = draw(st.lists(st.tuples(c, c, c), min_size=n, max_size=n))
    edges = [(a, (a + 1) % n) for a in range(n)]
    w = 10.0 ** draw(st.floats(280, 300.3))
    centre = [draw(st.floats(-1, 1)) * (1e300 - w / 2) for _ in range(2)]
    near = 10.0 ** draw(st.floats(-300, -280))
    try:
        view = dc.View(centre[0] - w / 2, centre[0] + w / 2, centre[1] - w / 2,
                       centre[1] + w / 2, near=near)
    except ValueError:
        assume(False)
    return dc.Model(v, edges, [list(range(n))] if n >= 3 else None), view


@pytest.mark.slow
@SLOW
@given(scene=eye_crossings(), strategy=st.sampled_from(dc.STRATEGIES), cull=st.booleans())
def test_edges_through_the_eye_with_vast_windows_and_tiny_near_planes(scene, strategy, cull):
    m, v = scene
    _checked_render(m, v, precision="float64", strategy=strategy, cull_back_faces=cull)


@pytest.mark.slow
@SLOW
@given(scene=eye_crossings(), n=st.integers(1, 4))
def test_faces_through_the_eye_in_vast_windows_give_finite_hits_or_none(scene, n):
    """(Before issue 21: overflow in ear_clip, and hits with an infinite point.)"""
    m, v = scene
    _checked_squares(m, v, n)


@pytest.mark.slow
@SLOW
@given(m=models(max_vertices=3), v=views(), cull=st.booleans())
def test_exact_render_of_tiny_models_is_finite_in_the_square(m, v, cull):
    _checked_render(m, v, precision="exact", cull_back_faces=cull)


@pytest.mark.slow
@SLOW
@given(scene=st.lists(models(max_vertices=5), min_size=1, max_size=2), v=views(),
       n=st.integers(1, 4), accelerate=st.booleans())
def test_render_squares_is_finite_where_it_hits_and_empty_elsewhere(scene, v, n, accelerate):
    _checked_squares(scene, v, n, accelerate=accelerate)
