"""The keyboard focus: the room giving it back, and a toolbar that does not shift."""

from __future__ import annotations

import pytest
from PySide6.QtWidgets import QApplication

from .conftest import make_window as make


# -- the keyboard's focus, a toolbar that keeps still ------------------------------------
def _active(qtbot, w):
    w.activateWindow()
    qtbot.waitUntil(lambda: QApplication.activeWindow() is w)


@pytest.mark.slow
def test_hiding_the_room_while_it_has_the_keyboard_gives_it_to_the_paper(qtbot):
    w = make(qtbot)
    _active(qtbot, w)
    w.controller.set_option("room", True)
    w.room_view.setFocus()
    qtbot.waitUntil(w.room_view.hasFocus)
    w.controller.set_option("room", False)
    assert QApplication.focusWidget() is w.paper
    assert not w.controls.step_box.lineEdit().hasSelectedText()
    # with the keyboard elsewhere, hiding the room leaves it there
    w.controller.set_option("room", True)
    w.controls.plane_box.setFocus()
    qtbot.waitUntil(w.controls.plane_box.hasFocus)
    w.controller.set_option("room", False)
    assert QApplication.focusWidget() is w.controls.plane_box


@pytest.mark.slow
def test_play_and_pause_keep_one_width_so_the_toolbar_does_not_shift(qtbot):
    w = make(qtbot, width=1300)
    tb = w.controls.toolbar
    button = tb.widgetForAction(w.controls.play_action)
    after = tb.widgetForAction(w.controls.reset_rotation_action)
    before = (button.width(), after.x())
    w.player.toggle()
    QApplication.processEvents()
    assert w.controls.play_action.text() == "&Pause" and button.text() == "Pause"
    assert (button.width(), after.x()) == before
    w.player.stop()
    QApplication.processEvents()
    assert (button.width(), after.x()) == before
