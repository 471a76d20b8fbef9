"""Issue 23, item 1: showing the room is the controller's choice, and the room's
pictures are made with the render (on the worker for big scenes), their cost in the
render's time."""

import threading
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import durer_core as dc
from app.components import controller as ctl
from app.components.controller import Controller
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


@pytest.mark.slow
def test_the_room_is_made_on_the_worker_for_a_big_scene(qtbot, monkeypatch):
    monkeypatch.setattr(ctl, "SLOW_EDGES", 0)          # every scene counts as big
    threads = []
    real = dc.render_room
    monkeypatch.setattr(dc, "render_room", lambda *a, **k: threads.append(
        threading.current_thread()) or real(*a, **k))
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    w.controller.set_option("room", True)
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
    w.controller.set_option("room", True)
    first = w.room.observer
    w.room_panel.orbit(40, -10)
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


# -- a reduced room past ROOM_EDGES --------------------------------------------------------
def grid(n: int, z: float = 3.0) -> dc.Model:
    """An n x n grid of flat triangulated squares at depth z: its feature edges are
    its boundary, the diagonals and inner lines are not."""
    xs = np.linspace(-1, 1, n + 1)
    v = np.array([(x, y, z) for y in xs for x in xs])
    idx = np.arange((n + 1) ** 2).reshape(n + 1, n + 1)
    faces = []
    for i in range(n):
        for j in range(n):
            a, b, c, d = idx[i, j], idx[i, j + 1], idx[i + 1, j + 1], idx[i + 1, j]
            faces += [(a, b, c), (a, c, d)]
    edges = sorted({tuple(sorted((f[k], f[(k + 1) % 3]))) for f in faces for k in range(3)})
    return dc.Model(v, edges, faces, name="grid")


def reduced_controller(monkeypatch, limit=60, n=10):
    from app.components import rendering
    monkeypatch.setattr(rendering, "ROOM_EDGES", limit)
    c = Controller(grid(n))
    c.set_option("room", True)
    return c


def test_a_big_scene_has_a_reduced_room_that_says_so(monkeypatch):
    c = reduced_controller(monkeypatch)
    r = c.picture.room
    total = len(c.picture.models[0].edges)
    assert r.reduction is not None and r.reduction.kept == 60
    assert f"room: 60 of {total:,} edges" in c.picture.message
    room = r.room
    assert (room.part == dc.ROOM_PARTS.index("model")).sum() == 60
    # the boundary (the grid's feature edges) is all there: the shape still reads
    boundary = dc.feature_edge_indices(c.state.loaded, 1.0)
    assert len(boundary) == 40 and set(boundary) <= set(r.reduction.edges[0].tolist())


def test_a_reduced_room_names_true_vertices_edges_and_picture_rows(monkeypatch):
    c = reduced_controller(monkeypatch)
    r, shown, d = c.picture.room, c.picture.models[0], c.drawing
    rd, room = r.drawing, r.room
    model, picture = dc.ROOM_PARTS.index("model"), dc.ROOM_PARTS.index("picture")
    rows = np.flatnonzero(rd.segment_part == model)
    assert len(rows)
    for row in rows:
        ends = room.model.vertices[room.model.edges[rd.drawing.segment_edges[row]]]
        true = shown.vertices[shown.edges[rd.segment_source[row]]]
        assert np.array_equal(ends, true)
    rows = np.flatnonzero(rd.dot_part == model)
    for row in rows:
        assert np.array_equal(room.model.vertices[rd.drawing.dot_vertices[row]],
                              shown.vertices[rd.dot_source[row]])
    rows = np.flatnonzero(rd.segment_part == picture)
    assert len(rows)
    for row in rows:
        ends = room.model.vertices[room.model.edges[rd.drawing.segment_edges[row]]]
        assert np.allclose(ends, dc.picture_to_plane(dc.View(), d.segments[rd.segment_source[row]]))


def test_hovering_the_reduced_room_says_what_the_picture_says(qtbot, monkeypatch):
    from app.components import rendering
    monkeypatch.setattr(rendering, "ROOM_EDGES", 60)
    w = MainWindow.from_model(grid(10))
    qtbot.addWidget(w)
    w.controller.set_option("room", True)
    rd = w.room.drawing
    model = dc.ROOM_PARTS.index("model")
    row = int(np.flatnonzero(rd.segment_part == model)[-1])
    item = w.room.room_item("segment", row)
    assert item == ("edge", 0, int(rd.segment_source[row]))
    assert w.room_panel._room_text("segment", row) == w.paper.layer.edge_text(0, item[2])
    w.room_panel.orbit(30, 5)                                   # a new picture of the same room
    assert w.room.drawing.segment_source.max() < len(w.controller.picture.models[0].edges)
    assert (w.room.drawing.segment_part == model).sum() <= 60


def test_past_the_limit_the_room_keeps_its_budget_of_edges(monkeypatch):
    # the threshold and what a reduced room keeps are apart: a scene just past
    # ROOM_EDGES keeps ROOM_KEPT of its edges (2.5 times fewer, by default, than the
    # threshold), one at ROOM_EDGES is drawn whole
    from app.components import rendering
    monkeypatch.setattr(rendering, "ROOM_KEPT", 30)
    c = reduced_controller(monkeypatch, limit=60)
    total = len(c.picture.models[0].edges)
    assert c.picture.room.reduction.kept == 30
    assert (c.picture.room.room.part == dc.ROOM_PARTS.index("model")).sum() == 30
    assert f"room: 30 of {total:,} edges" in c.picture.message
    c = reduced_controller(monkeypatch, limit=total)
    assert c.picture.room.reduction is None


def test_a_scene_past_50000_edges_shows_a_room_of_15000():
    # the default constants: the room of the 60,000-edge grid keeps 15,000 of its
    # edges, and says so; the 50,000-edge one is drawn whole, as before
    from ..scenes import generate
    c = Controller(generate.grid(60_000))
    c.set_option("room", True)
    total = len(c.picture.models[0].edges)
    assert total > 50_000 and c.picture.room.reduction.kept == 15_000
    assert f"room: 15,000 of {total:,} edges" in c.picture.message
    c = Controller(generate.grid(48_000))
    c.set_option("room", True)
    assert len(c.picture.models[0].edges) <= 50_000 and c.picture.room.reduction is None


def test_below_the_limit_the_room_is_not_reduced(monkeypatch):
    c = reduced_controller(monkeypatch, limit=10_000)
    assert c.picture.room.reduction is None and "room:" not in c.picture.message


def test_a_reduced_room_is_rendered_through_the_runner(monkeypatch):
    from app.components import rendering
    monkeypatch.setattr(rendering, "ROOM_EDGES", 60)
    c = Controller(grid(10))
    titles = []
    c.runner = lambda job, title: titles.append(title) or job(None)
    c.rotate(+1)
    assert titles == []                       # the picture alone: quick, in place
    c.set_option("room", True)
    c.rotate(+1)
    assert titles == ["Rendering in float64…"] * 2


def gathered(index, where):
    """kept_rows as the reduction found them before: every row gathered and tested."""
    at = where.take(index)
    ok = np.flatnonzero(at >= 0)
    return ok, at.take(ok)


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 40), st.lists(st.integers(0, 39), max_size=80), st.data())
def test_the_kept_rows_are_the_rows_gathered_and_tested(n, rows, data):
    # sorted rows (a render's, with an edge's several pieces) and unsorted ones alike
    from app.components.rendering import kept_rows
    index = np.array([r % n for r in rows], np.int64)
    if data.draw(st.booleans()):
        index = np.sort(index)
    kept = np.array(sorted(data.draw(st.sets(st.integers(0, n - 1)))), np.int64)
    where = np.full(n, -1, np.int64)
    where[kept] = np.arange(len(kept))
    got, want = kept_rows(index, where, kept), gathered(index, where)
    assert got[0].tolist() == want[0].tolist() and got[1].tolist() == want[1].tolist()


def test_a_reduced_room_of_two_models_keeps_the_rows_a_gather_keeps(monkeypatch):
    from app.components import rendering
    c = reduced_controller(monkeypatch, limit=100, n=8)
    c.add_model(grid(6, z=4.0))
    r = c.picture.room.reduction
    d = c.drawing
    assert r is not None and len(c.picture.models) == 2
    rows = []
    for sources, index, maps, size in ((d.dot_sources, d.dot_vertices, r.vertices,
                                        lambda m: len(m.vertices)),
                                       (d.segment_sources, d.segment_edges, r.edges,
                                        lambda m: len(m.edges))):
        out = []
        for k, (kept, m) in enumerate(zip(maps, c.picture.models, strict=True)):
            where = np.full(size(m), -1, np.int64)
            where[kept] = np.arange(len(kept))
            mine = np.flatnonzero(sources == k)
            ok, _ = gathered(index.take(mine), where)
            out.append(mine.take(ok))
        rows.append(np.concatenate(out))
    assert r.dot_rows.tolist() == rows[0].tolist()
    assert r.segment_rows.tolist() == rows[1].tolist()
    assert rendering._blocks(d.segment_sources, 2) is not None     # the slices' path
