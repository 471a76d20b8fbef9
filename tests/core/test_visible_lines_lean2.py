"""The cheaper arithmetic behind visible_lines at 1e6 edges (branch hidden5), each
against the slower form it replaced, written out here: the grid's column spans
(per polygon, in place, three sides for a triangle) against the per-entry formula,
the sorted keys from the packed sort against a gather by the stable argsort, the
interval cut in place against its formula with 0 and 1, the scalings by 2**k
against ldexp, and numpy's huge-page advice off during a run and restored after it,
even when it is cancelled.  (That the answers stay bit for bit main's is the bench's
comparison; the oracle tests check they are right.)"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import durer_core as dc
from durer_core import visgrid, visibility
from durer_core.visscene import scaled


def _spans_before(x, y, c0, c1, cell, g, pad):
    """visgrid._column_spans as it was: every quantity per entry."""
    owner, j = visgrid._expand(c1 - c0 + 1)
    col = c0[owner] + j
    pad = np.broadcast_to(np.asarray(pad, dtype=np.float64), (len(x),))[owner]
    xl, xr = col * cell - pad, (col + 1) * cell + pad
    ylo = np.full(len(owner), np.inf)
    yhi = np.full(len(owner), -np.inf)
    xs, ys = x[owner], y[owner]
    corners = x.shape[1]
    for a in range(corners if corners > 2 else 1):
        b = (a + 1) % corners
        xa, xb, ya, yb = xs[:, a], xs[:, b], ys[:, a], ys[:, b]
        dx = xb - xa
        flat = dx == 0
        safe = np.where(flat, 1.0, dx)
        s0 = np.where(flat, 0.0, np.clip((xl - xa) / safe, 0.0, 1.0))
        s1 = np.where(flat, 1.0, np.clip((xr - xa) / safe, 0.0, 1.0))
        meets = (np.minimum(xa, xb) <= xr) & (np.maximum(xa, xb) >= xl)
        dy = yb - ya
        y0, y1 = ya + s0 * dy, ya + s1 * dy
        np.minimum(ylo, np.where(meets, np.minimum(y0, y1), np.inf), out=ylo)
        np.maximum(yhi, np.where(meets, np.maximum(y0, y1), -np.inf), out=yhi)
    empty = ~(ylo <= yhi)
    ylo[empty], yhi[empty] = 0.0, -2 * cell
    r0 = np.clip(np.floor((ylo - pad) / cell), 0, g - 1).astype(np.int64)
    r1 = np.clip(np.floor((yhi + pad) / cell), 0, g - 1).astype(np.int64)
    r1[empty] = r0[empty] - 1
    return owner, col, r0, r1


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 400), st.sampled_from([1, 7, 64, 1024]), st.integers(0, 2 ** 31),
       st.floats(1e-4, 1.0))
def test_column_spans_are_the_per_entry_formula(n, g, seed, size):
    rng = np.random.default_rng(seed)
    x = rng.random((n, 3)) * 100
    y = rng.random((n, 3)) * 100
    x = x[:, :1] + (x - x[:, :1]) * size          # thin and wide ones
    y = y[:, :1] + (y - y[:, :1]) * size
    x[::5, 1] = x[::5, 0]                          # sides straight up and down
    x[::7, 2] = x[::7, 1]
    y[::3, 2] = y[::3, 0]
    x[::11] = np.round(x[::11] * g / 100) * 100 / g  # corners on cell lines
    cell = 100 / g
    pad = rng.random(n) * 1e-3
    c0, c1 = visgrid._cells(x.min(axis=1) - pad, x.max(axis=1) + pad, cell, g)
    x4, y4 = np.concatenate([x, x[:, :1]], axis=1), np.concatenate([y, y[:, :1]], axis=1)
    want = _spans_before(x4, y4, c0, c1, cell, g, pad)
    for got in (visgrid._column_spans(x4, y4, c0, c1, cell, g, pad),
                visgrid._column_spans(x, y, c0, c1, cell, g, pad)):   # three sides
        for w, h in zip(want, got, strict=True):
            assert np.array_equal(w, h)
    # segments (two corners, one side)
    s0, s1 = visgrid._cells(x[:, :2].min(axis=1) - 1e-7, x[:, :2].max(axis=1) + 1e-7, cell, g)
    want = _spans_before(x[:, :2], y[:, :2], s0, s1, cell, g, 1e-7)
    got = visgrid._column_spans(x[:, :2], y[:, :2], s0, s1, cell, g, 1e-7)
    for w, h in zip(want, got, strict=True):
        assert np.array_equal(w, h)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 3000), st.sampled_from([2, 50, 2 ** 20, 2 ** 40, 2 ** 62]),
       st.sampled_from([np.int64, np.int32]), st.booleans(), st.integers(0, 2 ** 31))
def test_the_sorted_keys_are_the_gathered_ones(n, top, dtype, negative, seed):
    rng = np.random.default_rng(seed)
    top = min(top, np.iinfo(dtype).max)
    key = rng.integers(-top if negative else 0, top, n).astype(dtype)
    got, order = visgrid.stable_sort(key)
    want = np.argsort(key, kind="stable")
    assert np.array_equal(order, want)
    assert got.dtype == key.dtype and np.array_equal(got, key[want])


def _cut_before(fa, fb, lo, hi, alive, closed=False):
    """visibility._cut as it was: new arrays, 0 and 1 where f keeps its sign."""
    if closed is True or closed is False:
        pa, pb = (fa >= 0, fb >= 0) if closed else (fa > 0, fb > 0)
    else:
        pa = np.where(closed, fa >= 0, fa > 0)
        pb = np.where(closed, fb >= 0, fb > 0)
    rise, fall = ~pa & pb, pa & ~pb
    alive &= pa | pb
    with np.errstate(invalid="ignore", divide="ignore"):
        r = fa / np.where(rise | fall, fa - fb, 1.0)
    return np.maximum(lo, np.where(rise, r, 0.0)), np.minimum(hi, np.where(fall, r, 1.0))


@settings(max_examples=80, deadline=None)
@given(st.integers(1, 300), st.integers(0, 2 ** 31), st.sampled_from([False, True, None]))
def test_the_cut_in_place_is_the_formula(n, seed, closed):
    rng = np.random.default_rng(seed)
    fa, fb = rng.normal(size=n), rng.normal(size=n)
    fa[::4], fb[::5] = 0.0, -0.0                  # roots at the ends, both zeros
    fa[::9] = fb[::9]
    lo = np.where(rng.random(n) < 0.5, 0.0, rng.random(n) * 0.5)
    hi = np.where(rng.random(n) < 0.5, 1.0, 0.5 + rng.random(n) * 0.5)
    cl = rng.random(n) < 0.5 if closed is None else closed
    alive_a, alive_b = np.ones(n, bool), np.ones(n, bool)
    want = _cut_before(fa, fb, lo.copy(), hi.copy(), alive_a, cl)
    got = visibility._cut(fa, fb, lo.copy(), hi.copy(), alive_b, cl)[:2]
    assert np.array_equal(alive_a, alive_b)
    for w, h in zip(want, got, strict=True):
        assert np.array_equal(w.view(np.uint64), h.view(np.uint64))   # zeros' signs too


@settings(max_examples=60, deadline=None)
@given(st.integers(-1100, 1100), st.integers(0, 2 ** 31))
def test_scaling_by_a_power_of_two_is_ldexp(k, seed):
    rng = np.random.default_rng(seed)
    x = rng.normal(size=50) * 10.0 ** rng.integers(-300, 300, 50)
    x[:3] = [0.0, -0.0, 5e-324]
    with np.errstate(all="ignore"):
        assert np.array_equal(scaled(x, k).view(np.uint64), np.ldexp(x, k).view(np.uint64))


def _advice() -> bool:
    from numpy._core import multiarray
    return bool(multiarray._get_madvise_hugepage())


@pytest.mark.parametrize("before", [True, False])
def test_huge_pages_are_off_during_a_run_and_restored(before, monkeypatch):
    from numpy._core import multiarray
    old = multiarray._set_madvise_hugepage(before)
    monkeypatch.setattr(visibility, "PAGES_FROM", 0)           # (the cube is small)
    try:
        seen = []
        dc.visible_lines(dc.cube(), dc.View(), progress=lambda d, n: seen.append(_advice()))
        assert seen and not any(seen)
        assert _advice() is before
        with pytest.raises(dc.Cancelled):
            dc.visible_lines(dc.cube(), dc.View(), progress=lambda d, n: False)
        assert _advice() is before
        for name, value in (("PAGES_FROM", 100), ("HUGEPAGES", True)):     # left alone
            monkeypatch.setattr(visibility, name, value)
            seen.clear()
            dc.visible_lines(dc.cube(), dc.View(), progress=lambda d, n: seen.append(_advice()))
            assert seen and all(s is before for s in seen)
    finally:
        multiarray._set_madvise_hugepage(old)


def _own_before(s, items, tris):
    """Scene.own as it was: every segment's pair searched among the incidences."""
    gid = s.edge_gid(items)
    key = gid * max(s.n_faces, 1) + s.face_offset[s.tri_model[tris]] + s.tri_face[tris]
    inc = s.incidence
    pos = np.minimum(np.searchsorted(inc, key), len(inc) - 1)
    out = (inc[pos] == key) & (gid >= 0)
    dots = np.flatnonzero(s.vertex[items] >= 0)
    i, t = items[dots], tris[dots]
    out[dots] |= (s.model[i] == s.tri_model[t]) & (s.tri_vertices[t] == s.vertex[i][:, None]).any(axis=1)
    return out


@settings(max_examples=20, deadline=None)
@given(st.integers(0, 2 ** 31))
def test_own_by_corners_is_the_incidence_search(seed):
    # triangles (the tubes, a pyramid with an edge of no face and a triangle with a
    # repeated corner) and faces of more corners (the cube's squares): every pair
    # of an item and a triangle, and random ones
    from durer_core.render import render
    from durer_core.visscene import Scene
    from tests.scenes import generate
    pyramid = dc.Model([[0, 0, 3], [1, 0, 3], [0, 1, 3], [0, 0, 4], [5, 5, 5]],
                       [[0, 1], [1, 2], [2, 0], [0, 3], [1, 3], [2, 3], [4, 0]],
                       [[0, 1, 2], [0, 1, 3], [1, 2, 3], [2, 0, 3], [0, 0, 1]])
    models = [generate.tubes(200, seed=seed % 7), dc.cube(), pyramid]
    view = dc.View()
    s = Scene(models, [render(m, view) for m in models], view)
    rng = np.random.default_rng(seed)
    n, t = len(s.edge), len(s.corners)
    items = np.concatenate([np.repeat(np.arange(n), 3), rng.integers(0, n, 5000)])
    tris = np.concatenate([rng.integers(0, t, 3 * n), rng.integers(0, t, 5000)])
    # and the pairs most likely own: each segment against the triangles of its model
    for k in range(len(models)):
        mine = np.flatnonzero(s.tri_model == k)
        it = np.flatnonzero(s.model == k)
        items = np.concatenate([items, np.repeat(it, len(mine))])
        tris = np.concatenate([tris, np.tile(mine, len(it))])
    want = _own_before(s, items, tris)
    assert want.any() and not want.all()
    assert np.array_equal(s.own(items, tris), want)
