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

from ._typing import Progress
from .drawing import Drawing
from .progress import report


class Halo:
    """The plan of a haloed drawing (Exercise 3.4), found once per Drawing.

    Parameters
    ----------
    drawing : Drawing
    progress : callable, optional
        ``progress(done, total) -> bool | None``, called as the plan is made (done
        counts its STEPS); returning False stops it with `Cancelled`.

    Attributes
    ----------
    order : (M,) int64
        The segments farthest first (by segment_midpoint_depths; unknown depths
        last); equal depths are ordered by where the segments lie, never by the
        Drawing's order, so that listing two segments the other way round cannot
        change a pixel (8-bit blending of two antialiased strokes rounds
        differently in either order).
    cot : (M, 2) float64
        For each segment end the cotangent of the smallest angle to another segment
        sharing that end; -inf where none does (the pull-back looks at the
        NEIGHBOURS nearest in direction on each side, and their lengths).

    Raises
    ------
    TypeError
        When `drawing` is not a Drawing.
    """

    def __init__(self, drawing: Drawing, progress: Progress = None) -> None:
        """progress: None, or progress(done, total) -> bool | None, called as the
        plan is made (done counts its STEPS); returning False stops it with
        durer_core.Cancelled."""
        if not isinstance(drawing, Drawing):
            raise TypeError(f"Halo needs a Drawing, got {type(drawing).__name__}")
        report(progress, 0, STEPS)
        self.drawing = drawing
        mid = drawing.segment_midpoint_depths
        key = np.where(np.isnan(mid), np.inf, -mid)
        seg = drawing.segments
        order = np.argsort(key, kind="stable")
        ks = key.take(order)
        if len(ks) > 1 and np.any(ks[1:] == ks[:-1]):
            # ties: break them by place (a hash of the canonical ends, the smaller
            # point first; two different segments of one depth and one hash keep the
            # Drawing's order)
            del order
            flip = (seg[:, 1, 0] < seg[:, 0, 0]) | ((seg[:, 1, 0] == seg[:, 0, 0])
                                                   & (seg[:, 1, 1] < seg[:, 0, 1]))
            ends = np.where(flip[:, None, None], seg[:, ::-1], seg).reshape(-1, 4)
            del flip
            order = np.lexsort((_hash(ends), key))
            del ends
        del ks, key
        self.order = order
        report(progress, 1, STEPS)
        # an end that clipping moved or hidden-line removal cut shares nothing
        self._cot, self._reach = _neighbours(seg, drawing.segment_clipped | drawing.segment_cut,
                                             progress=progress)
        self.cot = self._cot.max(axis=2).astype(np.float64)
        d = seg[:, 1] - seg[:, 0]
        self._length = np.hypot(d[:, 0], d[:, 1])
        with np.errstate(invalid="ignore", divide="ignore"):
            self._unit = np.where(self._length[:, None] > 0, d / self._length[:, None], 0.0)
        report(progress, STEPS, STEPS)

    def segments(self, halo_half: float, line_half: float, margin: float = 0.0) -> np.ndarray:
        """The halos: each segment shortened at the ends it shares, in `order`.

        Parameters
        ----------
        halo_half, line_half : float
            Half the widths of the halo and of the line, mm.
        margin : float
            Added room for antialiasing, mm.

        Returns
        -------
        (M, 2, 2) float64
            mm; a halo shortened to nothing has both ends at its segment's midpoint
            (a flat-capped stroke of length 0 paints nothing).
        """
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
        """The segments themselves, in `order`: (M, 2, 2) float64, mm."""
        return np.ascontiguousarray(self.drawing.segments.take(self.order, axis=0))


#: How many neighbours on each side, in order of direction, each shared end looks at.
NEIGHBOURS = 2


#: The steps progress counts: the depth order, the ends grouped by point, by
#: direction, each neighbour step, and the pull-back's lengths.
STEPS = 4 + NEIGHBOURS


def _neighbours(seg: np.ndarray, clipped: np.ndarray, k: int = NEIGHBOURS, progress=None):
    """For each segment end, up to 2k other segments leaving the same picture point,
    the k nearest in direction on either side: (cot, reach), each (M, 2, 2k) float32,
    cot the cotangent of the angle to that neighbour (-inf where there is none) and
    reach that neighbour's length.  Ends in `clipped` (moved by clipping, or cut
    where a piece of an edge goes behind a face) share nothing.

    The 2M ends are numbered 2i + e (end e of segment i), in int32 (exact below 2**31
    ends), and each temporary goes as soon as it is used: at 1e6 segments the sorts
    hold some 16 MB an array, not 32."""
    m = len(seg)
    # float32: 2 x 2k numbers per segment end (64 MB at 1e6 segments, not 128); a
    # pull-back off by 1e-7 of itself is far below a pixel
    cot = np.full((m, 2, 2 * k), -np.inf, dtype=np.float32)
    reach = np.zeros((m, 2, 2 * k), dtype=np.float32)
    if m < 2:
        return cot, reach
    idx = np.int32 if 2 * m < 2 ** 31 else np.int64
    p = seg.reshape(-1, 2)                              # end e of segment i at 2i + e
    away = (seg[:, ::-1] - seg).reshape(-1, 2)          # from that end along the segment
    phi = np.arctan2(away[:, 1], away[:, 0])
    length = np.hypot(away[0::2, 0], away[0::2, 1])     # (M,): segment i's, at 2i and 2i + 1
    del away
    ok = np.flatnonzero(~clipped.reshape(-1) & np.repeat(length > 0, 2)).astype(idx)
    if len(ok) < 2:
        return cot, reach
    # group ends by their picture point (through a hash: one integer sort, not a
    # lexsort of two float keys), then within a group by direction
    s = np.argsort(_hash(p[ok]))
    ends = ok.take(s)
    del ok, s
    x, y = p[ends, 0], p[ends, 1]
    new = np.ones(len(ends), bool)
    new[1:] = (x[1:] != x[:-1]) | (y[1:] != y[:-1])
    del x, y
    group = np.cumsum(new, dtype=idx) - 1
    del new
    report(progress, 2, STEPS)
    # the direction as a fraction of a turn below 1: group + turn sorts by both (two
    # directions closer than the key can tell may swap: every gap is measured both
    # ways round below, so that cannot matter)
    turn = (phi[ends] + np.pi) / (2 * np.pi) * (1 - 2.0 ** -40)
    s2 = np.argsort(group + turn)
    del turn
    ends, group = ends.take(s2), group.take(s2)
    del s2
    a = phi[ends]
    del phi
    report(progress, 3, STEPS)
    start = np.flatnonzero(np.diff(group, prepend=-1) != 0).astype(idx)
    size = np.diff(np.append(start, len(ends))).astype(idx)
    del group
    g = np.repeat(np.arange(len(start), dtype=idx), size)
    first, count = start.take(g), size.take(g)
    del g, start, size
    pos = np.arange(len(ends), dtype=idx) - first
    flat_cot, flat_reach = cot.reshape(-1, 2 * k), reach.reshape(-1, 2 * k)
    col = 0
    for step in range(1, k + 1):
        # the ends whose group has that many others (in a small group one may be met
        # from both sides: the pull-back takes a maximum, so twice is harmless)
        has = np.flatnonzero(count - 1 >= step)
        rows = ends.take(has)
        for sign in (1, -1):
            # the neighbour `step` places round in direction
            nb = first.take(has) + (pos.take(has) + sign * step) % count.take(has)
            gap = np.abs(a.take(nb) - a.take(has))
            theta = np.minimum(gap, 2 * np.pi - gap)
            del gap
            with np.errstate(divide="ignore", invalid="ignore"):
                c = np.where(theta > 0, np.cos(theta) / np.sin(np.maximum(theta, 1e-300)), np.inf)
            del theta
            flat_cot[rows, col] = c
            flat_reach[rows, col] = length.take(ends.take(nb) >> 1)
            del nb, c
            col += 1
        del has, rows
        report(progress, 3 + step, STEPS)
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
