"""Double-double arithmetic on numpy float64 arrays, the same on every platform.

A value is a pair (hi, lo) of float64 arrays with hi = fl(hi + lo): about 106 bits.
Everything is built from error-free transformations in plain float64 (Knuth's
TwoSum, Dekker's TwoProduct with Veltkamp's splitting; Dekker 1971, and the "accurate"
addition of Hida, Li and Bailey's QD library), so it needs no extended type and gives
bit-identical results wherever numpy's float64 is IEEE binary64 with round to nearest.

Inputs should be finite (a non-finite one gives a non-finite result, never a hang:
`split` passes it through, `div` returns float64's quotient where that overflows).
Splitting multiplies by 2**27 + 1, so numbers above 2**995 are split in halves scaled
by 2**-28 (exactly), and products must stay below about 2**1020.  Errors are not
error-free where a term would be subnormal; the renderer scales scenes so that does
not happen for the numbers that matter.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

#: a double-double array: (hi, lo), float64 arrays of one shape
DD = tuple[np.ndarray, np.ndarray]

_SPLITTER = 134217729.0            # 2**27 + 1
_SPLIT_MAX = 2.0 ** 995
_DOWN, _UP = 2.0 ** -28, 2.0 ** 28


def two_sum(a: np.ndarray, b: np.ndarray) -> DD:
    """(s, e) with s = fl(a + b) and s + e = a + b exactly."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


def _fast_two_sum(a: np.ndarray, b: np.ndarray) -> DD:
    """two_sum for |a| >= |b| (or a == 0)."""
    s = a + b
    return s, b - (s - a)


def split(a: ArrayLike) -> DD:
    """(hi, lo) with hi + lo = a exactly and each of hi, lo fitting in 26 bits; a
    non-finite a gives (a, 0), so that it reaches the result rather than looping."""
    a = np.asarray(a, dtype=np.float64)
    finite = np.isfinite(a)
    if not finite.all():
        hi, lo = split(np.where(finite, a, 0.0))        # finite: splits in one pass
        return np.where(finite, hi, a), lo
    big = np.abs(a) > _SPLIT_MAX
    if big.any():
        # a * 2**-28 <= 2**996 is below the limit: one level of scaling is enough
        hi, lo = _split_finite(np.where(big, a * _DOWN, a))
        return np.where(big, hi * _UP, hi), np.where(big, lo * _UP, lo)
    return _split_finite(a)


def _split_finite(a: np.ndarray) -> DD:
    c = _SPLITTER * a
    hi = c - (c - a)
    return hi, a - hi


def two_prod(a: np.ndarray, b: np.ndarray) -> DD:
    """(p, e) with p = fl(a b) and p + e = a b exactly (barring underflow)."""
    p = a * b
    ah, al = split(a)
    bh, bl = split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


def from_float(a: ArrayLike) -> DD:
    a = np.asarray(a, dtype=np.float64)
    return a, np.zeros_like(a)


def neg(a: DD) -> DD:
    return -a[0], -a[1]


def add(a: DD, b: DD) -> DD:
    """a + b, with an error of about 2**-104 |a + b| even under cancellation."""
    s, e = two_sum(a[0], b[0])
    t, f = two_sum(a[1], b[1])
    e = e + t
    s, e = _fast_two_sum(s, e)
    e = e + f
    return _fast_two_sum(s, e)


def sub(a: DD, b: DD) -> DD:
    return add(a, neg(b))


def mul(a: DD, b: DD) -> DD:
    p, e = two_prod(a[0], b[0])
    e = e + (a[0] * b[1] + a[1] * b[0])
    return _fast_two_sum(p, e)


def mul_float(a: DD, f: np.ndarray) -> DD:
    """a times the float64 (array) f."""
    p, e = two_prod(a[0], f)
    e = e + a[1] * f
    return _fast_two_sum(p, e)


def div(a: DD, b: DD) -> DD:
    """a / b (b nonzero), by three rounds of long division.  Where the quotient
    overflows (or an input is not finite) the result is float64's a / b, with lo 0."""
    q1 = a[0] / b[0]
    done = ~np.isfinite(q1)
    if done.any():
        q = div((np.where(done, 0.0, a[0]), np.where(done, 0.0, a[1])),
                (np.where(done, 1.0, b[0]), np.where(done, 0.0, b[1])))
        return np.where(done, q1, q[0]), np.where(done, 0.0, q[1])
    r = sub(a, mul_float(b, q1))
    q2 = r[0] / b[0]
    r = sub(r, mul_float(b, q2))
    q3 = r[0] / b[0]
    q1, q2 = _fast_two_sum(q1, q2)
    return add((q1, q2), from_float(q3))


def greater(a: DD, b: DD) -> np.ndarray:
    """a > b, elementwise (both normalized)."""
    return (a[0] > b[0]) | ((a[0] == b[0]) & (a[1] > b[1]))


def where(cond: np.ndarray, a: DD, b: DD) -> DD:
    return np.where(cond, a[0], b[0]), np.where(cond, a[1], b[1])


def take(a: DD, rows: np.ndarray) -> DD:
    return a[0].take(rows), a[1].take(rows)
