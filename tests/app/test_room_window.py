"""The window part of issue 15: View > Show the room, hover and strings, the observer,
Inline Exercise 3.1's moves and the --room snapshot.  Every expected value comes from
the core (dc.room, dc.render_room, dc.strings_for, dc.move_step, dc.mark_count)."""

import numpy as np
import pytest
from PySide6.QtCore import QEvent, QObject, QPoint, QPointF, Qt
from PySide6.QtGui import QCursor, QImage, QMouseEvent
from PySide6.QtWidgets import QApplication

import durer_core as dc
from app import cli, statusbar, style
from app import settings as prefs
from app.components.messages import format_offset
from app.window import MainWindow

from .conftest import MODELS


@pytest.fixture
def room_window(window):
    window.controls.room_action.trigger()
    QApplication.processEvents()
    assert window.room_panel.shown()
    return window


def expected_room(w):
    """The room of the window's picture as the core makes it, seen by the window's
    observer."""
    p = w.controller.picture
    r = dc.room(p.state.view, p.drawing, list(p.models))
    return r, dc.render_room(r, w.room.observer, cull_back_faces=p.choices.cull)


def same_drawing(a, b) -> bool:
    return (np.array_equal(a.dots, b.dots) and np.array_equal(a.segments, b.segments)
            and np.array_equal(a.dot_vertices, b.dot_vertices)
            and np.array_equal(a.segment_edges, b.segment_edges))


def snapshot_of(d):
    return {k: np.array(getattr(d, k)) for k in ("dots", "segments", "dot_vertices",
                                                  "segment_edges", "segment_clipped")}


def assert_unchanged(d, snap):
    for k, v in snap.items():
        assert np.array_equal(getattr(d, k), v), k


def send_mouse(widget, kind, pos, buttons=Qt.MouseButton.NoButton,
               button=Qt.MouseButton.NoButton):
    """A mouse event straight to a viewport (QTest's mouseMove carries no buttons)."""
    ev = QMouseEvent(kind, QPointF(*pos), QPointF(widget.mapToGlobal(QPoint(*map(int, pos)))),
                     button, buttons, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(widget, ev)


# -- the toggle ---------------------------------------------------------------------------
@pytest.mark.slow
def test_the_toggle_shows_and_hides_the_room_and_is_remembered(qtbot, window):
    assert not window.room_panel.shown() and not window.room_view.isVisible()
    window.controls.room_action.trigger()
    assert window.room_panel.shown() and window.room_view.isVisible()
    assert window.controls.room_action.isChecked()
    assert prefs.get_bool("show_room") is True
    # the room view is a reasonable half of the window, beside the paper
    assert window.room_view.width() > 0.3 * window.centralWidget().width()
    again = MainWindow()
    qtbot.addWidget(again)
    assert again.room_panel.shown() and again.controls.room_action.isChecked()
    window.controls.room_action.trigger()
    assert not window.room_panel.shown() and not window.room_view.isVisible()
    assert prefs.get_bool("show_room") is False
    third = MainWindow()
    qtbot.addWidget(third)
    assert not third.room_panel.shown()


@pytest.mark.slow
def test_the_room_view_shows_the_cores_room_of_the_picture(room_window):
    w = room_window
    r, rd = expected_room(w)
    assert same_drawing(w.room_view.layer.drawing, rd.drawing)
    assert np.array_equal(w.room.room.strings, dc.default_strings(w.controller.drawing,
                                                                   w.controller.picture.models))
    # the book's cube: its four near corners, as in Figure 3.7(a)
    assert sorted(w.room.room.strings[:, 1].tolist()) == [0, 1, 2, 3]


@pytest.mark.slow
def test_both_views_update_on_rotate(room_window):
    w = room_window
    before = w.room_view.layer.drawing
    w.rotate_step(+1)
    assert w.paper.layer.drawing is w.controller.drawing
    r, rd = expected_room(w)
    after = w.room_view.layer.drawing
    assert same_drawing(after, rd.drawing)
    assert not np.array_equal(after.segments, before.segments)
    # the picture on the frame is the new drawing's
    pic = r.edges_of("picture")
    assert len(pic) == len(w.controller.drawing.segments)


@pytest.mark.slow
def test_both_views_update_on_add_and_precision(room_window):
    w = room_window
    assert w.controller.add(str(MODELS / "tetrahedron.durer"))
    assert same_drawing(w.room_view.layer.drawing, expected_room(w)[1].drawing)
    assert set(w.room.room.source_model.tolist()) >= {0, 1}
    assert w.controller.set_precision("float32")
    assert same_drawing(w.room_view.layer.drawing, expected_room(w)[1].drawing)


# -- hover ----------------------------------------------------------------------------------
@pytest.mark.slow
def test_hovering_a_dot_in_the_picture_shows_its_string_in_the_room(qtbot, room_window):
    w = room_window
    d, models = w.controller.drawing, list(w.controller.picture.models)
    i = 6
    v = int(d.dot_vertices[i])
    pos = w.paper.mapFromScene(QPointF(*d.dots[i]))
    qtbot.mouseMove(w.paper.viewport(), pos)
    assert w.room.hovered == ("vertex", 0, v)
    want = dc.strings_for(w.controller.state.view, d, models, vertex=(0, v))
    assert np.array_equal(w.room.strings, want)
    assert np.array_equal(w.room.strings[0, 1], models[0].vertices[v])
    overlay = dc.render_strings(want, w.room.observer)
    _, _, strings = w.room_view.layer.highlight
    assert np.array_equal(strings, overlay.segments)
    assert w.room_view.layer.hidden_parts == {"string"}       # the default strings give way
    dots, _, _ = w.paper.layer.highlight
    assert np.array_equal(dots, d.dots[[i]])                   # the dot is highlighted
    # and off the items: the default strings again
    qtbot.mouseMove(w.paper.viewport(), w.paper.mapFromScene(QPointF(-8.0, -8.0)))
    assert w.room.hovered is None and w.room.strings is None
    assert w.room_view.layer.hidden_parts == frozenset()
    assert len(w.room_view.layer.highlight[2]) == 0


@pytest.mark.slow
def test_hovering_a_clipped_segment_shows_where_its_strings_meet_the_volume(room_window):
    w = room_window
    w.controller.set_view(dc.View(-0.15, 0.15, -0.15, 0.15))
    d = w.controller.drawing
    j = int(np.flatnonzero(d.segment_clipped.any(axis=1))[0])
    w.paper.hover_at(QPointF(*(d.segments[j].mean(axis=0))))
    e = int(d.segment_edges[j])
    assert w.room.hovered == ("edge", 0, e)
    want = dc.strings_for(w.controller.state.view, d, list(w.controller.picture.models),
                          edge=(0, e))
    assert np.array_equal(w.room.strings, want)
    _, segs, _ = w.paper.layer.highlight
    assert np.array_equal(segs, d.segments[[j]])


def test_hover_in_either_view_names_the_same_vertex(qtbot, room_window):
    w = room_window
    assert w.controller.add(str(MODELS / "tetrahedron.durer"))
    d, rd = w.controller.drawing, w.room.drawing
    matched = 0
    for i in range(len(d.dots)):
        item = ("vertex", int(d.dot_sources[i]), int(d.dot_vertices[i]))
        if w.paper.layer.item_at(QPointF(*d.dots[i])) != ("dot", i):
            continue            # two models' dots on the same spot of the picture
        picture_text = w.paper.layer.tooltip_at(QPointF(*d.dots[i]))
        assert picture_text.startswith(w.controller.picture.names[item[1]] + ": vertex")
        rows = [r for r in w.room.room_rows(item)[0]
                if rd.dot_part[r] == dc.ROOM_PARTS.index("model")]
        assert len(rows) <= 1
        if not rows:
            continue
        view_pos = w.room_view.mapFromScene(QPointF(*rd.drawing.dots[rows[0]]))
        if w.room_view.item_at(QPointF(view_pos)) != ("dot", rows[0]):
            continue            # another vertex lies on the same pixel as the observer sees it
        assert w.room_view.tooltip_at(QPointF(view_pos)) == picture_text
        qtbot.mouseMove(w.room_view.viewport(), view_pos)
        assert w.room.hovered == item                # the room's hover shows its string too
        matched += 1
    assert matched >= 6


@pytest.mark.slow
def test_a_room_string_or_edge_names_the_pictures_item(room_window):
    w = room_window
    rd = w.room.drawing
    layer = w.paper.layer
    for row in w.room.drawing.segments_of("model")[:5]:
        kind, k, e = w.room.room_item("segment", int(row))
        assert kind == "edge" and e == int(rd.segment_source[row])
        assert w.room_view.layer._parts.text("segment", int(row)) == layer.edge_text(k, e)
    for row in w.room.drawing.segments_of("string"):
        kind, k, v = w.room.room_item("segment", int(row))
        assert (kind, v) == ("vertex", int(rd.segment_source[row]))
        assert w.room_view.layer._parts.text("segment", int(row)).startswith(f"vertex {v} ")
    for row in np.concatenate([w.room.drawing.segments_of(p) for p in ("wall", "frame")]):
        assert w.room.room_item("segment", int(row)) is None


# -- the observer ---------------------------------------------------------------------------
@pytest.mark.slow
def test_dragging_in_the_room_orbits_the_observer_and_changes_nothing_else(qtbot, room_window):
    w = room_window
    picture = w.controller.picture
    snap = snapshot_of(picture.drawing)
    state_before = (w.controller.state.moved.copy(), w.controller.state.rotation.matrix.copy())
    room_model = w.room.room.model
    o0 = w.room.observer
    vp = w.room_view.viewport()
    send_mouse(vp, QEvent.Type.MouseButtonPress, (100, 100), Qt.MouseButton.LeftButton,
               Qt.MouseButton.LeftButton)
    send_mouse(vp, QEvent.Type.MouseMove, (140, 110), Qt.MouseButton.LeftButton)
    send_mouse(vp, QEvent.Type.MouseButtonRelease, (140, 110), Qt.MouseButton.NoButton,
               Qt.MouseButton.LeftButton)
    o1 = w.room.observer
    assert o1 != o0
    assert o1 == o0.orbit(40 * 0.01, 10 * 0.01)
    assert (o1.distance, o1.target, o1.half_width) == (o0.distance, o0.target, o0.half_width)
    # the picture is the same object, bit for bit, and the room itself did not move
    assert w.controller.picture is picture
    assert_unchanged(picture.drawing, snap)
    assert np.array_equal(w.controller.state.moved, state_before[0])
    assert np.array_equal(w.controller.state.rotation.matrix, state_before[1])
    assert np.array_equal(w.room.room.model.vertices, room_model.vertices)
    assert same_drawing(w.room_view.layer.drawing, expected_room(w)[1].drawing)


@pytest.mark.slow
def test_the_wheel_zooms_and_reset_observer_returns_to_the_default(qtbot, room_window):
    w = room_window
    o0 = w.room.observer
    w.room_view.zoomed.emit(1.0)
    assert w.room.observer.distance < o0.distance
    w.room_panel.orbit(25, -12)
    assert w.room.observer != o0
    w.controls.reset_observer_action.trigger()
    assert w.room.observer == dc.Observer.default(w.room.room)
    assert same_drawing(w.room_view.layer.drawing, expected_room(w)[1].drawing)


@pytest.mark.slow
def test_rotating_keeps_the_observer_and_opening_resets_it(room_window):
    w = room_window
    w.room_panel.orbit(30, 0)
    o = w.room.observer
    w.rotate_step(+1)
    assert w.room.observer == o
    assert w.open_model(str(MODELS / "lute.durer"))
    assert w.room.observer == dc.Observer.default(w.room.room)


# -- moving (Inline Exercise 3.1) -----------------------------------------------------------
@pytest.mark.slow
def test_an_arrow_key_in_the_room_moves_every_model_by_one_step(qtbot, room_window):
    w = room_window
    loaded = w.controller.state.loaded
    step = dc.move_step([loaded])
    w.room_view.setFocus()
    qtbot.keyClick(w.room_view, Qt.Key.Key_Right)
    assert np.array_equal(w.controller.state.moved, [-step, 0.0, 0.0])
    # the pose comes from the loaded model: the cube, not moved before, by exactly the step
    shown = w.controller.picture.models[0]
    assert np.array_equal(shown.vertices, loaded.translated((-step, 0.0, 0.0)).vertices)
    qtbot.keyClick(w.room_view, Qt.Key.Key_Up, Qt.KeyboardModifier.ShiftModifier)
    fine = dc.move_step([loaded], fine=True)
    assert np.array_equal(w.controller.state.moved, [-step, fine, 0.0])
    qtbot.keyClick(w.room_view, Qt.Key.Key_PageUp)
    assert np.array_equal(w.controller.state.moved, [-step, fine, step])
    assert w.status.placement.text() == "moved by keys " + format_offset(w.controller.state.moved)
    # both views show the moved scene
    assert same_drawing(w.room_view.layer.drawing, expected_room(w)[1].drawing)
    assert w.controls.reset_position_action.isEnabled()


@pytest.mark.slow
def test_moves_translate_a_turned_scene_of_several_models(room_window):
    w = room_window
    c = w.controller
    assert c.add(str(MODELS / "tetrahedron.durer"))
    c.rotate(+1, 7)
    before = [m.vertices.copy() for m in c.picture.models]
    step = dc.move_step([e.model for e in c.state.entries()])
    assert w.room_panel.move_models(2, -1)
    for b, m in zip(before, c.picture.models, strict=True):
        # a translation of the turned scene, whatever its pose (to rounding)
        np.testing.assert_allclose(m.vertices - b, np.tile([0.0, 0.0, -step], (len(b), 1)),
                                   rtol=0, atol=1e-12)


@pytest.mark.slow
def test_reset_position_restores_the_drawing_bit_for_bit(qtbot, room_window):
    w = room_window
    w.rotate_step(+1)
    snap = snapshot_of(w.controller.drawing)
    assert not w.controls.reset_position_action.isEnabled()
    for axis, sign in ((0, +1), (0, +1), (1, -1), (2, +1)):
        assert w.room_panel.move_models(axis, sign)
    assert not np.array_equal(w.controller.drawing.dots, snap["dots"])
    w.controls.reset_position_action.trigger()
    assert not w.controller.state.moved.any()
    assert "keys: " not in w.status.placement.text()
    assert_unchanged(w.controller.drawing, snap)
    assert not w.controls.reset_position_action.isEnabled()


@pytest.mark.slow
def test_the_status_bar_says_when_every_or_no_vertex_gets_a_mark(qtbot, window):
    c, text = window.controller, window.status.counts.text
    assert dc.mark_count(c.drawing, c.picture.models).every
    # only while the room is shown, where the models are moved (else it is noise)
    assert statusbar.MARKED_EVERY not in text()
    window.controller.set_option("room", True)
    assert statusbar.MARKED_EVERY in text()
    n = 0
    while dc.mark_count(c.drawing, c.picture.models).every:
        assert c.move(0, -1)
        n += 1
    assert n > 1
    assert statusbar.MARKED_EVERY not in text() and statusbar.MARKED_NONE not in text()
    # a long edge across the view whose ends are both outside it: no vertex is marked
    w = MainWindow.from_model(dc.Model([(-3.0, 0.1, 1.5), (3.0, 0.1, 1.5)], [(0, 1)]))
    qtbot.addWidget(w)
    w.controller.set_option("room", True)
    d = w.controller.drawing
    assert len(d.segments) == 1 and dc.mark_count(d, w.controller.picture.models).none
    assert statusbar.MARKED_NONE in w.status.counts.text()


# -- the command line ---------------------------------------------------------------------------
@pytest.mark.parametrize("args", [["--room"], ["--room", "--export-json", "-"]])
def test_room_without_a_snapshot_is_a_usage_error(capsys, args):
    assert cli.main(args) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--room needs --snapshot" in err


@pytest.mark.slow
def test_room_snapshot_shows_the_room_beside_the_picture(qtbot, tmp_path):
    out = tmp_path / "room.png"
    assert cli.main(["--room", "--snapshot", str(out)]) == 0
    img = QImage(str(out))
    assert (img.width(), img.height()) == (1200, 900)
    # the frame's red (the picture square's colour) on the right half: the room is there
    red = style.SQUARE.rgb()
    right = sum(img.pixel(x, y) == red for x in range(620, 1200, 2) for y in range(60, 880, 2))
    assert right > 20


@pytest.mark.slow
def test_a_highlight_from_the_room_goes_when_the_room_moves_away_from_the_mouse(qtbot, room_window):
    # a user rested the mouse on a string, rolled the wheel (the string slid away) and
    # moved on: the orange highlight stayed for the rest of the session
    w = room_window
    rd = w.room.drawing
    rows = np.flatnonzero(rd.dot_part == dc.ROOM_PARTS.index("model"))
    pos = w.room_view.mapFromScene(QPointF(*rd.drawing.dots[rows[0]]))
    qtbot.mouseMove(w.room_view.viewport(), pos)
    assert w.room.hovered is not None
    # the mouse leaves the room (onto the paper) without a leave event reaching it
    QCursor.setPos(w.paper.viewport().mapToGlobal(QPoint(5, 5)))
    w.room_panel.zoom_observer(3)                   # the room is drawn again under the mouse
    assert w.room.hovered is None


@pytest.mark.slow
def test_moves_out_and_back_come_to_exactly_nothing(room_window):
    c = room_window.controller
    before = c.drawing
    for sign in (-1, -1, -1, +1, +1, +1):
        assert c.move(0, sign)
    assert not c.state.moved.any()
    assert np.array_equal(c.drawing.segments, before.segments)


class _Paints(QObject):
    """Counts the paint events of the widgets it filters."""

    def __init__(self):
        super().__init__()
        self.count = {}

    def eventFilter(self, obj, event):
        if event.type() == QEvent.Type.Paint:
            self.count[obj] = self.count.get(obj, 0) + 1
        return False


def _paints_once_a_click(w):
    w.show()
    for _ in range(3):
        QApplication.processEvents()
    seen = _Paints()
    room, paper = w.room_view.viewport(), w.paper.viewport()
    for v in (room, paper):
        v.installEventFilter(seen)
    for _ in range(2):
        seen.count.clear()
        assert w.rotate_step(+1)
        for _ in range(5):
            QApplication.processEvents()
        assert seen.count.get(paper) == 1 and seen.count.get(room) == 1


def test_a_new_picture_paints_the_room_view_once(room_window):
    # the layer's changed items have the scene repaint the room view with the paper;
    # the view's own update() besides painted it a second time after every click
    _paints_once_a_click(room_window)


def test_a_picture_from_the_worker_paints_each_view_once(room_window, monkeypatch):
    # the viewports were enabled again before the adoption: the window's repaint went
    # first and the room scene's changes, queued behind it, painted the room again
    from app.components import controller
    monkeypatch.setattr(controller, "SLOW_EDGES", 0)        # every render on the worker
    _paints_once_a_click(room_window)


@pytest.mark.parametrize("shuffled", [False, True])
def test_the_layer_runs_the_parts_as_a_stable_sort_by_part_does(qapp, shuffled):
    # a room's segments come sorted by part and are drawn as they are; any other
    # order is sorted (its int8 radix sort: the order of a stable sort of the parts)
    from PySide6.QtWidgets import QGraphicsScene

    from app.layers import ArrayLayer, Parts
    rng = np.random.default_rng(1)
    part = np.sort(rng.integers(0, len(dc.ROOM_PARTS), 300))
    if shuffled:
        part = rng.permutation(part)
    segs = rng.uniform(0, 100, (300, 2, 2))
    dpart = rng.integers(0, len(dc.ROOM_PARTS), 50)
    d = dc.Drawing(rng.uniform(0, 100, (50, 2)), np.arange(50), segs, np.arange(300),
                   np.zeros((300, 2), bool), 100.0)
    layer = ArrayLayer(QGraphicsScene())
    layer.set_drawing(d, [], parts=Parts(part, dpart, np.ones(50, bool), np.ones(300, bool),
                                         np.ones(50, bool), lambda kind, row: None))
    order = np.argsort(part, kind="stable")
    assert layer._lines.tobytes() == segs[order].tobytes()
    assert layer._segment_bounds.tolist() == np.searchsorted(
        part[order], np.arange(len(dc.ROOM_PARTS) + 1)).tolist()
    assert layer._points.tobytes() == d.dots[np.argsort(dpart, kind="stable")].tobytes()


def test_a_click_right_after_a_worker_click_keeps_the_old_frame_while_it_renders(
        window, monkeypatch):
    # the first job's "enable them again" came on the next turn of the event loop,
    # inside the second job's wait, and painted the old frame mid-render (every
    # click twice at 1e6 when clicks follow each other)
    import time

    from app.components import controller
    monkeypatch.setattr(controller, "SLOW_EDGES", 0)        # every render on the worker
    real = dc.render
    monkeypatch.setattr(dc, "render", lambda *a, **k: time.sleep(0.3) or real(*a, **k))
    w = window
    w.show()
    for _ in range(3):
        QApplication.processEvents()
    seen = _Paints()
    paper = w.paper.viewport()
    paper.installEventFilter(seen)
    assert w.rotate_step(+1)
    paper.repaint()                     # as bench_window's click: no event loop between
    seen.count.clear()
    assert w.rotate_step(+1)
    assert seen.count.get(paper, 0) == 0
    paper.repaint()
    assert seen.count.get(paper) == 1
