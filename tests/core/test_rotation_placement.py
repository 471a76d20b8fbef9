"""The accumulated rotation and the placement of eye-centred models."""

import numpy as np
import pytest

import durer_core as dc


def test_one_step_equals_rotated():
    r = dc.Rotation()
    r.step("xy", 0.05)
    m = dc.cube()
    assert np.abs(r.apply(m).vertices - m.rotated("xy", 0.05).vertices).max() <= 1e-15
    assert r.describe() == "xy +0.050 rad"


def test_steps_premultiply_in_room_axes():
    r = dc.Rotation()
    r.step("xy", 0.3)
    r.step("yz", -0.2)
    want = dc.plane_rotation("yz", -0.2) @ dc.plane_rotation("xy", 0.3)
    assert np.abs(r.matrix - want).max() < 1e-15
    assert r.total("xy") == 0.3 and r.total("yz") == -0.2 and r.total("xz") == 0
    assert r.describe().startswith("xy +0.300, yz -0.200 rad; net ")


@pytest.mark.slow
def test_100000_clicks_equal_one_rotation_by_the_total():
    r = dc.Rotation()
    r.step("xy", 0.05, 100_000)
    m = dc.cube()
    a = dc.render(r.apply(m))
    b = dc.render(m.rotated("xy", 100_000 * 0.05))
    assert np.abs(a.segments - b.segments).max() <= 1e-9
    assert np.abs(r.matrix @ r.matrix.T - np.eye(3)).max() < 1e-15
    assert r.total("xy") == pytest.approx(5000.0, abs=1e-9)


def test_negative_count_turns_back_and_reset():
    r = dc.Rotation()
    r.step("xz", 0.05, 3)
    r.step("xz", 0.05, -3)
    assert np.abs(r.matrix - np.eye(3)).max() < 1e-15
    assert r.total("xz") == 0
    r.step("xy", 0.1)
    r.reset()
    assert r.is_identity() and r.describe() == "none"
    m = dc.cube()
    assert r.apply(m) is m


def test_cube_needs_no_framing_but_book_sample_does():
    v = dc.View()
    assert not dc.needs_framing(dc.cube(), v)
    centred = dc.cube().translated((0, 0, -3))
    assert dc.needs_framing(centred, v)
    assert not dc.needs_framing(dc.Model([], []), v)


@pytest.mark.parametrize("view", [dc.View(), dc.View(xmin=0.5, xmax=1.5, ymin=-2, ymax=-1)])
def test_framing_centres_the_box_on_the_window_ray_and_fills_80_percent(view):
    centred = dc.cube().translated((0, 0, -3))
    placed = dc.frame_model(centred, view)
    off = placed.vertices - centred.vertices
    assert np.allclose(off, off[0])                  # a pure translation
    c = placed.bounding_box_center()
    cx, cy = (view.xmin + view.xmax) / 2, (view.ymin + view.ymax) / 2
    assert c[0] / c[2] == pytest.approx(cx) and c[1] / c[2] == pytest.approx(cy)
    d = dc.render(placed, view)
    assert d.n_clipped == 0 and len(d.dots) == 8     # all of it in view
    # the farthest corner from the picture's centre reaches 80 % of its half-width
    reach = np.abs(d.dots - 50).max()
    assert reach == pytest.approx(40, abs=1e-9)


def test_framing_a_single_point_and_a_flat_model():
    v = dc.View()
    p = dc.frame_model(dc.Model([[0, 0, 0]], []), v)
    assert p.vertices[0, 2] > v.near and len(dc.render(p, v).dots) == 1
    flat = dc.Model([[-1, -1, 0], [1, 1, 0]], [[0, 1]])
    d = dc.render(dc.frame_model(flat, v), v)
    assert d.segments.shape == (1, 2, 2)
    assert np.abs(d.segments - [[[90, 10], [10, 90]]]).max() < 1e-9


@pytest.mark.slow
def test_describe_gives_the_net_turn_when_sums_do_not_tell_the_pose():
    r = dc.Rotation()
    r.step("xy", 0.05, 100_000)                 # 5000 rad = 795 turns and -1.416 rad
    text = r.describe()
    assert text.startswith("xy +5000.000 rad; net 1.416 rad about (0.00, 0.00, -1.00)")
    r = dc.Rotation()
    r.step("xy", 0.1)
    r.step("yz", -0.05)
    angle, axis = r.net()
    want = dc.plane_rotation("yz", -0.05) @ dc.plane_rotation("xy", 0.1)
    # the axis-angle form rebuilds the matrix (Rodrigues)
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    rebuilt = np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k
    assert np.abs(rebuilt - want).max() < 1e-12
    assert "; net " in r.describe()


def test_net_of_a_half_turn_and_of_no_turn():
    r = dc.Rotation()
    assert r.net()[0] == 0.0
    r.step("xz", np.pi)
    angle, axis = r.net()
    assert angle == pytest.approx(np.pi) and np.abs(np.abs(axis) - [0, 1, 0]).max() < 1e-8


def test_framing_refuses_to_pass_the_coordinate_limit():
    huge = dc.Model([[-1e300, -1e300, -1e300], [1e300, 1e300, 1e300]], [[0, 1]])
    with pytest.raises(ValueError, match="too large to move in front of the eye"):
        dc.frame_offset(huge, dc.View())


def test_framing_something_far_smaller_than_near_keeps_it_in_front():
    v = dc.View(near=0.001)
    tiny = dc.Model([[-1e-9, -1e-9, -1e-9], [1e-9, 1e-9, 1e-9]], [[0, 1]])
    placed = dc.frame_model(tiny, v)
    assert placed.vertices[:, 2].min() >= v.near


def test_counts_must_be_whole():
    with pytest.raises(ValueError, match="whole"):
        dc.Rotation().step("xy", 0.05, 2.7)
    r = dc.Rotation()
    r.step("xy", 0.05, 3.0)
    assert r.total("xy") == pytest.approx(0.15)


def test_framing_respects_a_far_plane():
    v = dc.View(far=2.0)
    placed = dc.frame_model(dc.cube().translated((0, 0, -3)), v)
    assert placed.vertices[:, 2].max() <= 2.0 + 1e-12
    assert placed.vertices[:, 2].min() >= v.near


@pytest.mark.parametrize("near, far, segments", [(3, 5, 12), (2, 4, 12), (0.5, 1.0, None),
                                                 (50, 60, 12), (1, 3, 12), (0.6, 2.1, 12)])
def test_framing_fits_the_box_between_near_and_far(near, far, segments):
    v = dc.View(near=near, far=far)
    placed = dc.frame_model(dc.cube().translated((0, 0, -3)), v)
    z = placed.vertices[:, 2]
    d = dc.render(placed, v, precision="exact")
    if segments is None:                         # 1 deep, only 0.5 between: centred
        assert z.min() + z.max() == pytest.approx(near + far)
    else:
        assert near <= z.min() and z.max() <= far
        assert len(d.segments) == segments and d.n_clipped == 0


def test_framing_refuses_the_limit_with_a_far_plane_too():
    huge = dc.Model([[-1e300, -1e300, -1e300], [1e300, 1e300, 1e300]], [[0, 1]])
    with pytest.raises(ValueError, match="too large to move in front of the eye"):
        dc.frame_offset(huge, dc.View(far=1e301))


@pytest.mark.slow
def test_framed_boxes_stay_between_near_and_far_to_the_last_bit():
    rng = np.random.default_rng(4)
    for _ in range(2000):
        lo = rng.uniform(-1e3, 1e3, 3)
        hi = lo + rng.uniform(0, 10, 3) * 10.0 ** rng.integers(-3, 2)
        near = float(rng.uniform(0.01, 5))
        depth = float(hi[2] - lo[2])
        far = near + depth * float(rng.uniform(1.0, 1.5)) + 1e-9
        v = dc.View(near=near, far=far)
        placed = dc.frame_model(dc.Model([lo, hi], [[0, 1]]), v)
        z = placed.vertices[:, 2]
        assert near <= z.min() and z.max() <= far, (lo, hi, near, far)
