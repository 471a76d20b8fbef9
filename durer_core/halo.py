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
            to another segment sharing that end; -inf where none does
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
        self.cot = _shared_end_cot(seg, drawing.segment_clipped)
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
        cot = np.maximum(self.cot, 0.0)
        shared = self.cot > -np.inf
        seg, u, n = self.drawing.segments, self._unit, self._length
        out = np.empty_like(seg)
        # a segment that doubles another (theta = 0) pulls back by inf: it has no halo
        with np.errstate(invalid="ignore", over="ignore"):
            pull = np.where(shared, (w + m) + (h + w + m) * cot, 0.0)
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


def _shared_end_cot(seg: np.ndarray, clipped: np.ndarray) -> np.ndarray:
    """(M, 2): cot of the smallest angle between each end's segment and another one
    leaving the same picture point; -inf where no other does (or clipping moved it)."""
    m = len(seg)
    out = np.full((m, 2), -np.inf)
    if m < 2:
        return out
    p = seg.reshape(-1, 2)                              # end k of segment i at 2i + k
    away = (seg[:, ::-1] - seg).reshape(-1, 2)          # from that end along the segment
    phi = np.arctan2(away[:, 1], away[:, 0])
    ok = np.flatnonzero(~clipped.reshape(-1) & np.any(away != 0, axis=1))
    if len(ok) < 2:
        return out
    # group ends by their picture point (through a hash: one integer sort, not a
    # lexsort of two float keys), then within a group by direction
    pts = p[ok]
    s = np.argsort(_hash(pts))
    x, y, ends = pts[s, 0], pts[s, 1], ok[s]
    new = np.ones(len(s), bool)
    new[1:] = (x[1:] != x[:-1]) | (y[1:] != y[:-1])
    group = np.cumsum(new) - 1
    # one float key: the group, plus the direction as a fraction below 1 (2**-31 of a
    # turn apart at 2e6 groups: far finer than any halo can tell)
    turn = (phi[ends] + np.pi) / (2 * np.pi) * (1 - 2.0 ** -40)
    s2 = np.argsort(group + turn)
    x, y, ends, group = x[s2], y[s2], ends[s2], group[s2]
    a = phi[ends]
    start = np.flatnonzero(np.diff(group, prepend=-1) != 0)
    size = np.diff(np.append(start, len(s)))
    group = np.repeat(np.arange(len(start)), size)
    first, count = start[group], size[group]
    pos = np.arange(len(s)) - first
    nxt = first + (pos + 1) % count
    prv = first + (pos - 1) % count
    two_pi = 2 * np.pi
    gap_next = np.mod(a[nxt] - a, two_pi)
    gap_prev = np.mod(a - a[prv], two_pi)
    theta = np.minimum(gap_next, gap_prev)
    theta = np.minimum(theta, two_pi - theta)
    many = count > 1
    with np.errstate(divide="ignore"):
        cot = np.where(theta > 0, np.cos(theta) / np.sin(np.maximum(theta, 1e-300)), np.inf)
    flat = out.reshape(-1)
    flat[ends[many]] = cot[many]
    return out


def _hash(rows: np.ndarray) -> np.ndarray:
    """(n,) uint64 of float rows (n, k): equal rows, equal hashes (-0.0 as 0.0)."""
    bits = np.ascontiguousarray(rows + 0.0).view(np.uint64)      # + 0.0: -0.0 -> 0.0
    h = np.zeros(len(rows), np.uint64)
    with np.errstate(over="ignore"):
        for k in range(bits.shape[1]):
            h ^= bits[:, k] * np.uint64(0x9E3779B97F4A7C15 + 2 * k)
            h = (h << np.uint64(29)) | (h >> np.uint64(35))
    return h
