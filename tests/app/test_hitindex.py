"""The hover index (app/components/hitindex.py) against brute force: the same dot and segment
for every query, at any density, long segments included."""

import numpy as np
import pytest

from app.components.hitindex import HitIndex, _distance2


def brute_dot(dots, x, y, tol):
    if len(dots) == 0:
        return None
    d2 = (dots[:, 0] - x) ** 2 + (dots[:, 1] - y) ** 2
    k = int(np.argmin(d2))
    return k if d2[k] <= tol * tol else None


def brute_segment(segs, x, y, tol):
    if len(segs) == 0:
        return None
    d2 = _distance2(segs, x, y)
    best = d2.min()
    return int(np.flatnonzero(d2 == best).max()) if best <= tol * tol else None


def scene(seed, n_dots, n_short, n_long, scale=100.0):
    rng = np.random.default_rng(seed)
    dots = rng.uniform(0, scale, (n_dots, 2))
    a = rng.uniform(0, scale, (n_short, 2))
    short = np.stack([a, np.clip(a + rng.normal(0, 0.3, (n_short, 2)), 0, scale)], axis=1)
    long = rng.uniform(0, scale, (n_long, 2, 2))
    return dots, np.concatenate([short, long])


@pytest.mark.slow
@pytest.mark.parametrize("n_dots, n_short, n_long", [(0, 0, 0), (8, 12, 0), (3, 0, 5),
                                                     (20_000, 60_000, 30), (50, 5, 200)])
def test_the_index_finds_what_brute_force_finds(n_dots, n_short, n_long):
    dots, segs = scene(n_dots + n_short, n_dots, n_short, n_long)
    index = HitIndex(dots, segs, 100.0)
    rng = np.random.default_rng(1)
    queries = rng.uniform(-2, 102, (300, 2))
    if n_dots:
        queries[:100] = dots[rng.integers(0, n_dots, 100)] + rng.normal(0, 0.2, (100, 2))
    found = 0
    for (x, y), tol in zip(queries, rng.choice([0.05, 0.3, 1.0, 3.0], 300), strict=True):
        want_dot = brute_dot(dots, x, y, tol)
        assert index.nearest_dot(x, y, tol) == want_dot
        want_seg = brute_segment(segs, x, y, tol)
        got_seg = index.nearest_segment(x, y, tol)
        # equally near ones may differ only by which of them is reported
        if want_seg is None:
            assert got_seg is None
        else:
            assert got_seg is not None
            assert _distance2(segs[[got_seg]], x, y)[0] == _distance2(segs[[want_seg]], x, y)[0]
        found += (want_dot is not None) + (want_seg is not None)
    if n_dots + n_short + n_long > 100:
        assert found > 100                      # the queries really hit things


def test_the_index_is_built_on_the_first_query_only():
    dots, segs = scene(0, 1000, 1000, 10)
    index = HitIndex(dots, segs, 100.0)
    assert index._dot_grid is None
    index.nearest_segment(50, 50, 1.0)
    grid = index._dot_grid
    index.nearest_dot(50, 50, 1.0)
    assert index._dot_grid is grid is not None


def test_a_huge_reach_or_a_far_query_is_no_error():
    dots, segs = scene(0, 100, 100, 5)
    index = HitIndex(dots, segs, 100.0)
    with np.errstate(all="raise"):
        assert index.nearest_dot(50, 50, 1e300) is not None
        assert index.nearest_dot(-1e300, 50, 1.0) is None
        assert index.nearest_segment(1e300, 1e300, 1.0) is None
