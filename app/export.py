"""Export the picture: File > Export as PNG, SVG or PDF.

What is exported is the figure as the book prints it (Figure 3.8): the graph paper
(grid, axes with their numbers, arrows and "X"/"Y"), the picture square 0..scale and
the drawing's dots and segments as shown (hidden dots or segments stay hidden), over
GraphPaper.picture_rect(): the square plus a margin on every side for the numbers and
arrows, 14 % of the square's side but at least 14 mm (paper.margin_mm).  For the
default scale of 100 mm that is 128 x 128 mm; for 1000 mm, 1280 x 1280 mm.
Pan and zoom do not matter: the export is always that rectangle.

- SVG: true scale, width and height in mm, 10 user units per mm (254 dpi), so the
  size is exact to 0.1 mm.  Every stroke has its real width (no
  vector-effect="non-scaling-stroke", which librsvg and ImageMagick ignore), so it
  looks the same in Qt, librsvg and a browser.
- PDF: true scale, one page the size of the rectangle with no margins (PDF page
  sizes are in points, 1/72 inch, so it is within 0.2 mm).
- PNG: 10 px per mm (254 dpi, recorded in the file), 1280 x 1280 px for the default
  picture; a picture wider than 400 mm (margin included) is written at a lower
  resolution so that no side exceeds MAX_PNG_PX (4000) pixels.

Lines that are hairlines on screen are 0.12 mm in an export, labels 2.2 mm, dots and
segments keep their true size in mm (radius 1.5 mm, 0.6 mm wide).  A picture bigger
than the book's 100 mm has all of these scaled by scale / 100 (style.ink_scale), so
it is the book's figure enlarged, not a huge sheet of tiny print.
"""

from __future__ import annotations

import math
import os
import re
from typing import cast

from PySide6.QtCore import QMarginsF, QRectF, QSize, QSizeF
from PySide6.QtGui import QImage, QPageLayout, QPageSize, QPainter, QPdfWriter, QTransform
from PySide6.QtSvg import QSvgGenerator

import durer_core as dc

from . import style
from .components.formats import suffix_list
from .paper import PaperLook, paint_paper

#: Device pixels per mm in every export: 254 dpi, so that 1 mm is exactly 10 px and
#: sizes in mm need no rounding beyond 0.1 mm.
PX_PER_MM = 10.0
DPI = 254
#: A PNG side never exceeds this many pixels: pictures wider than 400 mm (with
#: their margin) are written at a lower resolution, recorded in the file.
MAX_PNG_PX = 4000
#: Exported lines and labels, in device pixels at PX_PER_MM: 0.12 mm hairlines and
#: 2.2 mm (about 6 pt) labels, sizes that read well on paper.
EXPORT_LOOK = PaperLook(hairline=1.2, font_px=22.0, px_per_ui=2.0)
#: SVG and PDF sides beyond this many device pixels (at 10 px per mm) would overflow
#: Qt's integer sizes: such a picture (over 200 km) can only be exported as PNG.
MAX_VECTOR_PX = 2e9


def export_look(ppm: float, scale: float) -> PaperLook:
    """EXPORT_LOOK for a device of `ppm` px per mm and a picture of side `scale`: a
    picture bigger than the book's 100 mm gets labels, lines and arrows that much
    bigger (style.ink_scale), so that it looks like the book's figure, enlarged."""
    f = ppm / PX_PER_MM * style.ink_scale(scale)
    return PaperLook(hairline=EXPORT_LOOK.hairline * f, font_px=EXPORT_LOOK.font_px * f,
                     px_per_ui=EXPORT_LOOK.px_per_ui * f)


def export_picture(paper, path: str) -> None:
    """Write the picture square with its axes margin as .png, .svg or .pdf (by extension,
    case-insensitive; anything else -> ValueError naming the known ones). SVG and PDF at
    true scale (1 scene mm = 1 mm on paper); PNG at a documented resolution. Atomic:
    write a temporary file in the same folder, then os.replace; on failure the old file
    is untouched and an OSError propagates."""
    path = os.fspath(path)
    ext = os.path.splitext(path)[1].lower()
    writers = {".png": _write_png, ".svg": _write_svg, ".pdf": _write_pdf}
    if ext not in writers:
        raise ValueError(f"cannot export {os.path.basename(path)!r}: the file name must "
                         f"end in {suffix_list()}")
    with dc.replacing(path, ext) as tmp:
        writers[ext](paper, tmp)


def _paint(paper, painter: QPainter, ppm: float) -> None:
    """Paint picture_rect() onto a device whose top-left is at (0, 0), ppm px per mm."""
    r = paper.picture_rect()
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    painter.setRenderHint(QPainter.RenderHint.TextAntialiasing, True)
    # Scene (mm, y up) -> device (px, y down), the rect's top-left corner at (0, 0).
    painter.setWorldTransform(QTransform(ppm, 0, 0, -ppm, -r.left() * ppm,
                                         r.bottom() * ppm))
    paint_paper(painter, r, r, ppm, paper.picture_scale, export_look(ppm, paper.picture_scale))
    # QGraphicsScene.render maps source to target without flipping y, so flip the
    # device about the target's middle: what comes out is upright.
    w, h = r.width() * ppm, r.height() * ppm
    painter.setWorldTransform(QTransform(1, 0, 0, -1, 0, h))
    paper.scene().render(painter, QRectF(0, 0, w, h), r)


def _device_size(paper, ppm: float) -> QSize:
    r = paper.picture_rect()
    return QSize(max(1, round(r.width() * ppm)), max(1, round(r.height() * ppm)))


def _write_png(paper, path: str) -> None:
    r = paper.picture_rect()
    ppm = min(PX_PER_MM, MAX_PNG_PX / max(r.width(), r.height()))
    image = QImage(_device_size(paper, ppm), QImage.Format.Format_ARGB32_Premultiplied)
    image.setDotsPerMeterX(round(ppm * 1000))
    image.setDotsPerMeterY(round(ppm * 1000))
    image.fill(0xFFFFFFFF)
    painter = QPainter(image)
    try:
        _paint(paper, painter, ppm)
    finally:
        painter.end()
    # the stubs want bytes for the format; PySide6 takes only str (bytes raises)
    if not image.save(path, cast(bytes, "PNG")):
        raise OSError(f"could not write the PNG image {path}")


def _check_vector_size(paper, kind: str) -> None:
    r = paper.picture_rect()
    if max(r.width(), r.height()) * PX_PER_MM > MAX_VECTOR_PX:
        raise ValueError(f"the picture is {r.width() / 1e6:.3g} km wide: too large for "
                         f"a true-scale {kind}; export it as PNG")


def _write_svg(paper, path: str) -> None:
    _check_vector_size(paper, "SVG")
    gen = QSvgGenerator()
    gen.setFileName(path)
    size = _device_size(paper, PX_PER_MM)
    gen.setSize(size)
    gen.setViewBox(QRectF(0, 0, size.width(), size.height()))
    gen.setResolution(DPI)
    gen.setTitle("Dürer picture")
    painter = QPainter()
    if not painter.begin(gen):
        raise OSError(f"could not write the SVG file {path}")
    try:
        _paint(paper, painter, PX_PER_MM)
    finally:
        painter.end()
    with open(path, encoding="utf-8") as f:
        text = f.read()
    with open(path, "w", encoding="utf-8") as f:
        f.write(real_stroke_widths(text))


_GROUP = re.compile(r"<g\b[^>]*>")
_MATRIX = re.compile(r'transform="matrix\(([^)]*)\)"')
_WIDTH = re.compile(r'stroke-width="([^"]*)"')
_NON_SCALING = ' vector-effect="non-scaling-stroke"'


def real_stroke_widths(svg: str) -> str:
    """QSvgGenerator's SVG with every cosmetic stroke made a real one of the same
    width on the page: librsvg and ImageMagick ignore vector-effect="non-scaling-stroke"
    and scale a 1.2 px hairline by the group's 10 px-per-mm matrix.

    QSvgGenerator writes one <g> per pen and transform, so every child of a group
    shares its pen: a group whose children are non-scaling gets its stroke-width
    divided by the matrix's scale, and the children lose the attribute.

    A dashed pen's group (the hidden lines, the error legend's key) gets its
    stroke-dasharray in the group's units, the pen's pattern (in pen widths) times the
    width written: Qt writes the pattern times the pen's width, except for a pen under
    half a unit wide, whose pattern it writes as it is (it tests the width rounded to
    an integer for 0), and a cosmetic pen's in pixels (the dashes are then as long,
    beside the line's width, as on the screen and in the PNG)."""
    out, pos = [], 0
    groups = list(_GROUP.finditer(svg))
    for n, g in enumerate(groups):
        end = groups[n + 1].start() if n + 1 < len(groups) else len(svg)
        head, body = g.group(0), svg[g.end():end]
        k = 1.0
        if _NON_SCALING in body:
            m, w = _MATRIX.search(head), _WIDTH.search(head)
            if m and w:
                a, b, c, d = (float(v) for v in m.group(1).split(",")[:4])
                k = math.sqrt(abs(a * d - b * c)) or 1.0
                head = (head[:w.start(1)] + f"{float(w.group(1)) / k:.6g}"
                        + head[w.end(1):])
            body = body.replace(_NON_SCALING, "")
        out += [svg[pos:g.start()], _dashes_in_lengths(head, k), body]
        pos = end
    out.append(svg[pos:])
    return "".join(out)


_DASHES = re.compile(r'stroke-dash(array|offset)="([^"]*)"')


def _dashes_in_lengths(head: str, k: float) -> str:
    """A group's stroke-dasharray and stroke-dashoffset as Qt meant them, in lengths,
    for its stroke-width, which is Qt's divided by `k` ("none" kept; a group without
    a width as it is)."""
    w = _WIDTH.search(head)
    if w is None or "stroke-dash" not in head:
        return head
    width = float(w.group(1)) * k           # as Qt wrote it
    # Qt's QSvgPaintEngine multiplies the pattern by the width unless the width rounds to 0
    written = width if math.floor(width + 0.5) != 0 else 1.0

    def scaled(m: re.Match[str]) -> str:
        if m.group(2).strip() in ("", "none"):
            return m.group(0)
        values = [float(v) / written * width / k
                  for v in re.split(r"[ ,]+", m.group(2).strip())]
        return f'stroke-dash{m.group(1)}="{",".join(f"{v:.6g}" for v in values)}"'
    return _DASHES.sub(scaled, head)


def _write_pdf(paper, path: str) -> None:
    _check_vector_size(paper, "PDF")
    r = paper.picture_rect()
    writer = QPdfWriter(path)
    writer.setResolution(DPI)
    writer.setPageLayout(QPageLayout(
        QPageSize(QSizeF(r.width(), r.height()), QPageSize.Unit.Millimeter, "Dürer",
                  QPageSize.SizeMatchPolicy.ExactMatch),
        QPageLayout.Orientation.Portrait, QMarginsF(0, 0, 0, 0)))
    writer.setTitle("Dürer picture")
    painter = QPainter()
    if not painter.begin(writer):
        raise OSError(f"could not write the PDF file {path}")
    try:
        _paint(paper, painter, PX_PER_MM)
    finally:
        if not painter.end():
            raise OSError(f"could not finish the PDF file {path}")
