"""Back-face culling (Exercise 3.3): render(..., cull_back_faces=True)."""

import numpy as np
import pytest

import durer_core as dc
from durer_core.model import FaceRuns


def _poses():
    """The cube turned in all three planes by 37 angle triples (0 excluded)."""
    angles = np.linspace(0.1, 2 * np.pi, 37, endpoint=False)
    for k, (a, b, c) in enumerate(zip(angles, np.roll(angles, 5), np.roll(angles, 11),
                                      strict=True)):
        yield k, dc.cube().rotated("xy", a).rotated("yz", b).rotated("xz", c)


def _facing(m):
    """Which faces face the eye, by a rule of the test's own: the outward normal as
    (face centroid - cube centre), against the centroid; and how decided it is."""
    center = m.vertices.mean(axis=0)
    out = []
    for f in m.faces:
        c = m.vertices[f].mean(axis=0)
        out.append(float(np.dot(c, c - center)))
    return np.array(out)


@pytest.mark.parametrize("precision", dc.PRECISIONS)
def test_the_default_view_keeps_only_the_front_face(precision):
    for strategy in dc.STRATEGIES:
        d = dc.render(dc.cube(), precision=precision, strategy=strategy,
                      cull_back_faces=True)
        assert d.segment_edges.tolist() == [0, 1, 2, 3]
        assert d.dot_vertices.tolist() == [0, 1, 2, 3]
        plain = dc.render(dc.cube(), precision=precision, strategy=strategy)
        np.testing.assert_array_equal(d.segments, plain.segments[:4])
        np.testing.assert_array_equal(d.dots, plain.dots[:4])


@pytest.mark.slow
@pytest.mark.parametrize("precision", dc.PRECISIONS)
def test_the_cube_at_many_rotations_shows_its_front_faces_only(precision):
    seen = set()
    for k, m in _poses():
        s = _facing(m)
        if np.abs(s).min() < 1e-9:            # edge-on within rounding: not decided here
            continue
        front = [f for f, v in zip(m.faces, s, strict=True) if v < 0]
        assert 1 <= len(front) <= 3, k
        seen.add(len(front))
        want = sorted(j for j, e in enumerate(m.edges.tolist())
                      if any(set(e) <= set(f.tolist()) and
                             abs(f.tolist().index(e[0]) - f.tolist().index(e[1])) in (1, 3)
                             for f in front))
        want_v = sorted({int(i) for f in front for i in f})
        for strategy in dc.STRATEGIES:
            d = dc.render(m, precision=precision, strategy=strategy, cull_back_faces=True)
            assert d.segment_edges.tolist() == want, k
            assert d.dot_vertices.tolist() == want_v, k
            # what remains is drawn exactly as without culling
            plain = dc.render(m, precision=precision, strategy=strategy)
            rows = np.searchsorted(plain.segment_edges, d.segment_edges)
            np.testing.assert_array_equal(d.segments, plain.segments[rows])
    assert seen == {1, 2, 3}                  # the poses show one, two and three faces


@pytest.mark.slow
def test_strategies_and_precisions_agree_on_a_random_scene():
    rng = np.random.default_rng(13)
    for _ in range(20):
        m = dc.cube().rotated("xy", rng.uniform(0, 7)).rotated("yz", rng.uniform(0, 7))
        got = {(p, s): dc.render(m, precision=p, strategy=s, cull_back_faces=True)
               for p in dc.PRECISIONS for s in dc.STRATEGIES}
        ref = got["exact", "vertex"]
        for d in got.values():
            assert d.segment_edges.tolist() == ref.segment_edges.tolist()
            assert d.dot_vertices.tolist() == ref.dot_vertices.tolist()
        np.testing.assert_array_equal(got["float64", "vertex"].segments,
                                      got["float64", "edge"].segments)


def _square(z, reverse=False, first_collinear=False):
    """A square in the plane z, counter-clockwise seen from the eye at the origin
    (so its normal points to the eye: visible) unless reversed.  With
    first_collinear its first three vertices lie on one side."""
    v = [(-1, -1, z), (0, -1, z), (1, -1, z), (1, 1, z), (-1, 1, z)]
    if not first_collinear:
        v = [v[0], v[2], v[3], v[4]]
    # in this order (P1 - P0) x (P2 - P0) is +z, away from the eye: reversed, it faces it
    f = list(range(len(v)))
    if not reverse:
        f = [2, 1, 0, 4, 3] if first_collinear else f[::-1]
    e = [(f[i], f[(i + 1) % len(f)]) for i in range(len(f))]
    return dc.Model(v, e, [f])


@pytest.mark.parametrize("precision", dc.PRECISIONS)
@pytest.mark.parametrize("first_collinear", [False, True])
def test_a_face_toward_the_eye_is_drawn_and_away_is_not(precision, first_collinear):
    front = _square(4, reverse=False, first_collinear=first_collinear)
    back = _square(4, reverse=True, first_collinear=first_collinear)
    f = front.faces[0]
    p = front.vertices
    n = np.cross(p[f[1]] - p[f[0]], p[f[2]] - p[f[0]])
    if first_collinear:
        assert not n.any()                   # the case the Newell normal is for
    d = dc.render(front, precision=precision, cull_back_faces=True)
    assert len(d.segment_edges) == len(front.edges)
    assert len(d.dot_vertices) == len(front.vertices)
    d = dc.render(back, precision=precision, cull_back_faces=True)
    assert len(d.segment_edges) == 0 and len(d.dot_vertices) == 0


@pytest.mark.parametrize("precision", dc.PRECISIONS)
def test_a_face_seen_edge_on_is_not_visible(precision):
    # the plane x = z / 4 contains the eye: (P0 - E) . n = 0 exactly, in binary too
    v = [(0.5, -0.25, 2), (0.75, -0.25, 3), (0.75, 0.25, 3), (0.5, 0.25, 2)]
    m = dc.Model(v, [(0, 1), (1, 2), (2, 3), (3, 0)], [(0, 1, 2, 3)])
    assert len(dc.render(m, precision=precision).segment_edges) == 4
    for faces in ([(0, 1, 2, 3)], [(3, 2, 1, 0)]):
        m = dc.Model(v, m.edges, faces)
        d = dc.render(m, precision=precision, cull_back_faces=True)
        assert d.segment_edges.tolist() == [] and d.dot_vertices.tolist() == []


@pytest.mark.parametrize("precision", dc.PRECISIONS)
def test_a_model_without_faces_renders_as_without_culling(precision):
    c = dc.cube()
    m = dc.Model(c.vertices, c.edges).rotated("xz", 0.7)
    for strategy in dc.STRATEGIES:
        a = dc.render(m, precision=precision, strategy=strategy, cull_back_faces=True)
        b = dc.render(m, precision=precision, strategy=strategy)
        for name in ("dots", "dot_vertices", "segments", "segment_edges", "segment_clipped"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


@pytest.mark.parametrize("precision", dc.PRECISIONS)
def test_faceless_edges_and_lone_vertices_stay(precision):
    c = dc.cube()
    # the cube plus a loose vertex (8), and an edge of no face from vertex 4 to it
    v = np.vstack([c.vertices, [(0.1, 0.1, 5)], [(0.2, -0.1, 6)]])
    e = np.vstack([c.edges, [(4, 8)]])
    m = dc.Model(v, e, c.faces)
    d = dc.render(m, precision=precision, cull_back_faces=True)
    assert d.segment_edges.tolist() == [0, 1, 2, 3, 12]
    assert d.dot_vertices.tolist() == [0, 1, 2, 3, 4, 8, 9]


def test_the_dots_obey_the_view_volume_too():
    # the cube moved half out of the window: its visible vertices outside get no dot
    m = dc.cube().translated((0.9, 0, 0))
    d = dc.render(m, cull_back_faces=True)
    plain = dc.render(m)
    assert set(d.dot_vertices.tolist()) <= set(plain.dot_vertices.tolist())
    # 2 and 3 are out of the window, 6 and 7 on faces turned away
    assert plain.dot_vertices.tolist() == [0, 1, 4, 5, 6, 7]
    assert d.dot_vertices.tolist() == [0, 1, 4, 5]
    # the front face (edges 0..3) and the side x = -0.5 facing the eye (0, 1, 4, 5, 8)
    assert d.segment_edges.tolist() == [e for e in plain.segment_edges.tolist()
                                        if e in (0, 1, 2, 3, 4, 5, 8)]


def test_huge_and_tiny_coordinates_decide_as_exact():
    for scale in (1e-250, 1e-20, 1e20, 1e299 / 4):
        m = dc.cube().rotated("xz", 0.6).transformed(np.eye(3) * scale, center=(0, 0, 0))
        v = dc.View(near=scale * 1e-3)
        want = dc.render(m, v, precision="exact", cull_back_faces=True).segment_edges.tolist()
        assert want == [0, 1, 2, 3, 4, 5, 8]      # the front and the side x = -0.5
        assert dc.render(m, v, cull_back_faces=True).segment_edges.tolist() == want, scale


@pytest.mark.slow
def test_many_faces_are_culled_without_a_loop_per_face():
    # 2e5 small squares facing the eye and 2e5 facing away, side by side
    n = 200_000
    x = np.repeat(np.arange(n) % 400 / 400.0 - 0.5, 4)
    y = np.repeat(np.arange(n) // 400 / 1000.0 - 0.25, 4)
    q = np.tile([(0, 0), (0.001, 0), (0.001, 0.001), (0, 0.001)], (n, 1))
    v = np.column_stack([x + q[:, 0], y + q[:, 1], np.full(4 * n, 3.0)])
    idx = np.arange(4 * n).reshape(n, 4)
    idx[::2] = idx[::2, ::-1]                       # even squares face the eye
    faces = FaceRuns(idx.ravel(), np.full(n, 4))
    e = np.stack([idx, np.roll(idx, -1, axis=1)], axis=2).reshape(-1, 2)
    m = dc.Model(v, e, faces)
    d = dc.render(m, cull_back_faces=True)
    faces_drawn = np.unique(d.segment_edges // 4)
    assert faces_drawn.tolist() == list(range(0, n, 2))


def test_edges_meet_faces_as_unordered_pairs():
    # an edge given as (b, a) of a face's side a -> b still belongs to that face
    c = dc.cube()
    m = dc.Model(c.vertices, c.edges[:, ::-1], c.faces)
    assert dc.render(m, cull_back_faces=True).segment_edges.tolist() == [0, 1, 2, 3]
