"""The observer who looks at the room, the room's picture, and Inline Exercise 3.1's moves."""

import math

import numpy as np
import pytest

import durer_core as dc

from ..scenes import MODELS

PART = {name: k for k, name in enumerate(dc.ROOM_PARTS)}


def lute():
    m = dc.load_model(MODELS / "lute.durer")
    return dc.frame_model(m, dc.View()) if dc.needs_framing(m, dc.View()) else m


def room_of(model, view=None):
    view = view or dc.View()
    return dc.room(view, dc.render(model, view), [model])


@pytest.mark.parametrize("model", [dc.cube(), lute(), dc.cube().translated((0.9, 0.3, 0))],
                         ids=["cube", "lute", "clipped cube"])
def test_the_default_observer_sees_the_whole_room(model):
    r = room_of(model)
    rd = dc.render_room(r, dc.Observer.default(r))
    d = rd.drawing
    assert len(d.dots) == len(r.model.vertices)
    assert len(d.segments) == len(r.model.edges) and d.n_clipped == 0
    v = d.dots
    assert v.min() > 0 and v.max() < 100            # the window has room to spare


def test_the_default_pose_is_beside_and_above_with_the_wall_on_the_right():
    # Figure 3.7(a) and the woodcut: the observer stands above, on the eye's left
    # (+x), toward the wall, so the wall with E comes out on the right of the room's
    # picture and the object on the left, seen the right way round
    m = dc.cube()
    r = room_of(m)
    o = dc.Observer.default(r)
    pos = o.position
    assert pos[0] > 0 and pos[1] > 0 and pos[2] < 0
    rd = dc.render_room(r, o)
    d = rd.drawing
    at = dict(zip(d.dot_vertices.tolist(), d.dots.tolist(), strict=True))
    eye = np.array(at[r.eye])
    cube = d.dots[rd.dot_part == PART["model"]]
    assert (cube[:, 0] < eye[0]).all()
    # the near face (z = 2.5) is nearer E than the far face, so further right
    near = d.dots[(rd.dot_part == PART["model"]) & (rd.dot_source < 4)]
    far = d.dots[(rd.dot_part == PART["model"]) & (rd.dot_source >= 4)]
    assert near[:, 0].mean() > far[:, 0].mean()
    # not mirrored: vertex 0 lies on the observer's right of vertex 3 (forward x up
    # points toward -x and -z here), so its dot is further right
    mv = {int(s): p for s, p, part in zip(rd.dot_source, d.dots, rd.dot_part, strict=True)
          if part == PART["model"]}
    f = np.asarray(o.target) - pos
    right = np.cross(f, (0, 1, 0))
    assert np.dot(m.vertices[0] - m.vertices[3], right) > 0
    assert mv[0][0] > mv[3][0]


def test_from_the_eye_itself_the_room_is_the_picture():
    # an observer standing at E, looking where E looks, through the book's window,
    # sees the picture on the frame exactly on the models' own picture
    m = dc.cube()
    r = room_of(m)
    o = dc.Observer((0.0, 0.0, 1.0), 0.0, 0.0, 1.0, 0.5, 0.001)
    np.testing.assert_array_equal(o.position, 0.0)
    r_, t_ = o.transform()
    np.testing.assert_array_equal(r_, np.eye(3))
    assert o.view() == dc.View()
    rd = dc.render_room(r, o)
    d = dc.render(m, dc.View())
    pic = rd.segments_of("picture")
    model = rd.segments_of("model")
    np.testing.assert_allclose(rd.drawing.segments[pic], d.segments.take(rd.segment_source[pic], axis=0),
                               rtol=0, atol=1e-9)
    np.testing.assert_array_equal(rd.drawing.segments[model], d.segments)
    assert rd.segment_source[model].tolist() == d.segment_edges.tolist()


def test_room_drawing_labels_are_the_rooms():
    r = room_of(lute())
    rd = dc.render_room(r, dc.Observer.default(r).orbit(2.0, 0.5).zoom(0.4))
    e, v = rd.drawing.segment_edges, rd.drawing.dot_vertices
    assert rd.drawing.n_clipped > 0                     # zoomed in: parts fall outside
    np.testing.assert_array_equal(rd.segment_part, r.part[e])
    np.testing.assert_array_equal(rd.segment_source, r.source[e])
    np.testing.assert_array_equal(rd.segment_source_model, r.source_model[e])
    np.testing.assert_array_equal(rd.dot_part, r.vertex_part[v])
    np.testing.assert_array_equal(rd.dot_source, r.vertex_source[v])
    np.testing.assert_array_equal(rd.dot_source_model, r.vertex_source_model[v])


def test_orbit_and_zoom_move_the_observer_and_nothing_else():
    m = dc.cube()
    r = room_of(m)
    before = r.model.vertices.copy(), r.model.edges.copy(), r.part.copy()
    o = dc.Observer.default(r)
    first = dc.render_room(r, o).drawing
    for moved, changed in ((o.orbit(0.3), {"azimuth"}), (o.orbit(0, -0.2), {"elevation"}),
                           (o.zoom(0.5), {"distance"})):
        fields = ("target", "azimuth", "elevation", "distance", "half_width", "near")
        assert {f for f in fields if getattr(moved, f) != getattr(o, f)} == changed
        assert moved.view() == o.view()                  # the window stays
        assert not np.allclose(moved.transform()[0], o.transform()[0]) or changed == {"distance"}
        assert not np.allclose(moved.transform()[1], o.transform()[1])
        np.testing.assert_array_equal(moved.target, o.target)
        d = dc.render_room(r, moved).drawing
        assert d.segments.shape != first.segments.shape or not np.allclose(d.segments, first.segments)
    np.testing.assert_array_equal(r.model.vertices, before[0])
    np.testing.assert_array_equal(r.model.edges, before[1])
    np.testing.assert_array_equal(r.part, before[2])
    # orbiting keeps the distance to the target
    assert np.linalg.norm(o.orbit(1.0, 0.4).position - o.target) == pytest.approx(o.distance)
    # zooming comes closer along the same line
    z = o.zoom(0.5)
    np.testing.assert_allclose(z.position - o.target, 0.5 * (o.position - o.target), rtol=1e-12)


def test_reset_returns_to_figure_3_7a():
    r = room_of(dc.cube())
    o = dc.Observer.default(r)
    assert o.orbit(1, 1).zoom(3).reset(r) == o
    assert math.degrees(o.azimuth) == pytest.approx(35) and math.degrees(o.elevation) == pytest.approx(25)


def test_orbit_wraps_the_azimuth_and_stops_at_the_poles():
    o = dc.Observer.default(room_of(dc.cube()))
    assert -math.pi <= o.orbit(100.0).azimuth < math.pi
    assert o.orbit(0, 10).elevation == pytest.approx(math.radians(89))
    assert o.orbit(0, -10).elevation == pytest.approx(-math.radians(89))
    dc.render_room(room_of(dc.cube()), o.orbit(0, 10))   # up is never the line of sight


@pytest.mark.parametrize("bad", [0, -1, math.nan, math.inf])
def test_zoom_refuses_what_is_not_a_factor(bad):
    with pytest.raises(ValueError, match="zoom factor"):
        dc.Observer.default(room_of(dc.cube())).zoom(bad)


def test_zoom_stops_short_of_the_target():
    o = dc.Observer.default(room_of(dc.cube()))
    assert o.zoom(1e-300).distance == o.near
    o.zoom(1e-300).transform()


def test_observer_refuses_nonsense():
    with pytest.raises(ValueError, match="distance"):
        dc.Observer((0, 0, 0), 0, 0, 0, 1, 1)
    with pytest.raises(ValueError, match="elevation"):
        dc.Observer((0, 0, 0), 0, 2, 1, 1, 1)
    with pytest.raises(ValueError, match="target"):
        dc.Observer((0, math.nan, 0), 0, 0, 1, 1, 1)


def test_hovered_strings_are_drawn_where_the_room_draws_them():
    m = dc.cube()
    v = dc.View()
    d = dc.render(m, v)
    r = dc.room(v, d, [m])
    o = dc.Observer.default(r)
    rd = dc.render_room(r, o)
    hover = dc.render_strings(dc.strings_for(v, d, [m], vertex=(0, 2)), o)
    assert len(hover.segments) == 1
    string_rows = rd.segments_of("string")
    to_2 = string_rows[rd.segment_source[string_rows] == 2]
    np.testing.assert_allclose(hover.segments[0], rd.drawing.segments[to_2[0]], rtol=0, atol=1e-9)


def test_move_step_is_a_twentieth_of_the_scenes_diagonal():
    c = dc.cube()
    assert dc.move_step([c]) == pytest.approx(math.sqrt(3) / 20, rel=1e-15)
    assert dc.move_step([c], fine=True) == pytest.approx(math.sqrt(3) / 200, rel=1e-15)
    two = [c, c.translated((3, 0, 0))]                  # the box of both: 4 x 1 x 1
    assert dc.move_step(two) == pytest.approx(math.sqrt(18) / 20, rel=1e-15)
    assert dc.move_step([dc.Model([(1, 2, 3)], [])]) == pytest.approx(1 / 20)
    assert dc.move_step([]) == pytest.approx(1 / 20)
    assert dc.move_step([dc.Model([(-1e300, 0, 0), (1e300, 0, 0)], [])]) == pytest.approx(1e299)


def test_mark_count_tells_exercise_3_1a_from_3_1b():
    c = dc.cube()
    every = dc.mark_count(dc.render(c), [c])
    assert (every.marked, every.total, every.every, every.none) == (8, 8, True, False)
    aside = c.translated((0, 0, -10))                      # behind the eye: every string hits the frame
    none = dc.mark_count(dc.render(aside), [aside])
    assert (none.marked, none.none, none.every) == (0, True, False)
    half = c.translated((0.9, 0.3, 0))
    some = dc.mark_count(dc.render(half), [half])
    assert 0 < some.marked < 8 and not some.none and not some.every
    # moving step by step to the left brings the cube out of the frame (3.1a)
    step = dc.move_step([c])
    moved, n = c, 0
    while not dc.mark_count(dc.render(moved), [moved]).none:
        moved, n = moved.translated((step, 0, 0)), n + 1
    assert 10 < n < 40


@pytest.mark.parametrize("n", [0, 7, 40_000])
def test_the_room_seen_is_the_model_turned_then_moved_to_the_bit(n):
    # render_room's one pass gives what Model.transformed(R, centre 0) then
    # .translated(t) gave, bit for bit (signed zeros too), across the product's blocks
    from durer_core.observer import _seen
    rng = np.random.default_rng(n)
    v = rng.normal(size=(n, 3)) * 10
    if n:
        v[: n // 3] = np.where(rng.random((n // 3, 3)) < 0.5, -0.0, 0.0)
    m = dc.Model(v, np.zeros((0, 2), np.int64))
    for o in (dc.Observer((0.0, 0.0, 2.0), 0.6, 0.4, 5.0, 1.0, 0.01),
              dc.Observer((0.0, 0.0, 0.0), 0.0, 0.0, 1.0, 1.0, 0.01)):
        r, t = o.transform()
        want = m.transformed(r, center=(0.0, 0.0, 0.0)).translated(t).vertices
        got = _seen(m, o).vertices
        assert got.tobytes() == want.tobytes()
