"""Timing: render and draw times in the status bar, the busy cursor, Play that cannot keep up."""

import pytest
from PySide6.QtCore import Qt

from app import statusbar

from .conftest import make_window as make


# -- timing, busy cursor, Play that cannot keep up -----------------------------------
def test_status_tells_render_and_draw_time(qtbot):
    w = make(qtbot)
    assert " · draw " in w.status.timing.text()
    assert w.status.timing.text().startswith("float64: render ")


@pytest.mark.slow
@pytest.mark.parametrize("precision", ["float32", "exact", "float64"])
def test_the_timing_field_names_the_precision_in_use(qtbot, precision):
    w = make(qtbot)
    w.controls.set_option("precision", "exact" if precision == "float64" else "float64")
    assert w.controls.set_option("precision", precision)
    text = w.status.timing.text()
    assert text.startswith(f"{precision}: render ") and " · draw " in text
    w.paper.painted.emit(0.01)                     # the repaint's update keeps the name
    text = w.status.timing.text()
    assert text.startswith(f"{precision}: render ") and " · draw " in text


@pytest.mark.slow
def test_play_stops_with_a_message_when_a_frame_is_too_slow(qtbot, monkeypatch):
    monkeypatch.setattr("app.play.PLAY_MAX_FRAME_S", 0.0)
    w = make(qtbot)
    w.controls.play_action.trigger()
    qtbot.waitUntil(lambda: not w.player.is_playing(), timeout=3000)
    assert "Play stopped" in w.statusBar().currentMessage()


def test_exact_renders_show_a_busy_cursor(qtbot, monkeypatch):
    # the busy cursor's fallback end (5 s) must not come first on a loaded machine,
    # where the exact render on the worker can take that long: only a repaint ends it
    monkeypatch.setattr("app.play.BUSY_TIMEOUT_MS", 600_000)
    w = make(qtbot)
    calls = []
    monkeypatch.setattr("app.play.QApplication.setOverrideCursor",
                        lambda c: calls.append(c.shape()))
    monkeypatch.setattr("app.play.QApplication.restoreOverrideCursor",
                        lambda: calls.append("restore"))
    w.controls.precision_actions["exact"].trigger()
    assert calls == [Qt.CursorShape.WaitCursor]           # until the slow paint is done
    qtbot.waitUntil(lambda: calls == [Qt.CursorShape.WaitCursor, "restore"], timeout=3000)


@pytest.mark.slow
def test_a_repaint_of_the_old_frame_does_not_end_the_busy_cursor(qtbot, monkeypatch):
    # the worker's progress loop repaints the old picture while the exact render runs:
    # under load that repaint came first and took the cursor away (a flaky test above)
    monkeypatch.setattr("app.play.BUSY_TIMEOUT_MS", 600_000)
    w = make(qtbot)
    calls = []
    monkeypatch.setattr("app.play.QApplication.setOverrideCursor",
                        lambda c: calls.append(c.shape()))
    monkeypatch.setattr("app.play.QApplication.restoreOverrideCursor",
                        lambda: calls.append("restore"))
    w.signals.rendering.connect(lambda r: w.paper.painted.emit(0.01))
    w.controls.precision_actions["exact"].trigger()
    assert calls == [Qt.CursorShape.WaitCursor]
    qtbot.waitUntil(lambda: calls == [Qt.CursorShape.WaitCursor, "restore"], timeout=3000)


def test_draw_time_includes_painting_the_canvas(qtbot):
    w = make(qtbot)
    w.rotate_step(+1)
    render_s, update_s = w.clock.pending           # what the click measured, whatever
    w.paper.painted.emit(0.25)                     # as the view's next repaint reports
    assert w.status.timing.text() == (f"float64: render {statusbar.format_ms(render_s)}"
                                      f" · draw {statusbar.format_ms(update_s + 0.25)}")
    assert w.clock.last_s == render_s + update_s + 0.25
    assert w.clock.pending is None                 # one repaint is counted once


def test_play_stops_when_painting_a_frame_is_too_slow(qtbot):
    w = make(qtbot)
    w.controls.play_action.trigger()
    w.rotate_step(+1)
    w.paper.painted.emit(0.8)                      # a 28 000-edge model's repaint
    assert not w.player.is_playing()
    assert "0.8 s" in w.statusBar().currentMessage()
