"""View: defaults and refusals."""

import dataclasses
import math

import pytest

import durer_core as dc


def test_defaults_are_the_books():
    v = dc.View()
    assert (v.xmin, v.xmax, v.ymin, v.ymax) == (-0.5, 0.5, -0.5, 0.5)
    assert (v.near, v.far, v.scale) == (0.001, None, 100.0)


@pytest.mark.parametrize("kwargs, words", [
    (dict(xmin=math.nan), "xmin must be finite"),
    (dict(scale=math.inf), "scale must be finite"),
    (dict(far=math.inf), "far must be finite"),
    (dict(xmin="a"), "xmin must be a number"),
    (dict(xmin=0.5), "xmax (0.5) must be greater than xmin (0.5)"),
    (dict(ymax=-0.6), "ymax"),
    (dict(xmin=-0.5, xmax=1.5), "must be square"),
    (dict(near=0), "near (0.0) must be greater than 0"),
    (dict(near=-1), "near"),
    (dict(far=0.001), "far (0.001) must be greater than near"),
    (dict(scale=0), "scale (0.0) must be greater than 0"),
    (dict(xmin=-1e308, xmax=1e308, ymin=-1e308, ymax=1e308), "too wide"),
])
def test_refusals(kwargs, words):
    with pytest.raises(ValueError) as info:
        dc.View(**kwargs)
    assert words in str(info.value)


def test_square_tolerance_is_relative_1e_9():
    dc.View(xmin=0, xmax=1, ymin=0, ymax=1 + 5e-10)
    with pytest.raises(ValueError, match="square"):
        dc.View(xmin=0, xmax=1, ymin=0, ymax=1 + 5e-9)
    dc.View(xmin=1e6, xmax=1e6 + 2, ymin=-1, ymax=1)          # off-centre is fine


def test_view_is_frozen():
    v = dc.View()
    with pytest.raises(dataclasses.FrozenInstanceError):
        v.xmin = 0


def test_messages_keep_every_digit():
    with pytest.raises(ValueError) as info:
        dc.View(xmin=1.0000001, xmax=1.0)
    assert "xmax (1.0) must be greater than xmin (1.0000001)" in str(info.value)
