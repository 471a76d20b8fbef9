"""The graph paper itself: grid, labels, axes and the picture square.

paint_paper() draws it with any QPainter whose world transform maps scene mm (y up)
to the device, so the canvas (drawBackground) and the exports share one drawing.
Lines are cosmetic (their width is in device pixels, given by `hairline`) so they stay
thin at any zoom; text and arrowheads are drawn in device pixels, upright.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QFont, QFontMetricsF, QPainter, QPen, QPolygonF, QTransform

from . import style

#: How far the axes run past the picture square, in mm (the arrow tips).
AXIS_OVERSHOOT_MM = 8.0
#: The margin around the picture square that fit_picture() and the exports show,
#: in mm: room for the numeric labels, the arrowheads and the "X"/"Y" labels.
MARGIN_MM = 14.0

# A grid line family fades in between these spacings (device px), so zooming far out
# thins the 1 mm lines away instead of turning the paper grey.
_FADE_FROM_PX = 2.5
_FADE_TO_PX = 7.0
# Grid steps in mm, finest first.  1, 5 and 10 are the book's graph paper; the
# coarser ones take over when the paper is zoomed far out.
_STEPS = (1, 5, 10, 50, 100, 500, 1000, 5000, 10000)
# Label every 10 mm, or a coarser "nice" step when 10 mm would crowd the labels.
_LABEL_STEPS = (10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000, 20000, 50000)


@dataclass(frozen=True)
class PaperLook:
    """Device-dependent sizes: `hairline` is the width of the finest line and `font_px`
    the label size, both in device pixels; `px_per_ui` scales arrowheads and gaps."""
    hairline: float = 1.0
    font_px: float = 11.0
    px_per_ui: float = 1.0


SCREEN = PaperLook()


def _fade(spacing_px: float) -> float:
    t = (spacing_px - _FADE_FROM_PX) / (_FADE_TO_PX - _FADE_FROM_PX)
    return min(1.0, max(0.0, t))


def _family_color(step: float):
    # 1 mm fine, 5 mm stronger, 10 mm and coarser strongest.
    return style.GRID_1MM if step < 5 else style.GRID_5MM if step < 10 else style.GRID_10MM


def _multiples(lo: float, hi: float, step: float) -> range:
    """Integers k with lo <= k*step <= hi."""
    return range(math.ceil(lo / step), math.floor(hi / step) + 1)


def paint_paper(painter: QPainter, rect: QRectF, frame: QRectF, px_per_mm: float,
                scale: float, look: PaperLook = SCREEN) -> None:
    """Draw the paper over `rect` (scene mm, y up: the part to paint) with labels kept
    inside `frame` (scene mm: what the viewer sees).  px_per_mm is the device scale.

    The painter's world transform must map scene mm to the device with y flipped.
    """
    painter.save()
    painter.fillRect(rect, style.PAPER)
    _grid(painter, rect, px_per_mm, look)
    _square(painter, scale, look)
    _axes(painter, frame, px_per_mm, scale, look)
    _labels(painter, frame, px_per_mm, scale, look)
    painter.restore()


def _grid(painter: QPainter, rect: QRectF, ppm: float, look: PaperLook) -> None:
    x0, x1 = rect.left(), rect.right()
    y0, y1 = rect.top(), rect.bottom()
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, False)
    done = set()      # steps drawn already, finest first; a line belongs to its coarsest
    visible = [s for s in _STEPS if _fade(s * ppm) > 0.0]
    for n, step in enumerate(visible):
        coarser = visible[n + 1:]
        alpha = _fade(step * ppm)
        color = _family_color(step)
        c = type(color)(color)
        c.setAlphaF(color.alphaF() * alpha)
        pen = QPen(c, look.hairline)
        pen.setCosmetic(True)
        painter.setPen(pen)
        lines = []
        for k in _multiples(x0, x1, step):
            x = k * step
            if not any(x % s == 0 for s in coarser):
                lines.append(QLineF(x, y0, x, y1))
        for k in _multiples(y0, y1, step):
            y = k * step
            if not any(y % s == 0 for s in coarser):
                lines.append(QLineF(x0, y, x1, y))
        if lines:
            painter.drawLines(lines)
        done.add(step)


def _square(painter: QPainter, scale: float, look: PaperLook) -> None:
    pen = QPen(style.SQUARE, 1.5 * look.hairline)
    pen.setCosmetic(True)
    pen.setJoinStyle(Qt.PenJoinStyle.MiterJoin)
    painter.setPen(pen)
    painter.setBrush(Qt.BrushStyle.NoBrush)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    painter.drawRect(QRectF(0.0, 0.0, scale, scale))


def _device(painter: QPainter) -> QTransform:
    return painter.worldTransform()


def _axes(painter: QPainter, frame: QRectF, ppm: float, scale: float,
          look: PaperLook) -> None:
    """x and y axes from a little before the origin to past the square, with
    arrowheads and "X" / "Y" like the book's GraphPaper."""
    end = scale + AXIS_OVERSHOOT_MM
    start = -min(AXIS_OVERSHOOT_MM / 2, 0.5 * MARGIN_MM)
    pen = QPen(style.AXIS, 1.5 * look.hairline)
    pen.setCosmetic(True)
    painter.setPen(pen)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    painter.drawLine(QLineF(start, 0.0, end, 0.0))
    painter.drawLine(QLineF(0.0, start, 0.0, end))
    t = _device(painter)
    u = look.px_per_ui
    tip_x = t.map(QPointF(end, 0.0))
    tip_y = t.map(QPointF(0.0, end))
    painter.save()
    painter.resetTransform()
    painter.setPen(Qt.PenStyle.NoPen)
    painter.setBrush(style.AXIS)
    length, half = 10 * u, 3.5 * u
    # Directions on the device: +x is right, +y (scene) is up on the device.
    painter.drawPolygon(QPolygonF([tip_x, tip_x + QPointF(-length, -half),
                                   tip_x + QPointF(-length, half)]))
    painter.drawPolygon(QPolygonF([tip_y, tip_y + QPointF(-half, length),
                                   tip_y + QPointF(half, length)]))
    font = QFont()
    font.setPixelSize(max(1, round(1.25 * look.font_px)))
    font.setBold(True)
    painter.setFont(font)
    painter.setPen(style.AXIS)
    fm = QFontMetricsF(font)
    painter.drawText(tip_x + QPointF(4 * u, fm.capHeight() / 2), "X")
    painter.drawText(tip_y + QPointF(-fm.horizontalAdvance("Y") / 2, -4 * u), "Y")
    painter.restore()


def _label_step(ppm: float, font_px: float) -> float:
    need = 3.5 * font_px          # device px between label centres: room for "-1000"
    for s in _LABEL_STEPS:
        if s * ppm >= need:
            return s
    return _LABEL_STEPS[-1]


def _labels(painter: QPainter, frame: QRectF, ppm: float, scale: float,
            look: PaperLook) -> None:
    """Numbers every 10 mm (or coarser when zoomed out) along the axes, kept inside
    `frame` so they stay on screen when the axes are panned away."""
    step = _label_step(ppm, look.font_px)
    t = _device(painter)
    u = look.px_per_ui
    font = QFont()
    font.setPixelSize(max(1, round(look.font_px)))
    fm = QFontMetricsF(font)
    f0 = t.map(QPointF(frame.left(), frame.bottom()))      # top-left on the device
    f1 = t.map(QPointF(frame.right(), frame.top()))        # bottom-right
    origin = t.map(QPointF(0.0, 0.0))
    painter.save()
    painter.resetTransform()
    painter.setFont(font)
    painter.setPen(style.LABEL)
    gap = 3 * u
    # x labels under the x axis, clamped to the frame.
    base = min(max(origin.y() + gap + fm.ascent(), f0.y() + gap + fm.ascent()),
               f1.y() - gap - fm.descent())
    for k in _multiples(frame.left(), frame.right(), step):
        if k == 0:
            continue
        text = f"{k * step:g}"
        w = fm.horizontalAdvance(text)
        x = t.map(QPointF(k * step, 0.0)).x()
        painter.drawText(QPointF(x - w / 2, base), text)
    # y labels left of the y axis, clamped to the frame.
    for k in _multiples(frame.top(), frame.bottom(), step):
        if k == 0:
            continue
        text = f"{k * step:g}"
        w = fm.horizontalAdvance(text)
        right = min(max(origin.x() - gap, f0.x() + gap + w), f1.x() - gap)
        y = t.map(QPointF(0.0, k * step)).y()
        painter.drawText(QPointF(right - w, y + fm.capHeight() / 2), text)
    # "0" once, in the corner below-left of the origin.
    w = fm.horizontalAdvance("0")
    painter.drawText(QPointF(origin.x() - gap - w, origin.y() + gap + fm.ascent()), "0")
    painter.restore()
