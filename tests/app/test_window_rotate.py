"""Rotate (Exercise 3.7): the buttons, the plane and step controls, Play/Pause, Reset,
and the accumulated rotation against the core's own numbers."""

import math

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QKeySequence

import durer_core as dc
from app.window import MainWindow

from .conftest import max_diff


def click(qtbot, window, action):
    button = window.controls.toolbar.widgetForAction(action)
    assert button is not None and button.isVisible()
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)


@pytest.mark.slow
def test_rotate_button_draws_the_core_rotation_by_one_step(qtbot, window):
    before = window.current_drawing()
    click(qtbot, window, window.controls.rotate_plus_action)
    expected = dc.render(dc.cube().rotated("xy", 0.05))
    assert max_diff(window.current_drawing(), expected) <= 1e-12
    assert max_diff(window.current_drawing(), before) > 1.0       # it did move
    assert "xy +0.050 rad" in window.status.rotation.text()


@pytest.mark.slow
def test_minus_step_in_another_plane_with_another_step(qtbot, window):
    window.controls.plane_box.setCurrentText("yz")
    window.controls.step_box.setValue(0.1)
    assert window.controller.plane == "yz" and window.controller.step == pytest.approx(0.1)
    click(qtbot, window, window.controls.rotate_minus_action)
    click(qtbot, window, window.controls.rotate_minus_action)
    expected = dc.render(dc.cube().rotated("yz", -0.2))
    assert max_diff(window.current_drawing(), expected) <= 1e-12
    assert "yz -0.200 rad" in window.status.rotation.text()


@pytest.mark.slow
def test_clicks_in_two_planes_premultiply_about_the_loaded_centre(qtbot, window):
    click(qtbot, window, window.controls.rotate_plus_action)                # xy
    window.controller.set_plane("xz")
    click(qtbot, window, window.controls.rotate_plus_action)
    r = dc.plane_rotation("xz", 0.05) @ dc.plane_rotation("xy", 0.05)
    expected = dc.render(dc.cube().transformed(r, dc.cube().bounding_box_center()))
    assert max_diff(window.current_drawing(), expected) <= 1e-12
    # the per-plane sums, and (the core's describe) the net turn they make
    text = window.status.rotation.text()
    assert text == "rotation: " + window.controller.state.rotation.describe()
    assert "xy +0.050" in text and "xz +0.050" in text


@pytest.mark.slow
def test_plus_step_in_xy_turns_the_picture_clockwise_as_the_tooltip_says(window):
    # the cube's centre is on the line of sight, so an xy turn is a pure turn of the
    # picture about its centre: every dot's angle drops by the step (clockwise, y up)
    def angles(d):
        rel = d.dots - 50.0
        return np.arctan2(rel[:, 1], rel[:, 0])
    a0 = angles(window.current_drawing())
    window.rotate_step(+1)
    turn = np.angle(np.exp(1j * (angles(window.current_drawing()) - a0)))
    assert np.allclose(turn, -0.05, atol=1e-12)
    tip = window.controls.rotate_plus_action.toolTip()
    assert "clockwise" in tip and "counter" not in tip
    assert "counter-clockwise" in window.controls.rotate_minus_action.toolTip()
    window.controller.set_plane("yz")
    assert "xy" not in window.controls.rotate_plus_action.toolTip()
    assert "away" in window.controls.rotate_plus_action.toolTip()


@pytest.mark.slow
def test_plus_step_in_yz_raises_the_front_face(window):
    # the tooltip says the front rises: the front face's dots (vertices 0-3) go up
    front = window.current_drawing().dots[:4, 1].copy()
    window.controller.set_plane("yz")
    window.rotate_step(+1)
    assert (window.current_drawing().dots[:4, 1] > front).all()


@pytest.mark.slow
def test_shortcuts_are_the_documented_ones(window):
    def keys(a):
        return a.shortcut().toString(QKeySequence.SequenceFormat.PortableText)
    assert keys(window.controls.rotate_plus_action) == "R"
    assert keys(window.controls.rotate_minus_action) == "Shift+R"
    assert keys(window.controls.play_action) == "Space"
    assert keys(window.controls.reload_action) == "F5"
    assert keys(window.controls.open_action) == "Ctrl+O"
    assert keys(window.controls.fit_action) == "Ctrl+0"
    assert keys(window.controls.true_scale_action) == "Ctrl+1"


@pytest.mark.slow
def test_typing_r_rotates(qtbot, window):
    window.activateWindow()
    window.paper.setFocus()
    qtbot.keyClick(window.paper, Qt.Key.Key_R)
    qtbot.waitUntil(lambda: not window.controller.state.rotation.is_identity(), timeout=2000)
    assert window.controller.state.rotation.total("xy") == pytest.approx(0.05)


@pytest.mark.slow
def test_100000_clicks_equal_one_rotation_by_the_total_angle(window):
    # what one click does to the rotation, 100 000 times (without 100 000 repaints) ...
    clicks = dc.Rotation()
    for _ in range(100_000):
        clicks.step("xy", window.controller.step)
    # ... is what count=100 000 does, to the bit, in one render
    assert window.rotate_step(+1, count=100_000)
    assert np.array_equal(window.controller.state.rotation.matrix, clicks.matrix)
    expected = dc.render(dc.cube().rotated("xy", 100_000 * 0.05))
    assert max_diff(window.current_drawing(), expected) <= 1e-9
    assert window.controller.state.rotation.total("xy") == pytest.approx(5000.0, abs=1e-9)


@pytest.mark.slow
def test_play_ticks_through_the_button_path_and_pause_stops_it(qtbot, window):
    first = window.current_drawing()
    window.controls.play_action.trigger()
    assert window.player.is_playing() and window.controls.play_action.text().replace("&", "") == "Pause"
    qtbot.waitUntil(lambda: window.controller.state.rotation.total("xy") >= 0.15 - 1e-12, timeout=3000)
    window.controls.play_action.trigger()
    assert not window.player.is_playing() and window.controls.play_action.text().replace("&", "") == "Play"
    steps = round(window.controller.state.rotation.total("xy") / 0.05)
    assert steps >= 3
    assert max_diff(window.current_drawing(), first) > 0.5
    expected = dc.render(dc.cube().rotated("xy", steps * 0.05))
    assert max_diff(window.current_drawing(), expected) <= 1e-12
    paused = window.current_drawing()
    qtbot.wait(150)                             # ~4 ticks' worth: nothing moves now
    assert window.current_drawing() is paused


def test_reset_rotation_returns_to_the_loaded_pose(qtbot, window):
    original = window.current_drawing()
    for _ in range(7):
        click(qtbot, window, window.controls.rotate_plus_action)
    window.controls.reset_rotation_action.trigger()
    assert max_diff(window.current_drawing(), original) == 0.0
    assert window.status.rotation.text() == "rotation: none"


def test_a_refused_render_changes_nothing(qtbot, monkeypatch):
    # 1e39 is fine in float64 but overflows float32: the core says so, the window
    # shows it in a message box, and keeps float64 and the picture it had
    shown = []
    monkeypatch.setattr("app.wrapping.show_error",
                        lambda parent, title, text: shown.append(text))
    big = dc.Model([(0, 0, 2), (1e39, 0, 1e39)], [(0, 1)], name="huge")
    w = MainWindow.from_model(big)
    qtbot.addWidget(w)
    before = w.current_drawing()
    w.controls.precision_actions["float32"].trigger()
    assert len(shown) == 1 and "float32" in shown[0]
    assert w.controller.choices.precision == "float64"
    assert w.controls.precision_actions["float64"].isChecked()
    assert w.current_drawing() is before
    assert "float32" in w.statusBar().currentMessage()


@pytest.mark.slow
def test_step_must_be_a_positive_angle(window):
    with pytest.raises(ValueError):
        window.controller.set_step(0.0)
    with pytest.raises(ValueError):
        window.controller.set_step(math.nan)
    window.controller.set_step(0.25)
    assert window.controls.step_box.value() == pytest.approx(0.25)
