"""The window's actions, menus and toolbars (a mixin of MainWindow).

Each action is added to the window itself too, so its shortcut works even when the
menus and toolbars are hidden.  The slots are MainWindow's methods (app/window.py and
its other mixins); this module only builds and wires.
"""

from __future__ import annotations

import math

from PySide6.QtCore import QSize, Qt
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QComboBox, QLabel, QMenu, QStyle, QToolBar

import durer_core as dc

from . import settings as prefs
from .icons import standard_icon, turn_icon
from .stepbox import StepBox

#: The plane selector's tooltips, for the toolbar box and the Rotate menu.
PLANE_TIPS = {
    "xy": "xy: about the line of sight (Exercise 3.7)",
    "yz": "yz: about the horizontal axis, tipping toward or away from you",
    "xz": "xz: about the vertical axis, turning left or right",
}


class ActionsMixin:
    """Builds open_action, reload_action, ..., the menus, the toolbar, step_box and
    plane_box.  Expects the MainWindow methods the actions call."""

    def _action(self, text: str, slot, shortcut=None, tip: str = "", icon=None,
                checkable: bool = False) -> QAction:
        a = QAction(text, self)
        if shortcut is not None:
            a.setShortcut(QKeySequence(shortcut))
        if icon is not None:
            a.setIcon(standard_icon(icon))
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
            a.setToolTip(PLANE_TIPS[p])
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
            self.plane_box.setItemData(i, PLANE_TIPS[p], Qt.ItemDataRole.ToolTipRole)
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
