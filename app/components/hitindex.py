"""Which dot or segment is under the pointer, at any size: a uniform grid over the
picture, searched with numpy.  No Qt (the canvas asks it in mm).

Dots go in the cell of their position.  A segment goes in the cell of its midpoint
when it is no longer than a cell (the usual case in a mesh); the few longer ones are
kept apart and always tested.  A query looks at the cells that can hold an item
within the tolerance and measures exact distances there.  The index is built on the
first query after a new drawing, so a rotate click does not pay for it.
"""

from __future__ import annotations

from typing import cast

import numpy as np

#: Cells per picture side, at most; fewer when there are few items.
MAX_CELLS = 512


class _Grid:
    """Items keyed by a cell (ix, iy) of side `cell` mm from `origin`, sorted by key."""

    def __init__(self, keys_xy: np.ndarray, origin: np.ndarray, cell: float, n: int):
        self.origin, self.cell, self.n = origin, cell, n
        ij = np.floor((keys_xy - origin) / cell).astype(np.int64)
        np.clip(ij, 0, n - 1, out=ij)
        key = ij[:, 0] * n + ij[:, 1]
        self.order = np.argsort(key, kind="stable")
        self.sorted_keys = key[self.order]

    def near(self, x: float, y: float, reach: float) -> np.ndarray:
        """Rows of the items whose key point may lie within `reach` of (x, y)."""
        # clipped as floats first: a huge reach must not overflow the cast to int
        lo = np.clip(np.floor((np.array([x, y]) - reach - self.origin) / self.cell),
                     -1, self.n).astype(np.int64)
        hi = np.clip(np.floor((np.array([x, y]) + reach - self.origin) / self.cell),
                     -1, self.n).astype(np.int64)
        if (hi < 0).any() or (lo > self.n - 1).any():
            return np.zeros(0, dtype=np.int64)
        lo = np.clip(lo, 0, self.n - 1)
        hi = np.clip(hi, 0, self.n - 1)
        parts = []
        for ix in range(int(lo[0]), int(hi[0]) + 1):
            a, b = ix * self.n + lo[1], ix * self.n + hi[1]
            i0, i1 = np.searchsorted(self.sorted_keys, [a, b + 1])
            parts.append(self.order[i0:i1])
        return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)


class HitIndex:
    """dots : (K, 2) mm; segments : (M, 2, 2) mm; `scale` the picture's side (the items
    lie in [0, scale]^2, as every Drawing's do)."""

    def __init__(self, dots: np.ndarray, segments: np.ndarray, scale: float):
        self.dots = np.asarray(dots, dtype=np.float64).reshape(-1, 2)
        self.segments = np.asarray(segments, dtype=np.float64).reshape(-1, 2, 2)
        self.scale = float(scale)
        # built by _build() on the first query
        self._dot_grid: _Grid | None = None
        self._seg_grid: _Grid | None = None
        self._long: np.ndarray | None = None

    def _build(self) -> None:
        origin = np.zeros(2)
        n_items = max(len(self.dots), len(self.segments), 1)
        # about a handful of items per cell, never cells finer than the picture needs
        n = int(min(MAX_CELLS, max(1, np.sqrt(n_items / 4))))
        s = self.segments
        extent = None
        if len(s):
            d = s[:, 1] - s[:, 0]
            extent = np.maximum(np.abs(d[:, 0]), np.abs(d[:, 1]))
            # cells no smaller than most segments, so that few need testing every time
            n = int(min(n, max(1, self.scale / max(float(np.quantile(extent, 0.95)), 1e-300))))
        cell = self.scale / n
        self._dot_grid = _Grid(self.dots, origin, cell, n)
        if len(s):
            short = cast(np.ndarray, extent) <= cell     # set above, as len(s) is
            self._short = np.flatnonzero(short)
            self._long = np.flatnonzero(~short)
            mid = (s[self._short, 0] + s[self._short, 1]) / 2
            self._seg_grid = _Grid(mid, origin, cell, n)
        else:
            self._short = self._long = np.zeros(0, dtype=np.int64)
            self._seg_grid = _Grid(np.zeros((0, 2)), origin, cell, n)

    def _outside(self, x: float, y: float, tolerance: float) -> bool:
        """(x, y) is farther than `tolerance` from the picture square, where every
        item lies (and far-off numbers would overflow the distances)."""
        return not (-tolerance <= x <= self.scale + tolerance
                    and -tolerance <= y <= self.scale + tolerance)

    def nearest_dot(self, x: float, y: float, tolerance: float) -> int | None:
        """The row of the dot nearest (x, y) within `tolerance` mm, or None."""
        if len(self.dots) == 0 or self._outside(x, y, tolerance):
            return None
        if self._dot_grid is None:
            self._build()
        rows = cast(_Grid, self._dot_grid).near(x, y, tolerance)      # _build() set it
        if rows.size == 0:
            return None
        p = self.dots[rows]
        d2 = (p[:, 0] - x) ** 2 + (p[:, 1] - y) ** 2
        k = int(np.argmin(d2))
        return int(rows[k]) if d2[k] <= _squared(tolerance) else None

    def nearest_segment(self, x: float, y: float, tolerance: float) -> int | None:
        """The row of the segment nearest (x, y) within `tolerance` mm (the topmost,
        i.e. the last drawn, of equally near ones), or None."""
        if len(self.segments) == 0 or self._outside(x, y, tolerance):
            return None
        if self._seg_grid is None:
            self._build()
        grid, long = cast(_Grid, self._seg_grid), cast(np.ndarray, self._long)  # _build() set them
        # a short segment lies within half a cell of its midpoint, each way
        rows = self._short[grid.near(x, y, tolerance + grid.cell / 2)]
        rows = np.concatenate([rows, long])
        if rows.size == 0:
            return None
        d2 = _distance2(self.segments[rows], x, y)
        best = d2.min()
        if best > _squared(tolerance):
            return None
        return int(rows[d2 == best].max())


def _squared(t: float) -> float:
    """t * t, without overflowing for an absurd tolerance (no picture is 1e150 mm)."""
    return min(float(t), 1e150) ** 2


def _distance2(s: np.ndarray, x: float, y: float) -> np.ndarray:
    """Squared distance from (x, y) to each segment of s : (k, 2, 2)."""
    a = s[:, 0]
    d = s[:, 1] - a
    px, py = x - a[:, 0], y - a[:, 1]
    length2 = d[:, 0] ** 2 + d[:, 1] ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
        t = np.where(length2 > 0, (px * d[:, 0] + py * d[:, 1]) / length2, 0.0)
    np.clip(t, 0.0, 1.0, out=t)
    ex, ey = px - t * d[:, 0], py - t * d[:, 1]
    return ex * ex + ey * ey
