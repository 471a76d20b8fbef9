"""Which of a haloed drawing's segments no pixel will show (no Qt: arrays in and out).

The haloed layer (app/layers.py) paints on pixels, depth slice by depth slice, the
halos (opaque, aliased, in the paper's colour) and then the lines.  An opaque aliased
halo sets every pixel it covers to one value whatever was there, so a pixel's final
value depends only on what is painted on it from the last halo covering it on: a
segment of slice i whose halo and line touch only pixels that some halo of a later
slice covers changes no pixel of the finished layer, and is left out.  At a million
strands seen whole each pixel lies under some eighty halos, and about four segments in
five are buried so.

The proof rests on two bounds on Qt's raster engine, both checked against Qt itself
(tests/app/test_buried.py):

- the pixels a halo surely covers (`_sure`): Qt's aliased rasterizer covers the pixels
  whose centres lie inside the halo's rectangle (to 1/64 px, its corners' grid); we take
  one pixel a column of the halo's major axis, its centre within half a pixel of the
  axis and SURE_END_PX inside the ends, for halos at least MIN_HALO_PX wide (a halo
  within EDGE_PX of the layer's edge gets none: Qt clips it first);
- the pixels a segment may touch: those whose centres lie within `reach` px of it (a
  1 px antialiased cosmetic line touches centres up to 1.4 px away; its halo, a part
  of the segment widened by the halo's half-width, lies inside).

`later[q]` is the slice of a halo surely covering pixel q (-1: none), written in draw
order.  Whatever value lands there, every halo of that slice surely covering q touches
q and so is kept (q's slice is not later than its own), so q is reset in the culled
drawing as in the full one, and every segment left out touches only pixels reset so
after it.  A segment is tested on its box padded by `reach`, through a table of the
least `later` over squares of 2**k pixels (`_least`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np

#: A halo narrower than this (px) gets no sure pixels.
MIN_HALO_PX = 1.25
#: How far inside a halo's ends (px, along its major axis) its sure pixels' columns lie:
#: a pixel half a pixel off the axis is then inside the ends by more than 1/64 px.
SURE_END_PX = 0.5
#: Halos nearer the layer's edge than this (px) get no sure pixels.
EDGE_PX = 4.0
#: Segments whose padded box is 2**(LEVELS + 1) px wide or more are always drawn.
LEVELS = 5
#: Sure pixels are made this many columns of a halo at a time.
COLUMNS = 8
#: Only the halos of the nearest this fraction of the segments are witnesses (any subset
#: is sound): at the 1e6 bowl the nearest 30 % bury 79.8 % of the segments, all of them
#: 79.9 %, at three times the cost.
WITNESSES = 0.3
#: The arrays are walked in blocks of this many segments (temporaries in the cache).
BLOCK = 32768
#: The least value of the table past the layer's edge (no pixel there to cover).
NONE = np.int16(np.iinfo(np.int16).max)


class Scratch:
    """Memory kept between calls of `buried` (a fresh 15 MB each paint would cost its
    page faults): the `later` image and the table of minima, reshaped as needed."""

    def __init__(self) -> None:
        self._buf = np.zeros(0, np.int16)

    def get(self, n: int) -> np.ndarray:
        """(n,) int16, contents undefined."""
        if len(self._buf) < n:
            self._buf = np.empty(n, np.int16)
        return self._buf[:n]


def buried(halos: np.ndarray, lines: np.ndarray | Callable[[int, int], np.ndarray],
           step: int, size: tuple[int, int],
           scale: tuple[float, float, float, float], halo_half: float, reach: float,
           scratch: Scratch | None = None) -> np.ndarray:
    """(M,) bool: the segments whose halo and line change no pixel of the haloed layer.

    Parameters
    ----------
    halos, lines : (M, 2, 2) float64
        The halos and the lines, in draw order, scene units (mm); `lines` may be a
        function giving lines[lo:hi] (the lines need not be made all at once).
    step : int
        Segments per depth slice: row k is in slice k // step (at most 32,766 slices).
    size : (width, height)
        The layer's size, pixels.
    scale : (sx, dx, sy, dy)
        Scene to pixels, x' = sx x + dx and y' = sy y + dy, |sx| = |sy|.
    halo_half : float
        Half the halo's width, px.
    reach : float
        How far from a segment (px) its line and its halo may touch pixel centres.
    scratch : Scratch, optional
        Memory to use again.

    Returns
    -------
    (M,) bool
        True for a segment to leave out; all False when the slices do not fit int16,
        or no halo surely covers a pixel.
    """
    n = len(halos)
    w, h = int(size[0]), int(size[1])
    out = np.zeros(n, bool)
    slices = -(-n // max(1, step)) if n else 0
    if (n == 0 or w <= 0 or h <= 0 or 2 * halo_half < MIN_HALO_PX
            or slices >= int(NONE) or reach < halo_half):
        return out
    scratch = scratch or Scratch()
    pad = 1 << LEVELS
    w2, h2 = w + pad, h + pad
    buf = scratch.get((LEVELS + 1) * w2 * h2 + 1)
    later = buf[:w2 * h2].reshape(h2, w2)
    later.fill(NONE)
    inside = later[:h, :w]
    inside.fill(-1)
    sx, dx, sy, dy = (float(v) for v in scale)
    junk = h2 * w2 - 1              # a pixel past the edge, written and never read
    written = 0
    for lo, hi in _blocks(n):
        if hi <= (1.0 - WITNESSES) * n:
            continue
        written += _sure(halos[lo:hi], lo, step, sx, dx, sy, dy, w, h, w2, buf, junk)
    buf[junk] = NONE
    if written < _box_area(inside >= 0) // 4:  # halos too thin on the ground to bury much
        return out
    table = _least(buf, w2, h2)
    block = lines if callable(lines) else (lambda lo, hi: lines[lo:hi])
    for lo, hi in _blocks(n):
        out[lo:hi] = _covered(block(lo, hi), lo, step, sx, dx, sy, dy, reach, w, h, w2,
                              h2, table)
    return out


def _blocks(n: int) -> Iterator[tuple[int, int]]:
    """(lo, hi) of the blocks of range(n)."""
    return ((lo, min(n, lo + BLOCK)) for lo in range(0, n, BLOCK))


def _box_area(mask: np.ndarray) -> int:
    """The area of the box of the True pixels of `mask` (h, w) bool; 0 when none."""
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    if len(rows) == 0:
        return 0
    return int(rows[-1] - rows[0] + 1) * int(cols[-1] - cols[0] + 1)


def _px(seg: np.ndarray, sx: float, dx: float, sy: float,
        dy: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """x0, y0, x1, y1 (n,) float64 each, pixels."""
    p = seg.reshape(-1, 4)
    return p[:, 0] * sx + dx, p[:, 1] * sy + dy, p[:, 2] * sx + dx, p[:, 3] * sy + dy


def _sure(halos: np.ndarray, first: int, step: int, sx: float, dx: float, sy: float,
          dy: float, w: int, h: int, w2: int, later: np.ndarray, junk: int) -> int:
    """Write the slice of each of these halos (rows first, first + 1, ... of the
    drawing's, (n, 2, 2) mm) at its sure pixels in `later` ((h2 * w2,) int16, rows w2
    apart; `junk` a pixel past its edge to send the unused columns to); returns how
    many pixels were written.  One pixel a column of the major axis, COLUMNS columns
    at a time in a (COLUMNS, n) layout (numpy's loops then run along n)."""
    x0, y0, x1, y1 = _px(halos, sx, dx, sy, dy)
    ax, ay = np.abs(x1 - x0), np.abs(y1 - y0)
    xm = ax >= ay
    u0, u1 = np.where(xm, x0, y0), np.where(xm, x1, y1)
    v0, v1 = np.where(xm, y0, x0), np.where(xm, y1, x1)
    lo, hi = np.minimum(u0, u1), np.maximum(u0, u1)
    ok = ((np.minimum(x0, x1) >= EDGE_PX) & (np.maximum(x0, x1) <= w - EDGE_PX)
          & (np.minimum(y0, y1) >= EDGE_PX) & (np.maximum(y0, y1) <= h - EDGE_PX))
    # columns c whose centre c + 0.5 lies in [lo + SURE_END_PX, hi - SURE_END_PX]
    c0 = np.ceil(lo + (SURE_END_PX - 0.5))
    c1 = np.floor(hi - (SURE_END_PX + 0.5))
    k = np.where(ok, c1 - c0 + 1, 0)            # NaN compares False: none
    rows = np.flatnonzero(k > 0)
    if len(rows) == 0:
        return 0
    k = k[rows].astype(np.int32)
    c0 = c0[rows]
    slope = (v1 - v0)[rows] / (u1 - u0)[rows]
    # the axis at column c's centre: v0 + (c + 0.5 - u0) slope = b + c slope
    b = v0[rows] + (0.5 - u0[rows]) * slope
    cs = np.where(xm[rows], 1, w2).astype(np.int64)
    rs = np.where(xm[rows], w2, 1).astype(np.int64)
    value = ((rows + first) // step).astype(np.int16)
    j = np.arange(COLUMNS, dtype=np.int32)[:, None]
    written = 0
    start = 0
    while True:
        c = c0 + (j + start).astype(np.float64)         # (COLUMNS, n), whole numbers
        v = c * slope
        v += b
        idx = (c * cs).astype(np.int64)
        idx += v.astype(np.int64) * rs                  # v > 0: truncation is floor
        np.copyto(idx, junk, where=(j + start) >= k)
        later[idx] = value
        written += int(np.minimum(k - start, COLUMNS).clip(0).sum())
        start += COLUMNS
        more = k > start                # the longer halos' next columns
        if not more.any():
            return written
        k, c0, slope, b = k[more], c0[more], slope[more], b[more]
        cs, rs, value = cs[more], rs[more], value[more]


def _least(buf: np.ndarray, w2: int, h2: int) -> np.ndarray:
    """The table: level k (k = 0 ... LEVELS) at buf[k * w2 * h2:], (h2, w2), its (y, x)
    the least of `later` (level 0) over the 2**k square from (y, x); returns buf."""
    size = w2 * h2
    for k in range(LEVELS):
        d = 1 << k
        p = buf[k * size:(k + 1) * size].reshape(h2, w2)
        q = buf[(k + 1) * size:(k + 2) * size].reshape(h2, w2)
        q[:, w2 - d:] = p[:, w2 - d:]
        np.minimum(p[:, :w2 - d], p[:, d:], out=q[:, :w2 - d])
        np.minimum(q[:h2 - d], q[d:], out=q[:h2 - d])
    return buf


def _covered(lines: np.ndarray, first: int, step: int, sx: float, dx: float, sy: float,
             dy: float, reach: float, w: int, h: int, w2: int, h2: int,
             table: np.ndarray) -> np.ndarray:
    """(n,) bool for this block: every pixel of each segment's box padded by `reach` has
    a later slice in `later` than the segment's own."""
    x0, y0, x1, y1 = _px(lines, sx, dx, sy, dy)
    xa = np.floor(np.minimum(x0, x1) - reach)
    xb = np.floor(np.maximum(x0, x1) + reach)
    ya = np.floor(np.minimum(y0, y1) - reach)
    yb = np.floor(np.maximum(y0, y1) + reach)
    side = np.maximum(xb - xa, yb - ya) + 1
    ok = side < (2 << LEVELS)                   # NaN compares False: drawn
    xa = np.clip(xa, 0, w - 1, out=xa)
    xb = np.clip(xb, 0, w - 1, out=xb)
    ya = np.clip(ya, 0, h - 1, out=ya)
    yb = np.clip(yb, 0, h - 1, out=yb)
    side = np.where(ok, side, 1)
    k = np.frexp(side)[1] - 1                   # 2**k <= side < 2**(k + 1)
    d = np.ldexp(1.0, k) - 1
    xc = np.maximum(xb - d, xa)
    yc = np.maximum(yb - d, ya)
    base = k.astype(np.int64) * (w2 * h2)
    ia, ib = xa.astype(np.int64), xc.astype(np.int64)
    ja, jb = ya.astype(np.int64) * w2 + base, yc.astype(np.int64) * w2 + base
    least = np.minimum(np.minimum(table.take(ja + ia), table.take(ja + ib)),
                       np.minimum(table.take(jb + ia), table.take(jb + ib)))
    mine = ((np.arange(first, first + len(lines))) // step).astype(np.int16)
    return ok & (least > mine)
