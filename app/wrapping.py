"""Long messages as people can read them: lines break at spaces only, never inside a
file name or a range ("book-sample-as-/printed.durer", "1–3 or / -1–-3" were), and a
path too long for its room loses its middle, not its file name.

Every message box of the window goes through message_box() / show_error(); the
status bar's temporary message and the View dialog's error line use the same rules.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtGui import QFontMetricsF, QGuiApplication, QKeySequence
from PySide6.QtWidgets import QMessageBox, QWidget

#: U+2060 WORD JOINER: invisible, and no line may break on either side of it
#: (Unicode's line breaking rule LB11, which Qt's layout follows).
WORD_JOINER = "\u2060"

#: A message box's line holds about this many average characters; a longer path is
#: elided in the middle (the whole message is then under Show Details).
BOX_LINE_CHARS = 60


def keep_words_whole(text: str) -> str:
    """`text` with a word joiner between two non-space characters wherever either is
    not a letter or digit ("-", "/", "–", ".", ":" ...), where the Unicode rules
    would allow a line break: the text then breaks at spaces (and newlines) only.
    It looks the same; plain() gives the original back."""
    out = []
    for i, c in enumerate(text):
        if i and not c.isspace() and not text[i - 1].isspace() \
                and not (c.isalnum() and text[i - 1].isalnum()):
            out.append(WORD_JOINER)
        out.append(c)
    return "".join(out)


def plain(text: str) -> str:
    """The text without the word joiners keep_words_whole() put in."""
    return text.replace(WORD_JOINER, "")


def _looks_like_path(word: str) -> bool:
    return "/" in word or "\\" in word


def elide_long_words(text: str, fm: QFontMetricsF, width: float) -> str:
    """Each path wider than `width` (device px) shortened in the middle ("…"), so its
    start and its file name stay; other words and the spaces are kept."""
    lines = []
    for line in text.split("\n"):
        words = line.split(" ")
        for i, w in enumerate(words):
            if _looks_like_path(w) and fm.horizontalAdvance(w) > width:
                words[i] = fm.elidedText(w, Qt.TextElideMode.ElideMiddle, width)
        lines.append(" ".join(words))
    return "\n".join(lines)


def elide_line(text: str, fm: QFontMetricsF, width: float) -> str:
    """`text` on one line of `width` px: first the longest paths lose their middle
    (down to a quarter of the room each), then, if it is still too long, the end."""
    if fm.horizontalAdvance(text) <= width:
        return text
    words = text.split(" ")
    paths = sorted((i for i, w in enumerate(words) if _looks_like_path(w)),
                   key=lambda i: -fm.horizontalAdvance(words[i]))
    for i in paths:
        rest = fm.horizontalAdvance(" ".join(w for j, w in enumerate(words) if j != i) + " ")
        room = max(width - rest, width / 4)
        if fm.horizontalAdvance(words[i]) > room:
            words[i] = fm.elidedText(words[i], Qt.TextElideMode.ElideMiddle, room)
        if fm.horizontalAdvance(" ".join(words)) <= width:
            return " ".join(words)
    return fm.elidedText(" ".join(words), Qt.TextElideMode.ElideRight, width)


class MessageBox(QMessageBox):
    """A QMessageBox whose text breaks at spaces only; Ctrl+C copies the plain text
    (without the invisible word joiners), as the user would type it."""

    def __init__(self, icon, title: str, text: str, parent: QWidget | None = None):
        super().__init__(icon, title, "", QMessageBox.StandardButton.Ok, parent)
        self.setTextFormat(Qt.TextFormat.PlainText)
        self.full_text = text
        fm = QFontMetricsF(self.font())
        shown = elide_long_words(text, fm, BOX_LINE_CHARS * fm.averageCharWidth())
        if shown != text:
            self.setDetailedText(text)       # the whole path, to read and copy
        self.setText(keep_words_whole(shown))

    def keyPressEvent(self, event) -> None:                    # noqa: N802 - Qt's name
        if event.matches(QKeySequence.StandardKey.Copy):
            QGuiApplication.clipboard().setText(f"{self.windowTitle()}\n\n{self.full_text}")
            return
        super().keyPressEvent(event)


def message_box(parent: QWidget | None, title: str, text: str,
                icon=QMessageBox.Icon.Critical) -> MessageBox:
    return MessageBox(icon, title, text, parent)


def show_error(parent: QWidget | None, title: str, text: str) -> None:
    """A modal error box (a refusal: a file that cannot be opened, saved, exported)."""
    message_box(parent, title, text).exec()
