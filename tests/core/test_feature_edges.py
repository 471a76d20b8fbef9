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


@pytest.mark.parametrize("angle", [-1, -1e-9, 180.000001, 200, float("nan"), float("inf"),
                                   "x", None])
def test_bad_angles_are_refused(angle):
    with pytest.raises(ValueError, match="feature angle"):
        dc.feature_edges(dc.cube(), angle)


def test_0_and_180_are_accepted():
    m = _triangulated_cube()
    # 180: every edge between two faces hides (the normals are at most 180 apart)
    assert dc.feature_edge_indices(m, 180).tolist() == []
    assert dc.feature_edge_indices(m, 0).tolist() == list(range(12))


def _tetrahedron(flip=()):
    """The regular tetrahedron, wound outward (faces listed in `flip` the other way)."""
    v = [(1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1)]
    faces = [(0, 1, 2), (0, 3, 1), (0, 2, 3), (1, 3, 2)]
    faces = [f[::-1] if k in flip else f for k, f in enumerate(faces)]
    e = [(0, 1), (0, 2), (0, 3), (1, 2), (1, 3), (2, 3)]
    return dc.Model(np.array(v, float) + [0, 0, 5], e, faces)


def test_the_tetrahedron_keeps_its_six_edges_up_to_109_degrees():
    # its normals are acos(-1/3) = 109.47 degrees apart, its planes 70.53
    m = _tetrahedron()
    for angle in (1, 70, 71, 90, 109, 109.47):
        assert dc.feature_edge_indices(m, angle).tolist() == list(range(6)), angle
    assert dc.feature_edge_indices(m, 109.48).tolist() == []
    # wound inconsistently (one face turned), the three edges of that face have no
    # meaningful normal angle: there the planes' unsigned angle, 70.53, decides
    odd = _tetrahedron(flip=(3,))
    assert dc.feature_edge_indices(odd, 71).tolist() == [0, 1, 2]
    assert dc.feature_edge_indices(odd, 70).tolist() == list(range(6))


def _bumpy_sheet(n=14, seed=3, flip=0.0):
    """A height field of n x n squares split in two triangles, all wound the same way
    (up to a `flip` fraction turned the other way), with heights steep enough for
    folds from a few degrees to past 150: (model, triangles (f, 3))."""
    rng = np.random.default_rng(seed)
    x, y = np.meshgrid(np.arange(n + 1.0), np.arange(n + 1.0), indexing="ij")
    h = rng.uniform(-2.5, 2.5, x.shape)
    v = np.column_stack([x.ravel(), y.ravel(), 40 + h.ravel()])
    idx = np.arange(x.size).reshape(n + 1, n + 1)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    tris = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    turned = rng.random(len(tris)) < flip
    tris[turned] = tris[turned, ::-1]
    e = np.unique(np.sort(np.concatenate([tris[:, [0, 1]], tris[:, [1, 2]],
                                          tris[:, [2, 0]]]), axis=1), axis=0)
    return dc.Model(v, e, [tuple(t) for t in tris.tolist()]), tris


def _adjacency_angles(vertices, tris):
    """{edge (lo, hi): (angle between unit normals in degrees, consistently wound)}
    for every edge of exactly two triangles, as trimesh's face_adjacency_angles
    computes it (arccos of the unit normals' dot product), written apart from the
    core: a dict of sides, np.cross."""
    p = np.asarray(vertices)
    normals = np.cross(p[tris[:, 1]] - p[tris[:, 0]], p[tris[:, 2]] - p[tris[:, 0]])
    normals /= np.linalg.norm(normals, axis=1)[:, None]
    sides: dict = {}
    for f, t in enumerate(tris.tolist()):
        for i in range(3):
            u, w = t[i], t[(i + 1) % 3]
            sides.setdefault((min(u, w), max(u, w)), []).append((f, u < w))
    out = {}
    for key, fs in sides.items():
        if len(fs) == 2:
            (f1, d1), (f2, d2) = fs
            cos = float(np.clip(normals[f1] @ normals[f2], -1, 1))
            out[key] = (float(np.degrees(np.arccos(cos))), d1 != d2)
    return out


@pytest.mark.parametrize("seed", [3, 4])
def test_a_consistently_wound_mesh_agrees_with_the_angles_between_normals(seed):
    m, tris = _bumpy_sheet(seed=seed)
    angles = _adjacency_angles(m.vertices, tris)
    assert all(consistent for _, consistent in angles.values())
    values = np.array([a for a, _ in angles.values()])
    assert values.max() > 120 and (values > 90).sum() > 20    # past where planes fold back
    for limit in (0.5, 5, 30, 60, 89, 91, 120, 150):
        # no fold within rounding of the limit, or the comparison could go either way
        assert np.abs(values - limit).min() > 1e-6
        want = [j for j, (a, b) in enumerate(m.edges.tolist())
                if (a, b) not in angles or angles[(a, b)][0] > limit]
        assert dc.feature_edge_indices(m, limit).tolist() == want, limit


def test_an_inconsistently_wound_mesh_compares_planes_where_the_winding_flips():
    m, tris = _bumpy_sheet(seed=5, flip=0.3)
    angles = _adjacency_angles(m.vertices, tris)
    assert sum(not c for _, c in angles.values()) > 50
    for limit in (5, 30, 60, 89, 91, 150):
        want = []
        for j, (a, b) in enumerate(m.edges.tolist()):
            if (a, b) not in angles:
                want.append(j)
                continue
            angle, consistent = angles[(a, b)]
            if not consistent:
                angle = min(angle, 180 - angle)
            assert abs(angle - limit) > 1e-6
            if angle > limit:
                want.append(j)
        assert dc.feature_edge_indices(m, limit).tolist() == want, limit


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
