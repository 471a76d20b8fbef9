"""How the canvas draws a Drawing's dots and segments, at any size.

GraphPaper only calls:

    set_drawing(drawing, model, source=None, names=None)
                                    show this Drawing (model: the displayed dc.Model,
                                    or one per model of the scene, as the Drawing's
                                    sources number them; source: the loaded one(s)
                                    when they differ, for the tooltips' "file:"
                                    coordinates; names: the models', for tooltips
                                    when there are several)
    set_dots_visible(on) / set_segments_visible(on) / set_style(name) / set_halo(on)
    set_fast(on)                    the fast look while the picture moves (below)
    tooltip_at(scene_pos, tolerance=0.0) -> str | None
    item_at(scene_pos, tolerance=0.0) -> ("dot" | "segment", row) | None
    set_highlight(dot_rows, segment_rows, lines=None)
                                    the hovered item (rows of the Drawing), and lines
                                    (k, 2, 2) mm to draw over it (the room's strings)
    clear()

The room (app/roomview.py) gives set_drawing a Parts too: then every segment and dot
has a part of the apparatus, painted in that part's pen (style.ROOM_PENS), one
drawLines per part, back to front (style.ROOM_ORDER); only the dots Parts keeps get a
mark, hover finds only the items Parts names, and its text() gives their tooltips.

ArrayLayer paints straight from the Drawing's arrays: two scene items (segments, and
dots above them), each painting everything in one call (`QPainter.drawLines` over the
Drawing's own float64 buffer, handed to Qt without a copy), so a rotate click costs
what the core and Qt's rasterizer cost, not a Python step per item.  Hover goes
through a grid index (hitindex.py), built on the first hover after a new drawing.

Haloed lines (Exercise 3.4, dc.Halo): the segments farthest first, each as a wide
flat-capped stroke in the paper's colour, shortened where it shares an end, then as
itself.  Up to HALO_EXACT_UPTO segments, segment by segment; past it in that many
depth slices (halos then lines, slice by slice): within a slice, lines of about the
same depth do not cut each other, which keeps a frame of 1e6 segments to a few
thousand paint calls.  On pixels, past BURY_FROM segments, those whose halo and line
only touch pixels a nearer slice's halo covers afterwards are left out: an opaque halo
resets its pixels, so they change none (components/buried.py).

Two looks: the book's (0.6 mm green segments with round caps, 1.5 mm plum dots) while
the picture is roomy, and a light one (1 px lines, 2 px square see-through dots; on
export 0.1 mm and 0.2 mm, one and two pixels at the PNG's 254 dpi) when it is crowded
or big.  STYLES: "auto" picks by how crowded the picture is (crowded(): the segments'
mean length against the book's dot) and by count (LIGHT_ABOVE), "book" and "light"
force one.  The automatic light look hides
dots past DOTS_HIDDEN_ABOVE (a million dots are a grey blob); choosing "light"
draws them all.

The fast look (set_fast, View ▸ Fast look while moving): while the picture moves,
on screen only, everything is painted without antialiasing and the segments in
1 px lines (FlatCap, the light look's green), haloed lines with the same halos;
an antialiased 1e5-strand frame costs several times an aliased one in Qt's
rasterizer.  Off again, the painting is exactly what it was: the fast look changes
no state but the flag (no cache, no pen, no array).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable, cast

import numpy as np
import shiboken6
from PySide6.QtCore import QLineF, QPointF, QRectF, Qt
from PySide6.QtGui import QImage, QPaintDevice, QPainter, QPen, QPixmap, QTransform
from PySide6.QtWidgets import QGraphicsItem, QGraphicsScene, QStyleOptionGraphicsItem, QWidget

import durer_core as dc

from . import style
from .components import buried as _buried
from .components.hitindex import HitIndex
from .components.options import STYLES
from .components.tooltips import (
    edge_tooltip,
    hidden_piece_tooltip,
    undrawn_edge_tooltip,
    unmarked_vertex_tooltip,
    vertex_tooltip,
)

#: "auto" draws in the light style past this many dots and segments together (the
#: book's round dots and capped lines cost more to paint) ...
LIGHT_ABOVE = 5_000
#: ... and when the picture is crowded: its segments are on average shorter than this
#: many of the book's dots side by side (the lute's 6 mm segments under 3 mm dots are
#: hidden by them; the cube's 26 mm ones are not).
CROWDED_DOTS = 4.0
#: The automatic light style leaves out the dots past this many.
DOTS_HIDDEN_ABOVE = 50_000
#: Light-style sizes on screen (px) and on paper (mm).
LIGHT_LINE_PX, LIGHT_DOT_PX = 1.0, 2.0
LIGHT_LINE_MM, LIGHT_DOT_MM = 0.1, 0.2
#: A halo clears this many line widths on each side of its line.
HALO_GAP = 1.0
#: Past this many segments, haloed lines are drawn in this many depth slices.
HALO_EXACT_UPTO = 2_000
#: What a halo keeps clear of the lines sharing its ends, for antialiasing (px).
HALO_MARGIN_PX = 1.5
#: From this many segments on, the haloed layer leaves out what no pixel would show
#: (app/components/buried.py: a segment under later halos); fewer cost too little.
BURY_FROM = 50_000
#: How far from its segment a cosmetic line of at most 1 px touches pixel centres (px;
#: Qt's: 1.40 antialiased, 0.89 aliased, tests/app/test_buried.py).
LINE_REACH_PX = 2.0


@dataclass(frozen=True, eq=False)
class Parts:
    """A Drawing told apart by part (the room's, dc.ROOM_PARTS).

    segment_part : (M,) int, each segment's part, an index into dc.ROOM_PARTS
    dot_part     : (K,) int, each dot's
    dots_shown   : (K,) bool, the dots that get a mark
    segment_pick : (M,) bool, the segments hover finds
    dot_pick     : (K,) bool, the dots hover finds (among those shown)
    text         : text(kind, row) -> the tooltip of the Drawing's dot or segment `row`
                   (kind "dot" or "segment"), or None
    """
    segment_part: np.ndarray
    dot_part: np.ndarray
    dots_shown: np.ndarray
    segment_pick: np.ndarray
    dot_pick: np.ndarray
    text: Callable[[str, int], str | None]


def crowded(segments: np.ndarray, dots: np.ndarray, scale: float,
            dot_diameter: float) -> bool:
    """Whether the book's dots (`dot_diameter` mm) would bury the picture: the mean
    length of the `segments` (m, 2, 2) mm is under CROWDED_DOTS dot diameters, or,
    with no segments, the picture's side shared among the `dots` (n, 2) is.  Both
    lengths grow with the picture as its ink does, so a picture enlarged is as
    crowded as the book's."""
    if len(segments):
        d = segments[:, 1] - segments[:, 0]
        spacing = float(np.mean(np.hypot(d[:, 0], d[:, 1])))
    elif len(dots):
        spacing = float(scale) / math.sqrt(len(dots))
    else:
        return False
    return spacing < CROWDED_DOTS * dot_diameter


def _bounds(sorted_parts: np.ndarray) -> np.ndarray:
    """(P + 1,): where each part's run starts in an array sorted by part."""
    return np.searchsorted(sorted_parts, np.arange(len(dc.ROOM_PARTS) + 1))


def _qlines(address: int) -> QLineF:
    """The QLineF at `address`, the first of a run drawLines reads (shiboken6's stubs
    type wrapInstance's result as a Shiboken.Object; it is the type asked for)."""
    return cast(QLineF, shiboken6.wrapInstance(address, QLineF))


class _ArrayItem(QGraphicsItem):
    """One scene item that paints a whole array of dots or of segments."""

    def __init__(self, paint):
        super().__init__()
        self._paint = paint
        self._rect = QRectF()
        self.fast = False       # ArrayLayer.set_fast
        # the exposed rectangle, to skip what is off screen when zoomed in
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemUsesExtendedStyleOption, True)

    def set_rect(self, rect: QRectF) -> None:
        if rect != self._rect:
            self.prepareGeometryChange()
            self._rect = QRectF(rect)
        self.update()

    def boundingRect(self) -> QRectF:
        return self._rect

    def paint(self, painter, option: QStyleOptionGraphicsItem, widget=None) -> None:
        # widget is the view's viewport on screen, None for scene.render() (export)
        on_screen = widget is not None
        # cast: PySide6 6.8's stubs lack the attribute that every version has
        exposed: QRectF = cast(Any, option).exposedRect
        if not (on_screen and self.fast):
            self._paint(painter, exposed, on_screen)
            return
        painter.save()          # the fast look: the same calls, aliased
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, False)
        try:
            self._paint(painter, exposed, on_screen)
        finally:
            painter.restore()


class ArrayLayer:
    # per drawing, None until first needed (set_drawing and clear reset them)
    _bounds: tuple[np.ndarray, np.ndarray] | None       # the segments' (lo, hi) corners
    _index: HitIndex | None
    _halo: dc.Halo | None
    _halo_cache: tuple[tuple[float, float, float], np.ndarray, _Lines] | None
    _halo_image: tuple[tuple, tuple, QImage] | None     # (_halo_cache, look, the layer)
    _bury_scratch: _buried.Scratch | None = None        # memory kept between paints

    def __init__(self, scene: QGraphicsScene):
        self._scene = scene
        self._segment_item = _ArrayItem(self._paint_segments)
        self._segment_item.setZValue(style.SEGMENT_Z)
        self._dot_item = _ArrayItem(self._paint_dots)
        self._dot_item.setZValue(style.DOT_Z)
        # the hovered item, drawn over everything
        self._highlight_item = _ArrayItem(self._paint_highlight)
        self._highlight_item.setZValue(style.HIGHLIGHT_Z)
        scene.addItem(self._segment_item)
        scene.addItem(self._dot_item)
        scene.addItem(self._highlight_item)
        self._style = "auto"
        self._halo_on = False
        self._hidden_parts: frozenset = frozenset()
        self._fast = False
        self.clear()

    # -- the interface ------------------------------------------------------------
    def set_drawing(self, drawing, model, source=None, names=None, parts: Parts | None = None) -> None:
        self._drawing = drawing
        self._models = [model] if isinstance(model, dc.Model) else list(model)
        self._sources = (list(source) if isinstance(source, (list, tuple))
                         else [source] * len(self._models))
        self._names = list(names) if names is not None else [m.name for m in self._models]
        self._ink = style.ink_scale(drawing.scale)
        self._parts = parts
        if parts is None:
            # contiguous float64 views of the Drawing's own arrays: what Qt reads in place
            self._lines = np.ascontiguousarray(drawing.segments, dtype=np.float64)
            self._points = np.ascontiguousarray(drawing.dots, dtype=np.float64)
            self._hit_dot_rows = self._hit_segment_rows = None
        else:
            # sorted by part, so that each part is one run and one drawLines call (a
            # room's segments come so: then as they are; the parts as int8, whose
            # stable sort numpy does by radix, the same order)
            sp = parts.segment_part
            if len(sp) > 1 and not (sp[1:] >= sp[:-1]).all():
                order = np.argsort(sp.astype(np.int8), kind="stable")
                self._lines = np.ascontiguousarray(drawing.segments[order], dtype=np.float64)
                sp = sp[order]
            else:
                self._lines = np.ascontiguousarray(drawing.segments, dtype=np.float64)
            self._segment_bounds = _bounds(sp)
            kept = np.flatnonzero(parts.dots_shown)
            kept = kept[np.argsort(parts.dot_part[kept].astype(np.int8), kind="stable")]
            self._points = np.ascontiguousarray(drawing.dots[kept], dtype=np.float64)
            self._dot_bounds = _bounds(parts.dot_part[kept])
            self._hit_dot_rows = np.flatnonzero(parts.dot_pick & parts.dots_shown)
            self._hit_segment_rows = np.flatnonzero(parts.segment_pick)
        self._bounds = None
        self._index = None
        # counted once per drawing, not per paint; a big one is light by its count
        self._crowded = (len(self._points) + len(self._lines) <= LIGHT_ABOVE
                         and crowded(self._lines, self._points, drawing.scale,
                                     2 * style.DOT_RADIUS_MM * self._ink))
        self._halo = self._halo_cache = self._halo_image = None
        self._hl_points = np.zeros((0, 2))
        self._hl_lines = np.zeros((0, 2, 2))
        self._hl_strings = np.zeros((0, 2, 2))
        pad = 2 * style.DOT_RADIUS_MM * self._ink
        rect = QRectF(-pad, -pad, drawing.scale + 2 * pad, drawing.scale + 2 * pad)
        self._segment_item.set_rect(rect)
        self._dot_item.set_rect(rect)
        self._highlight_item.set_rect(rect)

    def set_hidden_parts(self, names) -> None:
        """Leave these parts (dc.ROOM_PARTS names) out of the painting: the room's
        default strings while a hovered item's own are shown."""
        hidden = frozenset(dc.ROOM_PARTS.index(n) for n in names)
        if hidden != self._hidden_parts:
            self._hidden_parts = hidden
            self._segment_item.update()

    def set_highlight(self, dot_rows=(), segment_rows=(), lines=None) -> None:
        """Draw the Drawing's dots and segments of these rows in the highlight colour
        (the hovered item), and `lines` (k, 2, 2) mm thin in it (the hovered item's
        strings in the room)."""
        if self._drawing is None:
            return
        d = self._drawing
        self._hl_points = np.ascontiguousarray(d.dots[np.asarray(dot_rows, np.int64)])
        self._hl_lines = np.ascontiguousarray(d.segments[np.asarray(segment_rows, np.int64)])
        self._hl_strings = np.ascontiguousarray(
            np.zeros((0, 2, 2)) if lines is None else np.asarray(lines, np.float64).reshape(-1, 2, 2))
        self._highlight_item.update()

    def set_dots_visible(self, on: bool) -> None:
        self._dot_item.setVisible(bool(on))

    def set_segments_visible(self, on: bool) -> None:
        self._segment_item.setVisible(bool(on))
        self._show_hidden_item()

    def set_style(self, name: str) -> None:
        if name not in STYLES:
            raise ValueError(f"style must be one of {', '.join(STYLES)}, got {name!r}")
        if name != self._style:
            self._style = name
            self._segment_item.update()
            self._dot_item.update()

    def set_halo(self, on: bool, plan=None) -> None:
        """Haloed lines (Exercise 3.4) on or off; plan: the drawing's dc.Halo when it
        was made already (else it is made at the first haloed paint)."""
        if plan is not None and plan is not self._halo and plan.drawing is self._drawing:
            self._halo, self._halo_cache, self._halo_image = plan, None, None
        if bool(on) != self._halo_on:
            self._halo_on = bool(on)
            self._segment_item.update()

    def set_fast(self, on: bool) -> None:
        """The fast look (no antialiasing, thin lines) on screen, or the full one."""
        if bool(on) != self._fast:
            self._fast = bool(on)
            for item in (self._segment_item, self._dot_item, self._highlight_item):
                item.fast = self._fast
                item.update()

    @property
    def fast(self) -> bool:
        return self._fast

    def release_halo(self) -> None:
        """Let the haloed painting's plan and arrays go (a new plan is being made);
        set_halo gives a plan back, else the next haloed paint makes one."""
        self._halo = self._halo_cache = self._halo_image = None

    @property
    def drawing(self):
        """The dc.Drawing shown (None when cleared)."""
        return self._drawing

    @property
    def highlight(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(dots (k, 2), segments (m, 2, 2), strings (s, 2, 2)) in mm: what is drawn
        in the highlight colour now."""
        return self._hl_points, self._hl_lines, self._hl_strings

    @property
    def hidden_parts(self) -> frozenset:
        return frozenset(dc.ROOM_PARTS[p] for p in self._hidden_parts)

    @property
    def halo(self) -> bool:
        return self._halo_on

    def clear(self) -> None:
        self._drawing = None
        self._parts = None
        self._hit_dot_rows = self._hit_segment_rows = None
        self._models, self._sources, self._names = [], [], []
        self._lines = np.zeros((0, 2, 2))
        self._points = np.zeros((0, 2))
        self._hl_points = np.zeros((0, 2))
        self._hl_lines = self._hl_strings = np.zeros((0, 2, 2))
        self._bounds = self._index = None
        self._halo = self._halo_cache = self._halo_image = None
        self._ink = 1.0
        self._crowded = False
        self._segment_item.set_rect(QRectF())
        self._dot_item.set_rect(QRectF())
        self._highlight_item.set_rect(QRectF())

    @property
    def look(self) -> str:
        """The style in use: "book" or "light"."""
        if self._style != "auto":
            return self._style
        big = len(self._points) + len(self._lines) > LIGHT_ABOVE
        return "light" if big or self._crowded else "book"

    def dots_drawn(self) -> bool:
        """Whether the dots are painted (not hidden by the user or by the automatic
        light style)."""
        return self._dot_item.isVisible() and not self.dots_left_out()

    def dots_left_out(self) -> bool:
        """Whether the automatic light style leaves the dots out (too many to see)."""
        return (self._style == "auto" and self.look == "light"
                and len(self._points) > DOTS_HIDDEN_ABOVE)

    @property
    def n_dots(self) -> int:
        return len(self._points)

    @property
    def n_segments(self) -> int:
        return len(self._lines)

    # -- painting -----------------------------------------------------------------
    def _paint_segments(self, painter, exposed: QRectF, on_screen: bool) -> None:
        lines = self._lines
        if len(lines) == 0:
            return
        if self._parts is not None:
            self._paint_parts(painter)
            return
        if self.look == "book":
            pen = style.segment_pen(self._ink)
        else:
            pen = _light_pen(style.SEGMENT_LIGHT, LIGHT_LINE_PX, LIGHT_LINE_MM, on_screen,
                             Qt.PenCapStyle.FlatCap)
        fast = self._fast and on_screen
        if self._halo_on:
            self._paint_haloed(painter, pen, exposed, on_screen, fast)
            return
        if fast:
            pen = _light_pen(style.SEGMENT_LIGHT, LIGHT_LINE_PX, LIGHT_LINE_MM, True,
                             Qt.PenCapStyle.FlatCap)
        painter.setPen(pen)
        lines = self._lines_in(exposed)
        if len(lines):
            # Qt reads the (n, 2, 2) float64 buffer as n QLineF, without a copy
            painter.drawLines(shiboken6.wrapInstance(lines.ctypes.data, QLineF), len(lines))

    def _paint_haloed(self, painter, pen: QPen, exposed: QRectF, on_screen: bool,
                      fast: bool = False) -> None:
        if self._halo is None:
            self._halo = dc.Halo(self._drawing)
        # the pens' widths in mm: a cosmetic pen's are pixels at the painter's scale
        t = painter.worldTransform()
        px = 1.0 / max(math.hypot(t.m11(), t.m12()), 1e-12)       # mm per pixel
        width = pen.widthF() * (px if pen.isCosmetic() else 1.0)
        gap = HALO_GAP * width
        margin = HALO_MARGIN_PX * (px if on_screen else 25.4 / 254)
        key = (width, gap, margin)
        if self._halo_cache is None or self._halo_cache[0] != key:
            # the same plan at another zoom: its lines stay, and the new halos are
            # written into the old ones' memory (not 32 MB more at 1e6 meanwhile)
            old = self._halo_cache
            self._halo_cache = self._halo_image = None
            halos = self._halo.segments(width / 2 + gap, width / 2, margin,
                                        out=None if old is None else old[1])
            lines = _Lines(self._halo) if old is None else old[2]
            self._halo_cache = (key, halos, lines)
        _, halos, lines = self._halo_cache
        if fast:        # the same halos (no new plan while moving), thin lines over them
            pen = _light_pen(style.SEGMENT_LIGHT, LIGHT_LINE_PX, LIGHT_LINE_MM, True,
                             Qt.PenCapStyle.FlatCap)
        device = painter.device()
        if isinstance(device, (QImage, QPixmap, QWidget)):
            # on pixels: the segments on a layer of their own (_haloed_layer), drawn
            # over what is below
            if on_screen and isinstance(device, QWidget):
                # the screen: the finished layer of an unchanged drawing, pen and view
                # is kept (a repaint, a hover's, draws one image); made for the whole
                # viewport, so that any exposed part of it can reuse it
                look = (_pen_key(pen), _transform_key(painter.worldTransform()),
                        device.width(), device.height(), device.devicePixelRatioF(),
                        int(painter.renderHints().value), fast)
                kept = self._halo_image
                if kept is None or kept[0] is not self._halo_cache or kept[1] != look:
                    self._halo_image = None     # the old one goes before the new is made
                    whole = painter.worldTransform().inverted()[0].mapRect(
                        QRectF(0, 0, device.width(), device.height()))
                    kept = self._halo_image = (self._halo_cache, look, self._haloed_layer(
                        painter, device, pen, width, gap, halos, lines, whole))
                layer = kept[2]
            else:
                layer = self._haloed_layer(painter, device, pen, width, gap, halos, lines,
                                           exposed)
            painter.save()
            painter.resetTransform()
            painter.drawImage(QPointF(0, 0), layer)
            painter.restore()
            return
        segments = lines.get()
        keep = self._exposed_rows(segments, exposed)
        if keep is not None:
            halos = np.ascontiguousarray(halos[keep])
            segments = np.ascontiguousarray(segments[keep])
        # on paper that is not pixels (SVG, PDF): halos in the paper's colour
        self._draw_haloed(painter, pen, QPen(style.PAPER, width + 2 * gap), halos, segments)

    def _haloed_layer(self, painter: QPainter, device: QPaintDevice, pen: QPen, width: float,
                      gap: float, halos: np.ndarray, in_order: _Lines,
                      exposed: QRectF) -> QImage:
        """The haloed segments meeting `exposed` on a transparent layer of the device's
        size, the halos on it in the paper's colour without antialiasing, so that
        afterwards exactly their pixels can be made clear again: a halo then erases the
        ink drawn before it and nothing else (the paper, its grid, the picture's square
        and the squares show through).  An erasing composition mode would do the same
        at six times the cost: Qt has no fast path for it."""
        lines: np.ndarray | _Lines = in_order      # made only when needed whole
        if not self._holds_all(exposed):
            keep = self._exposed_rows(in_order.get(), exposed)
            if keep is not None:
                halos = np.ascontiguousarray(halos[keep])
                lines = np.ascontiguousarray(in_order.get()[keep])
        dpr = device.devicePixelRatioF()
        layer = QImage(max(1, round(device.width() * dpr)), max(1, round(device.height() * dpr)),
                       QImage.Format.Format_ARGB32_Premultiplied)
        layer.setDevicePixelRatio(dpr)
        layer.fill(Qt.GlobalColor.transparent)
        lp = QPainter(layer)
        lp.setRenderHints(painter.renderHints())
        lp.setWorldTransform(painter.worldTransform())
        halo_pen = QPen(style.PAPER, width + 2 * gap)
        shown = self._unburied(lp, layer, pen, width + 2 * gap, halos, lines)
        if shown is None:
            self._draw_haloed(lp, pen, halo_pen, halos,
                              lines.get() if isinstance(lines, _Lines) else lines,
                              antialiased_halos=False)
        else:
            self._draw_runs(lp, pen, halo_pen, *shown)
        lp.end()
        px = np.frombuffer(layer.bits(), np.uint32, count=layer.width() * layer.height())
        px[px == np.uint32(style.PAPER.rgba())] = 0
        return layer

    @staticmethod
    def _draw_haloed(painter: QPainter, pen: QPen, halo_pen: QPen, halos: np.ndarray,
                     lines: np.ndarray, antialiased_halos: bool = True) -> None:
        """Halo, then line, farthest first, slice by slice (HALO_EXACT_UPTO).  On pixels
        (antialiased_halos False) a slice whose halos all have length 0 draws no halos:
        a flat-capped stroke of length 0 paints no pixel (at 1e6 segments seen whole
        every halo is shortened to nothing)."""
        halo_pen.setCosmetic(False)
        halo_pen.setCapStyle(Qt.PenCapStyle.FlatCap)
        n = len(lines)
        step = 1 if n <= HALO_EXACT_UPTO else -(-n // HALO_EXACT_UPTO)
        starts = range(0, n, step)
        some = np.ones(len(starts), bool)
        if not antialiased_halos and n:
            h = halos.reshape(-1, 4)
            drawn = (h[:, 0] != h[:, 2]) | (h[:, 1] != h[:, 3])
            some = np.logical_or.reduceat(drawn, np.arange(0, n, step))
        hp, lp, size = halos.ctypes.data, lines.ctypes.data, 32     # one QLineF: 4 doubles
        aa = QPainter.RenderHint.Antialiasing
        lines_aa = painter.testRenderHint(aa)
        # a run of slices without halos is one drawLines when Qt draws the pen line by
        # line: the same pixels in fewer calls (the 1e6 grid seen whole: one, not 2000)
        merge = _line_by_line(pen)
        slices = list(zip(starts, some.tolist(), strict=True))
        j = 0
        while j < len(slices):
            i, halo = slices[j]
            j += 1
            k = min(step, n - i)
            if halo:
                painter.setRenderHint(aa, lines_aa and antialiased_halos)
                painter.setPen(halo_pen)
                painter.drawLines(_qlines(hp + i * size), k)
            elif merge:
                while j < len(slices) and not slices[j][1]:
                    j += 1
                k = (n if j == len(slices) else slices[j][0]) - i
            painter.setRenderHint(aa, lines_aa)
            painter.setPen(pen)
            painter.drawLines(_qlines(lp + i * size), k)

    def _unburied(self, painter: QPainter, layer: QImage, pen: QPen, halo_width: float,
                  halos: np.ndarray, lines: np.ndarray | _Lines
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
        """(halos, halo_bounds, lines, line_bounds) of the segments some pixel of the
        layer shows (`_draw_runs`' arguments: halos of length 0 left out too), or None
        to draw them all.  Only where it is proved to change no pixel: on a layer of
        BURY_FROM segments or more, with antialiased lines of a pen Qt draws line by
        line, seen without rotation or shear.  (A wider pen is stroked 16 lines at a
        time, and an aliased cosmetic line skips its first pixel when the line before
        it in the call ended there: leaving lines out would change which overlap.)"""
        n = len(lines)
        t = painter.deviceTransform()
        if (n < BURY_FROM or not _line_by_line(pen) or layer.devicePixelRatio() != 1.0
                or not painter.testRenderHint(QPainter.RenderHint.Antialiasing)
                or t.type().value > QTransform.TransformationType.TxScale.value
                or abs(t.m11()) != abs(t.m22()) or t.m11() == 0):
            return None
        h = halos.reshape(-1, 4)
        shows = (h[:, 0] != h[:, 2]) | (h[:, 1] != h[:, 3])
        if not shows.any():             # no halo to bury with (the grid seen whole)
            return None
        step = 1 if n <= HALO_EXACT_UPTO else -(-n // HALO_EXACT_UPTO)
        if self._bury_scratch is None:
            self._bury_scratch = _buried.Scratch()
        block = lines.block if isinstance(lines, _Lines) else lines
        gone = _buried.buried(halos, block, step, (layer.width(), layer.height()),
                              (t.m11(), t.dx(), t.m22(), t.dy()),
                              halo_width * abs(t.m11()) / 2, LINE_REACH_PX,
                              self._bury_scratch)
        if not gone.any():
            return None
        kept = ~gone
        halo_kept = kept & shows
        starts = np.arange(0, n, step)
        hb = np.zeros(len(starts) + 1, np.int64)
        lb = np.zeros(len(starts) + 1, np.int64)
        np.cumsum(np.add.reduceat(halo_kept, starts), out=hb[1:])
        np.cumsum(np.add.reduceat(kept, starts), out=lb[1:])
        drawn = (lines.rows(np.flatnonzero(kept)) if isinstance(lines, _Lines)
                 else np.ascontiguousarray(lines[kept]))
        return np.ascontiguousarray(halos[halo_kept]), hb, drawn, lb

    @staticmethod
    def _draw_runs(painter: QPainter, pen: QPen, halo_pen: QPen, halos: np.ndarray,
                   halo_bounds: np.ndarray, lines: np.ndarray,
                   line_bounds: np.ndarray) -> None:
        """`_draw_haloed` on pixels with slice s's halos halos[halo_bounds[s]:
        halo_bounds[s + 1]] and its lines likewise: halos (aliased), then lines, slice
        by slice, a run of slices without halos in one drawLines (the pen is one Qt
        draws line by line)."""
        halo_pen.setCosmetic(False)
        halo_pen.setCapStyle(Qt.PenCapStyle.FlatCap)
        aa = QPainter.RenderHint.Antialiasing
        lines_aa = painter.testRenderHint(aa)
        hp, lp, size = halos.ctypes.data, lines.ctypes.data, 32
        hb, lb = halo_bounds.tolist(), line_bounds.tolist()
        last = len(hb) - 1

        def draw_lines(lo: int, hi: int) -> None:
            if hi > lo:
                painter.setRenderHint(aa, lines_aa)
                painter.setPen(pen)
                painter.drawLines(_qlines(lp + lo * size), hi - lo)

        pending = 0         # the lines not drawn yet start here
        for s in range(last):
            if hb[s + 1] > hb[s]:
                draw_lines(pending, lb[s])      # the slices before, none with halos
                painter.setRenderHint(aa, False)
                painter.setPen(halo_pen)
                painter.drawLines(_qlines(hp + hb[s] * size), hb[s + 1] - hb[s])
                pending = lb[s]
        draw_lines(pending, lb[last])

    def _exposed_rows(self, lines: np.ndarray, exposed: QRectF):
        """None when `exposed` holds the whole picture, else which of `lines` meet it."""
        pad = 2 * style.SEGMENT_WIDTH_MM * self._ink * (1 + 2 * HALO_GAP)
        if self._holds_all(exposed):
            return None
        lo, hi = np.minimum(lines[:, 0], lines[:, 1]), np.maximum(lines[:, 0], lines[:, 1])
        return ((hi[:, 0] >= exposed.left() - pad) & (lo[:, 0] <= exposed.right() + pad)
                & (hi[:, 1] >= exposed.top() - pad) & (lo[:, 1] <= exposed.bottom() + pad))

    def _lines_in(self, exposed: QRectF) -> np.ndarray:
        """The segments whose bounding boxes meet `exposed` (all of them when it holds
        the whole picture): painting the rest would be wasted when zoomed in."""
        lines = self._lines
        pad = 2 * style.SEGMENT_WIDTH_MM * self._ink      # the pen's reach past the line
        if self._holds_all(exposed):
            return lines
        if self._bounds is None:
            self._bounds = (np.minimum(lines[:, 0], lines[:, 1]),
                            np.maximum(lines[:, 0], lines[:, 1]))
        lo, hi = self._bounds
        keep = ((hi[:, 0] >= exposed.left() - pad) & (lo[:, 0] <= exposed.right() + pad)
                & (hi[:, 1] >= exposed.top() - pad) & (lo[:, 1] <= exposed.bottom() + pad))
        return np.ascontiguousarray(lines[keep])

    def _holds_all(self, exposed: QRectF) -> bool:
        """Whether `exposed` holds every dot and segment end (the drawing's bounds): then
        every segment's box meets it, and a filter by it would keep them all."""
        b = self._drawing.bounds()
        if b is None:
            return True
        (x0, y0), (x1, y1) = b[0].tolist(), b[1].tolist()
        return (exposed.left() <= x0 and exposed.top() <= y0
                and exposed.right() >= x1 and exposed.bottom() >= y1)

    def _paint_parts(self, painter) -> None:
        """The room: one drawLines per part, back to front, each in its own pen
        (cosmetic: pixels, whatever the view's scale)."""
        b, data = self._segment_bounds, self._lines.ctypes.data
        for name in style.ROOM_ORDER:
            p = dc.ROOM_PARTS.index(name)
            n = int(b[p + 1] - b[p])
            if n == 0 or p in self._hidden_parts:
                continue
            color, px = style.ROOM_PENS[name]
            pen = QPen(color, px)
            pen.setCosmetic(True)
            # round caps go through Qt's stroker: 50,000 segments of 1.4 px took 1.7 s
            # antialiased, against 0.13 s flat; past LIGHT_ABOVE no one sees the caps
            pen.setCapStyle(Qt.PenCapStyle.RoundCap if n <= LIGHT_ABOVE
                            else Qt.PenCapStyle.FlatCap)
            painter.setPen(pen)
            painter.drawLines(shiboken6.wrapInstance(data + int(b[p]) * 32, QLineF), n)

    def _paint_part_dots(self, painter) -> None:
        b, data = self._dot_bounds, self._points.ctypes.data
        mm = _mm_per_px(painter)
        for name, px in style.ROOM_DOT_PX.items():
            p = dc.ROOM_PARTS.index(name)
            lo, n = int(b[p]), int(b[p + 1] - b[p])
            if n == 0:
                continue
            fill = style.AXIS if name == "eye" else style.DOT_FILL
            if n > style.ROOM_POINTS_ABOVE:
                pen = QPen(style.DOT_LIGHT, 2 * px)
                pen.setCosmetic(True)
                painter.setPen(pen)
                painter.drawPoints(shiboken6.wrapInstance(data + lo * 16, QPointF), n)
                continue
            pen = QPen(style.AXIS if name == "eye" else style.DOT_OUTLINE, 1.0)
            pen.setCosmetic(True)
            painter.setPen(pen)
            painter.setBrush(fill)
            r = px * mm
            for x, y in self._points[lo:lo + n].tolist():
                painter.drawEllipse(QPointF(x, y), r, r)

    def _paint_highlight(self, painter, exposed: QRectF, on_screen: bool) -> None:
        mm = _mm_per_px(painter)
        if len(self._hl_strings):
            pen = QPen(style.HIGHLIGHT, style.HIGHLIGHT_STRING_PX)
            pen.setCosmetic(True)
            painter.setPen(pen)
            painter.drawLines(shiboken6.wrapInstance(self._hl_strings.ctypes.data, QLineF),
                              len(self._hl_strings))
        pen = QPen(style.HIGHLIGHT, style.HIGHLIGHT_PX)
        pen.setCosmetic(True)
        pen.setCapStyle(Qt.PenCapStyle.RoundCap)
        painter.setPen(pen)
        if len(self._hl_lines):
            painter.drawLines(shiboken6.wrapInstance(self._hl_lines.ctypes.data, QLineF),
                              len(self._hl_lines))
        if len(self._hl_points):
            # a ring around the dot, whatever its look: the dot stays readable inside
            if self._parts is None and self.look == "book":
                r = style.DOT_RADIUS_MM * self._ink + 2 * mm
            else:
                r = (max(style.ROOM_DOT_PX.values()) + 2) * mm
            painter.setBrush(Qt.BrushStyle.NoBrush)
            for x, y in self._hl_points.tolist():
                painter.drawEllipse(QPointF(x, y), r, r)

    def _paint_dots(self, painter, exposed: QRectF, on_screen: bool) -> None:
        points = self._points
        if len(points) == 0 or self.dots_left_out():
            return
        if self._parts is not None:
            self._paint_part_dots(painter)
            return
        if self.look == "book":
            painter.setPen(style.dot_pen())
            painter.setBrush(style.dot_brush())
            r = style.DOT_RADIUS_MM * self._ink
            for x, y in points.tolist():
                painter.drawEllipse(QPointF(x, y), r, r)
            return
        painter.setPen(_light_pen(style.DOT_LIGHT, LIGHT_DOT_PX, LIGHT_DOT_MM, on_screen,
                                  Qt.PenCapStyle.SquareCap))
        painter.drawPoints(shiboken6.wrapInstance(points.ctypes.data, QPointF), len(points))

    # -- hover --------------------------------------------------------------------
    def tooltip_at(self, scene_pos: QPointF, tolerance: float = 0.0) -> str | None:
        """The tooltip of the visible dot or segment under scene_pos, or else the
        nearest one within `tolerance` mm.  Dots win over segments, as they are drawn
        above them."""
        hit = self.item_at(scene_pos, tolerance)
        if hit is None:
            return self.hidden_tooltip_at(scene_pos, tolerance)
        kind, row = hit
        if self._parts is not None:
            return self._parts.text(kind, row)
        return self._dot_text(row) if kind == "dot" else self._segment_text(row)

    def item_at(self, scene_pos: QPointF, tolerance: float = 0.0):
        """("dot" | "segment", row of the Drawing) of what tooltip_at would describe,
        or None."""
        if self._drawing is None:
            return None
        x, y, t = float(scene_pos.x()), float(scene_pos.y()), float(tolerance)
        if self._index is None:
            if self._parts is None:
                self._index = HitIndex(self._points, self._lines, self._drawing.scale)
            else:
                d = self._drawing
                self._index = HitIndex(d.dots[self._hit_dot_rows],
                                       d.segments[self._hit_segment_rows], d.scale)
        dots = self.dots_drawn()
        segments = self._segment_item.isVisible()
        # what a dot and a segment cover beyond their centre point and line
        if self.look == "book" and self._parts is None:
            dot_r, half_w = style.DOT_RADIUS_MM * self._ink, style.SEGMENT_WIDTH_MM * self._ink / 2
        else:       # a few pixels: the tolerance is PICK_PX pixels
            dot_r, half_w = t * LIGHT_DOT_PX / 8, t * LIGHT_LINE_PX / 8
        # widen the probe in steps so that a near item wins over a farther one
        for probe in [1e-6] + ([t / 4, t / 2, t] if t > 0 else []):
            if dots:
                i = self._index.nearest_dot(x, y, dot_r + probe)
                if i is not None:
                    return "dot", self._row(self._hit_dot_rows, i)
            if segments:
                j = self._index.nearest_segment(x, y, half_w + probe)
                if j is not None:
                    return "segment", self._row(self._hit_segment_rows, j)
        return None

    @staticmethod
    def _row(rows, i: int) -> int:
        return int(i) if rows is None else int(rows[i])

    def vertex_text(self, k: int, v: int) -> str:
        """The tooltip of model k's vertex v: its dot's, or, when it got no mark,
        where it is and that it is out of view (the room shows such vertices too)."""
        d = self._drawing
        rows = np.flatnonzero((d.dot_sources == k) & (d.dot_vertices == v))
        if len(rows):
            return self._dot_text(int(rows[0]))
        source = self._sources[k]
        return self._named(k, unmarked_vertex_tooltip(
            v, self._models[k].vertices[v], file=None if source is None else source.vertices[v]))

    def edge_text(self, k: int, e: int) -> str:
        """The tooltip of model k's edge e: its segment's, or that it is not drawn."""
        d = self._drawing
        rows = np.flatnonzero((d.segment_sources == k) & (d.segment_edges == e))
        if len(rows):
            return self._segment_text(int(rows[0]))
        model = self._models[k]
        ends = model.edges[e]
        return self._named(k, undrawn_edge_tooltip(e, ends, model.vertices[ends]))

    def _named(self, k: int, text: str) -> str:
        """ "lute: vertex 3 …" when the scene has several models."""
        return f"{self._names[k] or 'untitled'}: {text}" if len(self._models) > 1 else text

    def _dot_text(self, i: int) -> str:
        d = self._drawing
        v, k = int(d.dot_vertices[i]), int(d.dot_sources[i])
        model, source = self._models[k], self._sources[k]
        file = None if source is None else source.vertices[v]
        return self._named(k, vertex_tooltip(v, model.vertices[v], d.dots[i], file=file,
                                             depth=d.dot_depths[i]))

    def _segment_text(self, i: int) -> str:
        d = self._drawing
        e, k = int(d.segment_edges[i]), int(d.segment_sources[i])
        model, source = self._models[k], self._sources[k]
        ends = model.edges[e]
        files = None if source is None else source.vertices[ends]
        return self._named(k, edge_tooltip(e, ends, d.segments[i], d.segment_clipped[i],
                                           sources=model.vertices[ends], files=files,
                                           depths=d.segment_depths[i]))


    # -- View ▸ Hidden lines ▸ Dashed (kept apart from the layer's own drawing) -------
    def set_hidden_lines(self, lines) -> None:
        """View ▸ Hidden lines: the hidden pieces of a picture whose hidden lines are
        dashed or removed (a rendering.HiddenLines, its `visible` the drawing shown), or
        None.  Dashed ones are drawn under the visible segments, on an item of their own."""
        h = getattr(self, "_hidden_pieces", None)
        if h is None:
            if lines is None:
                return
            h = self._hidden_pieces = _HiddenPieces(self._scene, self._paint_hidden)
        shown = lines if lines is not None and lines.mode == "dashed" else None
        d = self._drawing
        pad = 2 * style.DOT_RADIUS_MM * self._ink
        rect = (QRectF() if d is None else
                QRectF(-pad, -pad, d.scale + 2 * pad, d.scale + 2 * pad))
        h.set(shown, rect)
        self._show_hidden_item()

    def _paint_hidden(self, painter, exposed: QRectF, on_screen: bool) -> None:
        """The hidden pieces in a dashed cosmetic pen, thin and pale beside the visible
        segments (on paper, 0.1 mm dashed: SVG writes a stroke-dasharray)."""
        h = self._hidden_pieces
        lines = h.segments
        if len(lines) == 0:
            return
        pen = _light_pen(style.SEGMENT_LIGHT, HIDDEN_LINE_PX, LIGHT_LINE_MM, on_screen,
                         Qt.PenCapStyle.FlatCap)
        pen.setDashPattern(HIDDEN_DASHES)
        painter.setPen(pen)
        painter.drawLines(shiboken6.wrapInstance(lines.ctypes.data, QLineF), len(lines))

    def hidden_tooltip_at(self, scene_pos: QPointF, tolerance: float):
        """The tooltip of the dashed hidden piece under scene_pos (or the nearest within
        `tolerance` mm), or None: its edge, where along it, and the face hiding it."""
        h = getattr(self, "_hidden_pieces", None)
        if h is None or h.lines is None or not h.item.isVisible() or not len(h.segments):
            return None
        if h.index is None:
            h.index = HitIndex(np.zeros((0, 2)), h.segments, h.lines.hidden.scale)
        x, y, t = float(scene_pos.x()), float(scene_pos.y()), float(tolerance)
        for probe in [1e-6] + ([t / 4, t / 2, t] if t > 0 else []):
            j = h.index.nearest_segment(x, y, t * HIDDEN_LINE_PX / 8 + probe)
            if j is not None:
                break
        else:
            return None
        d, j = h.lines.hidden, int(j)
        e, k = int(d.segment_edges[j]), int(d.segment_sources[j])
        m = int(h.lines.hidden_model[j])
        name = self._names[m] if len(self._models) > 1 and m < len(self._names) else ""
        text = hidden_piece_tooltip(e, self._models[k].edges[e], d.segments[j],
                                    d.segment_params[j], int(h.lines.hidden_face[j]), m,
                                    model_name=name or "", depths=d.segment_depths[j])
        return self._named(k, text)

    def _show_hidden_item(self) -> None:
        """The dashed pieces show with the segments (View ▸ Show segments)."""
        h = getattr(self, "_hidden_pieces", None)
        if h is not None:
            h.item.setVisible(h.lines is not None and self._segment_item.isVisible())


class _Lines:
    """A plan's lines in its order (dc.Halo.lines), made whole only when first needed:
    a haloed layer that leaves buried segments out reads them block by block and
    copies only those it draws (at 1e6 segments 32 MB of fresh memory not touched)."""

    def __init__(self, plan: dc.Halo) -> None:
        self._plan = plan
        self._lines: np.ndarray | None = None

    def __len__(self) -> int:
        return len(self._plan.order)

    def get(self) -> np.ndarray:
        """(M, 2, 2) float64 mm, all of them (made once)."""
        if self._lines is None:
            self._lines = self._plan.lines()
        return self._lines

    def block(self, lo: int, hi: int) -> np.ndarray:
        """(hi - lo, 2, 2): lines lo to hi, the same values as get()[lo:hi]."""
        if self._lines is not None:
            return self._lines[lo:hi]
        return np.take(self._plan.drawing.segments, self._plan.order[lo:hi], axis=0)

    def rows(self, at: np.ndarray) -> np.ndarray:
        """(k, 2, 2), C-contiguous: the lines at places `at` (k,) of the order."""
        if self._lines is not None:
            return np.ascontiguousarray(self._lines[at])
        return np.take(self._plan.drawing.segments, self._plan.order.take(at), axis=0)


# -- View ▸ Hidden lines ▸ Dashed: the hidden pieces, a layer of their own -------------
class _HiddenPieces:
    """The hidden pieces drawn dashed under the visible segments: their item, the
    rendering.HiddenLines they come from (None: none drawn) and their hit index."""

    def __init__(self, scene: QGraphicsScene, paint):
        self.item = _ArrayItem(paint)
        self.item.setZValue(style.SEGMENT_Z - 0.5)
        scene.addItem(self.item)
        self.lines = None
        self.segments = np.zeros((0, 2, 2))
        self.index = None

    def set(self, lines, rect: QRectF) -> None:
        self.lines = lines
        self.segments = (np.zeros((0, 2, 2)) if lines is None else
                         np.ascontiguousarray(lines.hidden.segments, dtype=np.float64))
        self.index = None
        self.item.set_rect(rect)
        self.item.update()


#: The hidden pieces' pen: px wide on screen, its dashes and gaps in pen widths.
HIDDEN_LINE_PX = 1.0
HIDDEN_DASHES = [4.0, 3.0]


def _pen_key(pen: QPen) -> tuple:
    """What of a pen shows in the haloed layer."""
    return (pen.color().rgba(), pen.widthF(), pen.isCosmetic(), pen.capStyle().value,
            pen.joinStyle().value, pen.style().value)


def _transform_key(t: QTransform) -> tuple:
    return (t.m11(), t.m12(), t.m13(), t.m21(), t.m22(), t.m23(), t.m31(), t.m32(), t.m33())


def _mm_per_px(painter) -> float:
    """Scene mm per device pixel at the painter's scale (a cosmetic size in mm)."""
    t = painter.worldTransform()
    return 1.0 / max(math.hypot(t.m11(), t.m12()), 1e-12)


def _line_by_line(pen: QPen) -> bool:
    """Whether Qt's raster engine draws each line of one drawLines call with this pen
    on its own, as if each were a call of its own: a cosmetic pen of at most 1 px
    goes to its cosmetic stroker, line by line (a wider pen is stroked as one path
    per 16 lines, whose overlaps are not blended twice)."""
    return pen.isCosmetic() and pen.widthF() <= 1.0


def _light_pen(color, px: float, mm: float, on_screen: bool, cap) -> QPen:
    """px pixels wide on screen (cosmetic: the same at any zoom), mm on paper."""
    pen = QPen(color, px if on_screen else mm)
    pen.setCosmetic(on_screen)
    pen.setCapStyle(cap)
    return pen
