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

from collections.abc import Iterator
from typing import Any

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

    Raises
    ------
    TypeError
        When `drawing` is not a Drawing.

    Notes
    -----
    The plan finds the shared ends (the pull-back of any other is 0 whatever the
    widths).  Their neighbours in direction, with their cotangents and lengths, are
    found when `segments` first needs them: a halo whose segment is no longer than
    the least pull-back its ends can have (``line_half + margin`` at a shared end)
    is shortened to nothing whatever its neighbours, and at a million edges seen
    whole nearly every halo is.  When half the shared ends or more need them, the
    neighbours of all are found once and kept; else those few are found each time.
    At a point of two ends each end's one neighbour is the other: those need no sort
    by direction (at the bowl of strands nearly every shared point is such).
    """

    def __init__(self, drawing: Drawing, progress: Progress = None) -> None:
        """progress: None, or progress(done, total) -> bool | None, called as the
        plan is made (done counts its STEPS); returning False stops it with
        durer_core.Cancelled."""
        if not isinstance(drawing, Drawing):
            raise TypeError(f"Halo needs a Drawing, got {type(drawing).__name__}")
        report(progress, 0, STEPS)
        self.drawing = drawing
        seg = drawing.segments
        self.order = _depth_order(drawing.segment_midpoint_depths, seg)
        report(progress, 1, STEPS)
        self._length = _lengths(seg)
        report(progress, 2, STEPS)
        # an end that clipping moved or hidden-line removal cut shares nothing
        self._ends, self._group, self._size = _shared_ends(
            seg, self._length, drawing.segment_clipped | drawing.segment_cut, progress)
        # made when first needed (_sort, _all_neighbours)
        self._sorted = False
        self._dir: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None = None
        self._all: list[tuple[np.ndarray, np.ndarray, np.ndarray]] | None = None
        report(progress, STEPS, STEPS)

    @property
    def cot(self) -> np.ndarray:
        """(M, 2) float64: for each segment end the cotangent of the smallest angle to
        another segment sharing that end; -inf where none does (the pull-back looks at
        the NEIGHBOURS nearest in direction on each side, and their lengths). Computed
        when asked, from the plan's shared ends."""
        c = np.full(2 * len(self.order), -np.inf, np.float32)
        if len(self._ends):
            for ends, cot, _ in self._all_neighbours():
                c[ends] = _max_rows(cot)
        return c.reshape(-1, 2).astype(np.float64)

    def segments(self, halo_half: float, line_half: float, margin: float = 0.0,
                 out: np.ndarray | None = None) -> np.ndarray:
        """The halos: each segment shortened at the ends it shares, in `order`.

        Parameters
        ----------
        halo_half, line_half : float
            Half the widths of the halo and of the line, mm.
        margin : float
            Added room for antialiasing, mm.
        out : (M, 2, 2) float64, optional
            Written with the halos and returned (an array of a previous picture,
            whose memory is then used again rather than fresh).

        Returns
        -------
        (M, 2, 2) float64
            mm; a halo shortened to nothing has both ends at its segment's midpoint
            (a flat-capped stroke of length 0 paints nothing).

        Raises
        ------
        ValueError
            When `out` is not a writable C-contiguous float64 array of shape (M, 2, 2).
        """
        h, w, m = float(halo_half), float(line_half), float(margin)
        seg, n = self.drawing.segments, self._length
        out = _out(out, seg.shape)
        if len(seg) == 0:
            return out
        pull = self._pulls(h, w, m)
        # block by block of `order`: each segment moved in by its pull-backs
        t = np.empty(min(BLOCK, len(seg)))
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            for lo, hi in _blocks(len(seg)):
                rows = self.order[lo:hi]
                s, p, nb = seg.take(rows, axis=0), pull.take(rows, axis=0), n.take(rows)
                o, t = out[lo:hi], t[:hi - lo]
                gone = p[:, 0] + p[:, 1] >= nb
                if gone.all():          # every halo here at its midpoint (most, at 1e6)
                    for c in (0, 1):
                        np.add(s[:, 0, c], s[:, 1, c], out=t)
                        t /= 2
                        o[:, 0, c] = t
                        o[:, 1, c] = t
                    continue
                d = s[:, 1] - s[:, 0]           # the unit direction of each segment
                d /= nb[:, None]
                d[nb == 0] = 0.0
                # coordinate by coordinate: numpy's loops over a last axis of 2 are slow
                for c in (0, 1):
                    np.multiply(d[:, c], p[:, 0], out=t)
                    np.add(s[:, 0, c], t, out=o[:, 0, c])
                    np.multiply(d[:, c], p[:, 1], out=t)
                    np.subtract(s[:, 1, c], t, out=o[:, 1, c])
                at = np.flatnonzero(gone)
                if len(at):
                    for c in (0, 1):
                        mid = (s[at, 0, c] + s[at, 1, c]) / 2
                        o[at, 0, c] = o[at, 1, c] = mid
        return out

    def lines(self, out: np.ndarray | None = None) -> np.ndarray:
        """The segments themselves, in `order`.

        Parameters
        ----------
        out : (M, 2, 2) float64, optional
            Written and returned, as in `segments`.

        Returns
        -------
        (M, 2, 2) float64
            mm.

        Raises
        ------
        ValueError
            When `out` is not a writable C-contiguous float64 array of shape (M, 2, 2).
        """
        seg = self.drawing.segments
        return np.take(seg, self.order, axis=0, out=_out(out, seg.shape))

    def _pulls(self, h: float, w: float, m: float) -> np.ndarray:
        """(M, 2) float32: how far each end's halo starts from it, or for a segment
        whose halo is shortened to nothing whatever its neighbours, the least its
        shared ends' can be (a + a or a + 0 >= its length, a = w + m in float32: the
        pull-backs found in full would be as large, and `segments` would put the
        halo at its midpoint all the same)."""
        ends = self._ends
        flat = np.zeros(2 * len(self.order), np.float32)
        pull = flat.reshape(-1, 2)
        if len(ends) == 0:
            return pull
        flat[ends] = np.float32(w + m)          # _pull_backs' floor, as it rounds it
        with np.errstate(invalid="ignore"):
            need = ~(pull[:, 0] + pull[:, 1] >= self._length)
        if not need.any():
            return pull
        want = np.repeat(need, 2)               # the ends of those segments
        full = self._all is not None
        if not full:
            if not self._pairs_apart():
                self._sort()                    # it will be sorted whichever is found
            sorted_ = self._sorted
            rows = np.flatnonzero(want.take(self._ends))    # the shared ones
            full = 2 * len(rows) >= len(self._ends)
        if full:
            for at, cot, reach in self._all_neighbours():
                for lo, hi in _blocks(len(at)):
                    flat[at[lo:hi]] = _pull_backs(cot[:, lo:hi], reach[:, lo:hi], h, w, m)
        else:
            if not sorted_:
                self._sort()                    # the same ends in another order
                rows = np.flatnonzero(want.take(self._ends))
            at = self._ends
            assert self._dir is not None
            kept = _kept_rows(self._dir[1])
            for lo, hi in _blocks(len(rows)):
                r = rows[lo:hi]
                cot, reach = _neighbours_of(r, *self._dir, kept)
                flat[at.take(r)] = _pull_backs(cot, reach, h, w, m)
        return pull

    def _sort(self) -> None:
        """The shared ends sorted by point and then by direction, once; _dir then
        holds `_by_direction`'s (a, count, pos, reach) of them until the neighbours
        of all are found."""
        if not self._sorted:
            self._ends, *rest = _by_direction(self.drawing.segments, self._length,
                                              self._ends, self._group, self._size)
            self._dir = (rest[0], rest[1], rest[2], rest[3])
            self._group = self._size = self._group[:0]
            self._sorted = True

    def _pairs_apart(self) -> bool:
        """Whether the neighbours of all, when found, find the points of two ends
        apart (not sorted yet, and half the shared ends or more are at such)."""
        return not self._sorted and 4 * int(np.count_nonzero(self._size == 2)) >= len(self._ends)

    def _all_neighbours(self) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Every shared end's neighbours, found once (and _dir let go), in parts
        (ends (S,), cot (r, S), reach (r, S) float32, as `_neighbours` gives them).

        Where half the shared ends or more are at points of two: those apart
        (`_pairs`: each end's one neighbour is the other, so they need no sort; at
        the bowl nearly every shared point), then the rest sorted by direction.
        Else, or after the direction sort (a few ends' neighbours were found
        first): all of them in _ends' order."""
        if self._all is None:
            if not self._pairs_apart():
                self._sort()        # few pairs (the grid's edge): all by direction
            if self._sorted:
                assert self._dir is not None
                self._all = [(self._ends, *_neighbours(*self._dir))]
            else:
                two = self._size == 2
                pairs = _pairs(self.drawing.segments, self._length, self._ends,
                               self._size, two)
                if two.all():
                    self._all = [pairs]
                else:
                    ends, group, size = _groups(self._ends, self._group, self._size, ~two)
                    ends, a, count, pos, reach = _by_direction(
                        self.drawing.segments, self._length, ends, group, size)
                    self._all = [pairs, (ends, *_neighbours(a, count, pos, reach))]
                    self._ends = np.concatenate([pairs[0], ends])
                self._group = self._size = self._group[:0]
                self._sorted = True
            self._dir = None
        return self._all


#: How many neighbours on each side, in order of direction, each shared end looks at.
NEIGHBOURS = 2


#: The steps progress counts: the depth order, the lengths, the ends grouped by
#: point, the shared points kept.
STEPS = 5


def _depth_order(mid: np.ndarray, seg: np.ndarray) -> np.ndarray:
    """(M,) int64: the segments by the key -mid (NaN last), farthest first; ties
    broken by a hash of the segment's canonical ends (the smaller point first; two
    different segments of one depth and one hash keep the Drawing's order): the order
    np.lexsort((hash, key)) gives, with the hashes found for the tied segments only.

    mid : (M,) float64 depths;  seg : (M, 2, 2) float64 the segments.

    One quicksort (several times quicker than a stable sort); the order it leaves
    among equal keys is then set by (hash, row)."""
    key = np.where(np.isnan(mid), np.inf, -mid)
    order = np.argsort(key)
    ks = key.take(order)
    del key
    same = ks[1:] == ks[:-1]
    del ks
    if not same.any():
        return order
    # the runs of equal keys, each sorted by hash, the Drawing's order within a hash
    tied = np.zeros(len(order), bool)
    tied[1:] = same
    tied[:-1] |= same
    at = np.flatnonzero(tied)
    run = np.cumsum(~same)[at - 1]              # the run each tied place is in
    run[at == 0] = 0
    rows = order.take(at)
    t = seg.take(rows, axis=0)
    flip = (t[:, 1, 0] < t[:, 0, 0]) | ((t[:, 1, 0] == t[:, 0, 0]) & (t[:, 1, 1] < t[:, 0, 1]))
    ends = np.where(flip[:, None, None], t[:, ::-1], t).reshape(-1, 4)
    order[at] = rows.take(np.lexsort((rows, _hash(ends), run)))
    return order


def _lengths(seg: np.ndarray) -> np.ndarray:
    """(M,) float64: the segments' lengths, hypot of seg[:, 1] - seg[:, 0]."""
    n = np.empty(len(seg))
    for lo, hi in _blocks(len(seg)):
        d = seg[lo:hi, 1] - seg[lo:hi, 0]
        np.hypot(d[:, 0], d[:, 1], out=n[lo:hi])
    return n


def _pull_backs(cot: np.ndarray, reach: np.ndarray, h: float, w: float,
                m: float) -> np.ndarray:
    """(S,) float32: how far each shared end's halo starts from it, for a halo of
    half-width h around a line of half-width w, with margin m (mm).

    cot, reach : (r, S) float32, the plan's neighbours of each end (-inf: none).
    Clear of each neighbour by the angle, but never past its far end (a short stub
    along a long segment must not take the long one's whole halo), and at least
    w + m.  Column by column, in place: the same float32 operations as over the
    whole array at once, with temporaries of one column."""
    a, b = w + m, h + w + m
    pull = np.full(cot.shape[1], 0.0, np.float32)
    each = np.empty(cot.shape[1], np.float32)
    far = np.empty(cot.shape[1], np.float32)
    with np.errstate(invalid="ignore", over="ignore"):
        for c, r in zip(cot, reach, strict=True):
            np.maximum(c, 0.0, out=each)
            each *= b
            each += a
            np.add(r, a, out=far)
            np.minimum(each, far, out=each)
            np.copyto(each, 0.0, where=c == -np.inf)
            np.maximum(pull, each, out=pull)
        np.maximum(pull, a, out=pull)
    return pull


def _max_rows(a: np.ndarray) -> np.ndarray:
    """(S,): the maximum over the rows of a (r, S)."""
    out = a[0].copy()
    for row in a[1:]:
        np.maximum(out, row, out=out)
    return out


def _out(out: np.ndarray | None, shape: tuple[int, ...]) -> np.ndarray:
    """`out` when it is a writable C-contiguous float64 array of this shape, a new array when
    it is None; ValueError otherwise."""
    if out is None:
        return np.empty(shape)
    if out.shape != shape or out.dtype != np.float64 or not out.flags.c_contiguous \
            or not out.flags.writeable:
        raise ValueError(f"out must be a writable C-contiguous float64 array of shape "
                         f"{shape}, got {out.dtype} {out.shape}")
    return out


def _index_type(m: int) -> type[np.signedinteger[Any]]:
    """The integer type that numbers the 2m ends of m segments."""
    return np.int32 if 2 * m < 2 ** 31 else np.int64


def _shared_ends(seg: np.ndarray, length: np.ndarray, clipped: np.ndarray,
                 progress: Progress = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The segment ends shared with another segment, grouped by picture point:
    (ends, group, size), ends (S,) (end e of segment i numbered 2i + e) point by
    point, group (G,) the number each shared point has among all points met (shared
    or not: the direction key of `_by_direction` holds it) and size (G,) how many
    ends it holds (two or more).

    seg : (M, 2, 2) the segments, length : (M,) their lengths; ends in `clipped`
    (M, 2) (moved by clipping, or cut where a piece of an edge goes behind a face)
    and ends of segments of length 0 share nothing."""
    m = len(seg)
    idx = _index_type(m)
    none = (np.zeros(0, idx), np.zeros(0, idx), np.zeros(0, idx))
    if m < 2:
        return none
    p = seg.reshape(-1, 2)                              # end e of segment i at 2i + e
    ok = ~clipped.reshape(-1)
    ok &= np.repeat(length > 0, 2)
    ok = np.flatnonzero(ok).astype(idx)
    if len(ok) < 2:
        return none
    ends, new = _by_point(p, ok)
    del ok
    report(progress, 3, STEPS)
    start = np.flatnonzero(new).astype(idx)
    del new
    size = np.diff(np.append(start, idx(len(ends))))
    group = np.arange(len(start), dtype=idx)
    many = size >= 2
    if not many.all():
        start, size, group = start[many], size[many], group[many]
        within = np.arange(int(size.sum()), dtype=idx)
        starts = np.cumsum(size, dtype=idx) - size      # the groups among those kept
        within -= np.repeat(starts, size)
        within += np.repeat(start, size)
        ends = ends.take(within)
    report(progress, 4, STEPS)
    return ends, group, size


def _by_direction(seg: np.ndarray, length: np.ndarray, ends: np.ndarray, group: np.ndarray,
                  size: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(ends, a, count, pos, reach): `_shared_ends`' ends sorted within each point by
    the direction away from the end along its segment, a (S,) float64 that direction
    (radians), count (S,) how many ends the point holds, pos (S,) the end's place
    among them, reach (S,) float32 its segment's length.

    The direction as a fraction of a turn below 1, plus the point's number: a stable
    sort of that sorts by both, and keeps two points apart where rounding makes
    their keys meet (two directions closer than the key can tell keep the order
    they had)."""
    m, n = len(seg), len(ends)
    idx = ends.dtype.type
    if n > m:       # most ends (the grid's): every end's direction, then theirs
        phi = np.empty(2 * m)   # the direction away from each end: d from end 0, -d from 1
        for lo, hi in _blocks(m):
            d = seg[lo:hi, 1] - seg[lo:hi, 0]
            np.arctan2(d[:, 1], d[:, 0], out=phi[2 * lo:2 * hi:2])
            np.arctan2(-d[:, 1], -d[:, 0], out=phi[2 * lo + 1:2 * hi:2])
        b = phi.take(ends)
        del phi
    else:           # a few (the bowl's points of three or more ends): theirs alone
        b = np.empty(n)
        for lo, hi in _blocks(n):
            e = ends[lo:hi]
            b[lo:hi] = _direction(seg, e >> 1, e & 1)
    turn = b + np.pi
    turn /= 2 * np.pi
    turn *= 1 - 2.0 ** -40
    turn += np.repeat(group, size)
    by = np.argsort(turn, kind="stable")
    del turn
    ends = ends.take(by)
    a = b.take(by)
    del b, by
    count = np.repeat(size, size)
    pos = np.arange(n, dtype=idx)
    pos -= np.repeat(np.cumsum(size, dtype=idx) - size, size)   # each end's place
    reach = np.empty(n, np.float32)                     # each end's segment's length
    for lo, hi in _blocks(n):
        reach[lo:hi] = length.take(ends[lo:hi] >> 1)
    return ends, a, count, pos, reach


def _kept_rows(count: np.ndarray, k: int = NEIGHBOURS) -> int:
    """How many of the 2k rows of neighbours to find: min(2k, c - 1), c the most ends
    at one point.  At a point of c ends the rows from c - 1 on are each an earlier
    row again (step s forward is step c - s back) or none (s >= c), and a pull-back
    takes the maximum over the rows: at the bowl's points of two ends one row of
    four is all there is, at the grid's of four, three."""
    return min(2 * k, int(np.max(count, initial=1)) - 1) if len(count) else 0


def _groups(ends: np.ndarray, group: np.ndarray, size: np.ndarray, keep: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`_shared_ends`' (ends, group, size) of the points `keep` (G,) bool only."""
    start = np.cumsum(size) - size
    size = size[keep]
    within = np.arange(int(size.sum()), dtype=ends.dtype)
    within -= np.repeat((np.cumsum(size) - size).astype(ends.dtype), size)
    within += np.repeat(start[keep].astype(ends.dtype), size)
    return ends.take(within), group[keep], size


def _pairs(seg: np.ndarray, length: np.ndarray, ends: np.ndarray, size: np.ndarray,
           two: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(ends (2P,), cot (1, 2P), reach (1, 2P) float32): the neighbours of the ends at
    the P points `two` (G,) bool of `_shared_ends`' (ends, size) that hold two ends:
    each end's one neighbour is the other (`_neighbours`' further rows there are the
    same one again or none, and a pull-back is their maximum), so the first ends of
    the pairs, then the second, with the pair's one cotangent, found as `_neighbours`
    finds it (the direction as `_by_direction`'s, |x - y| being |y - x|), and the
    other's segment's length."""
    first = (np.cumsum(size) - size)[two]
    p = len(first)
    e = np.empty(2 * p, ends.dtype)
    e[:p] = ends.take(first)
    e[p:] = ends.take(first + 1)
    cot = np.empty((1, 2 * p), np.float32)
    reach = np.empty((1, 2 * p), np.float32)
    for lo, hi in _blocks(p):
        e0, e1 = e[lo:hi], e[p + lo:p + hi]
        s0, s1 = e0 >> 1, e1 >> 1
        theta = _direction(seg, s0, e0 & 1)
        theta -= _direction(seg, s1, e1 & 1)
        np.abs(theta, out=theta)
        np.minimum(theta, 2 * np.pi - theta, out=theta)
        c = _cot(theta)
        cot[0, lo:hi] = c
        cot[0, p + lo:p + hi] = c
        reach[0, lo:hi] = length.take(s1)
        reach[0, p + lo:p + hi] = length.take(s0)
    return e, cot, reach


def _direction(seg: np.ndarray, rows: np.ndarray, end: np.ndarray) -> np.ndarray:
    """(n,) float64: the direction (radians) away from end `end` (n,) (0 or 1) along
    segment `rows` (n,), as `_by_direction` finds it (arctan2 of d from end 0, of -d
    from end 1)."""
    s = seg.take(rows, axis=0)
    d = s[:, 1] - s[:, 0]
    back = end.astype(bool)
    np.negative(d, out=d, where=back[:, None])
    return np.arctan2(d[:, 1], d[:, 0])


def _neighbours(a: np.ndarray, count: np.ndarray, pos: np.ndarray, reach_of: np.ndarray,
                k: int = NEIGHBOURS) -> tuple[np.ndarray, np.ndarray]:
    """(cot, reach), (r, S) float32 (r = _kept_rows(count)): for each shared end
    (`_by_direction`'s a, count, pos, reach_of), up to 2k other ends at its point, the
    k nearest in direction on either side: cot the cotangent of the angle to that
    neighbour (-inf where there is none) and reach that neighbour's segment's length
    (0 where none); the rows are step 1 forward, step 1 back, step 2 forward, ....

    The neighbour s places round is s places along (wrapping within its point), and
    the angle from an end to the one s places back is that end's own angle s places
    forward from there: each cotangent is found once, not twice.  Temporaries are
    reused, each array's memory is touched as little as it can be (at 1e6 segments
    fresh memory's page faults cost as much as the arithmetic)."""
    n = len(a)
    idx = pos.dtype.type
    kept = _kept_rows(count, k)
    cot = np.full((kept, n), -np.inf, dtype=np.float32)
    reach = np.full((kept, n), 0.0, dtype=np.float32)   # written now: see BLOCK
    for step in range(1, k + 1):
        row = 2 * (step - 1)
        if row >= kept:
            break
        # forward: the end `step` places round (wrapping within the group), for the
        # ends whose group has that many others (in a small group one may be met from
        # both sides: the pull-back takes a maximum, so twice is harmless)
        for lo, hi in _blocks(n):
            c_, q = count[lo:hi], pos[lo:hi]
            short = c_ <= step
            if short.all():         # none here (-inf and 0 they are already)
                continue
            i = np.arange(lo, hi, dtype=idx)
            ahead = i + step
            ahead -= c_ * (q >= c_ - step)
            np.copyto(ahead, i, where=short)
            theta = a.take(ahead)
            theta -= a[lo:hi]
            np.abs(theta, out=theta)
            np.minimum(theta, 2 * np.pi - theta, out=theta)
            cot[row, lo:hi] = _cot(theta)
            reach[row, lo:hi] = reach_of.take(ahead)
            if short.any():
                cot[row, lo:hi][short] = -np.inf
                reach[row, lo:hi][short] = 0.0
        if row + 1 >= kept:
            break
        # back: the angle to the end `step` places back is the one that end has
        # forward to this one
        for lo, hi in _blocks(n):
            c_, q = count[lo:hi], pos[lo:hi]
            short = c_ <= step
            if short.all():
                continue
            i = np.arange(lo, hi, dtype=idx)
            back = i - step
            back += c_ * (q < step)
            np.copyto(back, i, where=short)
            cot[row + 1, lo:hi] = cot[row].take(back)
            reach[row + 1, lo:hi] = reach_of.take(back)
            if short.any():
                cot[row + 1, lo:hi][short] = -np.inf
                reach[row + 1, lo:hi][short] = 0.0
    return cot, reach


def _neighbours_of(rows: np.ndarray, a: np.ndarray, count: np.ndarray, pos: np.ndarray,
                   reach_of: np.ndarray, kept: int, k: int = NEIGHBOURS
                   ) -> tuple[np.ndarray, np.ndarray]:
    """`_neighbours`' (cot, reach) columns of the ends `rows` (r,) only, (kept, r)
    (kept = _kept_rows(count)): each angle found from this end (|x - y| is |y - x|,
    so the same bits)."""
    c_, q = count.take(rows), pos.take(rows)
    cot = np.full((kept, len(rows)), -np.inf, dtype=np.float32)
    reach = np.full((kept, len(rows)), 0.0, dtype=np.float32)
    here = a.take(rows)
    for step in range(1, k + 1):
        short = c_ <= step
        if short.all():
            continue
        ahead = rows + step
        ahead -= c_ * (q >= c_ - step)
        back = rows - step
        back += c_ * (q < step)
        for row, other in ((2 * (step - 1), ahead), (2 * step - 1, back)):
            if row >= kept:
                break
            np.copyto(other, rows, where=short)
            theta = a.take(other)
            theta -= here
            np.abs(theta, out=theta)
            np.minimum(theta, 2 * np.pi - theta, out=theta)
            cot[row] = _cot(theta)
            reach[row] = reach_of.take(other)
            cot[row][short] = -np.inf
            reach[row][short] = 0.0
    return cot, reach


#: The elementwise steps go through the arrays in blocks of this many items: their
#: temporaries (64 KB of float64) stay in the cache and come from malloc's free
#: lists, where a temporary the size of a whole array at 1e6 segments is fresh memory
#: each time, its page faults costing about as much as the arithmetic on it.
BLOCK = 8192


def _blocks(n: int) -> Iterator[tuple[int, int]]:
    """(lo, hi) of the blocks of range(n)."""
    return ((lo, min(n, lo + BLOCK)) for lo in range(0, n, BLOCK))


def _cot(theta: np.ndarray) -> np.ndarray:
    """cos(theta) / sin(theta) for theta in [0, pi] (float64, in theta's place), inf
    where theta is 0."""
    s = np.maximum(theta, 1e-300)
    np.sin(s, out=s)
    zero = ~(theta > 0)
    np.cos(theta, out=theta)
    with np.errstate(divide="ignore", invalid="ignore"):
        theta /= s
    theta[zero] = np.inf
    return theta


def _by_point(p: np.ndarray, ok: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(ends, new): the ends `ok` (rows of p (2M, 2)) sorted so that ends at one point
    (bit for bit; -0.0 as 0.0) are together, and new (len(ok),) bool, True where a
    point's run begins.

    One sort of the 64-bit hash's top bits with the row beside them in its bottom
    bits (a plain sort, several times quicker than an argsort); if two points share
    those top bits (at 1e6 points, about one sort in ten), the points in the order
    np.lexsort((y, x)) of the ends would give (`_by_place`)."""
    n = len(ok)
    bits = max(1, int(n - 1).bit_length())
    low = np.uint64((1 << bits) - 1)
    h = np.empty(n, np.uint64)
    for lo, hi in _blocks(n):                       # block by block: see BLOCK
        rows = ok[lo:hi]
        k = _hash_columns(p[rows, 0], p[rows, 1])
        k &= ~low
        k |= np.arange(lo, hi, dtype=np.uint64)
        h[lo:hi] = k
    h.sort()
    ends = np.empty(n, ok.dtype)
    for lo, hi in _blocks(n):
        ends[lo:hi] = ok.take((h[lo:hi] & low).view(np.int64))
    h >>= np.uint64(bits)
    new = _runs(p, ends)
    clash = new[1:] & (h[1:] == h[:-1])            # two points, one key
    if clash.any():
        return _by_place(p, ends, h, clash)
    return ends, new


def _by_place(p: np.ndarray, ends: np.ndarray, key: np.ndarray,
              clash: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """_by_point's (ends, new) when two points share a key: the ends in the order of
    ends.take(np.lexsort((p[ends, 1], p[ends, 0]))) for ends sorted ascending, bit for
    bit, without that lexsort of every end (0.9 s at 2e6 ends).

    p (2M, 2) the points; ends (n,) sorted by (key, end); key (n,) each one's key;
    clash (n - 1,) where a point begins inside a run of one key.  The runs of a key
    that holds two points are sorted by (x, y, end), which makes every point's ends
    one run, in ascending order; then the points are put in order of (x, y): one
    quicksort by x, and a lexsort of the few points of one x by (y, end)."""
    ends = ends.copy()
    first = np.ones(len(ends), bool)
    first[1:] = key[1:] != key[:-1]
    run = np.cumsum(first) - 1
    bad = np.zeros(int(run[-1]) + 1, bool)
    bad[run[1:][clash]] = True
    sel = np.flatnonzero(bad[run])
    if 4 * len(sel) > len(ends):        # many keys shared (not a hash's): the lexsort
        ends = np.sort(ends)
        ends = ends.take(np.lexsort((p[ends, 1], p[ends, 0])))
        return ends, _runs(p, ends)
    sub = ends.take(sel)
    q = p.take(sub, axis=0)
    ends[sel] = sub.take(np.lexsort((sub, q[:, 1], q[:, 0], run.take(sel))))
    new = _runs(p, ends)
    start = np.flatnonzero(new)
    size = np.diff(np.append(start, len(ends)))
    lead = ends.take(start)                     # each point's first (smallest) end
    g = p.take(lead, axis=0)
    gx, gy = g[:, 0], g[:, 1]
    by = np.argsort(gx)
    sx = gx.take(by)
    nan = np.isnan(sx)
    eq = (sx[1:] == sx[:-1]) | (nan[1:] & nan[:-1])         # as a sort compares them
    if eq.any():
        tied = np.zeros(len(by), bool)
        tied[1:] = eq
        tied[:-1] |= eq
        at = np.flatnonzero(tied)
        same = np.cumsum(~eq)[at - 1]
        same[at == 0] = 0
        rows = by.take(at)
        by[at] = rows.take(np.lexsort((lead.take(rows), gy.take(rows), same)))
    size = size.take(by)
    within = np.arange(len(ends), dtype=ends.dtype)
    placed = np.cumsum(size) - size
    within -= np.repeat(placed, size).astype(ends.dtype)
    within += np.repeat(start.take(by), size).astype(ends.dtype)
    new = np.zeros(len(ends), bool)
    new[placed] = True
    return ends.take(within), new


def _runs(p: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """(n,) bool: True where the point p[ends] differs from the one before."""
    new = np.ones(len(ends), bool)
    for lo, hi in _blocks(len(ends)):
        q = p.take(ends[max(lo - 1, 0):hi], axis=0)     # with the point before the block
        x, y = q[:, 0], q[:, 1]
        out = new[max(lo, 1):hi]
        np.not_equal(x[1:], x[:-1], out=out)
        out |= y[1:] != y[:-1]
    return new


def _hash_columns(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """_hash of the rows (x, y), both (n,) float64, in x's and y's place."""
    x += 0.0                                            # -0.0 -> 0.0
    y += 0.0
    h, t = x.view(np.uint64), y.view(np.uint64)
    scratch = np.empty_like(h)
    h *= np.uint64(0x9E3779B97F4A7C15)
    _rotate(h, scratch)
    t *= np.uint64(0x9E3779B97F4A7C15 + 2)
    h ^= t
    _rotate(h, scratch)
    return h


def _rotate(h: np.ndarray, scratch: np.ndarray) -> None:
    """h = (h << 29) | (h >> 35), in place (scratch: an array like h, overwritten)."""
    np.right_shift(h, np.uint64(35), out=scratch)
    h <<= np.uint64(29)
    h |= scratch


def _hash(rows: np.ndarray) -> np.ndarray:
    """(n,) uint64 of float rows (n, k): equal rows, equal hashes (-0.0 as 0.0)."""
    bits = np.ascontiguousarray(rows + 0.0).view(np.uint64)      # + 0.0: -0.0 -> 0.0
    h = np.zeros(len(rows), np.uint64)
    with np.errstate(over="ignore"):
        for k in range(bits.shape[1]):
            h ^= bits[:, k] * np.uint64(0x9E3779B97F4A7C15 + 2 * k)
            h = (h << np.uint64(29)) | (h >> np.uint64(35))
    return h
