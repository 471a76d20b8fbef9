"""The main window: the GraphPaper, the Open / Rotate / View commands, the status bar.

The window owns a `Scene` (app/state.py): the loaded model, its placement offset, the
accumulated rotation, the view and the precision.  Every change is made on a copy of
the scene, rendered, and only then adopted, so a file that fails to load or a view the
renderer refuses changes nothing on screen.  Dialogs are opened through small methods
(_ask_open_path, _error, ...) so tests can replace them.
"""

from __future__ import annotations

import math
import os
import sys
import time
import traceback

from PySide6.QtCore import QEvent, QLocale, QSize, Qt, QTimer
from PySide6.QtGui import (QAction, QActionGroup, QCloseEvent, QCursor, QIcon,
                           QKeySequence)
from PySide6.QtWidgets import (QApplication, QComboBox, QDialog, QDoubleSpinBox,
                               QFileDialog, QLabel, QMainWindow, QMenu, QMessageBox,
                               QStyle, QToolBar)

import durer_core as dc

from . import settings as prefs
from .dialogs import ViewDialog
from .graphpaper import GraphPaper
from .icons import turn_icon
from .messages import describe_file_error
from .state import DEFAULT_STEP, LOAD_ERRORS, MODEL_SUFFIXES, Scene, step_rotation
from .statusbar import StatusBar, StatusFields, format_offset

APP_NAME = "Dürer"
MODEL_FILTER = ("Models (" + " ".join("*" + s for s in MODEL_SUFFIXES) + ");;"
                "All files (*)")
EXPORT_FILTER = "PNG image (*.png);;SVG drawing (*.svg);;PDF document (*.pdf)"
#: save_model writes the tagged format only, so the dialog offers only its suffixes.
SAVE_FILTER = "Dürer models (*.durer *.txt)"
SAVE_SUFFIXES = (".durer", ".txt")
PLAY_INTERVAL_MS = 33          # about 30 steps a second
#: A render (core + canvas) slower than this shows a busy cursor the next time.
BUSY_CURSOR_S = 0.15
#: Play stops, with a message, when one frame takes longer than this.
PLAY_MAX_FRAME_S = 0.5

# What a positive step does to the picture.  x is mirrored in the picture (X grows
# leftward as x grows), so "from x toward y" is clockwise on screen.
_TURN = {
    "xy": ("turns the picture clockwise", "turns the picture counter-clockwise"),
    "yz": ("tips the top away from you (the front rises)",
           "tips the top toward you (the front sinks)"),
    "xz": ("swings the front to the left (the left side goes back)",
           "swings the front to the right (the right side goes back)"),
}
_PLANE_TIPS = {
    "xy": "xy: about the line of sight (Exercise 3.7)",
    "yz": "yz: about the horizontal axis, tipping toward or away from you",
    "xz": "xz: about the vertical axis, turning left or right",
}


class StepBox(QDoubleSpinBox):
    """The step spin box: C locale (a decimal point, no thousands separator), and a
    comma typed as a decimal point is read as one, so "0,3" is 0.3 rad, never 3."""

    def __init__(self, parent=None):
        super().__init__(parent)
        locale = QLocale.c()
        locale.setNumberOptions(QLocale.NumberOption.OmitGroupSeparator
                                | QLocale.NumberOption.RejectGroupSeparator)
        self.setLocale(locale)

    def validate(self, text, pos):
        return super().validate(text.replace(",", "."), pos)

    def valueFromText(self, text):
        return super().valueFromText(text.replace(",", "."))

    def fixup(self, text):
        return super().fixup(text.replace(",", "."))


def _icon(sp: QStyle.StandardPixmap) -> QIcon:
    return QApplication.style().standardIcon(sp)


class MainWindow(QMainWindow):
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

    # -- building -------------------------------------------------------------------
    def _action(self, text: str, slot, shortcut=None, tip: str = "", icon=None,
                checkable: bool = False) -> QAction:
        a = QAction(text, self)
        if shortcut is not None:
            a.setShortcut(QKeySequence(shortcut))
        if icon is not None:
            a.setIcon(_icon(icon))
        a.setCheckable(checkable)
        if tip:
            a.setToolTip(tip)
            a.setStatusTip(tip)
        (a.toggled if checkable else a.triggered).connect(slot)
        self.addAction(a)        # shortcuts work even when menus and toolbars are hidden
        return a

    def _make_actions(self) -> None:
        sp = QStyle.StandardPixmap
        self.open_action = self._action("&Open model…", self.open_dialog,
                                        QKeySequence.StandardKey.Open,
                                        "Open a model file (.durer, .txt, .obj, .off, .ply)",
                                        sp.SP_DialogOpenButton)
        self.reload_action = self._action("&Reload", self.reload, "F5",
                                          "Read the current file again (after editing it)",
                                          sp.SP_BrowserReload)
        self.save_action = self._action("&Save model as…", self.save_dialog,
                                        QKeySequence.StandardKey.SaveAs,
                                        "Write the model as displayed (placed and rotated) "
                                        "in the tagged .durer format", sp.SP_DialogSaveButton)
        self.export_action = self._action("&Export picture…", self.export_dialog, "Ctrl+E",
                                          "Save the picture square as PNG, SVG or PDF "
                                          "(SVG and PDF at true scale)")
        self.quit_action = self._action("&Quit", self.close, "Ctrl+Q")

        self.fit_action = self._action("&Fit", self.fit, "Ctrl+0",
                                       "Fit the picture square to the window")
        self.true_scale_action = self._action("&True scale", self.true_scale, "Ctrl+1",
                                              "1:1 — 10 mm on the paper measure 10 mm "
                                              "on your screen")
        self.zoom_in_action = self._action("Zoom &in", lambda: self.paper.zoom_by(1.25),
                                           QKeySequence.StandardKey.ZoomIn)
        # Ctrl+= too: "+" is Shift+= on most keyboards, and people press Ctrl+=
        self.zoom_in_action.setShortcuts(
            QKeySequence.keyBindings(QKeySequence.StandardKey.ZoomIn)
            + [QKeySequence("Ctrl+=")])
        self.zoom_out_action = self._action("Zoom &out", lambda: self.paper.zoom_by(0.8),
                                            QKeySequence.StandardKey.ZoomOut)
        self.dots_action = self._action("Show &dots", self.paper.set_dots_visible, "D",
                                        "Show the projected vertices", checkable=True)
        self.segments_action = self._action("Show &segments", self.paper.set_segments_visible,
                                            "S", "Show the projected edges", checkable=True)
        self.dots_action.setChecked(True)
        self.segments_action.setChecked(True)
        self.frame_action = self._action("F&rame model", self.frame_model, "Ctrl+F",
                                         "Move the model (translate only) so that it sits "
                                         "in front of the eye and fills ~80 % of the window")
        self.keep_coords_action = self._action(
            "&Keep file coordinates", self.set_keep_file_coordinates,
            tip="Draw models where their files put them, even behind the eye "
                "(no automatic placement)", checkable=True)
        if self._persist:
            self.keep_coords_action.blockSignals(True)
            self.keep_coords_action.setChecked(prefs.get_bool("keep_file_coordinates"))
            self.keep_coords_action.blockSignals(False)
        self.view_action = self._action("&Window and planes…", self.view_dialog,
                                        "Ctrl+Shift+W",
                                        "Edit the window, the near and far planes and the "
                                        "picture's size")
        self.precision_actions: dict[str, QAction] = {}
        group = QActionGroup(self)
        for p in dc.PRECISIONS:
            # triggered, not toggled: it comes once the group has moved the tick, so
            # a refusal can put the tick back (_sync_precision_actions) cleanly
            a = QAction(p, self, checkable=True)
            a.setToolTip(f"Render in {p}")
            a.setStatusTip(a.toolTip())
            a.triggered.connect(lambda _on=False, p=p: self.set_precision(p))
            self.addAction(a)
            group.addAction(a)
            self.precision_actions[p] = a
        self._precision_group = group
        self._sync_precision_actions()    # the first render comes at the end of __init__

        self.rotate_plus_action = self._action("Rotate +step", lambda: self.rotate_step(+1),
                                               "R")
        self.rotate_minus_action = self._action("Rotate −step", lambda: self.rotate_step(-1),
                                                "Shift+R")
        # in xy, +step turns the picture clockwise (x is mirrored in the picture)
        self.rotate_plus_action.setIcon(turn_icon(clockwise=True))
        self.rotate_minus_action.setIcon(turn_icon(clockwise=False))
        self.play_action = self._action("Play", self.toggle_play, "Space",
                                        "Animate: one +step per tick, about 30 a second",
                                        sp.SP_MediaPlay)
        self.reset_rotation_action = self._action("Reset rotation", self.reset_rotation,
                                                  "Ctrl+R", "Return to the loaded pose")
        self.about_action = self._action("&About Dürer", self.about)

    def _make_menus(self) -> None:
        mb = self.menuBar()
        m = mb.addMenu("&File")
        m.addAction(self.open_action)
        self.recent_menu = QMenu("Open &Recent", self)
        self.recent_menu.aboutToShow.connect(self.rebuild_recent_menu)
        m.addMenu(self.recent_menu)
        m.addAction(self.reload_action)
        m.addSeparator()
        m.addAction(self.save_action)
        m.addAction(self.export_action)
        m.addSeparator()
        m.addAction(self.quit_action)
        self.rebuild_recent_menu()

        m = mb.addMenu("&View")
        for a in (self.fit_action, self.true_scale_action, self.zoom_in_action,
                  self.zoom_out_action):
            m.addAction(a)
        m.addSeparator()
        m.addAction(self.dots_action)
        m.addAction(self.segments_action)
        m.addSeparator()
        m.addAction(self.frame_action)
        m.addAction(self.keep_coords_action)
        m.addAction(self.view_action)
        pm = m.addMenu("&Precision")
        for a in self.precision_actions.values():
            pm.addAction(a)

        m = mb.addMenu("&Rotate")
        for a in (self.rotate_plus_action, self.rotate_minus_action, self.play_action,
                  self.reset_rotation_action):
            m.addAction(a)
        self.plane_menu_actions: dict[str, QAction] = {}
        group = QActionGroup(self)
        m.addSeparator()
        for p in ("xy", "yz", "xz"):
            a = QAction(f"Plane {p}", self, checkable=True)
            a.setToolTip(_PLANE_TIPS[p])
            a.toggled.connect(lambda on, p=p: on and self.set_plane(p))
            group.addAction(a)
            m.addAction(a)
            self.plane_menu_actions[p] = a

        m = mb.addMenu("&Help")
        m.addAction(self.about_action)

    def _make_toolbars(self) -> None:
        tb = QToolBar("Main", self)
        tb.setObjectName("main-toolbar")
        tb.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        tb.setIconSize(QSize(18, 18))
        tb.addAction(self.open_action)
        tb.addAction(self.reload_action)
        tb.addSeparator()
        tb.addAction(self.rotate_minus_action)
        tb.addAction(self.rotate_plus_action)
        tb.addWidget(QLabel(" step "))
        self.step_box = StepBox(self)
        self.step_box.setDecimals(4)
        self.step_box.setRange(0.0001, math.pi)
        self.step_box.setSingleStep(0.01)
        self.step_box.setSuffix(" rad")
        self.step_box.setValue(self._step)
        self.step_box.setToolTip("The angle of one Rotate click, in radians "
                                 "(Exercise 3.7 suggests 0.05)")
        self.step_box.setKeyboardTracking(False)
        self.step_box.valueChanged.connect(self.set_step)
        tb.addWidget(self.step_box)
        tb.addWidget(QLabel("  plane "))
        self.plane_box = QComboBox(self)
        for i, p in enumerate(("xy", "yz", "xz")):
            self.plane_box.addItem(p)
            self.plane_box.setItemData(i, _PLANE_TIPS[p], Qt.ItemDataRole.ToolTipRole)
        self.plane_box.setToolTip("The plane the Rotate buttons turn the model in")
        self.plane_box.currentTextChanged.connect(self.set_plane)
        tb.addWidget(self.plane_box)
        tb.addSeparator()
        tb.addAction(self.play_action)
        tb.addAction(self.reset_rotation_action)
        tb.addSeparator()
        tb.addAction(self.fit_action)
        tb.addAction(self.true_scale_action)
        self.addToolBar(tb)
        self.toolbar = tb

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

    # -- models in ------------------------------------------------------------------
    def _keep_file_coordinates(self) -> bool:
        return self.keep_coords_action.isChecked()

    def open_model(self, path: str) -> bool:
        """Load `path` and show it, placed, unrotated.  On failure: a message box, and
        the model, rotation, placement and recent list stay as they were."""
        path = os.path.abspath(path)
        try:
            model = dc.load_model(path)
        except LOAD_ERRORS as e:
            self.statusBar().showMessage(f"Could not open {os.path.basename(path)}", 10000)
            self._error("Cannot open model", describe_file_error(path, e))
            return False
        scene = Scene(loaded=model, path=path, view=self.scene.view,
                      precision=self.scene.precision)
        scene.place(self._keep_file_coordinates())
        if not self._adopt(scene):
            return False
        self._update_title()
        if self._persist:
            prefs.add_recent_file(path)
            prefs.set_last_folder(path)
        self.rebuild_recent_menu()
        self._announce_placement(f"Opened {os.path.basename(path)}")
        self.paper.fit_picture()
        return True

    def _announce_placement(self, what: str) -> None:
        s = self.scene
        if s.place_error:
            self.statusBar().showMessage(
                f"{what}: shown in file coordinates, it could not be moved in front of "
                f"the eye: {s.place_error}", 20000)
        elif s.placed_by == "auto":
            self.statusBar().showMessage(
                f"{what}: moved by {format_offset(s.offset)} to be in front of the eye "
                "(the file is unchanged)", 15000)
        else:
            self.statusBar().showMessage(what, 5000)

    def reload(self) -> bool:
        """Read the current file again, keeping the rotation (students edit the file
        in another window and press F5)."""
        if not self.scene.path:
            self.statusBar().showMessage("The built-in cube has no file to reload", 5000)
            return False
        path = self.scene.path
        try:
            model = dc.load_model(path)
        except LOAD_ERRORS as e:
            # replace an older "Reloaded ..." that would now say the opposite
            self.statusBar().showMessage(f"Reload failed: {os.path.basename(path)} is "
                                         "unchanged on screen", 10000)
            self._error("Cannot reload model", describe_file_error(path, e))
            return False
        scene = self.scene.copy()
        scene.loaded = model
        if scene.placed_by == "frame":
            scene.frame()
        else:
            scene.place(self._keep_file_coordinates())
        if not self._adopt(scene):
            return False
        self._update_title()
        self._announce_placement(f"Reloaded {os.path.basename(path)}")
        return True

    def open_dialog(self) -> None:
        path = self._ask_open_path()
        if path:
            self.open_model(path)

    def _ask_open_path(self) -> str:
        start = prefs.last_folder() if self._persist else os.getcwd()
        path, _ = QFileDialog.getOpenFileName(self, "Open model", start, MODEL_FILTER)
        return path

    def rebuild_recent_menu(self) -> None:
        m = self.recent_menu
        m.clear()
        files = prefs.recent_files() if self._persist else []
        for i, path in enumerate(files, 1):
            exists = os.path.isfile(path)
            label = f"&{i}  {os.path.basename(path)}" + ("" if exists else "  (missing)")
            a = m.addAction(label)
            a.setToolTip(path)
            a.setStatusTip(path)
            a.setData(path)
            a.setEnabled(exists)
            a.triggered.connect(lambda _=False, p=path: self.open_model(p))
        if not files:
            m.addAction("(no recent files)").setEnabled(False)
        m.addSeparator()
        clear = m.addAction("Clear list")
        clear.setEnabled(bool(files))
        clear.triggered.connect(self._clear_recent)

    def _clear_recent(self) -> None:
        prefs.clear_recent_files()
        self.rebuild_recent_menu()

    def dragEnterEvent(self, event) -> None:
        if self._dropped_path(event.mimeData()):
            event.acceptProposedAction()
        else:
            event.ignore()

    def dropEvent(self, event) -> None:
        path = self._dropped_path(event.mimeData())
        if path:
            event.acceptProposedAction()
            self.open_model(path)

    @staticmethod
    def _dropped_path(mime) -> str | None:
        if not mime.hasUrls():
            return None
        for url in mime.urls():
            if url.isLocalFile() and os.path.isfile(url.toLocalFile()):
                return url.toLocalFile()
        return None

    # -- placement ------------------------------------------------------------------
    def frame_model(self) -> bool:
        scene = self.scene.copy()
        try:
            scene.frame()
        except ValueError as e:
            self.statusBar().showMessage(f"Cannot frame the model: {e}", 15000)
            return False
        scene.place_error = ""
        if not self._adopt(scene):
            return False
        self.statusBar().showMessage(
            f"Framed: moved by {format_offset(scene.offset)} (the file is unchanged)", 10000)
        return True

    def set_keep_file_coordinates(self, keep: bool) -> None:
        if self.keep_coords_action.isChecked() != bool(keep):
            self.keep_coords_action.setChecked(bool(keep))   # comes back here
            return
        if self._persist:
            prefs.set_bool("keep_file_coordinates", keep)
        scene = self.scene.copy()
        scene.place(keep)
        if self._adopt(scene):
            self._announce_placement("File coordinates" if keep else "Automatic placement")

    # -- view -----------------------------------------------------------------------
    def set_view(self, view: dc.View) -> bool:
        """Use `view` (placement stays: the model is where it was in the room)."""
        scene = self.scene.copy()
        scene.view = view
        return self._adopt(scene)

    def view_dialog(self) -> None:
        dialog = ViewDialog(self.scene.view, self)
        if self._exec_dialog(dialog):
            self.set_view(dialog.result_view())

    def _exec_dialog(self, dialog: QDialog) -> bool:
        return dialog.exec() == QDialog.DialogCode.Accepted

    def set_precision(self, precision: str) -> bool:
        if precision not in self.precision_actions:
            raise ValueError(f"precision must be one of {', '.join(dc.PRECISIONS)}, "
                             f"got {precision!r}")
        ok = precision == self.scene.precision
        if not ok:
            scene = self.scene.copy()
            scene.precision = precision
            ok = self._adopt(scene)
        self._sync_precision_actions()      # a refused precision puts the old tick back
        return ok

    def _sync_precision_actions(self) -> None:
        """Tick exactly the scene's precision.  Our slots listen to `triggered`, which
        setChecked does not emit, so nothing re-renders; the group sees the change
        and unticks the others."""
        self.precision_actions[self.scene.precision].setChecked(True)
        for p, a in self.precision_actions.items():
            if a.isChecked() != (p == self.scene.precision):
                a.setChecked(p == self.scene.precision)

    # -- rotate ---------------------------------------------------------------------
    def set_plane(self, plane: str) -> None:
        if plane not in _TURN:
            raise ValueError(f"plane must be one of xy, yz, xz, got {plane!r}")
        self._plane = plane
        if self.plane_box.currentText() != plane:
            self.plane_box.setCurrentText(plane)
        if not self.plane_menu_actions[plane].isChecked():
            self.plane_menu_actions[plane].setChecked(True)
        plus, minus = _TURN[plane]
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
        self.play_action.setIcon(_icon(QStyle.StandardPixmap.SP_MediaPause if playing
                                       else QStyle.StandardPixmap.SP_MediaPlay))

    def _tick(self) -> None:
        # the same path as the button; a refusal stops the animation (in _adopt)
        if self.rotate_step(+1):
            self._check_play_speed()         # and again once the repaint is timed

    # -- out ------------------------------------------------------------------------
    def save_model_as(self, path: str) -> bool:
        """Write the displayed (placed and rotated) model in the tagged format: a
        name without a suffix gets .durer, any other suffix is refused (the core
        writes only the tagged format, whatever the name says)."""
        stem, suffix = os.path.splitext(path)
        if not suffix:
            path += ".durer"
        elif suffix.lower() not in SAVE_SUFFIXES:
            self._error("Cannot save model",
                        f"{os.path.basename(path)}: models are saved in the book's tagged "
                        f"format, as .durer (or .txt). Dürer reads {suffix} files but "
                        f"does not write them; choose a name ending in .durer.")
            return False
        try:
            dc.save_model(self._shown, path)
        except (OSError, ValueError) as e:
            self._error("Cannot save model", describe_file_error(path, e))
            return False
        self.statusBar().showMessage(f"Saved {path}", 5000)
        return True

    def save_dialog(self) -> None:
        path = self._ask_save_path("Save model as", SAVE_FILTER, ".durer")
        if path:
            self.save_model_as(path)

    def export(self, path: str) -> bool:
        """Export the picture square (app.export): .png, .svg or .pdf."""
        from .export import export_picture
        try:
            export_picture(self.paper, path)
        except (OSError, ValueError) as e:
            self._error("Cannot export", describe_file_error(path, e))
            return False
        self.statusBar().showMessage(f"Exported {path}", 5000)
        return True

    def export_dialog(self) -> None:
        path = self._ask_save_path("Export picture", EXPORT_FILTER, ".png")
        if path:
            self.export(path)

    def _ask_save_path(self, title: str, filters: str, default_suffix: str) -> str:
        folder = prefs.last_folder() if self._persist else os.getcwd()
        stem = "".join(c if c.isalnum() or c in "-_. " else "_"
                       for c in self.scene.name).strip() or "durer"
        name = stem + default_suffix
        path, chosen = QFileDialog.getSaveFileName(self, title, os.path.join(folder, name),
                                                   filters)
        if path and not os.path.splitext(path)[1]:
            # the filter the user picked names the suffix they forgot to type
            star = chosen.find("*.")
            if star >= 0:
                end = min(i for i in (chosen.find(" ", star), chosen.find(")", star),
                                      len(chosen)) if i >= 0)
                path += chosen[star + 1:end]
            else:
                path += default_suffix
        return path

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


def install_excepthook() -> None:
    """A last resort: an exception nobody caught becomes a message box (or one line
    on stderr when there is no screen), never a traceback in the user's face.
    DURER_DEBUG=1 prints the traceback too, for developers."""
    def hook(kind, value, tb):
        if issubclass(kind, KeyboardInterrupt):
            sys.__excepthook__(kind, value, tb)
            return
        line = f"{kind.__name__}: {value}"
        print(f"durer: unexpected error: {line}", file=sys.stderr)
        if os.environ.get("DURER_DEBUG"):
            traceback.print_exception(kind, value, tb)
        app = QApplication.instance()
        if app is None or QApplication.platformName() in ("offscreen", "minimal"):
            return
        try:
            QMessageBox.critical(app.activeWindow(), "Unexpected error",
                                 f"Something went wrong that should not have:\n\n{line}\n\n"
                                 "The window is still usable; please report this.")
        except Exception:       # noqa: BLE001 - the hook must never raise
            pass
    sys.excepthook = hook
