"""Every precision and both strategies against the exact Fraction oracle, on random
scenes that cross every plane and reach behind the eye."""

import sys
from pathlib import Path

import numpy as np
import pytest

import durer_core as dc

from . import oracle

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
from scenes import near_aperture_scene  # noqa: E402

VIEWS = {
    "book": dc.View(),
    "narrow off-centre": dc.View(xmin=0.95, xmax=1.05, ymin=-0.3, ymax=-0.2, near=0.001),
    "near and far": dc.View(xmin=-1, xmax=1, ymin=-1, ymax=1, near=1.0, far=8.0, scale=250),
}


def random_model(seed, n=40, m=120, spread=10.0):
    rng = np.random.default_rng(seed)
    v = rng.uniform(-spread, spread, (n, 3))
    v[: n // 2, 2] = rng.uniform(-1, spread, n // 2)
    # a few vertices in front, inside the narrow window too
    z = rng.uniform(0.5, 6, n // 4)
    v[-(n // 4):] = np.stack([rng.uniform(0.9, 1.1, n // 4) * z,
                              rng.uniform(-0.35, -0.15, n // 4) * z, z], axis=1)
    a = rng.integers(0, n, m)
    b = (a + rng.integers(1, n, m)) % n
    return dc.Model(v, np.stack([a, b], axis=1))


@pytest.mark.slow
@pytest.mark.parametrize("view", VIEWS.values(), ids=VIEWS.keys())
@pytest.mark.parametrize("strategy", dc.STRATEGIES)
@pytest.mark.parametrize("precision", ["float64", "float32"])
def test_float_against_oracle(view, strategy, precision):
    checked = 0
    worst = 0.0
    for seed in range(8):
        m = random_model(seed)
        d = dc.render(m, view, precision=precision, strategy=strategy)
        w, c = oracle.compare(m, view, d, precision)
        worst, checked = max(worst, w), checked + c
    assert checked > 200                       # the scenes really exercise the view
    if precision == "float64" and view.near >= 0.001 and view.xmax - view.xmin >= 0.1:
        assert worst <= 1e-9                   # the contract for coordinates within 10


@pytest.mark.slow
@pytest.mark.parametrize("view", VIEWS.values(), ids=VIEWS.keys())
def test_exact_is_correctly_rounded(view):
    """The exact precision agrees with the oracle to the last bit, decisions included."""
    from fractions import Fraction as F
    for seed in range(4):
        m = random_model(seed, n=30, m=80)
        d = dc.render(m, view, precision="exact")
        pts = oracle.exact_scene(m.vertices)
        want_dots = [i for i, p in enumerate(pts) if oracle.inside(view, p)]
        assert d.dot_vertices.tolist() == want_dots
        for i, dot in zip(want_dots, d.dots.tolist(), strict=True):
            assert dot == [float(c) for c in oracle.picture(view, pts[i])]
        want = []
        for j, (i0, i1) in enumerate(m.edges.tolist()):
            r = oracle.interval(view, pts[i0], pts[i1])
            if r is not None:
                ends = [oracle.picture(view, oracle.point(pts[i0], pts[i1], t)) for t in r]
                want.append((j, [[float(c) for c in e] for e in ends], [r[0] > 0, r[1] < 1]))
        assert d.segment_edges.tolist() == [j for j, _, _ in want]
        assert d.segments.tolist() == [s for _, s, _ in want]
        assert d.segment_clipped.tolist() == [c for _, _, c in want]
        assert F(0) <= min(F(x) for x in d.segments.ravel().tolist() or [0])


def test_near_aperture_edges_float64():
    """Long edges (coordinates within 10) that cross the near plane inside the
    window's aperture: the hardest case for the 1e-9 mm contract."""
    view = dc.View(xmin=0.95, xmax=1.05, ymin=-0.05, ymax=0.05, near=0.001)
    oracle.check_float64_contract(dc.Model(*near_aperture_scene(75)), view)


@pytest.mark.slow
@pytest.mark.parametrize("k", [-1000, -1030, -1040])
@pytest.mark.parametrize("precision", ["float64", "float32"])
def test_float_against_oracle_at_subnormal_scale(k, precision):
    """Random scenes scaled by 2**k, near alike: the inputs lose bits, but the picture
    of what was given stays within the bound (the renderer scales such scenes up)."""
    s = 2.0 ** k
    checked = 0
    for seed in range(4):
        m0 = random_model(seed)
        m = dc.Model(m0.vertices * s, m0.edges)
        view = dc.View(near=0.001 * s)
        _, c = oracle.compare(m, view, dc.render(m, view, precision=precision), precision)
        checked += c
    assert checked > 50
