"""The cheaper bookkeeping behind visible_lines at 1e6 edges, each against the
slower form it replaced: the sort with the index in the low bits against a stable
argsort, the fine map's triangle culling from its own entries against deeper() over
the occluders' squares, its slimmed entries against the full ones for the faces
hiding() names, its dense look-up against the search, the lonely dots' mask against
isin, and the pairs' grid of what a cull kept against the whole grid without() the
rest.  (That the answer stays bit for bit main's is the bench's comparison; the
oracle tests check it is right.)"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import durer_core as dc
from durer_core import visgrid, visibility, visocclude
from durer_core.visscene import Scene
from tests.scenes import generate


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 3000), st.sampled_from([2, 50, 2 ** 20, 2 ** 40, 2 ** 62]),
       st.sampled_from([np.int64, np.int32]), st.booleans(), st.integers(0, 2 ** 31))
def test_the_packed_sort_is_the_stable_argsort(n, top, dtype, negative, seed):
    rng = np.random.default_rng(seed)
    top = min(top, np.iinfo(dtype).max)
    key = rng.integers(-top if negative else 0, top, n).astype(dtype)
    got = visgrid.stable_argsort(key)
    assert got.dtype == np.int64
    assert np.array_equal(got, np.argsort(key, kind="stable"))


def _fine_inputs(monkeypatch, faces: int):
    """The arguments visible_lines gives the fine map's build (tubes of faces faces,
    the size rule lowered), the occluders' squares copied before build takes them."""
    monkeypatch.setattr(visocclude, "FINE_ITEMS", 0)
    seen = {}
    build = visocclude.build

    def spy(zmax, occluder, pts, inner, twin, cells, g, scale):
        if isinstance(cells, list):
            seen.update(args=(zmax, occluder, pts, inner, twin), g=g, scale=scale,
                        cells=(cells[0].copy(), cells[1].copy()))
        return build(zmax, occluder, pts, inner, twin, cells, g, scale)

    monkeypatch.setattr(visocclude, "build", spy)
    dc.visible_lines(generate.tubes(faces), dc.View())
    assert seen, "no fine map was built"
    return seen


@pytest.fixture(scope="module")
def fine(request):
    mp = pytest.MonkeyPatch()
    try:
        yield _fine_inputs(mp, 6_000)
    finally:
        mp.undo()


def _map(fine) -> visocclude.DepthMap:
    dm = visocclude.build(*fine["args"], [c.copy() for c in fine["cells"]], fine["g"],
                          fine["scale"])
    assert dm is not None and len(dm.squares)
    return dm


def test_the_fine_map_culls_from_its_own_entries_what_deeper_culls(fine):
    dm = _map(fine)
    tri, sq = fine["cells"]                     # (in order of triangle)
    rng = np.random.default_rng(1)
    known = dm.depth[np.isfinite(dm.depth)]
    n = len(fine["args"][0])
    culled = 0
    for z in (fine["args"][0], rng.uniform(known.min(), known.max() * 1.5, n),
              np.full(n, known.max() * 2)):
        want = visocclude.deeper(dm, tri.astype(np.int64), sq, z, n)
        assert np.array_equal(dm.deeper_triangles(z), want)
        culled += int(want.sum())
    assert culled > 0                           # (some are culled: the test bites)


def test_the_slimmed_fine_map_names_the_faces_the_full_one_names(fine):
    dm = _map(fine)
    g, cell = dm.g, dm.cell
    sq = dm.squares
    rng = np.random.default_rng(2)
    xy = np.stack([(sq // g + rng.uniform(0.1, 0.9, len(sq))) * cell,
                   (sq % g + rng.uniform(0.1, 0.9, len(sq))) * cell], axis=1)
    before = visocclude.hiding(dm, xy)
    n_keys = len(dm.keys)
    dm.keep_best()
    assert len(dm.keys) < n_keys
    assert np.array_equal(visocclude.hiding(dm, xy), before)
    assert (before >= 0).all()


def test_the_dense_look_up_is_the_search(fine):
    dm = _map(fine)
    rng = np.random.default_rng(3)
    squares = np.concatenate([dm.squares, rng.integers(0, dm.g * dm.g, 5000)])
    assert dm.dense is not None
    assert np.array_equal(dm.depth_at(squares), dm.at(squares)[0])
    dm.dense = None                             # (a map too big for the table)
    assert np.array_equal(dm.depth_at(squares), dm.at(squares)[0])


def test_the_lonely_dots_mask_is_isin():
    # the near plane clips some edges, so some segment ends are no vertex
    m = generate.tubes(3_000)
    view = dc.View(near=float(np.quantile(m.vertices[:, 2], 0.3)))
    s = Scene([m, dc.cube()], [dc.render(m, view), dc.render(dc.cube(), view)], view)
    assert (s.end_vertex < 0).any()
    rng = np.random.default_rng(4)
    some = []
    for dropped in (np.zeros(s.n_seg, bool), rng.random(s.n_seg) < 0.5,
                    np.ones(s.n_seg, bool)):
        kept = ~dropped
        ends = np.unique(s.model[:s.n_seg][kept, None] * s.n_vertex + s.end_vertex[kept])
        want = ~np.isin(s.dot_key, ends)
        got = s.lonely_without(dropped) if dropped.any() else s.lonely
        assert np.array_equal(got, want)
        some.append(int(want.sum()))
    assert some[0] < some[1] < some[2]          # (none, some, every dot lonely)


def test_the_grid_of_what_is_kept_is_the_whole_grid_without_the_rest():
    rng = np.random.default_rng(5)
    n_seg, n_tri, g, scale = 400, 300, 16, 100.0
    segs = rng.uniform(0, scale, (n_seg, 2, 2))
    pts = rng.uniform(10, 90, (n_tri, 1, 2)) + rng.uniform(-8, 8, (n_tri, 3, 2))
    lo, hi = pts.min(axis=1), pts.max(axis=1)
    boxes = np.stack([lo[:, 0], hi[:, 0], lo[:, 1], hi[:, 1]], axis=1)
    pts[::17] = np.nan                           # (crossing the near plane: boxes)
    boxes[::17] = np.sort(rng.uniform(0, scale, (len(boxes[::17]), 2, 2)), axis=2).reshape(-1, 4)
    pad = rng.uniform(1e-9, 1e-3, n_tri)
    depth = np.floor(rng.uniform(0, 2 ** 26, n_tri)) / (2 ** 27 + 4)
    keep_i, keep_t = rng.random(n_seg) < 0.3, rng.random(n_tri) < 0.4
    whole_i = visgrid.ItemCells(segs, g, scale, 1e-7)
    whole_t = visgrid.TriangleCells(boxes, pts, g, scale, pad, depth)

    def kept_only(keep_items, keep_tris):
        # visible_lines' own grid() is a closure of _pair_chunks: made the same way
        rows = np.flatnonzero(keep_items)
        ic = visgrid.ItemCells(segs[rows], g, scale, 1e-7)
        ic.pack[0] = rows[ic.pack[0]]
        rows = np.flatnonzero(keep_tris)
        tc = visgrid.TriangleCells(boxes[rows], pts[rows], g, scale, pad[rows], depth[rows])
        tc.pack[0] = rows[tc.pack[0]]
        return ic, tc

    ic, tc = kept_only(keep_i, keep_t)
    wi = whole_i.without(~keep_i[whole_i.pack[0]])
    wt = whole_t.without(~keep_t[whole_t.pack[0]])
    assert np.array_equal(ic.pack, wi.pack) and np.array_equal(ic.key, wi.key)
    assert np.array_equal(tc.pack, wt.pack) and np.array_equal(tc.keys, wt.keys)
    assert np.array_equal(tc.comp, wt.comp)
    assert len(wi.key) and len(wt.keys)
    # and the pairs they give, in the same order
    iq = rng.uniform(0, 0.5, n_seg)
    a = list(visgrid.pairs(ic, tc, visgrid.count_pairs(ic, tc, iq)))
    b = list(visgrid.pairs(wi, wt, visgrid.count_pairs(wi, wt, iq)))
    assert len(a) == len(b) and all(np.array_equal(x[0], y[0]) and np.array_equal(x[1], y[1])
                                    for x, y in zip(a, b, strict=True))


def test_the_assembly_lets_go_of_the_triangles():
    m = generate.tubes(2_000)
    view = dc.View()
    s = Scene([m], [dc.render(m, view)], view)
    s.drop_triangles()
    assert s.corners is None and s.incidence is None and s.drawings is None
    assert len(s.tri_model) and len(s.tri_face)   # (kept: they name the hiding face)
    covered = [np.zeros(0, np.int64), np.zeros(0), np.zeros(0), np.zeros(0, np.int64)]
    vl = visibility._assemble(s, covered)
    assert covered == [] and len(vl.visible.segments) == s.n_seg
