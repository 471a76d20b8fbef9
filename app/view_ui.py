"""Placement, the view and the precision (a mixin of MainWindow): Frame model, Keep
file coordinates, Window and planes..., Precision.

Each change is made on a copy of the scene and adopted only if the core can draw it,
so a refused view or precision changes nothing on screen.
"""

from __future__ import annotations

from PySide6.QtWidgets import QDialog

import durer_core as dc

from . import settings as prefs
from .dialogs import ViewDialog
from .statusbar import format_offset


class ViewMixin:
    """Expects MainWindow's scene, _persist, keep_coords_action, precision_actions,
    _adopt and statusBar()."""

    # -- placement ------------------------------------------------------------------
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
