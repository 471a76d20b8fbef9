"""View > Fast look while moving (issue 27, item 3): while the picture moves (Play, a
held Rotate key, a drag in the room) the canvases paint without antialiasing in thin
lines, and the full picture comes back REST_MS after the last step, bit for bit what a
window that never moved shows."""


import numpy as np
import pytest
from PySide6.QtCore import QEvent, Qt
from PySide6.QtGui import QImage, QKeyEvent
from PySide6.QtWidgets import QApplication

from app import window as window_module
from app.window import MainWindow

from ..scenes import generate


def _window(qtbot, model, **options):
    w = MainWindow.from_model(model)
    for key, value in options.items():
        w.controller.set_option(key, value)
    qtbot.addWidget(w)
    w.resize(700, 560)
    w.show()
    qtbot.waitExposed(w)
    w.paper.fit_picture()
    return w


def _pixels(w) -> np.ndarray:
    img = w.paper.viewport().grab().toImage().convertToFormat(QImage.Format.Format_RGB32)
    return np.frombuffer(img.constBits(), np.uint32,
                         count=img.width() * img.height()).reshape(img.height(), -1).copy()


def _play_ticks(w, n: int) -> None:
    """n ticks of Play, each painted, as the timer would give them."""
    w.player.toggle()
    assert w.player.is_playing()
    for _ in range(n):
        w._tick()
        w.paper.viewport().repaint()
    w.player.stop()


@pytest.fixture
def bowl():
    return generate.bowl(6000)          # past LIGHT_ABOVE: the light look


@pytest.mark.slow
@pytest.mark.parametrize("halo", [False, True])
def test_the_picture_at_rest_after_play_is_bit_for_bit_a_still_window(qtbot, bowl, halo):
    still = _window(qtbot, bowl, halo=halo)
    assert still.rotate_step(+1, count=3)
    assert not still.paper.layer.fast
    want = _pixels(still)

    played = _window(qtbot, bowl, halo=halo)
    _play_ticks(played, 3)
    assert played.paper.layer.fast                  # the last frame was the fast one
    fast = _pixels(played)
    assert np.array_equal(played.current_drawing().segments, still.current_drawing().segments)
    assert not np.array_equal(fast, want)   # the trade is visible
    qtbot.waitUntil(lambda: not played.paper.layer.fast, timeout=3 * window_module.REST_MS + 2000)
    assert np.array_equal(_pixels(played), want)


@pytest.mark.slow
def test_the_fast_look_paints_no_antialiased_ink(qtbot, bowl):
    """Aliased 1 px lines: the segments' pixels are their pen's colour or untouched; an
    antialiased frame has blends between the paper and the ink."""
    w = _window(qtbot, bowl, dots=False)
    w.paper.setBackgroundBrush(Qt.GlobalColor.white)
    w.paper.setCacheMode(w.paper.CacheModeFlag.CacheNone)
    w.paper.drawBackground = lambda painter, rect: painter.fillRect(rect, Qt.GlobalColor.white)
    w.paper.drawForeground = lambda painter, rect: None
    w.paper.squares_item.hide()
    full = np.unique(_pixels(w))
    w.paper.layer.set_fast(True)
    fast = np.unique(_pixels(w))
    from app import style
    ink = np.uint32(style.SEGMENT_LIGHT.rgb())
    assert set(fast.tolist()) == {0xFFFFFFFF, int(ink)}
    assert len(full) > 10                   # antialiasing blends many levels


@pytest.mark.slow
def test_a_single_click_or_step_draws_the_full_picture(qtbot, bowl):
    w = _window(qtbot, bowl)
    assert w.rotate_step(+1)
    assert not w.paper.layer.fast
    _play_ticks(w, 2)
    assert w.paper.layer.fast
    assert w.rotate_step(-1)                # a click after Play: full at once
    assert not w.paper.layer.fast


@pytest.mark.slow
def test_with_the_option_off_play_draws_the_full_picture(qtbot, bowl):
    still = _window(qtbot, bowl, fast_look=False)
    assert still.rotate_step(+1, count=2)
    played = _window(qtbot, bowl, fast_look=False)
    _play_ticks(played, 2)
    assert not played.paper.layer.fast
    assert np.array_equal(_pixels(played), _pixels(still))


def test_the_option_is_on_by_default():
    from app.components import options as opts
    assert opts.Choices().fast_look is True
    assert opts.BY_KEY["fast_look"].renders is False


def _key(widget, kind, repeat: bool) -> None:
    """A key event for R as the window system sends it (offscreen, no window is
    active, so the shortcut itself is triggered apart: what a held key's QAction does)."""
    QApplication.sendEvent(widget, QKeyEvent(kind, Qt.Key.Key_R, Qt.KeyboardModifier.NoModifier,
                                             "r", repeat))


@pytest.mark.slow
def test_a_held_rotate_key_moves_its_repeats_only(qtbot, bowl):
    w = _window(qtbot, bowl)
    rotate = w.controls.rotate_plus_action
    _key(w.paper, QEvent.Type.ShortcutOverride, False)      # the press
    before = w.current_drawing()
    rotate.trigger()
    assert w.current_drawing() is not before and not w.paper.layer.fast
    for _ in range(3):                                     # held: the auto-repeats
        _key(w.paper, QEvent.Type.KeyRelease, True)
        _key(w.paper, QEvent.Type.ShortcutOverride, True)
        rotate.trigger()
        assert w.paper.layer.fast
    _key(w.paper, QEvent.Type.KeyRelease, False)           # let go
    assert not w._key_repeat.repeating
    qtbot.waitUntil(lambda: not w.paper.layer.fast, timeout=3 * window_module.REST_MS + 2000)
    rotate.trigger()                                        # a click on the button
    assert not w.paper.layer.fast


@pytest.mark.slow
def test_a_key_held_in_another_window_does_not_count(qtbot, bowl):
    w = _window(qtbot, bowl)
    other = _window(qtbot, bowl)
    QApplication.sendEvent(other.paper, QKeyEvent(QEvent.Type.KeyPress, Qt.Key.Key_X,
                                                  Qt.KeyboardModifier.NoModifier, "x", True))
    assert other._key_repeat.repeating and not w._key_repeat.repeating


@pytest.mark.slow
def test_dragging_the_room_paints_it_fast_then_full(qtbot, bowl):
    w = _window(qtbot, bowl)
    w.controller.set_option("room", True)
    qtbot.waitUntil(lambda: w.room_view.isVisible())
    w.room_panel.orbit(12.0, 5.0)
    assert w.room_view.layer.fast and w.paper.layer.fast
    qtbot.waitUntil(lambda: not w.room_view.layer.fast,
                    timeout=3 * window_module.REST_MS + 2000)
    assert not w.paper.layer.fast
