"""How the canvas draws a Drawing's dots and segments, behind one small interface.

A layer owns the scene items for one Drawing.  GraphPaper only calls:

    set_drawing(drawing, model, source=None)
                                    show this Drawing (model: the displayed dc.Model;
                                    source: the loaded one when they differ, for the
                                    tooltips' "file:" coordinates)
    set_dots_visible(on) / set_segments_visible(on)
    tooltip_at(scene_pos, tolerance=0.0) -> str | None
    clear()

ItemLayer makes one QGraphicsItem per dot and per segment: simple, and quick enough
up to about 1e4 items.  A batched layer (one item painting every segment straight from
the Drawing's arrays, with a vectorized hover lookup) can replace it without touching
the window.
"""

from __future__ import annotations

from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtWidgets import (
    QGraphicsEllipseItem,
    QGraphicsItem,
    QGraphicsLineItem,
    QGraphicsRectItem,
    QGraphicsScene,
)

from . import style
from .tooltips import edge_tooltip, vertex_tooltip

# Plain Qt items, not Python subclasses: a subclass makes Qt ask Python for every
# paint() and boundingRect(), which costs about 20 us per item per repaint.  Each
# item's row in the Drawing is its place in the layer's list, kept in data(ROW).
ROW = 0


def _dot_rect(ink: float) -> QRectF:
    r = style.DOT_RADIUS_MM * ink
    return QRectF(-r, -r, 2 * r, 2 * r)


def _new_dot(parent: QGraphicsItem, row: int, ink: float = 1.0) -> QGraphicsEllipseItem:
    item = QGraphicsEllipseItem(_dot_rect(ink), parent)
    item.setPen(style.dot_pen())
    item.setBrush(style.dot_brush())
    item.setData(ROW, row)
    return item


def _new_segment(parent: QGraphicsItem, row: int, ink: float = 1.0) -> QGraphicsLineItem:
    item = QGraphicsLineItem(parent)
    item.setPen(style.segment_pen(ink))
    item.setData(ROW, row)
    return item


def _container(scene: QGraphicsScene, z: float) -> QGraphicsRectItem:
    # An invisible parent: its z-value stacks all its children at once, and hiding
    # it hides them all, including children added later.
    item = QGraphicsRectItem()
    item.setFlag(QGraphicsItem.GraphicsItemFlag.ItemHasNoContents, True)
    item.setZValue(z)
    scene.addItem(item)
    return item


class ItemLayer:
    """One QGraphicsItem per dot and per segment, reused from one Drawing to the next
    (a rotate click moves the items instead of making new ones)."""

    def __init__(self, scene: QGraphicsScene):
        self._scene = scene
        self._segment_parent = _container(scene, style.SEGMENT_Z)
        self._dot_parent = _container(scene, style.DOT_Z)
        self._dots: list[QGraphicsEllipseItem] = []
        self._segments: list[QGraphicsLineItem] = []
        self._drawing = None
        self._model = None
        self._source = None
        self._ink = 1.0

    # -- the interface ------------------------------------------------------------
    def set_drawing(self, drawing, model, source=None) -> None:
        self._drawing, self._model, self._source = drawing, model, source
        ink = style.ink_scale(drawing.scale)
        if ink != self._ink:
            # a bigger picture: dots and segments grow with it (style.ink_scale)
            self._ink = ink
            rect, pen = _dot_rect(ink), style.segment_pen(ink)
            for item in self._dots:
                item.setRect(rect)
            for item in self._segments:
                item.setPen(pen)
        dots = drawing.dots
        _resize(self._dots, len(dots), lambda i: _new_dot(self._dot_parent, i, ink),
                self._scene)
        for item, p in zip(self._dots, dots.tolist(), strict=True):
            item.setPos(p[0], p[1])
        segs = drawing.segments
        _resize(self._segments, len(segs),
                lambda i: _new_segment(self._segment_parent, i, ink), self._scene)
        for item, s in zip(self._segments, segs.tolist(), strict=True):
            item.setLine(QLineF(s[0][0], s[0][1], s[1][0], s[1][1]))

    def set_dots_visible(self, on: bool) -> None:
        self._dot_parent.setVisible(bool(on))

    def set_segments_visible(self, on: bool) -> None:
        self._segment_parent.setVisible(bool(on))

    def clear(self) -> None:
        _resize(self._dots, 0, None, self._scene)
        _resize(self._segments, 0, None, self._scene)
        self._drawing = self._model = self._source = None

    def tooltip_at(self, scene_pos: QPointF, tolerance: float = 0.0) -> str | None:
        """The tooltip of the visible dot or segment under scene_pos, or else the
        nearest one within `tolerance` mm.  Dots win over segments, as they are drawn
        above them."""
        if self._drawing is None:
            return None
        pos = QPointF(scene_pos)
        t = float(tolerance)
        # Widen the probe in steps so that a near item wins over a farther one.
        for probe in [1e-6] + ([t / 4, t / 2, t] if t > 0 else []):
            hit = self._hit(pos, probe)
            if hit is not None:
                return hit
        return None

    def _hit(self, pos: QPointF, t: float) -> str | None:
        probe = QRectF(pos.x() - t, pos.y() - t, 2 * t, 2 * t)
        dots, segment = [], None
        for item in self._scene.items(probe, Qt.ItemSelectionMode.IntersectsItemShape,
                                      Qt.SortOrder.DescendingOrder):
            if not item.isVisible():
                continue
            parent = item.parentItem()
            if parent is self._dot_parent:
                d = item.pos() - pos
                dots.append((d.x() * d.x() + d.y() * d.y(), item.data(ROW)))
            elif parent is self._segment_parent and segment is None:
                segment = item.data(ROW)
        if dots:
            return self._dot_text(min(dots)[1])
        if segment is not None:
            return self._segment_text(segment)
        return None

    # -- for tests and the status bar ---------------------------------------------
    @property
    def n_items(self) -> int:
        return len(self._dots) + len(self._segments)

    def _dot_text(self, i: int) -> str:
        d = self._drawing
        v = int(d.dot_vertices[i])
        file = None if self._source is None else self._source.vertices[v]
        return vertex_tooltip(v, self._model.vertices[v], d.dots[i], file=file)

    def _segment_text(self, i: int) -> str:
        d = self._drawing
        e = int(d.segment_edges[i])
        ends = self._model.edges[e]
        files = None if self._source is None else self._source.vertices[ends]
        return edge_tooltip(e, ends, d.segments[i], d.segment_clipped[i],
                            sources=self._model.vertices[ends], files=files)


def _resize(items: list, n: int, make, scene: QGraphicsScene) -> None:
    """Grow or shrink `items` to n, making item i with make(i) and taking surplus
    ones out of the scene (their Python references go with them)."""
    while len(items) < n:
        items.append(make(len(items)))
    while len(items) > n:
        scene.removeItem(items.pop())
