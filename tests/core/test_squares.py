"""render_squares against the exact oracle: the cube at several rotations, rays
exactly through its edges and vertices, concave faces, random triangle soups, and
the near and far planes; and that the squares sit where render() puts the dots."""

from fractions import Fraction as F

import numpy as np
import pytest

import durer_core as dc

from ..scenes import MODELS
from . import squares_oracle as oracle

# n = 8 in the book's window puts every ray at x', y' in {±1/16, ±3/16, ±5/16, ±7/16}:
# exact numbers, so a scene of dyadic coordinates can put edges right on the rays
DYADIC = 8


def cube_at(half, z0, order=None):
    """An axis-aligned cube, x and y in [-half, half], z in [z0, z0 + 2 half], faces
    of dc.cube() (optionally listed in another order)."""
    c = dc.cube()
    v = (c.vertices - [0, 0, 3.0]) * (2 * half) + [0, 0, z0 + half]
    faces = list(c.faces) if order is None else [c.faces[k] for k in order]
    return dc.Model(v, c.edges, faces)


def pythagorean_cube(at, k=6):
    """A cube turned by two rotations with rational sines (3/5 in xz, 5/13 in yz),
    side 65 / 2**k, so every coordinate is dyadic; its first vertex placed at `at`."""
    rxz = np.array([[4, 0, -3], [0, 5, 0], [3, 0, 4]]) / 5
    ryz = np.array([[13, 0, 0], [0, 12, -5], [0, 5, 12]]) / 13
    r = ryz @ rxz * 65                                   # integer entries
    c = dc.cube()
    corners = (c.vertices - c.vertices[0]) @ np.round(r).T / 2 ** k
    return dc.Model(corners + np.asarray(at), c.edges, c.faces)


def ray_point(i, j, z, n=DYADIC):
    """The point at depth z on square [i, j]'s ray (exact for dyadic rays and z)."""
    x, y, _ = oracle.ray(dc.View(), n, i, j)
    return (float(x * F(z)), float(y * F(z)), float(z))


@pytest.mark.slow
def test_the_book_cube_square_by_square():
    sq = dc.render_squares(dc.cube(), n=50)
    assert oracle.check([dc.cube()], dc.View(), 50, sq) > 300


@pytest.mark.slow
@pytest.mark.parametrize("plane, angle", [("xz", 0.4), ("xy", 0.3), ("yz", -0.7), ("xz", 2.0)])
def test_the_cube_turned(plane, angle):
    m = dc.cube().rotated(plane, angle).rotated("xy", 0.2)
    for n in (17, 40):
        assert oracle.check([m], dc.View(), n, dc.render_squares(m, n=n)) > 0.1 * n * n


@pytest.mark.parametrize("order", [None, [5, 4, 3, 2, 1, 0], [2, 0, 4, 1, 5, 3]])
def test_rays_through_the_cubes_edges_and_vertices(order):
    # front corners at x/z = y/z = ±3/16: the rays of columns 2 and 5 and rows 2 and 5
    # run exactly along the front face's sides, touching a side face there too (at
    # the front corners, two side faces)
    m = cube_at(0.375, 2.0, order)
    sq = dc.render_squares(m, n=DYADIC)
    oracle.check([m], dc.View(), DYADIC, sq)
    front = order.index(0) if order else 0
    assert (sq.face[2:6, 2:6] >= 0).all() and (sq.face[:2] == -1).all()
    assert (sq.face[3:5, 3:5] == front).all()
    rim = np.concatenate([sq.face[2, 2:6], sq.face[5, 2:6], sq.face[2:6, 2], sq.face[2:6, 5]])
    if order is None:
        assert (rim == 0).all()                     # the front face has the lowest index
    elif order == [5, 4, 3, 2, 1, 0]:
        assert (rim != front).all()                 # every side face's index is lower


@pytest.mark.slow
@pytest.mark.parametrize("i, j, z", [(2, 5, 2.0), (4, 3, 1.5), (6, 1, 3.25)])
def test_a_turned_cube_with_a_vertex_on_a_ray(i, j, z):
    m = pythagorean_cube(ray_point(i, j, z))
    sq = dc.render_squares(m, n=DYADIC)
    assert sq.face[i, j] >= 0
    oracle.check([m], dc.View(), DYADIC, sq)
    m16 = pythagorean_cube(ray_point(2 * i, 2 * j, z, n=16), k=5)
    oracle.check([m16], dc.View(), 16, dc.render_squares(m16, n=16))


@pytest.mark.slow
def test_the_concave_block_and_its_hidden_step():
    m = dc.load_model(oracle_path("nonconvex.durer"))
    sq = dc.render_squares(m, n=30)
    oracle.check([m], dc.View(), 30, sq)
    assert 4 not in sq.face            # Exercise 3.3(c): the step's top is never seen


def oracle_path(name):
    return MODELS / name


def random_soup(seed, triangles=12, dyadic=False):
    """Random triangles in and around the view, some through the near plane."""
    rng = np.random.default_rng(seed)
    centre = np.stack([rng.uniform(-0.6, 0.6, triangles), rng.uniform(-0.6, 0.6, triangles),
                       rng.uniform(0.5, 4, triangles)], axis=1)
    centre[:, :2] *= centre[:, 2:]
    v = centre[:, None, :] + rng.normal(0, 0.6, (triangles, 3, 3))
    if dyadic:
        v = np.round(v * 64) / 64
    faces = np.arange(3 * triangles).reshape(-1, 3)
    return dc.Model(v.reshape(-1, 3), np.zeros((0, 2), np.int64), faces)


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("view", [dc.View(), dc.View(xmin=-1, xmax=1, ymin=-0.5, ymax=1.5,
                                                     near=1.2, far=3.5)], ids=["book", "near and far"])
def test_random_soups(seed, view):
    models = [random_soup(seed), random_soup(seed + 100, triangles=5, dyadic=True)]
    for n in (DYADIC, 21):
        sq = dc.render_squares(models, view, n=n)
        oracle.check(models, view, n, sq)
        slow = dc.render_squares(models, view, n=n, accelerate=False)
        for name in ("face", "model", "depth", "grey"):
            assert np.array_equal(getattr(sq, name), getattr(slow, name)), name


@pytest.mark.slow
@pytest.mark.parametrize("offset", [0, 1], ids=["rays through the diagonals", "rays through the vertices"])
def test_a_mesh_whose_triangles_meet_on_the_rays(offset):
    # x/z and y/z at multiples of 1/16: the rays are the odd multiples.  Cells of
    # side 2/16 from even corners put a ray on the midpoint of every cell's
    # diagonal; from odd corners, a ray through every vertex.  The diagonals go
    # both ways and half the triangles wind the other way; every square must hit
    n, z = DYADIC, 2.0
    ks = range(-9 - offset, 10, 2)
    index = {}
    verts = []
    for a in ks:
        for b in ks:
            index[(a, b)] = len(verts)
            verts.append((a / 16 * z, b / 16 * z, z))
    faces = []
    for a in ks[:-1]:
        for b in ks[:-1]:
            p, q, r, s = index[(a, b)], index[(a + 2, b)], index[(a + 2, b + 2)], index[(a, b + 2)]
            if (a + b) % 4 == 0:
                faces += [(p, q, r), (p, s, r)]
            else:
                faces += [(p, q, s), (q, s, r)]
    m = dc.Model(verts, np.zeros((0, 2), np.int64), faces)
    sq = dc.render_squares(m, n=n)
    assert (sq.face >= 0).all()
    oracle.check([m], dc.View(), n, sq)


def test_the_squares_sit_where_render_puts_the_dots():
    # a triangle around each of the cube's vertices that render() shows, at least
    # 0.05 wide about it (over 1 mm at depth 3.5): the square holding the vertex's
    # dot (X, Y) mm must touch that triangle, so rows count up with Y and columns
    # follow render()'s mirrored X
    m = dc.cube().rotated("xz", 0.4).rotated("yz", 0.3)
    d = dc.render(m)
    n, s = 200, 100.0
    ang = np.radians([90, 210, 330])
    ring = 0.1 * np.stack([np.cos(ang), np.sin(ang), np.zeros(3)], axis=1)
    tris = np.concatenate([m.vertices[vi] + ring for vi in d.dot_vertices])
    faces = np.arange(len(tris)).reshape(-1, 3)
    t = dc.Model(tris, np.zeros((0, 2), np.int64), faces)
    sq = dc.render_squares(t, dc.View(scale=s), n=n)
    assert len(d.dots) == 8
    for k, (x, y) in enumerate(d.dots):
        i, j = int(y * n / s), int(x * n / s)
        assert sq.face[i, j] == k, (k, x, y)
