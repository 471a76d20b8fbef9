"""--snapshot: the whole main window, 1200 x 900 px, to .png, .svg or .pdf.

Unlike File > Export (app/export.py, the picture square alone at true scale) this is
a picture of the window as a user sees it: for the README and for checking the app
without a screen.  An SVG is written the way Export writes one: the paper in vectors
and every stroke at its real width, so librsvg shows what the PNG shows.  Files are
written to a temporary name and renamed, so a failed snapshot never leaves half a file
behind.
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from typing import TYPE_CHECKING, Iterable, cast

from PySide6.QtCore import QMarginsF, QPoint, QRect, QSize, QSizeF
from PySide6.QtGui import QColor, QImage, QPageLayout, QPageSize, QPainter, QPdfWriter
from PySide6.QtSvg import QSvgGenerator
from PySide6.QtWidgets import QApplication, QGraphicsView, QWidget

import durer_core as dc

from .components.formats import PICTURE_SUFFIXES, suffix_list
from .export import real_stroke_widths

if TYPE_CHECKING:
    from .window import MainWindow

SNAPSHOT_SIZE = QSize(1200, 900)


def prepare(window: MainWindow, size: QSize = SNAPSHOT_SIZE) -> None:
    """Lay the window out at `size` and fit the paper to the picture square."""
    window.resize(size)
    if not window.isVisible():
        window.show()
    QApplication.processEvents()
    window.paper.fit_picture()
    QApplication.processEvents()


def snapshot(window: MainWindow, path: str, size: QSize = SNAPSHOT_SIZE) -> None:
    """Render `window` to `path`; the suffix picks the format.

    Raises ValueError for an unknown suffix, OSError when the file cannot be written."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in PICTURE_SUFFIXES:
        raise ValueError(f"{path}: a snapshot must end in {suffix_list()}")
    prepare(window, size)
    with dc.replacing(path, suffix) as tmp:
        {".png": _png, ".svg": _svg, ".pdf": _pdf}[suffix](window, tmp, size)


def _paint(window: QWidget, device, scale: float = 1.0, raster=()) -> None:
    """Render the window; then paint the widgets in `raster` again as images (for
    devices that ignore clipping, where those widgets would be painted over)."""
    p = QPainter(device)
    if not p.isActive():
        raise OSError("cannot paint on the output")
    try:
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        p.scale(scale, scale)
        window.render(p, QPoint())
        for w in raster:
            if w is not None and w.isVisible():
                p.drawPixmap(w.mapTo(window, QPoint()), w.grab())
    finally:
        p.end()


def _png(window: QWidget, path: str, size: QSize) -> None:
    # an image of exactly `size`, whatever the screen's device pixel ratio
    img = QImage(size, QImage.Format.Format_ARGB32_Premultiplied)
    img.fill(QColor("white"))
    _paint(window, img)
    # the stubs want bytes for the format; PySide6 takes only str (bytes raises)
    if not img.save(path, cast(bytes, "PNG")):
        raise OSError(f"{path}: could not write the PNG")


@contextmanager
def _vector_paper(window: QWidget):
    """The canvases paint their paper afresh, in lines, rather than the bitmap they
    cache it in for the screen (a vector file would embed it, blurred)."""
    found: Iterable[QGraphicsView] = window.findChildren(QGraphicsView)  # (see window.py)
    views = [v for v in found if v.cacheMode() != QGraphicsView.CacheModeFlag.CacheNone]
    for v in views:
        v.setCacheMode(QGraphicsView.CacheModeFlag.CacheNone)
    try:
        yield
    finally:
        for v in views:
            v.setCacheMode(QGraphicsView.CacheModeFlag.CacheBackground)
            v.resetCachedContent()


def _svg(window: QWidget, path: str, size: QSize) -> None:
    """As File > Export writes SVG: the paper in vectors, and every stroke at its real
    width (export.real_stroke_widths: librsvg ignores
    vector-effect="non-scaling-stroke" and drew the dots' hairline outlines as thick
    dark rings)."""
    with _vector_paper(window):
        _svg_painted(window, path, size)
    with open(path, encoding="utf-8") as f:
        text = f.read()
    with open(path, "w", encoding="utf-8") as f:
        f.write(real_stroke_widths(text))


def _svg_painted(window: QWidget, path: str, size: QSize) -> None:
    gen = QSvgGenerator()
    gen.setFileName(path)
    gen.setSize(size)
    gen.setViewBox(QRect(0, 0, size.width(), size.height()))
    gen.setResolution(96)
    gen.setTitle(window.windowTitle())
    gen.setDescription("A snapshot of the Dürer test bed's window")
    # QMenuBar fills its empty area through a clip region, which SVG output ignores:
    # the fill would cover the menu titles, so the bar goes in as a picture.
    menu_bar = window.menuBar() if hasattr(window, "menuBar") else None
    _paint(window, gen, raster=(menu_bar,))


def _pdf(window: QWidget, path: str, size: QSize) -> None:
    writer = QPdfWriter(path)
    writer.setResolution(96)
    page = QPageSize(QSizeF(size.width() * 72 / 96, size.height() * 72 / 96),
                     QPageSize.Unit.Point, "snapshot", QPageSize.SizeMatchPolicy.ExactMatch)
    writer.setPageLayout(QPageLayout(page, QPageLayout.Orientation.Portrait,
                                     QMarginsF(0, 0, 0, 0)))
    writer.setTitle(window.windowTitle())
    with _vector_paper(window):
        _paint(window, writer, writer.width() / size.width())
