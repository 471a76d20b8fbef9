"""Clipping against the view volume in 3D, before any division (Blinn and Newell 1978).

Every plane of the volume is written as a signed distance that is >= 0 inside:

    near   z - near            left    x - xmin*z       bottom  y - ymin*z
    far    far - z             right   xmax*z - x       top     ymax*z - y

A point's outcode has bit p set when it is outside plane p.  An edge whose ends are
both inside is drawn as it is; one whose ends are both outside the same plane is
dropped; the rest are clipped as in Mesa's do_clip_line: a parameter only for planes
where the two ends' signs differ, each new end interpolated from its own original end.

Points are held as three (n,) coordinate arrays (x, y, z), and the distances of each
point to each plane are computed once and shared by the outcodes and the clipping.
"""

from __future__ import annotations

import math

import numpy as np

NEAR, LEFT, RIGHT, BOTTOM, TOP, FAR = range(6)

#: the largest magnitude (of a coordinate times the window's extent) that the
#: clipping arithmetic may meet; past it render() rescales the scene by a power of two
LIMIT = {"float64": 2.0 ** 1000, "float32": 2.0 ** 100}

# per outcode: the plane of its lowest set bit, and whether it has more than one
_LOWEST_PLANE = np.array([(c & -c).bit_length() - 1 if c else 0 for c in range(256)],
                         dtype=np.int64)
_MANY_PLANES = np.array([bin(c).count("1") > 1 for c in range(256)])


def _scaled(value: float, k: int) -> float:
    """value * 2**k as a Python float, inf where that overflows."""
    if value == 0 or math.frexp(value)[1] + k <= 1024:
        return math.ldexp(value, k)
    return math.inf


class Frame:
    """The view's numbers in one floating type, after the scene has been rescaled by
    a power of two (which changes no projection) so that no distance can overflow."""

    def __init__(self, view, dtype, exponent: int):
        t = np.dtype(dtype).type
        self.dtype = np.dtype(dtype)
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
        # Clipped ends are computed in a finer type where the platform has one
        # (x87 extended on x86-64): near the eye a clipped end's error is magnified
        # by 1/z, and float64 alone would miss the 1e-9 mm contract there.
        fine = np.longdouble if self.dtype == np.float64 else self.dtype
        self.fine = self if fine == self.dtype else Frame(view, fine, exponent)

    def distances(self, x, y, z) -> np.ndarray:
        """(planes, n): signed distances of points (x, y, z : (n,)) to each plane."""
        d = np.empty((self.nplanes, len(x)), dtype=self.dtype)
        # written into place: this runs over every point of every render
        np.subtract(z, self.near, out=d[NEAR])
        np.subtract(x, np.multiply(self.xmin, z, out=d[LEFT]), out=d[LEFT])
        np.subtract(np.multiply(self.xmax, z, out=d[RIGHT]), x, out=d[RIGHT])
        np.subtract(y, np.multiply(self.ymin, z, out=d[BOTTOM]), out=d[BOTTOM])
        np.subtract(np.multiply(self.ymax, z, out=d[TOP]), y, out=d[TOP])
        if self.far is not None:
            np.subtract(self.far, z, out=d[FAR])
        return d

    @staticmethod
    def outcodes(dist: np.ndarray) -> np.ndarray:
        """(n,) uint8: bit p set when the point is outside plane p."""
        code = (dist[0] < 0).view(np.uint8).copy()
        for p in range(1, len(dist)):
            code |= (dist[p] < 0).view(np.uint8) << np.uint8(p)
        return code

    def normalize(self, xp, yp) -> tuple[np.ndarray, np.ndarray]:
        """Listing 3.5 without the scale: picture fractions in [0, 1] from x/z, y/z."""
        # xp, yp are fresh temporaries of ours: work in place
        np.minimum(np.maximum(xp, self.xmin, out=xp), self.xmax, out=xp)
        np.minimum(np.maximum(yp, self.ymin, out=yp), self.ymax, out=yp)
        xp -= self.xmin
        xp /= self.width
        np.subtract(1, xp, out=xp)
        yp -= self.ymin
        yp /= self.height
        return xp, yp

    def project(self, x, y, z) -> tuple[np.ndarray, np.ndarray]:
        """Picture fractions (u, v) of points inside the volume (so z >= near > 0)."""
        return self.normalize(x / z, y / z)

    def clip(self, x, y, z, dist, pv, ea, eb, ca, cb, scale):
        """Clip edges ea[i] -> eb[i] (indices into the points x, y, z : (n,), whose
        plane distances are `dist` and whose picture positions, where inside, are
        pv : (n, 2) mm) with outcodes ca, cb : (m,) not both 0 and sharing no bit:
        where one end is outside a plane the other is inside it, so no parameter is 0/0.

        Returns (visible : (m,) bool, ends : (k, 2, 2) mm, clipped : (k, 2) bool) for
        the k visible edges; ends[:, 0] lies toward ea.
        """
        t0, p0 = self._entering(dist, ea, eb, ca)
        t1, p1 = self._entering(dist, eb, ea, cb)
        visible = t0 + t1 < 1
        if not visible.all():
            ea, eb = ea[visible], eb[visible]
            t0, t1, p0, p1 = t0[visible], t1[visible], p0[visible], p1[visible]
        ends = np.empty((len(ea), 2, 2), dtype=np.float64)
        for k, (a, b, t, p) in enumerate(((ea, eb, t0, p0), (eb, ea, t1, p1))):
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
                sel, pick = rows, (lambda arr, rows=rows: arr.take(rows))
            u, v = self._clipped_end(x, y, z, pick(a), pick(b), pick(t), pick(p))
            ends[sel, k, 0] = np.multiply(u, scale, dtype=np.float64)
            ends[sel, k, 1] = np.multiply(v, scale, dtype=np.float64)
        return visible, ends, np.stack([p0 >= 0, p1 >= 0], axis=1)

    def _entering(self, dist, ea, eb, code):
        """For each edge a -> b, the largest parameter (from a) at which it enters a
        plane that a is outside of, and that plane (-1 where a is inside all)."""
        t = np.zeros(len(ea), dtype=self.dtype)
        plane = np.full(len(ea), -1, dtype=np.int8)
        rows = np.flatnonzero(code)
        if rows.size == 0:
            return t, plane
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
        tp = da / (da - flat.take(ib))      # da < 0 <= db: in [0, 1], never 0/0
        # the few outside several planes (near a corner of the volume) take the latest
        many = np.flatnonzero(_MANY_PLANES.take(c))
        if many.size:
            cm, ma, mb = c.take(many), ra.take(many), rb.take(many)
            for q in range(1, self.nplanes):  # the lowest plane is done already
                k = np.flatnonzero((cm >> q) & 1)
                if k.size == 0:
                    continue
                dq = dist[q]
                qa = dq.take(ma.take(k))
                tq = qa / (qa - dq.take(mb.take(k)))
                later = tq > tp.take(many.take(k))
                k = many.take(k[later])
                tp[k] = tq[later]
                p[k] = q
        if rows.size == len(code):
            return tp, p.astype(np.int8)
        t[rows] = tp
        plane[rows] = p
        return t, plane

    def _clipped_end(self, x, y, z, ea, eb, t, plane):
        """Picture fractions (u, v) of the point a + t (b - a) where edge a -> b
        enters `plane`.  Where float64's error could reach ~1e-13 of the picture
        (long edges cut close to the eye, where 1/z magnifies it), the point is
        computed again in the fine type."""
        a = [c.take(ea) for c in (x, y, z)]
        b = [c.take(eb) for c in (x, y, z)]
        fine = self.fine is not self
        xp, yp, qz, span = self._interpolate(a, b, t, plane, want_span=fine)
        if fine:
            # the error is about 16 eps |b - a| / (z w) of the picture
            qz *= self.width * 1e-13 / (16 * np.finfo(self.dtype).eps)
            rows = np.flatnonzero(span > qz)
            if rows.size:
                ft = self.fine.dtype.type
                fa = [c.take(rows).astype(ft) for c in a]
                fb = [c.take(rows).astype(ft) for c in b]
                fx, fy, _, _ = self.fine._interpolate(fa, fb, None, plane.take(rows))
                xp[rows], yp[rows] = fx, fy       # already clamped to the window
        return self.normalize(xp, yp)

    def _interpolate(self, a, b, t, plane, want_span=False):
        """(x/z, y/z, z, span) of the point a + t (b - a), in this frame's type, with
        a, b lists of the (k,) coordinate arrays of the ends; t None computes the
        parameter here from the ends' distances to `plane`.  span is
        max |b - a| over the coordinates when asked for, else None."""
        if t is None:                        # each end's distance to its own plane
            rows = np.arange(len(plane))
            da = self.distances(*a)[plane, rows]
            db = self.distances(*b)[plane, rows]
            t = da / (da - db)               # da < 0 <= db, as in _entering
        q = [np.subtract(cb, ca) for ca, cb in zip(a, b, strict=True)]
        span = None
        if want_span:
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
        # pushed far outside, and the clamp below brings it back.
        with np.errstate(over="ignore", under="ignore"):
            xp = np.divide(qx, qz, out=qx)
            yp = np.divide(qy, qz, out=qy)
        xp[plane == LEFT] = self.xmin
        xp[plane == RIGHT] = self.xmax
        yp[plane == BOTTOM] = self.ymin
        yp[plane == TOP] = self.ymax
        np.minimum(np.maximum(xp, self.xmin, out=xp), self.xmax, out=xp)
        np.minimum(np.maximum(yp, self.ymin, out=yp), self.ymax, out=yp)
        return xp, yp, qz, span
