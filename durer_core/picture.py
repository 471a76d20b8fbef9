"""The core's objects as pictures without Qt: SVG for a Drawing, PNG for Squares.

Jupyter shows an object by its ``_repr_svg_`` or ``_repr_png_``; these functions make
them, so that ``dc.render(dc.cube(), dc.View())`` typed in a notebook shows the figure
the window exports (Figure 3.8): graph paper with its axes and numbers, the red
picture square, green segments 0.6 mm wide and plum dots of radius 1.5 mm, at true
scale (the SVG's width and height are in mm).  The colours are the window's
(app/style.py), written here as text because the core cannot import Qt.

A picture of a million segments would be a 40 MB SVG that no notebook wants; past
`max_items` a uniform subset is drawn and the picture says so in a caption.
"""

from __future__ import annotations

import math
import struct
import zlib
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from .drawing import Drawing
    from .squares import Squares

#: Past this many segments (or dots), a picture draws an even subset and says so.
MAX_ITEMS = 20_000

# app/style.py's colours, by the names the window uses
PAPER = "#fcfbf5"
# (colour, opacity) of the 1, 5 and 10 mm lines; SVG 1.1 readers know no rgba()
GRID = (("#78a5cd", 0.31), ("#6994c3", 0.39), ("#5a82b4", 0.67))
SQUARE = "#a0463c"
AXIS = "#373e50"
LABEL = "#465a78"
DOT_FILL = "plum"
DOT_OUTLINE = "darkmagenta"
SEGMENT = "darkseagreen"
HIDDEN = "#8fa88f"

#: The grey of the frame around a PNG of the squares (0 black, 255 white).
FRAME_GREY = 150

#: The book's sizes, mm, for its 100 mm picture (app/style.py): bigger pictures
#: scale them by scale / 100 so the figure looks the same, only larger.
DOT_RADIUS_MM = 1.5
SEGMENT_WIDTH_MM = 0.6
LABEL_MM = 2.6


def _margin(scale: float) -> float:
    # app/paper.margin_mm: room for the numbers and the arrows around the square
    return max(14.0, 0.14 * scale)


def _ink(scale: float) -> float:
    return max(1.0, scale / 100.0)


def _subset(n: int, limit: int) -> np.ndarray:
    """(min(n, limit),) int64: evenly spread indices into n items."""
    if n <= limit:
        return np.arange(n, dtype=np.int64)
    return np.unique(np.linspace(0, n - 1, limit).round().astype(np.int64))


def _num(v: float) -> str:
    text = f"{v:.3f}".rstrip("0").rstrip(".")
    return "0" if text in ("-0", "") else text


def _grid_step(side: float) -> float:
    """The finest grid spacing (mm) that leaves at most about 200 lines a side."""
    step = 1.0
    while side / step > 200:
        step *= 10.0
    return step


def _paper(scale: float) -> list[str]:
    """SVG elements of the graph paper, the picture square, the axes and numbers,
    in mm with y down (y_svg = scale - Y)."""
    m, ink = _margin(scale), _ink(scale)
    lo, hi = -m, scale + m
    out = [f'<rect x="{_num(lo)}" y="{_num(lo)}" width="{_num(hi - lo)}" '
           f'height="{_num(hi - lo)}" fill="{PAPER}"/>']
    step = _grid_step(hi - lo)
    families: list[list[str]] = [[], [], []]
    for k in range(math.ceil(lo / step), math.floor(hi / step) + 1):
        level = 2 if k % 10 == 0 else 1 if k % 5 == 0 else 0
        v = k * step
        families[level].append(f"M{_num(v)} {_num(lo)}V{_num(hi)}"
                               f"M{_num(lo)} {_num(scale - v)}H{_num(hi)}")
    hair = 0.12 * ink
    for (colour, opacity), d in zip(GRID, families, strict=True):
        if d:
            out.append(f'<path d="{"".join(d)}" stroke="{colour}" stroke-opacity="{opacity}" '
                       f'stroke-width="{_num(hair)}" fill="none"/>')
    out.append(f'<rect x="0" y="0" width="{_num(scale)}" height="{_num(scale)}" fill="none" '
               f'stroke="{SQUARE}" stroke-width="{_num(1.5 * hair)}"/>')
    end, start = scale + 8.0 * ink, -min(4.0 * ink, 0.5 * m)
    length, half = 2.5 * ink, 0.9 * ink
    out.append(f'<path d="M{_num(start)} {_num(scale)}H{_num(end)}'
               f'M0 {_num(scale - start)}V{_num(scale - end)}" stroke="{AXIS}" '
               f'stroke-width="{_num(1.5 * hair)}" fill="none"/>')
    out.append(f'<path d="M{_num(end)} {_num(scale)}l{_num(-length)} {_num(-half)}'
               f'v{_num(2 * half)}z M0 {_num(scale - end)}l{_num(-half)} {_num(length)}'
               f'h{_num(2 * half)}z" fill="{AXIS}"/>')
    size = LABEL_MM * ink
    out.append(f'<g font-family="sans-serif" font-weight="bold" font-size="{_num(1.25 * size)}" '
               f'fill="{AXIS}"><text x="{_num(end + 1.2 * ink)}" y="{_num(scale + 0.45 * size)}">X'
               f'</text><text x="0" y="{_num(scale - end - 1.2 * ink)}" text-anchor="middle">Y'
               '</text></g>')
    every = 10.0 * ink if scale <= 1000 else 10.0 ** math.floor(math.log10(scale / 10))
    labels = []
    for k in range(1, int(scale // every) + 1):
        mark = _num(k * every)
        labels.append(f'<text x="{mark}" y="{_num(scale + 1.2 * size)}" text-anchor="middle">{mark}</text>')
        labels.append(f'<text x="{_num(-0.5 * size)}" y="{_num(scale - k * every + 0.35 * size)}" '
                      f'text-anchor="end">{mark}</text>')
    labels.append(f'<text x="{_num(-0.5 * size)}" y="{_num(scale + 1.2 * size)}" '
                  'text-anchor="end">0</text>')
    out.append(f'<g font-family="sans-serif" font-size="{_num(size)}" fill="{LABEL}">'
               + "".join(labels) + "</g>")
    return out


def _segments_path(segments: np.ndarray, scale: float, attributes: str) -> str:
    """One <path> of every finite segment of (M, 2, 2) mm."""
    s = segments[np.isfinite(segments).all(axis=(1, 2))]
    if not len(s):
        return ""
    d = "".join(f"M{_num(a)} {_num(scale - b)}L{_num(c)} {_num(scale - e)}"
                for a, b, c, e in s.reshape(-1, 4).tolist())
    return f'<path d="{d}" fill="none" {attributes}/>'


def _dots(dots: np.ndarray, scale: float) -> str:
    p = dots[np.isfinite(dots).all(axis=1)]
    if not len(p):
        return ""
    ink = _ink(scale)
    circles = "".join(f'<circle cx="{_num(x)}" cy="{_num(scale - y)}" r="{_num(DOT_RADIUS_MM * ink)}"/>'
                      for x, y in p.tolist())
    return (f'<g fill="{DOT_FILL}" stroke="{DOT_OUTLINE}" stroke-width="{_num(0.13 * ink)}">'
            f"{circles}</g>")


def drawing_svg(drawing: Drawing, hidden: Drawing | None = None, *,
                max_items: int = MAX_ITEMS) -> str:
    """The drawing as Export draws it, as an SVG document at true scale.

    Parameters
    ----------
    drawing : Drawing
        What to draw: its segments (mm) in green, its dots over them.
    hidden : Drawing, optional
        Pieces drawn dashed and lighter under `drawing` (the hidden lines of
        ``visible_lines``); its dots are left out, as the window leaves them.
    max_items : int
        Past this many segments (or dots) in either drawing, an even subset of each
        is drawn and a caption under the square says how many of how many.

    Returns
    -------
    str
        An SVG document; width and height in mm (the square plus 14 % margins).
    """
    scale = float(drawing.scale)
    m, ink = _margin(scale), _ink(scale)
    side = scale + 2 * m
    parts = _paper(scale)
    notes = []
    width = _num(SEGMENT_WIDTH_MM * ink)
    if hidden is not None:
        keep = _subset(len(hidden.segments), max_items)
        if len(keep) < len(hidden.segments):
            notes.append(f"{len(keep):,} of {len(hidden.segments):,} hidden pieces")
        dash = f"{_num(1.2 * ink)} {_num(0.9 * ink)}"
        parts.append(_segments_path(hidden.segments[keep], scale,
                                    f'stroke="{HIDDEN}" stroke-width="{width}" '
                                    f'stroke-dasharray="{dash}" class="hidden"'))
    keep = _subset(len(drawing.segments), max_items)
    if len(keep) < len(drawing.segments):
        notes.append(f"{len(keep):,} of {len(drawing.segments):,} segments")
    parts.append(_segments_path(drawing.segments[keep], scale,
                                f'stroke="{SEGMENT}" stroke-width="{width}" '
                                'stroke-linecap="round" class="segments"'))
    keep = _subset(len(drawing.dots), max_items)
    if len(keep) < len(drawing.dots):
        notes.append(f"{len(keep):,} of {len(drawing.dots):,} dots")
    parts.append(_dots(drawing.dots[keep], scale))
    if notes:
        parts.append(f'<text x="{_num(scale)}" y="{_num(scale + 0.8 * m)}" text-anchor="end" '
                     f'font-family="sans-serif" font-size="{_num(LABEL_MM * ink)}" fill="{LABEL}" '
                     f'class="caption">showing {", ".join(notes)}</text>')
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{_num(side)}mm" height="{_num(side)}mm" '
            f'viewBox="{_num(-m)} {_num(-m)} {_num(side)} {_num(side)}">'
            + "".join(p for p in parts if p) + "</svg>")


def _png(pixels: np.ndarray) -> bytes:
    """A greyscale PNG of (h, w) uint8 pixels, row 0 at the top."""
    h, w = pixels.shape

    def chunk(kind: bytes, data: bytes) -> bytes:
        return (struct.pack(">I", len(data)) + kind + data
                + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF))

    rows = np.zeros((h, w + 1), np.uint8)        # each row after its filter byte 0
    rows[:, 1:] = pixels
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(rows.tobytes(), 6)) + chunk(b"IEND", b""))


def squares_png(squares: Squares, min_side: int = 400) -> bytes:
    """The squares as a greyscale PNG, each square a block of whole pixels.

    Parameters
    ----------
    squares : Squares
        Its ``grey`` (n, n) in [0, 1], row 0 at the bottom of the picture.
    min_side : int
        Each square becomes ``max(1, min_side // n)`` pixels a side, so that a small
        n still shows as a picture and not as a few dots.

    Returns
    -------
    bytes
        A PNG file: row 0 of the image is the top row of squares (grey 1 is white),
        inside a one-pixel frame of FRAME_GREY.
    """
    grey = np.asarray(squares.grey, np.float64)
    k = max(1, int(min_side) // max(1, grey.shape[0]))
    pixels = np.rint(np.clip(np.nan_to_num(grey, nan=1.0), 0.0, 1.0) * 255).astype(np.uint8)
    big = np.repeat(np.repeat(pixels[::-1], k, axis=0), k, axis=1)
    # a one-pixel frame, as the picture square has, so white paper shows on a white page
    return _png(np.pad(big, 1, constant_values=FRAME_GREY))
