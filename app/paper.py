"""The graph paper itself: grid, labels, axes and the picture square.

paint_paper() draws it with any QPainter whose world transform maps scene mm (y up)
to the device, so the canvas (drawBackground) and the exports share one drawing.
Lines are cosmetic (their width is in device pixels, given by `hairline`) so they stay
thin at any zoom; text and arrowheads are drawn in device pixels, upright.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QFontMetricsF, QPainter, QPen, QPolygonF, QTransform

from . import style

#: How far the axes run past the picture square, in mm (the arrow tips), for the
#: book's 100 mm picture; bigger pictures scale it (axis_overshoot_mm).
AXIS_OVERSHOOT_MM = 8.0
#: The margin around the picture square that fit_picture() and the exports show:
#: room for the numeric labels, the arrowheads and the "X"/"Y" labels.  It is 14 %
#: of the picture's side, and never less than MARGIN_MM.
MARGIN_MM = 14.0

# A grid line family fades in between these spacings (device px, per px_per_ui), so
# zooming far out thins the 1 mm lines away instead of turning the paper grey.
_FADE_FROM_PX = 2.0
_FADE_TO_PX = 4.5
# Families finer than 1 mm need ten times the room, so they show only zoomed far in
# (from about 40 px per mm), where the 1 mm squares would otherwise be empty.
_SUB_MM_FADE = 10.0
# Grid steps in mm, finest first.  1, 5 and 10 are the book's graph paper; the
# coarser ones take over when the paper is zoomed far out (or the picture is huge),
# the 0.1 and 0.5 mm ones when it is zoomed far in.
_STEPS = tuple(m * 10.0 ** e for e in range(-1, 14) for m in (1, 5))
# Label every 10 mm, or a coarser "nice" step when 10 mm would crowd the labels;
# zoomed so far in that 10 mm labels would be screens apart, a finer one.
_LABEL_STEPS = tuple(m * 10.0 ** e for e in range(1, 14) for m in (1, 2, 5))
_FINE_LABEL_STEPS = tuple(m * 10.0 ** e for e in (-1, 0) for m in (1, 2, 5))


def margin_mm(scale: float) -> float:
    """The margin around a picture of side `scale` mm (14 mm for the book's 100)."""
    # written so that it is exactly 14.0 at 100 and 140.0 at 1000 (0.14 * 100 is not)
    return max(MARGIN_MM, MARGIN_MM * float(scale) / 100.0)


def axis_overshoot_mm(scale: float) -> float:
    return AXIS_OVERSHOOT_MM * style.ink_scale(scale)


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


def _family_fade(step: float, ppm: float, look: "PaperLook") -> float:
    spacing = step * ppm / look.px_per_ui
    return _fade(spacing / _SUB_MM_FADE if step < 1 else spacing)


def _is_multiple(k: int, step: float, coarser: float) -> bool:
    """Whether k * step is a multiple of `coarser` (steps are 1 or 5 times a power of
    ten, so the ratio is a whole number; no float remainder)."""
    ratio = round(coarser / step)
    return ratio >= 1 and k % ratio == 0


def _mix(a: QColor, b: QColor, t: float) -> QColor:
    t = min(1.0, max(0.0, t))
    # the stubs type getRgbF() as object; it is the (r, g, b, a) tuple of floats
    rgba_a = cast(tuple[float, float, float, float], a.getRgbF())
    rgba_b = cast(tuple[float, float, float, float], b.getRgbF())
    return QColor.fromRgbF(*(x + (y - x) * t for x, y in zip(rgba_a, rgba_b, strict=True)))


def _family_color(level: float) -> QColor:
    """Fine at level 0, stronger at 1, strongest from 2 on; in between, a blend.
    A family's level is how many finer families are visible (fractions while they
    fade), so at zoom 1 that is 1 mm fine, 5 mm stronger, 10 mm strongest, and when
    zoomed out the coarser families take those roles over smoothly."""
    if level <= 1.0:
        return _mix(style.GRID_1MM, style.GRID_5MM, level)
    return _mix(style.GRID_5MM, style.GRID_10MM, level - 1.0)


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
    fades = [_family_fade(step, ppm, look) for step in _STEPS]
    level = 0.0
    for n, (step, fade) in enumerate(zip(_STEPS, fades, strict=True)):
        if fade <= 0.0:
            continue
        # Each line is drawn once, by the coarsest family it belongs to.
        coarser = [s for s, f in zip(_STEPS[n + 1:], fades[n + 1:], strict=True) if f > 0.0]
        color = _family_color(level)
        color.setAlphaF(color.alphaF() * fade)
        level += fade
        pen = QPen(color, look.hairline)
        pen.setCosmetic(True)
        painter.setPen(pen)
        lines = [QLineF(k * step, y0, k * step, y1) for k in _multiples(x0, x1, step)
                 if not any(_is_multiple(k, step, c) for c in coarser)]
        lines += [QLineF(x0, k * step, x1, k * step) for k in _multiples(y0, y1, step)
                  if not any(_is_multiple(k, step, c) for c in coarser)]
        if lines:
            painter.drawLines(lines)


def _square(painter: QPainter, scale: float, look: PaperLook) -> None:
    pen = QPen(style.SQUARE, 1.5 * look.hairline)
    pen.setCosmetic(True)
    pen.setJoinStyle(Qt.PenJoinStyle.MiterJoin)
    painter.setPen(pen)
    painter.setBrush(Qt.BrushStyle.NoBrush)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    painter.drawRect(QRectF(0.0, 0.0, scale, scale))


def _axes(painter: QPainter, frame: QRectF, ppm: float, scale: float,
          look: PaperLook) -> None:
    """x and y axes from a little before the origin to past the square, with
    arrowheads and "X" / "Y" like the book's GraphPaper."""
    end = scale + axis_overshoot_mm(scale)
    start = -min(axis_overshoot_mm(scale) / 2, 0.5 * margin_mm(scale))
    pen = QPen(style.AXIS, 1.5 * look.hairline)
    pen.setCosmetic(True)
    painter.setPen(pen)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    painter.drawLine(QLineF(start, 0.0, end, 0.0))
    painter.drawLine(QLineF(0.0, start, 0.0, end))
    t = painter.worldTransform()
    painter.save()
    painter.resetTransform()
    painter.setPen(Qt.PenStyle.NoPen)
    painter.setBrush(style.AXIS)
    for head in _arrowheads(t, scale, look):
        painter.drawPolygon(head)
    painter.setFont(_letter_font(look))
    painter.setPen(style.AXIS)
    for (origin, letter) in _letters(t, scale, look):
        painter.drawText(origin, letter)
    painter.restore()


def _arrow_size(look: PaperLook) -> tuple[float, float]:
    """(length, half width) of an arrowhead, in device pixels."""
    return 10 * look.px_per_ui, 3.5 * look.px_per_ui


def _arrowheads(t: QTransform, scale: float, look: PaperLook) -> list[QPolygonF]:
    """The x and y axes' arrowheads on the device (t maps scene mm to the device)."""
    end = scale + axis_overshoot_mm(scale)
    tip_x, tip_y = t.map(QPointF(end, 0.0)), t.map(QPointF(0.0, end))
    length, half = _arrow_size(look)
    # Directions on the device: +x is right, +y (scene) is up on the device.
    return [QPolygonF([tip_x, tip_x + QPointF(-length, -half), tip_x + QPointF(-length, half)]),
            QPolygonF([tip_y, tip_y + QPointF(-half, length), tip_y + QPointF(half, length)])]


def _label_gap(look: PaperLook) -> float:
    """From an axis to its numbers, device px: past half an arrowhead (3.5 px) with
    room to spare, so a number beside the arrow's shaft is not under its head."""
    return _arrow_size(look)[1] + 2 * look.px_per_ui


def _letter_font(look: PaperLook) -> QFont:
    font = QFont()
    font.setPixelSize(max(1, round(1.25 * look.font_px)))
    font.setBold(True)
    return font


def _letters(t: QTransform, scale: float, look: PaperLook):
    """[(baseline origin, "X"), (baseline origin, "Y")] in device pixels: "X" right
    of the x axis' arrow, "Y" above the y axis' arrow."""
    end = scale + axis_overshoot_mm(scale)
    fm = QFontMetricsF(_letter_font(look))
    u = look.px_per_ui
    tip_x, tip_y = t.map(QPointF(end, 0.0)), t.map(QPointF(0.0, end))
    return [(tip_x + QPointF(4 * u, fm.capHeight() / 2), "X"),
            (tip_y + QPointF(-fm.horizontalAdvance("Y") / 2, -4 * u), "Y")]


def _mark_boxes(t: QTransform, scale: float, look: PaperLook) -> list[QRectF]:
    """Where the arrowheads and "X" and "Y" are on the device, with a little room
    around them: no number may sit there."""
    fm = QFontMetricsF(_letter_font(look))
    pad = 3 * look.px_per_ui
    boxes = [QRectF(o.x() - pad, o.y() - fm.ascent() - pad,
                    fm.horizontalAdvance(c) + 2 * pad, fm.height() + 2 * pad)
             for o, c in _letters(t, scale, look)]
    boxes += [head.boundingRect().adjusted(-pad, -pad, pad, pad)
              for head in _arrowheads(t, scale, look)]
    return boxes


def _label_text(v: float, step: float) -> str:
    """A label as people write it: "30", "-1000", "0.2" (no float noise)."""
    decimals = max(0, -math.floor(math.log10(step) + 1e-9))
    text = f"{v:.{decimals}f}"
    return "0" if text.strip("-0.") == "" else text


def _label_step(ppm: float, font_px: float, widest: float = 0.0) -> float:
    """The label spacing (mm) at ppm device px per mm: 10 mm when that leaves room
    between the labels, coarser when it does not (`widest`: the widest label, px),
    finer when 10 mm labels would be so far apart that few or none show."""
    need = max(3.5 * font_px, widest + 1.5 * font_px)   # room for "-1000" and more
    if 10 * ppm >= 7 * need:        # from about 27 px per mm at the screen's 11 px font
        for s in _FINE_LABEL_STEPS:
            if s * ppm >= 2 * need:
                return s
    for s in _LABEL_STEPS:
        if s * ppm >= need:
            return s
    return _LABEL_STEPS[-1]


def _label_rows(painter: QPainter, frame: QRectF, ppm: float, scale: float,
                look: PaperLook):
    """Where the numbers go, in device pixels: yields (sticky, x, baseline, text).

    Numbers run every 10 mm (coarser when zoomed out) below the x axis and left of
    the y axis.  When an axis is panned out of `frame`, its numbers stick to the
    frame's edge instead (sticky=True) so the coordinates stay readable."""
    t = painter.worldTransform()
    fm = QFontMetricsF(_label_font(look))
    far = max(abs(frame.left()), abs(frame.right()), abs(frame.top()), abs(frame.bottom()))
    widest = fm.horizontalAdvance(_label_text(-far, 10.0)) if far >= 1e4 else 0.0
    step = _label_step(ppm, look.font_px, widest)
    top_left = t.map(QPointF(frame.left(), frame.bottom()))
    bottom_right = t.map(QPointF(frame.right(), frame.top()))
    origin = t.map(QPointF(0.0, 0.0))
    gap = _label_gap(look)
    # Leave out a number that would sit on an arrowhead, the "X" or the "Y" (at any
    # zoom: at about 30 px per mm "110" used to hide under them).
    marks = _mark_boxes(t, scale, look)

    def clear_of_marks(x, baseline, w):
        box = QRectF(x, baseline - fm.ascent(), w, fm.height())
        return not any(box.intersects(b) for b in marks)

    natural = origin.y() + gap + fm.ascent()
    base = min(max(natural, top_left.y() + gap + fm.ascent()),
               bottom_right.y() - gap - fm.descent())
    for k in _multiples(frame.left(), frame.right(), step):
        v = k * step
        text = _label_text(v, step)
        w = fm.horizontalAdvance(text)
        x = t.map(QPointF(v, 0.0)).x() - w / 2
        if k != 0 and clear_of_marks(x, base, w):
            yield base != natural, x, base, text

    natural = origin.x() - gap
    for k in _multiples(frame.top(), frame.bottom(), step):
        v = k * step
        text = _label_text(v, step)
        w = fm.horizontalAdvance(text)
        right = min(max(natural, top_left.x() + gap + w), bottom_right.x() - gap)
        y = t.map(QPointF(0.0, v)).y() + fm.capHeight() / 2
        if k != 0 and clear_of_marks(right - w, y, w):
            yield right != natural, right - w, y, text

    yield (False, origin.x() - gap - fm.horizontalAdvance("0"),
           origin.y() + gap + fm.ascent(), "0")


def _label_font(look: PaperLook) -> QFont:
    font = QFont()
    font.setPixelSize(max(1, round(look.font_px)))
    return font


def _labels(painter: QPainter, frame: QRectF, ppm: float, scale: float,
            look: PaperLook) -> None:
    """The numbers printed on the paper beside the axes (not the sticky ones)."""
    rows = [r for r in _label_rows(painter, frame, ppm, scale, look) if not r[0]]
    painter.save()
    painter.resetTransform()
    painter.setFont(_label_font(look))
    painter.setPen(style.LABEL)
    for _, x, y, text in rows:
        painter.drawText(QPointF(x, y), text)
    painter.restore()


def paint_rulers(painter: QPainter, frame: QRectF, px_per_mm: float, scale: float,
                 look: PaperLook = SCREEN) -> None:
    """The numbers of an axis panned out of `frame`, at the frame's edge on a paper-
    coloured backing (drawn above the drawing, as a ruler would be)."""
    rows = [r for r in _label_rows(painter, frame, px_per_mm, scale, look) if r[0]]
    if not rows:
        return
    font = _label_font(look)
    fm = QFontMetricsF(font)
    pad = 2 * look.px_per_ui
    painter.save()
    painter.resetTransform()
    painter.setFont(font)
    backing = QColor(style.PAPER)
    backing.setAlphaF(0.85)
    for _, x, y, text in rows:
        box = QRectF(x - pad, y - fm.ascent() - pad / 2,
                     fm.horizontalAdvance(text) + 2 * pad, fm.height() + pad)
        painter.fillRect(box, backing)
        painter.setPen(style.LABEL)
        painter.drawText(QPointF(x, y), text)
    painter.restore()
