"""Issue 23, item 3: which renders go to the worker is decided by the work they ask
(rendering.work), not by the edge count alone: the room, halos, hidden lines, the
graph-paper method and exact precision each count, so that a click that would block
the GUI thread for long runs on the worker behind its progress dialog."""

import threading

import pytest

import durer_core as dc
from app.components import controller as ctl
from app.components import rendering
from app.components.controller import Controller
from app.components.options import Choices
from app.components.viewstate import ViewState
from app.window import MainWindow

from ..scenes import generate

# seconds each (make test-fast leaves them out; make test and CI run them)
pytestmark = pytest.mark.slow


def state_of(model: dc.Model) -> ViewState:
    s = ViewState(loaded=model)
    s.place(False)
    return s


def test_the_work_of_a_plain_render_is_its_edge_count():
    s = state_of(dc.cube())
    assert rendering.work(s, Choices()) == 12
    assert rendering.work(s, Choices(cull=True, features=True, dots=False)) == 12


@pytest.mark.parametrize("choice, extra", [
    ({"halo": True}, rendering.HALO_WORK * 12),
    ({"hidden_lines": "dashed"}, rendering.HIDDEN_WORK * 12),
    ({"hidden_lines": "removed"}, rendering.HIDDEN_WORK * 12),
    ({"room": True}, rendering.ROOM_WORK * 2 * 12),
    ({"squares": True}, rendering.SQUARES_WORK * 6),
])
def test_each_costly_row_adds_its_work(choice, extra):
    assert rendering.work(state_of(dc.cube()), Choices(**choice)) == 12 + extra


def test_the_rooms_work_stops_growing_at_its_reduction():
    big = dc.Model([(0, 0, 3), (1, 0, 3)], [(0, 1)], name="segment")
    s = state_of(big)
    small = rendering.work(s, Choices(room=True)) - rendering.work(s, Choices())
    assert small == rendering.ROOM_WORK * 2
    # a scene past ROOM_EDGES: the room draws ROOM_EDGES of them, whatever the size
    s.edge_count = lambda: 10 * rendering.ROOM_EDGES
    extra = rendering.work(s, Choices(room=True)) - rendering.work(s, Choices())
    assert extra == rendering.ROOM_WORK * 2 * rendering.ROOM_EDGES


def test_exact_precision_is_always_big():
    assert rendering.work(state_of(dc.cube()), Choices(precision="exact")) == float("inf")


@pytest.mark.parametrize("choice", [{"halo": True}, {"hidden_lines": "dashed"},
                                    {"room": True}])
def test_a_costly_row_sends_a_scene_the_edge_count_keeps_in_place_to_the_runner(
        monkeypatch, choice):
    c = Controller()
    # the cube's 12 edges are "few", its work with any costly row is not
    monkeypatch.setattr(ctl, "SLOW_EDGES", 100)
    titles = []
    c.runner = lambda job, title: titles.append(title) or job(None)
    assert c.rotate(+1) and titles == []               # plain: quick, in place
    key, value = next(iter(choice.items()))
    assert c.set_option(key, value)
    assert titles == ["Rendering in float64…"]
    assert c.rotate(+1) and len(titles) == 2


def test_a_haloed_click_on_a_mid_sized_scene_runs_on_the_worker(qtbot, monkeypatch):
    """20,000 edges: below SLOW_EDGES, so the plain click stays on the GUI thread, but
    its halo plan costs ten plain renders: the worker makes it."""
    m = generate.grid(20_000)
    assert len(m.edges) < ctl.SLOW_EDGES
    threads = []
    real = dc.Halo
    monkeypatch.setattr(dc, "Halo", lambda *a, **k: threads.append(
        threading.current_thread()) or real(*a, **k))
    renders = []
    real_render = dc.render
    monkeypatch.setattr(dc, "render", lambda *a, **k: renders.append(
        threading.current_thread()) or real_render(*a, **k))
    w = MainWindow.from_model(m)
    qtbot.addWidget(w)
    w.rotate_step(+1)
    assert renders[-1] is threading.main_thread()      # plain: in place
    w.controller.set_option("halo", True)
    w.rotate_step(+1)
    assert threads and all(t is not threading.main_thread() for t in threads)
    assert renders[-1] is not threading.main_thread()


def test_a_paint_only_option_changed_while_a_render_runs_is_kept(monkeypatch):
    """The progress dialog is not modal (issue 23, item 4): Show dots can be toggled
    while the worker renders, and adopting the render does not put it back."""
    c = Controller()
    monkeypatch.setattr(ctl, "SLOW_EDGES", 0)

    def runner(job, title):
        c.set_option("dots", False)         # the user, meanwhile, in the View menu
        c.set_style("light")
        return job(None)
    c.runner = runner
    assert c.rotate(+1)
    assert c.options["dots"] is False and c.style == "light"
    assert c.picture.choices.dots is False and c.state.rotation.total("xy") == 0.05


@pytest.mark.qt_log_ignore("This plugin does not support (raise|grabbing)")
def test_the_progress_dialog_is_not_modal_and_waits_for_an_open_menu(qtbot, monkeypatch):
    import time

    from PySide6.QtCore import QPoint, Qt, QTimer
    from PySide6.QtWidgets import QMenu

    from app import worker
    monkeypatch.setattr(worker, "SHOW_AFTER_MS", 0)
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    w.show()
    menu = next(m for m in w.findChildren(QMenu) if m.title().replace("&", "") == "Help")
    seen = {}

    def until(condition, timeout=10.0) -> bool:
        end = time.monotonic() + timeout
        while time.monotonic() < end and not condition():
            time.sleep(0.02)
        return condition()

    def job(progress):
        until(menu.isVisible)
        time.sleep(0.3)                             # six polls of the dialog
        seen["open"] = (menu.isVisible(), w.runner.dialog.isVisible())
        seen["closed"] = until(lambda: not menu.isVisible())
        seen["shown"] = until(w.runner.dialog.isVisible)
        return "done"
    QTimer.singleShot(0, lambda: menu.popup(w.mapToGlobal(QPoint(10, 10))))
    QTimer.singleShot(1500, menu.close)
    assert w.runner(job, "Working") == "done"
    assert w.runner.dialog.windowModality() == Qt.WindowModality.NonModal
    assert seen["open"] == (True, False)        # the menu open: no dialog over it yet
    assert seen["closed"] and seen["shown"]     # then it shows


def test_while_the_worker_renders_the_room_view_keeps_its_old_frame(qtbot, monkeypatch):
    """As the paper does: at 1e6 edges the reduced room was painted again in the
    worker's event loop, twice a click (0.6 s of GUI thread)."""
    monkeypatch.setattr(ctl, "SLOW_EDGES", 0)
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    w.controller.set_option("room", True)
    seen = []
    real = rendering.render

    def watching(*a, **k):
        seen.append((w.paper.viewport().updatesEnabled(),
                     w.room_view.viewport().updatesEnabled()))
        return real(*a, **k)
    monkeypatch.setattr(ctl, "render", watching)
    w.rotate_step(+1)
    assert seen == [(False, False)]
    assert w.paper.viewport().updatesEnabled() and w.room_view.viewport().updatesEnabled()
