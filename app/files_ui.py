"""Models in and out (a mixin of MainWindow): Open, Reload, Open Recent, drops, Save
model as and Export.

A file that fails to load shows a message box with the loader's message and changes
nothing; the dialogs are opened through small methods (_ask_open_path,
_ask_save_path) so tests can replace them.
"""

from __future__ import annotations

import os

from PySide6.QtWidgets import QFileDialog

import durer_core as dc

from . import settings as prefs
from .messages import describe_file_error
from .state import LOAD_ERRORS, MODEL_SUFFIXES, Scene

MODEL_FILTER = ("Models (" + " ".join("*" + s for s in MODEL_SUFFIXES) + ");;"
                "All files (*)")
EXPORT_FILTER = "PNG image (*.png);;SVG drawing (*.svg);;PDF document (*.pdf)"
#: save_model writes the tagged format only, so the dialog offers only its suffixes.
SAVE_FILTER = "Dürer models (*.durer *.txt)"
SAVE_SUFFIXES = (".durer", ".txt")


class FilesMixin:
    """Expects MainWindow's scene, _persist, paper, keep_coords_action, recent_menu,
    _adopt, _announce_placement, _update_title and _error."""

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

    # -- out ------------------------------------------------------------------------
    def save_model_as(self, path: str) -> bool:
        """Write the displayed (placed and rotated) model in the tagged format: a
        name without a suffix gets .durer, any other suffix is refused (the core
        writes only the tagged format, whatever the name says)."""
        suffix = os.path.splitext(path)[1]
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
