"""The error overlay's painting: the picture's dots and segments coloured by their
distance from the exact answer, a compared renderer's segments over them, and the
legend on the paper (View ▸ Error against exact, File ▸ Compare with a renderer…).

One scene item above the picture's own (below the hover highlight) paints, level by
level (dc.error_levels: one colour per decade from 1e-16 to 10 mm, blue to red), one
drawLines call per colour:

- the picture's segments and dots, each in the colour of its error, over the green
  ones; those not checked (outside the sample) are left as they are; while a
  renderer is compared, its segments in REFERENCE grey instead (one set of error
  colours at a time: the renderer's);
- in MAGENTA what one side draws and the other does not: solid, drawn here but not by
  the exact answer; dashed (segments) or a ring (dots), drawn by the exact answer only;
- a compared renderer's segments, thin, in the colour of their error, or in UNCHECKED
  (a neutral grey, off the blue-to-red scale) where not checked, with its own
  one-side-only marks;
- the legend, right of the picture square: a bar of the levels, 1e-16 … 10 mm.
"""

from __future__ import annotations

import numpy as np
import shiboken6
from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QPainter, QPen
from PySide6.QtWidgets import QGraphicsScene

import durer_core as dc

from . import style
from .components.errorcheck import Result
from .components.hitindex import HitIndex
from .layers import _ArrayItem, _qlines

#: Above the picture's dots, below the hover highlight.
OVERLAY_Z = (style.DOT_Z + style.HIGHLIGHT_Z) / 2
#: Drawn by one side only.
MAGENTA = QColor(200, 0, 200)
#: A compared renderer's segments where they are not checked: a grey, far from every
#: decade's colour (tests/app/test_overlay.py measures the distances), which the
#: orange it was (235, 120, 0) was not: 1e-2 mm's is (242, 133, 24)
UNCHECKED = QColor(105, 105, 105)
#: The reference picture's segments while a renderer is compared: a light grey, off
#: the scale and lighter than UNCHECKED, so that only the renderer's lines carry error
#: colours and their blends with it are greys, not other decades' colours.
REFERENCE = QColor(192, 192, 192)
#: Its level in the groups (−1 one side only, −2 unchecked).
REFERENCE_LEVEL = -4
#: The compared renderer's lines, as a fraction of the picture's segment width.
THIN = 0.4
#: The light look's dots, in colour (px on screen): a little more than its own.
LIGHT_DOT_PX = 3.0
#: The light look's coloured lines on screen (px), over its 1 px ones.
LIGHT_LINE_PX = 2.0


def level_colour(level: int) -> QColor:
    """Level 0 (1e-16 mm and below) deep blue, through cyan, green and yellow, to
    level ERROR_LEVELS − 1 (10 mm and more) red."""
    hue = 240.0 * (1.0 - level / (dc.ERROR_LEVELS - 1))
    return QColor.fromHsvF(hue / 360.0, 0.9, 0.85 if 40 < hue < 200 else 0.95)


COLOURS = tuple(level_colour(k) for k in range(dc.ERROR_LEVELS))


def _lines(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).reshape(-1, 2, 2)


class OverlayLayer:
    """What app/overlay.py shows on the paper's scene."""

    def __init__(self, scene: QGraphicsScene):
        # the canvas's own item (its rect, its exposed-rect option); the overlay
        # paints it whole
        self._item = _ArrayItem(lambda painter, _exposed, on_screen: self._paint(painter, on_screen))
        self._item.setZValue(OVERLAY_Z)
        scene.addItem(self._item)
        self.clear()

    def clear(self) -> None:
        self._scale = 100.0
        self._look = "book"
        self._dots_on = self._segments_on = True
        self._legend = False
        self._seg_groups: list[tuple[int, np.ndarray]] = []
        self._dot_groups: list[tuple[int, np.ndarray]] = []
        self._missing_segs = np.zeros((0, 2, 2))
        self._missing_dots = np.zeros((0, 2))
        self._theirs_groups: list[tuple[int, np.ndarray]] = []
        self._theirs_missing = np.zeros((0, 2, 2))
        self._theirs: dc.Drawing | None = None
        self._theirs_error = np.zeros(0)
        self._theirs_only = np.zeros(0, bool)
        self._theirs_index: HitIndex | None = None
        self._item.set_rect(QRectF())

    # -- what to show --------------------------------------------------------------
    def show(self, drawing: dc.Drawing, look: str, picture: Result | None,
             theirs: dc.Drawing | None, their_result: Result | None,
             fresh: bool, dots_on: bool = True, segments_on: bool = True) -> None:
        """Colour `drawing` (the picture on screen) by `picture` (None: not at all);
        draw `theirs` (a renderer's segments, or None) coloured by `their_result`.
        The exact answer's own items (drawn dashed) only when `fresh`: the result is
        for this very drawing, not an earlier pose."""
        self._scale = float(drawing.scale)
        self._look = look
        self._dots_on, self._segments_on = dots_on, segments_on
        self._legend = picture is not None or theirs is not None
        self._seg_groups, self._dot_groups = [], []
        self._missing_segs, self._missing_dots = np.zeros((0, 2, 2)), np.zeros((0, 2))
        if theirs is not None:
            # one set of error colours at a time: a renderer's thin lines over the
            # picture's colours blended into other decades' (red over green read as
            # orange); the reference is drawn grey beneath them, its numbers in the
            # status bar and its tooltips
            self._seg_groups = [(REFERENCE_LEVEL, _lines(drawing.segments))]
        elif picture is not None:
            err, only = picture.segments.lookup(drawing.segment_sources, drawing.segment_edges)
            self._seg_groups = _groups(drawing.segments, err, only)
            err, only = picture.dots.lookup(drawing.dot_sources, drawing.dot_vertices)
            self._dot_groups = _groups(drawing.dots, err, only)
            if fresh:
                self._missing_segs = _lines(picture.missing.segments)
                self._missing_dots = np.ascontiguousarray(picture.missing.dots)
        self._theirs = theirs
        self._theirs_groups, self._theirs_missing = [], np.zeros((0, 2, 2))
        self._theirs_index = None
        if theirs is not None:
            if their_result is not None:
                err, only = their_result.segments.lookup(theirs.segment_sources,
                                                         theirs.segment_edges)
                if fresh:
                    self._theirs_missing = _lines(their_result.missing.segments)
            else:
                err, only = np.full(len(theirs.segments), np.nan), np.zeros(len(theirs.segments), bool)
            self._theirs_error, self._theirs_only = err, only
            self._theirs_groups = _groups(theirs.segments, err, only, unchecked=True)
        ink = style.ink_scale(self._scale)
        pad = 2 * style.DOT_RADIUS_MM * ink
        # the legend reaches to the margin's edge on the right
        rect = QRectF(-pad, -pad, self._scale * (1.14 if self._legend else 1.0) + 2 * pad,
                      self._scale + 2 * pad)
        if theirs is not None and len(theirs.segments):
            # a renderer may draw anywhere (a wrong one far off the picture)
            lo, hi = theirs.segments.min(axis=(0, 1)), theirs.segments.max(axis=(0, 1))
            lo, hi = np.maximum(lo, -1e6), np.minimum(hi, 1e6)
            rect = rect.united(QRectF(lo[0] - pad, lo[1] - pad, hi[0] - lo[0] + 2 * pad,
                                      hi[1] - lo[1] + 2 * pad))
        self._item.set_rect(rect)

    @property
    def colours(self) -> dict:
        """{level: (k, 2, 2) segments} painted in each colour (−1: drawn by one side
        only; REFERENCE_LEVEL: the whole picture, grey, while a renderer is compared),
        for tests."""
        return {k: a for k, a in self._seg_groups}

    @property
    def dot_colours(self) -> dict:
        return {k: a for k, a in self._dot_groups}

    @property
    def their_colours(self) -> dict:
        return {k: a for k, a in self._theirs_groups}

    @property
    def missing(self) -> np.ndarray:
        """(k, 2, 2) mm: the exact segments the picture leaves out (drawn dashed)."""
        return self._missing_segs

    @property
    def missing_dots(self) -> np.ndarray:
        """(k, 2) mm: the exact dots the picture leaves out (drawn as rings)."""
        return self._missing_dots

    @property
    def their_missing(self) -> np.ndarray:
        """(k, 2, 2) mm: the exact segments a compared renderer leaves out (dashed)."""
        return self._theirs_missing

    # -- hover ----------------------------------------------------------------------
    def their_row_at(self, x: float, y: float, tolerance: float) -> int | None:
        """The row of the compared renderer's segment nearest (x, y) mm, within
        `tolerance`, or None."""
        if self._theirs is None or not len(self._theirs.segments):
            return None
        if self._theirs_index is None:
            self._theirs_index = HitIndex(np.zeros((0, 2)), _lines(self._theirs.segments),
                                          self._scale)
        half = style.SEGMENT_WIDTH_MM * style.ink_scale(self._scale) * THIN / 2
        for probe in (1e-6, tolerance / 4, tolerance / 2, tolerance):
            j = self._theirs_index.nearest_segment(x, y, half + probe)
            if j is not None:
                return int(j)
        return None

    def their_error(self, row: int) -> tuple[float, bool]:
        return float(self._theirs_error[row]), bool(self._theirs_only[row])

    # -- painting -------------------------------------------------------------------
    def _width(self, on_screen: bool) -> float:
        """The picture's coloured lines: a little wider than its own (mm), or in the
        light look LIGHT_LINE_PX on screen (−1)."""
        ink = style.ink_scale(self._scale)
        if self._look == "book":
            return style.SEGMENT_WIDTH_MM * ink * 1.15
        return -1.0 if on_screen else 0.2

    def _pen(self, colour: QColor, width: float, dashed: bool = False) -> QPen:
        """width mm; 0 a cosmetic 1 px, −1 a cosmetic LIGHT_LINE_PX."""
        pen = QPen(colour, LIGHT_LINE_PX if width < 0 else width)
        pen.setCosmetic(width <= 0.0)
        pen.setCapStyle(Qt.PenCapStyle.RoundCap if width else Qt.PenCapStyle.FlatCap)
        if dashed:
            pen.setCapStyle(Qt.PenCapStyle.FlatCap)
            pen.setDashPattern([3.0, 2.0])
        return pen

    def _paint(self, painter: QPainter, on_screen: bool) -> None:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        w = self._width(on_screen)
        if self._segments_on:
            for level, lines in self._seg_groups:
                painter.setPen(self._pen(REFERENCE if level == REFERENCE_LEVEL else MAGENTA
                                         if level < 0 else COLOURS[level], w))
                _draw_lines(painter, lines)
            if len(self._missing_segs):
                painter.setPen(self._pen(MAGENTA, w if w != 0 else 0.25, dashed=True))
                _draw_lines(painter, self._missing_segs)
        if self._dots_on:
            r = style.DOT_RADIUS_MM * style.ink_scale(self._scale) * (1.0 if self._look == "book"
                                                                      else 0.1)
            painter.setPen(Qt.PenStyle.NoPen)
            for level, pts in self._dot_groups:
                colour = MAGENTA if level < 0 else COLOURS[level]
                if self._look != "book":
                    # the light look's dots are a few pixels: as many, in colour
                    pen = QPen(colour, LIGHT_DOT_PX if on_screen else 2 * r)
                    pen.setCosmetic(on_screen)
                    pen.setCapStyle(Qt.PenCapStyle.SquareCap)
                    painter.setPen(pen)
                    painter.drawPoints(shiboken6.wrapInstance(pts.ctypes.data, QPointF),  # type: ignore[call-overload]
                                       len(pts))
                    continue
                painter.setBrush(colour)
                for x, y in pts.tolist():
                    painter.drawEllipse(QPointF(x, y), r, r)
            if len(self._missing_dots):
                painter.setBrush(Qt.BrushStyle.NoBrush)
                painter.setPen(self._pen(MAGENTA, r / 3))
                for x, y in self._missing_dots.tolist():
                    painter.drawEllipse(QPointF(x, y), r * 1.3, r * 1.3)
        # a renderer's lines are thinner than the picture's, in either look
        thin = (style.SEGMENT_WIDTH_MM * style.ink_scale(self._scale) * THIN
                if self._look == "book" else 0.0 if on_screen else 0.08)
        for level, lines in self._theirs_groups:
            colour = UNCHECKED if level == -2 else MAGENTA if level < 0 else COLOURS[level]
            painter.setPen(self._pen(colour, thin))
            _draw_lines(painter, lines)
        if len(self._theirs_missing):
            painter.setPen(self._pen(MAGENTA, thin, dashed=True))
            _draw_lines(painter, self._theirs_missing)
        if self._legend:
            self._paint_legend(painter)

    def _paint_legend(self, painter: QPainter) -> None:
        """A bar of the levels right of the picture square, 1e-16 at the bottom, 10 mm
        at the top, labelled every fourth decade; the one-side-only mark under it."""
        s = self._scale
        k = s / 100.0                  # sized with the picture, as the paper is
        x0, bar_w = s + 1.5 * k, 2.5 * k
        y0, h = 0.30 * s, 0.62 * s
        step = h / dc.ERROR_LEVELS
        painter.setPen(Qt.PenStyle.NoPen)
        for level, colour in enumerate(COLOURS):
            painter.setBrush(colour)
            painter.drawRect(QRectF(x0, y0 + level * step, bar_w, step * 1.02))
        outline = QPen(style.AXIS, 0)
        outline.setCosmetic(True)
        painter.setPen(outline)
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.drawRect(QRectF(x0, y0, bar_w, h))
        lo = int(round(np.log10(dc.ERROR_RANGE[0])))
        for level in (*range(0, dc.ERROR_LEVELS, 4), dc.ERROR_LEVELS):
            y = y0 + level * step
            painter.drawLine(QLineF(x0 + bar_w, y, x0 + bar_w + 0.8 * k, y))
            text = {0: "1", 1: "10"}.get(lo + level, f"1e{lo + level}")
            _text(painter, text, x0 + bar_w + 1.2 * k, y, 2.2 * k)
        _text(painter, "mm from", x0 - 0.3 * k, y0 + h + 4.6 * k, 2.2 * k)
        _text(painter, "exact", x0 - 0.3 * k, y0 + h + 2.0 * k, 2.2 * k)
        # one side only: solid (drawn here only), dashed (by the exact answer only);
        # all within the paper's margin, which export and Fit show: a label's second
        # line starts under its mark, as "mm from exact" does under the bar
        mark, gap, size = bar_w, 0.6 * k, 1.8 * k
        y = y0 - 3.0 * k
        for colour, width, dashed, label in self.legend_keys():
            pen = QPen(colour, width * k)
            pen.setCapStyle(Qt.PenCapStyle.FlatCap)
            if dashed:
                pen.setDashPattern([1.5, 1.0])
            painter.setPen(pen)
            painter.drawLine(QLineF(x0, y, x0 + mark, y))
            first, _, rest = label.partition(" | ")
            _text(painter, first, x0 + mark + gap, y, size)
            if rest:
                y -= 2.3 * k
                _text(painter, rest, x0, y, size)
            y -= 2.8 * k

    def legend_keys(self) -> list[tuple[QColor, float, bool, str]]:
        """The legend's keys under its bar: (colour, width in mm at scale 100, dashed,
        label; " | " breaks a label onto a second line)."""
        if self._theirs is None:
            return [(MAGENTA, 0.6, False, "only here"), (MAGENTA, 0.6, True, "exact only")]
        # comparing: the magenta marks and the colours are the renderer's alone
        return [(MAGENTA, 0.4, False, "yours only"), (MAGENTA, 0.4, True, "exact only"),
                (UNCHECKED, 0.4, False, "yours, | not checked"),
                (REFERENCE, 0.7, False, "reference")]


def _draw_lines(painter: QPainter, lines: np.ndarray) -> None:
    if len(lines):
        # Qt reads the (n, 2, 2) float64 buffer as n QLineF, without a copy
        painter.drawLines(_qlines(lines.ctypes.data), len(lines))


def _text(painter: QPainter, text: str, x: float, y: float, height: float) -> None:
    """`text` with its left end at x and its middle at y (mm, y up), `height` mm tall."""
    painter.save()
    font = QFont()
    font.setPixelSize(40)
    painter.setFont(font)
    painter.setPen(style.LABEL)
    painter.translate(x, y)
    k = height / 40.0
    painter.scale(k, -k)
    painter.drawText(QPointF(0, 14), text)
    painter.restore()


def _groups(items: np.ndarray, error: np.ndarray, only: np.ndarray,
            unchecked: bool = False) -> list[tuple[int, np.ndarray]]:
    """[(level, items of that level)], −1 for one side only, and −2 for the unchecked
    (only when `unchecked`: else they are left out)."""
    levels = dc.error_levels(error)
    levels[only] = -1
    known = ~np.isnan(error) | only
    if unchecked:
        levels[~known] = -2
    else:
        levels = np.where(known, levels, -3)
    out = []
    for level in np.unique(levels).tolist():
        if level == -3:
            continue
        out.append((int(level), np.ascontiguousarray(items[levels == level])))
    return out
