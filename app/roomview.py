"""RoomView: the room (issue 15), the apparatus seen from beside it, as Figure 3.7(a).

A QGraphicsView over the room's Drawing (dc.render_room), drawn by the same
ArrayLayer as the picture, told apart by part (layers.Parts, style.ROOM_PENS).  It
always shows the whole picture square of the observer's View, fitted to the widget:
the observer's window already holds the room, and zooming is the observer's (the
wheel), not the widget's.

It only shows and reports; the window turns what it reports into RoomState and
controller commands:

    item_hovered(("dot" | "segment", row) | None)   the room drawing's item under the mouse
    orbit_dragged(dx, dy)                            a drag, in pixels since the last report
    zoomed(notches)                                  the wheel, +1 a notch away from the user
    move_requested(axis, sign, fine)                 arrows (x, y) and Page Up/Down (z)
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QPointF, QRect, QRectF, Qt, Signal
from PySide6.QtGui import QColor, QCursor, QPainter, QPen, QTransform
from PySide6.QtWidgets import QGraphicsScene, QGraphicsView, QSplitter, QWidget

from . import style
from .layers import ArrayLayer, Parts

#: Hover tolerance in screen pixels, as the paper's.
PICK_PX = 4.0
#: White space around the observer's picture square, as a fraction of its side.
MARGIN = 0.02
#: The keys that move the models: key -> (axis, sign).  The picture's X is mirrored
#: (X grows as x falls), so Right moves the models toward -x: to the right in the
#: picture, and in the room as the default observer sees it.
MOVE_KEYS = {
    Qt.Key.Key_Right: (0, -1), Qt.Key.Key_Left: (0, +1),
    Qt.Key.Key_Up: (1, +1), Qt.Key.Key_Down: (1, -1),
    Qt.Key.Key_PageUp: (2, +1), Qt.Key.Key_PageDown: (2, -1),
}
#: What the view says in its corner, so that a student knows what it answers to.
HINT = ("The room: drag to orbit, wheel to come closer; click, then arrows and "
        "Page Up/Down move the models (Shift: finely)")


class RoomView(QGraphicsView):
    item_hovered = Signal(object)
    orbit_dragged = Signal(float, float)
    zoomed = Signal(float)
    move_requested = Signal(int, int, bool)

    def __init__(self, parent=None):
        super().__init__(parent)
        self._scene = QGraphicsScene(self)
        self._scene.setItemIndexMethod(QGraphicsScene.ItemIndexMethod.NoIndex)
        self.setScene(self._scene)
        self._layer = ArrayLayer(self._scene)
        self._scale = 100.0
        self._hovered = None
        self._drag_from: QPointF | None = None
        self._eye: QPointF | None = None           # where E is, for its label
        style.set_up_canvas(self)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)     # the arrow keys come here
        self.setMinimumSize(200, 200)
        self.setToolTip("")
        self._fit()

    @property
    def layer(self) -> ArrayLayer:
        return self._layer

    # -- what is shown ------------------------------------------------------------
    def show_room(self, room_drawing, parts: Parts, eye=None) -> None:
        """Show a dc.RoomDrawing, told apart by `parts`; eye: (X, Y) mm of E's dot,
        for its label (None when E is out of the observer's view)."""
        d = room_drawing.drawing
        self._layer.set_drawing(d, [], parts=parts)
        self._eye = None if eye is None else QPointF(float(eye[0]), float(eye[1]))
        if float(d.scale) != self._scale:
            self._scale = float(d.scale)
            self._fit()
        self._reprobe()

    def _reprobe(self) -> None:
        """A new room drawing (an orbit, a zoom, a new picture) moves its items under a
        resting mouse, and its rows mean other items: say what is under the mouse now
        (nothing, when it is elsewhere), or the old highlight would stay forever."""
        had, self._hovered = self._hovered, None
        vp = self.viewport()
        pos = vp.mapFromGlobal(QCursor.pos())
        inside = self.underMouse() and vp.rect().contains(QPointF(pos).toPoint())
        hit = self.item_at(QPointF(pos)) if inside else None
        if had is not None or hit is not None:
            self._hovered = hit
            self.item_hovered.emit(hit)
        # no viewport().update() of its own: the layer's items, changed with the
        # drawing, have the scene update the whole viewport (FullViewportUpdate) in
        # the same event-loop turn as the paper; one more here painted the room view
        # a second time after every new picture made in place (a scene rendered on
        # the worker still gets two: see docs/benchmarks.md, "Show the room")

    def _fit(self) -> None:
        """The observer's whole picture square, fitted and centred: y up, as the paper."""
        m = MARGIN * self._scale
        self._scene.setSceneRect(-m, -m, self._scale + 2 * m, self._scale + 2 * m)
        vp = self.viewport().rect()
        k = max(min(vp.width(), vp.height()), 1) / (self._scale + 2 * m)
        self.setTransform(QTransform.fromScale(k, -k))
        self.centerOn(QPointF(self._scale / 2, self._scale / 2))

    def scene_at(self, viewport_pos: QPointF) -> QPointF:
        inv, _ = self.viewportTransform().inverted()
        return inv.map(QPointF(viewport_pos))

    def item_at(self, viewport_pos: QPointF):
        """("dot" | "segment", row) of the room drawing's item at a viewport position."""
        k = self.transform().m11()
        return self._layer.item_at(self.scene_at(viewport_pos), PICK_PX / max(k, 1e-12))

    def tooltip_at(self, viewport_pos: QPointF) -> str | None:
        k = self.transform().m11()
        return self._layer.tooltip_at(self.scene_at(viewport_pos), PICK_PX / max(k, 1e-12))

    # -- Qt overrides -------------------------------------------------------------
    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        self._fit()

    def drawBackground(self, painter: QPainter, rect: QRectF | QRect) -> None:
        painter.fillRect(rect, style.PAPER)

    def drawForeground(self, painter: QPainter, rect: QRectF | QRect) -> None:
        # in the viewport's pixels: the labels keep their size whatever the room's
        painter.save()
        painter.resetTransform()
        painter.setPen(QColor(style.LABEL))
        font = painter.font()
        font.setPointSizeF(max(font.pointSizeF() * 0.9, 7.0))
        painter.setFont(font)
        vp = self.viewport().rect()
        painter.drawText(vp.adjusted(8, 6, -8, -6),
                         int(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop
                             | Qt.TextFlag.TextWordWrap), HINT)
        if self._eye is not None:
            p = self.mapFromScene(self._eye)
            bold = painter.font()
            bold.setBold(True)
            painter.setFont(bold)
            painter.setPen(style.AXIS)
            painter.drawText(QPointF(p.x() + 7, p.y() - 7), "E")
        if self.hasFocus():
            # the arrow keys go to the room: say so with a frame
            pen = QPen(style.HIGHLIGHT, 2.0)
            painter.setPen(pen)
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawRect(QRectF(vp).adjusted(1, 1, -1, -1))
        painter.restore()

    def focusInEvent(self, event) -> None:
        super().focusInEvent(event)
        self.viewport().update()

    def hideEvent(self, event) -> None:
        # Qt would pass the keyboard on to the next widget in the Tab chain (the step
        # box, its text selected for the next key to replace): the picture beside the
        # room, where the user was before, has it instead
        had_keyboard = self.hasFocus()
        super().hideEvent(event)
        beside = self._beside() if had_keyboard else None
        if beside is not None:
            beside.setFocus(Qt.FocusReason.OtherFocusReason)

    def _beside(self) -> QWidget | None:
        """The other view of the split the room is in (the picture), if any."""
        split = self.parentWidget()
        if not isinstance(split, QSplitter):
            return None
        for i in range(split.count()):
            w = split.widget(i)
            if (w is not None and w is not self and not w.isHidden()
                    and w.focusPolicy() != Qt.FocusPolicy.NoFocus):
                return w
        return None

    def focusOutEvent(self, event) -> None:
        super().focusOutEvent(event)
        self.viewport().update()

    def mousePressEvent(self, event) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            self._drag_from = event.position()
            self.setFocus(Qt.FocusReason.MouseFocusReason)
            event.accept()
            return
        super().mousePressEvent(event)

    def mouseMoveEvent(self, event) -> None:
        pos = event.position()
        if self._drag_from is not None and event.buttons() & Qt.MouseButton.LeftButton:
            d = pos - self._drag_from
            self._drag_from = pos
            if d.x() or d.y():
                self.orbit_dragged.emit(d.x(), d.y())
            event.accept()
            return
        self._set_hovered(self.item_at(pos))
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            self._drag_from = None
            event.accept()
            return
        super().mouseReleaseEvent(event)

    def leaveEvent(self, event) -> None:
        self._set_hovered(None)
        super().leaveEvent(event)

    def _set_hovered(self, hit) -> None:
        if hit != self._hovered:
            self._hovered = hit
            self.item_hovered.emit(hit)

    def wheelEvent(self, event) -> None:
        delta = event.angleDelta().y() or event.angleDelta().x()
        if delta == 0:
            event.ignore()
            return
        self.zoomed.emit(delta / 120.0)
        event.accept()

    def keyPressEvent(self, event) -> None:
        move = MOVE_KEYS.get(event.key())
        if move is None:
            super().keyPressEvent(event)
            return
        fine = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
        self.move_requested.emit(move[0], move[1], fine)
        event.accept()

    def viewportEvent(self, event) -> bool:
        if event.type() == QEvent.Type.ToolTip:
            return style.answer_tooltip(self, event, self.tooltip_at(QPointF(event.pos())))
        return super().viewportEvent(event)
