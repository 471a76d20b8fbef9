"""The status bar: what was drawn, what it cost, the messages, how the models are turned
and placed, and where the mouse is (in picture millimetres), in two rows:

    8 vertices · 12 edges → 8 dots · 12 segments · 0 clipped   | float64: render … · draw …
    Opened models/lute.durer              | rotation: none | not moved | x 12.35  y 6.70 mm

Messages (showMessage, the menus' status tips) have a place of their own, bottom
left, and never cover or hide a field.  Each field's width comes from the bar's width
and a template of what it can say (ROW_TEMPLATES), never from what it says now, so no
field moves while the texts change; a text too long for its field ends in "…" and its
tooltip gives the whole text, a message loses the middle of a path first.  Counts use
thousands separators ("1,001,112 edges"), so a 1e6-edge model's counts, rotation and
placement are whole from 1024 px wide.
"""

from __future__ import annotations

import math
from typing import cast

from PySide6.QtCore import QSize, Qt
from PySide6.QtGui import QFontMetricsF, QPainter
from PySide6.QtWidgets import QLabel, QStatusBar, QStyle, QStyleOption, QWidget

import durer_core as dc

from .components.messages import format_offset
from .components.viewstate import Pose
from .wrapping import elide_line


class ElidedLabel(QLabel):
    """A one-line label that elides its text on the right when it is given less room
    than the text needs; text() is always the whole text, and the tooltip then starts
    with it.  The bar gives it its width (_Rows); it never asks for more."""

    def __init__(self, tip: str = ""):
        super().__init__()
        self._full = ""
        self._tip = tip
        self.setToolTip(tip)

    # -- the text --------------------------------------------------------------------
    def setText(self, text: str) -> None:                      # noqa: N802 - Qt's name
        text = str(text)
        if text == self._full and super().text():
            return
        self._full = text
        self._refresh()

    def text(self) -> str:
        return self._full

    def set_tip(self, tip: str) -> None:
        self._tip = tip
        self._refresh()

    def is_elided(self) -> bool:
        return super().text() != self._full

    # -- layout ----------------------------------------------------------------------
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


#: The two rows of the bar, each field with the text it is sized for (its digits at
#: their widest), the share of the row it may take beyond that, and whether it gives
#: way first in a narrow window (it elides; its tooltip has the whole text); the
#: one without a template (the counts, the message) takes what is left.  Nothing here
#: depends on what a field says now, so no field moves when a text or a message comes
#: or goes.
ROW_TEMPLATES = {
    "timing": ("float64: render 888.8 ms · draw 888.8 ms", 0.0, False),
    "notes": ("read with 88 notes", 0.0, False),
    "rotation": ("rotation: xy +8.888 rad", 0.2, True),
    "placement": ("auto-placed: moved (+8.88, +8.88, +8.88)", 0.22, True),
    "cursor": ("x -88888.88  y -88888.88 mm", 0.0, False),
}
#: The counts and the message keep at least this much of the row (px, and a share of
#: the row's width) before the others shrink...
MIN_REST_PX, MIN_REST_SHARE = 120, 0.3
#: ... and the fields that give way first keep this share of what they want.
ELASTIC_FLOOR = 0.4


def row_widths(width: int, wants: list[int | None], elastic: list[bool] | None = None,
               min_rest: int | None = None) -> list[int]:
    """Widths for the fields of one row `width` px wide: each fixed field what it
    wants (wants[i], px) and the one None field the rest.  When that leaves the rest
    less than `min_rest` (default: MIN_REST_PX or MIN_REST_SHARE of the row), the
    `elastic` fields shrink first, down to ELASTIC_FLOOR of their want, then all the
    fixed ones in proportion (they elide), so that nothing runs off the edge."""
    elastic = elastic or [False] * len(wants)
    if min_rest is None:
        min_rest = max(MIN_REST_PX, int(MIN_REST_SHARE * width))
    room = max(0, width - min(min_rest, width))        # what the fixed fields may have
    out = [float(w) if w is not None else None for w in wants]
    fixed = sum(w for w in out if w is not None)
    if fixed > room:
        give = sum(w * (1 - ELASTIC_FLOOR) for w, e in zip(out, elastic, strict=True)
                   if w is not None and e)
        k = min(1.0, (fixed - room) / give) if give else 0.0
        out = [w if w is None or not e else w * (1 - k * (1 - ELASTIC_FLOOR))
               for w, e in zip(out, elastic, strict=True)]
        fixed = sum(w for w in out if w is not None)
        if fixed > room:
            out = [w if w is None else w * room / fixed for w in out]
    ints = [None if w is None else int(w) for w in out]
    left = max(0, width - sum(w for w in ints if w is not None))
    return [left if w is None else w for w in ints]


class _Rows(QWidget):
    """The bar's two rows, laid out by hand (row_widths): the counts, the notes and the
    timing above; the message, the rotation, the placement and the cursor below."""

    def __init__(self, rows):
        super().__init__()
        # rows: [[(widget, template, share, elastic) ...], ...]; template None: the rest
        self._rows = rows
        for row in rows:
            for w, *_ in row:
                w.setParent(self)

    def _line_height(self) -> int:
        # a little air between the rows: two lines of text are not one block
        return max(w.sizeHint().height() for row in self._rows for w, *_ in row) + 4

    def sizeHint(self) -> QSize:                               # noqa: N802 - Qt's name
        width = max(sum(self._want(w, t, f, 0) or MIN_REST_PX for w, t, f, _ in row)
                    for row in self._rows)
        return QSize(width, len(self._rows) * self._line_height())

    def minimumSizeHint(self) -> QSize:                        # noqa: N802
        return QSize(MIN_REST_PX, len(self._rows) * self._line_height())

    def _want(self, w: QWidget, template: str | None, share: float, width: int):
        if template is None:
            return None
        pad = w.width() - w.contentsRect().width() if w.width() else 16
        return max(w.fontMetrics().horizontalAdvance(template) + pad + 2,
                   int(share * width))

    def resizeEvent(self, event) -> None:                      # noqa: N802
        super().resizeEvent(event)
        self.place()

    def place(self) -> None:
        h = self.height() // len(self._rows)
        for n, row in enumerate(self._rows):
            shown = [item for item in row if not item[0].isHidden()]
            widths = row_widths(self.width(),
                                [self._want(w, t, f, self.width()) for w, t, f, _ in shown],
                                [e for *_, e in shown])
            x = 0
            for (w, *_), width in zip(shown, widths, strict=True):
                w.setGeometry(x, n * h, width, h)
                x += width


class MessageLabel(QLabel):
    """The bar's one place for messages: a long one loses the middle of a path first
    (the file name stays), then its end; the bar's tooltip then has all of it."""

    def __init__(self, bar: QStatusBar):
        super().__init__()
        self._bar = bar
        self._full = ""

    def set_message(self, text: str) -> None:
        self._full = text
        self._refresh()

    def message(self) -> str:
        return self._full

    def resizeEvent(self, event) -> None:                      # noqa: N802
        super().resizeEvent(event)
        self._refresh()

    def _refresh(self) -> None:
        width = self.contentsRect().width()
        shown = elide_line(self._full, QFontMetricsF(self.font()), width) if self._full else ""
        if shown != QLabel.text(self):
            super().setText(shown)
        self._bar.setToolTip(self._full if self._full and shown != self._full else "")


class StatusBar(QStatusBar):
    """A QStatusBar that shows its temporary message (showMessage, and the menus'
    status tips) in a place of its own, the message field, never over another field,
    and never hides a field for it."""

    def __init__(self, parent=None):
        super().__init__(parent)
        self.message = MessageLabel(self)
        self.message.setStyleSheet("QLabel { padding: 0 8px; }")
        self.messageChanged.connect(self.message.set_message)

    def set_rows(self, rows) -> None:
        """Put the fields in: rows of (widget, template, share), see _Rows."""
        self.rows = _Rows(rows)
        # permanent, so that QStatusBar never hides it for a message; stretch: all of it
        self.addPermanentWidget(self.rows, 1)

    def paintEvent(self, event) -> None:                       # noqa: N802
        # the panel only: the message is the message field's, not painted over the rest
        p = QPainter(self)
        opt = QStyleOption()
        opt.initFrom(self)
        self.style().drawPrimitive(QStyle.PrimitiveElement.PE_PanelStatusBar, opt, p, self)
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

    def __init__(self, bar: StatusBar):
        self.counts = ElidedLabel("Vertices and edges in the model; dots and segments "
                                  "drawn (a segment is clipped when the view volume cut "
                                  "an end)")
        self.rotation = ElidedLabel("The accumulated rotation since the model was loaded: "
                                    "per plane, and the net turn when several planes "
                                    "were used (Rotate ▸ Reset rotation, Ctrl+R, returns "
                                    "to the loaded pose)")
        self.placement = ElidedLabel("")
        self.timing = ElidedLabel("The renderer's arithmetic (View ▸ Arithmetic) and how long "
                                  "the last render took: the core's projection and "
                                  "clipping (render), then updating the canvas (draw)")
        self.cursor = ElidedLabel("The mouse position in picture millimetres (y up)")
        # shown only for a file that needed some tolerance, with what it was in the tip
        self.notes = ElidedLabel("")
        self.message = bar.message
        for w in (self.counts, self.message):
            w.setStyleSheet("QLabel { padding: 0 8px; }")
        for w in (self.timing, self.notes, self.rotation, self.placement, self.cursor):
            # a thin rule between fields (the default style draws none; a border-left
            # alone is not drawn: "border: none" first gives it a style)
            w.setStyleSheet("QLabel { padding: 0 8px; border: none; border-left: 1px solid palette(mid); }")
        t = ROW_TEMPLATES
        # what was drawn and what it cost above; the message, the pose and the mouse
        # below: the counts and the message have the room that is left
        bar.set_rows([
            [(self.counts, None, 0.0, False), (self.notes, *t["notes"]),
             (self.timing, *t["timing"])],
            [(self.message, None, 0.0, False), (self.rotation, *t["rotation"]),
             (self.placement, *t["placement"]), (self.cursor, *t["cursor"])],
        ])
        self.update_cursor(None, None)
        self.update_notes(())

    def update_notes(self, notes) -> None:
        """"read with 2 notes", the notes (dc.FileNote) in the tooltip; hidden for none."""
        n = len(notes)
        self.notes.setText(f"read with {n} {'note' if n == 1 else 'notes'}" if n else "")
        self.notes.set_tip("Reading the file tolerated what a strict reader would "
                           "refuse:\n" + "\n".join(str(note) for note in notes) if n else "")
        if self.notes.isHidden() == bool(n):
            self.notes.setVisible(bool(n))
            # the counts give it room: its parent is the bar's _Rows (set_rows)
            cast(_Rows, self.notes.parentWidget()).place()

    def update_drawing(self, model, d: dc.Drawing, dots_shown: bool = True,
                       segments_shown: bool = True, dots_left_out: bool = False,
                       marks: bool = True) -> None:
        """The counts; what View ▸ Show dots / Show segments hides is called hidden,
        dots the automatic light look leaves out (too many to see) "not drawn".
        model: the dc.Model shown, or the scene's models (a sequence of them);
        marks: say when every vertex, or none, gets a mark (Inline Exercise 3.1: the
        window asks for it while the room is shown, where the models are moved)."""
        count = dc.mark_count(d, model) if marks else None
        if not isinstance(model, dc.Model):
            model = _Counts(model)
        dots = f"{len(d.dots):,} dots" + ("" if dots_shown else " hidden")
        if dots_shown and dots_left_out:
            dots += " not drawn"
        segments = f"{len(d.segments):,} segments" + ("" if segments_shown else " hidden")
        model_counts = f"{len(model.vertices):,} vertices · {len(model.edges):,} edges"
        text = f"{model_counts} → {dots} · {segments} · {d.n_clipped:,} clipped"
        # Inline Exercise 3.1: the two cases the book asks the student to bring about
        if count is not None and count.every:
            text += f" · {MARKED_EVERY}"
        elif count is not None and count.none and len(d.segments):
            text += f" · {MARKED_NONE}"
        if len(model.vertices) and not len(d.dots) and not len(d.segments):
            # the zero counts say nothing the hint does not: room for the hint
            text = f"{model_counts} — {NOTHING_IN_VIEW}"
        self.counts.setText(text)

    def update_rotation(self, rotation: Pose) -> None:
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
