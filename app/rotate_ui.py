"""Rotate and Play (a mixin of MainWindow), Exercise 3.7.

A click pre-multiplies the scene's accumulated rotation (R = plane_rotation(plane,
step) @ R) on a copy of the scene, which is adopted only if the core can draw it.
Play runs the same path once per tick of MainWindow's QTimer.
"""

from __future__ import annotations

import math

from PySide6.QtWidgets import QStyle

from .icons import standard_icon
from .state import step_rotation

# What a positive step does to the picture.  x is mirrored in the picture (X grows
# leftward as x grows), so "from x toward y" is clockwise on screen.
TURN = {
    "xy": ("turns the picture clockwise", "turns the picture counter-clockwise"),
    "yz": ("tips the top away from you (the front rises)",
           "tips the top toward you (the front sinks)"),
    "xz": ("swings the front to the left (the left side goes back)",
           "swings the front to the right (the right side goes back)"),
}


class RotateMixin:
    """Expects MainWindow's scene, _plane, _step, _timer, step_box, plane_box,
    plane_menu_actions, rotate_plus_action, rotate_minus_action, play_action, _adopt,
    _check_play_speed and statusBar()."""

    def set_plane(self, plane: str) -> None:
        if plane not in TURN:
            raise ValueError(f"plane must be one of xy, yz, xz, got {plane!r}")
        self._plane = plane
        if self.plane_box.currentText() != plane:
            self.plane_box.setCurrentText(plane)
        if not self.plane_menu_actions[plane].isChecked():
            self.plane_menu_actions[plane].setChecked(True)
        plus, minus = TURN[plane]
        self.rotate_plus_action.setToolTip(
            f"Rotate by +step in {plane} (R): {plus}")
        self.rotate_minus_action.setToolTip(
            f"Rotate by −step in {plane} (Shift+R): {minus}")
        for a in (self.rotate_plus_action, self.rotate_minus_action):
            a.setStatusTip(a.toolTip())

    def plane(self) -> str:
        return self._plane

    def set_step(self, radians: float) -> None:
        radians = float(radians)
        if not (math.isfinite(radians) and radians > 0):
            raise ValueError(f"the step must be a positive angle, got {radians!r}")
        self._step = radians
        if abs(self.step_box.value() - radians) > 1e-12:
            self.step_box.blockSignals(True)
            self.step_box.setValue(radians)
            self.step_box.blockSignals(False)

    def step(self) -> float:
        return self._step

    def rotate_step(self, sign: int = +1, count: int = 1, render: bool = True) -> bool:
        """What a Rotate click does: R = plane_rotation(plane, sign * step) @ R, `count`
        times, then one render.  With render=False only the state moves (call
        render_now() afterwards)."""
        self._commit_step_box()
        n = int(count) * (1 if sign >= 0 else -1)
        if not render:
            step_rotation(self.scene.rotation, self._plane, self._step, n)
            return True
        scene = self.scene.copy()
        try:
            step_rotation(scene.rotation, self._plane, self._step, n)
        except ValueError as e:        # the core refuses to carry a vertex past 1e300
            self.stop_play()
            self.statusBar().showMessage(f"Cannot rotate further: {e}", 15000)
            return False
        return self._adopt(scene, refused="Cannot rotate further")

    def _commit_step_box(self) -> None:
        """Use the angle the box shows, even if the user typed it without Enter (a
        toolbar click takes no focus, so the box would not commit it by itself)."""
        self.step_box.interpretText()     # emits valueChanged -> set_step, if changed

    def reset_rotation(self) -> bool:
        scene = self.scene.copy()
        scene.rotation.reset()
        return self._adopt(scene)

    def toggle_play(self) -> None:
        if self._timer.isActive():
            self.stop_play()
        else:
            self._timer.start()
            self._sync_play_action()

    def stop_play(self) -> None:
        self._timer.stop()
        self._sync_play_action()

    def is_playing(self) -> bool:
        return self._timer.isActive()

    def _sync_play_action(self) -> None:
        playing = self._timer.isActive()
        self.play_action.setText("Pause" if playing else "Play")
        self.play_action.setIcon(standard_icon(QStyle.StandardPixmap.SP_MediaPause if playing
                                       else QStyle.StandardPixmap.SP_MediaPlay))

    def _tick(self) -> None:
        # the same path as the button; a refusal stops the animation (in _adopt)
        if self.rotate_step(+1):
            self._check_play_speed()         # and again once the repaint is timed
