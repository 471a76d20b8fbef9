"""The clipper works through big scenes in blocks (clip.CHUNK points or edges at a
time, so that its passes run in cache); each point and edge is decided on its own, so
blocks of any size give the very arrays one block gives, to the bit."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import durer_core as dc
from durer_core import clip

from .test_render_properties import scenes, views

# seconds each (make test-fast leaves them out; make test and CI run them)
pytestmark = pytest.mark.slow

props = settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])

FIELDS = ("dots", "dot_vertices", "segments", "segment_edges", "segment_clipped",
          "segment_params", "dot_depths", "segment_depths", "segment_midpoint_depths")


def arrays(model: dc.Model, view: dc.View, precision: str, strategy: str,
           chunk: int) -> dict[str, bytes]:
    """Every array of the drawing, as bytes (so that -0.0 and 0.0 differ), rendered
    with blocks of `chunk`."""
    was = clip.CHUNK
    clip.CHUNK = chunk
    try:
        d = dc.render(model, view, precision=precision, strategy=strategy)
        return {name: np.ascontiguousarray(getattr(d, name)).tobytes() for name in FIELDS}
    finally:
        clip.CHUNK = was


@props
@given(scenes(max_vertices=30), views(), st.sampled_from(["float32", "float64"]),
       st.sampled_from(dc.STRATEGIES), st.integers(1, 7))
def test_blocks_of_any_size_give_the_same_drawing(model, view, precision, strategy, chunk):
    assert clip.CHUNK >= 1000                  # the scenes here fit in one block
    whole = arrays(model, view, precision, strategy, clip.CHUNK)
    assert arrays(model, view, precision, strategy, chunk) == whole


@pytest.mark.parametrize("precision", ["float32", "float64"])
def test_blocks_agree_on_the_benchmarks_straddling_scene(precision):
    """Every edge clipped, a fifth of them from behind the eye through all five planes,
    some ends refined in double-double: blocks that split the refined rows apart."""
    import sys
    from pathlib import Path
    sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "bench"))
    from scenes import random_scene, straddle_scene

    for make in (straddle_scene, random_scene):
        v, e = make(3000)
        model = dc.Model(v, e)
        whole = arrays(model, dc.View(), precision, "vertex", clip.CHUNK)
        for chunk in (1, 97, 1024):
            assert arrays(model, dc.View(), precision, "vertex", chunk) == whole


# -- the double-double refinement, one batch for every plane ----------------------------
def _dd_distance(f: clip.Frame, plane: int, p: list[np.ndarray]):
    """The refinement's distance to one plane, as it was computed a plane at a time."""
    from durer_core import ddouble as dd
    x, y, z = (dd.from_float(c) for c in p)
    if plane == clip.NEAR:
        return dd.sub(z, dd.from_float(f.near))
    if plane == clip.FAR:
        return dd.sub(dd.from_float(f.far), z)
    coord, bound = {clip.LEFT: (x, f.xmin), clip.RIGHT: (x, f.xmax),
                    clip.BOTTOM: (y, f.ymin), clip.TOP: (y, f.ymax)}[plane]
    bz = dd.two_prod(np.float64(bound), p[2])
    return dd.sub(coord, bz) if plane in (clip.LEFT, clip.BOTTOM) else dd.sub(bz, coord)


def refine_a_plane_at_a_time(f: clip.Frame, a, b, code):
    """Frame._refine as it was before it batched the planes and the coordinates."""
    from durer_core import ddouble as dd
    k = len(code)
    t = dd.from_float(np.zeros(k))
    rest = dd.from_float(np.ones(k))
    plane = np.zeros(k, dtype=np.int64)
    for q in range(f.nplanes):
        rows = np.flatnonzero((code >> q) & 1)
        if rows.size == 0:
            continue
        ra, rb = [c.take(rows) for c in a], [c.take(rows) for c in b]
        da, db = _dd_distance(f, q, ra), _dd_distance(f, q, rb)
        gap = dd.sub(da, db)
        tq = dd.div(da, gap)
        cq = dd.neg(dd.div(db, gap))
        tr, cr = dd.take(t, rows), dd.take(rest, rows)
        later = np.where((tq[0] > 0.5) & (tr[0] > 0.5), dd.greater(cr, cq), dd.greater(tq, tr))
        r = rows[later]
        t[0][r], t[1][r] = tq[0][later], tq[1][later]
        rest[0][r], rest[1][r] = cq[0][later], cq[1][later]
        plane[r] = q
    flip = t[0] > 0.5
    s = dd.where(flip, rest, t)
    base = [np.where(flip, cb, ca) for ca, cb in zip(a, b, strict=True)]
    far = [np.where(flip, ca, cb) for ca, cb in zip(a, b, strict=True)]
    p = [dd.add(dd.from_float(ca), dd.mul(s, dd.two_sum(cb, -ca)))
         for ca, cb in zip(base, far, strict=True)]
    qz = p[2]
    if f.far is not None:
        qz = dd.where(plane == clip.FAR, dd.from_float(np.full(k, f.far)), qz)
    qz = dd.where((plane == clip.NEAR) | (qz[0] < f.near), dd.from_float(np.full(k, f.near)),
                  qz)
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        xp = dd.div(p[0], qz)[0]
        yp = dd.div(p[1], qz)[0]
        for c, num in ((xp, p[0][0]), (yp, p[1][0])):
            bad = ~np.isfinite(c)
            if bad.any():
                c[bad] = num[bad] / qz[0][bad]
    f._snap(xp, yp, plane)
    return xp, yp, np.stack([p[0][0], p[1][0], qz[0]], axis=1)


wide = st.floats(-20, 20, allow_nan=False, width=64)


@props
@given(views(), st.lists(st.tuples(wide, wide, st.floats(-5, 20, width=64),
                                   st.floats(0, 1), st.floats(0, 1), st.floats(0, 1)),
                         min_size=1, max_size=40))
def test_one_batch_for_every_plane_refines_as_a_plane_at_a_time(view, rows):
    """Ends outside one to five planes (behind the eye, beyond a corner), each edge to a
    point inside the volume."""
    f = clip.Frame(view, np.float64, 0)
    r = np.array(rows)
    a = [r[:, 0].copy(), r[:, 1].copy(), r[:, 2].copy()]
    zb = f.near + r[:, 5] * ((f.far if f.far is not None else 20.0) - f.near)
    b = [(f.xmin + r[:, 3] * f.width) * zb, (f.ymin + r[:, 4] * f.height) * zb, zb]
    code = f.outcodes(f.distances(*a))
    inside = f.outcodes(f.distances(*b)) == 0
    keep = (code != 0) & inside
    a, b, code = [c[keep] for c in a], [c[keep] for c in b], code[keep]
    if len(code) == 0:
        return
    got = f._refine(a, b, code)
    want = refine_a_plane_at_a_time(f, a, b, code)
    for g, w in zip(got, want, strict=True):
        assert np.ascontiguousarray(g).tobytes() == np.ascontiguousarray(w).tobytes()
