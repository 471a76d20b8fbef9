"""dc.validate_*: one check, one message, for the core, the controller, the dialogs
and the command line alike."""

import math

import numpy as np
import pytest

import durer_core as dc


@pytest.mark.parametrize("angle, want", [(0, 0.0), ("12.5", 12.5), (179.99, 179.99), (180, 180.0),
                                         (np.float32(1), 1.0)])
def test_a_feature_angle_is_a_float_from_0_to_180(angle, want):
    got = dc.validate_feature_angle(angle)
    assert type(got) is float and got == want


@pytest.mark.parametrize("angle, words", [
    (180.5, "at most 180"), (-0.5, "at least 0"), (math.nan, "at most 180"),
    (math.inf, "at most 180"), ("flat", "a number of degrees"), (None, "a number of degrees"),
])
def test_a_bad_feature_angle_says_what_is_wrong_as_feature_edges_does(angle, words):
    with pytest.raises(ValueError, match=words) as mine:
        dc.validate_feature_angle(angle)
    with pytest.raises(ValueError) as core:
        dc.feature_edges(dc.cube(), angle)
    assert str(core.value) == str(mine.value)


def test_a_light_is_its_three_floats_unscaled():
    got = dc.validate_light((0, 2, "-4"))
    assert got.dtype == np.float64 and got.tolist() == [0.0, 2.0, -4.0]
    light = [1e308, 1e308, 1e308]
    assert dc.validate_light(light).tolist() == light        # its length does not matter
    assert np.allclose(dc.lamp_direction(light), [3 ** -0.5] * 3)


@pytest.mark.parametrize("light, words", [
    ((0, 0, 0), "gives no direction"), ((1, 2), "3 finite numbers"),
    ((1, math.nan, 2), "3 finite numbers"), ("abc", "3 numbers"),
    ((1, None, 2), "3 numbers"), ((1, "x", 2), "3 numbers"),     # None is no number
])
def test_a_bad_light_says_what_is_wrong_as_render_squares_does(light, words):
    with pytest.raises(ValueError, match=words) as mine:
        dc.validate_light(light)
    with pytest.raises(ValueError) as core:
        dc.render_squares(dc.cube(), n=2, light=light)
    assert str(core.value) == str(mine.value)


def test_a_square_count_is_a_whole_number_from_1_to_max():
    assert dc.validate_square_count(np.int64(7)) == 7
    assert type(dc.validate_square_count(np.int64(7))) is int
    assert dc.validate_square_count(dc.MAX_SQUARES) == dc.MAX_SQUARES


@pytest.mark.parametrize("n", [0, dc.MAX_SQUARES + 1, 2.0, True, "10", None])
def test_a_bad_square_count_says_what_is_wrong_as_render_squares_does(n):
    with pytest.raises(ValueError, match="whole number from 1 to 2000") as mine:
        dc.validate_square_count(n)
    with pytest.raises(ValueError) as core:
        dc.render_squares(dc.cube(), n=n)
    assert str(core.value) == str(mine.value)
