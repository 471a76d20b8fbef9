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
whose centres lie in them, padded by more than rounding can move a hit.  The bounds
are found in grid units (square [i, j]'s centre at (j, i)) from each vertex's
projection, made once per vertex, not once per corner.  A triangle in front over
several rows is bounded row by row, between its sides moved outward by more than the
hit test's own rounding can reach.  The bins only choose which pairs are tested: the
test, and so every hit, is the same as testing every pair.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._typing import Progress
from .progress import report

#: three (T,) intp arrays: each triangle's corners, indices into the vertices
Triangles = tuple[np.ndarray, np.ndarray, np.ndarray]
#: bins: (triangle, first row, first column, rows, columns), each (m,) int32
Bins = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]

#: (square, triangle) pairs tested at once: about 15 float64 temporaries each, so
#: some 30 MB at a time whatever the scene.
CHUNK = 1 << 18
_U = 2.0 ** -53
#: A box of this many centres or more, over two rows or more, is bounded row by row:
#: a row costs about what testing one pair does.
TALL = 12
#: A side flatter than this (columns per row) bounds nothing row by row: the
#: triangle's box does.
FLAT = 1e3
_NONE = np.iinfo(np.intp).max


class Rays:
    """The n x n rays: xs (n,) the x' of each column j, ys (n,) the y' of each row i
    (square [i, j] is ray (xs[j], ys[i], 1)); near and far (None) in scaled units;
    window (xmin, width, ymin, height), the window the centres were spread over:
    xs[j] = xmin + width (1 - (j + 1/2) / n), ys[i] = ymin + height (i + 1/2) / n."""

    def __init__(self, xs: np.ndarray, ys: np.ndarray, near: float, far: float | None,
                 window: tuple[float, float, float, float]) -> None:
        self.xs, self.ys, self.near, self.far = xs, ys, near, far
        self.window = tuple(float(a) for a in window)
        self.n = len(xs)


def cast(verts: np.ndarray, tris: Triangles, rays: Rays, accelerate: bool = True,
         progress: Progress = None) -> tuple[np.ndarray, np.ndarray]:
    """(t (n*n,), triangle (n*n,) intp): for each square (i * n + j) the z of its
    nearest hit and which triangle, inf and -1 where nothing is hit.

    verts : (V, 3) float64, the vertices (scaled so that no product overflows);
    tris  : three (T,) intp, each triangle's corners.  Of hits at equal z the lowest
    triangle wins (the caller numbers them in (model, face) order).
    progress(done, total) counts the pairs tested, plus one for the binning."""
    n2 = rays.n * rays.n
    best_t = np.full(n2, np.inf)
    best_tri = np.full(n2, _NONE, np.intp)
    if accelerate:
        tri, r0, c0, nr, nc = _bins(verts, tris, rays)
        count = nr.astype(np.int64) * nc
    else:
        tri = np.arange(len(tris[0]))
        count = np.full(len(tri), n2, np.int64)
    ends = np.cumsum(count)
    del count
    total = int(ends[-1]) if len(ends) else 0
    report(progress, 1, total + 1)
    starts = np.concatenate([[0], ends[:-1]])
    for lo in range(0, total, CHUNK):
        hi = min(lo + CHUNK, total)
        # the triangles whose runs of pairs meet [lo, hi), each clipped to it
        k0, k1 = np.searchsorted(ends, [lo, hi - 1], side="right")
        ks = np.arange(k0, k1 + 1)
        take = np.minimum(ends[ks], hi) - np.maximum(starts[ks], lo)
        k = np.repeat(ks, take)
        local = np.arange(lo, hi, dtype=np.intp) - starts[k]
        if accelerate:
            ncol = nc[k]
            rows, cols = r0[k] + local // ncol, c0[k] + local % ncol
        else:
            rows, cols = local // rays.n, local % rays.n
        t_k = tri[k]
        a, b, c = (np.take(verts, corner[t_k], axis=0) for corner in tris)
        t, hit = hits(a, b, c, rays.xs[cols], rays.ys[rows], rays.near, rays.far)
        _keep_nearest(best_t, best_tri, (rows * rays.n + cols)[hit], t[hit], t_k[hit])
        report(progress, 1 + hi, total + 1)
    best_tri[best_tri == _NONE] = -1
    return best_t, best_tri


def hits(a: np.ndarray, b: np.ndarray, c: np.ndarray, dx: np.ndarray, dy: np.ndarray, near: float,
         far: float | None) -> tuple[np.ndarray, np.ndarray]:
    """(t (k,), hit (k,) bool) for k (triangle, ray) pairs: a, b, c (k, 3) the
    corners, the rays (dx, dy, 1).  t is the hit's z (its distance along d); a hit
    counts where near <= t (and t <= far)."""
    ax, ay, az = a[:, 0] - dx * a[:, 2], a[:, 1] - dy * a[:, 2], a[:, 2]
    bx, by, bz = b[:, 0] - dx * b[:, 2], b[:, 1] - dy * b[:, 2], b[:, 2]
    cx, cy, cz = c[:, 0] - dx * c[:, 2], c[:, 1] - dy * c[:, 2], c[:, 2]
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


def _keep_nearest(best_t: np.ndarray, best_tri: np.ndarray, sq: np.ndarray, t: np.ndarray,
                  tri: np.ndarray) -> None:
    """Fold the hits (square sq, z t, triangle tri) into the running best per square:
    the smallest t, and at equal t the lowest triangle.  The rule does not depend on
    the order hits come in, so chunks and bins cannot change the answer."""
    if not len(sq):
        return
    was = best_t[sq]
    np.minimum.at(best_t, sq, t)
    now = best_t[sq]
    best_tri[sq[now < was]] = _NONE           # a nearer hit: the old winner is out
    win = t == now
    np.minimum.at(best_tri, sq[win], tri[win])


def _bins(verts: np.ndarray, tris: Triangles, rays: Rays) -> Bins:
    """(triangle, first row, first column, rows, columns) (m,) int32 for the m
    triangles (or rows of them) whose padded picture-space bounds hold at least one
    square's centre; BLOCK triangles at a time, so that memory stays bounded.

    A triangle wholly nearer than the near plane or farther than the far plane cannot
    be hit (a hit's z lies between the corners' z, give or take 3 rounding units of
    the largest |z|); one that crosses the near plane is bounded by what lies in
    front of it."""
    grid = _Grid(rays)
    # a hair nearer than the near plane: the float test may put a hit there at near
    near = rays.near * (1 - 1e-12)
    z = verts[:, 2]
    ahead = z >= near
    everything = bool(ahead.all())
    seen = _Projected(verts, ahead, everything, grid)
    parts = []
    for lo in range(0, len(tris[0]), BLOCK):
        cs = [t[lo:lo + BLOCK] for t in tris]
        front = np.ones(len(cs[0]), bool) if everything else ahead[cs[0]] & ahead[cs[1]] & ahead[cs[2]]
        if rays.far is not None:
            zs = [z[c] for c in cs]
            zmin = np.minimum(np.minimum(zs[0], zs[1]), zs[2])
            zmax = np.maximum(np.maximum(zs[0], zs[1]), zs[2])
            front &= zmin - 8 * _U * zmax <= rays.far
            del zs, zmin, zmax
        ids = np.flatnonzero(front)
        whole = len(ids) == len(front)
        parts.append(_front_boxes(seen, [c if whole else c[ids] for c in cs], ids + lo, grid))
        rest = np.flatnonzero(~front)
        if len(rest):
            c = np.stack([np.take(verts, t[rest], axis=0) for t in cs], axis=1)
            parts.append(_crossing_boxes(c, rest + lo, grid, near, rays.far))
    if not parts:
        return _no_bins()
    cat = [np.concatenate(a) for a in zip(*parts, strict=True)]
    return cat[0], cat[1], cat[2], cat[3], cat[4]


def _no_bins() -> Bins:
    return (np.zeros(0, np.int32), np.zeros(0, np.int32), np.zeros(0, np.int32),
            np.zeros(0, np.int32), np.zeros(0, np.int32))


#: Triangles binned at once: some 20 temporaries of 8 bytes each, 40 MB.
BLOCK = 1 << 18


class _Grid:
    """The squares' centres in grid units: column j's centre xs[j] at X = j, row i's
    ys[i] at Y = i.  X = (xr - x') sx - 1/2 (the picture's X is mirrored) and
    Y = (y' - ymin) sy - 1/2."""

    def __init__(self, rays: Rays) -> None:
        n = self.n = rays.n
        xmin, w, ymin, h = rays.window
        self.sx, self.sy = n / w, n / h
        self.xr, self.ymin = xmin + w, ymin
        self.step = abs(rays.xs[0] - rays.xs[-1]) / max(n - 1, 1)
        # the rays' own x' and y', and the window's (for the grid units)
        self.reach = max(np.abs(rays.xs).max(), np.abs(rays.ys).max()) + abs(xmin) + abs(ymin) + w + h

    def pads(self, big: float | np.ndarray) -> tuple[float | np.ndarray, float | np.ndarray]:
        """(columns, rows): the pads in grid units for triangles whose corners' |x'|,
        |y'| stay below big - 1: more than the rounding of the projections, of the
        grid units and of the hit test can move a hit, a few units of the largest
        term (|P| / z, the rays' x' and y'), with room to spare."""
        pad = 128 * _U * (big + self.reach) + 1e-7 * (self.step if self.step > 0 else 1.0)
        return pad * self.sx + 8 * _U * self.n, pad * self.sy + 8 * _U * self.n

    def cols(self, x: np.ndarray) -> np.ndarray:
        return (self.xr - x) * self.sx - 0.5

    def rows(self, y: np.ndarray) -> np.ndarray:
        return (y - self.ymin) * self.sy - 0.5

    def box(self, xlo: np.ndarray, xhi: np.ndarray, ylo: np.ndarray, yhi: np.ndarray,
            pad_c: ArrayLike, pad_r: ArrayLike
            ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(first row, first column, rows, columns) int32 and which were kept
        (intp): from grid-unit bounds (m,), the centres within the pads of them (NaN
        and inf bound nothing away).  Takes the bounds' memory for its own."""
        n = self.n
        for a, p, up in ((xlo, pad_c, False), (xhi, pad_c, True), (ylo, pad_r, False), (yhi, pad_r, True)):
            if up:
                np.add(a, p, out=a)
                np.fmin(a, n - 1.0, out=a)
                np.fmax(a, -1.0, out=a)
                np.floor(a, out=a)
            else:
                np.subtract(a, p, out=a)
                np.fmax(a, 0.0, out=a)
                np.ceil(a, out=a)
                np.minimum(a, n, out=a)
        good = np.flatnonzero((xhi >= xlo) & (yhi >= ylo))
        c0, c1, r0, r1 = (a[good].astype(np.int32) for a in (xlo, xhi, ylo, yhi))
        return r0, c0, r1 - r0 + 1, c1 - c0 + 1, good


class _Projected:
    """Each vertex's projection in grid units, X and Y (V,) (0 behind the near
    plane), how far off the picture it lies (|x'| or |y'|, `out`), and the largest
    of those plus 1 (`big`)."""

    def __init__(self, verts: np.ndarray, ahead: np.ndarray, everything: bool, grid: _Grid) -> None:
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            px = verts[:, 0] / verts[:, 2]
            py = verts[:, 1] / verts[:, 2]
        if not everything:                         # behind the eye: no projection
            px[~ahead] = 0.0
            py[~ahead] = 0.0
        self.out = np.maximum(np.abs(px), np.abs(py))
        self.big = float(np.max(self.out, initial=0.0)) + 1
        self.X, self.Y = grid.cols(px), grid.rows(py)


def _front_boxes(seen: _Projected, corners: list[np.ndarray], ids: np.ndarray, grid: _Grid) -> Bins:
    """The bins of the triangles ids (their corners, three (m,)), wholly in front of
    the near plane: the grid bounds of their corners' projections."""
    big: float | np.ndarray = seen.big          # (m,) when each triangle has its pad
    pad_c, pad_r = grid.pads(big)
    if pad_c > 1e-3:
        # projections far off the window: each triangle its own pad, lest one far
        # vertex widen every box
        o = seen.out
        big = np.maximum(np.maximum(o[corners[0]], o[corners[1]]), o[corners[2]]) + 1
        pad_c, pad_r = grid.pads(big)
    bounds = []
    for P in (seen.X, seen.Y):
        p0, p1 = P[corners[0]], P[corners[1]]
        lo, hi = np.minimum(p0, p1), np.maximum(p0, p1)
        del p0, p1
        p2 = P[corners[2]]
        np.minimum(lo, p2, out=lo)
        np.maximum(hi, p2, out=hi)
        bounds += [lo, hi]
        del p2
    r0, c0, nr, nc, good = grid.box(bounds[0], bounds[1], bounds[2], bounds[3], pad_c, pad_r)
    del bounds
    tri = ids[good].astype(np.int32)
    tall = np.flatnonzero((nr > 1) & (nr * nc >= TALL))
    if not len(tall):
        return tri, r0, c0, nr, nc
    sel = good[tall]
    each = np.ndim(big) > 0
    pad = np.maximum(pad_c, pad_r)
    xs = [seen.X[c[sel]] for c in corners]
    ys = [seen.Y[c[sel]] for c in corners]
    # (ignored: when each, big is the (m,) array, which mypy cannot tell)
    reach = 32 * _U * ((big[sel] if each else big) + grid.reach) ** 2 * grid.sx * grid.sy  # type: ignore[index]
    spans = _row_spans(xs, ys, tri[tall], r0[tall], c0[tall], nr[tall], nc[tall],
                       pad[sel] if each else pad, reach, grid.n)
    keep = np.ones(len(tri), bool)
    keep[tall[spans[5]]] = False              # bounded row by row instead
    box = (a[keep] for a in (tri, r0, c0, nr, nc))
    cat = [np.concatenate([a, b]) for a, b in zip(box, spans[:5], strict=True)]
    return cat[0], cat[1], cat[2], cat[3], cat[4]


def _row_spans(xs: list[np.ndarray], ys: list[np.ndarray], tri: np.ndarray, r0: np.ndarray,
               c0: np.ndarray, nr: np.ndarray, nc: np.ndarray, pad: float | np.ndarray,
               reach: float | np.ndarray, n: int) -> tuple[np.ndarray, ...]:
    """The rows of triangles (corners xs, ys, each three (m,) in grid units; boxes
    r0, c0, nr, nc) as entries (triangle, row, first column, 1, columns) int32, and
    which of the m were so bounded (intp): a triangle too thin to tell its winding
    keeps its box.

    Each side is moved outward by margin = reach + 4 pad (perimeter): reach bounds
    the hit test's own rounding of a side's area (10 units of (|P|/z + |x'|)^2, in
    grid units squared), pad the projections' rounding; so a centre outside some
    moved side has that side's area of the sign that rules it out, whatever the
    rounding, and the two others cannot both turn it round unless the triangle is
    thinner than 8 margins (those keep their boxes)."""
    e = [(xs[b] - xs[a], ys[b] - ys[a]) for a, b in ((0, 1), (1, 2), (2, 0))]
    area = e[0][0] * e[1][1] - e[0][1] * e[1][0]
    margin = reach + 4 * pad * sum(np.abs(ex) + np.abs(ey) for ex, ey in e)
    sure = np.flatnonzero(np.abs(area) > 8 * margin)
    m = len(sure)
    if not m:
        return tuple(np.zeros(0, np.int32) for _ in range(5)) + (sure,)
    sign = np.sign(area[sure])
    margin = margin if np.ndim(margin) == 0 else margin[sure]
    # each side, x = s Y + t, bounds a row's columns from below (lo) or from above
    # (hi), or (nearly along a row) not at all: at most two sides on either hand
    slope, lo_t, hi_t, kind = (np.zeros((m, 3)) for _ in range(4))
    for k, (ex, ey) in enumerate(e):
        ex, ey, xa, ya = ex[sure], ey[sure], xs[k][sure], ys[k][sure]
        usable = np.abs(ey) * FLAT > np.abs(ex)
        ey = np.where(usable, ey, 1.0)
        s = np.where(usable, ex / ey, 0.0)
        t = xa - s * ya
        # the margin along the row, and the rounding of s Y + t itself, Y up to n
        slack = margin / np.abs(ey) + 1e-6 + 8 * _U * (np.abs(xa) + np.abs(s) * (np.abs(ya) + n))
        slope[:, k], lo_t[:, k], hi_t[:, k] = s, t - slack, t + slack
        kind[:, k] = np.where(usable, np.sign(sign * ey), 0.0)
    rows = np.arange(m)
    lines = []
    for t3, want, fill in ((lo_t, -1.0, -np.inf), (hi_t, 1.0, np.inf)):
        on = kind == want
        some = on.any(axis=1)
        for col in (np.argmax(on, axis=1), 2 - np.argmax(on[:, ::-1], axis=1)):
            lines.append((np.where(some, slope[rows, col], 0.0), np.where(some, t3[rows, col], fill)))
    del slope, lo_t, hi_t, kind
    # longest first: the triangles with a row at offset o are then a prefix
    order = np.argsort(-nr[sure], kind="stable")
    lines = [(s[order], t[order]) for s, t in lines]
    take = sure[order]
    tri, r0, nr = tri[take], r0[take], nr[take]
    first_col, last_col = c0[take].astype(float), (c0[take] + nc[take] - 1).astype(float)
    y0 = r0.astype(float)
    out = []
    (s0, t0), (s1, t1), (s2, t2), (s3, t3) = lines
    for o, k in enumerate(_active(nr)):
        y = y0[:k] + o
        a = np.ceil(np.maximum(s0[:k] * y + t0[:k], s1[:k] * y + t1[:k]))
        b = np.floor(np.minimum(s2[:k] * y + t2[:k], s3[:k] * y + t3[:k]))
        np.maximum(a, first_col[:k], out=a)
        np.minimum(b, last_col[:k], out=b)
        ok = np.flatnonzero(b >= a)
        start = a[ok].astype(np.int32)
        out.append((tri[ok], r0[ok] + np.int32(o), start, np.ones(len(ok), np.int32),
                    b[ok].astype(np.int32) - start + 1))
    return tuple(np.concatenate(a) for a in zip(*out, strict=True)) + (sure,)


def _active(nr_desc: np.ndarray) -> list[int]:
    """For offsets o = 0, 1, ...: how many of the entries (rows nr_desc, longest
    first) have a row at offset o."""
    o = np.arange(int(nr_desc[0]))
    return (len(nr_desc) - np.searchsorted(nr_desc[::-1], o, side="right")).tolist()


def _crossing_boxes(c: np.ndarray, idx: np.ndarray, grid: _Grid, near: float,
                    far: float | None) -> Bins:
    """The bins of triangles idx (corners c (m, 3, 3)) not wholly in front of the
    near plane: none for those wholly behind it (or beyond the far plane), and for
    those that cross it the bounds of the corners in front and of the points where
    the sides cross it (behind the eye too)."""
    z0, z1, z2 = c[:, 0, 2], c[:, 1, 2], c[:, 2, 2]
    zmin = np.minimum(np.minimum(z0, z1), z2)
    zmax = np.maximum(np.maximum(z0, z1), z2)
    slack = 8 * _U * np.maximum(np.abs(zmin), np.abs(zmax))
    keep = zmax + slack >= near
    if far is not None:
        keep &= zmin - slack <= far
    keep = np.flatnonzero(keep)
    c, idx = c[keep], idx[keep]
    px, py, ok, big = crossing_points(c, near)
    X, Y = grid.cols(px), grid.rows(py)
    xlo, xhi = np.where(ok, X, np.inf).min(axis=1), np.where(ok, X, -np.inf).max(axis=1)
    ylo, yhi = np.where(ok, Y, np.inf).min(axis=1), np.where(ok, Y, -np.inf).max(axis=1)
    r0, c0, nr, nc, good = grid.box(xlo, xhi, ylo, yhi, *grid.pads(big))
    return idx[good].astype(np.int32), r0, c0, nr, nc


def crossing_points(c: np.ndarray, near: float
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(px (m, 6), py (m, 6), ok (m, 6), big (m,)) of triangles with corners c
    (m, 3, 3) that cross the near plane: the projections of the corners in front of
    it and of the points where the sides cross it (ok says which of the six are
    those), and a bound on |P|/near, which magnifies the crossing points' rounding.
    Hidden lines bound their triangles with it too (visgrid.crossing_bounds)."""
    pts_k = [c[:, k] for k in range(3)]
    ok_k = [c[:, k, 2] >= near for k in range(3)]
    for a, b in ((0, 1), (1, 2), (2, 0)):
        pa, pb = c[:, a], c[:, b]
        cross = (pa[:, 2] >= near) != (pb[:, 2] >= near)
        s = (near - pa[:, 2]) / np.where(cross, pb[:, 2] - pa[:, 2], 1.0)
        q = pa + s[:, None] * (pb - pa)
        q[:, 2] = near
        pts_k.append(q)
        ok_k.append(cross)
    pts, ok = np.stack(pts_k, axis=1), np.stack(ok_k, axis=1)        # (m, 6, 3), (m, 6)
    zc = np.where(ok, pts[:, :, 2], 1.0)
    px, py = pts[:, :, 0] / zc, pts[:, :, 1] / zc
    big = np.abs(c).max(axis=(1, 2)) / near if len(c) else np.zeros(0)
    return px, py, ok, big
