"""The status bar's permanent fields: what was drawn, how it is turned and placed, how
long it took, and where the mouse is (in picture millimetres).

The counts (with the "nothing in view" hint), the timing and the cursor keep their
whole text while there is room for it; the rotation and placement fields, and the
bar's temporary message, elide ("…") first, and a tooltip then gives the whole text:
nothing is cut off mid-word without a way to read the rest.
"""

from __future__ import annotations

import math

from PySide6.QtCore import QRect, QSize, Qt
from PySide6.QtGui import QFontMetricsF, QPainter
from PySide6.QtWidgets import QLabel, QStatusBar, QStyle, QStyleOption

import durer_core as dc

from .messages import format_offset
from .wrapping import elide_line

#: A field is never squeezed narrower than this many "x" widths (it elides first).
MIN_FIELD_CHARS = 5


class ElidedLabel(QLabel):
    """A one-line label that elides its text on the right when it is given less room
    than the text needs; text() is always the whole text, and the tooltip then starts
    with it.  Its size hint asks for the whole text, its minimum for a few characters."""

    def __init__(self, tip: str = "", elide: bool = True):
        super().__init__()
        self._full = ""
        self._tip = tip
        # elide=False: a field that matters most (counts, timing) asks for its whole
        # text as its minimum, so the others give up their room first
        self._elide = elide
        self.setToolTip(tip)

    # -- the text --------------------------------------------------------------------
    def setText(self, text: str) -> None:                      # noqa: N802 - Qt's name
        text = str(text)
        if text == self._full and super().text():
            return
        self._full = text
        self.updateGeometry()
        self._refresh()

    def text(self) -> str:
        return self._full

    def set_tip(self, tip: str) -> None:
        self._tip = tip
        self._refresh()

    def is_elided(self) -> bool:
        return super().text() != self._full

    # -- layout ----------------------------------------------------------------------
    def _extra(self) -> int:
        """Width the label needs beyond its text (padding, border, margins)."""
        return (self.width() - self.contentsRect().width()) + 2

    def sizeHint(self) -> QSize:                               # noqa: N802
        h = super().sizeHint()
        return QSize(self.fontMetrics().horizontalAdvance(self._full) + self._extra(),
                     h.height())

    def minimumSizeHint(self) -> QSize:                        # noqa: N802
        if not self._elide:
            return self.sizeHint()
        h = super().minimumSizeHint()
        return QSize(self.fontMetrics().horizontalAdvance("x" * MIN_FIELD_CHARS)
                     + self._extra(), h.height())

    def resizeEvent(self, event) -> None:                      # noqa: N802
        super().resizeEvent(event)
        self._refresh()

    def _refresh(self) -> None:
        width = self.contentsRect().width()
        shown = self.fontMetrics().elidedText(self._full, Qt.TextElideMode.ElideRight,
                                              max(0, width))
        if shown != self._full and not shown:
            shown = "…"
        if shown != super().text():
            super().setText(shown)
        tip = self._tip
        if shown != self._full and self._full:
            tip = self._full + ("\n\n" + tip if tip else "")
        if tip != self.toolTip():
            self.setToolTip(tip)


class StatusBar(QStatusBar):
    """A QStatusBar whose temporary message elides when the permanent fields leave it
    too little room, with the whole message in the bar's tooltip."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.messageChanged.connect(self._message_changed)

    def _message_rect(self) -> QRect:
        # as QStatusBarPrivate::messageRect: from the left to the first permanent field
        left, right = 6, self.width() - 12
        for w in self.findChildren(QLabel):
            if w.parent() is not None and w.isVisible() and getattr(w, "permanent", False):
                right = min(right, w.x() - 2)
        return QRect(left, 0, max(0, right - left), self.height())

    def _message_changed(self, text: str) -> None:
        r = self._message_rect()
        elided = elide_line(text, QFontMetricsF(self.font()), r.width())
        self.setToolTip(text if text and elided != text else "")

    def resizeEvent(self, event) -> None:                      # noqa: N802
        super().resizeEvent(event)
        self._message_changed(self.currentMessage())

    def paintEvent(self, event) -> None:                       # noqa: N802
        message = self.currentMessage()
        if not message:
            super().paintEvent(event)
            return
        p = QPainter(self)
        opt = QStyleOption()
        opt.initFrom(self)
        self.style().drawPrimitive(QStyle.PrimitiveElement.PE_PanelStatusBar, opt, p, self)
        r = self._message_rect()
        p.setPen(self.palette().windowText().color())
        # a path loses its middle first, so the file name stays readable
        text = elide_line(message, QFontMetricsF(self.font()), r.width())
        p.drawText(r, int(Qt.AlignmentFlag.AlignLeading | Qt.AlignmentFlag.AlignVCenter
                          | Qt.TextFlag.TextSingleLine), text)
        p.end()


def format_ms(seconds: float) -> str:
    ms = seconds * 1e3
    return f"{ms:.1f} ms" if ms < 1000 else f"{seconds:.2f} s"


#: The hint shown when a model's render shows nothing at all.
NOTHING_IN_VIEW = "nothing in view — View ▸ Frame model (Ctrl+F)"


#: What the counts add when every vertex gets a mark, or none does (Inline Exercise 3.1).
MARKED_EVERY = "every vertex marked (3.1b)"
MARKED_NONE = "no vertex marked (3.1a)"


class StatusFields:
    """Owns the labels; the window calls update_* after each change."""

    def __init__(self, bar: QStatusBar):
        self.counts = ElidedLabel("Vertices and edges in the model; dots and segments "
                                  "drawn (a segment is clipped when the view volume cut "
                                  "an end)", elide=False)
        self.rotation = ElidedLabel("The accumulated rotation since the model was loaded: "
                                    "per plane, and the net turn when several planes "
                                    "were used (Rotate ▸ Reset rotation, Ctrl+R, returns "
                                    "to the loaded pose)")
        self.placement = ElidedLabel("")
        self.timing = ElidedLabel("The renderer's arithmetic (View ▸ Precision) and how long "
                                  "the last render took: the core's projection and "
                                  "clipping (render), then updating the canvas (draw)",
                                  elide=False)
        self.cursor = ElidedLabel("The mouse position in picture millimetres (y up)",
                                  elide=False)
        # shown only for a file that needed some tolerance, with what it was in the tip
        self.notes = ElidedLabel("", elide=False)
        # The counts are a "normal" widget: a temporary message (Opened..., moved by...)
        # takes their place for a few seconds instead of being squeezed to nothing.
        self.counts.setStyleSheet("QLabel { padding: 0 8px; }")
        bar.addWidget(self.counts, 1)
        # What matters first, next to the counts: the timing and the file's notes;
        # rotation and placement elide when the bar is short of room (their tooltips
        # give the whole text).
        for w in (self.timing, self.notes, self.rotation, self.placement, self.cursor):
            # a thin rule between fields: the default style draws none
            w.setStyleSheet("QLabel { padding: 0 8px; border-left: 1px solid palette(mid); }")
            w.permanent = True
            bar.addPermanentWidget(w)
        self.update_cursor(None, None)
        self.update_notes(())

    def update_notes(self, notes) -> None:
        """"read with 2 notes", the notes (dc.FileNote) in the tooltip; hidden for none."""
        n = len(notes)
        self.notes.setText(f"read with {n} {'note' if n == 1 else 'notes'}" if n else "")
        self.notes.set_tip("Reading the file tolerated what a strict reader would "
                           "refuse:\n" + "\n".join(str(note) for note in notes) if n else "")
        self.notes.setVisible(bool(n))

    def update_drawing(self, model, d: dc.Drawing, dots_shown: bool = True,
                       segments_shown: bool = True, dots_left_out: bool = False,
                       marks: bool = True) -> None:
        """The counts; what View ▸ Show dots / Show segments hides is called hidden,
        dots the automatic light look leaves out (too many to see) "not drawn".
        model: the dc.Model shown, or the scene's models (a sequence of them);
        marks: say when every vertex, or none, gets a mark (Inline Exercise 3.1: the
        window asks for it while the room is shown, where the models are moved)."""
        marks = dc.mark_count(d, model) if marks else None
        if not isinstance(model, dc.Model):
            model = _Counts(model)
        dots = f"{len(d.dots)} dots" + ("" if dots_shown else " hidden")
        if dots_shown and dots_left_out:
            dots += " not drawn"
        segments = f"{len(d.segments)} segments" + ("" if segments_shown else " hidden")
        text = (f"{len(model.vertices)} vertices · {len(model.edges)} edges   "
                f"{dots} · {segments} / {d.n_clipped} clipped")
        # Inline Exercise 3.1: the two cases the book asks the student to bring about
        if marks is not None and marks.every:
            text += f"   {MARKED_EVERY}"
        elif marks is not None and marks.none and len(d.segments):
            text += f"   {MARKED_NONE}"
        if len(model.vertices) and not len(d.dots) and not len(d.segments):
            # the zero counts say nothing the hint does not: room for the hint
            text = (f"{len(model.vertices)} vertices · {len(model.edges)} edges — "
                    f"{NOTHING_IN_VIEW}")
        self.counts.setText(text)

    def update_rotation(self, rotation: dc.Rotation) -> None:
        self.rotation.setText(f"rotation: {rotation.describe()}")

    def update_placement(self, placed_by: str, offset, fill: float | None = None,
                         place_error: str = "", moved=None) -> None:
        """Where the models were put; `moved` (3,), the room's arrow-key moves, is
        said after it when there are any (View ▸ Reset position undoes them)."""
        self._placement(placed_by, offset, fill, place_error)
        if moved is not None and any(moved):
            if not placed_by and not place_error:
                # "not moved" would contradict the keys' move
                self.placement.setText(f"moved by keys {format_offset(moved)}")
            else:
                self.placement.setText(f"{self.placement.text()} · keys: {format_offset(moved)}")

    def _placement(self, placed_by: str, offset, fill: float | None = None,
                   place_error: str = "") -> None:
        if not placed_by:
            if place_error:
                self.placement.setText("not moved (cannot be placed)")
                self.placement.set_tip("The model is drawn where its file puts it: it "
                                       f"could not be moved in front of the eye.\n{place_error}")
            else:
                self.placement.setText("not moved")
                self.placement.set_tip("The model is drawn where its file (or the book) "
                                       "puts it")
            return
        how = "auto-placed" if placed_by == "auto" else "framed"
        self.placement.setText(f"{how}: moved {format_offset(offset)}")
        if fill is None:
            fills = "so that it sits in front of the eye"
        elif fill >= 0.7:
            fills = f"so that it sits in front of the eye, filling {fill:.0%} of the picture"
        else:
            # the core keeps the front in front of the near plane: a model much smaller
            # than near cannot be brought close enough to fill 80 %
            # the fill is read off the drawing as it is now (turned, clipped...)
            fills = (f"so that it sits in front of the eye; as drawn now it fills "
                     f"{fill:.0%} of the picture" if fill >= 0.005 else
                     "so that it sits in front of the eye; as drawn now it fills less "
                     "than 1 % of the picture")
        self.placement.set_tip(
            f"The model was translated (never rotated or scaled; the file is untouched) "
            f"{fills}.\nView ▸ Keep file coordinates turns the automatic move off.")

    def update_timing(self, render_s: float, draw_s: float, precision: str = "float64") -> None:
        # the precision is named here, beside what it costs
        self.timing.setText(f"{precision}: render {format_ms(render_s)} · "
                            f"draw {format_ms(draw_s)}")

    def update_cursor(self, x: float | None, y: float | None) -> None:
        if x is None or y is None or not (math.isfinite(x) and math.isfinite(y)):
            self.cursor.setText("x —  y — mm")
        else:
            self.cursor.setText(f"x {x:7.2f}  y {y:7.2f} mm")


class _Counts:
    """The vertices and edges of several models, counted (as a Model would give them)."""

    def __init__(self, models):
        self.vertices = range(sum(len(m.vertices) for m in models))
        self.edges = range(sum(len(m.edges) for m in models))
