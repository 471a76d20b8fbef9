"""visible_lines(models, view): the pieces of every drawn edge that the eye sees and
those that faces hide -- the line drawing Duerer's woodcut shows (CGPP 3e section
3.2 leaves visibility aside).

    vl = dc.visible_lines([lute, candlestick], dc.View())
    vl.visible, vl.hidden          # two Drawings: pieces of edges, and dots
    vl.visible.segment_params      # (M, 2): where along its edge each piece lies

The rule.  A point P of an edge is hidden when the open segment from the eye (the
origin) to P passes through the inside of a face's triangle (faces triangulated as
render_squares does) at a point X with z >= near: strictly between the eye and P,
and inside the view volume's depth range, as the squares count their hits.  A point
exactly on a triangle's outline is not hidden by it (ties favour visibility),
except on a side it shares with one other triangle of its model lying on the other
side of the line of sight (a diagonal of a face, or the side between two faces the
line crosses rather than grazes): there it is inside, so a closed mesh has no
cracks.  A point in the triangle's plane is not hidden either (X would be P
itself), so a face never hides its own sides nor an edge that lies in its plane; a
face never hides an edge that is one of its sides even when its triangles are not
coplanar.  Edges of no face are hidden and hide nothing.

The arithmetic.  For the triangle V0 V1 V2, with sigma the sign of D = det(V0, V1, V2)
(zero: seen edge-on, it hides nothing), P is hidden exactly when

    e_k(P) = sigma P . (V_i x V_j) > 0   for the sides (1, 2), (2, 0), (0, 1),
    g(P)   = sigma (n . P) - |D| > 0,    n = (V1 - V0) x (V2 - V0), and
    h(P)   = |D| z_P - near sigma (n . P) >= 0:

P projects inside the triangle, lies beyond its plane, and the crossing X = P |D| /
sigma (n . P) is not nearer than the near plane.  Along the clipped edge
P(s) = A + s (B - A), 0 <= s <= 1, each of these is linear in s, so the part a
triangle hides is an open interval of s: an intersection of half-lines, each from
one root f(A) / (f(A) - f(B)).  No division by z, none by anything that can be 0.
The hidden part of the edge is the union of those intervals over the triangles
whose picture-space bounds it crosses (visgrid.py finds them).

float64: the pairs are done vectorized.  A side's e_k is computed from its two
corners only (P . (V_i x V_j), and V_j x V_i is exactly -(V_i x V_j) in floating
point), so the two triangles sharing a side cut an edge at the same bits and a
closed mesh hides without pinholes.  The depth test g is made certain: the edge
counts as behind the plane only where g exceeds a bound on its rounding (so an edge
in a face's plane, whose g is 0 up to rounding, is never hidden by it).  Hidden
intervals closer than TOL (in s) are joined, and pieces shorter than TOL are dropped.
The back faces of a closed surface wholly beyond the near plane are not tested: the
eye is outside it, and a line of sight enters it through a front face before it
leaves through a back one, so they hide nothing more.  Before the pairs are found, a
depth map on the same grid drops the segments, dots and triangles it shows hidden
whole (visocclude.py): the answer is the one testing every pair gives.  Where the
map is not built, a segment between two back faces of a closed surface is first
tested against its own surface's front triangles in its cells only, and dropped
when they cover it whole (_behind): the answer is again unchanged.
exact: the same functions in Fractions, every face tested (visexact.py).
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from . import visgrid, visocclude
from ._typing import Models, Progress
from .depths import norms
from .drawing import Drawing
from .model import Model
from .progress import report
from .render import PRECISIONS, render
from .view import View
from .visscene import BLOCK, Scene, _dot, scaled

#: the pairs' progress: (done, total)
Tick = Callable[[int, int], None]
#: (pairs total, chunks of (items, triangles, pairs looked at), what the map culled)
Chunked = tuple[int, Iterator[tuple[np.ndarray, np.ndarray, int]], "Culled | None"]
#: (item, ends (P, 2, 2) mm, clipped (P, 2), cut (P, 2), params (P, 2), points (P, 2, 3))
Pieces = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]

_U = 2.0 ** -53
#: Hidden intervals of one segment closer than this (a fraction of the clipped
#: segment) are one, and pieces shorter than this are not drawn (float64 only).
TOL = 2.0 ** -36
#: Units of progress(done, total): the render is the first tenth.
PROGRESS_TOTAL = 1000


class Behind(NamedTuple):
    """The segments hidden whole by their own closed surface (Scene.behind_segments;
    scene item numbers), and a triangle hiding each one's start."""

    items: np.ndarray
    triangles: np.ndarray


class Culled(NamedTuple):
    """What the depth map dropped (visocclude.py): the items hidden whole (scene
    item numbers), a triangle hiding each one's first end and one hiding its second
    (the same for a dot), and the triangles hidden whole (scene triangle numbers);
    behind, the segments their own closed surface hides whole (not the map)."""

    items: np.ndarray
    first: np.ndarray
    second: np.ndarray
    triangles: np.ndarray
    behind: Behind | None = None


#: The pairs' grid of the items and triangles kept (None: all): _pair_chunks' grid.
_Grid = Callable[[np.ndarray | None, np.ndarray | None],
                 tuple[visgrid.ItemCells, visgrid.TriangleCells]]

#: Drop the segments their own closed surface hides whole (Scene.behind_segments),
#: where the depth map is not built (the tests turn it off to compare).
BEHIND = True


@dataclass(frozen=True, eq=False)
class VisibleLines:
    """What `visible_lines` answers: the visible and the hidden pieces of every drawn edge.

    In a notebook it shows itself as its picture, the hidden pieces dashed
    (``_repr_svg_``).

    Attributes
    ----------
    visible, hidden : Drawing
        Drawings of the scene (segment_sources, dot_sources: which model); their
        segments the pieces of each drawn edge that are visible or hidden, in order
        of (model, edge, position along the edge), with ``segment_params``; their
        dots the visible and hidden vertices.
    hidden_model, hidden_face : (M_hidden,) int64
        A face (its index in its model's faces) that hides each hidden piece: the
        one hiding its start.
    hidden_dot_model, hidden_dot_face : (K_hidden,) int64
        The same for the hidden dots.
    """

    visible: Drawing
    hidden: Drawing
    hidden_model: np.ndarray
    hidden_face: np.ndarray
    hidden_dot_model: np.ndarray
    hidden_dot_face: np.ndarray

    def _repr_svg_(self) -> str:
        """The visible pieces solid over the hidden ones dashed, for Jupyter."""
        from .picture import drawing_svg
        return drawing_svg(self.visible, hidden=self.hidden)


def visible_lines(models: Models, view: View | None = None, precision: str = "float64",
                  progress: Progress = None, *, cull_back_faces: bool = False) -> VisibleLines:
    """Hidden lines: the visible and the hidden pieces of the scene's drawn edges.

    A point of an edge is hidden when a face of any model lies strictly between the
    eye and the point; ties favour visibility.  Edges are drawn as `render` draws
    them (one model with feature edges: pass ``dc.feature_edges(model)``, whose
    faces are all still there to hide).

    Parameters
    ----------
    models : Model or sequence of Model
        The scene, as `render_squares` takes it.
    view : View, optional
        Default ``View()``.
    precision : {"float64", "exact", "float32"}
        "exact": Fractions, every piece end the exact parameter, correctly rounded;
        "float32" clips in float32 as render() does and decides visibility in float64.
    progress : callable, optional
        ``progress(done, total) -> bool | None``; returning False stops it with
        `Cancelled`.
    cull_back_faces : bool
        Draw only the edges ``render(cull_back_faces=True)`` draws; every face still
        hides (a back face of a closed mesh hides nothing a front face does not).

    Returns
    -------
    VisibleLines

    Raises
    ------
    ValueError
        For a precision not listed.
    TypeError
        When an item of the scene is not a Model.
    Cancelled
        When `progress` returned False.

    Examples
    --------
    >>> import durer_core as dc
    >>> lines = dc.visible_lines(dc.cube(), dc.View())
    >>> len(lines.visible.segments), len(lines.hidden.segments)   # head on: the front face
    (4, 8)
    """
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {', '.join(PRECISIONS)}, got {precision!r}")
    scene = [models] if isinstance(models, Model) else list(models)
    for k, m in enumerate(scene):
        if not isinstance(m, Model):
            raise TypeError(f"visible_lines() needs Models, got {type(m).__name__} at {k}")
    view = View() if view is None else view
    with _small_pages(sum(len(m.edges) for m in scene)):
        report(progress, 0, PROGRESS_TOTAL)
        drawings = [render(m, view, precision=precision, cull_back_faces=cull_back_faces)
                    for m in scene]
        report(progress, PROGRESS_TOTAL // 10, PROGRESS_TOTAL)
        s = Scene(scene, drawings, view)
        if precision == "exact":
            from .visexact import exact_visible_lines
            total, chunks, _ = _pair_chunks(s, exact=True)
            return exact_visible_lines(s, (total, chunks), _ticker(progress))
        del drawings                     # (the scene has what it needs of them)
        s.drawings = None
        tri = _Triangles(s.corners, float(np.ldexp(s.view.near, s.k)), s.tri_inner)
        covered = _float_intervals(s, _pair_chunks(s, exact=False, tri=tri), _ticker(progress),
                                   tri)
        del tri                          # (the assembly's peak is the run's: make room)
        s.drop_triangles()
        out = _assemble(s, covered)
        report(progress, PROGRESS_TOTAL, PROGRESS_TOTAL)
        return out


#: Whether numpy may advise the kernel to back visible_lines' arrays with huge
#: pages (its default for arrays of 4 MB and more).  Off: on the bench's machine (a
#: virtual machine whose kernel compacts memory on the spot to find a huge page,
#: transparent_hugepage/defrag = madvise) a fresh big array cost 1 to 10 ms a
#: megabyte with the advice and under 1 ms without, and the 1e6-edge tubes 22 to
#: 25 s of CPU with it against 16 to 19 s without (docs/benchmarks.md).  Only the
#: speed changes, never an answer.  Only from PAGES_FROM edges on: a smaller scene
#: reuses what memory it frees, and its gathers may gain from the bigger pages.
HUGEPAGES = False
PAGES_FROM = 300_000
_pages_lock = threading.Lock()
_pages_users = [0, True]          # (runs inside _small_pages, numpy's setting before)


@contextmanager
def _small_pages(edges: int) -> Iterator[None]:
    """numpy's huge-page advice off while visible_lines runs on a scene of edges
    edges (HUGEPAGES, PAGES_FROM), restored when the last run at once leaves (runs
    on several threads share one setting)."""
    setter = getattr(getattr(np, "_core", None), "multiarray", None)
    setter = getattr(setter, "_set_madvise_hugepage", None)
    if HUGEPAGES or edges < PAGES_FROM or setter is None:
        yield
        return
    with _pages_lock:
        if _pages_users[0] == 0:
            _pages_users[1] = bool(setter(False))
        _pages_users[0] += 1
    try:
        yield
    finally:
        with _pages_lock:
            _pages_users[0] -= 1
            if _pages_users[0] == 0:
                setter(_pages_users[1])


def _ticker(progress: Progress) -> Tick | None:
    """progress for the pairs: their share (done, total) mapped onto the last 9/10."""
    if progress is None:
        return None
    first = PROGRESS_TOTAL // 10

    def tick(done: int, total: int) -> None:
        report(progress, first + (PROGRESS_TOTAL - first) * done // max(total, 1),
               PROGRESS_TOTAL)
    return tick


# -- the pairs -----------------------------------------------------------------------
def _pair_chunks(s: Scene, exact: bool, tri: _Triangles | None = None) -> Chunked:
    """(pairs total, generator of (items, triangles, pairs looked at) chunks,
    culled): the pairs whose picture-space bounds share a cell and which could hide
    (the triangle not wholly beyond the item).  In float64 only the segments and the
    lonely dots are items, and (given tri) the depth map culls (visocclude.py):
    culled (a Culled, or None) says what it dropped; the items hidden whole have no
    pairs."""
    # (a segment's number among the items used is its number in the scene)
    used = (np.arange(len(s.ends)) if exact else
            np.concatenate([np.arange(s.n_seg), s.n_seg + np.flatnonzero(s.lonely)]))
    view, scale = s.view, s.scale
    c = s.corners
    near = float(np.ldexp(view.near, s.k)) * (1 - 1e-12)
    far = None if view.far is None else float(np.ldexp(view.far, s.k))
    z = c[:, :, 2]
    zmin, zmax = z.min(axis=1), z.max(axis=1)
    slack = 8 * _U * np.maximum(np.abs(zmin), np.abs(zmax))
    keep = zmax + slack >= near
    if far is not None:
        keep &= zmin - slack <= far
    if not exact:                    # (the exact oracle tests every face, literally)
        keep &= ~s.tri_redundant
        if tri is not None:          # seen edge-on: hides nothing
            keep &= tri.live
    idx = np.flatnonzero(keep)
    front = zmin[idx] >= near
    boxes = np.zeros((len(idx), 4))
    pad_tri = np.zeros(len(idx))
    pts = np.full((len(idx), 3, 2), np.nan)
    with np.errstate(all="ignore"):
        w, h = view.width, view.ymax - view.ymin
        for sel in (front, ~front):
            if not sel.any():
                continue
            rows = idx[sel]
            if sel is front:
                # the corners' projections, once: the bounds and the corners both
                zc = c[rows, :, 2]
                xp, yp = c[rows, :, 0] / zc, c[rows, :, 1] / zc
                del zc
                xlo, xhi, ylo, yhi, bigp = visgrid.front_bounds(xp, yp)
            else:
                xlo, xhi, ylo, yhi, bigp = visgrid.crossing_bounds(c[rows], near)
            pad = scale * (64 * _U * (bigp + _reach(view)) / w) + 1e-9 * scale
            if exact:
                pad = pad * 1e3 + 1e-7 * scale
            bx = np.stack([scale * (1 - (xhi - view.xmin) / w) - pad,
                           scale * (1 - (xlo - view.xmin) / w) + pad,
                           scale * (ylo - view.ymin) / h - pad,
                           scale * (yhi - view.ymin) / h + pad], axis=1)
            boxes[sel] = bx
            pad_tri[sel] = pad
            if sel is front:
                pts[sel] = np.stack([scale * (1 - (xp - view.xmin) / w),
                                     scale * (yp - view.ymin) / h], axis=2)
                del xp, yp
        boxes = np.nan_to_num(boxes, nan=0.0, posinf=2 * scale, neginf=-scale)
        # corners far off the picture: the box (clamped) does instead
        pts[~(np.abs(pts) < 1e6 * scale).all(axis=(1, 2))] = np.nan
    # only what overlaps the picture square can hide what is drawn in it
    onscreen = ((boxes[:, 1] >= 0) & (boxes[:, 0] <= scale) & (boxes[:, 3] >= 0)
                & (boxes[:, 2] <= scale))
    idx, boxes = idx[onscreen], np.clip(boxes[onscreen], 0.0, scale)
    pad_items = 1e-9 * scale * (1e3 if exact else 1)
    g = visgrid.grid_size(boxes, len(used), scale)
    # depths as fractions below 1/2 of the scene's range, triangles' nearest rounded
    # down and items' farthest rounded up, so that a cell's triangles sort nearest
    # first and each item meets only those that reach nearer than it (conservative)
    tz = zmin[idx] - slack[idx]
    iz = scaled(np.maximum(s.A[used, 2], s.B[used, 2]), s.k)
    lo_z = min(float(np.min(tz, initial=0.0)), float(np.min(iz, initial=0.0)))
    hi_z = max(float(np.max(tz, initial=1.0)), float(np.max(iz, initial=1.0)))
    span: float = (hi_z - lo_z) or 1.0
    levels = 2.0 ** 26
    tq = np.clip(np.floor((tz - lo_z) / span * levels) - 1, 0, levels) / (2 * levels + 4)
    pts, pad_tri = pts[onscreen], pad_tri[onscreen]

    def grid(keep_items: np.ndarray | None,
             keep_tris: np.ndarray | None) -> tuple[visgrid.ItemCells, visgrid.TriangleCells]:
        # the pairs' grid of the items and triangles kept (all for None), numbered
        # as they are among all: the entries of the whole grid's without() them, in
        # the same order (made after a fine map's culling, the grid of what it left
        # costs a fifth of the whole one's time and memory at 1e6 edges)
        if keep_items is None:
            ic = visgrid.ItemCells(s.ends[used], g, scale, pad_items)
        else:
            rows = np.flatnonzero(keep_items)
            ic = visgrid.ItemCells(s.ends[used[rows]], g, scale, pad_items)
            ic.pack[0] = rows[ic.pack[0]]
        if keep_tris is None:
            tc = visgrid.TriangleCells(boxes, pts, g, scale, pad_tri, tq)
        else:
            rows = np.flatnonzero(keep_tris)
            tc = visgrid.TriangleCells(boxes[rows], pts[rows], g, scale, pad_tri[rows],
                                       tq[rows])
            tc.pack[0] = rows[tc.pack[0]]
            tc.depth = tq
        return ic, tc

    culled, fine = None, False
    if not exact and tri is not None and visocclude.ENABLED:
        items, cells, culled, fine = _cull(s, tri, used, idx, pts, zmin[idx] - slack[idx],
                                           grid, g, pad_tri, pad_items)
    else:
        items, cells = grid(None, None)
    behind = None
    # (where the map is built on the pairs' grid it culls most of them already, and
    # what is left, at the outlines, costs more to drop than its pairs do: measured
    # on the sphere and Spot; a fine map, for thin tubes, leaves most of them)
    if not exact and tri is not None and BEHIND and (culled is None or fine):
        mask, comp = s.behind_segments(tri.live)
        if mask.any():
            items, behind = _behind(s, tri, (mask, comp), culled, items, cells,
                                    (idx, boxes, g))
    grids = [items]
    if behind is not None:
        # the dots all of whose segments were dropped so are items of their own (a
        # segment the map culled names its ends hidden)
        dropped = np.zeros(s.n_seg, bool)
        dropped[behind.items] = True
        extra = s.n_seg + np.flatnonzero(s.lonely_without(dropped) & ~s.lonely)
        if len(extra):
            more = visgrid.ItemCells(s.ends[extra], g, scale, pad_items)
            more.pack[0] += len(used)
            grids.append(more)
            used = np.concatenate([used, extra])
    iz = scaled(np.maximum(s.A[used, 2], s.B[used, 2]), s.k)
    iq = np.clip(np.ceil((iz - lo_z) / span * levels) + 1, 0, levels) / (2 * levels + 4)
    # one gather per side of a pair: the boxes, and how deep each reaches (a triangle
    # wholly beyond the item's farthest point cannot hide it)
    e = s.ends[used]
    ibox = np.stack([np.minimum(e[:, 0, 0], e[:, 1, 0]) - pad_items,
                     np.maximum(e[:, 0, 0], e[:, 1, 0]) + pad_items,
                     np.minimum(e[:, 0, 1], e[:, 1, 1]) - pad_items,
                     np.maximum(e[:, 0, 1], e[:, 1, 1]) + pad_items,
                     iz * (1 + 1e-9 if exact else 1 + 8 * _U)])
    tbox = np.ascontiguousarray(np.concatenate([boxes, (zmin[idx] - slack[idx])[:, None]],
                                               axis=1).T)
    # in float32, rounded outward (lows down, highs up; the triangles' depth down and
    # the items' up): a pair they reject the float64 boxes reject too, and gathering
    # half the bytes for every pair sharing a cell is most of the test's cost
    ibox = _outward32(ibox, (False, True, False, True, True))
    tbox = _outward32(tbox, (False, True, False, True, False))
    founds = [visgrid.count_pairs(gr, cells, iq) for gr in grids]
    total = sum(int(f[1].sum()) for f in founds)

    def chunks() -> Iterator[tuple[np.ndarray, np.ndarray, int]]:
        # (rows of numbers, gathered along each row: contiguous arithmetic)
        for gr, found in zip(grids, founds, strict=True):
            for it, t, looked in visgrid.pairs(gr, cells, found):
                ok = _box_test(ibox.take(it, axis=1), tbox.take(t, axis=1))
                yield used.take(it[ok]), idx.take(t[ok]), looked
    if behind is not None:
        z = np.zeros(0, np.int64)
        culled = (Culled(z, z, z, z) if culled is None else culled)._replace(behind=behind)
    return total, chunks(), culled


def _outward32(rows: np.ndarray, up: tuple[bool, ...]) -> np.ndarray:
    """(r, k) float32: the rows (r, k) float64 rounded up where up[i], else down."""
    out = rows.astype(np.float32)
    for i, u in enumerate(up):
        f = out[i]
        bad = np.flatnonzero(f < rows[i] if u else f > rows[i])
        f[bad] = np.nextafter(f[bad], np.float32(np.inf if u else -np.inf))
    return out


def _overlap(ends: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """(k,) bool: the picture boxes of the segments ends (k, 2, 2) mm and boxes (k, 4)
    (xlo, xhi, ylo, yhi; padded) overlap."""
    x0, x1, y0, y1 = ends[:, 0, 0], ends[:, 1, 0], ends[:, 0, 1], ends[:, 1, 1]
    return ((boxes[:, 0] <= np.maximum(x0, x1)) & (boxes[:, 1] >= np.minimum(x0, x1))
            & (boxes[:, 2] <= np.maximum(y0, y1)) & (boxes[:, 3] >= np.minimum(y0, y1)))


def _box_test(ib: np.ndarray, tb: np.ndarray) -> np.ndarray:
    """(k,) bool: the triangle reaches nearer than the item's farthest point and
    their picture boxes overlap (ib, tb (5, k): xlo, xhi, ylo, yhi, depth)."""
    ok = tb[4] < ib[4]
    ok &= (tb[0] <= ib[1]) & (tb[1] >= ib[0])
    ok &= (tb[2] <= ib[3]) & (tb[3] >= ib[2])
    return ok


def _behind(s: Scene, tri: _Triangles, behind: tuple[np.ndarray, np.ndarray],
            culled: Culled | None, items: visgrid.ItemCells, cells: visgrid.TriangleCells,
            grid: tuple[np.ndarray, np.ndarray, int]) -> tuple[visgrid.ItemCells, Behind | None]:
    """Drop from the grid the segments their own closed surface hides whole, each
    with a triangle hiding its start.  The candidates (behind: Scene.behind_segments's
    mask and surfaces; those the map culled are gone already) are tested against the
    front triangles of their own surface in the cells they pass through only, a few
    each; those whose intervals, joined as _runs joins them, cover the whole segment
    are dropped (the full set of pairs would cover it too: the answer is unchanged).
    The others (a surface that passes through itself, rounding at a grazing
    outline) keep their pairs.  grid: the grid's triangles' scene numbers (T',) and
    picture boxes (T', 4) mm, and G."""
    mask, comp = behind
    idx, boxes, g = grid
    cand = mask.copy()
    if culled is not None:
        cand[culled.items[culled.items < s.n_seg]] = False
    if not cand.any():
        return items, None
    # the candidates' cells (entries in order of item: a segment's number among the
    # items is its number in the scene)
    own = np.flatnonzero(cand[np.minimum(items.pack[0], s.n_seg - 1)]
                         & (items.pack[0] < s.n_seg))
    it_e = items.pack[0, own].astype(np.int64)
    gg = g * g
    # the grid's entries there of the front triangles of those surfaces, by
    # (surface, cell), and the run of them in each candidate's cell
    wanted = np.zeros(int(s.tri_comp.max()) + 1, bool)
    wanted[comp[cand]] = True
    mine = wanted[s.tri_comp] & ~s.tri_redundant & tri.live
    there = np.zeros(gg, bool)
    there[items.key[own]] = True
    front = np.flatnonzero(there[cells.keys] & mine.take(idx).take(cells.pack[0]))
    tl = cells.pack[0].take(front).astype(np.int64)         # the grid's numbering
    key = s.tri_comp.take(idx.take(tl)) * gg + cells.keys[front]
    key, order = visgrid.stable_sort(key)
    tl = tl[order]
    del front, order, there
    want = comp[it_e] * gg + items.key[own]
    lo = np.searchsorted(key, want, "left")
    per = np.searchsorted(key, want, "right") - lo
    ab = _scaled_ends(s)
    near = float(np.ldexp(s.view.near, s.k))
    got: list[list[np.ndarray]] = [[], [], [], []]
    ends = np.cumsum(per)
    a = 0
    while a < len(own):
        # entries up to about CHUNK pairs, cut where the item changes
        base = int(ends[a - 1]) if a else 0
        b = max(a + 1, int(np.searchsorted(ends, base + visgrid.CHUNK, side="right")))
        while b < len(own) and it_e[b] == it_e[b - 1]:
            b += 1
        e, pos = visgrid._expand(per[a:b])
        e += a
        i, t = it_e[e], tl[lo[e] + pos]
        ok = _overlap(s.ends[i], boxes[t])        # (dropping more would only keep more)
        i2, t2, l2, h2 = _hide(s, tri, ab, near, i[ok], idx.take(t[ok]))
        for lst, arr in zip(got, _runs(i2, l2, h2, t2, TOL), strict=True):
            lst.append(arr)
        a = b
    if not got[0]:
        return items, None
    item, rlo, rhi, t = (np.concatenate(x) for x in got)
    # covered: one run per item, from the start to the end (as _assemble rounds them)
    one = np.ones(len(item), bool)
    one[1:] = item[1:] != item[:-1]
    one[:-1] &= item[1:] != item[:-1]
    whole = one & (rlo <= TOL) & (rhi >= 1 - TOL)
    item, t = item[whole], t[whole]
    sure = np.zeros(len(s.ends), bool)
    sure[item] = True
    return items.without(sure[items.pack[0]]), Behind(item, t)


def _cull(s: Scene, tri: _Triangles, used: np.ndarray, idx: np.ndarray, pts: np.ndarray,
          tz: np.ndarray, grid: _Grid, g: int, pad: np.ndarray,
          pad_items: float) -> tuple[visgrid.ItemCells, visgrid.TriangleCells,
                                     Culled | None, bool]:
    """The pairs' grid less what the depth map says is hidden whole: the items
    (returned as culled, with a triangle hiding each one's ends) and the triangles
    (which then hide nothing more).

    used : (N,) the items' numbers in the scene; idx, pts (T', 3, 2) mm, tz (T',)
    scaled nearest depth (rounded down): the triangles on the grid; grid(keep_items,
    keep_tris) makes the pairs' grid of those kept ((N,), (T',) bool; None: all)."""
    near = float(np.ldexp(s.view.near, s.k))
    # the grid's own numbering of its triangles (idx), throughout
    loc = np.full(len(s.corners), -1, np.int64)
    loc[idx] = np.arange(len(idx))
    z = s.corners[idx, :, 2]
    occluder = tri.live[idx] & (z.min(axis=1) >= near) & (s.tri_face_size[idx] == 3)
    occluder &= np.isfinite(pts).all(axis=(1, 2))
    tw = s.tri_twin[idx]
    twin = np.where(tw >= 0, loc[np.maximum(tw, 0)], -1)
    items = cells = None
    dm = None
    if visocclude.wide(occluder, pts, g, s.scale):
        # (the coarse map is made from the grid's own cells)
        items, cells = grid(None, None)
        dm = visocclude.build(z.max(axis=1), occluder, pts, s.tri_inner[idx], twin,
                              (cells.pack[0], cells.keys), g, s.scale)
    fine = None
    if dm is None:
        # too thin for the pairs' grid: a finer map, where it pays (visocclude.FINE_*)
        gf = visocclude.fine_size(occluder, pts, g, s.scale, len(used))
        if gf:
            fine = list(visocclude.occluder_squares(np.flatnonzero(occluder), pts, gf,
                                                    s.scale, pad))
            # (build takes the list's arrays: a hundred megabytes at 1e6 edges)
            dm = visocclude.build(z.max(axis=1), occluder, pts, s.tri_inner[idx], twin,
                                  fine, gf, s.scale)
    del loc, z, tw, twin
    if dm is None:
        if items is None or cells is None:
            items, cells = grid(None, None)
        return items, cells, None, False
    iz = scaled(np.minimum(s.A[used, 2], s.B[used, 2]), s.k)
    if fine is None:
        assert items is not None and cells is not None     # (the coarse map's grid)
        gone = visocclude.deeper(dm, items.pack[0], items.key, iz, len(used))
        # the cells' entries are in order of cell: the triangles' rows, grouped, first
        order = visgrid.stable_argsort(cells.pack[0])
        hid_t = visocclude.deeper(dm, cells.pack[0, order], cells.keys[order], tz, len(idx))
        del order
    else:
        # (from the map's own entries, which only the occluders have: the other
        # triangles are kept; then only those hiding() reads are kept)
        hid_t = dm.deeper_triangles(tz)
        dm.keep_best()
        gone = visocclude.deeper_items(dm, s.ends[used], iz, pad_items)
    k = used[gone]
    # a triangle hiding each end, found once per vertex (an end clipping made is its own)
    ev = s.end_vertex[np.minimum(k, s.n_seg - 1)] if s.n_seg else np.zeros((len(k), 2), np.int64)
    ev = np.where((k < s.n_seg)[:, None], ev, s.vertex[k][:, None])
    who = np.where(ev >= 0, s.model[k][:, None] * s.n_vertex + ev,
                   -1 - (2 * np.arange(len(k))[:, None] + np.arange(2)))
    _, first, back = np.unique(who.ravel(), return_index=True, return_inverse=True)
    t_end = idx[visocclude.hiding(dm, s.ends[k].reshape(-1, 2)[first])[back].reshape(-1, 2)]
    fine_map = dm.g != g
    del dm
    if items is None or cells is None:
        items, cells = grid(~gone, ~hid_t)
    else:
        items = items.without(gone[items.pack[0]])
        cells = cells.without(hid_t[cells.pack[0]])
    return items, cells, Culled(k, t_end[:, 0], t_end[:, 1], idx[hid_t]), fine_map


def _reach(view: View) -> float:
    return max(abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))


# -- float64 -------------------------------------------------------------------------
class _Triangles:
    """Per triangle, sigma-signed, one row per number (so that gathering a row for
    many pairs reads it contiguously): sides (9, T), the side vectors C0, C1, C2
    (three rows each); inner (T,) uint8, whether each side is crossed (bit k for
    side k); depth
    (9, T), the normal N (three rows), its rounding's weights W (|a| x |b| + |n|,
    componentwise; three rows), |D|, its error bound ED, and whether the triangle
    reaches nearer than the near plane (0 or 1); live (T,), not seen edge-on."""

    def __init__(self, corners: np.ndarray, near: float, inner: np.ndarray) -> None:
        t = len(corners)
        self.sides = np.empty((9, t))
        self.depth = np.empty((9, t))
        self.live = np.empty(t, bool)
        # a block of triangles at a time: the same numbers row by row, and the
        # temporaries small enough to be reused (at 1e6 edges, whole-size ones
        # came to a gigabyte of fresh memory)
        for lo in range(0, t, BLOCK):
            self._fill(corners[lo:lo + BLOCK], near, slice(lo, lo + BLOCK))
        # which sides are crossed, as bits 0, 1, 2 of one byte
        self.inner = (inner.astype(np.uint8) << np.arange(3, dtype=np.uint8)).sum(
            axis=1, dtype=np.uint8)

    def _fill(self, corners: np.ndarray, near: float, rows: slice) -> None:
        """The columns rows of sides, depth and live from these triangles' corners."""
        v0, v1, v2 = corners[:, 0], corners[:, 1], corners[:, 2]
        a, b = v1 - v0, v2 - v0
        n = np.cross(a, b)
        w = np.abs(n) + _abs_cross(a, b)
        d = _dot(n, v0)
        ed = 8 * _U * _dot(np.abs(v0), w)
        sigma = np.sign(d)
        sigma[np.abs(d) <= ed] = 0              # edge-on: hides nothing
        sg = sigma[:, None]
        for k, (p, q) in enumerate(((v1, v2), (v2, v0), (v0, v1))):
            self.sides[3 * k:3 * k + 3, rows] = (sg * np.cross(p, q)).T
        self.depth[0:3, rows] = (sg * n).T
        self.depth[3:6, rows] = w.T
        self.depth[6, rows] = np.abs(d)
        self.depth[7, rows] = ed
        self.depth[8, rows] = corners[:, :, 2].min(axis=1) < near
        self.live[rows] = sigma != 0


def _abs_cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(k, 3): |a_y b_z| + |a_z b_y|, ...: the terms of a x b, summed in magnitude."""
    aa, bb = np.abs(a), np.abs(b)
    return np.stack([aa[:, 1] * bb[:, 2] + aa[:, 2] * bb[:, 1],
                     aa[:, 2] * bb[:, 0] + aa[:, 0] * bb[:, 2],
                     aa[:, 0] * bb[:, 1] + aa[:, 1] * bb[:, 0]], axis=1)


def _hide(s: Scene, tri: _Triangles, ab: np.ndarray, near: float, it: np.ndarray,
          t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(item, triangle, lo, hi) (k,): the pairs (it, t) (k,) whose triangle hides the
    nonempty interval (lo, hi) of the item's s, the others (and own()) dropped; ab
    (6, N) the items' scaled ends A, B, a row per coordinate."""
    tc, tg, tin = tri.sides, tri.depth, tri.inner
    q, c, inn = ab.take(it, axis=1), tc.take(t, axis=1), tin.take(t)
    a, b = q[:3], q[3:]
    lo, hi = np.zeros(len(it)), np.ones(len(it))
    alive = np.ones(len(it), bool)
    for k in range(3):
        cs = c[3 * k:3 * k + 3]
        lo, hi, _, _ = _cut(_dot3(a, cs), _dot3(b, cs), lo, hi, alive,
                            (inn & (1 << k)) > 0)
    alive &= lo < hi
    rows = np.flatnonzero(alive)
    it, t, lo, hi = it.take(rows), t.take(rows), lo.take(rows), hi.take(rows)
    a, b = a.take(rows, axis=1), b.take(rows, axis=1)
    p = tg.take(t, axis=1)
    alive = np.ones(len(it), bool)
    n, w, d, ed = p[0:3], p[3:6], p[6], p[7]
    na, nb = _dot3(a, n), _dot3(b, n)
    ga = na - d - (8 * _U * _dot3(np.abs(a), w) + ed)
    gb = nb - d - (8 * _U * _dot3(np.abs(b), w) + ed)
    lo, hi, _, _ = _cut(ga, gb, lo, hi, alive)
    cross = p[8] > 0
    if cross.any():
        ha = np.where(cross, d * a[2] - near * na, 1.0)
        hb = np.where(cross, d * b[2] - near * nb, 1.0)
        lo, hi, _, _ = _cut(ha, hb, lo, hi, alive, closed=True)
    alive &= lo < hi
    rows = np.flatnonzero(alive)
    it, t, lo, hi = it[rows], t[rows], lo[rows], hi[rows]
    mine = s.own(it, t)
    keep = ~mine
    return it[keep], t[keep], lo[keep], hi[keep]


def _scaled_ends(s: Scene) -> np.ndarray:
    """(6, N): the items' ends A, B times 2**k, a row per coordinate (made once a
    scene: _behind and the pairs both read them)."""
    if s.scaled_ends is None:
        ab = np.empty((6, len(s.A)))
        for k, p in enumerate((s.A, s.B)):     # (straight into the rows)
            if -1000 < s.k < 1000:             # (as visscene.scaled: the same bits)
                np.multiply(p.T, 2.0 ** s.k, out=ab[3 * k:3 * k + 3])
            else:
                ab[3 * k:3 * k + 3] = np.ldexp(p.T, s.k)
        s.scaled_ends = ab
    return s.scaled_ends


def _float_intervals(s: Scene, chunked: Chunked, tick: Tick | None,
                     tri: _Triangles) -> list[np.ndarray]:
    """(item, lo, hi, triangle) of every nonempty interval of s that a triangle
    hides, in float64 (pairs that never hide, own(), dropped); the items culled
    hidden whole (chunked's third part) as the interval (0, 1)."""
    total, chunks, culled = chunked
    near = float(np.ldexp(s.view.near, s.k))
    tc, tg, tin = tri.sides, tri.depth, tri.inner
    ab = _scaled_ends(s)
    out: list[list[np.ndarray]] = [[], [], [], []]
    ends: list[list[np.ndarray]] = [[], []]
    behind = None if culled is None else culled.behind
    if culled is not None:
        k, t_a, t_b = culled.items, culled.first, culled.second
        out[0].append(k)
        out[1].append(np.zeros(len(k)))
        out[2].append(np.ones(len(k)))
        out[3].append(t_a)
        # their vertices at unclipped ends are hidden (they lie behind the map too)
        seg = np.flatnonzero(k < s.n_seg)
        for j, tj in enumerate((t_a, t_b)):
            rows = seg[s.end_vertex[k[seg], j] >= 0]
            ends[0].append(s.model[k[rows]] * s.n_vertex + s.end_vertex[k[rows], j])
            ends[1].append(tj[rows])
    if behind is not None:                    # hidden whole by their own surface
        out[0].append(behind.items)
        out[1].append(np.zeros(len(behind.items)))
        out[2].append(np.ones(len(behind.items)))
        out[3].append(behind.triangles)
    known = np.zeros(len(s.models) * s.n_vertex, bool)     # hidden vertices found
    done = 0
    for it, t, looked in chunks:              # (edge-on triangles were never paired)
        it, t, lo, hi = _hide(s, tri, ab, near, it, t)
        # a segment end strictly inside what the triangle hides is a hidden vertex
        # (the hidden set is open: then the interval reaches the end)
        # (once per vertex: behind a crowd of faces, each would name it again)
        for end, at in enumerate((lo == 0, hi == 1)):
            seg = at & (it < s.n_seg)
            rows = np.flatnonzero(seg)
            if len(rows):
                ev = s.end_vertex[it[rows], end]
                key = s.model[it[rows]] * s.n_vertex + ev
                rows, key = rows[ev >= 0], key[ev >= 0]
                new = ~known[key]
                rows, key = rows[new], key[new]
                q = scaled(s.A[it[rows]] if end == 0 else s.B[it[rows]], s.k)
                strict = _strictly_inside(q, tc.take(t[rows], axis=1), tin.take(t[rows]),
                                          tg.take(t[rows], axis=1), near)
                key, first = np.unique(key[strict], return_index=True)
                known[key] = True
                ends[0].append(key)
                ends[1].append(t[rows[strict][first]])
        # joined at once: an item's pairs come mostly in one chunk, and a line behind
        # a crowd of faces would otherwise keep one interval per face
        for lst, arr in zip(out, _runs(it, lo, hi, t, TOL), strict=True):
            lst.append(arr)
        done += looked
        if tick is not None:
            tick(done, total)
    joined = [np.concatenate(x) if x else np.zeros(0) for x in out]
    del out
    item, lo, hi, t = joined
    # the hidden vertices at segment ends join the lonely dots as dot items
    key = np.concatenate(ends[0]) if ends[0] else np.zeros(0, np.int64)
    tt = np.concatenate(ends[1]) if ends[1] else np.zeros(0, np.int64)
    order = visgrid.stable_argsort(s.dot_key)
    pos = np.searchsorted(s.dot_key[order], key)
    pos = np.minimum(pos, max(len(order) - 1, 0))
    hit = (s.dot_key[order][pos] == key) if len(order) else np.zeros(0, bool)
    d_item = s.n_seg + order[pos[hit]]
    return [np.concatenate([item.astype(np.int64), d_item]), np.concatenate([lo, np.zeros(len(d_item))]),
            np.concatenate([hi, np.ones(len(d_item))]),
            np.concatenate([t.astype(np.int64), tt[hit]])]


def _dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(k,): a . b for a, b (3, k), one row per coordinate, summed x + y + z in that
    order as visscene._dot does (so the two triangles sharing a side still get
    exactly opposite values)."""
    out = a[0] * b[0]
    tmp = a[1] * b[1]
    out += tmp
    np.multiply(a[2], b[2], out=tmp)
    out += tmp
    return out


def _strictly_inside(q: np.ndarray, sides: np.ndarray, inner: np.ndarray,
                     depth: np.ndarray, near: float) -> np.ndarray:
    """(k,) bool: the points q (k, 3, scaled) are hidden by the triangles whose rows
    of _Triangles are sides (9, k), inner (k,) and depth (9, k): every function
    strictly positive (>= 0 across an inner diagonal, and for the near plane)."""
    qt = np.ascontiguousarray(q.T)
    ok = np.ones(len(q), bool)
    for k in range(3):
        e = _dot3(qt, sides[3 * k:3 * k + 3])
        ok &= np.where((inner & (1 << k)) > 0, e >= 0, e > 0)
    na = _dot3(qt, depth[0:3])
    ok &= na - depth[6] - (8 * _U * _dot3(np.abs(qt), depth[3:6]) + depth[7]) > 0
    ok &= (depth[8] == 0) | (depth[6] * q[:, 2] - near * na >= 0)
    return ok


def _cut(fa: np.ndarray, fb: np.ndarray, lo: np.ndarray, hi: np.ndarray, alive: np.ndarray,
         closed: bool | np.ndarray = False
         ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Intersect the intervals (lo, hi) of s with {f(s) > 0} (>= 0 where closed: a
    bool or (k,) bool), f linear with f(0) = fa and f(1) = fb; alive (in place) loses
    the empty ones.  lo and hi (0 <= lo, hi <= 1) are updated in place and
    returned, with whether fa and fb are positive."""
    if closed is True or closed is False:
        pa, pb = (fa >= 0, fb >= 0) if closed else (fa > 0, fb > 0)
    else:
        pa = np.where(closed, fa >= 0, fa > 0)
        pb = np.where(closed, fb >= 0, fb > 0)
    alive &= pa | pb
    # the root fa / (fa - fb) where f changes sign (1 elsewhere, never used); where
    # it rises there lo = max(lo, root), where it falls hi = min(hi, root): as
    # max(lo, 0) = lo and min(hi, 1) = hi, the same numbers as taking 0 and 1 there
    r = fa - fb
    np.copyto(r, 1.0, where=pa == pb)
    with np.errstate(invalid="ignore", divide="ignore"):
        np.divide(fa, r, out=r)
    np.maximum(lo, r, out=lo, where=pb > pa)
    np.minimum(hi, r, out=hi, where=pa > pb)
    return lo, hi, pa, pb


def _runs(item: np.ndarray, lo: np.ndarray, hi: np.ndarray, tri: np.ndarray, tol: float
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Join each item's intervals into runs: (item, lo, hi, the triangle hiding the
    run's start, to 2**-40) per run, sorted by item then lo; intervals closer than tol
    join."""
    if not len(item):
        z = np.zeros(0)
        return item.astype(np.int64), z, z, item.astype(np.int64)
    order = _order(item, lo)
    item, lo, hi, tri = item[order].astype(np.int64), lo[order], hi[order], tri[order]
    # a running maximum of hi within each item, on integers: item in the high bits,
    # hi in 2**-40 steps below (tol is coarser, so the rounding cannot matter)
    q = np.floor(hi * 2.0 ** 40).astype(np.int64) + (item << 41)
    run_max = np.maximum.accumulate(q)
    prev = np.empty_like(run_max)
    prev[0] = -1
    prev[1:] = run_max[:-1]
    start = np.ones(len(item), bool)
    start[1:] = (item[1:] != item[:-1]) | (
        lo[1:] > (prev[1:] - (item[1:] << 41)) * 2.0 ** -40 + tol)
    first = np.flatnonzero(start)
    return (item[first], np.minimum.reduceat(lo, first), np.maximum.reduceat(hi, first),
            tri[first])


def _order(item: np.ndarray, lo: np.ndarray) -> np.ndarray:
    """(k,) the order by item, then lo.  Where the items come grouped in order (as
    each chunk's pairs do), one sort of an integer key: the item's rank in the high
    bits, lo in 2**-40 steps below (ties within a step in any order: tol is coarser,
    and _runs takes each run's least lo); else lexsort."""
    if len(item) > 1 and bool((item[1:] >= item[:-1]).all()):
        rank = np.zeros(len(item), np.int64)
        np.cumsum(item[1:] != item[:-1], out=rank[1:])
        if rank[-1] < 2 ** 22:
            return np.argsort((rank << 41) + np.floor(lo * 2.0 ** 40).astype(np.int64))
    return np.lexsort((lo, item))


def _assemble(s: Scene, covered: list[np.ndarray]) -> VisibleLines:
    """The pieces and dots from covered, _float_intervals' list (emptied: the
    assembly is the run's peak, and each copy of those rows is some 60 MB at 1e6)."""
    item, lo, hi, tri = covered
    covered.clear()
    is_dot = item >= s.n_seg
    d_item, d_tri = item[is_dot], tri[is_dot]
    item, lo, hi, tri = item[~is_dot], lo[~is_dot], hi[~is_dot], tri[~is_dot]
    del is_dot
    ritem, rlo, rhi, rtri = _runs(item, lo, hi, tri, TOL)
    del item, lo, hi, tri
    rlo = np.where(rlo <= TOL, 0.0, rlo)
    rhi = np.where(rhi >= 1 - TOL, 1.0, rhi)
    keep = rhi - rlo > TOL
    ritem, rlo, rhi, rtri = ritem[keep], rlo[keep], rhi[keep], rtri[keep]
    # visible pieces: before each run (from the previous run's end or 0), and after
    # the last run of each item; items with no run are visible whole
    first = np.ones(len(ritem), bool)
    first[1:] = ritem[1:] != ritem[:-1]
    last = np.ones(len(ritem), bool)
    last[:-1] = ritem[1:] != ritem[:-1]
    prev_hi = np.where(first, 0.0, np.roll(rhi, 1))
    # (a mask, not setdiff1d: its two hash uniques cost 1.3 s at 1e6 pieces)
    has_run = np.zeros(s.n_seg, bool)
    has_run[ritem] = True
    whole = np.flatnonzero(~has_run)
    v_item = np.concatenate([ritem, ritem[last], whole])
    v0 = np.concatenate([prev_hi, rhi[last], np.zeros(len(whole))])
    v1 = np.concatenate([rlo, np.ones(int(last.sum())), np.ones(len(whole))])
    ok = v1 - v0 > TOL
    v_item, v0, v1 = v_item[ok], v0[ok], v1[ok]
    order = np.lexsort((v0, v_item))
    visible = _pieces(s, v_item[order], v0[order], v1[order])
    hidden = _pieces(s, ritem, rlo, rhi)
    # dots
    n_dot = len(s.ends) - s.n_seg
    dot_hidden = np.zeros(n_dot, bool)
    dot_hidden[d_item - s.n_seg] = True
    face_of = np.full(n_dot, -1, np.int64)
    face_of[d_item - s.n_seg] = d_tri
    vis_d, hid_d = np.flatnonzero(~dot_hidden), np.flatnonzero(dot_hidden)
    vis = _drawing(s, visible, vis_d)
    hid = _drawing(s, hidden, hid_d)
    ht = face_of[hid_d]
    return VisibleLines(vis, hid, s.tri_model[rtri], s.tri_face[rtri], s.tri_model[ht],
                        s.tri_face[ht])


def _pieces(s: Scene, item: np.ndarray, s0: np.ndarray, s1: np.ndarray) -> Pieces:
    """The pieces item[i] from s0[i] to s1[i] (along the clipped segment): (item,
    ends (P, 2, 2) mm, clipped (P, 2), cut (P, 2), params (P, 2), points (P, 2, 3))."""
    # (gathers are copies already; the points gathered straight into their rows)
    ends = s.ends[item]
    clipped = s.clipped[item]
    p = s.params[item]
    pts = np.empty((len(item), 2, 3))
    np.take(s.A, item, axis=0, out=pts[:, 0], mode="clip")
    np.take(s.B, item, axis=0, out=pts[:, 1], mode="clip")
    params = p.copy()
    cut = np.zeros((len(item), 2), bool)
    for k, sv in enumerate((s0, s1)):
        inner = np.flatnonzero((sv > 0) & (sv < 1))
        if not len(inner):
            continue
        t = sv[inner]
        a, b = s.A[item[inner]], s.B[item[inner]]
        q = a + t[:, None] * (b - a)
        pts[inner, k] = q
        ends[inner, k] = _project(s.view, q)
        clipped[inner, k] = False
        cut[inner, k] = True
        pi = p[inner]
        params[inner, k] = pi[:, 0] + t * (pi[:, 1] - pi[:, 0])
    return item, ends, clipped, cut, params, pts


def _project(view: View, q: np.ndarray) -> np.ndarray:
    """(k, 2) mm of points q (k, 3) on clipped segments (z >= near, up to rounding)."""
    z = np.maximum(q[:, 2], view.near)
    with np.errstate(over="ignore", under="ignore"):
        xp, yp = q[:, 0] / z, q[:, 1] / z
    xp = np.clip(xp, view.xmin, view.xmax)
    yp = np.clip(yp, view.ymin, view.ymax)
    out = np.empty((len(q), 2))
    out[:, 0] = view.scale * (1 - (xp - view.xmin) / view.width)
    out[:, 1] = view.scale * (yp - view.ymin) / (view.ymax - view.ymin)
    return np.clip(out, 0.0, view.scale)


def _drawing(s: Scene, pieces: Pieces, dot_rows: np.ndarray) -> Drawing:
    item, ends, clipped, cut, params, pts = pieces
    d_items = dot_rows + s.n_seg
    dots = s.ends[d_items, 0]
    dot_pts = s.A[d_items]

    def depths() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        with np.errstate(over="ignore"):
            mid = norms((pts[:, 0] + pts[:, 1]) * 0.5)
        return (norms(dot_pts), np.stack([norms(pts[:, 0]), norms(pts[:, 1])], axis=1)
                if len(pts) else np.zeros((0, 2)), mid)

    return Drawing(dots, s.vertex[d_items], ends, s.edge[item], clipped, scale=s.scale,
                   dot_sources=s.model[d_items], segment_sources=s.model[item],
                   depths=depths, params=params, segment_cut=cut)
