"""The step box: what it takes and refuses, keys while it has the focus, and Rotate using what it shows."""

from __future__ import annotations

import math

import pytest
from PySide6.QtCore import QEvent, Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import QApplication

import durer_core as dc
from app import stepbox

from .conftest import make_window as make
from .conftest import max_diff, type_step


# -- the step box -----------------------------------------------------------------------
@pytest.mark.parametrize("text, value", [
    ("0.2", 0.2), ("0,3", 0.3), ("1e-3", 1e-3), ("2.5E-2", 0.025), ("0.000001", 1e-6),
    ("6.283185", 6.283185), ("0.00001", 1e-5), ("  0.4 rad ", 0.4), ("1", 1.0)])
def test_the_step_box_takes_decimals_commas_and_exponents(text, value):
    assert stepbox.parse_step(text) == value


@pytest.mark.parametrize("text", ["100", "-0.3", "0.0000001", "0", "1e-7", "6.2832",
                                  "abc", "", "1,000.5", "nan", "inf", "0x10", "1_0"])
def test_the_step_box_refuses_the_rest(text):
    assert stepbox.parse_step(text) is None


@pytest.mark.slow
@pytest.mark.parametrize("text", ["100", "-0.3", "0.0000001", "1e-3x"])
def test_a_refused_step_says_why_and_the_box_shows_the_step_in_use(qtbot, text):
    w = make(qtbot)
    type_step(qtbot, w, "0.2")
    assert w.controller.step == 0.2
    type_step(qtbot, w, text)
    assert w.controller.step == 0.2
    assert w.statusBar().currentMessage() == \
        "step must be a number between 0.000001 and 6.283185 rad"
    assert w.controls.step_box.lineEdit().text() == "0.2 rad"


@pytest.mark.slow
def test_exponents_and_tiny_steps_are_used_as_typed(qtbot):
    w = make(qtbot)
    type_step(qtbot, w, "1e-3")
    assert w.controller.step == 1e-3 and w.controls.step_box.lineEdit().text() == "0.001 rad"
    type_step(qtbot, w, "0.000001")
    assert w.controller.step == 1e-6
    assert w.rotate_step(-1)
    assert w.controller.state.rotation.total("xy") == -1e-6      # -step turns back


@pytest.mark.slow
def test_the_controller_refuses_a_step_out_of_range(qtbot):
    w = make(qtbot)
    for bad in (-0.3, 0.0, 1e-7, 7.0, math.inf):
        with pytest.raises(ValueError):
            w.controller.set_step(bad)
    assert w.controller.step == 0.05


# -- keys with the step box focused ----------------------------------------------------
def shortcut_override_taken(box, key, text, modifiers=Qt.KeyboardModifier.NoModifier):
    """Whether the box claims the key (accepts the ShortcutOverride), keeping it from
    the window's shortcuts."""
    ev = QKeyEvent(QEvent.Type.ShortcutOverride, key, modifiers, text)
    ev.ignore()
    QApplication.sendEvent(box, ev)
    return ev.isAccepted()


@pytest.mark.slow
def test_the_step_box_takes_every_printable_key_from_the_shortcuts(qtbot):
    """Issue 25 reverses issue 10's rule: while the box has the keyboard, R, Shift+R,
    Space, D and S are typed into it ("0.3 rad"), not obeyed.  Offscreen Qt sends no
    ShortcutOverride of its own (no active window): the real keys are pressed in the
    X11 test (test_x11_smoke.py)."""
    box = make(qtbot).controls.step_box
    shift, none = Qt.KeyboardModifier.ShiftModifier, Qt.KeyboardModifier.NoModifier
    for key, text, mods in ((Qt.Key.Key_R, "r", none), (Qt.Key.Key_R, "R", shift),
                            (Qt.Key.Key_Space, " ", none), (Qt.Key.Key_D, "d", none),
                            (Qt.Key.Key_S, "s", none), (Qt.Key.Key_A, "a", none),
                            (Qt.Key.Key_1, "1", none), (Qt.Key.Key_Period, ".", none),
                            (Qt.Key.Key_Comma, ",", none), (Qt.Key.Key_Minus, "-", none),
                            (Qt.Key.Key_Escape, "\x1b", none)):
        assert shortcut_override_taken(box, key, text, mods), text
    # keys with Ctrl stay the window's (Ctrl+Q, Ctrl+0, Ctrl+R)
    ctrl = Qt.KeyboardModifier.ControlModifier
    for key, text in ((Qt.Key.Key_Q, "\x11"), (Qt.Key.Key_0, "0"), (Qt.Key.Key_R, "\x12")):
        assert not shortcut_override_taken(box, key, text, ctrl), text


@pytest.mark.slow
def test_digits_are_still_typed_and_return_gives_focus_to_the_paper(qtbot):
    w = make(qtbot)
    type_step(qtbot, w, "0.25")
    assert w.controller.step == 0.25
    # the window's focus child (offscreen no window is active, so hasFocus() would be
    # False whatever happened; test_x11_smoke checks real focus on a display)
    assert w.focusWidget() is w.paper
    # not Qt's select-all, which let the next key replace the number
    assert not w.controls.step_box.lineEdit().hasSelectedText()
    assert w.controls.step_box.lineEdit().text() == "0.25 rad"


# -- Rotate uses the angle the step box shows ---------------------------------------
@pytest.mark.slow
def test_rotate_uses_a_typed_step_without_enter(qtbot):
    w = make(qtbot)
    le = w.controls.step_box.lineEdit()
    w.controls.step_box.setFocus()
    le.selectAll()
    qtbot.keyClicks(le, "0.2")                          # no Enter
    button = w.controls.toolbar.widgetForAction(w.controls.rotate_plus_action)
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert w.controller.state.rotation.total("xy") == pytest.approx(0.2)
    assert max_diff(w.current_drawing(), dc.render(dc.cube().rotated("xy", 0.2))) <= 1e-12


@pytest.mark.slow
def test_a_comma_in_the_step_is_a_decimal_point_not_a_thousands_separator(qtbot):
    w = make(qtbot)
    le = w.controls.step_box.lineEdit()
    le.selectAll()
    qtbot.keyClicks(le, "0,3")
    qtbot.keyClick(le, Qt.Key.Key_Return)
    assert w.controller.step == pytest.approx(0.3)


# -- typing in the step box --------------------------------------------------------------
def _type(qtbot, box, text):
    box.setFocus()
    box.selectAll()                 # Ctrl+A in a spin box: the number, not its suffix
    qtbot.keyClicks(box.lineEdit(), text)


@pytest.mark.slow
def test_0_3_rad_typed_in_full_is_the_step(qtbot):
    w = make(qtbot)
    box = w.controls.step_box
    _type(qtbot, box, "0.3 rad")
    assert box.lineEdit().text() == "0.3 rad rad"        # the box keeps its own unit
    with qtbot.waitSignal(box.returned, timeout=1000):
        qtbot.keyClick(box.lineEdit(), Qt.Key.Key_Return)
    assert w.controller.step == 0.3 and box.lineEdit().text() == "0.3 rad"
    assert w.statusBar().currentMessage() == ""          # nothing refused
    for typed, step in (("0,25rad", 0.25), ("1e-3 rad", 1e-3), ("0.5", 0.5)):
        _type(qtbot, box, typed)
        qtbot.keyClick(box.lineEdit(), Qt.Key.Key_Return)
        assert w.controller.step == step, typed


@pytest.mark.slow
def test_escape_puts_the_step_in_use_back_and_gives_the_keyboard_back(qtbot):
    w = make(qtbot)
    box = w.controls.step_box
    _type(qtbot, box, "0.7")
    with qtbot.waitSignal(box.returned, timeout=1000):
        qtbot.keyClick(box.lineEdit(), Qt.Key.Key_Escape)
    assert box.lineEdit().text() == "0.05 rad" and w.controller.step == 0.05
    assert w.statusBar().currentMessage() == ""          # reverted, not refused
    # the window's focus child (offscreen no window is active, so hasFocus() would be
    # False whatever happened; test_x11_smoke checks real focus on a display)
    assert w.focusWidget() is w.paper


@pytest.mark.slow
def test_the_step_box_is_as_wide_as_a_step_people_type(qtbot):
    w = make(qtbot)
    box = w.controls.step_box
    fm = box.fontMetrics()
    # Qt sized it for "6.283185307180 rad", 12 decimals that nobody types
    assert box.sizeHint().width() < fm.horizontalAdvance("6.283185307180 rad")
    assert box.width() >= fm.horizontalAdvance("0.000001 rad")
