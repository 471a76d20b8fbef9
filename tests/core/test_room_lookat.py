"""look_at and the inverse of Listing 3.5: the two pieces of geometry the room needs."""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st

import durer_core as dc

coord = st.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
points = st.tuples(coord, coord, coord)


@pytest.mark.slow
@given(points, points, points)
def test_look_at_is_a_proper_rotation_putting_the_observer_where_the_book_puts_its_eye(eye, target, up):
    e, g, u = (np.array(p) for p in (eye, target, up))
    d = g - e
    dist = np.linalg.norm(d)
    assume(dist > 1e-6 * max(1.0, np.abs(e).max(), np.abs(g).max()))
    assume(np.linalg.norm(u) > 1e-6)
    # well away from parallel (look_at refuses below a sine of 1e-9; in between the
    # rotation is valid but 'up' lies almost along the axis)
    assume(np.linalg.norm(np.cross(u / np.linalg.norm(u), d / dist)) > 1e-6)
    r, t = dc.look_at(eye, target, up)
    assert r.shape == (3, 3) and t.shape == (3,)
    assert np.abs(r @ r.T - np.eye(3)).max() <= 1e-15
    assert abs(np.linalg.det(r) - 1) <= 1e-15
    scale = max(1.0, np.abs(e).max(), np.abs(g).max())
    np.testing.assert_allclose(r @ e + t, 0, atol=1e-13 * scale)
    tg = r @ g + t
    np.testing.assert_allclose(tg[:2], 0, atol=1e-13 * scale)
    assert tg[2] == pytest.approx(dist, rel=1e-12)
    ru = r @ u
    assert abs(ru[0]) <= 1e-12 * np.linalg.norm(u)          # up lies in the plane x = 0
    assert ru[1] > 0                                         # ... on the +y side


def test_look_at_of_the_books_eye_is_the_identity():
    r, t = dc.look_at((0, 0, 0), (0, 0, 2.5))
    np.testing.assert_array_equal(r, np.eye(3))
    np.testing.assert_array_equal(t, 0)


def test_the_observers_right_comes_out_on_the_right_of_the_picture():
    # Listing 3.5 mirrors X because the book's x points to the eye's left; a proper
    # rotation keeps that, so a point to an observer's right (forward x up) lands at
    # a larger X, and the picture is not a mirror image
    eye, target = np.array([3.0, 2.0, -1.0]), np.array([0.0, 0.0, 2.0])
    r, t = dc.look_at(eye, target)
    f = (target - eye) / np.linalg.norm(target - eye)
    right = np.cross(f, [0, 1, 0])
    right /= np.linalg.norm(right)
    pts = np.array([target, target + 0.3 * right, target + 0.3 * np.array([0, 1.0, 0])])
    m = dc.Model(pts, [(0, 1), (0, 2)]).transformed(r, center=(0, 0, 0)).translated(t)
    d = dc.render(m, dc.View(-1, 1, -1, 1))
    centre, to_right, above = d.dots
    assert centre == pytest.approx((50, 50))
    # 0.3 at a distance of about 4.7 through a window 2 wide: about 3 mm off centre
    assert to_right[0] > 52 and to_right[1] == pytest.approx(50)
    assert above[1] > 52 and above[0] == pytest.approx(50)


@pytest.mark.parametrize("eye, target, up, says", [
    ((1, 2, 3), (1, 2, 3), (0, 1, 0), "no line of sight"),
    ((0, 0, 0), (0, 5, 0), (0, 1, 0), "parallel"),
    ((0, 0, 0), (0, -5, 0), (0, 2, 0), "parallel"),
    ((0, 0, 0), (1, 1, 1), (3, 3, 3), "parallel"),
    ((0, 0, 0), (0, 0, 1), (0, 0, 0), "up must not be zero"),
    ((np.nan, 0, 0), (0, 0, 1), (0, 1, 0), "eye must be finite"),
    ((0, 0, 0), (0, np.inf, 1), (0, 1, 0), "target must be finite"),
    ((0, 0, 0), (0, 0, 1), (0, np.inf, 0), "up must be finite"),
    ((0, 0), (0, 0, 1), (0, 1, 0), "eye must be 3 numbers"),
    ((-1e308, 0, 0), (1e308, 0, 0), (0, 1, 0), "too far apart"),
])
def test_look_at_refuses(eye, target, up, says):
    with pytest.raises(ValueError, match=says):
        dc.look_at(eye, target, up)


def test_look_at_is_applied_with_the_models_own_moves():
    m = dc.cube()
    eye, target = (4.0, 3.0, -2.0), (0.0, 0.0, 3.0)
    r, t = dc.look_at(eye, target)
    seen = m.transformed(r, center=(0, 0, 0)).translated(t)
    np.testing.assert_allclose(seen.vertices, m.vertices @ r.T + t, rtol=0, atol=1e-14)
    assert seen.edges is m.edges and seen.faces is m.faces      # topology shared
    np.testing.assert_array_equal(m.vertices, dc.cube().vertices)  # the original untouched


@pytest.mark.parametrize("view", [dc.View(), dc.View(-3, 1, 2, 6, scale=250),
                                  dc.View(1e3, 1e3 + 0.5, -1e3, -1e3 + 0.5)])
def test_picture_to_plane_undoes_listing_3_5(view):
    rng = np.random.default_rng(15)
    x = view.xmin + rng.random(200) * view.width
    y = view.ymin + rng.random(200) * view.width
    z = rng.uniform(0.5, 40, 200)
    pts = np.stack([x * z, y * z, z], axis=1)
    d = dc.render(dc.Model(pts, np.zeros((0, 2))), view)
    assert len(d.dots) == 200
    back = dc.picture_to_plane(view, d.dots)
    assert back.shape == (200, 3) and (back[:, 2] == 1).all()
    reach = max(abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))
    np.testing.assert_allclose(back[:, 0], x, rtol=0, atol=1e-13 * reach)
    np.testing.assert_allclose(back[:, 1], y, rtol=0, atol=1e-13 * reach)
    # and forward again: the same picture
    again = dc.render(dc.Model(back, np.zeros((0, 2))), view)
    np.testing.assert_allclose(again.dots, d.dots, rtol=0, atol=1e-9 * view.scale * reach / view.width)


def test_picture_to_plane_knows_which_corner_is_which():
    v = dc.View()
    got = dc.picture_to_plane(v, [(100, 0), (0, 100), (50, 50)])
    np.testing.assert_array_equal(got, [(-0.5, -0.5, 1), (0.5, 0.5, 1), (0, 0, 1)])
    assert dc.picture_to_plane(v, (100, 0)).shape == (1, 3)
    with pytest.raises(ValueError, match=r"shape \(k, 2\)"):
        dc.picture_to_plane(v, np.zeros((3, 3)))
