"""Time in the window: Play's timer, and what a change costs to show.

Player calls `step` about 30 times a second.  FrameClock adds up what one change
cost (the core's render, the canvas update, then the repaint Qt does afterwards),
shows the busy cursor while a slow one is under way, and says when a frame is too
slow to animate.
"""

from __future__ import annotations

from typing import Callable

from PySide6.QtCore import QObject, Qt, QTimer
from PySide6.QtGui import QCursor
from PySide6.QtWidgets import QApplication

PLAY_INTERVAL_MS = 33          # about 30 steps a second
#: A render (core + canvas) slower than this shows a busy cursor the next time.
BUSY_CURSOR_S = 0.15
#: Play stops, with a message, when one frame takes longer than this.
PLAY_MAX_FRAME_S = 0.5
#: The busy cursor goes even if no repaint comes (a hidden window).
BUSY_TIMEOUT_MS = 5000


class Player:
    """Play / Pause: `step()` once per tick while playing; `on_change()` after it
    starts or stops."""

    def __init__(self, parent: QObject, step: Callable[[], object],
                 on_change: Callable[[], None]):
        self._timer = QTimer(parent)
        self._timer.setInterval(PLAY_INTERVAL_MS)
        self._timer.timeout.connect(step)
        self._on_change = on_change

    def toggle(self) -> None:
        if self._timer.isActive():
            self.stop()
        else:
            self._timer.start()
            self._on_change()

    def stop(self) -> None:
        if self._timer.isActive():
            self._timer.stop()
            self._on_change()

    def is_playing(self) -> bool:
        return self._timer.isActive()


class FrameClock:
    """last_s : seconds the last change took to show (render + update + paint)
    pending   : (render_s, update_s) of a change whose repaint has not come yet"""

    def __init__(self):
        self.last_s = 0.0
        self.pending: tuple[float, float] | None = None
        self._busy = False
        self._drawn_since_busy = False

    def before_render(self, precision: str) -> None:
        """A render starts: slow ones (as the last was, or exact) get the busy cursor."""
        if self.last_s > BUSY_CURSOR_S or precision == "exact":
            self._begin_busy()

    def drawn(self, render_s: float, update_s: float) -> None:
        """The canvas holds the new drawing; its repaint comes later (painted)."""
        self.last_s = render_s + update_s
        self.pending = (render_s, update_s)
        self._drawn_since_busy = True

    def painted(self, paint_s: float) -> tuple[float, float] | None:
        """The first repaint after a change: (render_s, update_s + paint_s), the whole
        cost, once; None for any other repaint.  The busy cursor ends at the first
        repaint after the slow change is drawn, not at one of the old frame (the
        worker's progress loop repaints while the render runs)."""
        if self._drawn_since_busy:
            self.end_busy()
        if self.pending is None:
            return None
        render_s, update_s = self.pending
        self.pending = None
        self.last_s = render_s + update_s + paint_s
        return render_s, update_s + paint_s

    def too_slow_to_play(self) -> bool:
        return self.last_s > PLAY_MAX_FRAME_S

    def _begin_busy(self) -> None:
        if not self._busy:
            self._busy = True
            self._drawn_since_busy = False
            QApplication.setOverrideCursor(QCursor(Qt.CursorShape.WaitCursor))
            QTimer.singleShot(BUSY_TIMEOUT_MS, self.end_busy)

    def end_busy(self) -> None:
        if self._busy:
            self._busy = False
            QApplication.restoreOverrideCursor()
