"""Edges with one end near the eye and the other far away (issue 26.1): the visible
piece may be a fraction of the edge far below float64's 2**-53, and float64 must
still decide it and place its ends as if the edge were only as long as the piece.

Checked against the Fraction oracle (tests/core/oracle.py): every visible piece
whose exact projection is longer than 1e-9 mm is drawn, with both ends within
1e-9 mm of the exact ones, and nothing longer than 1e-9 mm is drawn that is not
there; the depths of the drawn ends are as good as their positions.
"""

import math
from fractions import Fraction as F

import numpy as np
import pytest

import durer_core as dc

from . import oracle
from .test_depths import exact_depth

VIEWS = {
    "book": dc.View(),
    "off-centre, near 0.01": dc.View(xmin=0.95, xmax=1.05, ymin=-0.05, ymax=0.05, near=0.01),
}
TOLERANCE_MM = 1e-9


def _unit(rng, n):
    d = rng.normal(size=(n, 3))
    return d / np.linalg.norm(d, axis=1)[:, None]


def far_family(view, far_exponent, n=150, seed=0):
    """n edges, each with one end within distance 1 of the eye and the other out to
    10**far_exponent, in either order.  The near ends: a third inside the view volume,
    a third anywhere in the unit ball, a third just behind the eye; the far ends: half
    in any direction, half toward the window (within twice its reach, so that some
    lie inside the volume and some just outside a side plane)."""
    rng = np.random.default_rng(seed)
    k = n // 3
    z = view.near * 10.0 ** rng.uniform(0, math.log10(1 / (2 * view.near)), k)
    inside = np.stack([rng.uniform(view.xmin, view.xmax, k) * z,
                       rng.uniform(view.ymin, view.ymax, k) * z, z], axis=1)
    ball = _unit(rng, k) * 10.0 ** rng.uniform(-4, 0, (k, 1))
    behind = _unit(rng, n - 2 * k) * 10.0 ** rng.uniform(-4, 0, (n - 2 * k, 1))
    behind[:, 2] = -np.abs(behind[:, 2])
    near = np.concatenate([inside, ball, behind])
    rng.shuffle(near)
    reach = max(abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))
    cx, cy = (view.xmin + view.xmax) / 2, (view.ymin + view.ymax) / 2
    h = n // 2
    toward = np.stack([cx + rng.uniform(-1, 1, n - h) * (view.xmax - view.xmin),
                       cy + rng.uniform(-1, 1, n - h) * (view.ymax - view.ymin),
                       np.ones(n - h)], axis=1)
    toward /= np.linalg.norm(toward, axis=1)[:, None]
    assert reach > 0
    direction = np.concatenate([_unit(rng, h), toward])
    far = direction * 10.0 ** rng.uniform(0, far_exponent, (n, 1))
    swap = rng.random(n) < 0.5
    first = np.where(swap[:, None], far, near)
    second = np.where(swap[:, None], near, far)
    v = np.empty((2 * n, 3))
    v[0::2], v[1::2] = first, second
    return dc.Model(v, np.arange(2 * n).reshape(n, 2))


def exact_pieces(model, view):
    """For each edge: None, or (t0, t1, the exact picture ends, the exact 3D ends)."""
    pts = oracle.exact_scene(model.vertices)
    out = []
    for i0, i1 in model.edges.tolist():
        r = oracle.interval(view, pts[i0], pts[i1])
        if r is None:
            out.append(None)
            continue
        ends = [oracle.point(pts[i0], pts[i1], t) for t in r]
        out.append((r, [oracle.picture(view, q) for q in ends], ends))
    return out


def check(model, view, drawing, pieces, depths=True):
    """The issue's target on one drawing; returns (pieces checked, how many of them
    are a fraction of their edge below 2**-53)."""
    segs = dict(zip(drawing.segment_edges.tolist(), range(len(drawing.segment_edges)),
                    strict=True))
    checked = tiny = 0
    for j, piece in enumerate(pieces):
        row = segs.get(j)
        if piece is None:
            if row is not None:
                (x0, y0), (x1, y1) = drawing.segments[row].tolist()
                length = math.hypot(x1 - x0, y1 - y0)
                assert length <= TOLERANCE_MM, f"edge {j}: drawn ({length:g} mm), not there"
            continue
        (t0, t1), ex, ends = piece
        length = math.hypot(float(ex[0][0] - ex[1][0]), float(ex[0][1] - ex[1][1]))
        if row is None:
            assert length <= TOLERANCE_MM, f"edge {j}: visible ({length:g} mm) but not drawn"
            continue
        got = drawing.segments[row].tolist()
        for k in range(2):
            err = max(abs(float(F(got[k][c]) - ex[k][c])) for c in range(2))
            assert err <= TOLERANCE_MM, f"edge {j} end {k}: off by {err:g} mm"
            if depths:
                want = exact_depth(ends[k])
                # as good as the position: docs/core.md's bound, and a few ulps
                lim = 1e-13 * want * (view.xmax - view.xmin) + 4e-16 * want
                got_d = drawing.segment_depths[row, k]
                assert abs(got_d - want) <= lim, f"edge {j} end {k}: depth {got_d!r} != {want!r}"
        checked += 1
        tiny += (t1 - t0) < F(2) ** -53
    return checked, tiny


@pytest.fixture(scope="module")
def families():
    out = {}
    for name, view in VIEWS.items():
        for far_exponent in (15, 100, 299):
            for seed in range(2):
                m = far_family(view, far_exponent, seed=seed)
                out[(name, far_exponent, seed)] = (m, view, exact_pieces(m, view))
    return out


def test_the_issue_s_edge_is_drawn_whole():
    d = dc.render(dc.Model([[0, 0, 0.5], [3e15, 0, 1e15]], [[0, 1]]), dc.View())
    assert d.segments.tolist() == [[[50.0, 50.0], [0.0, 50.0]]]
    assert d.segment_clipped.tolist() == [[False, True]]
    # the piece from (0, 0, 0.5) to (0.3, 0, 0.6): its far end is 0.6708... away
    assert abs(d.segment_depths[0, 1] - math.sqrt(0.45)) <= 1e-15
    flipped = dc.render(dc.Model([[3e15, 0, 1e15], [0, 0, 0.5]], [[0, 1]]), dc.View())
    assert flipped.segments.tolist() == [[[0.0, 50.0], [50.0, 50.0]]]


@pytest.mark.slow
def test_segment_params_follow_the_end_measured_from_the_nearer_vertex(families):
    # a clipped end's t is measured from the vertex it was interpolated from (flip):
    # segment_params give it from the edge's first vertex all the same, as exact does
    for (name, far_exponent, seed), (m, view, _) in families.items():
        if seed:
            continue
        got, want = dc.render(m, view), dc.render(m, view, precision="exact")
        assert got.segment_edges.tolist() == want.segment_edges.tolist()
        p, q = got.segment_params, want.segment_params
        # relative to the nearer end of the edge: a tiny piece keeps its digits
        near = np.minimum(np.abs(q), np.abs(1 - q))
        assert np.all(np.abs(p - q) <= 1e-9 * near + 1e-300), (name, far_exponent)


@pytest.mark.parametrize("far_exponent", [15, 100, 299])
@pytest.mark.parametrize("view_name", VIEWS)
def test_float64_draws_every_piece_near_the_eye(families, view_name, far_exponent):
    checked = tiny = 0
    for seed in range(2):
        m, view, pieces = families[(view_name, far_exponent, seed)]
        for strategy in dc.STRATEGIES:
            c, t = check(m, view, dc.render(m, view, strategy=strategy), pieces)
            checked, tiny = checked + c, tiny + t
    # the families really are what they say: many pieces, many below 2**-53 of
    # their edges (what t0 + t1 < 1 cannot tell from nothing)
    assert checked >= 250 and tiny >= (8 if far_exponent == 15 else 120), (checked, tiny)


@pytest.mark.slow
def test_both_strategies_agree_to_the_bit_on_far_ends(families):
    for m, view, _ in families.values():
        a, b = (dc.render(m, view, strategy=s) for s in dc.STRATEGIES)
        for name in ("segments", "segment_edges", "segment_clipped", "segment_depths"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), name


@pytest.mark.parametrize("far_exponent", [15, 30])
@pytest.mark.parametrize("view_name", VIEWS)
def test_float32_decides_the_same_pieces_in_its_own_range(families, view_name,
                                                          far_exponent):
    """float32 (no refinement, its own rounding, coordinates below 3.4e38) draws every
    piece the exact answer has that is longer than its own error, here 1e-3 mm."""
    drawn = 0
    if far_exponent == 15:
        m, view, pieces = families[(view_name, 15, 0)]
    else:
        view = VIEWS[view_name]
        m = far_family(view, far_exponent, seed=7)
        pieces = exact_pieces(m, view)
    d = dc.render(m, view, precision="float32")
    segs = dict(zip(d.segment_edges.tolist(), d.segments.tolist(), strict=True))
    for j, piece in enumerate(pieces):
        if piece is None:
            continue
        _, ex, _ = piece
        length = math.hypot(float(ex[0][0] - ex[1][0]), float(ex[0][1] - ex[1][1]))
        if length > 1e-3:
            assert j in segs, f"edge {j}: visible ({length:g} mm) but not drawn"
            drawn += 1
    assert drawn >= 60
