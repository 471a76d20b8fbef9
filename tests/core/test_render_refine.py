"""float64's 1e-9 mm where plain float64 cannot reach it: clipped ends that the
double-double refinement recomputes (durer_core/ddouble.py, Frame._refine in
durer_core/clip.py), on every platform, with no extended type."""

import numpy as np
import pytest

import durer_core as dc
from durer_core import clip

from . import oracle

#: non-dyadic bounds (their float64 products round) and an off-centre window
VIEWS = {
    "centred": dc.View(xmin=-0.05, xmax=0.05, ymin=-0.05, ymax=0.05, near=0.001),
    "off-centre": dc.View(xmin=0.95, xmax=1.05, ymin=-0.05, ymax=0.05, near=0.001),
}
SIDES = ("left", "right", "bottom", "top")


def nearly_in_plane(view, side, n=120, seed=0):
    """Edges whose two ends lie 1e-12 to 1e-6 from a side plane (its signed distance),
    on opposite sides of it (half of them outside first), with depths 0.5 to 8 and
    coordinates within 10: the clip's parameter is ill-conditioned."""
    rng = np.random.default_rng(seed)
    bound = {"left": view.xmin, "right": view.xmax, "bottom": view.ymin, "top": view.ymax}[side]
    inward = 1.0 if side in ("left", "bottom") else -1.0    # distance grows inward
    rows = []
    for i in range(n):
        z = rng.uniform(0.5, 8.0, 2)
        d = 10.0 ** rng.uniform(-12, -6, 2) * np.array([-1.0, 1.0])
        if i % 2:
            d = d[::-1]
        # the other coordinate runs across the window and past it
        lo, hi = ((view.ymin, view.ymax) if side in ("left", "right") else (view.xmin, view.xmax))
        other = rng.uniform(lo - 0.3 * (hi - lo), hi + 0.3 * (hi - lo), 2) * z
        along = bound * z + inward * d
        ends = [(along[k], other[k], z[k]) if side in ("left", "right")
                else (other[k], along[k], z[k]) for k in range(2)]
        rows += ends
    v = np.array(rows)
    return dc.Model(v, np.arange(len(v)).reshape(-1, 2))


def worst_error(model, view, strategy="vertex"):
    d = dc.render(model, view, strategy=strategy)
    # the ends are 1e-12 and more from their plane, far above float64's rounding of the
    # distances (about 1e-15 here): every decision is certain, so nothing is skipped
    return oracle.compare(model, view, d, "float64", skip_within=2.0 ** -60)


@pytest.mark.slow
@pytest.mark.parametrize("side", SIDES)
@pytest.mark.parametrize("view", VIEWS.values(), ids=VIEWS.keys())
def test_nearly_in_plane_edges_are_within_1e_9_mm(view, side, monkeypatch):
    m = nearly_in_plane(view, side)
    for strategy in dc.STRATEGIES:
        worst, checked = worst_error(m, view, strategy)
        assert checked >= 60
        assert worst <= 1e-9, worst
    # ... which plain float64 misses: the suite really is ill-conditioned
    monkeypatch.setattr(clip, "REFINE_ABOVE", np.inf)
    with pytest.raises(AssertionError, match="error"):
        worst_error(m, view)


@pytest.mark.slow
@pytest.mark.parametrize("view", VIEWS.values(), ids=VIEWS.keys())
def test_edges_from_far_corners_through_the_aperture(view):
    """From the far corners of the |coordinate| <= 10 box, through the near plane
    inside the window's aperture, to the other side of the eye."""
    rng = np.random.default_rng(5)
    rows = []
    for sx in (-1, 1):
        for sy in (-1, 1):
            for _ in range(25):
                a = np.array([sx * 10.0, sy * 10.0, 10.0]) * rng.uniform(0.9, 1.0, 3)
                q = np.array([rng.uniform(view.xmin, view.xmax) * view.near,
                              rng.uniform(view.ymin, view.ymax) * view.near, view.near])
                b = q + (q - a) * rng.uniform(0.01, 0.1)     # just behind the eye
                rows += [a, b]
    v = np.array(rows)
    for d in oracle.check_float64_contract(dc.Model(v, np.arange(len(v)).reshape(-1, 2)), view):
        assert d.segment_clipped[:, 1].all()          # every edge cut at the near plane


def scenes():
    """Scenes that take every path: refined near the eye, refined in-plane, ordinary."""
    from .test_render_oracle import random_model
    yield nearly_in_plane(VIEWS["off-centre"], "right"), VIEWS["off-centre"]
    yield nearly_in_plane(VIEWS["centred"], "top"), VIEWS["centred"]
    yield random_model(3), dc.View(near=0.001)
    yield random_model(4), VIEWS["off-centre"]


def test_no_extended_type_gives_the_same_drawings_to_the_bit(monkeypatch):
    """As on a platform whose numpy.longdouble is float64 (Windows, macOS on ARM)."""
    normal = [dc.render(m, v, strategy=s) for m, v in scenes() for s in dc.STRATEGIES]
    monkeypatch.setattr(np, "longdouble", np.float64)
    monkeypatch.setattr(np, "float128", np.float64, raising=False)
    again = [dc.render(m, v, strategy=s) for m, v in scenes() for s in dc.STRATEGIES]
    for a, b in zip(normal, again, strict=True):
        for name in ("dots", "dot_vertices", "segments", "segment_edges", "segment_clipped"):
            assert np.array_equal(getattr(a, name), getattr(b, name))


def refined_codes(monkeypatch, model, view) -> np.ndarray:
    """The outcodes of the clipped ends that render() refined."""
    codes = []
    original = clip.Frame._refine

    def recording(self, a, b, code):
        codes.append(np.array(code))
        return original(self, a, b, code)
    monkeypatch.setattr(clip.Frame, "_refine", recording)
    dc.render(model, view)
    return np.concatenate(codes) if codes else np.zeros(0, np.uint8)


def test_the_trigger_refines_ill_conditioned_and_near_eye_ends_only(monkeypatch):
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
    from scenes import inside_scene, straddle_scene

    # the benchmark's scene where every edge crosses one plane: the ends cut at a side
    # plane are never refined, those cut at the near plane from behind the eye are
    v, e = straddle_scene(20_000)
    model = dc.Model(v, e)
    codes = refined_codes(monkeypatch, model, dc.View())
    behind = model.vertices[1::2, 2] < 0
    assert 0 < len(codes) <= behind.sum()
    assert ((codes >> clip.NEAR) & 1).all()
    # mostly inside: a handful at most of the ~270 clipped ends
    v, e = inside_scene(20_000)
    d = dc.render(dc.Model(v, e))
    refined = refined_codes(monkeypatch, dc.Model(v, e), dc.View())
    assert len(refined) <= 0.01 * d.segment_clipped.sum()
    # and nearly-in-plane edges are where they cross their plane (unless another plane
    # cuts them later, which then decides the end)
    m = nearly_in_plane(VIEWS["centred"], "left")
    codes = refined_codes(monkeypatch, m, VIEWS["centred"])
    drawn = len(dc.render(m, VIEWS["centred"]).segments)
    assert ((codes >> clip.LEFT) & 1).sum() >= 0.75 * drawn > 60


@pytest.mark.parametrize("k", [900, 980, 990, 992])
def test_refined_scenes_scale_to_1e300(k):
    """Splitting overflows above 2**996: scenes up to the coordinate limit are scaled
    first, so a refined scene scaled by 2**k draws the same picture to the bit."""
    view = VIEWS["off-centre"]
    m = nearly_in_plane(view, "left", n=40)
    big = dc.Model(np.ldexp(m.vertices, k), m.edges)
    assert big.max_abs <= dc.MAX_COORDINATE
    scaled = dc.View(xmin=view.xmin, xmax=view.xmax, ymin=view.ymin, ymax=view.ymax,
                     near=np.ldexp(view.near, k))
    a, b = dc.render(m, view), dc.render(big, scaled)
    assert np.array_equal(a.segments, b.segments)
    assert np.array_equal(a.segment_edges, b.segment_edges)


def scene_for(view, spread, seed, n=60, m=300):
    """Half the vertices inside the view volume at depths from near to `spread`
    (log-uniform), half anywhere within `spread`; random edges among them."""
    rng = np.random.default_rng(seed)
    k = n // 2
    z = np.exp(rng.uniform(np.log(view.near), np.log(spread), k))
    inside = np.stack([rng.uniform(view.xmin, view.xmax, k) * z,
                       rng.uniform(view.ymin, view.ymax, k) * z, z], axis=1)
    v = np.concatenate([inside, rng.uniform(-spread, spread, (n - k, 3))])
    a = rng.integers(0, n, m)
    return dc.Model(v, np.stack([a, (a + rng.integers(1, n, m)) % n], axis=1))


WIDE = {
    "1e8 from a narrow window, near 1e-8": (
        1e8, dc.View(xmin=0.3, xmax=0.301, ymin=-0.0005, ymax=0.0005, near=1e-8)),
    "1e6, near 1e-9": (1e6, dc.View(xmin=-1e-3, xmax=1e-3, ymin=-1e-3, ymax=1e-3, near=1e-9)),
    "1e12, window at 100, far": (
        1e12, dc.View(xmin=99.9, xmax=100.1, ymin=-0.1, ymax=0.1, near=1e-6, far=1e13)),
    "window at 1e5": (10, dc.View(xmin=1e5, xmax=1e5 + 0.1, ymin=-0.05, ymax=0.05, near=1e-3)),
    "1e200, near 1e-100": (1e200, dc.View(near=1e-100)),
}


@pytest.mark.slow
@pytest.mark.parametrize("spread, view", WIDE.values(), ids=WIDE.keys())
def test_the_general_bound_far_outside_the_1e_9_domain(spread, view):
    """The general bound of docs/core.md, which oracle.bound and oracle.decision_bound
    state, on scenes that magnify everything: huge coordinates seen from right at
    the eye, narrow and far off-centre windows."""
    checked = 0
    for seed in range(3):
        m = scene_for(view, spread, seed)
        for strategy in dc.STRATEGIES:
            _, c = oracle.compare(m, view, dc.render(m, view, strategy=strategy), "float64")
            checked += c
    assert checked > 500
