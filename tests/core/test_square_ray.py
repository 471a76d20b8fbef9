"""dc.square_ray: the graph-paper method's string through one square, for the room."""

from fractions import Fraction as F

import numpy as np
import pytest

import durer_core as dc


def test_a_touching_ray_ends_at_the_touched_point_on_its_square_centres_line():
    view = dc.View()
    sq = dc.render_squares(dc.cube(), view, n=8)
    for i, j in [(3, 3), (4, 4), (2, 5)]:
        ray = dc.square_ray(sq, view, i, j)
        assert np.array_equal(ray[0], [0, 0, 0]) and np.array_equal(ray[1], sq.point[i, j])
        # the point projects onto the square's centre (Listing 3.5)
        x, y, z = (F(c) for c in ray[1])
        X = 100 * (1 - (x / z - F(view.xmin)) / F(view.width))
        Y = 100 * (y / z - F(view.ymin)) / F(view.ymax - view.ymin)
        assert abs(float(X) - (j + 0.5) * 100 / 8) < 1e-9
        assert abs(float(Y) - (i + 0.5) * 100 / 8) < 1e-9


def test_a_ray_that_touches_nothing_runs_to_the_far_plane_or_the_reach():
    view = dc.View(far=7.0)
    sq = dc.render_squares(dc.cube(), view, n=8)
    assert sq.face[0, 0] == -1
    ray = dc.square_ray(sq, view, 0, 0)
    assert ray[1][2] == 7.0
    xp, yp = ray[1][0] / 7.0, ray[1][1] / 7.0
    # square (0, 0) is the bottom row and, X being mirrored, the largest x'
    assert np.isclose(xp, view.xmin + view.width * (1 - 0.5 / 8))
    assert np.isclose(yp, view.ymin + (view.ymax - view.ymin) * 0.5 / 8)
    assert dc.square_ray(sq, view, 0, 0, reach=3.0)[1][2] == 3.0
    with pytest.raises(IndexError):
        dc.square_ray(sq, view, 8, 0)
