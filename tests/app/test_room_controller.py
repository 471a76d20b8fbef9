"""Issue 23, item 1: showing the room is the controller's choice, and the room's
pictures are made with the render (on the worker for big scenes), their cost in the
render's time."""

import threading
import time

import numpy as np

import durer_core as dc
from app import controller as ctl
from app.controller import Controller
from app.window import MainWindow


def test_the_room_is_a_choice_and_its_pictures_come_with_the_render():
    c = Controller()
    assert c.picture.room is None
    assert c.set_option("room", True) and c.options["room"]
    r = c.picture.room
    want = dc.room(dc.View(), c.drawing, list(c.picture.models))
    assert np.array_equal(r.room.model.edges, want.model.edges)
    seen = dc.render_room(want, dc.Observer.default(want))
    assert np.array_equal(r.drawing.drawing.segments, seen.drawing.segments)
    assert c.set_option("room", False) and c.picture.room is None


def test_the_room_is_made_on_the_worker_for_a_big_scene(qtbot, monkeypatch):
    monkeypatch.setattr(ctl, "SLOW_EDGES", 0)          # every scene counts as big
    threads = []
    real = dc.render_room
    monkeypatch.setattr(dc, "render_room", lambda *a, **k: threads.append(
        threading.current_thread()) or real(*a, **k))
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    w.set_room_shown(True)
    assert not w.room_view.isHidden() and w.room.drawing is w.controller.picture.room.drawing
    w.rotate_step(+1)
    assert len(threads) == 2
    assert all(t is not threading.main_thread() for t in threads)


def test_the_rooms_cost_is_in_the_render_time(monkeypatch):
    c = Controller()
    real = dc.render_room

    def slow(*a, **k):
        time.sleep(0.2)
        return real(*a, **k)
    monkeypatch.setattr(dc, "render_room", slow)
    c.set_option("room", True)
    assert c.picture.render_s >= 0.2


def test_the_observer_stays_where_the_user_put_it_until_the_scene_changes(qtbot, tmp_path):
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    w.set_room_shown(True)
    first = w.room.observer
    w.orbit(40, -10)
    moved = w.room.observer
    assert moved != first
    w.rotate_step(+1)
    assert w.controller.picture.room.observer == moved and w.room.observer == moved
    w.controller.show_model(dc.cube())                  # another scene: the default pose
    assert w.room.observer == dc.Observer.default(w.controller.picture.room.room)


def test_a_room_toggle_keeps_the_pictures_drawing_and_its_halo_plan():
    c = Controller()
    c.add_model(dc.cube().translated((0, 0, 3)))
    c.set_option("halo", True)
    d, halo = c.drawing, c.picture.halo
    c.set_option("room", True)
    assert c.drawing is d and c.picture.halo is halo
