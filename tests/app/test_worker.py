"""Long work off the GUI thread (app/worker.py): the window stays alive, a progress
dialog comes after 0.3 s with a Cancel that works, and a cancelled or failed job
changes nothing."""

import threading
import time

import numpy as np
import pytest
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QPushButton

import durer_core as dc
from app import worker
from app.components.controller import Busy
from app.window import MainWindow


@pytest.fixture
def win(qtbot):
    w = MainWindow.from_model(dc.cube())
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    yield w
    w.player.stop()


def slow_job(seconds: float, log: list):
    """A job that reports progress for `seconds` unless told to stop."""
    def job(progress):
        log.append(threading.current_thread().name)
        steps = 100
        for i in range(steps + 1):
            if progress is not None and progress(i, steps) is False:
                raise dc.Cancelled("stopped")
            time.sleep(seconds / steps)
        return "done"
    return job


@pytest.mark.slow
def test_a_job_runs_on_a_worker_while_the_window_keeps_ticking(win):
    ticks, log = [], []
    timer = QTimer()
    timer.timeout.connect(lambda: ticks.append(1))
    timer.start(20)

    def job(progress):
        # until the GUI has ticked ten times (only a running event loop ticks), not
        # for a fixed 0.5 s: 25 ticks were due in it, and a loaded machine gave 8
        log.append(threading.current_thread().name)
        deadline = time.monotonic() + 60
        while len(ticks) < 10 and time.monotonic() < deadline:
            time.sleep(0.01)
        return "done"
    assert win.runner(job, "Working") == "done"
    timer.stop()
    assert log and log[0].startswith("durer-job")          # not the GUI thread
    assert len(ticks) >= 10                                 # the event loop ran meanwhile
    assert not win.runner.running


@pytest.mark.slow
def test_the_progress_dialog_comes_after_a_while_and_cancel_stops_the_job(win):
    seen = {}

    def press_cancel():
        d = win.runner.dialog
        seen["visible"], seen["value"], seen["max"] = d.isVisible(), d.value(), d.maximum()
        d.findChild(QPushButton).click()                   # as the user does
    QTimer.singleShot(700, press_cancel)
    with pytest.raises(dc.Cancelled):
        win.runner(slow_job(5.0, []), "Working")
    assert seen["visible"] and seen["max"] == 1000 and 0 < seen["value"] < 1000
    assert not win.runner.running


def test_a_quick_job_shows_no_dialog(win):
    assert win.runner(lambda progress: 42, "Quick") == 42
    assert not win.runner.dialog.isVisible()


@pytest.mark.slow
def test_a_second_job_while_one_runs_is_refused_not_queued(win):
    refused = []
    QTimer.singleShot(100, lambda: refused.append(
        pytest.raises(Busy, win.runner, lambda p: 1, "Second")))
    assert win.runner(slow_job(0.4, []), "First") == "done"
    assert len(refused) == 1


@pytest.mark.slow
def test_a_cancelled_exact_render_changes_nothing(win, monkeypatch):
    rng = np.random.default_rng(0)
    e = rng.integers(0, 2000, (40_000, 2))
    m = dc.Model(rng.uniform(-1, 1, (2000, 3)) + [0, 0, 4], e[e[:, 0] != e[:, 1]])
    assert win.controller.show_model(m)
    before = win.current_drawing()
    monkeypatch.setattr(worker, "SHOW_AFTER_MS", 0)
    QTimer.singleShot(300, lambda: win.runner.dialog.findChild(QPushButton).click())
    assert not win.controls.set_option("precision", "exact")
    assert win.current_drawing() is before
    assert win.controller.choices.precision == "float64"
    assert "cancelled: nothing changed" in win.statusBar().currentMessage()


def test_play_skips_a_tick_while_a_job_runs(win, monkeypatch):
    monkeypatch.setattr(type(win.runner), "running", property(lambda self: True))
    before = win.current_drawing()
    win._tick()
    assert win.current_drawing() is before


def test_open_reads_the_file_on_the_worker_and_a_cancel_keeps_the_old_model(win, tmp_path,
                                                                           monkeypatch):
    path = tmp_path / "m.durer"
    dc.save_model(dc.cube().translated([0, 0, 1]), str(path))
    threads = []
    real = dc.load_model_with_notes

    def spying(p, progress=None):
        threads.append(threading.current_thread().name)
        return real(p, progress)
    monkeypatch.setattr(dc, "load_model_with_notes", spying)
    assert win.open_model(str(path))
    assert threads[-1].startswith("durer-job")
    # a load the user cancels leaves the model on screen as it was
    before = win.current_drawing()

    def cancelled(p, progress=None):
        raise dc.Cancelled("stopped")
    monkeypatch.setattr(dc, "load_model_with_notes", cancelled)
    assert not win.open_model(str(path))
    assert win.current_drawing() is before
    assert "Open cancelled: nothing changed" in win.statusBar().currentMessage()


def _busy_model():
    rng = np.random.default_rng(0)
    e = rng.integers(0, 2000, (40_000, 2))
    return dc.Model(rng.uniform(-1, 1, (2000, 3)) + [0, 0, 4], e[e[:, 0] != e[:, 1]])


@pytest.mark.slow
def test_a_quick_change_made_during_a_slow_render_is_not_undone_by_it(win):
    assert win.controller.show_model(_busy_model())
    # while the exact render runs, the user picks float32 (a quick render, no worker)
    QTimer.singleShot(150, lambda: win.controls.set_option("precision", "float32"))
    assert not win.controls.set_option("precision", "exact")
    assert win.controller.choices.precision == "float32"
    assert win.controls.precision_actions["float32"].isChecked()
    assert "A later change came first" in win.statusBar().currentMessage()


@pytest.mark.slow
def test_closing_the_window_stops_its_job(win, monkeypatch):
    assert win.controller.show_model(_busy_model())
    futures = []
    submit = win.runner._pool.submit
    monkeypatch.setattr(win.runner._pool, "submit",
                        lambda *a: futures.append(submit(*a)) or futures[-1])
    QTimer.singleShot(150, win.close)
    assert not win.controls.set_option("precision", "exact")
    # the job stopped at a progress report, not at its end: how soon (3 s at most, the
    # whole render takes about 6) is bench/bench_cancel.py's; a bound here raced a
    # loaded machine
    assert len(futures) == 1 and isinstance(futures[0].exception(), dc.Cancelled)
    assert not win.runner.running


@pytest.mark.slow
def test_a_stage_of_its_own_says_so_and_counts_afresh(win, qtbot, monkeypatch):
    """The halo plan after a render (issue 27): the dialog does not sit at 100 %."""
    monkeypatch.setattr(worker, "SHOW_AFTER_MS", 0)
    seen = {}

    def job(progress):
        progress(10, 10)                       # the render, done
        time.sleep(0.3)
        progress.stage("Making the halo plan…")
        time.sleep(0.3)                        # the dialog polls meanwhile
        d = win.runner.dialog
        seen["label"], seen["max"] = d.labelText(), d.maximum()
        return "ok"
    assert win.runner(job, "Rendering…") == "ok"
    assert seen == {"label": "Making the halo plan…", "max": 0}


def test_a_haloed_render_on_the_runner_makes_its_plan_as_a_stage(win, monkeypatch):
    from app.components import controller as controller_module
    from app.components import rendering
    monkeypatch.setattr(controller_module, "SLOW_EDGES", 0)
    stages = []
    real = win.runner.__call__

    def watching(job, title="Working…"):
        def wrapped(progress):
            stage = progress.stage
            progress.stage = lambda text: (stages.append(text), stage(text))
            return job(progress)
        return real(wrapped, title)
    monkeypatch.setattr(worker.QtRunner, "__call__",
                        lambda self, job, title="": watching(job, title))
    assert win.controller.set_option("halo", True)
    assert stages == [rendering.HALO_STAGE]
