"""Haloed lines (Exercise 3.4; Appel, Rohlf and Stein 1979): segments drawn from the
farthest to the nearest, each first as a wide stroke in the paper's colour (its halo)
and then as itself, so that a nearer line cuts a gap into every farther one it
crosses.

The order: by the depth of each segment's 3D midpoint, farthest first.  Any one key
per segment can misorder two long segments that cross: the key compares the segments
as wholes, while only their depths at the crossing matter (a long segment may have its
midpoint farther than a short one's yet be the nearer at the point where they cross).
We keep the midpoint and say so; the exact fix is a depth test per crossing.

A halo must not cut the lines that share its segment's ends (the exercise's (b)):
each end shared with another segment (an end clipping did not move, at the same
picture point, bit for bit, as another's) is pulled back along the segment until the
halo clears every line meeting there.  With the smallest angle theta between this
segment and another at that end, a halo of half-width h clears a line of half-width w
(plus a margin m for antialiasing) once it starts (w + m) + (h + w + m) cot(theta)
from the vertex.  So halos never touch the lines of segments that share an end, and
the drawing order of two segments that meet only at a vertex cannot matter ((c)).
"""

from __future__ import annotations

import numpy as np

from .drawing import Drawing


class Halo:
    """What haloed drawing needs of a Drawing, found once.

    order : (M,) int64, the segments farthest first (by segment_midpoint_depths;
            unknown depths last); equal depths are ordered by where the segments
            lie, never by the Drawing's order, so that listing two segments the other
            way round cannot change a pixel (8-bit blending of two antialiased strokes
            rounds differently in either order)
    cot   : (M, 2) float64, for each segment end the cotangent of the smallest angle
            to another segment sharing that end; -inf where none does (the halo's
            pull-back looks at the NEIGHBOURS nearest in direction on each side, and
            their lengths)
    """

    def __init__(self, drawing: Drawing):
        if not isinstance(drawing, Drawing):
            raise TypeError(f"Halo needs a Drawing, got {type(drawing).__name__}")
        self.drawing = drawing
        mid = drawing.segment_midpoint_depths
        key = np.where(np.isnan(mid), np.inf, -mid)
        seg = drawing.segments
        # each segment's ends in a canonical order (the smaller point first)
        flip = (seg[:, 1, 0] < seg[:, 0, 0]) | ((seg[:, 1, 0] == seg[:, 0, 0])
                                               & (seg[:, 1, 1] < seg[:, 0, 1]))
        lo = np.where(flip[:, None], seg[:, 1], seg[:, 0])
        hi = np.where(flip[:, None], seg[:, 0], seg[:, 1])
        order = np.argsort(key, kind="stable")
        ks = key.take(order)
        if len(ks) > 1 and np.any(ks[1:] == ks[:-1]):
            # ties: break them by place (a hash of the canonical ends; two different
            # segments of one depth and one hash keep the Drawing's order)
            order = np.lexsort((_hash(np.concatenate([lo, hi], axis=1)), key))
        self.order = order
        # an end that clipping moved or hidden-line removal cut shares nothing
        self._cot, self._reach = _neighbours(seg, drawing.segment_clipped | drawing.segment_cut)
        self.cot = self._cot.max(axis=2).astype(np.float64)
        d = seg[:, 1] - seg[:, 0]
        self._length = np.hypot(d[:, 0], d[:, 1])
        with np.errstate(invalid="ignore", divide="ignore"):
            self._unit = np.where(self._length[:, None] > 0, d / self._length[:, None], 0.0)

    def segments(self, halo_half: float, line_half: float, margin: float = 0.0) -> np.ndarray:
        """(M, 2, 2) float64: the halos, in `order`, each its segment shortened at the
        ends it shares as the module says; a halo shortened to nothing has both ends
        at its segment's midpoint (a flat-capped stroke of length 0 paints nothing).
        Widths are in the drawing's mm."""
        h, w, m = float(halo_half), float(line_half), float(margin)
        seg, u, n = self.drawing.segments, self._unit, self._length
        out = np.empty_like(seg)
        with np.errstate(invalid="ignore", over="ignore"):
            # clear of each neighbour: by the angle, but never past its far end (a short
            # stub along a long segment must not take the long one's whole halo)
            each = np.minimum((w + m) + (h + w + m) * np.maximum(self._cot, 0.0),
                              self._reach + (w + m))
            each = np.where(self._cot > -np.inf, each, 0.0)
            shared = (self._cot > -np.inf).any(axis=2)
            pull = np.where(shared, np.maximum(each.max(axis=2), w + m), 0.0)
            gone = pull[:, 0] + pull[:, 1] >= n
            out[:, 0] = seg[:, 0] + u * pull[:, :1]
            out[:, 1] = seg[:, 1] - u * pull[:, 1:]
        if gone.any():
            mid = (seg[gone, 0] + seg[gone, 1]) / 2
            out[gone, 0] = out[gone, 1] = mid
        return np.ascontiguousarray(out.take(self.order, axis=0))

    def lines(self) -> np.ndarray:
        """(M, 2, 2) float64: the segments themselves, in `order`."""
        return np.ascontiguousarray(self.drawing.segments.take(self.order, axis=0))


#: How many neighbours on each side, in order of direction, each shared end looks at.
NEIGHBOURS = 2


def _neighbours(seg: np.ndarray, clipped: np.ndarray, k: int = NEIGHBOURS):
    """For each segment end, up to 2k other segments leaving the same picture point,
    the k nearest in direction on either side: (cot, reach), each (M, 2, 2k) float32,
    cot the cotangent of the angle to that neighbour (-inf where there is none) and
    reach that neighbour's length.  Ends in `clipped` (moved by clipping, or cut
    where a piece of an edge goes behind a face) share nothing."""
    m = len(seg)
    # float32: 2 x 2k numbers per segment end (64 MB at 1e6 segments, not 128); a
    # pull-back off by 1e-7 of itself is far below a pixel
    cot = np.full((m, 2, 2 * k), -np.inf, dtype=np.float32)
    reach = np.zeros((m, 2, 2 * k), dtype=np.float32)
    if m < 2:
        return cot, reach
    p = seg.reshape(-1, 2)                              # end k of segment i at 2i + k
    away = (seg[:, ::-1] - seg).reshape(-1, 2)          # from that end along the segment
    phi = np.arctan2(away[:, 1], away[:, 0])
    length = np.repeat(np.hypot(away[0::2, 0], away[0::2, 1]), 2)
    ok = np.flatnonzero(~clipped.reshape(-1) & (length > 0))
    if len(ok) < 2:
        return cot, reach
    # group ends by their picture point (through a hash: one integer sort, not a
    # lexsort of two float keys), then within a group by direction
    pts = p[ok]
    s = np.argsort(_hash(pts))
    x, y, ends = pts[s, 0], pts[s, 1], ok[s]
    new = np.ones(len(s), bool)
    new[1:] = (x[1:] != x[:-1]) | (y[1:] != y[:-1])
    group = np.cumsum(new) - 1
    # the direction as a fraction of a turn below 1: group + turn sorts by both (two
    # directions closer than the key can tell may swap: every gap is measured both
    # ways round below, so that cannot matter)
    turn = (phi[ends] + np.pi) / (2 * np.pi) * (1 - 2.0 ** -40)
    s2 = np.argsort(group + turn)
    ends, group = ends[s2], group[s2]
    a = phi[ends]
    start = np.flatnonzero(np.diff(group, prepend=-1) != 0)
    size = np.diff(np.append(start, len(ends)))
    g = np.repeat(np.arange(len(start)), size)
    first, count = start[g], size[g]
    pos = np.arange(len(ends)) - first
    flat_cot, flat_reach = cot.reshape(-1, 2 * k), reach.reshape(-1, 2 * k)
    col = 0
    for step in range(1, k + 1):
        for sign in (1, -1):
            # the neighbour `step` places round in direction, when the group has that
            # many others (in a small group one may be met from both sides: the
            # pull-back takes a maximum, so twice is harmless)
            has = count - 1 >= step
            nb = first + (pos + sign * step) % count
            gap = np.abs(a[nb] - a)
            theta = np.minimum(gap, 2 * np.pi - gap)
            with np.errstate(divide="ignore", invalid="ignore"):
                c = np.where(theta > 0, np.cos(theta) / np.sin(np.maximum(theta, 1e-300)),
                             np.inf)
            rows = ends[has]
            flat_cot[rows, col] = c[has]
            flat_reach[rows, col] = length[ends[nb]][has]
            col += 1
    return cot, reach


def _hash(rows: np.ndarray) -> np.ndarray:
    """(n,) uint64 of float rows (n, k): equal rows, equal hashes (-0.0 as 0.0)."""
    bits = np.ascontiguousarray(rows + 0.0).view(np.uint64)      # + 0.0: -0.0 -> 0.0
    h = np.zeros(len(rows), np.uint64)
    with np.errstate(over="ignore"):
        for k in range(bits.shape[1]):
            h ^= bits[:, k] * np.uint64(0x9E3779B97F4A7C15 + 2 * k)
            h = (h << np.uint64(29)) | (h >> np.uint64(35))
    return h
