"""Clipping against the view volume in 3D, before any division (Blinn and Newell 1978).

Every plane of the volume is written as a signed distance that is >= 0 inside:

    near   z - near            left    x - xmin*z       bottom  y - ymin*z
    far    far - z             right   xmax*z - x       top     ymax*z - y

A point's outcode has bit p set when it is outside plane p.  An edge whose ends are
both inside is drawn as it is; one whose ends are both outside the same plane is
dropped; the rest are clipped as in Mesa's do_clip_line: a parameter only for planes
where the two ends' signs differ, each new end interpolated from its own original end
-- or from the other, where it lies within FLIP_BELOW of it: a piece that is a tiny
fraction of a huge edge is decided and placed from the vertex nearer to it, so its
error follows the piece, not the edge.
A clipped end whose float64 error could pass REFINE_ABOVE of the picture (near the
eye, where 1/z magnifies it, or on an edge nearly in its plane, where the parameter is
ill-conditioned) is computed again from the original coordinates in double-double
(ddouble.py): the same bits on every platform, with no extended type.

Points are held as three (n,) coordinate arrays (x, y, z), and the distances of each
point to each plane are computed once and shared by the outcodes and the clipping.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import partial

import numpy as np

from . import ddouble as dd
from .view import View

NEAR, LEFT, RIGHT, BOTTOM, TOP, FAR = range(6)

#: the largest magnitude (of a coordinate times the window's extent) that the
#: clipping arithmetic may meet; past it render() rescales the scene by a power of two.
#: float64's leaves room for the double-double refinement's splitting (2**995).
LIMIT = {"float64": 2.0 ** 990, "float32": 2.0 ** 100}

#: A clipped end that lies closer than this (as a fraction of its edge) to the edge's
#: other vertex is interpolated from that vertex: its error then follows the distance
#: from there, so a tiny visible piece of a huge edge keeps its precision.  (From its
#: own vertex, t is off by up to 2**-53 of the edge's length.)
FLIP_BELOW = 2.0 ** -8

#: Where t0 + t1 (an edge's two clip parameters, each from its own end) lies within this
#: of 1, the piece's visibility is decided again from its ends measured from the same,
#: nearer vertex: the sum is off by up to a few units of the type's last place (times
#: the clip's conditioning), 2**-53 in float64, 2**-24 in float32.
UNSURE_WITHIN = {np.dtype(np.float64): 2.0 ** -20, np.dtype(np.float32): 2.0 ** -8}

#: A clipped end is computed again in double-double where the estimated error of its
#: float64 picture position (as a fraction of the picture) could pass this.
REFINE_ABOVE = 1e-13

#: classify(), clip() and render()'s projection work through the points and the edges
#: in blocks of this many, so that their passes run in cache (each point and each edge
#: is decided on its own: any block size gives the same bits)
CHUNK = 2 ** 17

# per outcode: the plane of its lowest set bit, and whether it has more than one
_LOWEST_PLANE = np.array([(c & -c).bit_length() - 1 if c else 0 for c in range(256)],
                         dtype=np.int64)
_MANY_PLANES = np.array([bin(c).count("1") > 1 for c in range(256)])

#: Frame.clip's result: (visible, ends, clipped, t, flip, (rows, end, points))
Clipped = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                tuple[np.ndarray, np.ndarray, np.ndarray]]


def _later(t: np.ndarray, t_was: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(later, close): whether parameters t lie later along their edges than t_was,
    and the rows where the two are close and past the middle, where t has lost the
    digits that tell them apart (to be compared as 1 - t = -db / (da - db))."""
    later = t > t_was
    diff = t - t_was
    np.abs(diff, out=diff)
    close = np.flatnonzero(diff < 2.0 ** -20)
    if close.size:
        close = close[t.take(close) > 0.5]
    return later, close


def _rest(flat: np.ndarray, n: int, plane: np.ndarray, other: np.ndarray,
          gap: np.ndarray) -> np.ndarray:
    """1 - t = -d_other / gap for ends clipped at `plane` (int8 (k,), -1 where the end
    did not move: 1 there), `other` the indices of their edges' other ends: the
    parameter from the other vertex, read afresh from the distances (flat, n points a
    plane)."""
    p = plane.astype(np.int64)
    moved = p >= 0
    d = flat.take(np.where(moved, p, 0) * n + other)
    return np.where(moved, -(d / np.where(moved, gap, -1)), 1).astype(gap.dtype)


def _visible(flat: np.ndarray, n: int, ea: np.ndarray, eb: np.ndarray, t0: np.ndarray,
             p0: np.ndarray, g0: np.ndarray, t1: np.ndarray, p1: np.ndarray, g1: np.ndarray,
             either: int | None) -> np.ndarray:
    """(m,) bool: whether the piece of each edge a -> b (indices ea, eb into the
    points, whose distances to the planes are flat, n points a plane) inside the
    volume has positive length, from _entering's t, plane and gap of each end (t0,
    p0, g0 for a's end, t1, p1, g1 for b's).

    The piece runs from t0 to 1 - t1 along the edge.  t0 + t1 < 1 decides it wherever
    the sum is clearly apart from 1; near 1, where the piece may be a tiny fraction
    of its edge, its two ends are compared as measured from the vertex nearer to
    them, with 1 - t computed as such (-d_other / gap), so that the piece keeps its
    own relative precision: t0 < 1 - t1 from a, or t1 < 1 - t0 from b once
    t0 >= 1/2.  either (None, or 0 or 1) says that only that end was clipped."""
    unsure = UNSURE_WITHIN[t0.dtype]
    if either is None:
        total = t0 + t1
        visible = total < 1
        total -= 1
        np.abs(total, out=total)
        close = np.flatnonzero(total < unsure)
    else:                                     # the other t is 0: no sum, t <= 1
        total = t1 if either else t0
        visible = total < 1
        close = np.flatnonzero(total > 1 - unsure)
    if close.size:
        a, b = ea.take(close), eb.take(close)
        q0, q1 = t0.take(close), t1.take(close)
        rest0 = _rest(flat, n, p0.take(close), b, g0.take(close))
        rest1 = _rest(flat, n, p1.take(close), a, g1.take(close))
        visible[close] = np.where(q0 >= 0.5, q1 < rest0, q0 < rest1)
    return visible


def _scaled(value: float, k: int) -> float:
    """value * 2**k as a Python float, inf where that overflows."""
    if value == 0 or math.frexp(value)[1] + k <= 1024:
        return math.ldexp(value, k)
    return math.inf


class Frame:
    """The view's numbers in one floating type, after the scene has been rescaled by
    a power of two (which changes no projection) so that no distance can overflow."""

    def __init__(self, view: View, dtype: type[np.floating], exponent: int) -> None:
        t = np.dtype(dtype).type
        self.dtype = np.dtype(dtype)
        self.exponent = exponent
        self.xmin, self.xmax = t(view.xmin), t(view.xmax)
        self.ymin, self.ymax = t(view.ymin), t(view.ymax)
        info = np.finfo(self.dtype)
        limit = LIMIT["float32" if self.dtype == np.float32 else "float64"]
        near = _scaled(view.near, exponent)
        # a near plane beyond every coordinate leaves nothing in view; one below the
        # type's smallest number must still stay in front of the eye
        self.near = t(math.inf) if near > limit else max(t(near), t(info.smallest_subnormal))
        far = None if view.far is None else _scaled(view.far, exponent)
        # a far plane beyond every coordinate cuts nothing
        self.far = None if far is None or far >= limit else max(t(far), self.near)
        self.width = self.xmax - self.xmin
        self.height = self.ymax - self.ymin
        self.nplanes = 5 if self.far is None else 6
        # how far from the axis the window reaches: x/z and y/z of a point in view
        self.reach = max(abs(float(self.xmin)), abs(float(self.xmax)),
                         abs(float(self.ymin)), abs(float(self.ymax)))

    def distances(self, x: np.ndarray, y: np.ndarray, z: np.ndarray) -> np.ndarray:
        """(planes, n): signed distances of points (x, y, z : (n,)) to each plane."""
        d = np.empty((self.nplanes, len(x)), dtype=self.dtype)
        self._distances_into(d, x, y, z)
        return d

    def classify(self, x: np.ndarray, y: np.ndarray,
                 z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(distances, outcodes) of points x, y, z : (n,), as distances() and outcodes()
        give them.

        Returns
        -------
        dist : (planes, n) of self.dtype
        code : (n,) uint8
        """
        n = len(x)
        dist = np.empty((self.nplanes, n), dtype=self.dtype)
        code = np.empty(n, dtype=np.uint8)
        # a block at a time, so that the outcodes read the distances from cache
        for s in range(0, n, CHUNK):
            d = dist[:, s:s + CHUNK]
            self._distances_into(d, x[s:s + CHUNK], y[s:s + CHUNK], z[s:s + CHUNK])
            code[s:s + CHUNK] = self.outcodes(d)
        return dist, code

    def _distances_into(self, d: np.ndarray, x: np.ndarray, y: np.ndarray,
                        z: np.ndarray) -> None:
        """distances() written into d : (planes, n)."""
        # written into place: this runs over every point of every render
        np.subtract(z, self.near, out=d[NEAR])
        np.subtract(x, np.multiply(self.xmin, z, out=d[LEFT]), out=d[LEFT])
        np.subtract(np.multiply(self.xmax, z, out=d[RIGHT]), x, out=d[RIGHT])
        np.subtract(y, np.multiply(self.ymin, z, out=d[BOTTOM]), out=d[BOTTOM])
        np.subtract(np.multiply(self.ymax, z, out=d[TOP]), y, out=d[TOP])
        if self.far is not None:
            np.subtract(self.far, z, out=d[FAR])

    @staticmethod
    def outcodes(dist: np.ndarray) -> np.ndarray:
        """(n,) uint8: bit p set when the point is outside plane p."""
        code = (dist[0] < 0).view(np.uint8).copy()
        for p in range(1, len(dist)):
            code |= (dist[p] < 0).view(np.uint8) << np.uint8(p)
        return code

    def normalize(self, xp: np.ndarray, yp: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Listing 3.5 without the scale: picture fractions in [0, 1] from x/z, y/z."""
        # xp, yp are fresh temporaries of ours: work in place
        np.clip(xp, self.xmin, self.xmax, out=xp)        # one pass, not two
        np.clip(yp, self.ymin, self.ymax, out=yp)
        xp -= self.xmin
        xp /= self.width
        np.subtract(1, xp, out=xp)
        yp -= self.ymin
        yp /= self.height
        return xp, yp

    def project(self, x: np.ndarray, y: np.ndarray, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Picture fractions (u, v) of points inside the volume (so z >= near > 0)."""
        return self.normalize(x / z, y / z)

    def clip(self, x: np.ndarray, y: np.ndarray, z: np.ndarray, dist: np.ndarray,
             pv: np.ndarray, ea: np.ndarray, eb: np.ndarray, ca: np.ndarray,
             cb: np.ndarray, scale: float) -> Clipped:
        """Clip edges ea[i] -> eb[i] (indices into the points x, y, z : (n,), whose
        plane distances are `dist` and whose picture positions, where inside, are
        pv : (n, 2) mm) with outcodes ca, cb : (m,) not both 0 and sharing no bit:
        where one end is outside a plane the other is inside it, so no parameter is 0/0.

        Returns (visible : (m,) bool, ends : (k, 2, 2) mm, clipped : (k, 2) bool,
        t : (k, 2), flip : (k, 2) bool, refined) for the k visible edges; ends[:, 0]
        lies toward ea.  Each clipped end is the point at t along the edge from the
        vertex it was interpolated from: its own (ea for end 0, eb for end 1) where
        flip is False, the other (within FLIP_BELOW of it) where flip is True (0 and
        False where the end did not move).
        refined = (rows (r,), end (r,), points (r, 3)): the ends recomputed in
        double-double, as 3D points in the scene's units (before its rescaling).
        What the depths of the clipped ends are computed from.
        """
        m = len(ea)
        if m <= CHUNK:
            return self._clip_block(x, y, z, dist, pv, ea, eb, ca, cb, scale)
        # every edge is clipped on its own: blocks keep the temporaries in cache
        parts = [self._clip_block(x, y, z, dist, pv, ea[s:s + CHUNK], eb[s:s + CHUNK],
                                  ca[s:s + CHUNK], cb[s:s + CHUNK], scale)
                 for s in range(0, m, CHUNK)]
        before = np.cumsum([0] + [len(p[1]) for p in parts[:-1]])
        refined = (np.concatenate([p[5][0] + k for p, k in zip(parts, before, strict=True)]),
                   np.concatenate([p[5][1] for p in parts]),
                   np.concatenate([p[5][2] for p in parts]))
        cat = [np.concatenate([p[j] for p in parts]) for j in range(5)]
        return cat[0], cat[1], cat[2], cat[3], cat[4], refined

    def _clip_block(self, x: np.ndarray, y: np.ndarray, z: np.ndarray, dist: np.ndarray,
                    pv: np.ndarray, ea: np.ndarray, eb: np.ndarray, ca: np.ndarray,
                    cb: np.ndarray, scale: float) -> Clipped:
        """clip() of one block of edges."""
        t0, p0, g0 = self._entering(dist, ea, eb, ca)
        t1, p1, g1 = self._entering(dist, eb, ea, cb)
        either = 1 if not ca.any() else 0 if not cb.any() else None
        visible = _visible(dist.reshape(-1), dist.shape[1], ea, eb, t0, p0, g0, t1, p1, g1,
                           either)
        if not visible.all():
            ea, eb = ea[visible], eb[visible]
            t0, t1 = t0[visible], t1[visible]
            p0, p1, g0, g1 = p0[visible], p1[visible], g0[visible], g1[visible]
            ca, cb = ca[visible], cb[visible]
        k_ = len(ea)
        ends = np.empty((k_, 2, 2), dtype=np.float64)
        par = np.zeros((k_, 2), dtype=self.dtype)
        flip = np.zeros((k_, 2), dtype=bool)
        fixed = []
        sel: slice | np.ndarray
        pick: Callable[[np.ndarray], np.ndarray]
        for k, (a, b, t, p, g, code) in enumerate(((ea, eb, t0, p0, g0, ca),
                                                   (eb, ea, t1, p1, g1, cb))):
            moved = p >= 0
            rows = np.flatnonzero(moved)
            if len(rows) == 0:
                ends[:, k] = pv.take(a, axis=0)
                continue
            if len(rows) == len(a):               # every end moved: no gathers
                sel, pick = slice(None), (lambda arr: arr)
            else:                                 # unmoved ends come from pv
                still = np.flatnonzero(~moved)
                ends[still, k] = pv.take(a.take(still), axis=0)
                sel, pick = rows, partial(np.take, indices=rows)
            u, v, tk, turn, fx = self._clipped_end(x, y, z, dist, pick(a), pick(b), pick(t),
                                                   pick(p), pick(g), pick(code))
            par[sel, k] = tk
            if len(turn):
                flip[turn if isinstance(sel, slice) else rows.take(turn), k] = True
            if len(fx[0]):
                fixed.append((fx[0] if isinstance(sel, slice) else rows.take(fx[0]),
                              np.full(len(fx[0]), k, np.int8), fx[1]))
            if isinstance(sel, slice):            # straight into place
                np.multiply(u, scale, out=ends[:, k, 0], dtype=np.float64)
                np.multiply(v, scale, out=ends[:, k, 1], dtype=np.float64)
            else:
                ends[sel, k, 0] = np.multiply(u, scale, dtype=np.float64)
                ends[sel, k, 1] = np.multiply(v, scale, dtype=np.float64)
        refined: tuple[np.ndarray, np.ndarray, np.ndarray]
        if fixed:
            f_rows, f_end, f_points = (np.concatenate(col) for col in zip(*fixed, strict=True))
            refined = (f_rows, f_end, f_points)
        else:
            refined = (np.zeros(0, np.int64), np.zeros(0, np.int8), np.zeros((0, 3)))
        return (visible, ends, np.stack([p0 >= 0, p1 >= 0], axis=1), par, flip, refined)

    def _entering(self, dist: np.ndarray, ea: np.ndarray, eb: np.ndarray, code: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """For each edge a -> b, the largest parameter t (from a) at which it enters a
        plane that a is outside of, that plane (-1 where a is inside all), and
        da - db < 0, the ends' distances to it apart, negated (-1 where a is inside
        all): the clip's conditioning, for _clipped_end.  Where two planes' t are
        close and past the middle, the latest is told by 1 - t = -db / (da - db),
        which keeps the digits t has lost."""
        rows = np.flatnonzero(code)
        if rows.size < len(code):             # some ends are inside every plane
            t = np.zeros(len(ea), dtype=self.dtype)
            plane = np.full(len(ea), -1, dtype=np.int8)
            gap = np.full(len(ea), -1.0, dtype=self.dtype)
            if rows.size == 0:
                return t, plane, gap
        n = dist.shape[1]
        flat = dist.reshape(-1)
        if rows.size == len(code):            # every end is outside: no gathers
            ra, rb, c = ea, eb, code
        else:
            ra, rb, c = ea.take(rows), eb.take(rows), code.take(rows)
        # most ends are outside one plane only: read its two distances directly
        p = _LOWEST_PLANE.take(c)
        ia = p * n
        ib = ia + rb
        ia += ra
        da = flat.take(ia)
        gp = np.subtract(da, flat.take(ib))   # da < 0 <= db: da - db < 0, kept as is
        tp = np.divide(da, gp, out=da)        # in [0, 1], never 0/0
        # the few outside several planes (near a corner of the volume) take the latest
        many = np.flatnonzero(_MANY_PLANES.take(c))
        if many.size:
            cm, ma, mb = c.take(many), ra.take(many), rb.take(many)
            cm &= cm - np.uint8(1)            # the lowest plane is done already
            for q in range(1, self.nplanes):
                k = np.flatnonzero((cm >> q) & 1)
                if k.size == 0:
                    continue
                dq = dist[q]
                qa = dq.take(ma.take(k))
                qb = dq.take(mb.take(k))
                gq = qa - qb
                tq = qa / gq
                mk = many.take(k)
                later, close = _later(tq, tp.take(mk))
                if close.size:                # told apart by 1 - t, from b
                    r = mk.take(close)
                    was = flat.take(p.take(r).astype(np.int64) * n + rb.take(r)) / gp.take(r)
                    later[close] = qb.take(close) / gq.take(close) > was
                k = mk[later]
                tp[k] = tq[later]
                gp[k] = gq[later]
                p[k] = q
        if rows.size == len(code):
            return tp, p.astype(np.int8), gp
        t[rows] = tp
        plane[rows] = p
        gap[rows] = gp
        return t, plane, gap

    def _clipped_end(self, x: np.ndarray, y: np.ndarray, z: np.ndarray, dist: np.ndarray,
                     ea: np.ndarray, eb: np.ndarray, t: np.ndarray, plane: np.ndarray,
                     gap: np.ndarray, code: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                tuple[np.ndarray, np.ndarray]]:
        """(u, v, s, turn, refined) for the point where edge a -> b (indices ea, eb :
        (k,) into the points, whose distances to the planes are `dist`) enters
        `plane`: at t from a, with `gap` = da - db < 0 (as _entering gives them) and a
        outside the planes of `code`.  The point is interpolated from a at s = t, or, where it lies
        within FLIP_BELOW of b along the edge (the rows `turn`), from b at
        s = 1 - t = -db / gap: its error then follows its distance from the vertex it
        is measured from, not the edge's length.  (u, v) are its picture fractions.
        Where the float64 result could be off by more than REFINE_ABOVE of the
        picture, the point is computed again in double-double; refined = (rows, points
        (r, 3)) are those, in the scene's units."""
        turn = np.flatnonzero(t > 1 - FLIP_BELOW)
        s = t
        if turn.size:                         # few, as a rule: swap them in place
            own_end, other_end = ea.take(turn), eb.take(turn)
            s = t.copy()
            s[turn] = _rest(dist.reshape(-1), dist.shape[1], plane.take(turn), other_end,
                            gap.take(turn))
            ea, eb = ea.copy(), eb.copy()
            ea[turn], eb[turn] = other_end, own_end
        a = [c.take(ea) for c in (x, y, z)]
        b = [c.take(eb) for c in (x, y, z)]
        xp, yp, qz, span = self._interpolate(a, b, s, plane)
        rows = np.zeros(0, np.int64)
        points = np.zeros((0, 3))
        if self.dtype == np.float64:
            # a cheap bound for every end, the tighter one for the few it flags
            rows = np.flatnonzero(self._error_bound(gap, qz, span) > REFINE_ABOVE)
            if rows.size:
                sub_a, sub_b = ([c.take(rows) for c in q] for q in (a, b))
                est = self._error_estimate(sub_a, sub_b, s.take(rows), plane.take(rows),
                                           gap.take(rows), qz.take(rows), span.take(rows))
                rows = rows[est > REFINE_ABOVE]
            if rows.size:
                fr = np.isin(rows, turn)            # the ends measured from b
                ar = [c.take(rows) for c in a]
                br = [c.take(rows) for c in b]
                own = [np.where(fr, cb, ca) for ca, cb in zip(ar, br, strict=True)]
                other = [np.where(fr, ca, cb) for ca, cb in zip(ar, br, strict=True)]
                fx, fy, points = self._refine(own, other, code.take(rows))
                xp[rows], yp[rows] = fx, fy
                points = np.ldexp(points, -self.exponent) if self.exponent else points
        u, v = self.normalize(xp, yp)
        return u, v, s, turn, (rows, points)

    def _error_estimate(self, a: list[np.ndarray], b: list[np.ndarray], s: np.ndarray,
                        plane: np.ndarray, gap: np.ndarray, qz: np.ndarray,
                        span: np.ndarray) -> np.ndarray:
        """(k,): a bound, to first order, on the float64 error of clipped ends' x/z and
        y/z over the window's width: 8 u span (s + (Ta + s Tb) / G) (1 + R) / (z w),
        u = 2**-53.

        a, b are the coordinates (lists of three (k,) arrays) of the vertex the end is
        interpolated from and of the other, s its parameter from a, gap = da - db
        (G = |gap|: their distances to `plane` apart), qz the clipped end's depth and
        span max |b - a|.
        The parameter s = da / (da - db) inherits the rounding of the distances, at most
        2 u of the terms that make them (Ta, Tb: |x| + |xmin z| at a and at b, say),
        not of the distances, so s is off by up to 2 u (s + (Ta + s Tb) / G): the
        terms over G magnify it when the edge nearly lies in the plane.  Moving the
        point along the edge by ds moves x/z by at most ds span (1 + R) / z, R the
        window's reach: 1/z magnifies it near the eye.  8 u is four times the
        first-order constant, for safety."""
        xs = (plane == LEFT) | (plane == RIGHT)
        ys = (plane == BOTTOM) | (plane == TOP)
        bound = np.array([0.0, abs(self.xmin), abs(self.xmax), abs(self.ymin),
                          abs(self.ymax), 0.0]).take(plane)
        const = np.array([self.near, 0, 0, 0, 0, self.far or 0]).take(plane)

        def terms(q: list[np.ndarray]) -> np.ndarray:
            coord = np.where(xs, np.abs(q[0]), np.where(ys, np.abs(q[1]), np.abs(q[2])))
            return coord + bound * np.abs(q[2]) + const
        # an estimate that overflows (a subnormal gap or near plane) just says "refine"
        with np.errstate(over="ignore", divide="ignore"):
            return self._magnified(s - (terms(a) + s * terms(b)) / gap, qz, span)  # gap < 0

    def _error_bound(self, gap: np.ndarray, qz: np.ndarray, span: np.ndarray) -> np.ndarray:
        """(k,): _error_estimate or more, from what every end has at hand: for every
        plane T <= |d| + 2 R |z| + 2 max(near, far) (since |x| <= |d| + |xmin z|, and
        alike), s <= 1 and |da| + |db| = G, and |za| + |zb| <= 2 (qz + span) (qz lies
        between za and zb, or is near when rounding put it a hair in front), so
        2 + (4 R (qz + span) + 4 max(near, far)) / G bounds s + (Ta + s Tb) / G."""
        with np.errstate(over="ignore", divide="ignore"):
            cond = qz + span
            cond *= 4 * self.reach
            cond += 4 * max(float(self.near), float(self.far or 0))
            cond /= gap
            np.subtract(2, cond, out=cond)                          # gap < 0
            return self._magnified(cond, qz, span)

    def _magnified(self, cond: np.ndarray, qz: np.ndarray, span: np.ndarray) -> np.ndarray:
        """8 u span cond (1 + R) / (z w), in place in cond."""
        with np.errstate(over="ignore"):
            cond *= span
            cond *= 8 * 2.0 ** -53 * (1 + self.reach) / float(self.width)
            cond /= qz
        return cond

    def _interpolate(self, a: list[np.ndarray], b: list[np.ndarray], t: np.ndarray,
                     plane: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(x/z, y/z, z, span) of the point a + t (b - a), in this frame's type, with
        a, b lists of the (k,) coordinate arrays of the ends; span is max |b - a|
        over the coordinates."""
        q = [np.subtract(cb, ca) for ca, cb in zip(a, b, strict=True)]
        span = np.abs(q[0])
        for dk in q[1:]:
            np.maximum(span, np.abs(dk), out=span)
        for ca, dk in zip(a, q, strict=True):             # a + t (b - a), in place
            dk *= t
            dk += ca
        qx, qy, qz = q
        qz[plane == NEAR] = self.near
        if self.far is not None:
            qz[plane == FAR] = self.far
        # rounding may leave a point a hair on the eye's side of near
        np.maximum(qz, self.near, out=qz)
        # z >= near > 0 here; a quotient overflows only for a point that rounding
        # pushed far outside, and normalize's clamp brings it back.
        with np.errstate(over="ignore", under="ignore"):
            xp = np.divide(qx, qz, out=qx)
            yp = np.divide(qy, qz, out=qy)
        self._snap(xp, yp, plane)
        return xp, yp, qz, span

    def _snap(self, xp: np.ndarray, yp: np.ndarray, plane: np.ndarray) -> None:
        """Put each end exactly on the side plane it was clipped at.  (normalize then
        clamps every end into the window, which brings back one that rounding pushed
        out, or whose quotient overflowed to inf.)"""
        xp[plane == LEFT] = self.xmin
        xp[plane == RIGHT] = self.xmax
        yp[plane == BOTTOM] = self.ymin
        yp[plane == TOP] = self.ymax

    # -- the double-double refinement -----------------------------------------------
    def _dd_distances(self, planes: np.ndarray,
                      p: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """The signed distances of points p (three (k,) arrays) each to its own plane
        (planes : (k,) int), in double-double: exact products and sums, so only the
        final rounding (about 2**-104 of the terms) is left.  One batch for every
        plane: each row does the very operations of its plane's formula (near
        z - near, left x - xmin z, right xmax z - x, ...), operands in the same order."""
        x, y, z = p
        at_x = (planes == LEFT) | (planes == RIGHT)
        at_y = (planes == BOTTOM) | (planes == TOP)
        coord = dd.from_float(np.where(at_x, x, np.where(at_y, y, z)))
        bounds = np.array([0.0, self.xmin, self.xmax, self.ymin, self.ymax, 0.0])
        consts = np.array([self.near, 0.0, 0.0, 0.0, 0.0, self.far or 0.0])
        # the side planes' bound times z, exactly; near and far are constants
        w = dd.where(at_x | at_y, dd.two_prod(bounds.take(planes), z),
                     dd.from_float(consts.take(planes)))
        low = (planes == NEAR) | (planes == LEFT) | (planes == BOTTOM)
        return dd.sub(dd.where(low, coord, w), dd.where(low, w, coord))

    def _refine(self, a: list[np.ndarray], b: list[np.ndarray],
                code: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(x/z, y/z, points (k, 3)) of the ends where edges a -> b enter the volume, in
        double-double from the original coordinates: t is the latest entry over the
        planes a is outside of (code : (k,) uint8), as in _entering, the point is
        interpolated from the vertex nearer to it (from b, at 1 - t computed as
        such, where t > 1/2), and it is snapped onto its plane and into the window as
        in _interpolate.  points are the 3D points, rounded to float64."""
        k = len(code)
        # every (end, plane it is outside of) at once, plane by plane: a few rows make
        # this a fixed cost of the render, paid once rather than once a plane
        by_plane = [np.flatnonzero((code >> q) & 1) for q in range(self.nplanes)]
        pairs = np.concatenate(by_plane)
        n = len(pairs)
        planes = np.repeat(np.arange(self.nplanes), [len(r) for r in by_plane])
        # both ends' distances in one batch, then da / gap and db / gap in one division
        d = self._dd_distances(np.concatenate([planes, planes]),
                               [np.concatenate([ca.take(pairs), cb.take(pairs)])
                                for ca, cb in zip(a, b, strict=True)])
        da, db = (d[0][:n], d[1][:n]), (d[0][n:], d[1][n:])
        gap = dd.sub(da, db)
        quot = dd.div(d, (np.tile(gap[0], 2), np.tile(gap[1], 2)))
        t_all = (quot[0][:n], quot[1][:n])       # da < 0 <= db: in [0, 1]
        c_all = dd.neg((quot[0][n:], quot[1][n:]))   # 1 - t, as such
        t = dd.from_float(np.zeros(k))
        rest = dd.from_float(np.ones(k))
        plane = np.zeros(k, dtype=np.int64)
        start = 0
        for q, rows in enumerate(by_plane):      # in plane order: ties keep the first
            if rows.size == 0:
                continue
            here = slice(start, start + rows.size)
            start += rows.size
            tq, cq = (t_all[0][here], t_all[1][here]), (c_all[0][here], c_all[1][here])
            tr, cr = dd.take(t, rows), dd.take(rest, rows)
            later = np.where((tq[0] > 0.5) & (tr[0] > 0.5), dd.greater(cr, cq),
                             dd.greater(tq, tr))
            r = rows[later]
            t[0][r], t[1][r] = tq[0][later], tq[1][later]
            rest[0][r], rest[1][r] = cq[0][later], cq[1][later]
            plane[r] = q
        flip = t[0] > 0.5
        s = dd.where(flip, rest, t)
        # the three coordinates in one batch: (3k,) rows x, then y, then z
        base = np.concatenate([np.where(flip, cb, ca) for ca, cb in zip(a, b, strict=True)])
        far = np.concatenate([np.where(flip, ca, cb) for ca, cb in zip(a, b, strict=True)])
        p3 = dd.add(dd.from_float(base), dd.mul((np.tile(s[0], 3), np.tile(s[1], 3)),
                                                dd.two_sum(far, -base)))
        p = [(p3[0][i * k:(i + 1) * k], p3[1][i * k:(i + 1) * k]) for i in range(3)]
        qz = p[2]
        at_near = plane == NEAR
        if self.far is not None:
            at_far = plane == FAR
            qz = dd.where(at_far, dd.from_float(np.full(k, self.far)), qz)
        qz = dd.where(at_near | (qz[0] < self.near), dd.from_float(np.full(k, self.near)),
                      qz)
        with np.errstate(over="ignore", under="ignore", invalid="ignore"):
            both = dd.div((p3[0][:2 * k], p3[1][:2 * k]),
                          (np.tile(qz[0], 2), np.tile(qz[1], 2)))[0]
            xp, yp = both[:k], both[k:]
            # a quotient that overflows (a point rounding pushed far out, by a tiny
            # near plane) is inf in float64, which normalize's clamp brings back
            for c, num in ((xp, p[0][0]), (yp, p[1][0])):
                bad = ~np.isfinite(c)
                if bad.any():
                    c[bad] = num[bad] / qz[0][bad]
        self._snap(xp, yp, plane)
        return xp, yp, np.stack([p[0][0], p[1][0], qz[0]], axis=1)
