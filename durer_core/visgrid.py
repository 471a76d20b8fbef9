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

from .raycast import crossing_points

#: Pairs handed out at once: about 30 float64 temporaries each, some 60 MB at a time.
CHUNK = 1 << 18
#: At most this many cells along a side.
MAX_CELLS = 4096
#: A cell's side, in typical triangle boxes.
CELL = 0.5


def grid_size(boxes: np.ndarray, n_items: int, scale: float) -> int:
    """G: cells about as wide as a typical triangle's box (boxes (T, 4) mm:
    xlo, xhi, ylo, yhi), no finer than the items need, and coarse enough that the
    triangles' cells stay within a few times their number."""
    if not len(boxes):
        return 1
    ext = np.maximum(boxes[:, 1] - boxes[:, 0], boxes[:, 3] - boxes[:, 2])
    typical = float(np.median(ext))
    g = int(scale / max(CELL * typical, scale / MAX_CELLS))
    g = max(1, min(g, MAX_CELLS))
    while g > 1:
        cell = scale / g
        n = ((np.floor(boxes[:, 1] / cell) - np.floor(boxes[:, 0] / cell) + 1)
             * (np.floor(boxes[:, 3] / cell) - np.floor(boxes[:, 2] / cell) + 1)).sum()
        if n <= 24 * len(boxes) + 1_000_000:
            break
        g //= 2
    return g


def _cells(lo: np.ndarray, hi: np.ndarray, cell: float, g: int):
    """First and last cell index (int64) of the spans [lo, hi] mm, inside 0..g-1."""
    return _cell_index(lo, cell, g), _cell_index(hi, cell, g)


def _cell_index(v: np.ndarray, cell: float, g: int) -> np.ndarray:
    """(k,) int64: the cells floor(v / cell) clamped to 0..g-1 (in place on one
    temporary: these run over millions of entries)."""
    t = np.divide(v, cell)
    np.floor(t, out=t)
    np.clip(t, 0, g - 1, out=t)
    return t.astype(np.int64)


def stable_argsort(key: np.ndarray) -> np.ndarray:
    """(n,) int64: np.argsort(key, kind="stable") of integers key (n,), the same
    order; where the keys are not negative and leave room, by one sort of the keys
    with each one's index in the low bits (several times faster than argsort)."""
    return stable_sort(key)[1]


def stable_sort(key: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(key[order], order), order = stable_argsort(key) of integers key (n,): the
    sorted keys from the same sort where it packs them (no gather by the order)."""
    n = len(key)
    bits = max(n - 1, 1).bit_length()
    if n and int(key.min()) >= 0 and int(key.max()) < (1 << (63 - bits)):
        packed = key.astype(np.int64) << bits
        packed |= np.arange(n, dtype=np.int64)
        packed.sort()
        order = packed & ((1 << bits) - 1)
        packed >>= bits
        return packed.astype(key.dtype, copy=False), order
    order = np.argsort(key, kind="stable")
    return key[order], order


def _expand(counts: np.ndarray):
    """(owner, position within owner) for sum(counts) slots."""
    owner = np.repeat(np.arange(len(counts), dtype=np.int64), counts)
    pos = np.arange(len(owner), dtype=np.int64) - np.repeat(np.cumsum(counts) - counts, counts)
    return owner, pos


def _column_spans(x: np.ndarray, y: np.ndarray, c0, c1, cell: float, g: int,
                  pad: float | np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Column spans of convex polygons given by their corners x, y (n, c) mm (a
    segment: c = 2), in columns c0..c1 (n,): (owner, column, first row, last row) per
    (polygon, column), in order of polygon then column.  The rows are those of the
    polygon's part over the column (padded by pad), found from its sides clamped to
    the column."""
    owner, j = _expand(c1 - c0 + 1)
    col = c0[owner] + j
    pad = np.broadcast_to(np.asarray(pad, dtype=np.float64), (len(x),))[owner]
    xl, xr = col * cell - pad, (col + 1) * cell + pad
    ylo = np.full(len(owner), np.inf)
    yhi = np.full(len(owner), -np.inf)
    corners = x.shape[1]
    # what depends on the side only is computed per polygon, then gathered; the
    # rest in place on a few temporaries (the same operations, the same bits, as
    # s0 = clip((xl - xa) / dx, 0, 1), y0 = ya + s0 dy, ... per entry)
    s_ = np.empty(len(owner))
    y0 = np.empty(len(owner))
    y1 = np.empty(len(owner))
    for a in range(corners if corners > 2 else 1):
        b = (a + 1) % corners
        xa, xb, ya, yb = x[:, a], x[:, b], y[:, a], y[:, b]
        dx = xb - xa
        flat = dx == 0
        safe = np.where(flat, 1.0, dx)
        xa_e, safe_e = xa.take(owner), safe.take(owner)
        ya_e, dy_e = ya.take(owner), (yb - ya).take(owner)
        flat_e = np.flatnonzero(flat.take(owner)) if flat.any() else None
        for xe, lim, yy in ((xl, 0.0, y0), (xr, 1.0, y1)):
            np.subtract(xe, xa_e, out=s_)
            s_ /= safe_e
            np.maximum(s_, 0.0, out=s_)           # (clip, as two passes: faster)
            np.minimum(s_, 1.0, out=s_)
            if flat_e is not None:
                s_[flat_e] = lim
            np.multiply(s_, dy_e, out=yy)
            yy += ya_e
        del xa_e, safe_e, ya_e, dy_e
        # the side meets the column (xl..xr) where its x-range does
        miss = np.minimum(xa, xb).take(owner) <= xr
        miss &= np.maximum(xa, xb).take(owner) >= xl
        np.logical_not(miss, out=miss)
        np.minimum(y0, y1, out=s_)
        np.copyto(s_, np.inf, where=miss)
        np.minimum(ylo, s_, out=ylo)
        np.maximum(y0, y1, out=s_)
        np.copyto(s_, -np.inf, where=miss)
        np.maximum(yhi, s_, out=yhi)
    empty = ~(ylo <= yhi)
    ylo[empty], yhi[empty] = 0.0, -2 * cell          # no row: r1 < r0
    r0, r1 = _cells(ylo - pad, yhi + pad, cell, g)
    r1[empty] = r0[empty] - 1
    return owner, col, r0, r1


def _entries(owner, col, r0, r1, g: int):
    """Every (owner, column) span's cells: (owner, key, r0, r1, pr0, pr1) per cell,
    pr0..pr1 the rows of the owner's previous column (an empty span in its first)."""
    first = np.ones(len(owner), bool)
    first[1:] = owner[1:] != owner[:-1]
    pr0 = np.where(first, g, np.roll(r0, 1))
    pr1 = np.where(first, -1, np.roll(r1, 1))
    entry, k = _expand(np.maximum(r1 - r0 + 1, 0))
    row = r0[entry] + k
    return owner[entry], col[entry] * g + row, row, r0[entry], r1[entry], pr0[entry], pr1[entry]


class ItemCells:
    """The cells each item passes through, one column of `pack` (5, entries) int32
    per occupied cell (one row per field, so that a gather along it is contiguous):
    the item, the row, the first row its column spans (r0) and the rows the
    previous column spans (pr0, pr1; what pairs() reads: its column's last row is
    not kept); `key` (entries,) the cell, column * G + row.

    segs : (M, 2, 2) mm, the items' ends (a dot has both ends at its point)."""

    def __init__(self, segs: np.ndarray, g: int, scale: float, pad: float) -> None:
        cell = scale / g
        x, y = segs[:, :, 0], segs[:, :, 1]
        c0, c1 = _cells(x.min(axis=1) - pad, x.max(axis=1) + pad, cell, g)
        item, key, row, r0, r1, pr0, pr1 = _entries(*_column_spans(x, y, c0, c1, cell, g, pad), g)
        self.pack = np.stack([item, row, r0, pr0, pr1]).astype(np.int32)
        self.key = key

    def without(self, drop: np.ndarray) -> ItemCells:
        """The same cells less the entries drop (entries,) bool (the items culled)."""
        out = object.__new__(ItemCells)
        keep = ~drop
        out.pack, out.key = self.pack[:, keep], self.key[keep]
        return out


class TriangleCells:
    """The cells each triangle covers (column by column where its projected corners
    are known, pts (T, 3, 2) mm, NaN for one that crosses the near plane: then its
    box, boxes (T, 4)), sorted by cell: keys, and pack (4, entries) int32 (a row per
    field): the triangle, its column's first row (r0) and its previous column's
    rows (pr0, pr1)."""

    def __init__(self, boxes: np.ndarray, pts: np.ndarray, g: int, scale: float,
                 pad: float | np.ndarray,
                 depth: np.ndarray | None = None) -> None:
        cell = scale / g
        c0, c1 = _cells(boxes[:, 0], boxes[:, 1], cell, g)
        known = np.isfinite(pts).all(axis=(1, 2))
        x = np.where(known[:, None], pts[:, :, 0], boxes[:, [0, 1, 1]])
        # an unknown triangle: its box as a polygon (two corners repeated)
        y = np.where(known[:, None], pts[:, :, 1], boxes[:, [2, 2, 3]])
        if known.all():
            # (a triangle's fourth corner, its first again, adds a point its first
            # side has: the same rows from three sides)
            x4, y4 = x, y
        else:
            x4 = np.concatenate([x, np.where(known, x[:, 0], boxes[:, 0])[:, None]], axis=1)
            y4 = np.concatenate([y, np.where(known, y[:, 0], boxes[:, 3])[:, None]], axis=1)
        tri, key, row, r0, r1, pr0, pr1 = _entries(*_column_spans(x4, y4, c0, c1, cell, g,
                                                                  pad), g)
        # within a cell, nearest first: an item then meets only the triangles that
        # reach nearer than its farthest point (depth (T,) in [0, 1), rounded down)
        self.depth = np.zeros(len(boxes)) if depth is None else depth
        comp = key + self.depth[tri]
        order = np.argsort(comp, kind="stable")
        self.keys = key[order]
        self.comp = comp[order]
        self.pack = np.stack([tri, r0, pr0, pr1]).astype(np.int32)[:, order]

    def without(self, drop: np.ndarray) -> TriangleCells:
        """The same cells less the entries drop (entries,) bool (the triangles
        culled), still sorted."""
        out = object.__new__(TriangleCells)
        keep = ~drop
        out.depth = self.depth
        out.keys, out.comp, out.pack = self.keys[keep], self.comp[keep], self.pack[:, keep]
        return out

    def find(self, keys: np.ndarray, depth: np.ndarray | None = None):
        """(start, count) of each cell key's run of entries (those nearer than depth,
        rounded up, if given)."""
        lo = np.searchsorted(self.keys, keys, "left")
        if depth is None:
            return lo, np.searchsorted(self.keys, keys, "right") - lo
        return lo, np.searchsorted(self.comp, keys + depth, "right") - lo


def count_pairs(items: ItemCells, tris: TriangleCells, depth: np.ndarray | None = None):
    """(start, count) (entries,) int64: the run of triangle entries in each item
    entry's cell (before dedup) nearer than the item's depth (items, in [0, 1),
    rounded up), if given."""
    return tris.find(items.key, None if depth is None else depth[items.pack[0]])


def pairs(items: ItemCells, tris: TriangleCells, found):
    """Yield (item (k,), triangle (k,), pairs looked at) chunk by chunk: every pair
    sharing a cell, kept in the first common row of a column whose previous column
    they do not share (so once for convex cell sets, and never not at all)."""
    start, per_entry = found
    ends = np.cumsum(per_entry)
    ipack, tpack = items.pack, tris.pack
    lo = 0
    while lo < len(per_entry):
        # entries up to about CHUNK pairs (at least one entry)
        base = int(ends[lo - 1]) if lo else 0
        hi = max(lo + 1, int(np.searchsorted(ends, base + CHUNK, side="right")))
        entry, pos = _expand(per_entry[lo:hi])
        entry += lo
        e = ipack.take(entry, axis=1)
        r = tpack.take(start.take(entry) + pos, axis=1)
        keep = e[1] == np.maximum(e[2], r[1])
        keep &= np.maximum(e[3], r[2]) > np.minimum(e[4], r[3])
        yield e[0, keep].astype(np.int64), r[0, keep].astype(np.int64), int(ends[hi - 1]) - base
        lo = hi


# The picture-space bounds of triangles, as the squares binned them before they moved to
# grid units (raycast.py): hidden lines pad them by their own rounding bound.
def front_bounds(xp: np.ndarray, yp: np.ndarray):
    """(xlo, xhi, ylo, yhi, |P|/z bound) (m,) of triangles wholly in front of the
    near plane, given their corners' projections xp = x / z, yp = y / z (m, 3): the
    bounds of those (computed by the caller once: it keeps them as the corners)."""
    px = [xp[:, k] for k in range(3)]
    py = [yp[:, k] for k in range(3)]
    xlo, xhi = np.minimum(np.minimum(px[0], px[1]), px[2]), np.maximum(np.maximum(px[0], px[1]), px[2])
    ylo, yhi = np.minimum(np.minimum(py[0], py[1]), py[2]), np.maximum(np.maximum(py[0], py[1]), py[2])
    big = np.maximum(np.maximum(np.abs(xlo), np.abs(xhi)), np.maximum(np.abs(ylo), np.abs(yhi))) + 1
    return xlo, xhi, ylo, yhi, big


def crossing_bounds(c: np.ndarray, near: float):
    """The same for triangles that cross the near plane: the bounds of the corners in
    front of it and of the points where the sides cross it (behind the eye too)."""
    px, py, ok, big = crossing_points(c, near)
    return (np.where(ok, px, np.inf).min(axis=1), np.where(ok, px, -np.inf).max(axis=1),
            np.where(ok, py, np.inf).min(axis=1), np.where(ok, py, -np.inf).max(axis=1), big)
