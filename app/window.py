"""The main window: a thin shell around the controller (app/components/controller.py).

It builds the controls (app/actions.py), the canvas (app/graphpaper.py), the room's
panel (app/roompanel.py), the status bar (app/statusbar.py) and the dialogs
(app/dialogs.py), and shows what the controller announces, through the Qt signals of
app/adapter.py.  The controls ask the controller, the paper, the player and the room's
panel directly; the window does only what needs it (actions.Intents: the dialogs, the
recent files, a Rotate click's moving look, the status bar).  It holds no model, pose
or view of its own.

    from_model(model)    a window showing a dc.Model as if opened from a file
    rotate_step(sign)    one Rotate click: render and show

While the picture moves (Play's ticks, a held Rotate key's repeats, a drag or the
wheel in the room) and View ▸ Fast look while moving is on, the canvases paint the
fast look (app/layers.py); REST_MS after the last such step they paint the full
picture again.  A single click or step is never moving: it is drawn in full at once.
    current_drawing()    the dc.Drawing on screen
    paper.item_tooltip_at(scene_pos)   what hovering there shows (mm, y up), or None
"""

from __future__ import annotations

import os
import time
from typing import Any, Callable, Iterable

from PySide6.QtCore import QByteArray, QEvent, QObject, QPoint, QPointF, QRect, QSize, Qt, QTimer
from PySide6.QtGui import QCloseEvent
from PySide6.QtWidgets import QApplication, QInputDialog, QMainWindow, QMessageBox, QSplitter, QWidget

import durer_core as dc

from . import dialogs, tradedialog, version, wrapping
from . import settings as prefs
from .actions import Controls, keyboard_html
from .adapter import ControllerSignals
from .components import options as opts
from .components import shelf
from .components.controller import Changed, Controller, Note, Picture, Refusal
from .components.formats import EXPORT_FILTER, MODEL_FILTER, SAVE_FILTER
from .components.memory import fix_mmap_threshold, no_huge_page_advice
from .components.options import DEFAULT_SQUARES
from .components.viewstate import SQUARES_RANGE
from .dialogs import ViewDialog
from .excepthook import install_excepthook, last_resort_hook
from .graphpaper import GraphPaper
from .overlay import CompareDialog, Overlay
from .play import FrameClock, Player
from .roompanel import RoomPanel
from .statusbar import StatusBar, StatusFields
from .worker import QtRunner

__all__ = ["MainWindow", "install_excepthook", "last_resort_hook", "SAVE_FILTER",
           "restore_preferences"]

APP_NAME = "Dürer"
#: The first window's size, when the screen has room for it.
DEFAULT_SIZE = QSize(1100, 820)
#: The full picture comes back this long after the last moving step (ms): longer
#: than a held key's auto-repeat interval and than Play's tick.
REST_MS = 250
#: Room left for the window manager's frame and title bar, which Qt only knows once
#: the window is shown (showEvent then corrects what was too much).
FRAME_ALLOWANCE = QSize(16, 48)


def fit_size(want: QSize, available: QSize, frame: QSize = FRAME_ALLOWANCE) -> QSize:
    """`want`, made smaller where it and `frame` would not fit in `available`."""
    return QSize(max(1, min(want.width(), available.width() - frame.width())),
                 max(1, min(want.height(), available.height() - frame.height())))


def fit_rect(frame: QRect, available: QRect) -> QRect:
    """Where a window whose frame is `frame` goes so that all of it is in `available`:
    moved in, and shrunk only when it is bigger."""
    w = min(frame.width(), available.width())
    h = min(frame.height(), available.height())
    x = min(max(frame.x(), available.x()), available.right() + 1 - w)
    y = min(max(frame.y(), available.y()), available.bottom() + 1 - h)
    return QRect(x, y, w, h)


def restore_preferences(controller: Controller) -> tuple:
    """Give `controller` the user's saved choices, Keep file coordinates, Rotate plane
    and step (app/settings.py, each checked), drawn once; the keys of the preferences
    that could not be read (their defaults are used)."""
    start = prefs.read_start()
    if start.keep_file_coordinates != controller.keep_file_coordinates:
        controller.set_keep_file_coordinates(start.keep_file_coordinates)
    controller.set_choices(start.choices)
    controller.set_plane(start.plane)
    controller.set_step(start.step)
    return start.reset


class MainWindow(QMainWindow):
    """controller : what to show (default: the book's cube, unmoved)
    persist       : read and write the user's settings (recent files, last folder,
                    the display options, the Rotate plane and step, window geometry);
                    off for --snapshot
    restore       : with persist, give the controller the saved options first
                    (restore_preferences()); the command line does it itself, then
                    applies its flags, which are not saved
    reset         : preference keys found unreadable already (said in the status bar)
    choices       : the saved choices (with the command line's flags) to draw once the
                    window can show a progress dialog and a refusal; a refused one
                    leaves the controller's and the file as they were
    """

    def __init__(self, controller: Controller | None = None, *, persist: bool = True,
                 restore: bool = True, reset=(), choices=None, parent=None) -> None:
        super().__init__(parent)
        fix_mmap_threshold()            # freed pictures go back to the system (memory.py)
        no_huge_page_advice()           # and fresh arrays cost no compaction (memory.py)
        self._persist = persist
        if controller is None:
            controller = Controller()
        self.controller = controller
        # loading and slow renders run on a worker, the window alive meanwhile
        self.runner = QtRunner(self)
        controller.runner = self._run_job
        #: the canvases' viewports a worker job held still, until its picture is shown
        self._held_viewports: list[QWidget] = []
        self._held_job = 0                       # the last job that held them
        controller.last_resort = True          # a bug in the core is a refusal here
        reset = list(reset)
        if persist and restore:
            reset += restore_preferences(controller)
        #: the choices as saved or as the command line gave them: only what changes
        #: from here on is written (a flag wins for this run and is not saved)
        self._seen = controller.choices
        self._seen_turn = (controller.plane, controller.step)
        self.clock = FrameClock()
        self.player = Player(self, self._tick, self.show_controls)
        self._fitted = False
        # the fast look while moving: the full picture REST_MS after the last step
        self._rest = QTimer(self)
        self._rest.setSingleShot(True)
        self._rest.setInterval(REST_MS)
        self._rest.timeout.connect(self._come_to_rest)
        self._key_repeat = _KeyRepeat(self)

        self.paper = GraphPaper(self)
        # drops land on the window, not on the canvas (which has no use for them)
        self.paper.setAcceptDrops(False)
        self.paper.viewport().setAcceptDrops(False)
        self.setAcceptDrops(True)
        # View > Show the room: the picture and, beside it, the apparatus (issue 15),
        # a panel of its own (app/roompanel.py) with the hover link between the views
        self.splitter = QSplitter(Qt.Orientation.Horizontal, self)
        self.splitter.addWidget(self.paper)
        self.room_panel = RoomPanel(controller, self.paper, self.splitter, self._moving,
                                    lambda: self._key_repeat.repeating, self)
        #: the room's Qt-free state and its view, as the panel holds them
        self.room, self.room_view = self.room_panel.state, self.room_panel.view
        self.splitter.setChildrenCollapsible(False)
        self.splitter.setStretchFactor(0, 1)     # resizing keeps the halves
        self.splitter.setStretchFactor(1, 1)
        self.setCentralWidget(self.splitter)
        bar = StatusBar(self)                      # elides a long message
        self.setStatusBar(bar)
        self.status = StatusFields(bar)
        self.paper.cursor_moved.connect(self.status.update_cursor)
        self.paper.painted.connect(self._painted)
        self.paper.viewport().installEventFilter(self)     # to blank the cursor on leave

        # View > Error against exact, File > Compare with a renderer (issue 29)
        self.overlay = Overlay(self, self.paper, self.statusBar())

        self.controls = Controls(self, self, controller, self.paper, self.player,
                                 self.room_panel, self.overlay)
        self.controls.recent_menu.aboutToShow.connect(self.rebuild_recent_menu)
        self.rebuild_recent_menu()
        self.controls.show_models(shelf.shelf())

        self.signals = ControllerSignals(controller, self)
        self.signals.rendering.connect(lambda r: self.clock.before_render(r.precision))
        self.signals.picture.connect(self._show_picture)
        self.signals.refused.connect(self._show_refusal)
        self.signals.noted.connect(self._show_note)
        self.signals.changed.connect(self._show_change)

        # An explicit minimum keeps the layout from re-imposing its own on every status
        # text change (and lets a small screen shrink the window below the toolbar).
        self.setMinimumSize(480, 320)
        self.resize(self._first_size())
        if persist:
            geometry = prefs.settings().value("geometry")
            if geometry is not None and not (isinstance(geometry, (QByteArray, bytes))
                                             and self.restoreGeometry(geometry)):
                reset.append("geometry")
        # the size chosen here: one set from outside (--snapshot's) is left alone
        self._chosen_size = self.size()
        self.paper.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.paper.customContextMenuRequested.connect(self._paper_menu)
        self._show_picture(controller.picture)
        self._show_change(Changed("options"))
        if choices is not None:
            self._persist = False          # what is drawn now is already in the file
            try:
                controller.set_choices(choices)
            finally:
                self._persist = persist
            self._seen = controller.choices
        if persist and reset:
            prefs.repair(reset)         # the file holds their defaults again
            self.statusBar().showMessage(
                "Preferences that could not be read were reset to their defaults: "
                + ", ".join(reset), 20000)
        self.paper.setFocus()

    def _first_size(self) -> QSize:
        """DEFAULT_SIZE, or less so that the window with its frame fits the screen's
        available geometry (a 1366 x 768 laptop, or a large QT_SCALE_FACTOR)."""
        screen = self.screen()
        if screen is None:
            return DEFAULT_SIZE
        return fit_size(DEFAULT_SIZE, screen.availableGeometry().size(), FRAME_ALLOWANCE)

    def _save_settings(self) -> None:
        """The Rotate plane and step and the choices, those that changed since the
        window started or last saved them (a command-line flag is not saved)."""
        if not self._persist:
            return
        c = self.controller
        (plane, step), self._seen_turn = self._seen_turn, (c.plane, c.step)
        if c.plane != plane:
            prefs.settings().setValue("plane", c.plane)
        if c.step != step:
            prefs.settings().setValue("step", repr(float(c.step)))
        seen, self._seen = self._seen, c.choices
        for key, value in opts.as_dict(c.choices).items():
            if value != getattr(seen, key):
                prefs.write_choice(key, value)

    @classmethod
    def from_model(cls, model: dc.Model, persist: bool = False) -> "MainWindow":
        """A window showing `model` exactly as if it had been opened from a file
        (placed unless Keep file coordinates is on, unrotated, float64)."""
        keep = persist and prefs.keep_file_coordinates()
        return cls(Controller(model, keep_file_coordinates=keep), persist=persist)

    # -- what the controller announces ---------------------------------------------------
    def _show_picture(self, p: Picture) -> None:
        scale_changed = self.paper.picture_scale != p.drawing.scale
        t0 = time.perf_counter()
        self.paper.show_drawing(p.drawing, p.models, p.sources, p.names)
        self.paper.set_halo(p.choices.halo, p.halo)
        self.paper.set_hidden_lines(p.hidden)
        self.paper.show_squares(p.squares, p.names)
        update_s = time.perf_counter() - t0
        if not self.isVisible():
            self.clock.end_busy()         # no repaint will come to end it
        self.clock.drawn(p.render_s, update_s)
        s = p.state
        self._show_counts()
        self.status.update_rotation(s.rotation)
        self.status.update_placement(s.placed_by, s.offset, p.drawing.fill(), s.place_error,
                                     s.moved)
        self.status.update_timing(p.render_s, update_s, p.choices.precision)
        self.status.update_notes(p.notes)
        if scale_changed:
            self.paper.fit_picture()
        self.room_panel.show_picture(p)
        self._release_viewports()
        self.show_title()
        self.show_controls()
        self._show_overlay()
        if p.message:
            self.statusBar().showMessage(p.message, p.timeout_ms)

    def _show_refusal(self, r: Refusal) -> None:
        self.clock.end_busy()              # before a message box waits for the user
        try:
            if r.render_failed:
                self.player.stop()
            self.statusBar().showMessage(r.status, r.timeout_ms)
            if r.title is not None:
                self.error(r.title, r.text)
            self.show_controls()          # a refused precision puts the old tick back
        finally:
            self.clock.end_busy()          # and again, whatever showing it did

    def _show_note(self, n: Note) -> None:
        self.statusBar().showMessage(n.text, n.timeout_ms)

    def _show_change(self, c: Changed) -> None:
        if c.what == "options":
            self.paper.set_dots_visible(self.controller.options["dots"])
            self.paper.set_segments_visible(self.controller.options["segments"])
            self.paper.set_style(self.controller.style)
            self.paper.set_halo(self.controller.options["halo"], self.controller.picture.halo)
            self.room_panel.show_choice()
            self._show_counts()
            self._show_overlay()
        elif c.what == "keep_file_coordinates" and self._persist:
            prefs.set_bool("keep_file_coordinates", self.controller.keep_file_coordinates)
        if c.what in ("plane", "step", "options"):
            self._save_settings()
        self.show_controls()

    # -- issue 29: error against exact, compare with a renderer (app/overlay.py) ------
    def _show_overlay(self) -> None:
        o = self.controller.options
        self.overlay.show(self.controller.picture, o["error"], self.paper.layer.look,
                          o["dots"], o["segments"])

    def compare_dialog(self) -> None:
        """File > Compare with a renderer…: which function (loading it runs it)."""
        dialog = CompareDialog(self.overlay.spec or "", self)
        if dialogs.run(dialog):
            self.overlay.compare_with(dialog.spec())

    def show_compare(self, name: str | None) -> None:
        self.controls.show_compare(name)
        self.show_title()

    def _show_counts(self) -> None:
        p, o = self.controller.picture, self.controller.options
        self.status.update_drawing(p.models, p.drawing, o["dots"], o["segments"],
                                   self.paper.layer.dots_left_out(),
                                   marks=self.room_panel.shown())

    def show_controls(self) -> None:
        """Make every tick, box and label say what the controller holds."""
        self.controls.show(self.controller, self.player.is_playing(), self.room_panel.shown())

    def show_title(self) -> None:
        """The title names the shown scene, where it came from and what is compared."""
        s = self.controller.state
        title = f"{s.name} ({self.controller.origin()}){self.overlay.title_note()} — {APP_NAME}"
        if title != self.windowTitle() and self.isVisible():
            # the title names what the canvas shows: paint the new picture first (a
            # haloed 1e6-edge one takes seconds; the title must not come before it)
            self.paper.viewport().repaint()
        self.setWindowTitle(title)
        if s.path:
            self.setWindowFilePath(s.path)

    def _painted(self, paint_s: float) -> None:
        """A repaint: the first after a new drawing completes its cost ("draw" is the
        canvas update plus painting it; for big models painting is the real cost)."""
        cost = self.clock.painted(paint_s)
        if cost is not None:
            self.status.update_timing(*cost, self.controller.choices.precision)
            self._check_play_speed()

    def _check_play_speed(self) -> None:
        if self.player.is_playing() and self.clock.too_slow_to_play():
            self.player.stop()
            exact = self.controller.choices.precision == "exact"
            self.statusBar().showMessage(
                f"Play stopped: one frame took {self.clock.last_s:.1f} s "
                f"(render and draw) — too slow to animate"
                + (" in exact arithmetic; try float64" if exact else ""), 15000)

    # -- what the window shows -----------------------------------------------------------
    def current_drawing(self) -> dc.Drawing:
        return self.controller.drawing

    # -- what the controls ask of the window (actions.Intents) ------------------------------------------
    def open_dialog(self) -> None:
        start = prefs.last_folder() if self._persist else os.getcwd()
        path = dialogs.ask_open_path(self, start, MODEL_FILTER)
        if path:
            if not self.open_model(path) and self._persist:
                # the next Open starts where the user was looking, even if that file
                # could not be read (they will want its neighbour)
                prefs.set_last_folder(path)

    def open_model(self, path: str) -> bool:
        """Load `path` and show it; on failure a message box, and nothing changes
        (the model, its rotation and placement, the recent list)."""
        if not self.controller.open(path):
            return False
        opened = self.controller.state.path     # set: a file was read
        if self._persist and opened is not None:
            prefs.add_recent_file(opened)
            prefs.set_last_folder(opened)
        self.rebuild_recent_menu()
        self.paper.fit_picture()
        return True

    def add_dialog(self) -> None:
        """File > Add model…: a file joins the scene (Exercise 3.1(a))."""
        start = prefs.last_folder() if self._persist else os.getcwd()
        path = dialogs.ask_open_path(self, start, MODEL_FILTER, "Add model")
        if path:
            self.add_model(path)

    def add_model(self, path: str) -> bool:
        """Add `path` to the scene; on failure a message box, and nothing changes."""
        if not self.controller.add(path):
            return False
        if self._persist:
            prefs.add_recent_file(os.path.abspath(path))
            prefs.set_last_folder(os.path.abspath(path))
        self.rebuild_recent_menu()
        return True

    def rebuild_recent_menu(self) -> None:
        self.controls.show_recent(prefs.recent_files() if self._persist else [])

    def clear_recent(self) -> None:
        prefs.clear_recent_files()
        self.rebuild_recent_menu()

    def save_dialog(self) -> None:
        """Ask for a name, suggesting a new one (cube-rotated.durer) in the last save
        folder; a name with a suffix that is not saved (.obj) is refused with a message
        and the dialog comes back."""
        folder = self._output_folder("save_folder", "export_folder")
        while True:
            stem = dialogs.suggested_stem(self.controller.state, folder,
                                          dc.SAVE_SUFFIXES[0])
            path = dialogs.ask_save_path(self, "Save model as", folder, stem, SAVE_FILTER,
                                         dc.SAVE_SUFFIXES[0])
            if not path:
                return
            folder = os.path.dirname(os.path.abspath(path))
            if self.controller.save(path):
                if self._persist:
                    prefs.set_folder("save_folder", path)
                return
            if os.path.splitext(path)[1].lower() in dc.SAVE_SUFFIXES:
                return        # refused for another reason (a folder, a full disk...)

    def export(self, path: str) -> bool:
        """Export the picture square (app/export.py): .png, .svg or .pdf."""
        from .components.messages import describe_file_error
        from .export import export_picture
        try:
            export_picture(self.paper, path)
        except (OSError, ValueError) as e:
            self.error("Cannot export", describe_file_error(path, e))
            return False
        self.statusBar().showMessage(f"Exported {path}", 5000)
        return True

    def export_dialog(self) -> None:
        folder = self._output_folder("export_folder", "save_folder")
        stem = dialogs.suggested_stem(self.controller.state, folder, ".png")
        path = dialogs.ask_save_path(self, "Export picture", folder, stem, EXPORT_FILTER,
                                     ".png")
        if path and self.export(path) and self._persist:
            prefs.set_folder("export_folder", path)

    def _output_folder(self, own: str, other: str) -> str:
        """The last folder this dialog (or else the other) wrote to, not models/."""
        if not self._persist:
            return os.getcwd()
        s = prefs.settings()
        return dialogs.output_folder(s.value(own, ""), s.value(other, ""), prefs.last_folder())

    def feature_angle_dialog(self) -> None:
        """View > Feature angle…: the largest angle between two faces' normals at which
        their edge is hidden."""
        degrees = dialogs.ask_feature_angle(self, self.controller.feature_angle)
        if degrees is not None:
            self.controller.set_feature_angle(degrees)

    def squares_dialog(self) -> None:
        """View > Graph-paper squares…: how many squares along a side (10 to 1000)."""
        lo, hi = SQUARES_RANGE
        n, ok = QInputDialog.getInt(
            self, "Graph-paper squares", f"Squares along the picture's side ({lo}–{hi}; "
            f"{DEFAULT_SQUARES} makes 1 mm squares on the book's 100 mm picture):",
            self.controller.squares_n, lo, hi, 10)
        if ok:
            self.controller.set_squares_n(n)

    def view_dialog(self) -> None:
        dialog = ViewDialog(self.controller.state.view, self)
        if dialogs.run(dialog):
            self.controller.set_view(dialog.result_view())

    def rotate_step(self, sign: int = +1, count: int = 1) -> bool:
        """What a Rotate click does (`count` clicks at once), with the step the box
        shows: R = plane_rotation(plane, sign * step) @ R, then one render.  A step
        of a held Rotate key after its first (an auto-repeat) is a moving one."""
        return self._step(sign, count, moving=self._key_repeat.repeating)

    def _step(self, sign: int, count: int, moving: bool) -> bool:
        self.controls.commit_step()
        if moving:
            self._moving()
        else:
            self._rest_now()
        return self.controller.rotate(sign, count)

    def _run_job(self, job: Callable[[Any], Any], title: str = "Working…") -> Any:
        """The controller's runner: the job on the worker (QtRunner).  Meanwhile the
        canvas is not repainted (its old frame stays on screen: a haloed 1e6-edge
        frame is not painted twice for one click) and lets its halo plan and arrays
        go (the new plan is made meanwhile); they come back after, if the picture
        stays.  The room view keeps its old frame too (a reduced room of 1e6 edges
        repainted three times while the worker ran: 0.6 s of the GUI thread a click)."""
        viewports = [v for v in (self.paper.viewport(), self.room_view.viewport())
                     if v.updatesEnabled()]
        for viewport in viewports:
            viewport.setUpdatesEnabled(False)
        self._held_viewports += viewports
        self._held_job += 1
        this_job = self._held_job
        self.paper.layer.release_halo()
        try:
            return self.runner(job, title)
        finally:
            self.paper.set_halo(self.controller.options["halo"], self.controller.picture.halo)
            # updates come back once the new picture is shown (_show_picture): enabled
            # before it, the window's repaint went first and the scenes' changes, queued
            # behind it, painted each view again; a job that adopts nothing gets them
            # back on the next turn of the event loop, unless another job holds them by
            # then (a click right after: the paper painted its old frame mid-render)
            QTimer.singleShot(0, lambda: self._release_viewports(this_job))

    def _release_viewports(self, job: int | None = None) -> None:
        """Enable the viewports a worker job held still (all, or only if `job` is
        still the last one that held them)."""
        if job is not None and job != self._held_job:
            return
        held, self._held_viewports = self._held_viewports, []
        if not held:
            return
        # a scene hands its changes to its views two queued calls later: delivered
        # now, while the views still ignore them, they do not come after the one
        # repaint that enabling the viewports asks (which paints everything anyway)
        for scene in (self.paper.scene(), self.room_view.scene()):
            for _ in range(2):
                QApplication.sendPostedEvents(scene, QEvent.Type.MetaCall)
        for viewport in held:
            viewport.setUpdatesEnabled(True)

    # -- the fast look while moving (issue 27) --------------------------------------
    def _moving(self) -> None:
        """The next frames are moving: the fast look, until REST_MS after the last."""
        if not self.controller.options["fast_look"]:
            return
        self.paper.layer.set_fast(True)
        self.room_view.layer.set_fast(True)
        self._rest.start()

    def _come_to_rest(self) -> None:
        # a held key is not asked: its repeats restart the timer, and a release that
        # went to another window must not leave the fast look on
        if self.player.is_playing():
            self._rest.start()            # still moving: a frame slower than REST_MS
            return
        self._rest_now()

    def _rest_now(self) -> None:
        """The full picture at once (a single step), unless Play is moving it."""
        if self.player.is_playing():
            return
        self._rest.stop()
        self.paper.layer.set_fast(False)
        self.room_view.layer.set_fast(False)

    def _tick(self) -> None:
        # a frame still on its way is not joined by another: this tick is skipped
        if self.runner.running:
            return
        # the same path as the button; a refusal stops the animation (_show_refusal)
        if self._step(+1, 1, moving=True):
            self._check_play_speed()         # and again once the repaint is timed

    def say(self, message: str) -> None:
        """A message in the status bar (a refused step)."""
        self.statusBar().showMessage(message, 10000)

    def focus_paper(self) -> None:
        self.paper.setFocus(Qt.FocusReason.OtherFocusReason)

    def shortcuts_help(self) -> None:
        """Help > Keyboard shortcuts: the documentation's table (docs/window.md)."""
        box = QMessageBox(QMessageBox.Icon.NoIcon, f"{APP_NAME} keyboard shortcuts",
                          keyboard_html(), QMessageBox.StandardButton.Close, self)
        box.setTextFormat(Qt.TextFormat.RichText)
        box.open()                        # not modal for the window: keep it beside it
        self._shortcuts_box = box

    def trade_dialog(self) -> None:
        tradedialog.open_trade_dialog(self)

    def about(self) -> None:
        QMessageBox.about(
            self, f"About {APP_NAME}",
            f"<p><b>Dürer</b> {version()}: the test bed of the Dürer renderer of <i>Computer Graphics: "
            "Principles and Practice</i> (3rd ed.), chapter 3.</p>"
            "<p>Every dot and segment is what <tt>durer_core.render()</tt> returned; "
            "hover one to see where it came from.</p>")

    def error(self, title: str, text: str) -> None:
        """A message box: `title`, and `text` wrapped as every message of the window is."""
        # breaks at spaces only, long paths elided in the middle (app/wrapping.py)
        wrapping.show_error(self, title, text)

    # -- Qt overrides ---------------------------------------------------------------------
    def dragEnterEvent(self, event) -> None:
        if _dropped_path(event.mimeData()):
            event.acceptProposedAction()
        else:
            event.ignore()

    def dropEvent(self, event) -> None:
        path = _dropped_path(event.mimeData())
        if path:
            event.acceptProposedAction()
            self.open_model(path)

    def eventFilter(self, watched, event) -> bool:
        if event.type() == QEvent.Type.Leave and watched is self.paper.viewport():
            self.status.update_cursor(None, None)
        return super().eventFilter(watched, event)

    def showEvent(self, event) -> None:
        super().showEvent(event)
        if not self._fitted:
            self._fitted = True
            QTimer.singleShot(0, self._fit_to_screen)      # once the frame is known
            QTimer.singleShot(0, self.paper.fit_picture)   # once the layout has a size

    def _fit_to_screen(self) -> None:
        """Keep the whole frame, status bar included, on the screen's available area
        (a remembered geometry from a bigger screen, or a frame taller than allowed)."""
        screen = self.screen()
        if (screen is None or self.isMaximized() or self.isFullScreen()
                or self.size() != self._chosen_size):
            return
        frame, avail = self.frameGeometry(), screen.availableGeometry()
        want = fit_rect(frame, avail)
        if want == frame:
            return
        extra = frame.size() - self.geometry().size()        # the decorations
        self.resize(max(self.minimumWidth(), want.width() - extra.width()),
                    max(self.minimumHeight(), want.height() - extra.height()))
        self.move(want.topLeft())
        QTimer.singleShot(0, self.paper.fit_picture)

    def _paper_menu(self, pos: QPoint) -> None:
        # through QPointF: PySide6 6.8's stubs read mapToGlobal(QPoint) as a QPointF
        self.controls.paper_menu.popup(QPointF(self.paper.viewport().mapToGlobal(pos)).toPoint())

    def closeEvent(self, event: QCloseEvent) -> None:
        self.runner.cancel()        # a job left running would outlive the window
        # Iterable: the type PySide6 6.8's stubs give, list the newer ones'
        trades: Iterable[tradedialog.TradeDialog] = self.findChildren(tradedialog.TradeDialog)
        for trade in trades:
            trade.runner.cancel()   # and so would the trade dialog's measurement
        self.overlay.close()
        self.player.stop()
        self.clock.end_busy()
        if self._persist:
            prefs.settings().setValue("geometry", self.saveGeometry())
        super().closeEvent(event)


class _KeyRepeat(QObject):
    """Whether a key is held down now (its auto-repeats are arriving): watches the
    application's key events for the window, since a held shortcut's QAction says
    nothing of it.  Auto-repeat presses set it; a real release clears it."""

    def __init__(self, window: QMainWindow) -> None:
        super().__init__(window)
        self._window = window
        self.repeating = False
        app = QApplication.instance()
        assert app is not None, "a window needs its QApplication"
        app.installEventFilter(self)

    def eventFilter(self, watched, event) -> bool:
        kind = event.type()
        if kind in (QEvent.Type.ShortcutOverride, QEvent.Type.KeyPress, QEvent.Type.KeyRelease) \
                and isinstance(watched, QWidget) and watched.window() is self._window:
            if kind != QEvent.Type.KeyRelease:
                self.repeating = event.isAutoRepeat()
            elif not event.isAutoRepeat():
                self.repeating = False
        return False


def _dropped_path(mime) -> str | None:
    """The first local file among the dropped URLs, or None."""
    if not mime.hasUrls():
        return None
    for url in mime.urls():
        if url.isLocalFile() and os.path.isfile(url.toLocalFile()):
            return url.toLocalFile()
    return None
