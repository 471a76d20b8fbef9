"""The graph-paper method's squares on the canvas (Dürer's second method, Figure 3.2).

One scene item, under the segments, paints a dc.Squares as one n x n image stretched
over the picture square, without smoothing: each square is filled with ink as dark as
the touched point looks (ink = 1 - grey, so a dark square is filled completely, as the
book has it); a square whose string touched nothing is left clear, so the graph paper
shows through.  Row 0 of the squares is the bottom row: the scene's y is up, and the
image's first row goes to y = 0.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QImage, QPaintEngine, QPainter
from PySide6.QtWidgets import QGraphicsItem

from . import style
from .components.tooltips import format_coord, format_depth

#: In an SVG each square is this many pixels of the image (fewer past SVG_IMAGE_PX a
#: side): viewers that smooth a stretched image whatever it asks (librsvg, Chrome)
#: then blur only a thin rim of each square, not all of it.
SVG_SQUARE_PX, SVG_IMAGE_PX = 32, 2048


def squares_image(sq) -> QImage:
    """(n x n) ARGB32 image of a dc.Squares: the ink colour at 1 - grey coverage over
    the paper colour, transparent where nothing was touched."""
    n = int(sq.n)
    ink, paper = style.SQUARES_INK, style.PAPER
    g = np.clip(np.nan_to_num(sq.grey, nan=1.0), 0.0, 1.0)
    rgba = np.empty((n, n, 4), np.uint8)
    for k, (i, p) in enumerate(((ink.blue(), paper.blue()), (ink.green(), paper.green()),
                                (ink.red(), paper.red()))):
        rgba[:, :, k] = np.rint(i + g * (p - i)).astype(np.uint8)
    rgba[:, :, 3] = np.where(sq.face >= 0, 255, 0)
    img = QImage(rgba.data, n, n, 4 * n, QImage.Format.Format_ARGB32)
    return img.copy()              # own the pixels: rgba goes when we return


class SquaresItem(QGraphicsItem):
    def __init__(self):
        super().__init__()
        self._squares = None
        self._image = None
        self._rect = QRectF()
        self.setZValue(style.SQUARES_Z)

    def set_squares(self, sq) -> None:
        """Show a dc.Squares (None: nothing)."""
        self.prepareGeometryChange()
        self._squares = sq
        self._image = None if sq is None else squares_image(sq)
        self._rect = QRectF() if sq is None else QRectF(0, 0, float(sq.scale), float(sq.scale))
        self.update()

    @property
    def squares(self):
        return self._squares

    def boundingRect(self) -> QRectF:
        return self._rect

    def paint(self, painter: QPainter, option, widget=None) -> None:
        if self._image is None:
            return
        painter.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform, False)
        image = self._image
        engine = painter.paintEngine()
        if engine is not None and engine.type() == QPaintEngine.Type.SVG:
            k = max(1, min(SVG_SQUARE_PX, SVG_IMAGE_PX // image.width()))
            image = image.scaled(image.width() * k, image.height() * k,
                                 Qt.AspectRatioMode.IgnoreAspectRatio,
                                 Qt.TransformationMode.FastTransformation)
        painter.drawImage(self._rect, image)

    def square_at(self, x: float, y: float) -> tuple[int, int] | None:
        """(i, j) of the square under picture position (x, y) mm, or None."""
        sq = self._squares
        if sq is None or not self.isVisible():
            return None
        n, s = int(sq.n), float(sq.scale)
        if not (0 <= x < s and 0 <= y < s):
            return None
        return min(int(y / s * n), n - 1), min(int(x / s * n), n - 1)


def square_tooltip(sq, i: int, j: int, names) -> str:
    """`square (37, 52): face 12 of lute at (0.12, -0.30, 3.41), 3.43 from the eye,
    grey 0.62`, or `square (i, j): the string touches nothing` (row i, column j)."""
    head = f"square ({i}, {j})"
    f = int(sq.face[i, j])
    if f < 0:
        return f"{head}: the string touches nothing"
    k = int(sq.model[i, j])
    name = names[k] if 0 <= k < len(names) else f"model {k}"
    p = sq.point[i, j]
    at = ", ".join(_two(c) for c in p)
    return (f"{head}: face {f} of {name} at ({at}), {format_depth(sq.depth[i, j])} from the "
            f"eye, grey {float(sq.grey[i, j]):.2f}")


def _two(c: float) -> str:
    """A coordinate of the touched point: two decimals, as the issue's example, or a
    person's notation for very large or small ones."""
    c = float(c)
    return f"{c:.2f}" if c == 0 or 0.01 <= abs(c) < 1e7 else format_coord(c)
