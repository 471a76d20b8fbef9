"""How far the strings run: distances from the eye (at the origin) of what a Drawing
shows (Exercise 3.1's "drawing-with-distances").

A dot's depth is its vertex's distance; a segment's two depths are those of its two
drawn ends, which clipping may have moved along the edge; its midpoint depth is that
of the 3D point halfway between those ends (the haloed lines' sort key).  In float
precisions they are computed in float64 from the model's own coordinates, with
hypot (no overflow for coordinates up to 1e300, no underflow for tiny ones); in exact
precision they are the correctly rounded square roots of the exact squared distances.
"""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence
from fractions import Fraction

import numpy as np

#: the clipped ends recomputed in double-double: (segments (r,), end (r,), points (r, 3))
Refined = tuple[np.ndarray, np.ndarray, np.ndarray]


def norms(p: np.ndarray) -> np.ndarray:
    """(n,) float64 Euclidean lengths of p : (n, 3), without overflow or underflow."""
    p = np.asarray(p, dtype=np.float64)
    # sqrt(x^2 + y^2 + z^2) is three times faster than two hypots, and right wherever
    # the squares neither overflow nor underflow; hypot redoes the rest
    with np.errstate(over="ignore", under="ignore"):
        n = np.sqrt(np.einsum("ij,ij->i", p, p))
    bad = np.flatnonzero(~(n >= 1e-140) | (n > 1e140))
    if bad.size:
        q = p[bad]
        n[bad] = np.hypot(np.hypot(q[:, 0], q[:, 1]), q[:, 2])
    return n


class FloatDepths:
    """The depths of a float render, computed when first asked for (`Drawing`'s
    `depths`): called, all three as `float_depths` gives them; `midpoints()`, the
    midpoint depths alone (all a haloed drawing's order needs: at 1e6 segments a
    third of the work).  `args` are float_depths' arguments."""

    def __init__(self, vertices: np.ndarray, edges: np.ndarray, dot_vertices: np.ndarray,
                 segment_edges: np.ndarray, rows: np.ndarray, t: np.ndarray, flip: np.ndarray,
                 refined: Refined) -> None:
        self.args = (vertices, edges, dot_vertices, segment_edges, rows, t, flip, refined)

    def __call__(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return float_depths(*self.args)

    def midpoints(self) -> np.ndarray:
        """(M,) float64: float_depths(*args)[2], bit for bit, without the rest."""
        return _float_depths(*self.args, ends=False)[2]


def float_depths(vertices: np.ndarray, edges: np.ndarray, dot_vertices: np.ndarray,
                 segment_edges: np.ndarray, rows: np.ndarray, t: np.ndarray, flip: np.ndarray,
                 refined: Refined) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(dot depths (K,), segment depths (M, 2), midpoint depths (M,)), float64.

    vertices : (n, 3), edges : (m, 2) the rendered model's; dot_vertices (K,) and
    segment_edges (M,) the Drawing's; rows (c,) the segments whose ends clipping
    moved, with t (c, 2) where each end lies along its edge, measured from the vertex
    nearer to it: its own (the edge's first vertex for t[:, 0], the second for
    t[:, 1]) where flip (c, 2) is False, the other where it is True (0 and False
    where the end did not move); refined = (segments (r,), end (r,), points (r, 3)),
    the clipped ends whose picture positions were recomputed in double-double, and
    the 3D points they were computed at.

    Block by block (the same numbers as over the whole arrays at once: every step is
    row by row), so that at 1e6 segments the temporaries are a block's, not a
    hundred megabytes of fresh memory; the segments clipping moved are then done
    again with their moved ends.
    """
    dot, seg, mid = _float_depths(vertices, edges, dot_vertices, segment_edges, rows, t, flip,
                                  refined)
    assert dot is not None and seg is not None      # with ends: all three
    return dot, seg, mid


def _float_depths(vertices: np.ndarray, edges: np.ndarray, dot_vertices: np.ndarray,
                  segment_edges: np.ndarray, rows: np.ndarray, t: np.ndarray, flip: np.ndarray,
                  refined: Refined, *, ends: bool = True
                  ) -> tuple[np.ndarray | None, np.ndarray | None, np.ndarray]:
    """float_depths; with ends False, (None, None, midpoint depths) only."""
    vertices = np.asarray(vertices, dtype=np.float64)
    dot = seg = None
    if ends:
        dot = np.empty(len(dot_vertices))
        for lo, hi in _blocks(len(dot_vertices)):
            dot[lo:hi] = norms(vertices.take(dot_vertices[lo:hi], axis=0))
    m = len(segment_edges)
    seg, mid = (np.empty((m, 2)) if ends else None), np.empty(m)
    for lo, hi in _blocks(m):
        pair = edges.take(segment_edges[lo:hi], axis=0)
        _segment_depths(vertices.take(pair[:, 0], axis=0), vertices.take(pair[:, 1], axis=0),
                        None if seg is None else seg[lo:hi], mid[lo:hi])
    s_ref, end, points = refined
    fix = np.union1d(np.asarray(rows, np.int64), np.asarray(s_ref, np.int64))
    if len(fix):
        pair = edges.take(segment_edges.take(fix), axis=0)
        a = vertices.take(pair[:, 0], axis=0)
        b = vertices.take(pair[:, 1], axis=0)
        if len(rows):
            at = np.searchsorted(fix, rows)
            t = np.asarray(t, dtype=np.float64)
            ar, br = a[at], b[at]
            # each end from the vertex it was interpolated from, so an end that did not
            # move is that vertex exactly
            for k, (own, other) in enumerate(((ar, br), (br, ar))):
                f = flip[:, k:k + 1]
                base = np.where(f, other, own)
                q = base + t[:, k:k + 1] * (np.where(f, own, other) - base)
                (a if k == 0 else b)[at] = q
        if len(s_ref):
            a[np.searchsorted(fix, s_ref[end == 0])] = points[end == 0]
            b[np.searchsorted(fix, s_ref[end == 1])] = points[end == 1]
        fs, fm = (np.empty((len(fix), 2)) if ends else None), np.empty(len(fix))
        _segment_depths(a, b, fs, fm)
        if seg is not None:
            seg[fix] = fs
        mid[fix] = fm
    return dot, seg, mid


def _segment_depths(a: np.ndarray, b: np.ndarray, seg: np.ndarray | None,
                    mid: np.ndarray) -> None:
    """seg (k, 2) = |a|, |b| (unless seg is None) and mid (k,) = |(a + b) / 2|, a and b
    (k, 3) float64 (a is overwritten)."""
    if seg is not None:
        seg[:, 0] = norms(a)
        seg[:, 1] = norms(b)
    # coordinates are at most 1e300, so the sum cannot overflow
    a += b
    a *= 0.5
    mid[:] = norms(a)


#: The rows of a block of float_depths (its temporaries stay small: see halo.BLOCK).
BLOCK = 8192


def _blocks(n: int) -> Iterator[tuple[int, int]]:
    """(lo, hi) of the blocks of range(n)."""
    return ((lo, min(n, lo + BLOCK)) for lo in range(0, n, BLOCK))


def exact_distance(p: Sequence[Fraction | int]) -> float:
    """The correctly rounded float64 of |p|, p three Fractions (or ints)."""
    return sqrt_fraction(sum((Fraction(c) ** 2 for c in p), Fraction(0)))


def float_point_distance(p: Sequence[float], q: Sequence[float] | None = None) -> float:
    """The correctly rounded float64 of |p| (or of |(p + q) / 2|, the midpoint), p and q
    three floats each: in integers, since a float is n / 2**k exactly (Fraction would
    spend most of its time on gcds the powers of two make needless)."""
    coords = []
    for k in range(3):
        n, d = float(p[k]).as_integer_ratio()
        e = d.bit_length() - 1
        if q is not None:
            n2, d2 = float(q[k]).as_integer_ratio()
            e2 = d2.bit_length() - 1
            top = max(e, e2)
            n, e = (n << (top - e)) + (n2 << (top - e2)), top + 1      # (p + q) / 2
        coords.append((n, e))
    top = max(e for _, e in coords)
    total = sum((n << (top - e)) ** 2 for n, e in coords)
    return sqrt_ratio(total, 1 << (2 * top))


def sqrt_fraction(q: Fraction) -> float:
    """The float64 nearest to sqrt(q) (ties to even), q >= 0 rational.

    With r = floor(sqrt(q) 2**k) holding at least 60 bits, sqrt(q) lies in
    [r, r + 1) 2**-k, an interval no rounding boundary of float64 (a midpoint between
    neighbours, 54 bits) falls strictly inside; (2r + 1) 2**-(k+1) stands for an
    inexact root there, and Python's int / int division rounds it correctly."""
    q = Fraction(q)
    return sqrt_ratio(q.numerator, q.denominator)


def sqrt_ratio(n: int, d: int) -> float:
    """sqrt_fraction of n / d, d > 0, without making a Fraction of it."""
    if n < 0:
        raise ValueError("the square root of a negative number")
    if n == 0:
        return 0.0
    # sqrt(q) is about 2**((bits(n) - bits(d)) / 2): aim r at 64 bits or more
    k = max(0, 64 - (n.bit_length() - d.bit_length()) // 2)
    num = n << (2 * k)
    r = math.isqrt(num // d)
    if r * r * d == num:
        return r / (1 << k)
    return (2 * r + 1) / (1 << (k + 1))
