"""dc.Halo: the haloed lines' order and the halos shortened where segments share ends."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import durer_core as dc


def drawing(segments, mid, clipped=None):
    seg = np.asarray(segments, dtype=np.float64)
    k = len(seg)
    mid = np.asarray(mid, dtype=np.float64)
    return dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), seg, np.arange(k),
                      np.zeros((k, 2), bool) if clipped is None else clipped,
                      depths=(np.zeros(0), np.stack([mid, mid], axis=1), mid))


def test_farthest_first_by_the_midpoint_depth():
    d = dc.render(dc.cube())
    h = dc.Halo(d)
    mids = d.segment_midpoint_depths[h.order]
    assert np.all(np.diff(mids) <= 0)
    # the cube's back face (z = 3.5) is drawn before its front face (z = 2.5)
    back = [k for k, e in enumerate(d.segment_edges) if e in (4, 5, 6, 7)]
    front = [k for k, e in enumerate(d.segment_edges) if e in (0, 1, 2, 3)]
    pos = {int(s): i for i, s in enumerate(h.order)}
    assert max(pos[k] for k in back) < min(pos[k] for k in front)


def test_unknown_depths_are_drawn_last():
    d = drawing([[[0, 0], [1, 0]], [[0, 1], [1, 1]], [[0, 2], [1, 2]]], [np.nan, 2.0, 5.0])
    assert dc.Halo(d).order.tolist() == [2, 1, 0]


def test_equal_depths_do_not_depend_on_the_drawings_order():
    a = [[[0, 0], [1, 0]], [[5, 5], [6, 7]], [[2, 2], [0, 3]]]
    d1, d2 = drawing(a, [1, 1, 1]), drawing(a[::-1], [1, 1, 1])
    h1, h2 = dc.Halo(d1), dc.Halo(d2)
    assert np.array_equal(h1.lines(), h2.lines())
    assert np.array_equal(h1.segments(1, 0.3), h2.segments(1, 0.3))


def test_cot_of_the_smallest_angle_at_each_shared_end():
    v = (10.0, 10.0)
    ends = [(20.0, 10.0), (10.0 + 10 * math.cos(0.5), 10 + 10 * math.sin(0.5)), (10.0, 0.0)]
    seg = [[v, e] for e in ends] + [[[30, 30], [40, 40]]]
    h = dc.Halo(drawing(seg, [1, 2, 3, 4]))
    # 0 and 0.5 rad are nearest each other; the one at -90 degrees is 90 from the first
    np.testing.assert_allclose(h.cot[:3, 0], [1 / math.tan(0.5), 1 / math.tan(0.5), 0.0],
                               atol=1e-12)
    assert np.all(h.cot[:, 1] == -np.inf) and h.cot[3, 0] == -np.inf   # nothing shared


def test_a_clipped_end_is_not_shared():
    seg = [[[10, 10], [20, 10]], [[10, 10], [10, 20]]]
    clipped = np.array([[True, False], [False, False]])
    h = dc.Halo(drawing(seg, [1, 2], clipped))
    assert h.cot[0, 0] == -np.inf and h.cot[1, 0] == -np.inf


def test_halos_pull_back_from_shared_ends_by_the_formula():
    seg = [[[10, 10], [30, 10]], [[10, 10], [10, 30]]]                # a right angle
    h = dc.Halo(drawing(seg, [2, 1]))
    halos = h.segments(halo_half=1.0, line_half=0.25, margin=0.05)
    lines = h.lines()
    pull = 0.25 + 0.05 + (1.0 + 0.25 + 0.05) * max(0.0, 1 / math.tan(math.pi / 2))
    for k in range(2):
        np.testing.assert_allclose(np.hypot(*(halos[k, 0] - lines[k, 0])), pull, atol=1e-12)
        assert np.array_equal(halos[k, 1], lines[k, 1])                 # the free end


def test_a_segment_doubled_has_no_halo():
    seg = [[[10, 10], [30, 10]], [[10, 10], [30, 10]]]
    halos = dc.Halo(drawing(seg, [2, 1])).segments(1.0, 0.25)
    assert np.array_equal(halos[:, 0], halos[:, 1])                     # length 0


@pytest.mark.slow
@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6), st.integers(0, 6),
                          st.integers(0, 6)), min_size=1, max_size=12),
       st.floats(0.1, 2.0), st.floats(0.05, 0.5))
def test_a_halo_is_within_its_segment_and_never_reaches_a_shared_end(raw, h, w):
    seg = np.array([[[a, b], [c, d]] for a, b, c, d in raw if (a, b) != (c, d)], float)
    if len(seg) == 0:
        return
    halo = dc.Halo(drawing(seg, np.arange(len(seg), dtype=float)))
    hs, ls = halo.segments(h, w), halo.lines()
    for (p, q), (a, b), cot in zip(hs, ls, halo.cot[halo.order], strict=True):
        n = np.hypot(*(b - a))
        for x in (p, q):        # on the segment, between its ends
            u, r = b - a, x - a
            assert abs(u[0] * r[1] - u[1] * r[0]) <= 1e-9 * n * n
            assert -1e-9 <= np.dot(x - a, b - a) <= n * n * (1 + 1e-9)
        for end, x, c in ((a, p, cot[0]), (b, q, cot[1])):
            if c > -np.inf and not np.array_equal(p, q):
                assert np.hypot(*(x - end)) >= w * (1 - 1e-6)    # float32 pull-backs


def test_halo_refuses_what_is_not_a_drawing():
    with pytest.raises(TypeError):
        dc.Halo(dc.cube())


def test_the_plan_reports_its_progress_and_can_be_cancelled():
    d = dc.render(dc.cube())
    calls = []
    plan = dc.Halo(d, progress=lambda done, total: calls.append((done, total)))
    assert calls[0] == (0, calls[0][1]) and calls[-1] == (calls[0][1], calls[0][1])
    done = [c[0] for c in calls]
    assert done == sorted(done) and len(set(done)) > 3          # steps, in order
    assert np.array_equal(plan.order, dc.Halo(d).order)
    for stop_at in (0, 2, 4):
        with pytest.raises(dc.Cancelled):
            dc.Halo(d, progress=lambda done, total, s=stop_at: done < s or (done > s and None))
