"""render_squares keeps what no pose changes: a turned copy finds its model's
triangles again (and gets every square a fresh triangulation would give), the kept
entries go with their faces and stay few; ties inside one model go to the lowest
face; and the bins lose no hit when a corner projects far off the picture."""

import gc

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import durer_core as dc
from durer_core import triangulate as tr

from ..scenes import MODELS, generate

NO_EDGES = np.zeros((0, 2), np.int64)
FIELDS = ("face", "model", "grey", "point", "depth")


def same(a, b):
    return all(np.array_equal(getattr(a, f), getattr(b, f), equal_nan=True) for f in FIELDS)


def fresh(m):
    """The same model with faces of its own, so nothing kept for m is found."""
    return dc.Model(m.vertices, m.edges, [np.array(f) for f in m.faces])


def test_a_turned_copy_finds_its_models_triangles():
    m = generate.tubes(2000)
    p = tr.prepared(m)
    assert tr.prepared(m.rotated("xz", 0.7)) is p
    assert tr.prepared(m.translated((0, 0, 1)).transformed(np.diag([1, 2, 1]))) is p
    assert tr.prepared(fresh(m)) is not p


def test_the_kept_triangles_change_no_square():
    block = dc.load_model(MODELS / "nonconvex.durer")          # ear-clipped faces
    tubes = generate.tubes(3000)                               # hexagon caps, fans
    for m in (block, tubes):
        c = m.bounding_box_center()
        dc.render_squares(m, n=64)                             # kept from this pose
        for plane, angle in (("xz", 0.6), ("yz", -1.1), ("xy", 2.5)):
            turned = m.rotated(plane, angle, c)
            assert same(dc.render_squares(turned, n=64), dc.render_squares(fresh(turned), n=64))
            a, b = tr.triangulate(turned), tr.triangulate(fresh(turned))
            assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])


def test_a_concave_face_is_clipped_in_each_pose():
    # a dart: convex nowhere, so its ear clips are made again in every pose
    v = np.array([(0, 0, 3), (2, 1, 3), (0, 2, 3), (0.5, 1, 3.2)], float)
    m = dc.Model(v, NO_EDGES, [[0, 1, 2, 3]])
    for angle in (0.0, 0.5, 1.3):
        turned = m.rotated("yz", angle)
        assert np.array_equal(tr.triangulate(turned)[0], tr.triangulate(fresh(turned))[0])
        assert same(dc.render_squares(turned, n=40), dc.render_squares(fresh(turned), n=40))


@pytest.mark.slow
def test_the_kept_entries_go_with_their_faces_and_stay_few():
    gc.collect()
    before = len(tr._kept)
    m = generate.sphere(500)
    dc.render_squares(m.rotated("xz", 0.3), n=20)
    assert len(tr._kept) == before + 1
    del m
    gc.collect()
    assert len(tr._kept) == before
    many = [generate.sphere(100 + k) for k in range(tr.KEPT + 4)]
    for s in many:
        tr.prepared(s)
    assert len(tr._kept) <= tr.KEPT
    assert tr.prepared(many[-1]) is tr.prepared(many[-1].rotated("xy", 1.0))


def test_a_tie_inside_one_model_goes_to_the_lowest_face():
    tri = [(-1, -1, 2), (1, -1, 2), (0, 1, 2)]
    for faces in ([[0, 1, 2], [3, 4, 5]], [[0, 2, 1], [3, 5, 4]], [[0, 1, 2], [4, 3, 5]]):
        m = dc.Model(tri + tri, NO_EDGES, faces)
        for accelerate in (True, False):
            sq = dc.render_squares(m, n=16, accelerate=accelerate)
            hit = sq.face >= 0
            assert hit.sum() > 30 and (sq.face[hit] == 0).all()


@pytest.mark.slow
@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2 ** 32 - 1), st.sampled_from([1e3, 1e9, 1e13]))
def test_a_corner_far_off_the_picture_loses_no_hit(seed, far_out):
    # one corner of each triangle just beyond the near plane and far to the side, so
    # that its projection lies some far_out windows away: the pads grow with it
    rng = np.random.default_rng(seed)
    k = 6
    z = rng.uniform(1.5, 3, (k, 2, 1))
    inside = np.concatenate([rng.uniform(-0.4, 0.4, (k, 2, 2)) * z, z], axis=2)      # x', y' in view
    near_corner = np.c_[rng.choice([-1, 1], (k, 2)) * far_out * 0.002, np.full((k, 1), 0.002)]
    corners = np.concatenate([inside, near_corner[:, None]], axis=1)
    m = dc.Model(corners.reshape(-1, 3), NO_EDGES, np.arange(3 * k).reshape(-1, 3))
    for n in (16, 37):
        assert same(dc.render_squares(m, n=n), dc.render_squares(m, n=n, accelerate=False))


@pytest.mark.slow
@settings(max_examples=40, deadline=None)
@given(st.lists(st.integers(-24, 24), min_size=18, max_size=18), st.sampled_from([1.0, 2.0, 1.5]))
def test_rays_along_the_sides_of_rows_bounded_triangles(corners, z):
    # big triangles (bounded row by row) with corners at x', y' multiples of 1/32
    # and dyadic depths: at n = 16 the rays run exactly through many of their sides
    # and corners, where a row's bounds must keep the centre the test hits
    p = np.array(corners, float).reshape(3, 3, 2) / 32
    depth = np.array([z, 2 * z, z / 2])[:, None, None] * np.ones((3, 3, 1))
    v = np.concatenate([p * depth, depth], axis=2)
    m = dc.Model(v.reshape(-1, 3), NO_EDGES, np.arange(9).reshape(3, 3))
    for n in (16, 32):
        assert same(dc.render_squares(m, n=n), dc.render_squares(m, n=n, accelerate=False))
