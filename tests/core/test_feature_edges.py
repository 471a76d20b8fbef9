"""dc.feature_edges: the edges worth drawing (section 3.3.1)."""


import numpy as np
import pytest

import durer_core as dc
from durer_core.model import FaceRuns


def _triangulated_cube(flip_half=False):
    """The cube with each square split along a diagonal: 12 triangles, 18 edges (the
    cube's 12, in its order, then the 6 diagonals)."""
    c = dc.cube()
    tris = []
    for a, b, cc, d in c.faces.__iter__():
        tris += [(a, b, cc), (a, cc, d)]
    if flip_half:
        tris = [t[::-1] if k % 2 else t for k, t in enumerate(tris)]
    diagonals = [(int(f[0]), int(f[2])) for f in c.faces]
    return dc.Model(c.vertices, np.vstack([c.edges, diagonals]), tris, name="tri")


@pytest.mark.parametrize("flip_half", [False, True])
def test_a_triangulated_cube_keeps_its_12_edges(flip_half):
    m = _triangulated_cube(flip_half)
    assert len(m.edges) == 18
    f = dc.feature_edges(m)
    assert isinstance(f, dc.Model) and f is not m
    np.testing.assert_array_equal(f.edges, dc.cube().edges)
    np.testing.assert_array_equal(f.vertices, m.vertices)
    assert f.faces == m.faces and f.name == "tri"
    assert dc.feature_edge_indices(m).tolist() == list(range(12))
    # turned, the coplanar pairs are still found (rounding stays far below 1 degree)
    t = m.rotated("xy", 0.3).rotated("yz", 1.1)
    assert dc.feature_edge_indices(t).tolist() == list(range(12))


def test_the_angle_decides_a_fold():
    # two triangles folded by 10 degrees along the edge 0-1
    a = np.radians(10)
    v = [(0, 0, 3), (1, 0, 3), (0.5, 1, 3), (0.5, -np.cos(a), 3 + np.sin(a))]
    m = dc.Model(v, [(0, 1), (1, 2), (2, 0), (0, 3), (3, 1)], [(0, 1, 2), (1, 0, 3)])
    assert dc.feature_edge_indices(m, 9.9).tolist() == [0, 1, 2, 3, 4]
    assert dc.feature_edge_indices(m, 10.1).tolist() == [1, 2, 3, 4]
    assert dc.feature_edge_indices(m).tolist() == [0, 1, 2, 3, 4]
    # exactly flat (z = 3, no rounding): even an angle of 0 hides the shared edge
    flat = dc.Model([(0, 0, 3), (1, 0, 3), (0.5, 1, 3), (0.5, -1, 3)], m.edges,
                    m.faces)
    assert dc.feature_edge_indices(flat, 0).tolist() == [1, 2, 3, 4]


def test_a_non_manifold_fan_keeps_its_spine():
    # three triangles on the edge 0-1 (a spine), two of them coplanar
    v = [(0, 0, 3), (1, 0, 3), (0.5, 1, 3), (0.5, -1, 3), (0.5, 0, 4)]
    e = [(0, 1), (1, 2), (2, 0), (0, 3), (3, 1), (0, 4), (4, 1)]
    three = dc.Model(v, e, [(0, 1, 2), (1, 0, 3), (0, 1, 4)])
    assert dc.feature_edge_indices(three).tolist() == [0, 1, 2, 3, 4, 5, 6]
    two = dc.Model(v, e, [(0, 1, 2), (1, 0, 3)])
    assert dc.feature_edge_indices(two).tolist() == [1, 2, 3, 4, 5, 6]


def test_boundary_and_faceless_edges_stay():
    c = dc.cube()
    # the cube without its back face: the back's four edges are boundary edges now;
    # and an edge 0-6 through the inside belongs to no face
    m = dc.Model(c.vertices, np.vstack([c.edges, [(0, 6)]]),
                 [f for k, f in enumerate(c.faces) if k != 1])
    assert dc.feature_edge_indices(m).tolist() == list(range(13))
    # no faces at all: every edge
    bare = dc.Model(c.vertices, c.edges)
    assert dc.feature_edge_indices(bare).tolist() == list(range(12))
    assert dc.feature_edges(bare).edges.tolist() == c.edges.tolist()


def test_a_face_without_area_hides_nothing():
    # triangle (0, 1, 4) has three collinear vertices: no plane, so 0-1 stays
    v = [(0, 0, 3), (1, 0, 3), (0.5, 1, 3), (0.5, 0, 3)]
    m = dc.Model(v, [(0, 1), (1, 2), (2, 0)], [(0, 1, 2), (1, 0, 3)])
    assert dc.feature_edge_indices(m).tolist() == [0, 1, 2]


@pytest.mark.parametrize("angle", [-1, 180, 200, float("nan"), float("inf"), "x", None])
def test_bad_angles_are_refused(angle):
    with pytest.raises(ValueError, match="feature angle"):
        dc.feature_edges(dc.cube(), angle)


def test_culling_and_features_together():
    m = _triangulated_cube()
    f = dc.feature_edges(m)
    d = dc.render(f, cull_back_faces=True)
    assert d.segment_edges.tolist() == [0, 1, 2, 3]
    # the diagonal of the front face is hidden by features, drawn without them
    assert dc.render(m, cull_back_faces=True).segment_edges.tolist() == [0, 1, 2, 3, 12]


@pytest.mark.slow
def test_a_million_coplanar_faces_keep_only_the_boundary():
    # a 500 x 1000 grid of squares, each split in two triangles: 1e6 faces, all
    # coplanar, so only the grid's boundary remains.  Its time (target 2 s) is
    # bench/bench_faces.py's: a bound here failed on a loaded machine (7 s)
    nx, ny = 500, 1000
    x, y = np.meshgrid(np.arange(nx + 1.0), np.arange(ny + 1.0), indexing="ij")
    v = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 5.0)])
    idx = np.arange(x.size).reshape(nx + 1, ny + 1)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    tris = np.stack([np.column_stack([a, b, c]), np.column_stack([a, c, d])], 1)
    tris = tris.reshape(-1, 3)
    e = np.unique(np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]],
                                          tris[:, [2, 0]]]), axis=1), axis=0)
    m = dc.Model(v, e, FaceRuns(tris.ravel(), np.full(len(tris), 3)))
    assert len(m.faces) == 1_000_000
    kept = dc.feature_edge_indices(m)
    assert len(kept) == 2 * (nx + ny)
