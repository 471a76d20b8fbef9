"""render_squares' contract: refusals, a scene without faces, shading by the formula,
the near and far planes, progress and cancel, closed spheres without pinholes, and
properties (hypothesis): the bins never change a hit, nor does a power-of-two scale."""


import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import durer_core as dc
from durer_core.triangulate import ear_clip, triangulate

from ..scenes import MODELS, generate
from . import squares_oracle as oracle

NO_EDGES = np.zeros((0, 2), np.int64)


@pytest.mark.parametrize("n", [0, -1, 2001, 1.5, 100.0, True, "10", None])
def test_refuses_a_bad_number_of_squares(n):
    with pytest.raises(ValueError, match="number of squares must be a whole number from 1 to 2000"):
        dc.render_squares(dc.cube(), n=n)


def test_takes_numpy_integers_and_the_extremes():
    assert dc.render_squares(dc.cube(), n=np.int64(3)).n == 3
    assert dc.render_squares(dc.cube(), n=1).face.tolist() == [[0]]      # the centre ray


@pytest.mark.parametrize("light, match", [((0, 0, 0), "must not be"), ((1, np.nan, 0), "finite"),
                                          ((np.inf, 0, 0), "finite"), ((1, 2), "3 finite"),
                                          ("up", "3"), ((1, 2, 3, 4), "3 finite")])
def test_refuses_a_bad_light(light, match):
    with pytest.raises(ValueError, match=match):
        dc.render_squares(dc.cube(), light=light)


@pytest.mark.parametrize("ambient", [-0.01, 1.01, np.nan, np.inf, "dim", None])
def test_refuses_a_bad_ambient(ambient):
    with pytest.raises(ValueError, match="ambient must be a number from 0 to 1"):
        dc.render_squares(dc.cube(), ambient=ambient)


def test_refuses_what_is_not_a_model():
    with pytest.raises(TypeError, match="needs Models"):
        dc.render_squares([dc.cube(), "lute"])


def test_a_scene_without_faces_is_white_paper_and_says_so():
    wire = dc.Model(dc.cube().vertices, dc.cube().edges)
    for scene in (wire, [wire, wire], []):
        sq = dc.render_squares(scene, n=20)
        assert not sq.has_faces
        assert (sq.grey == 1).all() and (sq.face == -1).all() and (sq.model == -1).all()
        assert np.isnan(sq.point).all() and np.isinf(sq.depth).all()
    assert dc.NO_FACES_MESSAGE == "the graph-paper method needs faces; this model has none"
    assert dc.render_squares([wire, dc.cube()], n=4).has_faces
    # faces, but none in view: still has faces
    away = dc.cube().translated((0, 0, -10))
    sq = dc.render_squares(away, n=8)
    assert sq.has_faces and (sq.face == -1).all()


def test_the_result_is_frozen_and_shaped():
    sq = dc.render_squares(dc.cube(), n=7)
    assert sq.grey.shape == sq.face.shape == sq.model.shape == sq.depth.shape == (7, 7)
    assert sq.point.shape == (7, 7, 3) and sq.scale == 100.0
    assert sq.face.dtype == sq.model.dtype == np.int64
    with pytest.raises(ValueError):
        sq.grey[0, 0] = 0
    with pytest.raises(AttributeError):
        sq.n = 3


def _plane_normal(model, face):
    q = model.vertices[model.faces[face]]
    n = np.cross(q[1] - q[0], q[2] - q[0])
    return n / np.linalg.norm(n)


@pytest.mark.parametrize("seed", range(4))
def test_shading_follows_the_formula(seed):
    rng = np.random.default_rng(seed)
    m = dc.cube().rotated("xz", rng.uniform(-1, 1)).rotated("yz", rng.uniform(-1, 1))
    light = rng.normal(size=3)
    ambient = float(rng.uniform(0, 1))
    sq = dc.render_squares(m, n=30, light=light, ambient=ambient)
    lhat = light / np.linalg.norm(light)
    hit = np.argwhere(sq.face >= 0)
    assert len(hit) > 50
    seen = set()
    for i, j in hit:
        f = int(sq.face[i, j])
        nhat = _plane_normal(m, f)
        if np.dot(nhat, sq.point[i, j]) > 0:
            nhat = -nhat                               # turned toward the eye
        want = ambient + (1 - ambient) * max(0.0, float(np.dot(nhat, lhat)))
        assert abs(sq.grey[i, j] - want) < 1e-12
        assert abs(sq.depth[i, j] - np.linalg.norm(sq.point[i, j])) < 1e-12
        seen.add(f)
    assert len(seen) >= 2
    assert (sq.grey[sq.face < 0] == 1).all()


def test_the_lamp_behind_the_cube_leaves_its_front_at_ambient():
    sq = dc.render_squares(dc.cube(), n=10, light=(0, 0, 1), ambient=0.3)
    assert np.allclose(sq.grey[sq.face == 0], 0.3)
    sq = dc.render_squares(dc.cube(), n=10, light=(0, 0, -5), ambient=0.3)
    assert np.allclose(sq.grey[sq.face == 0], 1.0)
    # winding does not matter: a face wound the other way is shaded the same
    c = dc.cube()
    flipped = dc.Model(c.vertices, c.edges, [f[::-1] for f in c.faces])
    a, b = dc.render_squares(c, n=16), dc.render_squares(flipped, n=16)
    assert np.array_equal(a.face, b.face) and np.allclose(a.grey, b.grey, atol=1e-12)


@pytest.mark.slow
def test_the_near_and_far_planes_cut_the_rays():
    c = dc.cube()                                        # z from 2.5 to 3.5
    whole = dc.render_squares(c, n=20)
    assert set(np.unique(whole.face).tolist()) == {-1, 0}
    # the near plane through the cube: the front face is cut away, the rays meet the
    # inside of the side faces or the back face, never nearer than near
    inside = dc.View(near=2.9)
    sq = dc.render_squares(c, inside, n=20)
    hit = sq.face >= 0
    assert 0 not in sq.face and (sq.point[hit, 2] >= 2.9).all() and hit.sum() > 0
    oracle.check([c], inside, 20, sq)
    assert (dc.render_squares(c, dc.View(far=2.4), n=20).face == -1).all()
    # far between the front and the back: the front face is still there
    sq = dc.render_squares(c, dc.View(near=1, far=3.0), n=20)
    assert np.array_equal(sq.face, whole.face)
    # far exactly at the front face: a hit at z = far counts
    sq = dc.render_squares(c, dc.View(far=2.5), n=20)
    assert np.array_equal(sq.face, whole.face)
    sq = dc.render_squares(c, dc.View(near=2.5), n=20)
    assert np.array_equal(sq.face, whole.face)


def test_progress_counts_up_and_cancel_stops():
    calls = []
    dc.render_squares(generate.sphere(2000), n=60, progress=lambda d, t: calls.append((d, t)))
    assert calls[0] == (0, 1) and calls[-1][0] == calls[-1][1]
    done = [d for d, _ in calls[1:]]
    assert done == sorted(done) and all(d <= t for d, t in calls)
    slow = []
    dc.render_squares(dc.cube(), n=300, accelerate=False, progress=lambda d, t: slow.append(d))
    assert len(slow) > 3                                  # reported as it goes
    with pytest.raises(dc.Cancelled):
        dc.render_squares(dc.cube(), n=300, accelerate=False, progress=lambda d, t: d < 2)
    with pytest.raises(dc.Cancelled):
        dc.render_squares(dc.cube(), progress=lambda d, t: False)


def _silhouette_check(m, centre, r_in, r_out, view, n):
    """Every ray passing within r_in of the centre hits (the inscribed ball is inside
    the closed mesh); none passing beyond r_out does."""
    sq = dc.render_squares(m, view, n=n)
    j = np.arange(n)
    xs = view.xmin + view.width * (1 - (j + 0.5) / n)
    ys = view.ymin + (view.ymax - view.ymin) * (j + 0.5) / n
    d = np.stack(np.broadcast_arrays(xs[None, :], ys[:, None], 1.0), axis=-1)
    d = d / np.linalg.norm(d, axis=-1, keepdims=True)
    miss = np.linalg.norm(np.cross(d, centre), axis=-1)          # distance ray-centre
    inner = miss < r_in
    assert inner.sum() > 0.1 * n * n
    assert (sq.face[inner] >= 0).all(), f"{(sq.face[inner] < 0).sum()} pinholes"
    assert (sq.face[miss > r_out] == -1).all()
    return sq


def _inradius(m, centre):
    return min(abs(float(np.dot(_plane_normal(m, f), m.vertices[m.faces[f][0]] - centre)))
               for f in range(len(m.faces)))


@pytest.mark.parametrize("angle", [0.0, 0.3, 1.1])
def test_the_shelf_sphere_has_no_pinholes(angle):
    c = np.array([0, 0, 3.0])                     # the sphere's centre, which turns keep
    m = dc.load_model(MODELS / "sphere.durer").rotated("xz", angle, c).rotated("xy", angle / 3, c)
    _silhouette_check(m, c, _inradius(m, c) * 0.999999, 0.8 * 1.000001, dc.View(), 241)


@pytest.mark.slow
def test_a_fine_sphere_has_no_pinholes_through_every_edge():
    # 20 000 small triangles: most squares' rays pass near shared sides and vertices
    c = np.array([0, 0, generate.DEPTH])
    m = generate.sphere(20_000).rotated("yz", 0.2, c)
    sq = _silhouette_check(m, c, _inradius(m, c) * 0.999999, 0.8 * 1.000001, dc.View(), 400)
    # seen from outside: only faces toward the eye are touched
    hit = sq.face >= 0
    f = sq.face[hit]
    normals = np.stack([_plane_normal(m, k) for k in f[:2000]])
    assert (np.einsum("ij,ij->i", normals, sq.point[hit][:2000]) < 0).all()


def test_concave_faces_are_ear_clipped_inside_their_outline():
    # an L-shaped hexagon and a comb: every triangle inside, areas adding up
    l_shape = np.array([(0, 0, 0), (2, 0, 0), (2, 1, 0), (1, 1, 0), (1, 2, 0), (0, 2, 0)], float)
    comb = np.array([(0, 0, 0), (5, 0, 0), (5, 2, 0), (4, 2, 0), (4, 1, 0), (3, 1, 0), (3, 2, 0),
                     (2, 2, 0), (2, 1, 0), (1, 1, 0), (1, 2, 0), (0, 2, 0)], float)
    for poly, area in ((l_shape, 3.0), (comb, 8.0)):
        for turn in (np.eye(3), dc.plane_rotation("yz", 1.0) @ dc.plane_rotation("xz", 0.5)):
            p = poly @ turn.T
            t = ear_clip(p)
            assert len(t) == len(p) - 2
            cr = np.cross(p[t[:, 1]] - p[t[:, 0]], p[t[:, 2]] - p[t[:, 0]])
            normal = turn @ [0, 0, 1]
            assert (cr @ normal > 0).all()                    # wound as the polygon
            assert abs(np.linalg.norm(cr, axis=1).sum() / 2 - area) < 1e-12
    m = dc.load_model(MODELS / "nonconvex.durer")
    tris, owner = triangulate(m)
    assert np.array_equal(np.unique(owner), np.arange(len(m.faces)))
    assert (np.diff(owner) >= 0).all()


def soup(draw_values, count):
    v = np.array(draw_values, float).reshape(count, 3, 3)
    return dc.Model(v.reshape(-1, 3), NO_EDGES, np.arange(3 * count).reshape(-1, 3))


coordinate = st.floats(-3, 3, allow_nan=False).map(lambda x: round(x * 8) / 8)


@pytest.mark.slow
@settings(max_examples=60, deadline=None)
@given(st.integers(1, 6).flatmap(lambda k: st.tuples(st.just(k), st.lists(coordinate, min_size=9 * k,
                                                                           max_size=9 * k))),
       st.sampled_from([4, 5, 8, 16, 23]),
       st.sampled_from([dc.View(), dc.View(near=0.75), dc.View(near=0.5, far=2.0),
                        dc.View(xmin=-2, xmax=2, ymin=-1, ymax=3)]))
def test_bins_change_no_hit_and_agree_with_the_oracle(tri, n, view):
    # coarse dyadic coordinates, crossing the eye and the near plane, rays often
    # exactly through corners and sides.  With n a power of two every ray is dyadic
    # too and the float arithmetic exact, so the oracle must agree in every square;
    # with n = 5 or 23 a ray like x' = 0.8 is rounded, and where the exact one runs
    # through a side the rounded one may fall either way: bins against brute force only
    k, values = tri
    m = soup(values, k)
    fast = dc.render_squares(m, view, n=n)
    slow = dc.render_squares(m, view, n=n, accelerate=False)
    for name in ("face", "model", "depth", "grey"):
        assert np.array_equal(getattr(fast, name), getattr(slow, name)), name
    if n in (4, 8, 16):
        oracle.check([m], view, n, fast)


@pytest.mark.slow
@settings(max_examples=30, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.integers(-40, 40))
def test_a_power_of_two_scale_changes_nothing_but_depth(seed, e):
    rng = np.random.default_rng(seed)
    v = rng.uniform(-1, 1, (30, 3)) + [0, 0, 1.5]
    m = dc.Model(v, NO_EDGES, np.array([rng.choice(30, 3, replace=False) for _ in range(20)]))
    view = dc.View(near=0.6, far=2.2)
    a = dc.render_squares(m, view, n=24)
    s = 2.0 ** e
    b = dc.render_squares(dc.Model(v * s, NO_EDGES, m.faces), dc.View(near=0.6 * s, far=2.2 * s), n=24)
    assert np.array_equal(a.face, b.face) and np.array_equal(a.grey, b.grey)
    assert np.array_equal(a.depth * s, b.depth)


@pytest.mark.slow
@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2 ** 32 - 1))
def test_thin_long_triangles_binned_row_by_row_lose_no_hit(seed):
    # slivers across the picture at every slope: the row-by-row bounds are tight
    rng = np.random.default_rng(seed)
    a = rng.uniform(-1.2, 1.2, (8, 2))
    b = a + rng.normal(0, 1, (8, 2))
    w = rng.normal(0, 0.01, (8, 2))
    z = rng.uniform(1, 3, (8, 1))
    corners = np.stack([np.c_[a * z, z], np.c_[b * z, z], np.c_[(a + w) * z, z + 0.1]], axis=1)
    m = dc.Model(corners.reshape(-1, 3), NO_EDGES, np.arange(24).reshape(-1, 3))
    fast = dc.render_squares(m, n=64)
    slow = dc.render_squares(m, n=64, accelerate=False)
    assert np.array_equal(fast.face, slow.face) and np.array_equal(fast.depth, slow.depth)


def test_several_models_number_their_own_faces_and_ties_go_to_the_first():
    c = dc.cube()
    sq = dc.render_squares([c, c.translated((0, 0, -0.5)), c], n=12)
    front = sq.face >= 0
    assert (sq.model[front] == 1).all()                   # the nearer copy
    sq = dc.render_squares([c, c], n=12)
    assert set(np.unique(sq.model).tolist()) == {-1, 0}     # equal depth: the first model
