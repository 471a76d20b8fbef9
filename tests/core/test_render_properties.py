"""Invariants of render(), by hypothesis."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import durer_core as dc

from . import oracle

# no coordinate so tiny that a power-of-two rescaling would make it subnormal: there
# rescaling loses bits, and the invariance below is only claimed without underflow
_normal = lambda v: v == 0 or abs(v) > 1e-280  # noqa: E731
coord = st.floats(-20, 20, allow_nan=False, allow_infinity=False, width=64).filter(_normal)
depth = st.floats(-5, 20, allow_nan=False, allow_infinity=False, width=64).filter(_normal)


@st.composite
def scenes(draw, max_vertices=12):
    n = draw(st.integers(2, max_vertices))
    xy = draw(hnp.arrays(np.float64, (n, 2), elements=coord))
    z = draw(hnp.arrays(np.float64, (n, 1), elements=depth))
    v = np.concatenate([xy, z], axis=1)
    m = draw(st.integers(0, 20))
    a = draw(hnp.arrays(np.int64, m, elements=st.integers(0, n - 1)))
    step = draw(hnp.arrays(np.int64, m, elements=st.integers(1, n - 1)))
    return dc.Model(v, np.stack([a, (a + step) % n], axis=1))


@st.composite
def views(draw):
    w = draw(st.sampled_from([0.1, 0.5, 1.0, 2.0]))
    x0 = draw(st.floats(-1, 1))
    y0 = draw(st.floats(-1, 1))
    near = draw(st.sampled_from([0.001, 0.1, 1.0]))
    far = draw(st.sampled_from([None, 5.0, 15.0]))
    return dc.View(xmin=x0, xmax=x0 + w, ymin=y0, ymax=y0 + w, near=near, far=far)


props = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@pytest.mark.slow
@props
@given(scenes(), views(), st.sampled_from(["float32", "float64"]))
def test_reversing_an_edge_reverses_its_segment(model, view, precision):
    """Clipping a -> b equals clipping b -> a reversed (here: to the bit, because each
    new end is interpolated from its own original end)."""
    rev = dc.Model(model.vertices, model.edges[:, ::-1])
    d = dc.render(model, view, precision=precision)
    r = dc.render(rev, view, precision=precision)
    assert np.array_equal(d.segment_edges, r.segment_edges)
    assert np.array_equal(d.segments, r.segments[:, ::-1])
    assert np.array_equal(d.segment_clipped, r.segment_clipped[:, ::-1])


@pytest.mark.slow
@props
@given(scenes(), views(), st.integers(-30, 30))
def test_scaling_by_a_power_of_two_changes_nothing(model, view, k):
    s = 2.0 ** k
    scaled = dc.Model(model.vertices * s, model.edges)
    v2 = dc.View(xmin=view.xmin, xmax=view.xmax, ymin=view.ymin, ymax=view.ymax,
                 near=view.near * s, far=None if view.far is None else view.far * s)
    a, b = dc.render(model, view), dc.render(scaled, v2)
    assert np.array_equal(a.dot_vertices, b.dot_vertices)
    assert np.array_equal(a.dots, b.dots)
    assert np.array_equal(a.segment_edges, b.segment_edges)
    assert np.array_equal(a.segments, b.segments)


@pytest.mark.slow
@props
@given(scenes(), views(), st.sampled_from(dc.PRECISIONS), st.sampled_from(dc.STRATEGIES))
def test_every_output_lies_in_the_picture_square(model, view, precision, strategy):
    d = dc.render(model, view, precision=precision, strategy=strategy)
    for a in (d.dots, d.segments):
        assert np.isfinite(a).all() and (a >= 0).all() and (a <= view.scale).all()
    assert np.all(np.diff(d.segment_edges) > 0) and np.all(np.diff(d.dot_vertices) > 0)


@pytest.mark.slow
@props
@given(scenes(), views(), st.sampled_from(["float32", "float64"]))
def test_the_two_strategies_agree(model, view, precision):
    a = dc.render(model, view, precision=precision, strategy="vertex")
    b = dc.render(model, view, precision=precision, strategy="edge")
    for name in ("dots", "dot_vertices", "segments", "segment_edges", "segment_clipped"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name


@pytest.mark.slow
@settings(max_examples=80, deadline=None)
@given(scenes(max_vertices=8), views())
def test_float64_within_the_bound_of_exact(model, view):
    oracle.compare(model, view, dc.render(model, view), "float64")
