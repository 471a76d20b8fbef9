"""GraphPaper: the canvas.  A QGraphicsView over a scene whose units are millimetres,
y up, showing a Drawing's dots and segments on graph paper (the book's GraphPaper,
Listing 3.6 and Figure 3.8).

The wheel zooms about the cursor (1.2x a notch), dragging pans, hovering a dot or a
segment shows its tooltip (from the layer, so a batched layer can answer too), and
every mouse move reports the position in mm through cursor_moved.  The paper is
drawn in drawBackground (only the exposed part, cosmetic lines); numbers of an axis
that is panned out of sight stick to the view's edge, drawn in drawForeground.

Fit is a mode, as in image viewers: fit_picture() enters it (a new paper starts in
it), and while it holds every resize (a smaller window, maximize, the room shown
beside it) fits the picture again; zooming (wheel, Zoom in/out, True scale) or panning
by a drag leaves it.
"""

from __future__ import annotations

import math
import time
from typing import cast

from PySide6.QtCore import QEvent, QPointF, QRect, QRectF, Qt, Signal
from PySide6.QtGui import QCursor, QPainter, QTransform
from PySide6.QtWidgets import QGraphicsScene, QGraphicsView, QToolTip

from . import style
from .layers import ArrayLayer
from .paper import margin_mm, paint_paper, paint_rulers
from .squareslayer import SquaresItem, square_tooltip

#: Pixels per mm at zoom 1, as the book's GraphPaper (WPF units are 1/96 inch).
PX_PER_MM = 96 / 25.4
#: What true_scale() assumes when the screen reports a physical DPI that cannot be real.
FALLBACK_DPI = 96.0
#: Physical DPI (per logical pixel) that a real screen can have; outside it, fall back.
SANE_DPI = (50.0, 400.0)
#: The zoom may not go beyond these scales (px per mm), so the paper cannot collapse
#: to a point or blow one millimetre up past the screen.  For pictures so large that
#: fitting them needs less, the limits follow the picture (zoom_limits).
MIN_PX_PER_MM = 0.05
MAX_PX_PER_MM = 500.0
#: The scene extends at least this far (mm) from the origin each way: the pannable
#: paper; for big pictures EXTENT_PICTURES times the picture's side.
EXTENT_MM = 50_000.0
EXTENT_PICTURES = 4.0
#: The whole paper, in pixels, must stay well inside Qt's int scroll bar range.
MAX_SCENE_PX = 1e9


def extent_mm(scale: float) -> float:
    """How far the paper runs from the origin each way for a picture of side `scale`."""
    return max(EXTENT_MM, EXTENT_PICTURES * float(scale))


def zoom_limits(scale: float) -> tuple[float, float]:
    """(min, max) px per mm for a picture of side `scale` mm: at least down to a tenth
    of what shows the whole picture on a 1000 px view, at most MAX_PX_PER_MM, and never
    so far in that the paper's width in pixels overflows the scroll bars."""
    side = float(scale) + 2 * margin_mm(scale)
    lo = min(MIN_PX_PER_MM, 100.0 / side)
    hi = min(MAX_PX_PER_MM, MAX_SCENE_PX / (2 * extent_mm(scale)))
    return lo, max(hi, 10 * lo)
#: The keys QGraphicsView would scroll the paper with.
_VIEW_KEYS = (Qt.Key.Key_Left, Qt.Key.Key_Right, Qt.Key.Key_Up, Qt.Key.Key_Down,
              Qt.Key.Key_PageUp, Qt.Key.Key_PageDown, Qt.Key.Key_Home, Qt.Key.Key_End)
#: Hover tolerance in screen pixels: a 0.6 mm segment is hard to hit when zoomed out.
PICK_PX = 4.0


def sane_dpi(physical_dpi: float, device_pixel_ratio: float = 1.0) -> float:
    """Physical dots per inch per *logical* pixel, or FALLBACK_DPI when the screen
    reports nonsense (0, NaN, a projector's 30 or an EDID's 2000)."""
    try:
        dpi = float(physical_dpi) / float(device_pixel_ratio or 1.0)
    except (TypeError, ValueError, ZeroDivisionError):
        return FALLBACK_DPI
    if not (SANE_DPI[0] <= dpi <= SANE_DPI[1]):      # also false for NaN
        return FALLBACK_DPI
    return dpi


class GraphPaper(QGraphicsView):
    """Scene units are mm, y up (view transform flips y and scales by 96/25.4 px per mm
    at zoom 1)."""

    cursor_moved = Signal(float, float)      # scene position in mm (y up) under the mouse
    painted = Signal(float)                  # seconds the last repaint of the view took
    #: ("dot" | "segment", row of the Drawing) under the mouse, or None; only while
    #: report_items is on (the room is shown), and only when it changes
    item_hovered = Signal(object)

    def __init__(self, parent=None):
        super().__init__(parent)
        # the Fit mode: a new paper shows the whole picture at whatever size it gets
        self._fitting = True
        self._dragging = False       # the left button is down: a drag pans
        self._scene = QGraphicsScene(self)
        self._set_extent(100.0)
        # Every item moves on every rotate click: a BSP index would be rebuilt each
        # time for nothing.
        self._scene.setItemIndexMethod(QGraphicsScene.ItemIndexMethod.NoIndex)
        self.setScene(self._scene)
        self._layer = ArrayLayer(self._scene)
        self._squares: SquaresItem = SquaresItem()         # the scene owns it; we keep the reference
        self._scene.addItem(self._squares)
        self._square_names: list[str] = []
        self._tip_shown = False      # the tooltip on screen is one of ours
        self.report_items = False    # emit item_hovered (a hit test per mouse move)
        #: hook(scene_pos, tolerance mm, text or None) -> text or None: what the error
        #: overlay adds to a tooltip (app/overlay.py), or None
        self.tooltip_hook = None
        self._hovered = None
        self._scale = 100.0          # the picture square's side (drawing.scale)
        # zooming is done by hand (zoom_by / wheelEvent keep their own anchor); the
        # labels stay on screen when the axes are panned away, so every repaint
        # redraws the whole background rather than scrolling the old pixels
        style.set_up_canvas(self)
        self.setDragMode(QGraphicsView.DragMode.ScrollHandDrag)
        self.setResizeAnchor(QGraphicsView.ViewportAnchor.AnchorViewCenter)
        # Painting the graph paper is most of a repaint (~70 ms at 1200 x 900): keep
        # it as a pixmap, so that a rotate click only repaints the dots and segments.
        # Zooming and resizing drop the cache by themselves; panning does below.
        self.setCacheMode(QGraphicsView.CacheModeFlag.CacheBackground)
        self._set_px_per_mm(PX_PER_MM)
        self.centerOn(self.picture_rect().center())

    # -- what is shown ------------------------------------------------------------
    def show_drawing(self, drawing, model, source=None, names=None) -> None:
        """Show a dc.Drawing; `model` is the displayed dc.Model, or one per model of the
        scene (for tooltips' 3D source), `source` the loaded one(s) when they differ
        (placed or rotated: the tooltips then give the file's coordinates too), `names`
        the models' names (tooltips name the model when there are several).  Replaces
        what was shown, reusing items where it can (a rotate click calls this 30 times
        a second: don't rebuild the scene or the background)."""
        scale = float(drawing.scale)
        if scale != self._scale:
            self._scale = scale
            self._set_extent(scale)
            self._set_px_per_mm(self.px_per_mm())        # within the new limits
            self.resetCachedContent()                    # the paper shows the scale
            self.viewport().update()
        self._layer.set_drawing(drawing, model, source, names)
        self._hovered = None          # the rows name the old drawing's items
        self._refresh_tooltip()

    def _refresh_tooltip(self) -> None:
        """A new drawing moves the items under a tooltip the paper showed: say what is
        under the mouse now, or hide it (a stale one would give old coordinates)."""
        if not (self._tip_shown and QToolTip.isVisible()):
            return
        vp = self.viewport()
        pos = vp.mapFromGlobal(QCursor.pos())
        text = self.item_tooltip_at(self.scene_at(QPointF(pos))) \
            if vp.rect().contains(QPointF(pos).toPoint()) else None
        if text:
            if text != QToolTip.text():
                QToolTip.showText(QCursor.pos(), text, vp)
        else:
            QToolTip.hideText()
            self._tip_shown = False

    def _set_extent(self, scale: float) -> None:
        e = extent_mm(scale)
        self._scene.setSceneRect(-e, -e, 2 * e, 2 * e)

    def set_dots_visible(self, on: bool) -> None:
        self._layer.set_dots_visible(on)

    def set_segments_visible(self, on: bool) -> None:
        self._layer.set_segments_visible(on)

    def set_halo(self, on: bool, plan=None) -> None:
        """Haloed lines (Exercise 3.4): nearer segments cut gaps into farther ones;
        plan: the drawing's dc.Halo, made with the render."""
        self._layer.set_halo(on, plan)

    def set_hidden_lines(self, lines) -> None:
        """View ▸ Hidden lines: the picture's rendering.HiddenLines (its hidden pieces
        drawn dashed when its mode is "dashed"), or None."""
        self._layer.set_hidden_lines(lines)

    def set_style(self, name: str) -> None:
        """The drawing style: "auto", "book" or "light" (app/layers.py)."""
        self._layer.set_style(name)

    def picture_rect(self) -> QRectF:
        """The picture square 0..scale plus m = margin_mm(scale) on every side (room for
        the axes' labels and arrows), in scene mm, y up: x and y from -m to scale + m."""
        m = margin_mm(self._scale)
        return QRectF(-m, -m, self._scale + 2 * m, self._scale + 2 * m)

    def item_tooltip_at(self, scene_pos: QPointF) -> str | None:
        """What hovering at scene_pos (mm, y up) shows: the topmost visible dot or
        segment within a few screen pixels, else the graph-paper method's square
        there, or None."""
        text = self._layer.tooltip_at(QPointF(scene_pos), PICK_PX / self.px_per_mm())
        if text is None:
            ij = self._squares.square_at(scene_pos.x(), scene_pos.y())
            if ij is not None:
                text = square_tooltip(self._squares.squares, *ij, self._square_names)
        if self.tooltip_hook is not None:
            text = self.tooltip_hook(QPointF(scene_pos), PICK_PX / self.px_per_mm(), text)
        return text

    def show_squares(self, squares, names=()) -> None:
        """The graph-paper method's dc.Squares under the drawing (None: none); `names`
        are the scene's models', for the squares' tooltips."""
        self._squares.set_squares(squares)
        self._square_names = list(names)

    @property
    def squares_item(self) -> SquaresItem:
        return self._squares

    @property
    def layer(self):
        return self._layer

    @property
    def picture_scale(self) -> float:
        return self._scale

    # -- zoom ---------------------------------------------------------------------
    def px_per_mm(self) -> float:
        """The current scale: screen (logical) pixels per scene mm."""
        return self.transform().m11()

    def fit_picture(self) -> None:
        """Zoom and centre so that picture_rect() fills the view, and stay so (the Fit
        mode) across resizes until the user zooms or pans."""
        self._fitting = True
        self._fit()

    def is_fitting(self) -> bool:
        """Whether the Fit mode holds: a resize fits the picture again."""
        return self._fitting

    def _fit(self) -> None:
        r = self.picture_rect()
        vp = self.viewport().rect()
        if vp.width() < 2 or vp.height() < 2:
            return
        self._set_px_per_mm(min(vp.width() / r.width(), vp.height() / r.height()))
        self.centerOn(r.center())

    def true_scale(self) -> None:
        """1:1: 10 mm on screen measure 10 mm, from the screen's physical DPI (or
        FALLBACK_DPI when it reports nonsense), keeping the view's centre."""
        screen = self.screen()
        dpi = sane_dpi(screen.physicalDotsPerInch(), screen.devicePixelRatio()) \
            if screen is not None else FALLBACK_DPI
        self._zoom_to(dpi / 25.4, self._viewport_center())

    def zoom_by(self, factor: float) -> None:
        """Zoom by `factor` (> 1 zooms in) about the view's centre."""
        self._zoom_to(self.px_per_mm() * float(factor), self._viewport_center())

    def scene_at(self, viewport_pos: QPointF) -> QPointF:
        """Scene mm (y up) under a viewport position, without rounding to pixels."""
        inv, _ = self.viewportTransform().inverted()
        return inv.map(QPointF(viewport_pos))

    def _viewport_center(self) -> QPointF:
        return QPointF(self.viewport().rect().center()) + QPointF(0.5, 0.5)

    def zoom_limits(self) -> tuple[float, float]:
        """(min, max) px per mm for the picture shown."""
        return zoom_limits(getattr(self, "_scale", 100.0))

    def _set_px_per_mm(self, k: float) -> None:
        lo, hi = self.zoom_limits()
        k = min(hi, max(lo, k))
        self.setTransform(QTransform.fromScale(k, -k))
        self._report_cursor()

    def _report_cursor(self) -> None:
        """Tell where the mouse is after the paper moved under it (zoom, pan by keys,
        resize): the status bar must not keep the old position."""
        vp = self.viewport()
        pos = vp.mapFromGlobal(QCursor.pos())
        if vp.underMouse() and vp.rect().contains(QPointF(pos).toPoint()):
            p = self.scene_at(QPointF(pos))
            self.cursor_moved.emit(p.x(), p.y())
        else:
            self.cursor_moved.emit(math.nan, math.nan)

    def scrollContentsBy(self, dx: int, dy: int) -> None:
        # the paper's numbers depend on what is visible: draw it afresh, not scrolled
        self.resetCachedContent()
        if self._dragging and (dx or dy):
            self._fitting = False           # the user panned: the picture stays put
        super().scrollContentsBy(dx, dy)
        self._report_cursor()

    def _zoom_to(self, k: float, anchor: QPointF) -> None:
        """Set the scale to k px/mm keeping the scene point under `anchor` (viewport
        pixels) where it is.  The user's zoom: it ends the Fit mode."""
        if not (k > 0):
            return
        self._fitting = False
        fixed = self.scene_at(anchor)
        self._set_px_per_mm(k)
        moved = self.viewportTransform().map(fixed) - anchor
        h, v = self.horizontalScrollBar(), self.verticalScrollBar()
        h.setValue(h.value() + round(moved.x()))
        v.setValue(v.value() + round(moved.y()))

    # -- Qt overrides -------------------------------------------------------------
    def resizeEvent(self, event) -> None:
        super().resizeEvent(event)
        if self._fitting:
            # here, not on a timer: no frame is ever painted with the old fit
            self._fit()

    def mousePressEvent(self, event) -> None:
        self._dragging = event.button() == Qt.MouseButton.LeftButton
        super().mousePressEvent(event)

    def mouseReleaseEvent(self, event) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            self._dragging = False
        super().mouseReleaseEvent(event)

    def drawBackground(self, painter: QPainter, rect: QRectF | QRect) -> None:
        # Qt passes the QRectF of the C++ signature; the stubs widen it to what PySide
        # would convert
        paint_paper(painter, cast(QRectF, rect), self._visible_rect(), self.px_per_mm(), self._scale)

    def drawForeground(self, painter: QPainter, rect: QRectF | QRect) -> None:
        paint_rulers(painter, self._visible_rect(), self.px_per_mm(), self._scale)

    def _visible_rect(self) -> QRectF:
        """The scene rect (mm, y up) that the viewport shows."""
        inv, _ = self.viewportTransform().inverted()
        return inv.mapRect(QRectF(self.viewport().rect()))

    def keyPressEvent(self, event) -> None:
        # QGraphicsView scrolls with the arrows and jumps a page with Page Up/Down, to
        # blank paper far away; in the room the same keys move the models, so here they
        # do nothing rather than something else (drag to pan, Fit to come back)
        if event.key() in _VIEW_KEYS:
            event.ignore()
            return
        super().keyPressEvent(event)

    def wheelEvent(self, event) -> None:
        delta = event.angleDelta().y() or event.angleDelta().x()
        if delta == 0:
            event.ignore()
            return
        # One notch (120) zooms by 1.2; trackpads send smaller steps.
        self._zoom_to(self.px_per_mm() * 1.2 ** (delta / 120.0), event.position())
        event.accept()

    def mouseMoveEvent(self, event) -> None:
        p = self.scene_at(event.position())
        self.cursor_moved.emit(p.x(), p.y())
        if self.report_items and event.buttons() == Qt.MouseButton.NoButton:
            self.hover_at(p)
        super().mouseMoveEvent(event)

    def hover_at(self, scene_pos: QPointF) -> None:
        """Say (item_hovered) which dot or segment is at scene_pos (mm, y up), when
        that changed: what the mouse does, for the room's strings."""
        hit = self._layer.item_at(QPointF(scene_pos), PICK_PX / self.px_per_mm())
        if hit is None:
            ij = self._squares.square_at(scene_pos.x(), scene_pos.y())
            hit = None if ij is None else ("square", *ij)
        self._set_hovered(hit)

    def _set_hovered(self, hit) -> None:
        if hit != self._hovered:
            self._hovered = hit
            self.item_hovered.emit(hit)

    def leaveEvent(self, event) -> None:
        if self.report_items:
            self._set_hovered(None)
        super().leaveEvent(event)

    def viewportEvent(self, event) -> bool:
        if event.type() in (QEvent.Type.Leave, QEvent.Type.ContextMenu):
            # the mouse left the paper, or a menu now covers it (no Leave comes for
            # a popup): the last position is no longer where the mouse is
            self.cursor_moved.emit(math.nan, math.nan)
        if event.type() == QEvent.Type.Paint:
            t0 = time.perf_counter()
            done = super().viewportEvent(event)
            self.painted.emit(time.perf_counter() - t0)
            return done
        if event.type() == QEvent.Type.ToolTip:
            text = self.item_tooltip_at(self.scene_at(QPointF(event.pos())))
            self._tip_shown = bool(text)
            return style.answer_tooltip(self, event, text)
        return super().viewportEvent(event)
