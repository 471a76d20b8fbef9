"""The hull of the picture's dots (the room's default strings): leaving out the points
well inside the extreme points' polygon before the walk changes no corner."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from durer_core.room import MAX_STRINGS, hull_dots


def reference(dots, limit=MAX_STRINGS):
    """hull_dots as it was before the filter: the walk over every point."""
    pts = np.asarray(dots, np.float64)
    _, first = np.unique(pts, axis=0, return_index=True)
    order = first[np.lexsort((pts[first, 1], pts[first, 0]))]
    if len(order) <= 2:
        return np.sort(order).astype(np.int64)
    span = float(np.abs(pts[order] - pts[order].mean(axis=0)).max())
    eps = 1e-12 * span * span

    def chain(idx):
        out = []
        for i in idx:
            while len(out) >= 2:
                o, a, b = pts[out[-2]], pts[out[-1]], pts[i]
                if (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]) > eps:
                    break
                out.pop()
            out.append(int(i))
        return out
    hull = np.array(chain(order)[:-1] + chain(order[::-1])[:-1], np.int64)
    if len(hull) <= limit:
        return hull
    p = pts[hull]
    seg = np.hypot(*(np.roll(p, -1, axis=0) - p).T)
    at = np.concatenate([[0.0], np.cumsum(seg)[:-1]])
    steps = np.arange(limit) * (seg.sum() / limit)
    pick = np.clip(np.searchsorted(at, steps), 1, len(at) - 1)
    pick = np.where(steps - at[pick - 1] <= at[pick] - steps, pick - 1, pick)
    return hull[np.unique(pick)]


coords = st.integers(-6, 6).map(float) | st.floats(-100, 100, allow_nan=False)


@pytest.mark.slow
@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(coords, coords), min_size=1, max_size=60),
       st.integers(3, 40))
def test_the_filter_changes_no_corner(points, limit):
    pts = np.array(points, np.float64)
    assert hull_dots(pts, limit).tolist() == reference(pts, limit).tolist()


def test_a_grid_and_a_circle():
    g = np.array([(x, y) for x in range(40) for y in range(30)], np.float64)
    assert hull_dots(g).tolist() == reference(g).tolist()
    t = np.linspace(0, 2 * np.pi, 500, endpoint=False)
    c = np.stack([np.cos(t), np.sin(t)], axis=1)
    assert hull_dots(c).tolist() == reference(c).tolist()
    signed = np.array([(0.0, 0.0), (-0.0, 0.0), (1, 0), (0.0, -0.0), (0, 1), (-0.0, -0.0)])
    assert hull_dots(signed).tolist() == reference(signed).tolist()
    rng = np.random.default_rng(3)
    r = rng.normal(size=(20000, 2))
    assert hull_dots(r).tolist() == reference(r).tolist()


def test_dots_near_a_circle_keep_their_corners():
    rng = np.random.default_rng(5)
    t = rng.uniform(0, 2 * np.pi, 3000)
    r = 1 - rng.uniform(0, 1e-3, 3000) ** 2
    ring = np.stack([r * np.cos(t), r * np.sin(t)], axis=1)
    assert hull_dots(ring).tolist() == reference(ring).tolist()
    assert hull_dots(ring, 1000).tolist() == reference(ring, 1000).tolist()
