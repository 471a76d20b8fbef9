"""Toolbar icons: the platform style's, and the turning arrows for Rotate ±step that
it does not have."""

from __future__ import annotations

import math

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QIcon, QPainter, QPainterPath, QPen, QPixmap, QPolygonF
from PySide6.QtWidgets import QApplication, QStyle


def standard_icon(sp: QStyle.StandardPixmap) -> QIcon:
    """The application style's icon `sp` (Open, Reload, Play...)."""
    return QApplication.style().standardIcon(sp)


def turn_icon(clockwise: bool, color: str = "#2f4f4f", size: int = 32) -> QIcon:
    """A three-quarter circle with an arrowhead, turning clockwise or not (on screen)."""
    pm = QPixmap(size, size)
    pm.fill(Qt.GlobalColor.transparent)
    p = QPainter(pm)
    p.setRenderHint(QPainter.RenderHint.Antialiasing)
    c, r = size / 2, size * 0.32
    pen = QPen(QColor(color), size * 0.1, Qt.PenStyle.SolidLine, Qt.PenCapStyle.FlatCap)
    p.setPen(pen)
    # QPainterPath angles are in degrees, counter-clockwise; leave a gap at the top
    start, span = (120, 300) if not clockwise else (60, -300)
    path = QPainterPath()
    path.arcMoveTo(QRectF(c - r, c - r, 2 * r, 2 * r), start)
    path.arcTo(QRectF(c - r, c - r, 2 * r, 2 * r), start, span)
    p.drawPath(path)
    # arrowhead at the arc's end, pointing along the direction of travel
    end = math.radians(start + span)
    tip = QPointF(c + r * math.cos(end), c - r * math.sin(end))
    sgn = -1 if clockwise else 1
    tangent = QPointF(-math.sin(end) * sgn, -math.cos(end) * sgn)
    normal = QPointF(-tangent.y(), tangent.x())
    h = size * 0.2
    head = QPolygonF([tip + tangent * h, tip + normal * (h * 0.8), tip - normal * (h * 0.8)])
    p.setPen(Qt.PenStyle.NoPen)
    p.setBrush(QColor(color))
    p.drawPolygon(head)
    p.end()
    return QIcon(pm)
