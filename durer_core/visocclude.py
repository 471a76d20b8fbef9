"""Occlusion culling for hidden lines: what is surely hidden, found on a coarse depth
map, so that visible_lines need not pair it with the faces in front of it.

The occluders.  Take the triangles that can hide (not edge-on, wholly beyond the
near plane, of a face with three corners: a face's own sides are never hidden by
it, so a face of more corners, which may be warped, is left out) and join two of
them across each side the rule counts as crossed (shared, the line of sight
passing from one to the other; visscene's tri_inner).  Each joined patch P covers a
region of the picture, the union of its triangles' projections, whose outline lies
on its sides that are not crossed (the others have P on both sides).  A square Q of
the picture that holds no such side, and whose centre a triangle of P covers, lies
inside that region; every ray through Q then meets P at a point X inside a
triangle, or on a crossed side, no deeper than Z(Q, P), the largest corner depth
of P's triangles over Q.  So every point behind Z(Q, P) that projects into Q is
hidden, by the rule itself (X lies strictly between the eye and it, in a
triangle's inside or on a crossed side, beyond the near plane; and it is no side of
X's face, for it does not lie in that face's plane).  depth[Q] is the least such
Z over the patches.

What that buys.  A segment (or a dot) whose nearest point lies deeper than depth[Q]
for every square Q it passes through is hidden whole.  A triangle whose nearest
corner lies deeper than depth[Q] for every square its picture covers is itself
hidden, and hides nothing more: a point it hides lies behind a point X of it, and
whatever hides X lies in front of that point too.  Both are dropped before the
pairs are found.  Every test is made with a margin far larger than rounding (the
depths by a relative 1e-9, the picture by MARGIN of its size), so only what is
hidden beyond doubt is dropped, and the float64 answer is the one testing every
pair gives.
"""

from __future__ import annotations

import numpy as np

from . import visgrid
from .visscene import _components

#: Picture-space margin, a fraction of the picture's size.
MARGIN = 1e-7
#: Depth margin, relative.
DEPTH = 1e-9
#: No map when the occluders' typical width (twice the area over the longest side,
#: in the picture) is under this share of a square: then a square hardly ever lies
#: inside a patch (measured: the tubes' slivers, 0.13, give no square; the lute,
#: Spot and the sphere, 0.5 to 0.7, give thousands), and building it costs for
#: nothing.
THIN = 0.25
#: A finer map, for a big scene whose occluders are too thin for the pairs' grid:
#: squares about FINE_WIDTH typical occluder widths across (a power of two finer
#: than the pairs' grid, at most FINE_MAX a side), built only from FINE_ITEMS
#: items on.  Why big scenes only: the pairs sharing a cell grow as the square of the
#: items there (a line of sight crosses ever more thin tubes), so what the map
#: culls pays more the bigger the scene, while building it costs about the same per
#: triangle.  Measured on the tubes, CPU with the map against without, same
#: process: 1e5 edges 3.6 s / 3.1 s, 1.5e5 4.7 s / 4.9 s, 3e5 12.2 s / 21.3 s,
#: 1e6 34 s / 345 s (docs/benchmarks.md).
FINE_WIDTH = 1.0
FINE_MAX = 2048
FINE_ITEMS = 200_000
#: Entries whose corners are gathered at once.
CHUNK = 1 << 18
#: Maps of up to this many squares keep every square's depth (DepthMap.depth_at).
DENSE = 1 << 22
#: Whether visible_lines culls at all (float64; the tests turn it off to compare).
ENABLED = True


class DepthMap:
    """The depth map on the pairs' grid of G x G squares (square q = column * G +
    row, as visgrid numbers its cells).

    squares : (Q,) sorted, the squares where a depth is known, and for each
    depth : (Q,) the scaled z behind which every point projecting into the square is
            hidden, and best (Q,) int64 the patch that gives it
    keys, tris : (E,) sorted square * n_patch + patch, and the occluder of each
    pts   : (T, 3, 2) mm, every triangle's projected corners (to name the one hiding
            a point)"""

    def __init__(self, g: int, scale: float, n_patch: int, squares: np.ndarray,
                 depth: np.ndarray, best: np.ndarray, keys: np.ndarray, tris: np.ndarray,
                 pts: np.ndarray):
        self.g, self.scale, self.cell, self.n_patch = g, scale, scale / g, n_patch
        self.squares, self.depth, self.best = squares, depth, best
        self.keys, self.tris, self.pts = keys, tris, pts
        # every square's depth (inf where none is known), for the culling's many
        # look-ups: a gather, not a search (up to DENSE squares, 32 MB)
        self.dense: np.ndarray | None = None
        if g * g <= DENSE:
            self.dense = np.full(g * g, np.inf)
            self.dense[squares] = depth

    def depth_at(self, square: np.ndarray) -> np.ndarray:
        """(k,) the depth of the squares (k,) (in 0 .. g*g-1): inf where none is known."""
        if self.dense is None:
            return self.at(square)[0]
        return self.dense.take(square)

    def deeper_triangles(self, zmin: np.ndarray) -> np.ndarray:
        """(T,) bool: the triangles (numbered as the map's entries number them; zmin
        (T,) scaled, each one's nearest corner) whose every square on the map is
        known and shallower than zmin: hidden whole (deeper(), from the map's own
        entries, in any order: a scatter of the worst square per triangle)."""
        worst = np.full(len(zmin), -np.inf)
        has = np.zeros(len(zmin), bool)
        for lo in range(0, len(self.keys), CHUNK * 4):
            t = self.tris[lo:lo + CHUNK * 4]
            np.maximum.at(worst, t, self.depth_at(self.keys[lo:lo + CHUNK * 4] // self.n_patch))
            has[t] = True
        return has & (zmin > worst * (1 + DEPTH))

    def keep_best(self) -> None:
        """Keep of the entries only those of each square's best patch (what
        hiding() reads): a fine map's others are most of its memory."""
        best = np.full(self.g * self.g, -1, np.int64)
        best[self.squares] = self.best
        mine = np.zeros(len(self.keys), bool)
        for lo in range(0, len(self.keys), CHUNK):     # (a chunk at a time: 12 M at 1e6)
            k = self.keys[lo:lo + CHUNK]
            mine[lo:lo + CHUNK] = best.take(k // self.n_patch) == k % self.n_patch
        self.keys, self.tris = self.keys[mine], self.tris[mine]

    def at(self, square: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(depth, patch) (k,) of the squares (k,): inf and -1 where none is known."""
        pos = np.minimum(np.searchsorted(self.squares, square), max(len(self.squares) - 1, 0))
        known = (self.squares[pos] == square) if len(self.squares) else \
            np.zeros(len(square), bool)
        return (np.where(known, self.depth[pos] if len(self.squares) else np.inf, np.inf),
                np.where(known, self.best[pos] if len(self.squares) else -1, -1))


def build(zmax: np.ndarray, occluder: np.ndarray, pts: np.ndarray, inner: np.ndarray,
          twin: np.ndarray, cells: tuple[np.ndarray, np.ndarray] | list[np.ndarray], g: int,
          scale: float) -> DepthMap | None:
    """The depth map of the occluders (see the module), None if there are none.
    Triangles are numbered as the grid's cells number them (T of them):

    zmax     : (T,) scaled, each triangle's deepest corner
    occluder : (T,) bool, those that may occlude (not edge-on, wholly beyond the near
               plane, of a three-cornered face)
    pts      : (T, 3, 2) mm, projected corners (finite for every occluder)
    inner    : (T, 3) bool, the crossed sides (side k opposite corner k)
    twin     : (T, 3) int64, the triangle across side k (-1 if none, or not on the grid)
    cells    : (triangle, square) (E,) each, the squares of a g x g map over scale mm
               that each triangle covers (padded outward; the pairs' grid's cells, or
               a finer map's occluder_squares; a list is emptied, its arrays
               dropped as soon as they are sorted)
    """
    occ = np.flatnonzero(occluder)
    if not wide(occluder, pts, g, scale):
        return None
    cell = scale / g
    pad = MARGIN * scale
    local = np.full(len(occluder), -1, np.int64)
    local[occ] = np.arange(len(occ))
    tw = twin[occ]
    link = inner[occ] & (tw >= 0) & occluder[np.maximum(tw, 0)]
    rows, ks = np.nonzero(link)
    patch = _components(rows, local[tw[rows, ks]], len(occ)) if len(rows) else \
        np.arange(len(occ))
    _, patch = np.unique(patch, return_inverse=True)
    n_patch = int(np.max(patch)) + 1
    # every (square, occluder) the grid has: the deepest corner, and whether the
    # occluder covers the square's centre by more than the margin
    tri, sq = cells
    if isinstance(cells, list):
        cells.clear()                             # (ours now: freed once sorted)
    mine = occluder[tri]
    if not mine.all():
        tri, sq = tri[mine], sq[mine]
    del mine
    # sorted by (square, patch), a row at a time (a fine map has some ten million
    # entries: each copy of a row costs a hundred megabytes)
    key = np.empty(len(tri), np.int64)
    for lo in range(0, len(tri), CHUNK):
        key[lo:lo + CHUNK] = (sq[lo:lo + CHUNK].astype(np.int64) * n_patch
                              + patch[local[tri[lo:lo + CHUNK]]])
    bits = int(len(occluder)).bit_length()
    if (g * g * n_patch) < (1 << (63 - bits)):
        # the triangle in the low bits, and one sort of plain integers (some ten
        # times faster than argsort, and no gathers by the order after it)
        key <<= bits
        key |= tri
        del tri, sq
        key.sort()
        tri = (key & ((1 << bits) - 1)).astype(np.int32 if bits < 32 else np.int64)
        key >>= bits
    else:
        order = np.argsort(key, kind="stable")
        key.sort()                                # (in place: the same values)
        tri = tri[order]                          # (int32 where the grid's rows are)
        del order, sq
    first = np.ones(len(key), bool)
    first[1:] = key[1:] != key[:-1]
    starts = np.flatnonzero(first)
    del first
    ukey = key[starts]
    # the outlines first: every side of an occluder not joined to another; a
    # (square, patch) an outline passes through is not valid (their keys sorted, and
    # looked up in order: a search in order costs a tenth of one at random)
    bo, bk = np.nonzero(~link)
    p = pts[occ[bo]]
    ends = np.stack([p[np.arange(len(bo)), (bk + 1) % 3], p[np.arange(len(bo)), (bk + 2) % 3]],
                    axis=1)
    del p
    okeys = [np.zeros(0, np.int64)]
    for lo in range(0, len(ends), CHUNK // 4):
        owner, osq = segment_squares(ends[lo:lo + CHUNK // 4], g, scale, pad)
        okeys.append(osq * n_patch + patch[bo[lo + owner]])
    okey = np.sort(np.concatenate(okeys))
    del okeys, ends
    valid = np.ones(len(ukey), bool)
    if len(okey):
        pos = np.minimum(np.searchsorted(okey, ukey), len(okey) - 1)
        valid &= okey[pos] != ukey
        del pos
    # then, of the (square, patch) left only (most a thin patch's outline crosses),
    # whether a triangle covers the square's centre by more than the margin, and
    # the deepest corner of all its triangles there
    counts = np.diff(np.append(starts, len(key)))
    sel = np.flatnonzero(np.repeat(valid, counts))
    # each one's (square, patch): the valid ones in order, each as often as it has
    # entries (what a search of sel among the starts finds, without the search)
    group = np.repeat(np.flatnonzero(valid), counts[valid])
    del counts, starts
    inside = np.zeros(len(sel), bool)
    zk = np.full(len(ukey), -np.inf)
    for lo in range(0, len(sel), CHUNK):          # (corners gathered a chunk at a time)
        e = sel[lo:lo + CHUNK]
        t, q = tri[e], key[e] // n_patch
        inside[lo:lo + CHUNK] = _covers(pts[t], (q // g + 0.5) * cell, (q % g + 0.5) * cell,
                                        pad)
        np.maximum.at(zk, group[lo:lo + CHUNK], zmax.take(t))
    covered = np.zeros(len(ukey), bool)
    covered[group[inside]] = True
    valid &= covered
    del sel, group, inside, covered
    vk, vz = ukey[valid], zk[valid]
    vsq = vk // n_patch
    # per square the least depth, and the first patch (the least number) giving it
    # (vk is sorted: by square, then patch)
    least = np.full(g * g, np.inf)
    np.minimum.at(least, vsq, vz)
    at_least = np.flatnonzero(vz == least[vsq])
    f = np.ones(len(at_least), bool)
    f[1:] = vsq[at_least[1:]] != vsq[at_least[:-1]]
    best = at_least[f]
    del least, at_least, f
    return DepthMap(g, scale, n_patch, vsq[best], vz[best], vk[best] % n_patch, key, tri,
                    pts)


def wide(occluder: np.ndarray, pts: np.ndarray, g: int, scale: float) -> bool:
    """Whether a map of g x g squares is built for the occluders (T,) bool with
    projected corners pts (T, 3, 2) mm: there are some, and they are not too thin
    for its squares (THIN)."""
    occ = np.flatnonzero(occluder)
    return bool(len(occ)) and _width(pts[occ]) >= THIN * scale / g


def fine_size(occluder: np.ndarray, pts: np.ndarray, g: int, scale: float,
              n_items: int) -> int:
    """The side (squares) of the finer map for occluders (T,) bool with projected
    corners pts (T, 3, 2) mm, when the pairs' grid (g a side) is too coarse for them
    and the scene is big enough (n_items items) for one to pay; 0 for none."""
    occ = np.flatnonzero(occluder)
    if n_items < FINE_ITEMS or not len(occ):
        return 0
    width = _width(pts[occ])
    gf = g
    while gf < FINE_MAX and scale / gf > width / FINE_WIDTH:
        gf *= 2
    gf = min(gf, FINE_MAX)
    return gf if gf > g and width >= THIN * scale / gf else 0


def occluder_squares(occ: np.ndarray, pts: np.ndarray, g: int, scale: float,
                     pad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(triangle, square) int32, in order of triangle: every square of a g x g map
    that each occluder occ (k,) sorted (numbers among pts (T, 3, 2) mm, all finite
    there) covers, padded outward by pad (T,) mm, found column by column as
    visgrid.TriangleCells finds them, a chunk of triangles at a time (no rows for
    the pairs: a fine map has ten times the entries of the pairs' grid)."""
    cell = scale / g
    tris, squares = [], []
    for lo in range(0, len(occ), CHUNK // 4):
        o = occ[lo:lo + CHUNK // 4]
        x, y, d = pts[o, :, 0], pts[o, :, 1], pad[o]
        c0, c1 = visgrid._cells(x.min(axis=1) - d, x.max(axis=1) + d, cell, g)
        # (three sides: the fourth of TriangleCells' polygons, a corner to itself,
        # adds a point the first side has, the same bits)
        owner, col, r0, r1 = visgrid._column_spans(x, y, c0, c1, cell, g, d)
        entry, k = visgrid._expand(np.maximum(r1 - r0 + 1, 0))
        tris.append(o[owner[entry]].astype(np.int32))
        squares.append((col[entry] * g + r0[entry] + k).astype(np.int32))
    if not tris:
        return np.zeros(0, np.int32), np.zeros(0, np.int32)
    return np.concatenate(tris), np.concatenate(squares)


def segment_squares(segs: np.ndarray, g: int, scale: float,
                    pad: float) -> tuple[np.ndarray, np.ndarray]:
    """(owner, square) int64, in order of owner: every square of a g x g map the
    segments segs (N, 2, 2) mm pass through, padded outward by pad mm (as
    visgrid.ItemCells finds them, without the rows the pairs need)."""
    cell = scale / g
    x, y = segs[:, :, 0], segs[:, :, 1]
    c0, c1 = visgrid._cells(x.min(axis=1) - pad, x.max(axis=1) + pad, cell, g)
    owner, col, r0, r1 = visgrid._column_spans(x, y, c0, c1, cell, g, pad)
    entry, k = visgrid._expand(np.maximum(r1 - r0 + 1, 0))
    return owner[entry], col[entry] * g + r0[entry] + k


def deeper_items(dm: DepthMap, segs: np.ndarray, zmin: np.ndarray, pad: float) -> np.ndarray:
    """(N,) bool: the items segs (N, 2, 2) mm whose every square of the map (passed
    through, padded outward by pad mm, as visgrid.ItemCells finds them) is known and
    shallower than their nearest point zmin (N,) scaled: hidden whole.  A chunk of
    items at a time."""
    g = dm.g
    out = np.zeros(len(segs), bool)
    for lo in range(0, len(segs), CHUNK // 4):
        owner, sq = segment_squares(segs[lo:lo + CHUNK // 4], g, dm.scale, pad)
        n = len(segs[lo:lo + CHUNK // 4])
        out[lo:lo + n] = deeper(dm, owner, sq, zmin[lo:lo + n], n)
    return out


def _width(p: np.ndarray) -> float:
    """The median width (twice the area over the longest side) of the triangles
    p (k, 3, 2) mm."""
    a, b, c = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 2] - p[:, 1]
    area = np.abs(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])
    longest = np.sqrt(np.maximum(np.maximum((a * a).sum(1), (b * b).sum(1)), (c * c).sum(1)))
    return float(np.median(area / np.maximum(longest, 1e-300)))


def _covers(p: np.ndarray, cx: np.ndarray, cy: np.ndarray, pad: float) -> np.ndarray:
    """(k,) bool: the points (cx, cy) mm lie inside the triangles p (k, 3, 2) mm by
    more than pad (whichever way the triangle turns)."""
    pos = np.ones(len(cx), bool)
    neg = np.ones(len(cx), bool)
    for i in range(3):
        ax, ay = p[:, i, 0], p[:, i, 1]
        ex, ey = p[:, (i + 1) % 3, 0] - ax, p[:, (i + 1) % 3, 1] - ay
        c = (cx - ax) * ey - (cy - ay) * ex
        m = pad * np.hypot(ex, ey)
        pos &= c > m
        neg &= c < -m
    return pos | neg


def deeper(dm: DepthMap, owner: np.ndarray, square: np.ndarray, zmin: np.ndarray,
           n: int) -> np.ndarray:
    """(n,) bool: the owners (0..n-1) whose squares (entries owner, square; owner
    sorted) are all known, and shallower than zmin (n,) scaled: hidden whole."""
    out = np.zeros(n, bool)
    # a chunk of entries at a time, cut where the owner changes (a fine map's
    # triangles have some ten million)
    lo = 0
    while lo < len(owner):
        hi = min(lo + CHUNK * 4, len(owner))
        if hi < len(owner):
            hi = max(int(np.searchsorted(owner, owner[hi], "left")), lo + 1)
            hi = int(np.searchsorted(owner, owner[hi - 1], "right"))
        o = owner[lo:hi]
        first = np.ones(len(o), bool)
        first[1:] = o[1:] != o[:-1]
        starts = np.flatnonzero(first)
        worst = np.maximum.reduceat(dm.depth_at(square[lo:hi]), starts)
        who = o[starts]
        out[who] = zmin[who] > worst * (1 + DEPTH)
        lo = hi
    return out


def hiding(dm: DepthMap, xy: np.ndarray) -> np.ndarray:
    """(k,) int64: for points xy (k, 2) mm in squares the map knows, an occluder of
    the square's patch that covers the point (the one covering it most deeply, to
    be safe against rounding): a triangle that hides what lies there behind the map."""
    if not len(xy):
        return np.zeros(0, np.int64)
    g = dm.g
    col = np.clip(np.floor(xy[:, 0] / dm.cell), 0, g - 1).astype(np.int64)
    row = np.clip(np.floor(xy[:, 1] / dm.cell), 0, g - 1).astype(np.int64)
    sq = col * g + row
    best = dm.at(sq)[1]
    key = np.where(best >= 0, sq * dm.n_patch + best, -1)
    lo = np.searchsorted(dm.keys, key, "left")
    n = np.searchsorted(dm.keys, key, "right") - lo
    pt, k = visgrid._expand(n)
    cand = dm.tris[lo[pt] + k]
    p = dm.pts[cand]
    score = np.full(len(cand), np.inf)
    area = ((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
            - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))
    sign = np.where(area < 0, -1.0, 1.0)
    for i in range(3):
        ax, ay = p[:, i, 0], p[:, i, 1]
        ex, ey = p[:, (i + 1) % 3, 0] - ax, p[:, (i + 1) % 3, 1] - ay
        c = (xy[pt, 0] - ax) * ey - (xy[pt, 1] - ay) * ex
        score = np.minimum(score, -sign * c / np.maximum(np.hypot(ex, ey), 1e-300))
    if not len(cand):
        return np.full(len(xy), -1, np.int64)
    starts = np.concatenate([[0], np.cumsum(n)[:-1]])[n > 0]
    top = np.full(len(xy), -np.inf)
    top[n > 0] = np.maximum.reduceat(score, starts)
    first = np.flatnonzero(score >= top[pt])
    _, at = np.unique(pt[first], return_index=True)
    # (every point of a culled item lies in a known square, so every point has one)
    out = np.full(len(xy), -1, np.int64)
    out[pt[first[at]]] = cand[first[at]]
    return out
