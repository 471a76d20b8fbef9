"""The window's controls: actions, menus, the toolbar with its step and plane boxes.

Controls builds them on a QMainWindow and wires each one to what carries it out: the
controller, the paper, the player or the room's panel directly, and the window (the
Intents below) only for what needs it: a dialog, the settings, a Rotate click's
moving look, the status bar.  It keeps no state of its own:
show() makes every tick, box and label say what the controller holds.  Each action is
added to the window itself too, so its shortcut works even when the menus and
toolbars are hidden.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Protocol

from PySide6.QtCore import QSize, Qt
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QAbstractButton, QComboBox, QLabel, QMainWindow, QMenu, QStyle, QToolBar

import durer_core as dc

from .components import options as opts
from .components.controller import Controller
from .icons import standard_icon, turn_icon
from .stepbox import MIN_STEP, StepBox

if TYPE_CHECKING:
    from .graphpaper import GraphPaper
    from .overlay import Overlay
    from .play import Player
    from .roompanel import RoomPanel

#: The plane selector's tooltips, for the toolbar box and the Rotate menu.
PLANE_TIPS = {
    "xy": "xy: about the line of sight (Exercise 3.7)",
    "yz": "yz: about the horizontal axis, tipping toward or away from you",
    "xz": "xz: about the vertical axis, turning left or right",
}

# What a positive step does to the picture.  x is mirrored in the picture (X grows
# leftward as x grows), so "from x toward y" is clockwise on screen.
TURN = {
    "xy": ("turns the picture clockwise", "turns the picture counter-clockwise"),
    "yz": ("tips the top away from you (the front rises)",
           "tips the top toward you (the front sinks)"),
    "xz": ("swings the front to the left (the left side goes back)",
           "swings the front to the right (the right side goes back)"),
}


#: Help > Keyboard shortcuts: the documentation's table (docs/window.md, Keyboard), row by row;
#: tests/app/test_window_menus.py checks the two say the same.  The options' keys
#: and names come from their rows (app/components/options.py); a row with a shortcut that is not
#: placed here gets a line of its own at the end.
_LAYOUT = (
    (("Ctrl+O", "Open model…"), ("R / Shift+R", "Rotate +step / −step")),
    (("F5", "Reload"), ("Space", "Play / Pause")),
    (("Ctrl+Shift+O", "Add model…"), ("halo", "squares")),
    (("Ctrl+Shift+S", "Save model as…"), ("Ctrl+R", "Reset rotation")),
    (("Ctrl+E", "Export picture…"), ("Ctrl+F", "Frame model")),
    (("Ctrl+0", "Fit"), ("Ctrl+Shift+W", "Window and planes…")),
    (("Ctrl+1", "True scale"), ("dots", "segments")),
    (("Ctrl++ (or Ctrl+=) / Ctrl+−", "Zoom in / out"), ("Ctrl+Q", "Quit")),
    (("F6", "Reload the compared renderer"), ("error",)),
)


def _keyboard() -> tuple:
    def cell(c):
        return opts.keyboard_cell(*c) if c[0] in opts.BY_KEY else c
    rows = [(*cell(left), *cell(right)) for left, right in _LAYOUT]
    placed = {k for row in _LAYOUT for c in row for k in c if k in opts.BY_KEY}
    rest = [o.key for o in opts.OPTIONS if o.shortcut and o.key not in placed]
    rows += [("", "", *opts.keyboard_cell(k)) for k in rest]
    return tuple(rows)


KEYBOARD = _keyboard()


def keyboard_html() -> str:
    """KEYBOARD as an HTML table, keys in bold."""
    nowrap = "style='white-space:nowrap'"      # no key or command breaks over two lines
    rows = "".join(
        "<tr>" + "".join(f"<td {nowrap}><b>{k}</b></td><td {nowrap}>{c}</td><td>&nbsp;&nbsp;</td>"
                         for k, c in ((r[0], r[1]), (r[2], r[3]))) + "</tr>"
        for r in KEYBOARD)
    return (f"<table cellspacing='4'>{rows}</table><p>Keys work wherever the focus is, "
            "except while you type in a text box; in the step box, Return (or Escape, "
            "which drops what you typed) gives the keyboard back to the paper.</p>"
            "<p>In the room (View ▸ Show the room; click "
            "it first), <b>arrows</b> and <b>Page Up/Down</b> move the models in x, y "
            "and z, with <b>Shift</b> finely.</p>")


class Intents(Protocol):
    """What the controls ask of the window (MainWindow implements it): what needs a
    dialog, the user's settings (the recent files, the folders), the moving look of a
    Rotate click, or the window itself.  Everything else goes straight to the
    controller, the paper, the player or the room's panel."""

    def open_dialog(self) -> None: ...
    def open_model(self, path: str) -> bool: ...
    def clear_recent(self) -> None: ...
    def add_dialog(self) -> None: ...
    def save_dialog(self) -> None: ...
    def export_dialog(self) -> None: ...
    def close(self) -> bool: ...
    def feature_angle_dialog(self) -> None: ...
    def squares_dialog(self) -> None: ...
    def view_dialog(self) -> None: ...
    def rotate_step(self, sign: int = +1, count: int = 1) -> bool: ...
    def about(self) -> None: ...
    def trade_dialog(self) -> None: ...
    def shortcuts_help(self) -> None: ...
    def say(self, message: str) -> None: ...
    def focus_paper(self) -> None: ...
    def show_controls(self) -> None: ...
    def compare_dialog(self) -> None: ...


class Controls:
    """Builds open_action, reload_action, ..., the menus, `toolbar`, `step_box` and
    `plane_box` on `window`; their signals call `controller`, `paper`, `player` and
    `room` where these carry the command out, `intents` where the window must."""

    def __init__(self, window: QMainWindow, intents: Intents, controller: Controller,
                 paper: GraphPaper, player: Player, room: RoomPanel, overlay: Overlay) -> None:
        self._window = window
        self._intents = intents
        self._controller = controller
        self._paper = paper
        self._player = player
        self._room = room
        self._overlay = overlay
        self._make_actions()
        self._make_menus()
        self._make_toolbar()

    def _action(self, text: str, slot, shortcut=None, tip: str = "", icon=None,
                checkable: bool = False) -> QAction:
        a = QAction(text, self._window)
        if shortcut is not None:
            a.setShortcut(QKeySequence(shortcut))
        if icon is not None:
            a.setIcon(standard_icon(icon))
        a.setCheckable(checkable)
        if tip:
            a.setToolTip(tip)
            a.setStatusTip(tip)
        (a.toggled if checkable else a.triggered).connect(slot)
        self._window.addAction(a)     # shortcuts work even when menus and toolbars are hidden
        return a

    def _make_actions(self) -> None:
        i, c, paper, sp = self._intents, self._controller, self._paper, QStyle.StandardPixmap
        suffixes = ", ".join(dc.MODEL_SUFFIXES)
        self.open_action = self._action("&Open model…", i.open_dialog,
                                        QKeySequence.StandardKey.Open,
                                        f"Open a model file ({suffixes})",
                                        sp.SP_DialogOpenButton)
        self.add_action = self._action("&Add model…", i.add_dialog, "Ctrl+Shift+O",
                                       "Add another model file to the scene, moved like "
                                       "the first so that the files' positions hold "
                                       "(Exercise 3.1(a))")
        self.reload_action = self._action("Reloa&d", c.reload, "F5",
                                          "Read the scene's files again (after editing them)",
                                          sp.SP_BrowserReload)
        self.save_action = self._action("&Save model as…", i.save_dialog,
                                        QKeySequence.StandardKey.SaveAs,
                                        "Write the model as displayed (placed and rotated) "
                                        "in the tagged .durer format", sp.SP_DialogSaveButton)
        self.export_action = self._action("&Export picture…", i.export_dialog, "Ctrl+E",
                                          "Save the picture square as PNG, SVG or PDF "
                                          "(SVG and PDF at true scale)")
        self.quit_action = self._action("&Quit", i.close, "Ctrl+Q")
        # issue 29: a renderer of one's own, drawn over the reference (app/overlay.py)
        self.compare_action = self._action(
            "&Compare with a renderer…", i.compare_dialog, None,
            "Draw the segments of your own render(vertices, edges, view) over the "
            "picture, coloured by their distance from the exact answer (loading it runs "
            "its code)")
        self.reload_renderer_action = self._action(
            "Reload the compared re&nderer", self._overlay.reload, "F6",
            "Load the compared renderer's file again (after editing it) and draw its "
            "answer")
        self.stop_comparing_action = self._action(
            "Stop com&paring", self._overlay.stop_comparing, None,
            "Draw the picture alone again")
        self.show_compare(None)

        self.fit_action = self._action("&Fit", paper.fit_picture, "Ctrl+0",
                                       "Fit the picture square to the window")
        self.true_scale_action = self._action("&True scale", paper.true_scale, "Ctrl+1",
                                              "1:1 — 10 mm on the paper measure 10 mm "
                                              "on your screen")
        self.zoom_in_action = self._action("&Zoom in", lambda: paper.zoom_by(1.25),
                                           QKeySequence.StandardKey.ZoomIn)
        # Ctrl+= too: "+" is Shift+= on most keyboards, and people press Ctrl+=
        self.zoom_in_action.setShortcuts(
            QKeySequence.keyBindings(QKeySequence.StandardKey.ZoomIn)
            + [QKeySequence("Ctrl+=")])
        self.zoom_out_action = self._action("Zoom &out", lambda: paper.zoom_by(0.8),
                                            QKeySequence.StandardKey.ZoomOut)
        self._make_option_actions()
        self.squares_n_action = self._action("Graph-paper s&quares…", i.squares_dialog, None,
                                             "How many squares along the picture's side "
                                             "the graph-paper method fills")
        self.feature_angle_action = self._action("Feature &angle…", i.feature_angle_dialog,
                                                 None, "The largest angle between two faces' "
                                                 "normals (0 flat, 90 a cube's edge) at "
                                                 "which their edge is hidden")
        self.frame_action = self._action("F&rame model", c.frame, "Ctrl+F",
                                         "Move the model (translate only) so that it sits "
                                         "in front of the eye and fills ~80 % of the window")
        self.keep_coords_action = self._action(
            "&Keep file coordinates", c.set_keep_file_coordinates,
            tip="Draw models where their files put them, even behind the eye "
                "(no automatic placement)", checkable=True)
        self.view_action = self._action("Window and &planes…", i.view_dialog,
                                        "Ctrl+Shift+W",
                                        "Edit the window, the near and far planes and the "
                                        "picture's size")
        self.rotate_plus_action = self._action("&Rotate +step", lambda: i.rotate_step(+1),
                                               "R")
        self.rotate_minus_action = self._action("Rotate −st&ep", lambda: i.rotate_step(-1),
                                                "Shift+R")
        # in xy, +step turns the picture clockwise (x is mirrored in the picture)
        self.rotate_plus_action.setIcon(turn_icon(clockwise=True))
        self.rotate_minus_action.setIcon(turn_icon(clockwise=False))
        self.play_action = self._action("&Play", self._player.toggle, "Space",
                                        "Animate: one +step per tick, about 30 a second",
                                        sp.SP_MediaPlay)
        self.reset_rotation_action = self._action("Reset ro&tation", c.reset,
                                                  "Ctrl+R", "Return to the loaded pose")
        self.reset_observer_action = self._action("Reset o&bserver", self._room.reset_observer, None,
                                                  "Look at the room from Figure 3.7(a)'s "
                                                  "pose again")
        self.reset_position_action = self._action("Reset pos&ition", c.reset_position, None,
                                                  "Undo the moves made with the arrow keys "
                                                  "in the room (Inline Exercise 3.1)")
        self.trade_action = self._action("Measure the &trade…", i.trade_dialog, None,
                                         "Time the scene on screen in every strategy and "
                                         "precision and compare each with exact")
        self.about_action = self._action("&About Dürer", i.about)
        self.shortcuts_action = self._action("&Keyboard shortcuts", i.shortcuts_help,
                                             tip="The keys of every command")

    def _make_option_actions(self) -> None:
        """One action per toggle of the table (self.KEY_action, checkable) and one
        group per choice (self.KEY_actions, value -> action), each wired to
        set_option(key, value); none for a row with no menu entry."""
        self.option_actions: dict[str, QAction] = {}
        self.choice_actions: dict[str, dict[str, QAction]] = {}
        for row in opts.OPTIONS:
            if row.section is None:
                continue
            if not row.is_choice:
                a = self._action(row.text, lambda on, k=row.key: self.set_option(k, on),
                                 row.shortcut, row.tip, checkable=True)
                self.option_actions[row.key] = a
                setattr(self, f"{row.key}_action", a)
                continue
            group = QActionGroup(self._window)
            actions: dict[str, QAction] = {}
            tips = row.value_tips or ("",) * len(row.values)
            for value, name, tip in zip(row.values, row.menu_names(), tips, strict=True):
                # triggered, not toggled: it comes once the group has moved the tick,
                # so a refusal can put the tick back (show) cleanly
                a = QAction(name, self._window)
                a.setCheckable(True)
                if tip:
                    a.setToolTip(tip)
                    a.setStatusTip(tip)
                a.triggered.connect(
                    lambda _on=False, k=row.key, v=value: self.set_option(k, v))
                self._window.addAction(a)
                group.addAction(a)
                actions[value] = a
            self.choice_actions[row.key] = actions
            setattr(self, f"{row.key}_actions", actions)

    def set_option(self, key: str, value: object) -> bool:
        """A row of the options' table (app/components/options.py): a toggle or a
        choice, asked of the controller; then every tick again, since a choice's group
        moved its tick before asking (a refusal puts the old one back).  False when
        the controller refused it."""
        ok = self._controller.set_option(key, value)
        self._intents.show_controls()
        return ok

    def _add_options(self, menu: QMenu, section: str, after: dict) -> None:
        """The table's rows of `section`, in its order: a toggle's action, a choice's
        submenu; `after[key]`: the actions that follow a row (Feature angle…)."""
        shared: dict[str, QMenu] = {}       # a submenu rows share (Arithmetic)
        for row in opts.OPTIONS:
            if row.section != section:
                continue
            if row.is_choice:
                sub = shared.get(row.submenu) if row.submenu else None
                if sub is None:
                    sub = menu.addMenu(row.submenu or row.text)
                    sub.setToolTipsVisible(True)
                    if row.submenu:
                        shared[row.submenu] = sub
                        self.submenus[row.submenu] = sub
                else:
                    sub.addSeparator()
                for a in self.choice_actions[row.key].values():
                    sub.addAction(a)
            else:
                menu.addAction(self.option_actions[row.key])
            for a in after.get(row.key, ()):
                menu.addAction(a)

    def _make_menus(self) -> None:
        self.submenus: dict[str, QMenu] = {}       # by their text: "&Arithmetic"
        mb = self._window.menuBar()
        m = mb.addMenu("&File")
        m.addAction(self.open_action)
        self.recent_menu = QMenu("Open Recen&t", self._window)
        m.addMenu(self.recent_menu)
        self.models_menu = QMenu("&Models", self._window)
        self.models_menu.setToolTipsVisible(True)
        m.addMenu(self.models_menu)
        m.addAction(self.add_action)
        self.remove_menu = QMenu("Remo&ve model", self._window)
        m.addMenu(self.remove_menu)
        m.addAction(self.reload_action)
        m.addSeparator()
        m.addAction(self.compare_action)
        m.addAction(self.reload_renderer_action)
        m.addAction(self.stop_comparing_action)
        m.addSeparator()
        m.addAction(self.save_action)
        m.addAction(self.export_action)
        m.addSeparator()
        m.addAction(self.quit_action)

        m = mb.addMenu("&View")
        for a in (self.fit_action, self.true_scale_action, self.zoom_in_action,
                  self.zoom_out_action):
            m.addAction(a)
        after = {"features": [self.feature_angle_action], "squares": [self.squares_n_action],
                 "room": [self.reset_observer_action, self.reset_position_action]}
        m.addSeparator()
        self._add_options(m, "look", after)
        m.addSeparator()
        m.addAction(self.frame_action)
        m.addAction(self.keep_coords_action)
        m.addAction(self.view_action)
        self._add_options(m, "view", after)
        m.addSeparator()
        self._add_options(m, "room", after)

        m = mb.addMenu("&Rotate")
        for a in (self.rotate_plus_action, self.rotate_minus_action, self.play_action,
                  self.reset_rotation_action):
            m.addAction(a)
        self.plane_menu_actions: dict[str, QAction] = {}
        group = QActionGroup(self._window)
        m.addSeparator()
        for p in dc.PLANES:
            # the mnemonic: the plane's second letter, xz's first (xy, yz, xz: y, z, x)
            k = 0 if p == "xz" else 1
            a = QAction(f"Plane {p[:k]}&{p[k:]}", self._window)
            a.setCheckable(True)
            a.setToolTip(PLANE_TIPS[p])
            a.toggled.connect(lambda on, p=p: self._plane_ticked(on, p))
            group.addAction(a)
            m.addAction(a)
            self.plane_menu_actions[p] = a

        m = mb.addMenu("&Tools")
        m.addAction(self.trade_action)

        m = mb.addMenu("&Help")
        m.addAction(self.shortcuts_action)
        m.addAction(self.about_action)

        # right-click on the paper
        self.paper_menu = QMenu(self._window)
        for a in (self.fit_action, self.true_scale_action, self.frame_action,
                  self.export_action):
            self.paper_menu.addAction(a)

    def _plane_ticked(self, on: bool, plane: str) -> None:
        if on:
            self._controller.set_plane(plane)

    def _make_toolbar(self) -> None:
        from .style import keep_width
        tb = QToolBar("Main", self._window)
        tb.setObjectName("main-toolbar")
        tb.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        tb.setIconSize(QSize(18, 18))
        tb.addAction(self.open_action)
        tb.addAction(self.reload_action)
        tb.addSeparator()
        tb.addAction(self.rotate_minus_action)
        tb.addAction(self.rotate_plus_action)
        tb.addWidget(QLabel(" step "))
        self.step_box = StepBox(self._window)
        self.step_box.setSingleStep(0.01)
        self.step_box.setToolTip(f"The angle of one Rotate click, in radians, from "
                                 f"{MIN_STEP:g} to 2π (Exercise 3.7 suggests 0.05); "
                                 "Return gives the keyboard back to the paper")
        self.step_box.valueChanged.connect(self._controller.set_step)
        self.step_box.refused.connect(self._intents.say)
        self.step_box.returned.connect(self._intents.focus_paper)
        tb.addWidget(self.step_box)
        tb.addWidget(QLabel("  plane "))
        self.plane_box = QComboBox(self._window)
        for n, p in enumerate(dc.PLANES):
            self.plane_box.addItem(p)
            self.plane_box.setItemData(n, PLANE_TIPS[p], Qt.ItemDataRole.ToolTipRole)
        self.plane_box.setToolTip("The plane the Rotate buttons turn the model in")
        self.plane_box.currentTextChanged.connect(self._controller.set_plane)
        tb.addWidget(self.plane_box)
        tb.addSeparator()
        tb.addAction(self.play_action)
        play = tb.widgetForAction(self.play_action)
        assert isinstance(play, QAbstractButton)         # a QToolButton
        keep_width(play, ("Play", "Pause"))   # no shift
        tb.addAction(self.reset_rotation_action)
        tb.addSeparator()
        tb.addAction(self.fit_action)
        tb.addAction(self.true_scale_action)
        self._window.addToolBar(tb)
        self.toolbar = tb

    # -- reflecting the controller ------------------------------------------------------
    def show(self, controller: Controller, playing: bool, room_shown: bool = False) -> None:
        """Make every control say what `controller` holds (and whether the window shows
        the room).  Signals are blocked while a box or a tick is set, so nothing is
        asked of the controller again."""
        options = controller.options
        for key, a in self.option_actions.items():
            _set_checked(a, options[key])
        for key, actions in self.choice_actions.items():
            _tick_one(actions, options[key])
        self.reset_observer_action.setEnabled(room_shown)
        self.reset_position_action.setEnabled(bool(controller.state.moved.any()))
        _tick_one(self.plane_menu_actions, controller.plane)
        _set_checked(self.keep_coords_action, controller.keep_file_coordinates)
        self._show_scene(controller.state.names)
        if self.plane_box.currentText() != controller.plane:
            self.plane_box.blockSignals(True)
            self.plane_box.setCurrentText(controller.plane)
            self.plane_box.blockSignals(False)
        if abs(self.step_box.value() - controller.step) > 1e-12:
            self.step_box.blockSignals(True)
            self.step_box.setValue(controller.step)
            self.step_box.blockSignals(False)
        plus, minus = TURN[controller.plane]
        self.rotate_plus_action.setToolTip(
            f"Rotate by +step in {controller.plane} (R): {plus}")
        self.rotate_minus_action.setToolTip(
            f"Rotate by −step in {controller.plane} (Shift+R): {minus}")
        for a in (self.rotate_plus_action, self.rotate_minus_action):
            a.setStatusTip(a.toolTip())
        # the cube has no file
        self.reload_action.setEnabled(any(e.path for e in controller.state.entries()))
        self.play_action.setText("&Pause" if playing else "&Play")
        self.play_action.setIcon(standard_icon(
            QStyle.StandardPixmap.SP_MediaPause if playing
            else QStyle.StandardPixmap.SP_MediaPlay))

    def show_compare(self, name: str | None) -> None:
        """File ▸ Reload the compared renderer and Stop comparing: for `name` (the
        renderer compared, "examples/mine.py:render"), greyed out with none."""
        self.reload_renderer_action.setEnabled(name is not None)
        self.stop_comparing_action.setEnabled(name is not None)
        tip = (f"Load {name} again (after editing it) and draw its answer" if name
               else "Load the compared renderer's file again (after editing it)")
        self.reload_renderer_action.setToolTip(tip)
        self.reload_renderer_action.setStatusTip(tip)

    def _show_scene(self, names: list[str]) -> None:
        """File > Remove model: one entry per model of the scene (greyed out when it
        is the only one: there is always something to draw)."""
        if getattr(self, "_scene_names", None) == names:
            return
        self._scene_names = list(names)
        m = self.remove_menu
        m.clear()
        for k, name in enumerate(names):
            a = m.addAction(f"&{k + 1}  {_literal(name)}" if k < 9 else _literal(name))
            a.setEnabled(len(names) > 1)
            a.triggered.connect(lambda _=False, k=k: self._controller.remove(k))
        m.setEnabled(len(names) > 1)

    def commit_step(self) -> None:
        """Use the angle the box shows, even if the user typed it without Enter (a
        toolbar click takes no focus, so the box would not commit it by itself)."""
        self.step_box.commit()     # emits valueChanged -> set_step, if changed

    def show_recent(self, files: list[str]) -> None:
        """File > Open Recent: `files`, newest first; those gone since are greyed out."""
        m = self.recent_menu
        m.clear()
        for n, path in enumerate(files, 1):
            exists = os.path.isfile(path)
            label = f"&{n}  {_literal(os.path.basename(path))}" + ("" if exists else "  (missing)")
            a = m.addAction(label)
            a.setToolTip(path)
            a.setStatusTip(path)
            a.setData(path)
            a.setEnabled(exists)
            a.triggered.connect(lambda _=False, p=path: self._intents.open_model(p))
        if not files:
            m.addAction("(no recent files)").setEnabled(False)
        m.addSeparator()
        clear = m.addAction("&Clear list")
        clear.setEnabled(bool(files))
        clear.triggered.connect(self._intents.clear_recent)


    def show_models(self, entries: list[tuple[str, str]]) -> None:
        """File > Models: the shelf, as (label, path); each opens like a recent file."""
        m = self.models_menu
        m.clear()
        for label, path in entries:
            a = m.addAction(_literal(label))
            a.setToolTip(path)
            a.setStatusTip(path)
            a.setData(path)
            a.triggered.connect(lambda _=False, p=path: self._intents.open_model(p))
        if not entries:
            m.addAction("(no models found)").setEnabled(False)


def _literal(name: str) -> str:
    """`name` as a menu shows it: a file "R&D.obj" must not lose its '&' to a mnemonic."""
    return name.replace("&", "&&")


def _tick_one(actions: dict[str, QAction], key: str) -> None:
    """Tick actions[key] and untick the others.  Not blocked: a blocked action would
    not tell its group either; the precision slots listen to `triggered`, which
    setChecked does not emit, and a plane that is already the controller's changes
    nothing.  The right one first: its group then unticks the others."""
    actions[key].setChecked(True)
    for k, a in actions.items():
        if a.isChecked() != (k == key):
            a.setChecked(k == key)


def _set_checked(action: QAction, on: bool) -> None:
    """Tick or untick without emitting toggled: the controller already holds `on`."""
    if action.isChecked() != bool(on):
        action.blockSignals(True)
        action.setChecked(bool(on))
        action.blockSignals(False)
