"""The window's dialogs: View > Window and planes… (the View, validated by the core's
own View), View > Feature angle… (its range said and checked), and the file dialogs
of Open, Save model as and Export.

The window opens every dialog through run(), ask_open_path() and ask_save_path(), so a
test replaces one function instead of a window's private method.
"""

from __future__ import annotations

import os
from typing import cast

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QFileDialog,
    QFormLayout,
    QLabel,
    QLineEdit,
    QMessageBox,
    QPushButton,
    QVBoxLayout,
    QWidget,
)

import durer_core as dc

from . import wrapping
from .components import shelf
from .components.viewfields import view_of_texts

# Each field is labelled with the name its messages use (the core's View says "xmax
# must be greater than xmin"; the command line's --window says XMIN,XMAX,YMIN,YMAX).
_FIELDS = (
    ("xmin", "xmin", "left edge of the window, at z = 1"),
    ("xmax", "xmax", "right edge of the window, at z = 1"),
    ("ymin", "ymin", "bottom edge of the window, at z = 1"),
    ("ymax", "ymax", "top edge of the window, at z = 1"),
    ("near", "near", "nothing nearer than this is drawn (> 0: the eye is at z = 0)"),
    ("far", "far", "nothing farther than this is drawn; empty for no far plane"),
    ("scale", "scale (mm)", "the picture square's side, in millimetres"),
)


def _fmt(x: float | None) -> str:
    """Shortest text that reads back as the same float ("100", "-0.5", "0.001")."""
    if x is None:
        return ""
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


class ViewDialog(QDialog):
    """Edits xmin, xmax, ymin, ymax, near, far (empty = none) and scale.  OK builds a
    dc.View; if the core refuses it, its message is shown and the dialog stays open."""

    error_label: QLabel     # set in __init__, after the edits' slots that clear it

    def __init__(self, view: dc.View, parent=None):
        super().__init__(parent)
        self.setWindowTitle("Window and planes")
        self._view = view
        self.edits: dict[str, QLineEdit] = {}
        form = QFormLayout()
        for key, label, tip in _FIELDS:
            e = QLineEdit(_fmt(getattr(view, key)))
            e.setToolTip(tip)
            e.setPlaceholderText("none" if key == "far" else "")
            e.textEdited.connect(lambda _t: self.error_label.clear())
            self.edits[key] = e
            form.addRow(label, e)
        note = QLabel("The window must be square (xmax − xmin = ymax − ymin).")
        note.setWordWrap(True)          # normal text colour: it must be readable
        self.error_label = QLabel()
        self.error_label.setWordWrap(True)
        self.error_label.setStyleSheet("color: #b00020;")
        self.error_label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                   | QDialogButtonBox.StandardButton.Cancel
                                   | QDialogButtonBox.StandardButton.RestoreDefaults)
        # Return presses OK, also after Restore Defaults took the focus: no button but
        # OK may become the default by being clicked
        for b in buttons.buttons():
            # the box's standard buttons are QPushButtons; buttons() says QAbstractButton
            cast(QPushButton, b).setAutoDefault(False)
        ok = buttons.button(QDialogButtonBox.StandardButton.Ok)
        ok.setDefault(True)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        buttons.button(QDialogButtonBox.StandardButton.RestoreDefaults).clicked.connect(
            self.restore_defaults)
        lay = QVBoxLayout(self)
        lay.addLayout(form)
        lay.addWidget(note)
        lay.addWidget(self.error_label)
        lay.addWidget(buttons)
        # room for a two-line message from the start, and an explicit minimum, so a
        # message does not make the layout resize the dialog under the user's hands
        self.error_label.setMinimumHeight(2 * self.fontMetrics().lineSpacing() + 4)
        self.setMinimumSize(max(360, self.sizeHint().width()), self.sizeHint().height())

    def restore_defaults(self) -> None:
        d = dc.View()
        for key, e in self.edits.items():
            e.setText(_fmt(getattr(d, key)))
        self.error_label.clear()
        self.edits["xmin"].setFocus()      # the keyboard back in the form: Return is OK

    def view(self) -> dc.View:
        """The edited view; raises ValueError with a message for people (the
        command line's --window, --near, --far and --scale read by the same rules)."""
        return view_of_texts({key: e.text() for key, e in self.edits.items()})

    def accept(self) -> None:
        try:
            self._view = self.view()
        except ValueError as e:
            # breaks at spaces only: not inside "1-3" or a number typed
            self.error_label.setText(wrapping.keep_words_whole(str(e)))
            return
        self.error_label.clear()
        super().accept()

    def result_view(self) -> dc.View:
        return self._view


#: The feature angle's range in degrees, both ends included: the one place the dialog
#: reads it from (its prompt, its check and its message).  The core's feature_edges
#: accepts 0 to 180 (issue 26.2) and refuses the rest again.
FEATURE_ANGLE_RANGE = (0.0, 180.0)
FEATURE_ANGLE_PROMPT = ("Hide an edge whose two faces' normals are at most this far "
                        "apart, in degrees from {lo:g} to {hi:g} (0 flat, 90 a cube's "
                        "edge, 180 folded back):")


def parse_feature_angle(text: str) -> float:
    """The angle typed (a decimal point or a comma), in FEATURE_ANGLE_RANGE; a
    ValueError that says the range otherwise (200 is refused, not made 20)."""
    lo, hi = FEATURE_ANGLE_RANGE
    rule = f"the feature angle must be a number of degrees from {lo:g} to {hi:g}"
    try:
        v = dc.parse_decimal(text.strip().removesuffix("°").strip().replace(",", "."))
    except ValueError:
        raise ValueError(f"{rule}, got {text.strip()!r}") from None
    if not lo <= v <= hi:
        raise ValueError(f"{rule}, got {_fmt(v)}")
    return v


class FeatureAngleDialog(QDialog):
    """View > Feature angle…: one number, its range said in the prompt; OK with a
    number outside it shows why and the dialog stays open."""

    error_label: QLabel     # set in __init__, after the edits' slots that clear it

    def __init__(self, degrees: float, parent=None):
        super().__init__(parent)
        self.setWindowTitle("Feature angle")
        lo, hi = FEATURE_ANGLE_RANGE
        prompt = QLabel(FEATURE_ANGLE_PROMPT.format(lo=lo, hi=hi))
        prompt.setWordWrap(True)
        self.edit = QLineEdit(_fmt(degrees))
        self.edit.selectAll()
        self.edit.textEdited.connect(lambda _t: self.error_label.clear())
        self.error_label = QLabel()
        self.error_label.setWordWrap(True)
        self.error_label.setStyleSheet("color: #b00020;")
        self.error_label.setMinimumHeight(2 * self.fontMetrics().lineSpacing() + 4)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                   | QDialogButtonBox.StandardButton.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        lay = QVBoxLayout(self)
        for w in (prompt, self.edit, self.error_label, buttons):
            lay.addWidget(w)
        self._degrees = float(degrees)
        self.setMinimumWidth(380)

    def accept(self) -> None:
        try:
            self._degrees = parse_feature_angle(self.edit.text())
        except ValueError as e:
            self.error_label.setText(wrapping.keep_words_whole(str(e)))
            return
        super().accept()

    def degrees(self) -> float:
        return self._degrees


def ask_feature_angle(parent: QWidget, degrees: float) -> float | None:
    """The feature angle the user chose, or None when they cancelled."""
    dialog = FeatureAngleDialog(degrees, parent)
    return dialog.degrees() if run(dialog) else None


def run(dialog: QDialog) -> bool:
    """Show a modal dialog; True when the user accepted it."""
    return dialog.exec() == QDialog.DialogCode.Accepted


def ask_open_path(parent: QWidget, start: str, filters: str, title: str = "Open model") -> str:
    """The file the user picked to open, or "" when they cancelled."""
    path, _ = QFileDialog.getOpenFileName(parent, title, start, filters)
    return path


def ask_save_path(parent: QWidget, title: str, folder: str, stem: str, filters: str,
                  default_suffix: str) -> str:
    """The file the user picked to write, or "".  A name typed without a suffix gets
    the one of the filter they picked (else `default_suffix`); the dialog asked about
    replacing the name as typed, so a final name that exists is asked about here, in
    the same words (No: back to the dialog)."""
    start = os.path.join(folder, _safe_stem(stem) + default_suffix)
    while True:
        path, chosen = QFileDialog.getSaveFileName(parent, title, start, filters)
        if not path or os.path.splitext(path)[1]:
            return path
        star = chosen.find("*.")
        if star >= 0:
            end = min(i for i in (chosen.find(" ", star), chosen.find(")", star),
                                  len(chosen)) if i >= 0)
            path += chosen[star + 1:end]
        else:
            path += default_suffix
        if not os.path.exists(path) or confirm_replace(parent, title, path):
            return path
        start = path


def confirm_replace(parent: QWidget, title: str, path: str) -> bool:
    """Qt's own question for a name that exists: True to replace it."""
    answer = QMessageBox.question(
        parent, title, f"{os.path.basename(path)} already exists.\nDo you want to replace it?",
        QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
        QMessageBox.StandardButton.No)
    return answer == QMessageBox.StandardButton.Yes


def suggested_stem(state, folder: str, suffix: str) -> str:
    """A name for Save model as and Export that does not overwrite anything in
    `folder` (one rule for both): the models' names joined by "+"
    ("lute+candlestick"), "-rotated" or "-placed" when what is shown differs from its
    file, and "-2", "-3"... when that file exists already (never the shipped
    cube.durer)."""
    # a scene of several models: their names joined, "lute+candlestick"
    stem = "+".join(_safe_stem(name) for name in state.names)
    if not state.rotation.is_identity():
        stem += "-rotated"
    elif state.is_moved():
        stem += "-placed"
    candidate, n = stem, 2
    while os.path.exists(os.path.join(folder, candidate + suffix)):
        candidate, n = f"{stem}-{n}", n + 1
    return candidate


def _safe_stem(stem: str) -> str:
    return "".join(c if c.isalnum() or c in "-_. " else "_" for c in stem).strip() or "durer"


def output_folder(*folders) -> str:
    """Where Save model as and Export start: the first of `folders` (the one that
    dialog last wrote to, the other's, then Open's) that exists and is not the shelf
    beside the app (models/ holds the app's models, not the user's pictures), else
    the current folder."""
    shelf_folder = os.path.realpath(shelf.FOLDER)
    for folder in folders:
        if isinstance(folder, str) and folder and os.path.isdir(folder) \
                and os.path.realpath(folder) != shelf_folder:
            return folder
    return os.getcwd()
