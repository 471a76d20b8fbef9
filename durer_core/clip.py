"""Clipping against the view volume in 3D, before any division (Blinn and Newell 1978).

Every plane of the volume is written as a signed distance that is >= 0 inside:

    near   z - near            left    x - xmin*z       bottom  y - ymin*z
    far    far - z             right   xmax*z - x       top     ymax*z - y

A vertex's outcode has bit p set when it is outside plane p.  An edge whose ends are
both inside is drawn as it is; one whose ends are both outside the same plane is
dropped; the rest are clipped as in Mesa's do_clip_line: a parameter only for planes
where the two ends' signs differ, each new end interpolated from its own original end.
"""

from __future__ import annotations

import numpy as np

NEAR, LEFT, RIGHT, BOTTOM, TOP, FAR = range(6)


class Frame:
    """The view's numbers in one floating type, after the scene has been rescaled by
    a power of two (which changes no projection) so that no distance can overflow."""

    def __init__(self, view, dtype, scene_scale: float):
        t = np.dtype(dtype).type
        self.dtype = np.dtype(dtype)
        self.xmin, self.xmax = t(view.xmin), t(view.xmax)
        self.ymin, self.ymax = t(view.ymin), t(view.ymax)
        tiny = np.finfo(self.dtype).smallest_subnormal
        # the near plane must stay in front of the eye in this type
        self.near = max(t(view.near * scene_scale), t(tiny))
        self.far = None if view.far is None else max(t(view.far * scene_scale), self.near)
        self.width = self.xmax - self.xmin
        self.height = self.ymax - self.ymin
        self.nplanes = 5 if self.far is None else 6

    def distances(self, x, y, z) -> list[np.ndarray]:
        """Signed distances of points (x, y, z : (n,) arrays) to each plane, in plane order."""
        d = [z - self.near, x - self.xmin * z, self.xmax * z - x,
             y - self.ymin * z, self.ymax * z - y]
        if self.far is not None:
            d.append(self.far - z)
        return d

    def outcodes(self, x, y, z) -> np.ndarray:
        """(n,) uint8: bit p set when the point is outside plane p."""
        code = np.zeros(np.shape(x), dtype=np.uint8)
        for bit, d in enumerate(self.distances(x, y, z)):
            code |= (d < 0).view(np.uint8) << np.uint8(bit)
        return code

    def normalize(self, xp, yp) -> tuple[np.ndarray, np.ndarray]:
        """Listing 3.5 without the scale: picture fractions in [0, 1] from x/z, y/z."""
        xp = np.clip(xp, self.xmin, self.xmax)
        yp = np.clip(yp, self.ymin, self.ymax)
        u = 1 - (xp - self.xmin) / self.width
        v = (yp - self.ymin) / self.height
        return u, v

    def project(self, x, y, z, snap=None):
        """Picture fractions (u, v) of points known to lie in front of the eye.

        snap : (n,) int or None — the plane that clipping put each point on (-1 for
        none); the point's coordinate on that plane is set exactly rather than
        recomputed, so rounding cannot move it off the plane.
        """
        if snap is not None:
            z = np.where(snap == NEAR, self.near, z)
            if self.far is not None:
                z = np.where(snap == FAR, self.far, z)
            z = np.maximum(z, self.near)
        # z >= near > 0 here; a quotient may only overflow for points that rounding
        # pushed outside, and the clip in normalize() brings those back.
        with np.errstate(over="ignore", under="ignore"):
            xp = x / z
            yp = y / z
        if snap is not None:
            xp = np.where(snap == LEFT, self.xmin, np.where(snap == RIGHT, self.xmax, xp))
            yp = np.where(snap == BOTTOM, self.ymin, np.where(snap == TOP, self.ymax, yp))
        return self.normalize(xp, yp)

    def clip(self, a: np.ndarray, b: np.ndarray):
        """Clip edges a -> b, (m, 3) arrays whose ends are not both inside and not both
        outside one plane.

        Returns (visible : (m,) bool, u : (m, 2), v : (m, 2), clipped : (m, 2) bool):
        picture fractions of the visible part's two ends, [:, 0] toward a.
        """
        da = np.stack(self.distances(a[:, 0], a[:, 1], a[:, 2]), axis=1)
        db = np.stack(self.distances(b[:, 0], b[:, 1], b[:, 2]), axis=1)
        out_a, out_b = da < 0, db < 0
        # where a is out, b is in (else the edge was dropped), so da - db < 0: no 0/0.
        ta = np.zeros_like(da)
        np.divide(da, da - db, out=ta, where=out_a)
        tb = np.zeros_like(db)
        np.divide(db, db - da, out=tb, where=out_b)
        pa, pb = ta.argmax(axis=1), tb.argmax(axis=1)
        rows = np.arange(len(a))
        t0, t1 = ta[rows, pa], tb[rows, pb]
        visible = t0 + t1 < 1
        t0, t1, pa, pb = t0[visible], t1[visible], pa[visible], pb[visible]
        a, b = a[visible], b[visible]
        ab = b - a
        na = a + t0[:, None] * ab
        nb = b - t1[:, None] * ab
        moved_a, moved_b = t0 > 0, t1 > 0
        ua, va = self.project(na[:, 0], na[:, 1], na[:, 2], np.where(moved_a, pa, -1))
        ub, vb = self.project(nb[:, 0], nb[:, 1], nb[:, 2], np.where(moved_b, pb, -1))
        return (visible, np.stack([ua, ub], axis=1), np.stack([va, vb], axis=1),
                np.stack([moved_a, moved_b], axis=1))
