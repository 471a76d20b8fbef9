"""dc.Halo's plan, made the quick way (the ends sorted once by point and direction, each
angle's cotangent found once), against the plain way it was first written: the same
cotangents, and so the same halos, bit for bit."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import durer_core as dc


def plain_neighbours(seg, clipped, k=2):
    """The first plan's neighbours: (M, 2, 2k) float32 cot and reach, one pass per
    step and side, each angle found from both of its ends."""
    m = len(seg)
    cot = np.full((m, 2, 2 * k), -np.inf, dtype=np.float32)
    reach = np.zeros((m, 2, 2 * k), dtype=np.float32)
    p = seg.reshape(-1, 2)
    away = (seg[:, ::-1] - seg).reshape(-1, 2)
    phi = np.arctan2(away[:, 1], away[:, 0])
    length = np.hypot(away[0::2, 0], away[0::2, 1])
    ok = np.flatnonzero(~clipped.reshape(-1) & np.repeat(length > 0, 2))
    if len(ok) < 2:
        return cot, reach
    ends = ok[np.lexsort((p[ok, 1], p[ok, 0]))]
    x, y = p[ends, 0], p[ends, 1]
    new = np.ones(len(ends), bool)
    new[1:] = (x[1:] != x[:-1]) | (y[1:] != y[:-1])
    group = np.cumsum(new) - 1
    s2 = np.lexsort((phi[ends], group))
    ends, group = ends[s2], group[s2]
    a = phi[ends]
    start = np.flatnonzero(np.diff(group, prepend=-1) != 0)
    size = np.diff(np.append(start, len(ends)))
    g = np.repeat(np.arange(len(start)), size)
    first, count = start[g], size[g]
    pos = np.arange(len(ends)) - first
    flat_cot, flat_reach = cot.reshape(-1, 2 * k), reach.reshape(-1, 2 * k)
    col = 0
    for step in range(1, k + 1):
        has = np.flatnonzero(count - 1 >= step)
        for sign in (1, -1):
            nb = first[has] + (pos[has] + sign * step) % count[has]
            gap = np.abs(a[nb] - a[has])
            theta = np.minimum(gap, 2 * np.pi - gap)
            with np.errstate(divide="ignore", invalid="ignore"):
                c = np.where(theta > 0, np.cos(theta) / np.sin(np.maximum(theta, 1e-300)), np.inf)
            flat_cot[ends[has], col] = c
            flat_reach[ends[has], col] = length[ends[nb] >> 1]
            col += 1
    return cot, reach


def plain_halos(seg, clipped, order, h, w, m):
    cot, reach = plain_neighbours(seg, clipped)
    d = seg[:, 1] - seg[:, 0]
    n = np.hypot(d[:, 0], d[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(n[:, None] > 0, d / n[:, None], 0.0)
    with np.errstate(invalid="ignore", over="ignore"):
        each = np.minimum((w + m) + (h + w + m) * np.maximum(cot, 0.0), reach + (w + m))
        each = np.where(cot > -np.inf, each, 0.0)
        shared = (cot > -np.inf).any(axis=2)
        pull = np.where(shared, np.maximum(each.max(axis=2), w + m), 0.0)
        gone = pull[:, 0] + pull[:, 1] >= n
        out = np.empty_like(seg)
        out[:, 0] = seg[:, 0] + u * pull[:, :1]
        out[:, 1] = seg[:, 1] - u * pull[:, 1:]
    out[gone, 0] = out[gone, 1] = (seg[gone, 0] + seg[gone, 1]) / 2
    return cot.max(axis=2).astype(np.float64), out[order]


@settings(max_examples=80, deadline=None)
@given(st.integers(2, 12), st.integers(1, 40), st.integers(0, 2 ** 32 - 1),
       st.floats(0.05, 3.0), st.floats(0.01, 1.0), st.booleans())
def test_the_quick_plan_is_the_plain_one(points, edges, seed, h, w, clip):
    # a few points shared by many segments (random directions: no two alike), some
    # segments twice, some ends clipped
    rng = np.random.default_rng(seed)
    pts = rng.uniform(0, 100, (points, 2))
    pairs = rng.integers(0, points, (edges, 2))
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    if len(pairs) == 0:
        return
    seg = pts[pairs]
    clipped = (rng.random((len(seg), 2)) < 0.1) if clip else np.zeros((len(seg), 2), bool)
    mid = rng.uniform(1, 9, len(seg))
    d = dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), seg, np.arange(len(seg)), clipped,
                   depths=(np.zeros(0), np.stack([mid, mid], axis=1), mid))
    plan = dc.Halo(d)
    cot, halos = plain_halos(seg, clipped, plan.order, h, w, 0.1 * w)
    assert np.array_equal(plan.cot, cot)
    assert np.array_equal(plan.segments(h, w, 0.1 * w), halos)


def test_a_vertex_of_many_segments_keeps_two_neighbours_a_side():
    # 40 segments from one point: the plan holds each end's 4 nearest in direction
    rng = np.random.default_rng(7)
    ang = rng.uniform(0, 2 * np.pi, 40)
    seg = np.stack([np.full((40, 2), 50.0), 50 + 20 * np.stack([np.cos(ang), np.sin(ang)], 1)], 1)
    mid = np.arange(40.0)
    d = dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), seg, np.arange(40),
                   np.zeros((40, 2), bool), depths=(np.zeros(0), np.stack([mid, mid], 1), mid))
    plan = dc.Halo(d)
    cot, halos = plain_halos(seg, np.zeros((40, 2), bool), plan.order, 1.0, 0.3, 0.05)
    assert np.array_equal(plan.cot, cot)
    assert np.array_equal(plan.segments(1.0, 0.3, 0.05), halos)


@settings(max_examples=60, deadline=None)
@given(st.integers(1, 60), st.integers(1, 5), st.integers(0, 2 ** 32 - 1))
def test_ties_in_depth_are_broken_as_one_lexsort_of_hash_and_depth(n, depths, seed):
    # the plan hashes only the tied segments; the order is that of sorting every
    # segment by (depth, hash of its canonical ends, its row)
    from durer_core.halo import _hash
    rng = np.random.default_rng(seed)
    seg = rng.integers(0, 4, (n, 2, 2)).astype(float)
    mid = rng.integers(0, depths, n).astype(float)
    mid[rng.random(n) < 0.1] = np.nan
    d = dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), seg, np.arange(n),
                   np.zeros((n, 2), bool), depths=(np.zeros(0), np.stack([mid, mid], 1), mid))
    key = np.where(np.isnan(mid), np.inf, -mid)
    flip = (seg[:, 1, 0] < seg[:, 0, 0]) | ((seg[:, 1, 0] == seg[:, 0, 0])
                                           & (seg[:, 1, 1] < seg[:, 0, 1]))
    ends = np.where(flip[:, None, None], seg[:, ::-1], seg).reshape(-1, 4)
    assert np.array_equal(dc.Halo(d).order, np.lexsort((_hash(ends), key)))


@settings(max_examples=60, deadline=None)
@given(st.integers(2, 30), st.integers(1, 80), st.integers(0, 2 ** 32 - 1),
       st.floats(0.2, 20.0), st.booleans())
def test_halos_shortened_to_nothing_whatever_their_neighbours_need_none(points, edges, seed,
                                                                       a, clip):
    # wide pens beside short segments: the plan finds the neighbours of only the ends
    # whose halo may show (or of all, when that is most); the halos are the plain
    # plan's all the same, asked for first or after the cotangents
    rng = np.random.default_rng(seed)
    pts = rng.uniform(0, 40, (points, 2))
    pairs = rng.integers(0, points, (edges, 2))
    pairs = pairs[pairs[:, 0] != pairs[:, 1]]
    if len(pairs) == 0:
        return
    seg = pts[pairs]
    clipped = (rng.random((len(seg), 2)) < 0.1) if clip else np.zeros((len(seg), 2), bool)
    mid = rng.integers(1, 4, len(seg)).astype(float)           # ties in depth too
    d = dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), seg, np.arange(len(seg)), clipped,
                   depths=(np.zeros(0), np.stack([mid, mid], axis=1), mid))
    h, w, m = 2 * a, a / 2, a / 2
    fresh, told = dc.Halo(d), dc.Halo(d)
    cot, halos = plain_halos(seg, clipped, fresh.order, h, w, m)
    assert np.array_equal(fresh.segments(h, w, m), halos)
    assert np.array_equal(told.cot, cot)
    assert np.array_equal(told.segments(h, w, m), halos)
    assert np.array_equal(fresh.segments(h / 9, w / 9, m / 9),
                          plain_halos(seg, clipped, fresh.order, h / 9, w / 9, m / 9)[1])


def test_many_ties_in_depth_are_broken_as_one_lexsort_of_hash_and_depth():
    # thousands of segments on a few depths: the quicksort leaves each run of equal
    # depths in an order of its own, which the hashes and rows then set
    from durer_core.halo import _hash
    rng = np.random.default_rng(3)
    n = 20000
    seg = rng.integers(0, 50, (n, 2, 2)).astype(float)
    mid = rng.integers(0, 7, n).astype(float)
    mid[rng.random(n) < 0.05] = np.nan
    d = dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), seg, np.arange(n),
                   np.zeros((n, 2), bool), depths=(np.zeros(0), np.stack([mid, mid], 1), mid))
    key = np.where(np.isnan(mid), np.inf, -mid)
    flip = (seg[:, 1, 0] < seg[:, 0, 0]) | ((seg[:, 1, 0] == seg[:, 0, 0])
                                           & (seg[:, 1, 1] < seg[:, 0, 1]))
    ends = np.where(flip[:, None, None], seg[:, ::-1], seg).reshape(-1, 4)
    assert np.array_equal(dc.Halo(d).order, np.lexsort((_hash(ends), key)))


def test_halos_and_lines_written_into_a_given_array():
    d = dc.render(dc.cube())
    plan = dc.Halo(d)
    buf, lines = np.full((12, 2, 2), np.nan), np.full((12, 2, 2), np.nan)
    assert plan.segments(1.0, 0.3, 0.1, out=buf) is buf
    assert np.array_equal(buf, plan.segments(1.0, 0.3, 0.1))
    assert plan.lines(out=lines) is lines and np.array_equal(lines, plan.lines())
    for bad in (np.zeros((11, 2, 2)), np.zeros((12, 2, 2), np.float32),
                np.zeros((12, 2, 4))[:, :, ::2]):
        with pytest.raises(ValueError, match="out must be"):
            plan.segments(1.0, 0.3, out=bad)


@settings(max_examples=80, deadline=None)
@given(st.integers(2, 60), st.integers(2, 400), st.integers(1, 4), st.integers(0, 2 ** 32 - 1))
def test_points_sharing_a_key_are_put_in_the_order_of_one_lexsort(points, n, keys, seed):
    # when two points share the hash's top bits the ends are put in the order a
    # lexsort by (x, y) gives them, made from the hash's order without that lexsort;
    # here keys of a few values (so most points share one), -0.0, nan and inf among
    # the coordinates
    from durer_core.halo import _by_place, _runs
    rng = np.random.default_rng(seed)
    pts = rng.integers(-3, 3, (points, 2)).astype(float)
    pts[pts == 0] *= rng.choice([1.0, -1.0], size=int((pts == 0).sum()))
    odd = rng.random((points, 2))
    pts[odd < 0.05] = np.nan
    pts[odd > 0.97] = np.inf
    p = pts[rng.integers(0, points, n)]
    ok = np.flatnonzero(rng.random(n) < 0.9).astype(np.int32)
    if len(ok) < 2:
        return
    q = np.nan_to_num(p[ok] + 0.0, nan=0.5, posinf=9.0)
    key = (q[:, 0] * 7 + q[:, 1]).astype(np.int64) % keys      # equal points, equal keys
    order = np.lexsort((ok, key))
    ends, key = ok[order], key[order]
    new = _runs(p, ends)
    clash = new[1:] & (key[1:] == key[:-1])
    if not clash.any():
        return
    got, got_new = _by_place(p, ends, key, clash)
    want = ok.take(np.lexsort((p[ok, 1], p[ok, 0])))
    assert np.array_equal(got, want)
    assert np.array_equal(got_new, _runs(p, want))


@settings(max_examples=80, deadline=None)
@given(st.integers(2, 40), st.integers(0, 6), st.integers(0, 2 ** 32 - 1),
       st.floats(0.05, 3.0), st.booleans(), st.booleans())
def test_points_of_two_ends_find_their_neighbour_without_the_direction_sort(
        vertices, branches, seed, a, clip, few_first):
    # strands, as the bowl's: nearly every shared point holds two ends, whose one
    # neighbour each is the other; a few branches make points of three or more, and
    # a strand may close on itself; their halos are the plain plan's, asked for first
    # at a width where few halos show (the few ends' neighbours found alone) or not
    rng = np.random.default_rng(seed)
    pts = np.cumsum(rng.uniform(-5, 5, (vertices, 2)), axis=0)
    pairs = [(i, i + 1) for i in range(vertices - 1)]
    pairs += [tuple(rng.integers(0, vertices, 2)) for _ in range(branches)]
    pairs = np.array([p for p in pairs if p[0] != p[1]])
    seg = pts[pairs]
    clipped = (rng.random((len(seg), 2)) < 0.1) if clip else np.zeros((len(seg), 2), bool)
    mid = rng.uniform(1, 9, len(seg))
    d = dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), seg, np.arange(len(seg)), clipped,
                   depths=(np.zeros(0), np.stack([mid, mid], axis=1), mid))
    h, w, m = 2 * a, a / 2, a / 4
    plan, told = dc.Halo(d), dc.Halo(d)
    if few_first:       # pens so wide that most halos are shortened to nothing
        big = 40 * a
        assert np.array_equal(plan.segments(2 * big, big / 2, big / 4),
                              plain_halos(seg, clipped, plan.order, 2 * big, big / 2, big / 4)[1])
    cot, halos = plain_halos(seg, clipped, plan.order, h, w, m)
    assert np.array_equal(plan.segments(h, w, m), halos)
    assert np.array_equal(plan.cot, cot)
    assert np.array_equal(told.cot, cot)
    assert np.array_equal(told.segments(h, w, m), halos)
