"""visible_lines: the visible and hidden pieces of every drawn edge (issue 30)."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest

import durer_core as dc
from tests.core import hidden_oracle as oracle

from ..scenes import MODELS


def pieces(vl: dc.VisibleLines, k: int, e: int):
    """[(param0, param1, hidden)] of edge e of model k, in order along it."""
    out = []
    for d, hidden in ((vl.visible, False), (vl.hidden, True)):
        rows = np.flatnonzero((d.segment_sources == k) & (d.segment_edges == e))
        out += [(float(a), float(b), hidden) for a, b in d.segment_params[rows]]
    return sorted(out)


def oracle_pieces(view, models, k, e):
    return [(float(a), float(b), h) for a, b, h in oracle.edge_pieces(view, models, k, e)]


def check_exact(models, view, vl):
    """Every edge's pieces and every dot exactly as the oracle has them."""
    for k, m in enumerate(models):
        for e in range(len(m.edges)):
            assert pieces(vl, k, e) == oracle_pieces(view, models, k, e), (k, e)
        for d, hidden in ((vl.visible, False), (vl.hidden, True)):
            for v in d.dot_vertices[d.dot_sources == k].tolist():
                assert oracle.vertex_hidden(view, models, k, v) == hidden, (k, v)


def hidden_length(vl, k, e):
    return sum(b - a for a, b, h in pieces(vl, k, e) if h)


def check_close(models, vl_float, vl_exact, tol=1e-9):
    """float64 against exact: the same pieces, ends within tol (pieces shorter
    than tol may differ), the same dots."""
    for k, m in enumerate(models):
        for e in range(len(m.edges)):
            a = [p for p in pieces(vl_float, k, e) if p[1] - p[0] > tol]
            b = [p for p in pieces(vl_exact, k, e) if p[1] - p[0] > tol]
            assert abs(hidden_length(vl_float, k, e) - hidden_length(vl_exact, k, e)) < 4 * tol
            assert len(a) == len(b) or _joined(a) == _joined(b), (k, e, a, b)
    for name in ("visible", "hidden"):
        f, x = getattr(vl_float, name), getattr(vl_exact, name)
        assert sorted(zip(f.dot_sources.tolist(), f.dot_vertices.tolist(), strict=True)) == \
            sorted(zip(x.dot_sources.tolist(), x.dot_vertices.tolist(), strict=True))


def _joined(ps):
    return [h for _, _, h in ps]


def turned_cube():
    return dc.cube().rotated("xz", 0.4).rotated("yz", 0.3)


# -- the scenes ---------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("precision", ["float64", "exact", "float32"])
def test_a_turned_cube_shows_exactly_the_edges_of_its_front_faces_whole(precision):
    m = turned_cube()
    vl = dc.visible_lines(m, dc.View(), precision=precision)
    front = dc.render(m, cull_back_faces=True).segment_edges
    assert vl.visible.segment_edges.tolist() == front.tolist()
    assert np.array_equal(vl.visible.segment_params, np.tile([0.0, 1.0], (len(front), 1)))
    rest = sorted(set(range(12)) - set(front.tolist()))
    assert vl.hidden.segment_edges.tolist() == rest
    assert not vl.visible.segment_cut.any() and not vl.hidden.segment_cut.any()
    # whole edges: drawn exactly as render draws them
    d = dc.render(m, precision=precision)
    assert np.array_equal(vl.visible.segments, d.segments[front])
    check_exact([m], dc.View(), vl) if precision == "exact" else None


def test_the_books_cube_hides_its_back_through_the_front_faces_diagonal():
    # seen straight on, the back corners lie exactly behind the front face's
    # triangulation diagonal: inside the face, not on its outline
    vl = dc.visible_lines(dc.cube(), dc.View())
    assert vl.visible.segment_edges.tolist() == [0, 1, 2, 3]
    assert vl.visible.dot_vertices.tolist() == [0, 1, 2, 3]
    assert vl.hidden.dot_vertices.tolist() == [4, 5, 6, 7]
    check_exact([dc.cube()], dc.View(), dc.visible_lines(dc.cube(), dc.View(), "exact"))


@pytest.mark.slow
def test_the_nonconvex_block_hides_the_face_culling_keeps():
    m = dc.load_model(MODELS / "nonconvex.durer")
    step = m.faces[4].tolist()
    sides = {frozenset(p) for p in zip(step, step[1:] + step[:1], strict=True)}
    step_edges = [e for e, (a, b) in enumerate(m.edges.tolist()) if frozenset((a, b)) in sides]
    assert len(step_edges) == 4
    kept = dc.render(m, cull_back_faces=True).segment_edges.tolist()
    assert set(step_edges) <= set(kept)                # culling draws the step
    vl = dc.visible_lines(m, dc.View(), precision="exact")
    check_exact([m], dc.View(), vl)
    for e in step_edges:                               # and it is hidden, all of it
        assert pieces(vl, 0, e) and all(h for _, _, h in pieces(vl, 0, e))
    vf = dc.visible_lines(m, dc.View())
    check_close([m], vf, vl)
    culled = dc.visible_lines(m, dc.View(), cull_back_faces=True)
    assert set(culled.hidden.segment_edges.tolist()) >= set(step_edges)


def test_the_candlestick_in_front_of_the_lute_hides_what_it_covers():
    lute = dc.load_model(MODELS / "lute.durer")
    cs = dc.load_model(MODELS / "candlestick-front.durer")
    alone = dc.visible_lines(lute, dc.View())
    both = dc.visible_lines([lute, cs], dc.View())
    tris = _triangles([cs])
    grew = 0
    for e in range(len(lute.edges)):
        before, after = hidden_length(alone, 0, e), hidden_length(both, 0, e)
        assert after >= before - 1e-12
        grew += after > before + 1e-9
    assert grew > 20
    # every point the candlestick newly hides is behind it, and nothing else changed
    newly = _newly_hidden_points(lute, alone, both)
    assert len(newly) > 50
    assert all(_nearer_hit(tris, p) for p in newly)
    # the lute hides none of the candlestick, which stands in front of it
    cs_alone = dc.visible_lines(cs, dc.View())
    for e in range(len(cs.edges)):
        assert pieces(both, 1, e) == pieces(cs_alone, 0, e)


def _newly_hidden_points(model, alone, both):
    out = []
    for e in range(len(model.edges)):
        a, b = model.vertices[model.edges[e]]
        for p0, p1, h in pieces(both, 0, e):
            if not h:
                continue
            for f in (0.3, 0.5, 0.7):
                t = p0 + f * (p1 - p0)
                if not any(q0 < t < q1 and hh for q0, q1, hh in pieces(alone, 0, e)):
                    out.append(a + t * (b - a))
    return out


def two_boxes():
    """Two boxes passing through each other (one turned), faces wound outward."""
    a = dc.cube().transformed(np.diag([0.4, 0.2, 0.2])).translated((0.05, 0.0, 3.1))
    b = dc.cube().transformed(np.diag([0.15, 0.35, 0.3])).rotated("xz", 0.5)
    b = b.translated(np.array([-0.05, 0.02, 3.0]) - b.bounding_box_center())
    return [a, b]


@pytest.mark.slow
def test_two_boxes_that_pass_through_each_other():
    models = two_boxes()
    vl = dc.visible_lines(models, dc.View(), precision="exact")
    check_exact(models, dc.View(), vl)
    # edges cut where they go into the other box: some edge is part visible, part hidden
    split = [(k, e) for k in range(2) for e in range(12)
             if len({h for _, _, h in pieces(vl, k, e)}) == 2]
    assert split
    check_close(models, dc.visible_lines(models, dc.View()), vl)


# -- random small scenes against the oracle ------------------------------------------
def random_scene(seed: int):
    """Two models of a few random triangles in front of the eye, their sides as
    edges, and some face-less edges; some cross the near plane of the view."""
    rng = np.random.default_rng(seed)
    models = []
    for _ in range(2):
        n_tri = int(rng.integers(1, 5))
        z = rng.uniform(0.3, 3.0, (n_tri, 3))
        xy = rng.uniform(-0.6, 0.6, (n_tri, 3, 2)) * z[:, :, None]
        v = np.concatenate([xy, z[:, :, None]], axis=2).reshape(-1, 3)
        faces = [np.arange(3 * i, 3 * i + 3) for i in range(n_tri)]
        edges = [(3 * i + a, 3 * i + b) for i in range(n_tri) for a, b in ((0, 1), (1, 2), (2, 0))]
        extra = rng.uniform(-1.2, 1.2, (4, 3)) * [1, 1, 0] + [0, 0, 0]
        extra[:, 2] = rng.uniform(0.3, 3.5, 4)
        extra[:, :2] *= extra[:, 2:]
        v = np.concatenate([v, extra])
        edges += [(len(v) - 4, len(v) - 3), (len(v) - 2, len(v) - 1), (0, len(v) - 1)]
        models.append(dc.Model(v, np.array(edges), faces))
    return models


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(10))
def test_random_scenes_exactly_as_the_oracle_says(seed):
    models = random_scene(seed)
    view = dc.View(near=0.5, far=3.2) if seed % 2 else dc.View()
    vl = dc.visible_lines(models, view, precision="exact")
    check_exact(models, view, vl)
    check_close(models, dc.visible_lines(models, view), vl)


# -- sample points and rays ------------------------------------------------------------
def _triangles(models):
    out = []
    for m in models:
        for f in m.faces:
            f = f.tolist()
            out += [m.vertices[[f[0], f[i], f[i + 1]]] for i in range(1, len(f) - 1)]
    return np.array(out)


def _hits(tris, p, margin):
    """Whether the segment from the eye to p passes through a triangle more than
    `margin` inside it (in barycentric terms) and more than `margin` before p."""
    d = p
    v0, v1, v2 = tris[:, 0], tris[:, 1], tris[:, 2]
    e1, e2 = v1 - v0, v2 - v0
    h = np.cross(d, e2)
    a = np.einsum("ij,ij->i", e1, h)
    ok = np.abs(a) > 1e-15
    f = np.where(ok, 1 / np.where(ok, a, 1), 0)
    s = -v0
    u = f * np.einsum("ij,ij->i", s, h)
    q = np.cross(s, e1)
    v = f * (q @ d)
    t = f * np.einsum("ij,ij->i", e2, q)
    inside = ok & (u > margin) & (v > margin) & (u + v < 1 - margin) & (t > 0) & (t < 1 - margin)
    outside = ~ok | (u < -margin) | (v < -margin) | (u + v > 1 + margin) | (t <= 0) \
        | (t > 1 + margin)
    return inside.any(), outside.all()


def _nearer_hit(tris, p):
    return _hits(tris, p, 1e-9)[0]


@pytest.mark.slow
@pytest.mark.parametrize("scene", ["spot", "lute+candlestick", "sphere"])
def test_sample_points_of_visible_pieces_see_the_eye_and_hidden_ones_do_not(scene):
    if scene == "spot":
        # turned, so that no plane through the eye holds its symmetry plane's edges
        # (seen exactly through the cracks of its front, those are hidden too, but a
        # ray test with a margin cannot tell)
        spot = dc.load_model(MODELS / "spot.obj").rotated("xz", 0.3).rotated("yz", 0.2)
        models = [dc.frame_model(spot, dc.View())]
    elif scene == "sphere":
        models = [dc.load_model(MODELS / "sphere.durer").rotated("yz", 0.3).rotated("xz", 0.25)]
    else:
        models = [dc.load_model(MODELS / "lute.durer"),
                  dc.load_model(MODELS / "candlestick-front.durer")]
    vl = dc.visible_lines(models, dc.View())
    tris = _triangles(models)
    rng = np.random.default_rng(1)
    checked, unsure = [0, 0], 0
    for d, hidden in ((vl.visible, False), (vl.hidden, True)):
        rows = rng.choice(len(d.segments), min(len(d.segments), 150), replace=False)
        for r in rows:
            m = models[d.segment_sources[r]]
            a, b = m.vertices[m.edges[d.segment_edges[r]]]
            p0, p1 = d.segment_params[r]
            for f in (0.25, 0.5, 0.75):
                p = a + (p0 + f * (p1 - p0)) * (b - a)
                inside, clear = _hits(tris, p, 1e-10)
                if hidden:
                    assert not clear, (r, f)            # something lies in front
                    unsure += not inside                # ... only just, by 1e-10
                else:
                    assert not inside, (r, f)           # nothing clearly in front
                checked[hidden] += 1
    assert min(checked) > 100 and unsure <= checked[1] // 100


@pytest.mark.slow
def test_a_back_face_hides_nothing_a_front_face_does_not_on_a_closed_mesh():
    m = dc.load_model(MODELS / "sphere.durer").rotated("xz", 0.2)
    front = dc.render(m, cull_back_faces=True)
    # the same sphere with only its front faces (edges all kept)
    n = [np.cross(*(m.vertices[f[1:3]] - m.vertices[f[0]])) for f in m.faces]
    keep = [f for f, nn in zip(m.faces, n, strict=True) if np.dot(m.vertices[f[0]], nn) < 0]
    assert 0 < len(keep) < len(m.faces)
    fronts = dc.Model(m.vertices, m.edges, keep)
    a = dc.visible_lines(m, dc.View(), precision="exact")
    b = dc.visible_lines(fronts, dc.View(), precision="exact")
    for e in range(len(m.edges)):
        assert pieces(a, 0, e) == pieces(b, 0, e)
    # culling and visibility combine: only front faces' edges are drawn, all faces hide
    c = dc.visible_lines(m, dc.View(), cull_back_faces=True)
    drawn = np.concatenate([c.visible.segment_edges, c.hidden.segment_edges])
    assert set(drawn.tolist()) == set(front.segment_edges.tolist())
    assert len(c.visible.segments) == len(dc.visible_lines(m, dc.View()).visible.segments)


# -- the rules at their edges ---------------------------------------------------------
def test_edges_of_no_face_are_hidden_and_hide_nothing():
    quad = dc.Model([[-0.25, -0.25, 2], [0.25, -0.25, 2], [0.25, 0.25, 2], [-0.25, 0.25, 2]],
                    [[0, 1], [1, 2], [2, 3], [3, 0]], [[0, 1, 2, 3]])
    # a string behind the quad, and one in front of it
    strings = dc.Model([[-0.5, 0.0, 3], [0.5, 0.0, 3], [0.0, -0.5, 1.5], [0.0, 0.5, 1.5]],
                       [[0, 1], [2, 3]])
    vl = dc.visible_lines([quad, strings], dc.View(), precision="exact")
    p = pieces(vl, 1, 0)
    assert [h for *_, h in p] == [False, True, False]
    # the quad spans x' in +-0.125: at z = 3 that is x = +-0.375, t = 0.5 -+ 0.375
    assert p[1][:2] == (0.125, 0.875)
    assert pieces(vl, 1, 1) == [(0.0, 1.0, False)]     # in front of the quad
    assert all(not h for e in range(4) for *_, h in pieces(vl, 0, e))
    # a scene without faces hides nothing
    alone = dc.visible_lines(strings, dc.View())
    assert len(alone.hidden.segments) == 0 and len(alone.hidden.dots) == 0


def test_a_face_never_hides_its_own_sides_nor_edges_in_its_plane():
    # a warped quad (not planar): its fan's second triangle would hide its first
    # side if sides were not the face's own
    warped = dc.Model([[-0.3, -0.3, 2], [0.3, -0.3, 2.6], [0.3, 0.3, 2], [-0.3, 0.3, 2.6]],
                      [[0, 1], [1, 2], [2, 3], [3, 0]], [[0, 1, 2, 3]])
    for prec in ("float64", "exact"):
        vl = dc.visible_lines(warped, dc.View(), precision=prec)
        assert len(vl.hidden.segments) == 0
    # an edge lying in the plane of a face, along its boundary and across it
    flat = dc.Model([[-0.3, -0.3, 2], [0.3, -0.3, 2], [0.3, 0.3, 2], [-0.3, 0.3, 2],
                     [-0.1, -0.3, 2], [0.1, -0.3, 2], [-0.2, -0.2, 2], [0.2, 0.2, 2]],
                    [[4, 5], [6, 7]], [[0, 1, 2, 3]])
    for prec in ("float64", "exact"):
        vl = dc.visible_lines(flat, dc.View(), precision=prec)
        assert len(vl.hidden.segments) == 0, prec


def test_a_point_on_a_faces_outline_is_visible():
    # a quad whose outline runs exactly through a vertex and along part of an edge
    # behind it, as the eye sees it (dyadic numbers: exact in float64 too)
    quad = dc.Model([[0, 0, 2], [0.5, 0, 2], [0.5, 0.5, 2], [0, 0.5, 2]],
                    [[0, 1], [1, 2], [2, 3], [3, 0]], [[0, 1, 2, 3]])
    behind = dc.Model([[0, 0.25, 4], [-0.5, 0.25, 4], [0.5, -0.5, 4], [0.5, 0.5, 4]],
                      [[0, 1], [2, 3]])
    for prec in ("float64", "exact"):
        vl = dc.visible_lines([quad, behind], dc.View(), precision=prec)
        # a vertex behind the outline (x = 0 at z = 4 is on the quad's side x = 0)
        assert pieces(vl, 1, 0) == [(0.0, 1.0, False)], prec
        assert 0 in vl.visible.dot_vertices[vl.visible.dot_sources == 1].tolist()
        # x' = 0.125 runs into the quad at y' = 0 (t = 1/2) and ends inside it
        assert pieces(vl, 1, 1) == [(0.0, 0.5, False), (0.5, 1.0, True)], prec


def test_faces_nearer_than_the_near_plane_hide_nothing():
    quad = dc.Model([[-0.2, -0.2, 0.4], [0.2, -0.2, 0.4], [0.2, 0.2, 0.4], [-0.2, 0.2, 0.4]],
                    [[0, 1]], [[0, 1, 2, 3]])
    line = dc.Model([[-0.5, 0.0, 2], [0.5, 0.0, 2]], [[0, 1]])
    for near, hidden in ((0.001, True), (0.5, False)):
        vl = dc.visible_lines([quad, line], dc.View(near=near), precision="exact")
        assert any(h for *_, h in pieces(vl, 1, 0)) == hidden
        check_exact([quad, line], dc.View(near=near), vl)


# -- what the Drawings carry ----------------------------------------------------------
def test_pieces_carry_params_cut_ends_clipping_and_depths():
    models = two_boxes()
    view = dc.View(xmin=-0.05, xmax=0.05, ymin=-0.05, ymax=0.05)   # clips the boxes
    for prec in ("float64", "exact"):
        vl = dc.visible_lines(models, view, precision=prec)
        for d in (vl.visible, vl.hidden):
            p, c, cut = d.segment_params, d.segment_clipped, d.segment_cut
            assert (p[:, 0] < p[:, 1]).all() and (p >= 0).all() and (p <= 1).all()
            assert not (c & cut).any()
            # an end that is neither clipped nor cut is the edge's vertex
            assert np.isin(p[~c & ~cut], [0.0, 1.0]).all()
            assert ((p[:, 0] > 0) == (c[:, 0] | cut[:, 0])).all()
            assert ((p[:, 1] < 1) == (c[:, 1] | cut[:, 1])).all()
            assert c.any() and cut.any()
            # each end's picture position is its 3D point's projection
            for r in range(len(d.segments)):
                m = models[d.segment_sources[r]]
                a, b = m.vertices[m.edges[d.segment_edges[r]]]
                for k in range(2):
                    q = a + p[r, k] * (b - a)
                    mm = [100 * (1 - (q[0] / q[2] + 0.05) / 0.1), 100 * (q[1] / q[2] + 0.05) / 0.1]
                    assert np.allclose(d.segments[r, k], mm, atol=1e-7)
                    assert d.segment_depths[r, k] == pytest.approx(np.linalg.norm(q), rel=1e-12)
            assert np.isfinite(d.segment_midpoint_depths).all()
            assert np.isfinite(d.dot_depths).all()
        # the clipped ends are render's own, to the bit
        r = dc.render(models[0], view, precision=prec)
        d = vl.visible
        rows = np.flatnonzero((d.segment_sources == 0) & d.segment_clipped[:, 0])
        for i in rows:
            j = np.flatnonzero(r.segment_edges == d.segment_edges[i])[0]
            assert np.array_equal(d.segments[i, 0], r.segments[j, 0])


def test_exact_pieces_are_the_exact_parameters_correctly_rounded():
    quad = dc.Model([[-0.2, -0.2, 2], [0.2, -0.2, 2], [0.2, 0.2, 2], [-0.2, 0.2, 2]],
                    [[0, 1]], [[0, 1, 2, 3]])
    line = dc.Model([[-0.7, 0.01, 3], [0.3, 0.03, 2.9]], [[0, 1]])
    vl = dc.visible_lines([quad, line], dc.View(), precision="exact")
    ((t0, t1, h),) = [p for p in oracle.edge_pieces(dc.View(), [quad, line], 1, 0) if p[2]]
    assert isinstance(t0, F) and t0.denominator > 2 ** 60     # not a float already
    assert pieces(vl, 1, 0)[1] == (float(t0), float(t1), True)


@pytest.mark.slow
def test_progress_is_reported_and_can_cancel():
    m = dc.load_model(MODELS / "sphere.durer")
    seen = []
    dc.visible_lines(m, dc.View(), progress=lambda d, t: seen.append((d, t)))
    assert seen[0][0] == 0 and seen[-1][0] == seen[-1][1]
    assert all(b[0] >= a[0] for a, b in zip(seen, seen[1:], strict=False))
    for prec in ("float64", "exact"):
        with pytest.raises(dc.Cancelled):
            dc.visible_lines(m, dc.View(), precision=prec,
                             progress=lambda d, t: d < t // 2)


def test_refusals():
    with pytest.raises(ValueError, match="precision"):
        dc.visible_lines(dc.cube(), dc.View(), precision="double")
    with pytest.raises(TypeError, match="Models"):
        dc.visible_lines([dc.cube(), "cube"], dc.View())


def test_an_empty_scene_and_one_out_of_view():
    empty = dc.Model(np.zeros((0, 3)), np.zeros((0, 2), np.int64))
    vl = dc.visible_lines(empty, dc.View())
    assert len(vl.visible.segments) == len(vl.hidden.segments) == 0
    behind = dc.cube().translated((0, 0, -10))
    vl = dc.visible_lines(behind, dc.View())
    assert len(vl.visible.segments) == len(vl.hidden.segments) == 0


@pytest.mark.slow
def test_a_closed_mesh_cut_open_by_the_near_plane_hides_with_its_back_faces():
    # float64 skips the back faces of closed surfaces wholly beyond the near plane;
    # one the near plane cuts open shows its inside, whose back faces hide the rest
    m = dc.load_model(MODELS / "sphere.durer").rotated("yz", 0.3).rotated("xz", 0.25)
    inside = dc.Model([[-0.05, -0.02, 3.3], [0.06, 0.03, 3.4]], [[0, 1]])
    for near in (2.6, 2.95):
        view = dc.View(near=near)
        vf = dc.visible_lines([m, inside], view)
        vx = dc.visible_lines([m, inside], view, precision="exact")
        check_close([m, inside], vf, vx)
    # at 2.95 the stick is seen through the hole, in front of the back wall
    assert pieces(vx, 1, 0) == [(0.0, 1.0, False)]
    # beyond the near plane entirely, the front hides the stick
    whole = dc.visible_lines([m, inside], dc.View())
    assert pieces(whole, 1, 0) == [(0.0, 1.0, True)]
