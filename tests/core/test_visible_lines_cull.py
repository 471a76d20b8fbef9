"""The depth map's pruning (durer_core/visocclude.py) against the Fraction oracle:
what it drops is hidden whole, the triangle it names hides the end it names it for,
and dropping it changes no piece and no dot of the float64 answer."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import durer_core as dc
from durer_core import visibility, visocclude
from durer_core.visscene import Scene
from tests.core import hidden_oracle as oracle
from tests.core.test_visible_lines import check_close, pieces

# seconds each (make test-fast leaves them out; make test and CI run them)
pytestmark = pytest.mark.slow

_BOX = [(0, 1, 2), (0, 2, 3), (4, 6, 5), (4, 7, 6), (0, 4, 5), (0, 5, 1),
        (1, 5, 6), (1, 6, 2), (2, 6, 7), (2, 7, 3), (3, 7, 4), (3, 4, 0)]


def box_in_front(rng) -> dc.Model:
    """A closed box of twelve three-cornered faces (wound outward), turned, across
    much of the picture at z 1.2 to 2."""
    c = np.array([[x, y, z] for z in (-1, 1) for x, y in ((-1, -1), (1, -1), (1, 1), (-1, 1))],
                 float)
    c *= [rng.uniform(0.5, 0.9), rng.uniform(0.5, 0.9), 0.3]
    a, b = rng.uniform(-0.4, 0.4, 2)
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    ry = np.array([[np.cos(b), 0, np.sin(b)], [0, 1, 0], [-np.sin(b), 0, np.cos(b)]])
    v = c @ (rx @ ry).T + [rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), 1.6]
    faces = [np.array(f) for f in _BOX]
    edges = sorted({tuple(sorted((f[i], f[(i + 1) % 3]))) for f in _BOX for i in range(3)})
    return dc.Model(v, np.array(edges), faces)


def behind(rng, n_tri: int) -> dc.Model:
    """Small triangles (faces, their sides as edges) and face-less edges at z 2.2 to
    3.5, some behind the box and some beside it."""
    z = rng.uniform(2.2, 3.5, (n_tri, 1))
    centre = rng.uniform(-0.5, 0.5, (n_tri, 1, 2))
    xy = (centre + rng.uniform(-0.08, 0.08, (n_tri, 3, 2))) * z[:, :, None]
    v = np.concatenate([xy, np.repeat(z[:, :, None], 3, axis=1)
                        + rng.uniform(-0.1, 0.1, (n_tri, 3, 1))], axis=2).reshape(-1, 3)
    faces = [np.arange(3 * i, 3 * i + 3) for i in range(n_tri)]
    edges = [(3 * i + a, 3 * i + b) for i in range(n_tri) for a, b in ((0, 1), (1, 2), (2, 0))]
    free = np.concatenate([rng.uniform(-0.6, 0.6, (4, 2)), rng.uniform(2.0, 3.5, (4, 1))], axis=1)
    free[:, :2] *= free[:, 2:]
    v = np.concatenate([v, free])
    edges += [(len(v) - 4, len(v) - 3), (len(v) - 2, len(v) - 1)]
    return dc.Model(v, np.array(edges), faces)


def uv_sphere(parallels: int, meridians: int) -> dc.Model:
    """A closed UV sphere of radius 0.8 about the origin, of triangles wound outward."""
    th = np.pi * np.arange(1, parallels) / parallels
    ph = 2 * np.pi * np.arange(meridians) / meridians
    ring = np.stack([np.sin(th)[:, None] * np.cos(ph), np.sin(th)[:, None] * np.sin(ph),
                     np.repeat(np.cos(th)[:, None], meridians, axis=1)], axis=2).reshape(-1, 3)
    v = 0.8 * np.concatenate([[[0, 0, 1]], ring, [[0, 0, -1]]])
    south = len(v) - 1
    faces = []
    for j in range(meridians):
        k = (j + 1) % meridians
        faces.append((0, 1 + j, 1 + k))
        for i in range(parallels - 2):
            a, b = 1 + i * meridians + j, 1 + i * meridians + k
            faces += [(a, a + meridians, b + meridians), (a, b + meridians, b)]
        last = 1 + (parallels - 2) * meridians
        faces.append((last + j, south, last + k))
    edges = sorted({tuple(sorted((f[i], f[(i + 1) % 3]))) for f in faces for i in range(3)})
    return dc.Model(v, np.array(edges), [np.array(f) for f in faces])


def scene(seed: int):
    rng = np.random.default_rng(seed)
    return [box_in_front(rng), behind(rng, int(rng.integers(3, 7)))]


def culled(models, view) -> tuple[Scene, visibility.Culled]:
    drawings = [dc.render(m, view) for m in models]
    s = Scene(models, drawings, view)
    tri = visibility._Triangles(s.corners, float(np.ldexp(view.near, s.k)), s.tri_inner)
    _, chunks, c = visibility._pair_chunks(s, exact=False, tri=tri)
    for _ in chunks:
        pass
    if c is None:                      # no map (nothing to occlude, or thin occluders)
        z = np.zeros(0, np.int64)
        c = visibility.Culled(z, z, z, z)
    return s, c


def _face_hides(models, k, f, p, near) -> bool:
    """Face f of model k hides p, or p lies on its outline as seen from the eye up to
    rounding (the float64 answer names one of the faces whose outline a hidden end
    lies on, as the pairs do): then it hides p moved 1e-9 of the way toward its
    centroid's line of sight, at p's depth."""
    from fractions import Fraction as F
    polys = [q for q in oracle.polygons(models) if q[0] == k and q[1] == f]
    if oracle.hider(polys, p, near) is not None:
        return True
    poly = polys[0][2]
    g = [sum(q[i] for q in poly) / len(poly) for i in range(3)]
    q = [c * p[2] / g[2] for c in g]
    eps = F(1, 10 ** 9)
    return oracle.hider(polys, tuple(a + eps * (b - a) for a, b in zip(p, q, strict=True)),
                        near) is not None


def check_sound(models, view, limit=None):
    """Everything culled (up to limit items, spread over them) is hidden whole by
    the oracle, and the triangles named hide the ends they are named for; a
    triangle culled is hidden at its corners, side midpoints and centroid where
    they are in the picture (what lies outside it hides nothing drawn); returns how
    much was culled."""
    from fractions import Fraction as F
    s, c = culled(models, view)
    near = F(view.near)
    rows = np.arange(len(c.items))
    if limit is not None and len(rows) > limit:
        rows = np.linspace(0, len(rows) - 1, limit).astype(int)
    for item, t0, t1 in zip(c.items[rows].tolist(), c.first[rows].tolist(),
                            c.second[rows].tolist(), strict=True):
        k = int(s.model[item])
        if item < s.n_seg:
            e = int(s.edge[item])
            ps = oracle.edge_pieces(view, models, k, e)
            assert ps and all(h for _, _, h in ps), (k, e, ps)
            ends = [tuple(F(float(x)) for x in s.A[item]), tuple(F(float(x)) for x in s.B[item])]
        else:
            ends = [tuple(F(float(x)) for x in s.A[item])] * 2
            assert oracle.vertex_hidden(view, models, k, int(s.vertex[item]))
        for t, p in ((t0, ends[0]), (t1, ends[1])):
            assert _face_hides(models, int(s.tri_model[t]), int(s.tri_face[t]), p, near)
    polys = oracle.polygons(models)
    for t in c.triangles.tolist():
        corners = [tuple(F(float(x)) for x in models[int(s.tri_model[t])].vertices[v])
                   for v in s.tri_vertices[t].tolist()]
        centroid = tuple(sum(q[i] for q in corners) / 3 for i in range(3))
        mids = [tuple((a[i] + b[i]) / 2 for i in range(3))
                for a, b in zip(corners, corners[1:] + corners[:1], strict=True)]
        for p in corners + mids + [centroid]:
            x, y = p[0] / p[2], p[1] / p[2]
            if F(view.xmin) <= x <= F(view.xmax) and F(view.ymin) <= y <= F(view.ymax):
                assert oracle.hider(polys, p, near) is not None, (t, p)
    return len(c.items), len(c.triangles)


def without_culling(models, view):
    visocclude.ENABLED = False
    try:
        return dc.visible_lines(models, view)
    finally:
        visocclude.ENABLED = True


def test_a_box_in_front_culls_what_lies_behind_it_and_nothing_changes():
    models = scene(3)
    view = dc.View()
    n_items, n_tris = check_sound(models, view)
    assert n_items >= 5 and n_tris >= 1, (n_items, n_tris)
    vl = dc.visible_lines(models, view)
    check_close(models, vl, dc.visible_lines(models, view, precision="exact"))
    plain = without_culling(models, view)
    for k, m in enumerate(models):
        for e in range(len(m.edges)):
            assert pieces(vl, k, e) == pieces(plain, k, e), (k, e)
    assert np.array_equal(vl.hidden.dot_vertices, plain.hidden.dot_vertices)


@settings(max_examples=12, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.booleans())
def test_pruning_never_changes_the_answer(seed, planes):
    """Random boxes with small triangles and loose edges behind and beside them:
    the culled part is hidden whole (oracle), and the float64 pieces with pruning
    are those without it, and the exact ones within the stated bound."""
    models = scene(seed)
    view = dc.View(near=0.5, far=3.3) if planes else dc.View()
    check_sound(models, view)
    vl = dc.visible_lines(models, view)
    plain = without_culling(models, view)
    for k, m in enumerate(models):
        for e in range(len(m.edges)):
            a, b = pieces(vl, k, e), pieces(plain, k, e)
            assert [h for *_, h in a] == [h for *_, h in b], (k, e, a, b)
            assert np.allclose(np.array([p[:2] for p in a]).reshape(-1, 2),
                               np.array([p[:2] for p in b]).reshape(-1, 2), rtol=0, atol=1e-12)
    for name in ("visible", "hidden"):
        assert sorted(getattr(vl, name).dot_vertices.tolist()) == \
            sorted(getattr(plain, name).dot_vertices.tolist())
    check_close(models, vl, dc.visible_lines(models, view, precision="exact"))


@pytest.mark.parametrize("seed", range(3))
def test_a_closed_sphere_culls_its_back_edges_soundly(seed):
    """The shelf's kind of mesh: a UV sphere, turned; its back edges are culled,
    each wholly hidden by the oracle, and the answer is that without culling."""
    m = uv_sphere(5, 8).rotated("yz", 0.3 + seed).rotated("xz", 0.2 * seed)
    m = dc.Model(m.vertices + [0.05 * seed, 0, 2.5], m.edges, m.faces)
    view = dc.View()
    n_items, _ = check_sound([m], view, limit=12)
    assert n_items >= len(m.edges) // 12
    vl, plain = dc.visible_lines(m, view), without_culling([m], view)
    for e in range(len(m.edges)):
        assert pieces(vl, 0, e) == pieces(plain, 0, e), e
    assert np.array_equal(vl.hidden.dot_vertices, plain.hidden.dot_vertices)
