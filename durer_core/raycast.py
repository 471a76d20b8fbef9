"""The first triangle along each square's ray: a watertight ray-triangle test, and
the bins that keep it from testing every square against every triangle.

Every ray starts at the eye (the origin) and runs along d = (x', y', 1).  The test is
Woop, Benthin and Wald's (JCGT 2013) with z as the ray's major axis, which d_z = 1
makes exact: shear each vertex P to (P_x - x' P_z, P_y - y' P_z, P_z), and the ray
becomes the z axis; the signed areas U, V, W of the triangle's sides about it decide
the hit.  A side's area is computed from its two sheared ends only, the same way for
both triangles that share it (Q_x P_y - Q_y P_x for the side P -> Q; the other
triangle's Q -> P gives exactly its negation), and zero counts as inside on both
sides: a ray through a shared side or vertex hits every triangle that has it, so a
closed mesh has no pinholes.

Bins: a triangle can only be hit by rays through its picture-space bounds (of the
part of it in front of the near plane), so it is tested only against the squares
whose centres lie in them, padded by more than rounding can move a hit.
"""

from __future__ import annotations

import numpy as np

from .progress import report

#: (square, triangle) pairs tested at once: about 15 float64 temporaries each, so
#: some 60 MB at a time whatever the scene.
CHUNK = 1 << 19
_U = 2.0 ** -53
#: A box of this many centres or more, over two rows or more, is bounded row by row:
#: a row costs about what testing one pair does.
TALL = 12


class Rays:
    """The n x n rays: xs (n,) the x' of each column j, ys (n,) the y' of each row i
    (square [i, j] is ray (xs[j], ys[i], 1)); near and far (None) in scaled units."""

    def __init__(self, xs, ys, near, far):
        self.xs, self.ys, self.near, self.far = xs, ys, near, far
        self.n = len(xs)


def cast(corners: np.ndarray, rank: np.ndarray, rays: Rays, accelerate: bool = True,
         progress=None) -> tuple[np.ndarray, np.ndarray]:
    """(t (n*n,), triangle (n*n,) int64): for each square (i * n + j) the z of its
    nearest hit and which triangle, inf and -1 where nothing is hit.

    corners : (T, 3, 3) float64, each triangle's vertices (scaled so that no product
              overflows);  rank : (T,) int64, the tie order (lower wins at equal z).
    progress(done, total) counts the pairs tested, plus one for the binning."""
    n2 = rays.n * rays.n
    best_t = np.full(n2, np.inf)
    best_r = np.full(n2, np.iinfo(np.int64).max)
    best_tri = np.full(n2, -1, np.int64)
    if accelerate:
        tri, r0, c0, nr, nc = _bins(corners, rays)
        count = nr * nc
    else:
        tri = np.arange(len(corners))
        count = np.full(len(corners), n2, np.int64)
    ends = np.cumsum(count)
    total = int(ends[-1]) if len(ends) else 0
    report(progress, 1, total + 1)
    starts = ends - count
    for lo in range(0, total, CHUNK):
        hi = min(lo + CHUNK, total)
        # the triangles whose runs of pairs meet [lo, hi), each clipped to it
        k0, k1 = np.searchsorted(ends, [lo, hi - 1], side="right")
        ks = np.arange(k0, k1 + 1)
        take = np.minimum(ends[ks], hi) - np.maximum(starts[ks], lo)
        k = np.repeat(ks, take)
        local = np.arange(lo, hi, dtype=np.int64) - starts[k]
        if accelerate:
            ncol = nc[k]
            rows, cols = r0[k] + local // ncol, c0[k] + local % ncol
        else:
            rows, cols = local // rays.n, local % rays.n
        t_k = tri[k]
        t, hit = hits(corners[t_k], rays.xs[cols], rays.ys[rows], rays.near, rays.far)
        _keep_nearest(best_t, best_r, best_tri, (rows * rays.n + cols)[hit], t[hit], rank[t_k[hit]],
                      t_k[hit])
        report(progress, 1 + hi, total + 1)
    return best_t, best_tri


def hits(c: np.ndarray, dx: np.ndarray, dy: np.ndarray, near: float, far) -> tuple[np.ndarray, np.ndarray]:
    """(t (k,), hit (k,) bool) for k (triangle, ray) pairs: c (k, 3, 3) the corners,
    the rays (dx, dy, 1).  t is the hit's z (its distance along d); a hit counts
    where near <= t (and t <= far)."""
    ax, ay, az = c[:, 0, 0] - dx * c[:, 0, 2], c[:, 0, 1] - dy * c[:, 0, 2], c[:, 0, 2]
    bx, by, bz = c[:, 1, 0] - dx * c[:, 1, 2], c[:, 1, 1] - dy * c[:, 1, 2], c[:, 1, 2]
    cx, cy, cz = c[:, 2, 0] - dx * c[:, 2, 2], c[:, 2, 1] - dy * c[:, 2, 2], c[:, 2, 2]
    # each side's area from its own two ends, Q_x P_y - Q_y P_x for P -> Q
    u = cx * by - cy * bx
    v = ax * cy - ay * cx
    w = bx * ay - by * ax
    inside = ((u >= 0) & (v >= 0) & (w >= 0)) | ((u <= 0) & (v <= 0) & (w <= 0))
    det = u + v + w
    inside &= det != 0                        # seen edge-on: no area to hit
    # z as A's plus the other corners' pull: exact for a face parallel to the
    # picture (a wall, the cube's front), so a hit there is at z = far, not an ulp
    # beyond; within 3 units of max |z| otherwise
    with np.errstate(divide="ignore", invalid="ignore"):
        t = az + (v * (bz - az) + w * (cz - az)) / np.where(inside, det, 1.0)
    inside &= (t >= near) & (t > 0)
    if far is not None:
        inside &= t <= far
    return t, inside


def _keep_nearest(best_t, best_r, best_tri, sq, t, r, tri) -> None:
    """Fold the hits (square sq, z t, tie rank r, triangle tri) into the running best
    per square: the smallest t, and at equal t the smallest rank.  The rule does not
    depend on the order hits come in, so chunks and bins cannot change the answer."""
    if not len(sq):
        return
    order = np.lexsort((r, t, sq))
    sq, t, r, tri = sq[order], t[order], r[order], tri[order]
    first = np.concatenate(([True], sq[1:] != sq[:-1]))
    sq, t, r, tri = sq[first], t[first], r[first], tri[first]
    bt, br = best_t[sq], best_r[sq]
    better = (t < bt) | ((t == bt) & (r < br))
    sq = sq[better]
    best_t[sq], best_r[sq], best_tri[sq] = t[better], r[better], tri[better]


def _bins(c: np.ndarray, rays: Rays):
    """(triangle, first row, first column, rows, columns) (m,) int64 for the m
    triangles whose padded picture-space bounds hold at least one square's centre.

    A triangle wholly nearer than the near plane or farther than the far plane cannot
    be hit (a hit's z lies between the corners' z, give or take 3 rounding units of
    the largest |z|); one that crosses the near plane is bounded by what lies in
    front of it."""
    # a hair nearer than the near plane: the float test may put a hit there at near
    near = rays.near * (1 - 1e-12)
    z0, z1, z2 = c[:, 0, 2], c[:, 1, 2], c[:, 2, 2]
    zmin = np.minimum(np.minimum(z0, z1), z2)
    zmax = np.maximum(np.maximum(z0, z1), z2)
    slack = 8 * _U * np.maximum(np.abs(zmin), np.abs(zmax))
    keep = zmax + slack >= near
    if rays.far is not None:
        keep &= zmin - slack <= rays.far
    front = keep & (zmin >= near)
    idx = [np.flatnonzero(front), np.flatnonzero(keep & ~front)]
    boxes = [_front_bounds(c[idx[0]]), _crossing_bounds(c[idx[1]], near)]
    idx = np.concatenate(idx)
    xlo, xhi, ylo, yhi, big = (np.concatenate(b) for b in zip(*boxes, strict=True))
    # rounding of the projections and of the hit test, with room to spare: a few
    # units of the largest term, |P| / z, and of the rays' own x' and y'
    step = abs(rays.xs[0] - rays.xs[-1]) / max(rays.n - 1, 1)
    reach = max(np.abs(rays.xs).max(), np.abs(rays.ys).max())
    pad = 64 * _U * (big + reach) + 1e-7 * (step if step > 0 else 1.0)
    xlo -= pad
    xhi += pad
    ylo -= pad
    yhi += pad
    # columns run toward smaller x' (the picture's X is mirrored): search the reversed
    xs_up = rays.xs[::-1]
    n = rays.n
    c_first = n - np.searchsorted(xs_up, xhi, side="right")
    c_last = n - 1 - np.searchsorted(xs_up, xlo, side="left")
    r0 = np.searchsorted(rays.ys, ylo, side="left")
    r1 = np.searchsorted(rays.ys, yhi, side="right") - 1
    good = (c_last >= c_first) & (r1 >= r0)
    boxes = [a[good] for a in (idx, r0, c_first, r1 - r0 + 1, c_last - c_first + 1, pad)]
    # a triangle in front over several rows and columns (a thin one lying
    # diagonally, say) covers far fewer centres than its box: bound it row by row
    tall = (boxes[3] > 1) & (boxes[3] * boxes[4] >= TALL) & front[boxes[0]]
    rest = [a[~tall] for a in boxes[:5]]
    rowed = _row_spans(c, rays, *(a[tall] for a in (boxes[0], boxes[1], boxes[3], boxes[5])))
    return tuple(np.concatenate([a, b]) for a, b in zip(rest, rowed, strict=True))


def _row_spans(c, rays: Rays, tri, r0, nr, pad):
    """(triangle, row, first column, 1, columns) for each row of each triangle listed
    (wholly in front of the near plane): the columns whose centres lie within pad of
    where the projected triangle crosses the band y' = ys[row] +- pad.  In groups of
    about CHUNK rows, so that memory stays bounded."""
    ends = np.cumsum(nr)
    cuts = np.searchsorted(ends, np.arange(CHUNK, int(ends[-1]) if len(ends) else 0, CHUNK))
    parts = [_row_spans_of(c, rays, tri[a:b], r0[a:b], nr[a:b], pad[a:b])
             for a, b in zip(np.r_[0, cuts], np.r_[cuts, len(tri)], strict=True) if b > a]
    if not parts:
        return tuple(np.zeros(0, np.int64) for _ in range(5))
    return tuple(np.concatenate(a) for a in zip(*parts, strict=True))


def _row_spans_of(c, rays: Rays, tri, r0, nr, pad):
    k = np.repeat(np.arange(len(tri)), nr)
    row = np.repeat(r0, nr) + np.arange(len(k)) - np.repeat(np.cumsum(nr) - nr, nr)
    y = rays.ys[row]
    p = pad[k]
    ylo, yhi = y - p, y + p
    cc = c[tri]
    px = [(cc[:, a, 0] / cc[:, a, 2])[k] for a in range(3)]
    py = [(cc[:, a, 1] / cc[:, a, 2])[k] for a in range(3)]
    xlo = np.full(len(k), np.inf)
    xhi = np.full(len(k), -np.inf)
    for a, b in ((0, 1), (1, 2), (2, 0)):
        # the part of side a-b inside the band, by its ends' y clamped to the band
        ya, yb, xa, xb = py[a], py[b], px[a], px[b]
        lo = np.maximum(ylo, np.minimum(ya, yb))
        hi = np.minimum(yhi, np.maximum(ya, yb))
        ok = lo <= hi
        dy = yb - ya
        flat = dy == 0                    # then the whole side is in the band
        safe = np.where(flat, 1.0, dy)
        s0 = np.where(flat, 0.0, np.minimum(np.maximum((lo - ya) / safe, 0.0), 1.0))
        s1 = np.where(flat, 1.0, np.minimum(np.maximum((hi - ya) / safe, 0.0), 1.0))
        dx = xb - xa
        x0, x1 = xa + s0 * dx, xa + s1 * dx
        np.minimum(xlo, np.where(ok, np.minimum(x0, x1), np.inf), out=xlo)
        np.maximum(xhi, np.where(ok, np.maximum(x0, x1), -np.inf), out=xhi)
    xlo, xhi = xlo - p, xhi + p
    n = rays.n
    xs_up = rays.xs[::-1]
    c_first = n - np.searchsorted(xs_up, xhi, side="right")
    c_last = n - 1 - np.searchsorted(xs_up, xlo, side="left")
    good = c_last >= c_first
    ones = np.ones(int(good.sum()), np.int64)
    return tri[k][good], row[good], c_first[good], ones, (c_last - c_first + 1)[good]


def _front_bounds(c: np.ndarray):
    """(xlo, xhi, ylo, yhi, |P|/z bound) (m,) of triangles wholly in front of the
    near plane: the bounds of their corners' projections."""
    px = [c[:, k, 0] / c[:, k, 2] for k in range(3)]
    py = [c[:, k, 1] / c[:, k, 2] for k in range(3)]
    xlo, xhi = np.minimum(np.minimum(px[0], px[1]), px[2]), np.maximum(np.maximum(px[0], px[1]), px[2])
    ylo, yhi = np.minimum(np.minimum(py[0], py[1]), py[2]), np.maximum(np.maximum(py[0], py[1]), py[2])
    big = np.maximum(np.maximum(np.abs(xlo), np.abs(xhi)), np.maximum(np.abs(ylo), np.abs(yhi))) + 1
    return xlo, xhi, ylo, yhi, big


def _crossing_bounds(c: np.ndarray, near: float):
    """The same for triangles that cross the near plane: the bounds of the corners in
    front of it and of the points where the sides cross it (behind the eye too)."""
    pts = [c[:, k] for k in range(3)]
    ok = [c[:, k, 2] >= near for k in range(3)]
    for a, b in ((0, 1), (1, 2), (2, 0)):
        pa, pb = c[:, a], c[:, b]
        cross = (pa[:, 2] >= near) != (pb[:, 2] >= near)
        s = (near - pa[:, 2]) / np.where(cross, pb[:, 2] - pa[:, 2], 1.0)
        q = pa + s[:, None] * (pb - pa)
        q[:, 2] = near
        pts.append(q)
        ok.append(cross)
    pts, ok = np.stack(pts, axis=1), np.stack(ok, axis=1)            # (m, 6, 3), (m, 6)
    zc = np.where(ok, pts[:, :, 2], 1.0)
    px, py = pts[:, :, 0] / zc, pts[:, :, 1] / zc
    # the crossing points' rounding is magnified by the corners' size over near
    big = np.abs(c).max(axis=(1, 2)) / near if len(c) else np.zeros(0)
    return (np.where(ok, px, np.inf).min(axis=1), np.where(ok, px, -np.inf).max(axis=1),
            np.where(ok, py, np.inf).min(axis=1), np.where(ok, py, -np.inf).max(axis=1), big)
