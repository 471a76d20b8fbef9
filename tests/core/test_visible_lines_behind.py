"""The segments their own closed surface hides whole (Scene.behind_segments, dropped
by visibility._behind before the pairs): what is dropped is hidden whole (oracle),
the triangle named hides the segment's start, and dropping it changes no piece and
no dot -- also where a surface passes through itself (the thin tubes' kinks), where
an edge between two back faces can be partly visible."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest

import durer_core as dc
from durer_core import visibility, visocclude
from durer_core.visscene import Scene
from tests.core import hidden_oracle as oracle
from tests.core.test_visible_lines_cull import _face_hides, uv_sphere
from tests.scenes import generate

pytestmark = pytest.mark.slow


def dropped(models, view) -> tuple[Scene, visibility.Behind]:
    """The scene and what _behind dropped (the depth map off, so that it sees every
    candidate)."""
    s = Scene(models, [dc.render(m, view) for m in models], view)
    tri = visibility._Triangles(s.corners, float(np.ldexp(view.near, s.k)), s.tri_inner)
    visocclude.ENABLED = False
    try:
        _, chunks, c = visibility._pair_chunks(s, exact=False, tri=tri)
    finally:
        visocclude.ENABLED = True
    for _ in chunks:
        pass
    assert c is not None and c.behind is not None
    return s, c.behind


def plain(models, view) -> dc.VisibleLines:
    visibility.BEHIND = False
    try:
        return dc.visible_lines(models, view)
    finally:
        visibility.BEHIND = True


def all_pieces(vl: dc.VisibleLines) -> list:
    """[(model, edge, param0, param1, hidden)] of every piece, sorted."""
    out = []
    for d, hidden in ((vl.visible, False), (vl.hidden, True)):
        out += [(int(k), int(e), float(a), float(b), hidden) for k, e, (a, b)
                in zip(d.segment_sources, d.segment_edges, d.segment_params, strict=True)]
    return sorted(out)


def same_answer(models, view) -> None:
    vl, ref = dc.visible_lines(models, view), plain(models, view)
    assert all_pieces(vl) == all_pieces(ref)
    for name in ("visible", "hidden"):
        assert sorted(getattr(vl, name).dot_vertices.tolist()) == \
            sorted(getattr(ref, name).dot_vertices.tolist())


@pytest.mark.parametrize("seed", range(3))
def test_a_closed_sphere_drops_its_back_edges_soundly(seed):
    m = uv_sphere(5, 8).rotated("yz", 0.3 + seed).rotated("xz", 0.2 * seed)
    m = dc.Model(m.vertices + [0.05 * seed, 0, 2.5], m.edges, m.faces)
    view = dc.View()
    s, b = dropped([m], view)
    assert len(b.items) >= len(m.edges) // 5, len(b.items)
    near = F(view.near)
    rows = np.linspace(0, len(b.items) - 1, 8).astype(int)      # spread over them
    for item, t in zip(b.items[rows].tolist(), b.triangles[rows].tolist(), strict=True):
        e = int(s.edge[item])
        ps = oracle.edge_pieces(view, [m], 0, e)
        assert ps and all(h for _, _, h in ps), (e, ps)
        # (the face hiding the run's start may hide only a sliver there: the start
        # itself, on its outline, as the map's test takes a culled segment's ends)
        start = tuple(F(float(x)) for x in s.A[item])
        assert _face_hides([m], int(s.tri_model[t]), int(s.tri_face[t]), start, near), (e, t)
    same_answer([m], view)


def test_the_tubes_drop_most_back_edges_and_keep_those_their_kinks_show():
    """Where a tube folds over itself at a kink, an edge between two back faces is
    partly visible (the oracle agrees, below): it is a candidate, but its own front
    does not cover it, so it keeps its pairs."""
    m = generate.tubes(20_000)
    view = dc.View()
    s, b = dropped([m], view)
    cand, _ = s.behind_segments(
        visibility._Triangles(s.corners, float(np.ldexp(view.near, s.k)), s.tri_inner).live)
    assert len(b.items) > 0.9 * cand.sum()
    ref = plain([m], view)
    kept = np.flatnonzero(cand & ~np.isin(np.arange(s.n_seg), b.items))
    long_visible = {e for _, e, p, q, h in all_pieces(ref) if not h and q - p > 0.1}
    seen = [int(s.edge[i]) for i in kept if int(s.edge[i]) in long_visible]
    assert seen, "no kink in the tubes shows a back edge"
    # the oracle on that edge, with the faces whose picture bounds reach it
    e = seen[0]
    proj = m.vertices[:, :2] / m.vertices[:, 2:]
    lo, hi = proj[m.edges[e]].min(0) - 1e-3, proj[m.edges[e]].max(0) + 1e-3
    near_faces = [f for f in m.faces if (proj[f].max(0) >= lo).all() and (proj[f].min(0) <= hi).all()]
    sub = dc.Model(m.vertices, m.edges[[e]], near_faces)
    exact = oracle.edge_pieces(view, [sub], 0, 0)
    assert any(not h and q - p > 0.1 for p, q, h in exact), exact
    same_answer([m], view)
