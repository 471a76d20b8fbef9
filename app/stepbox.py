"""The Rotate step's spin box.

It takes what people type: a decimal with a point or a comma ("0,3" is 0.3 rad) or an
exponent ("1e-3"), with or without the unit ("0.3 rad"), between MIN_STEP and
MAX_STEP.  Anything else is refused out loud (`refused` carries the status bar's
message) and the box goes back to the step in use, instead of Qt's silent clamping,
rounding or reverting.  While it has the keyboard every printable key is typed into
it, none is a window shortcut (R, D, S and Space would rotate, hide the dots or the
segments and Play in the middle of "0.3 rad"); Return commits the value and Escape
puts the step in use back, and both hand the keyboard back to the paper
(`returned`), where the single letters work again.  Keys with Ctrl or Alt stay the
window's (Ctrl+Q, Ctrl+0...), except the text-editing ones the box itself uses.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QLocale, QSize, Qt, Signal
from PySide6.QtGui import QValidator
from PySide6.QtWidgets import QDoubleSpinBox

import durer_core as dc

from .components.viewstate import MAX_STEP, MIN_STEP

STEP_REFUSED = (f"step must be a number between {MIN_STEP:.6f} and {MAX_STEP:.6f} rad")
SUFFIX = " rad"
#: The widest step the box is sized for (its text with the suffix).
WIDEST_TEXT = "0.000001"


def parse_step(text: str) -> float | None:
    """The step `text` names (the suffix allowed, a comma read as a point), or None
    when it is not a plain decimal between MIN_STEP and MAX_STEP."""
    text = text.strip()
    if text.endswith(SUFFIX.strip()):
        text = text[:-len(SUFFIX.strip())].strip()
    try:
        v = dc.parse_decimal(text.replace(",", "."))
    except ValueError:
        return None
    return v if MIN_STEP <= v <= MAX_STEP else None


def format_step(v: float) -> str:
    """The shortest text that reads back as v ("0.05", "1e-06")."""
    text = repr(float(v))
    return text[:-2] if text.endswith(".0") else text


class StepBox(QDoubleSpinBox):
    refused = Signal(str)      # the message for the status bar
    returned = Signal()        # Return (committed) or Escape (reverted): done typing

    def __init__(self, parent=None):
        super().__init__(parent)
        locale = QLocale.c()
        locale.setNumberOptions(QLocale.NumberOption.OmitGroupSeparator
                                | QLocale.NumberOption.RejectGroupSeparator)
        self.setLocale(locale)
        # enough decimals that QDoubleSpinBox's rounding never changes a step in range
        self.setDecimals(12)
        self.setRange(MIN_STEP, MAX_STEP)
        self.setSuffix(SUFFIX)
        self.setKeyboardTracking(False)

    # -- what the box reads and shows ----------------------------------------------------
    def textFromValue(self, value: float) -> str:             # noqa: N802 - Qt's name
        return format_step(round(value, 12))

    def valueFromText(self, text: str) -> float:              # noqa: N802
        v = self.typed_step(text)
        return self.value() if v is None else v

    def typed_step(self, text: str) -> float | None:
        """The step the box's `text` names: the box keeps its own " rad" at the end
        while people type, so "0.3 rad" typed in full reads "0.3 rad rad"; the box's
        suffix is its own, and the unit typed is allowed (parse_step)."""
        if text.endswith(self.suffix()):
            text = text[:-len(self.suffix())]
        return parse_step(text)

    def validate(self, text: str, pos: int):
        # Anything may be typed; commit() refuses it with a message.  Intermediate
        # rather than Invalid, so that no keystroke is silently dropped.
        state = (QValidator.State.Acceptable if self.typed_step(text) is not None
                 else QValidator.State.Intermediate)
        return state, text, pos

    def fixup(self, text: str) -> str:
        return text                  # never silently change what was typed

    def commit(self) -> bool:
        """Take the typed text as the step (valueChanged if it differs), or refuse it
        (`refused`) and show the step in use again."""
        text = self.lineEdit().text()
        v = self.typed_step(text)
        if v is None:
            self.refused.emit(STEP_REFUSED)
            self.lineEdit().setText(self.textFromValue(self.value()) + self.suffix())
            return False
        if text != self.textFromValue(v) + self.suffix():
            self.lineEdit().setText(self.textFromValue(v) + self.suffix())
        self.setValue(v)
        return True

    def revert(self) -> None:
        """Show the step in use again, dropping what was typed."""
        self.lineEdit().setText(self.textFromValue(self.value()) + self.suffix())

    # -- Qt overrides ---------------------------------------------------------------------
    def event(self, event) -> bool:
        # Qt asks the focused widget first whether it wants a key before any shortcut
        # sees it: claim every printable key (and Escape) while the box has the
        # keyboard, so that R, D, S and Space are typed, not obeyed.
        if event.type() == QEvent.Type.ShortcutOverride and _typed(event):
            event.accept()
            return True
        return super().event(event)

    def keyPressEvent(self, event) -> None:                   # noqa: N802
        if event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter, Qt.Key.Key_Escape):
            # Return: not Qt's, which would select all the text for the next key to
            # replace; Escape: what was typed is dropped
            if event.key() == Qt.Key.Key_Escape:
                self.revert()
            else:
                self.commit()
            event.accept()
            self.returned.emit()
            return
        super().keyPressEvent(event)

    def sizeHint(self) -> QSize:                              # noqa: N802
        # Qt sizes a spin box for its widest value at 12 decimals ("6.283185307180
        # rad"), far wider than any step people type: room for WIDEST_TEXT instead
        hint = super().sizeHint()
        fm = self.fontMetrics()
        widest = fm.horizontalAdvance(self.textFromValue(self.maximum()) + self.suffix())
        want = fm.horizontalAdvance(WIDEST_TEXT + self.suffix() + " ")
        return QSize(hint.width() - max(0, widest - want), hint.height())

    def minimumSizeHint(self) -> QSize:                       # noqa: N802
        return self.sizeHint()

    def focusOutEvent(self, event) -> None:                   # noqa: N802
        self.commit()
        super().focusOutEvent(event)


def _typed(event) -> bool:
    """Whether a key event is one the box types or handles itself: printable text
    without Ctrl, Alt or Meta (Shift is a capital), or Escape."""
    if event.key() == Qt.Key.Key_Escape:
        return True
    if event.modifiers() & (Qt.KeyboardModifier.ControlModifier
                            | Qt.KeyboardModifier.AltModifier
                            | Qt.KeyboardModifier.MetaModifier):
        return False
    text = event.text()
    return bool(text) and text.isprintable()
