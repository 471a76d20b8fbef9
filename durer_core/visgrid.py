"""Which (item, triangle) pairs hidden-line removal must test, found on a grid.

An item (a drawn segment, or a dot as a segment of no length) can only be hidden by
a triangle whose picture-space bounds it crosses, so both are binned on a G x G grid
of cells over the picture square, as the squares bin their triangles (raycast.py):
a triangle in the cells of its padded bounds (of its part in front of the near
plane), a segment in the cells it passes through, column by column.  Each pair that
shares a cell is reported once, in the first cell (by column, then row) that both
occupy, so no pair is tested twice and no sort of the pairs is needed.
"""

from __future__ import annotations

import numpy as np

#: Pairs handed out at once: about 30 float64 temporaries each, some 60 MB at a time.
CHUNK = 1 << 18
#: At most this many cells along a side.
MAX_CELLS = 1024


def grid_size(boxes: np.ndarray, n_items: int, scale: float) -> int:
    """G: cells about twice as wide as a typical triangle's box (boxes (T, 4) mm:
    xlo, xhi, ylo, yhi), no finer than the items need, and coarse enough that the
    triangles' cells stay within a few times their number."""
    if not len(boxes):
        return 1
    ext = np.maximum(boxes[:, 1] - boxes[:, 0], boxes[:, 3] - boxes[:, 2])
    typical = float(np.median(ext))
    g = int(scale / max(2.0 * typical, scale / MAX_CELLS))
    g = max(1, min(g, MAX_CELLS, int(2 * np.sqrt(len(boxes) + n_items)) + 1))
    while g > 1:
        cell = scale / g
        n = ((np.floor(boxes[:, 1] / cell) - np.floor(boxes[:, 0] / cell) + 1)
             * (np.floor(boxes[:, 3] / cell) - np.floor(boxes[:, 2] / cell) + 1)).sum()
        if n <= 8 * len(boxes) + 100_000:
            break
        g //= 2
    return g


def _cells(lo: np.ndarray, hi: np.ndarray, cell: float, g: int):
    """First and last cell index (int64) of the spans [lo, hi] mm, inside 0..g-1."""
    a = np.clip(np.floor(lo / cell), 0, g - 1).astype(np.int64)
    b = np.clip(np.floor(hi / cell), 0, g - 1).astype(np.int64)
    return a, b


def _expand(counts: np.ndarray):
    """(owner, position within owner) for sum(counts) slots."""
    owner = np.repeat(np.arange(len(counts), dtype=np.int64), counts)
    pos = np.arange(len(owner), dtype=np.int64) - np.repeat(np.cumsum(counts) - counts, counts)
    return owner, pos


class ItemCells:
    """The cells each item passes through: for each occupied cell (entry) the item,
    its column and row, the rows its column spans (r0, r1), those of the previous
    column (pr0, pr1; an empty span in its first column) and its first column c0.

    segs : (M, 2, 2) mm, the items' ends (a dot has both ends at its point)."""

    def __init__(self, segs: np.ndarray, g: int, scale: float, pad: float):
        cell = scale / g
        x0, y0, x1, y1 = segs[:, 0, 0], segs[:, 0, 1], segs[:, 1, 0], segs[:, 1, 1]
        xa, xb = np.minimum(x0, x1), np.maximum(x0, x1)
        c0, c1 = _cells(xa - pad, xb + pad, cell, g)
        item, j = _expand(c1 - c0 + 1)
        col = c0[item] + j
        # the part of the segment over this column, by its ends' x clamped to the column
        dx = (x1 - x0)[item]
        flat = dx == 0
        safe = np.where(flat, 1.0, dx)
        left, right = col * cell, (col + 1) * cell
        fa = np.where(flat, 0.0, np.clip((left - pad - x0[item]) / safe, 0.0, 1.0))
        fb = np.where(flat, 1.0, np.clip((right + pad - x0[item]) / safe, 0.0, 1.0))
        dy = (y1 - y0)[item]
        ya, yb = y0[item] + fa * dy, y0[item] + fb * dy
        r0, r1 = _cells(np.minimum(ya, yb) - pad, np.maximum(ya, yb) + pad, cell, g)
        first = j == 0
        pr0 = np.where(first, g, np.roll(r0, 1))
        pr1 = np.where(first, -1, np.roll(r1, 1))
        entry, k = _expand(r1 - r0 + 1)
        self.item = item[entry]
        self.col = col[entry]
        self.row = r0[entry] + k
        self.r0, self.r1 = r0[entry], r1[entry]
        self.pr0, self.pr1 = pr0[entry], pr1[entry]
        self.c0 = c0[self.item]
        self.key = self.col * g + self.row


class TriangleCells:
    """The cells of each triangle's box: tx0, tx1, ty0, ty1 (T,) the box in cells,
    and the entries sorted by cell (tri, with start and count per cell key)."""

    def __init__(self, boxes: np.ndarray, g: int, scale: float):
        cell = scale / g
        self.tx0, self.tx1 = _cells(boxes[:, 0], boxes[:, 1], cell, g)
        self.ty0, self.ty1 = _cells(boxes[:, 2], boxes[:, 3], cell, g)
        nx, ny = self.tx1 - self.tx0 + 1, self.ty1 - self.ty0 + 1
        tri, k = _expand(nx * ny)
        key = (self.tx0[tri] + k // ny[tri]) * g + self.ty0[tri] + k % ny[tri]
        order = np.argsort(key, kind="stable")
        self.tri = tri[order]
        self.count = np.bincount(key, minlength=g * g)
        self.start = np.cumsum(self.count) - self.count


def count_pairs(items: ItemCells, tris: TriangleCells) -> np.ndarray:
    """(entries,) int64: the triangles in each item entry's cell (before dedup)."""
    return tris.count[items.key]


def pairs(items: ItemCells, tris: TriangleCells, per_entry: np.ndarray):
    """Yield (item (k,), triangle (k,), pairs looked at) chunk by chunk: every pair
    sharing a cell, once (in the first cell both occupy)."""
    ends = np.cumsum(per_entry)
    lo = 0
    while lo < len(per_entry):
        # entries up to about CHUNK pairs (at least one entry)
        base = int(ends[lo - 1]) if lo else 0
        hi = max(lo + 1, int(np.searchsorted(ends, base + CHUNK, side="right")))
        e_idx = np.arange(lo, hi)
        entry, pos = _expand(per_entry[lo:hi])
        entry = e_idx[entry]
        t = tris.tri[tris.start[items.key[entry]] + pos]
        row, col = items.row[entry], items.col[entry]
        ty0, ty1 = tris.ty0[t], tris.ty1[t]
        keep = row == np.maximum(items.r0[entry], ty0)
        keep &= ((col == np.maximum(items.c0[entry], tris.tx0[t]))
                 | (items.pr1[entry] < ty0) | (items.pr0[entry] > ty1))
        yield items.item[entry[keep]], t[keep], int(ends[hi - 1]) - base
        lo = hi
