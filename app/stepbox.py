"""The Rotate step's spin box.

It takes what people type: a decimal with a point or a comma ("0,3" is 0.3 rad) or an
exponent ("1e-3"), between MIN_STEP and MAX_STEP.  Anything else is refused out loud
(`refused` carries the status bar's message) and the box goes back to the step in use,
instead of Qt's silent clamping, rounding or reverting.  Keys that can never be part
of a number (R, Shift+R, Space, D, S...) are left to the window's shortcuts, and
Return commits the value and hands the keyboard back (`returned`).
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QLocale, Qt, Signal
from PySide6.QtGui import QValidator
from PySide6.QtWidgets import QDoubleSpinBox

import durer_core as dc

from .viewstate import MAX_STEP, MIN_STEP

STEP_REFUSED = (f"step must be a number between {MIN_STEP:.6f} and {MAX_STEP:.6f} rad")
SUFFIX = " rad"
#: What a number can be typed with; any other printable key is a window shortcut.
NUMBER_CHARS = frozenset("0123456789.,eE+-")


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
    returned = Signal()        # Return was pressed: the value is committed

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
        v = parse_step(text)
        return self.value() if v is None else v

    def validate(self, text: str, pos: int):
        # Anything may be typed; commit() refuses it with a message.  Intermediate
        # rather than Invalid, so that no keystroke is silently dropped.
        state = (QValidator.State.Acceptable if parse_step(text) is not None
                 else QValidator.State.Intermediate)
        return state, text, pos

    def fixup(self, text: str) -> str:
        return text                  # never silently change what was typed

    def commit(self) -> bool:
        """Take the typed text as the step (valueChanged if it differs), or refuse it
        (`refused`) and show the step in use again."""
        text = self.lineEdit().text()
        v = parse_step(text)
        if v is None:
            self.refused.emit(STEP_REFUSED)
            self.lineEdit().setText(self.textFromValue(self.value()) + self.suffix())
            return False
        if text != self.textFromValue(v) + self.suffix():
            self.lineEdit().setText(self.textFromValue(v) + self.suffix())
        self.setValue(v)
        return True

    # -- Qt overrides ---------------------------------------------------------------------
    def event(self, event) -> bool:
        # A key no number contains is the window's shortcut (R, Space...): not
        # accepting the override lets QShortcut have it even while the box has focus.
        if event.type() == QEvent.Type.ShortcutOverride:
            text = event.text()
            plain = not (event.modifiers() & (Qt.KeyboardModifier.ControlModifier
                                              | Qt.KeyboardModifier.AltModifier
                                              | Qt.KeyboardModifier.MetaModifier))
            if plain and text and text.isprintable() and not (set(text) <= NUMBER_CHARS):
                event.ignore()
                return True
        return super().event(event)

    def keyPressEvent(self, event) -> None:                   # noqa: N802
        if event.key() in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
            # not Qt's: it would select all the text, for the next key to replace
            self.commit()
            event.accept()
            self.returned.emit()
            return
        super().keyPressEvent(event)

    def focusOutEvent(self, event) -> None:                   # noqa: N802
        self.commit()
        super().focusOutEvent(event)
