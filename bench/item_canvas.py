"""The anchor of bench_window.py: the per-item canvas this project drew with at first
(revision ad98457), rebuilt here so that it needs no old revision and fits the window
as it is now.

One QGraphicsItem per dot and per segment, plain Qt items (no Python paint()), moved
from one Drawing to the next rather than made anew, in two invisible parents that
stack and hide them; a hover asks the scene for the items under the pointer.  Every
other duty of a layer (highlight, halo, the hit rows the window asks for) is the
array layer's, whose own painting items are hidden: only the drawing and the hover
are the old canvas's.
"""

from __future__ import annotations

from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QBrush, QPen
from PySide6.QtWidgets import QGraphicsEllipseItem, QGraphicsItem, QGraphicsLineItem, QGraphicsRectItem

from app import style
from app.layers import ArrayLayer

#: Where an item keeps its row in the Drawing.
ROW = 0


def _container(scene, z: float) -> QGraphicsRectItem:
    item = QGraphicsRectItem()
    item.setFlag(QGraphicsItem.GraphicsItemFlag.ItemHasNoContents, True)
    item.setZValue(z)
    scene.addItem(item)
    return item


def _dot_rect(ink: float) -> QRectF:
    r = style.DOT_RADIUS_MM * ink
    return QRectF(-r, -r, 2 * r, 2 * r)


def _segment_pen(ink: float) -> QPen:
    pen = QPen(style.SEGMENT_COLOR, style.SEGMENT_WIDTH_MM * ink)
    pen.setCapStyle(Qt.PenCapStyle.RoundCap)
    return pen


def _dot_pen() -> QPen:
    pen = QPen(style.DOT_OUTLINE, style.DOT_OUTLINE_PX)
    pen.setCosmetic(True)
    return pen


class ItemCanvas(ArrayLayer):
    """The array layer's duties with the per-item canvas's drawing and hover."""

    def __init__(self, scene):
        before = set(scene.items())
        super().__init__(scene)
        self._array_items = [i for i in scene.items() if i not in before]
        for item in self._array_items:
            item.setVisible(False)
        self._segment_parent = _container(scene, style.SEGMENT_Z)
        self._dot_parent = _container(scene, style.DOT_Z)
        self._dot_items: list[QGraphicsEllipseItem] = []
        self._segment_items: list[QGraphicsLineItem] = []
        self._item_ink = 1.0

    def set_drawing(self, drawing, model, *args, **kwargs) -> None:
        super().set_drawing(drawing, model, *args, **kwargs)
        for item in self._array_items:
            item.setVisible(False)
        ink = style.ink_scale(drawing.scale)
        if ink != self._item_ink:
            self._item_ink = ink
            for item in self._dot_items:
                item.setRect(_dot_rect(ink))
            for item in self._segment_items:
                item.setPen(_segment_pen(ink))
        self._resize(self._dot_items, len(drawing.dots), self._new_dot)
        for item, p in zip(self._dot_items, drawing.dots.tolist(), strict=True):
            item.setPos(p[0], p[1])
        self._resize(self._segment_items, len(drawing.segments), self._new_segment)
        for item, s in zip(self._segment_items, drawing.segments.tolist(), strict=True):
            item.setLine(QLineF(s[0][0], s[0][1], s[1][0], s[1][1]))

    def set_dots_visible(self, on: bool) -> None:
        super().set_dots_visible(on)
        self._dot_parent.setVisible(bool(on))

    def set_segments_visible(self, on: bool) -> None:
        super().set_segments_visible(on)
        self._segment_parent.setVisible(bool(on))

    def set_style(self, name: str) -> None:          # the old canvas had one look
        super().set_style(name)
        for item in self._array_items:
            item.setVisible(False)

    def dots_drawn(self) -> bool:
        return self._dot_parent.isVisible()

    def item_at(self, scene_pos: QPointF, tolerance: float = 0.0):
        """("dot" | "segment", row) under scene_pos, asking the scene, in widening
        probes so that a near item wins over a farther one; dots over segments."""
        if not self._dot_items and not self._segment_items:
            return None
        t = float(tolerance)
        for probe in [1e-6] + ([t / 4, t / 2, t] if t > 0 else []):
            r = QRectF(scene_pos.x() - probe, scene_pos.y() - probe, 2 * probe, 2 * probe)
            dots, segment = [], None
            for item in self._scene.items(r, Qt.ItemSelectionMode.IntersectsItemShape,
                                          Qt.SortOrder.DescendingOrder):
                if not item.isVisible():
                    continue
                parent = item.parentItem()
                if parent is self._dot_parent:
                    d = item.pos() - scene_pos
                    dots.append((d.x() * d.x() + d.y() * d.y(), item.data(ROW)))
                elif parent is self._segment_parent and segment is None:
                    segment = item.data(ROW)
            if dots:
                return "dot", min(dots)[1]
            if segment is not None:
                return "segment", segment
        return None

    def _new_dot(self, row: int) -> QGraphicsEllipseItem:
        item = QGraphicsEllipseItem(_dot_rect(self._item_ink), self._dot_parent)
        item.setPen(_dot_pen())
        item.setBrush(QBrush(style.DOT_FILL))
        item.setData(ROW, row)
        return item

    def _new_segment(self, row: int) -> QGraphicsLineItem:
        item = QGraphicsLineItem(self._segment_parent)
        item.setPen(_segment_pen(self._item_ink))
        item.setData(ROW, row)
        return item

    def _resize(self, items: list, n: int, make) -> None:
        """Grow items to n by make(row), or drop the surplus from the scene."""
        while len(items) > n:
            self._scene.removeItem(items.pop())
        items.extend(make(row) for row in range(len(items), n))
