"""The main window: the GraphPaper, the status bar, and rendering what the scene holds.

The window owns a `Scene` (app/state.py): the loaded model, its placement offset, the
accumulated rotation, the view and the precision.  Every change is made on a copy of
the scene, rendered, and only then adopted (_adopt), so a file that fails to load or a
view the renderer refuses changes nothing on screen.  The commands live in mixins:

    app/actions.py    actions, menus, toolbars
    app/files_ui.py   Open, Reload, Open Recent, drops, Save model as, Export
    app/view_ui.py    placement (Frame model, Keep file coordinates), view, precision
    app/rotate_ui.py  Rotate, Play, Reset rotation

Dialogs are opened through small methods (_ask_open_path, _error, ...) so tests can
replace them.
"""

from __future__ import annotations

import os
import time

from PySide6.QtCore import QEvent, Qt, QTimer
from PySide6.QtGui import QCloseEvent, QCursor
from PySide6.QtWidgets import QApplication, QMainWindow, QMessageBox

import durer_core as dc

from . import settings as prefs
from .actions import ActionsMixin
from .excepthook import install_excepthook, last_resort_hook
from .files_ui import SAVE_FILTER, FilesMixin
from .graphpaper import GraphPaper
from .rotate_ui import RotateMixin
from .state import DEFAULT_STEP, Scene
from .statusbar import StatusBar, StatusFields
from .view_ui import ViewMixin

__all__ = ["MainWindow", "install_excepthook", "last_resort_hook", "SAVE_FILTER"]

APP_NAME = "Dürer"
PLAY_INTERVAL_MS = 33          # about 30 steps a second
#: A render (core + canvas) slower than this shows a busy cursor the next time.
BUSY_CURSOR_S = 0.15
#: Play stops, with a message, when one frame takes longer than this.
PLAY_MAX_FRAME_S = 0.5


class MainWindow(ActionsMixin, FilesMixin, ViewMixin, RotateMixin, QMainWindow):
    """scene   : what to show first (default: the book's cube, unmoved)
    persist : read and write the user's settings (recent files, last folder, the
              "Keep file coordinates" preference, window geometry); off for --snapshot
    """

    def __init__(self, scene: Scene | None = None, *, persist: bool = True, parent=None):
        super().__init__(parent)
        self._persist = persist
        self.scene = scene if scene is not None else Scene()
        self._plane = "xy"
        self._step = DEFAULT_STEP
        self._drawing: dc.Drawing | None = None
        self._shown: dc.Model | None = None
        self._fitted = False
        self._last_cost_s = 0.0       # core + canvas time of the last render
        self._pending_cost = None     # (render_s, update_s) until the repaint is timed
        self._busy = False            # the wait cursor is up
        self._timer = QTimer(self)
        self._timer.setInterval(PLAY_INTERVAL_MS)
        self._timer.timeout.connect(self._tick)

        self.paper = GraphPaper(self)
        # drops land on the window, not on the scene (which has no use for them)
        self.paper.setAcceptDrops(False)
        self.paper.viewport().setAcceptDrops(False)
        self.setAcceptDrops(True)
        self.setCentralWidget(self.paper)
        self.setStatusBar(StatusBar(self))         # elides a long message
        self.status = StatusFields(self.statusBar())
        self.paper.cursor_moved.connect(self.status.update_cursor)
        self.paper.painted.connect(self._painted)
        self.paper.viewport().installEventFilter(self)     # to blank the cursor on leave

        self._make_actions()
        self._make_menus()
        self._make_toolbars()
        # An explicit minimum keeps the layout from re-imposing its own on every status
        # text change (and lets a small screen shrink the window below the toolbar).
        self.setMinimumSize(480, 320)
        self.resize(1100, 820)
        if persist:
            geometry = prefs.settings().value("geometry")
            if geometry is not None:
                self.restoreGeometry(geometry)
        self.set_plane("xy")
        self.render_now()
        self._update_title()
        self.paper.setFocus()

    # -- showing --------------------------------------------------------------------
    def _adopt(self, scene: Scene, refused: str | None = None) -> bool:
        """Render `scene`; if the core accepts it, make it the window's scene and show
        it.  If not, say why and leave everything as it was: in a message box, or,
        when `refused` is given (e.g. "cannot rotate further"), in the status bar."""
        busy = self._last_cost_s > BUSY_CURSOR_S or scene.precision == "exact"
        if busy:
            self._begin_busy()
        adopted = False
        try:
            try:
                d, shown, render_s = scene.render()
            except ValueError as e:
                self.stop_play()
                if refused is None:
                    self._error("Cannot draw this", str(e))
                    self.statusBar().showMessage(f"Not drawn: {e}", 10000)
                else:
                    self.statusBar().showMessage(f"{refused}: {e}", 15000)
                return False
            scale_changed = self._drawing is not None and self._drawing.scale != d.scale
            t0 = time.perf_counter()
            self.paper.show_drawing(d, shown, scene.loaded if scene.is_moved() else None)
            draw_s = time.perf_counter() - t0
            adopted = True
        finally:
            # a slow drawing is slow to paint too: the cursor stays busy until then
            if busy and not (adopted and self.isVisible()):
                self._end_busy()
        self._last_cost_s = render_s + draw_s
        self._pending_cost = (render_s, draw_s)    # the repaint is added when it comes
        self.scene, self._drawing, self._shown = scene, d, shown
        self.status.update_drawing(shown, d)
        self.status.update_rotation(scene.rotation)
        self.status.update_placement(scene.placed_by, scene.offset, d.fill(),
                                     scene.place_error)
        self.status.update_timing(render_s, draw_s, scene.precision)
        if scale_changed:
            self.paper.fit_picture()
        return True

    def _begin_busy(self) -> None:
        if not self._busy:
            self._busy = True
            QApplication.setOverrideCursor(QCursor(Qt.CursorShape.WaitCursor))
            QTimer.singleShot(5000, self._end_busy)     # in case no repaint comes

    def _end_busy(self) -> None:
        if self._busy:
            self._busy = False
            QApplication.restoreOverrideCursor()

    def _painted(self, paint_s: float) -> None:
        """The first repaint after a new drawing: "draw" is the canvas update plus
        painting it (Qt paints each item then; for big models that is the real cost)."""
        self._end_busy()
        if self._pending_cost is None:
            return
        render_s, update_s = self._pending_cost
        self._pending_cost = None
        self._last_cost_s = render_s + update_s + paint_s
        self.status.update_timing(render_s, update_s + paint_s, self.scene.precision)
        self._check_play_speed()

    def _check_play_speed(self) -> None:
        if self.is_playing() and self._last_cost_s > PLAY_MAX_FRAME_S:
            self.stop_play()
            self.statusBar().showMessage(
                f"Play stopped: one frame took {self._last_cost_s:.1f} s "
                f"(render and draw) — too slow to animate"
                + (" in exact arithmetic; try float64" if self.scene.precision == "exact"
                   else ""), 15000)

    def render_now(self) -> bool:
        """Render the current scene again (after rotate_step(render=False), say)."""
        return self._adopt(self.scene)

    def current_drawing(self) -> dc.Drawing:
        return self._drawing

    def displayed_model(self) -> dc.Model:
        return self._shown

    def _update_title(self) -> None:
        self.reload_action.setEnabled(bool(self.scene.path))   # the cube has no file
        name = self.scene.name
        if self.scene.path:
            self.setWindowTitle(f"{name} ({os.path.basename(self.scene.path)}) — {APP_NAME}")
            self.setWindowFilePath(self.scene.path)
        else:
            self.setWindowTitle(f"{name} (built in) — {APP_NAME}")

    def eventFilter(self, watched, event) -> bool:
        if event.type() == QEvent.Type.Leave and watched is self.paper.viewport():
            self.status.update_cursor(None, None)
        return super().eventFilter(watched, event)

    def showEvent(self, event) -> None:
        super().showEvent(event)
        if not self._fitted:
            self._fitted = True
            QTimer.singleShot(0, self.paper.fit_picture)   # once the layout has a size

    def fit(self) -> None:
        self.paper.fit_picture()

    def true_scale(self) -> None:
        self.paper.true_scale()

    def _error(self, title: str, text: str) -> None:
        QMessageBox.critical(self, title, text)

    def about(self) -> None:
        QMessageBox.about(
            self, f"About {APP_NAME}",
            "<p><b>Dürer</b>: the test bed of the Dürer renderer of <i>Computer Graphics: "
            "Principles and Practice</i> (3rd ed.), chapter 3.</p>"
            "<p>Every dot and segment is what <tt>durer_core.render()</tt> returned; "
            "hover one to see where it came from.</p>")

    def closeEvent(self, event: QCloseEvent) -> None:
        self.stop_play()
        self._end_busy()
        if self._persist:
            prefs.settings().setValue("geometry", self.saveGeometry())
        super().closeEvent(event)
