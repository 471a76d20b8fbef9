"""The room: Figures 3.3, 3.6 and 3.7(a) as one Model, the apparatus seen from outside.

room(view, drawing, models) puts into one wireframe, in the eye's coordinates (the
coordinates the scene was rendered in): the wall z = 0 around the eye E, a mark for
E, the frame (the window on z = 1), the view volume's edges from E through the
frame's corners, the near plane's rectangle, the picture put back on the frame (the
inverse of Listing 3.5), the strings from E to chosen vertices, and the models.
Every edge says which part it belongs to and where it came from, so a picture of the
room (observer.render_room) can be told apart and hovered without any geometry.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from numpy.typing import DTypeLike

from ._typing import ArrayLike, Models
from .drawing import Drawing
from .model import MAX_COORDINATE, FaceRuns, Model
from .view import View, picture_to_plane

#: The parts of a room, in the order its edges are stored.
ROOM_PARTS = ("wall", "eye", "frame", "volume", "near", "picture", "string", "model")
WALL, EYE, FRAME, VOLUME, NEAR, PICTURE, STRING, MODEL = range(len(ROOM_PARTS))

#: Default strings: at most this many, spread along the hull of the picture's dots.
MAX_STRINGS = 32

#: Without a far plane the volume is drawn to this many times the models' depth (and
#: never shorter than MIN_DEPTH): far enough to pass them, not so far that the frame
#: becomes a speck.
PASS_FACTOR = 1.1
MIN_DEPTH = 2.0


def _ro(a: ArrayLike, dtype: DTypeLike) -> np.ndarray:
    a = np.array(a, dtype=dtype)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Room:
    """The apparatus as one wireframe in the eye's coordinates (made by `room`).

    Attributes
    ----------
    model : Model
        n vertices and m edges; the models' faces too, renumbered, so a culled
        render of the room culls only the models.
    part : (m,) int64
        Each edge's part, an index into ROOM_PARTS.
    source : (m,) int64
        The model's edge index for "model" edges, the vertex index for "string"
        edges, the drawing's segment index for "picture" edges, -1 otherwise.
    source_model : (m,) int64
        Which model of the list ("model", "string" and "picture" edges), -1 where none.
    vertex_part : (n,) int64
        Each vertex's part (E is "eye").
    vertex_source : (n,) int64
        The model's vertex index for "model" vertices, the drawing's dot index for
        the marks on the frame ("picture" vertices that are not segment ends of
        their own: with `room`'s share_ends, segments end at marks too), -1
        otherwise.
    vertex_source_model : (n,) int64
        Which model, -1 where none.
    strings : (s, 2) int64
        (model, vertex) of each string, in edge order.
    view : View
        The View the drawing was rendered with.
    eye : int
        The vertex index of E (0).
    """

    model: Model
    part: np.ndarray
    source: np.ndarray
    source_model: np.ndarray
    vertex_part: np.ndarray
    vertex_source: np.ndarray
    vertex_source_model: np.ndarray
    strings: np.ndarray
    view: View
    eye: int = 0

    def edges_of(self, part: str) -> np.ndarray:
        """The edges of one part of the room.

        Parameters
        ----------
        part : str
            One of ROOM_PARTS.

        Returns
        -------
        (k,) int64
            Indices into model.edges, ascending.

        Raises
        ------
        ValueError
            For a part not in ROOM_PARTS.
        """
        return np.flatnonzero(self.part == ROOM_PARTS.index(part))


def _as_models(models: Models) -> list[Model]:
    if isinstance(models, Model):
        return [models]
    models = list(models)
    for k, m in enumerate(models):
        if not isinstance(m, Model):
            raise TypeError(f"models[{k}] must be a Model, got {type(m).__name__}")
    return models


def item_sources(drawing: Drawing, models: list[Model]) -> tuple[np.ndarray, np.ndarray]:
    """(drawing.dot_sources (K,), drawing.segment_sources (M,)), after checking that
    every item names a model of the list and a vertex or edge that model has (a
    drawing of other models would string to the wrong points); ValueError if not."""
    ds, ss = drawing.dot_sources, drawing.segment_sources
    assert ds is not None and ss is not None    # Drawing.__post_init__ fills both
    if (ds.size or ss.size) and not models:
        raise ValueError("the drawing has items but the list of models is empty")
    for what, src, idx, count in (("dot", ds, drawing.dot_vertices, lambda m: len(m.vertices)),
                                  ("segment", ss, drawing.segment_edges, lambda m: len(m.edges))):
        if src.size and (src.min() < 0 or src.max() >= len(models)):
            raise ValueError(f"a {what} names model {int(src.max())}, but there are {len(models)}")
        sizes = np.array([count(m) for m in models], np.int64)
        # one model: its size, not an array of it per item (the same test)
        bound = sizes[0] if len(models) == 1 else sizes.take(src)
        if idx.size and (np.min(idx) < 0 or (idx >= bound).any()):
            i = int(np.flatnonzero((idx < 0) | (idx >= sizes.take(src)))[0])
            raise ValueError(f"{what} {i} names item {int(idx[i])} of model {int(src[i])}, "
                             "which it does not have: was the drawing made from these models?")
    return ds, ss


def hull_dots(dots: np.ndarray, limit: int = MAX_STRINGS) -> np.ndarray:
    """(h,) int64: indices into dots : (K, 2) of the corners of their convex hull,
    counter-clockwise, without points on a hull edge (collinear points are not
    corners: the book's cube would get more than its four near corners) and one
    index per position.  At most `limit`, chosen evenly by arc length along the hull."""
    if len(dots) == 0:
        return np.zeros(0, np.int64)
    pts = np.asarray(dots, np.float64)
    # one index per position, sorted by x, then y: as np.unique(pts, axis=0) gives
    # them, in a fifth of its time (complex numbers sort by real, then imaginary part)
    z = np.empty(len(pts), np.complex128)
    z.real, z.imag = pts[:, 0], pts[:, 1]
    # (np.unique's values come sorted, so `first` is in that order already)
    _, first = np.unique(z, return_index=True)
    order = first
    if len(order) <= 2:
        return np.sort(order).astype(np.int64)
    q = pts[order]
    m = q.mean(axis=0)
    # the largest |q - m|, as np.abs(q - m).max() finds it: rounding is monotone, so
    # it is at a column's least or greatest q (no array of n differences made)
    lo, hi = q.min(axis=0), q.max(axis=0)
    span = float(max(np.max(hi - m), np.max(m - lo)))
    # a turn below this (relative to the picture's extent) counts as straight
    eps = 1e-12 * span * span

    def chain(ix: list[int]) -> list[int]:
        # in Python floats, not numpy scalars (the same IEEE products and
        # differences, so the same turns): a tenth of the time
        xs, ys = pts[ix, 0].tolist(), pts[ix, 1].tolist()
        out: list[int] = []
        for j in range(len(ix)):
            bx, by = xs[j], ys[j]
            while len(out) >= 2:
                o, a = out[-2], out[-1]
                ox, oy = xs[o], ys[o]
                if (xs[a] - ox) * (by - oy) - (ys[a] - oy) * (bx - ox) > eps:
                    break
                out.pop()
            out.append(j)
        return [ix[j] for j in out]

    # a point well inside the polygon of the extreme points is no corner: leave it out
    # before the walk, which is a Python loop (at 1e6 dots it took most of a minute).
    # Only the axes' and diagonals' extremes, as before issue 23: a second pass with 64
    # directions changed corners of hundreds of dots on a few lines (hypothesis found
    # it), since the walk's tolerance for a straight turn depends on which dots it meets.
    # Their projections on (1, 0), (0, 1), (1, 1), (1, -1) column by column, the
    # numbers a matrix product gave (x, y, x + y, x - y: one rounding each) without
    # OpenBLAS's threads (40 ms at 1e5 dots on two busy cores, for 0.4 ms of work)
    qx, qy = q[:, 0], q[:, 1]
    # both columns' first least and greatest at once (no contiguous copy of each)
    ext_at = q.argmin(axis=0).tolist() + q.argmax(axis=0).tolist()
    for a in (qx + qy, qx - qy):
        ext_at += [int(np.argmin(a)), int(np.argmax(a))]
    ext = order[np.unique(np.array(ext_at, np.int64))]
    ext = ext[np.lexsort((pts[ext, 1], pts[ext, 0]))].tolist()
    poly = chain(ext)[:-1] + chain(ext[::-1])[:-1]
    if len(poly) >= 3:
        order = order[~_well_inside(q, pts[poly], eps)]
    idx = order.tolist()
    lower, upper = chain(idx), chain(idx[::-1])
    hull = np.array(lower[:-1] + upper[:-1], np.int64)
    if len(hull) <= limit:
        return hull
    # evenly by arc length: the hull corner nearest to each of `limit` equal steps
    p = pts[hull]
    seg = np.hypot(*(np.roll(p, -1, axis=0) - p).T)
    at = np.concatenate([[0.0], np.cumsum(seg)[:-1]])
    steps = np.arange(limit) * (seg.sum() / limit)
    pick = np.clip(np.searchsorted(at, steps), 1, len(at) - 1)
    pick = np.where(steps - at[pick - 1] <= at[pick] - steps, pick - 1, pick)
    return hull[np.unique(pick)]


def _well_inside(p: np.ndarray, poly: np.ndarray, eps: float) -> np.ndarray:
    """(n,) bool: the points p : (n, 2) on the inner side of every edge of the
    counter-clockwise polygon poly : (k, 2) by more than eps (the walk's own test),
    in three arrays of n used again for every edge (not five new ones an edge)."""
    inside = np.ones(len(p), bool)
    dy, dx, turn = np.empty(len(p)), np.empty(len(p)), np.empty(len(p))
    for o, a in zip(poly, np.roll(poly, -1, axis=0), strict=True):
        # (a[0] - o[0]) * (p_y - o[1]) - (a[1] - o[1]) * (p_x - o[0]) > eps
        np.multiply(a[0] - o[0], np.subtract(p[:, 1], o[1], out=dy), out=turn)
        np.multiply(a[1] - o[1], np.subtract(p[:, 0], o[0], out=dx), out=dx)
        np.subtract(turn, dx, out=turn)
        inside &= turn > eps
    return inside


def default_strings(drawing: Drawing, models: Models) -> np.ndarray:
    """The vertices the room strings by default: the corners of the picture's outline.

    Parameters
    ----------
    drawing : Drawing
    models : Model or sequence of Model

    Returns
    -------
    (s, 2) int64
        (model, vertex) of each vertex whose dot is a corner of the convex hull of
        the picture's dots, at most MAX_STRINGS (Figure 3.7(a): for the book's cube
        in the default View, its four near corners, vertices 0 to 3).
    """
    models = _as_models(models)
    ds, _ = item_sources(drawing, models)
    h = hull_dots(drawing.dots)
    pairs = np.stack([ds.take(h), drawing.dot_vertices.take(h)], axis=1)
    return pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))].reshape(-1, 2)


def _string_pairs(strings: ArrayLike, models: list[Model]) -> np.ndarray:
    try:
        # list(): a generator of pairs too; a scalar's TypeError is the message below
        pairs = np.asarray(list(cast(Iterable[Any], strings)), dtype=np.int64).reshape(-1, 2)
    except (TypeError, ValueError):
        raise ValueError("strings must be (model, vertex) pairs of integers") from None
    for k, v in pairs.tolist():
        if not 0 <= k < len(models):
            raise ValueError(f"string to model {k}: there are {len(models)} models")
        if not 0 <= v < len(models[k].vertices):
            raise ValueError(f"string to vertex {v} of model {k}, which has "
                             f"{len(models[k].vertices)} vertices")
    return pairs


def _end_marks(drawing: Drawing, models: list[Model], ds: np.ndarray,
               ss: np.ndarray) -> np.ndarray:
    """(M, 2) int64: for each end of each of the drawing's segments, the row of the
    dot it ends at (its vertex's dot, when the end is not clipped and is that dot to
    the bit), -1 where it ends elsewhere."""
    M = len(drawing.segments)
    out = np.full((M, 2), -1, np.int64)
    for k, m in enumerate(models):
        mine: slice | np.ndarray
        if len(models) == 1:                    # every row is its: the arrays themselves
            mine, dots = slice(None), np.arange(len(ds))
        else:
            mine, dots = np.flatnonzero(ss == k), np.flatnonzero(ds == k)
        segs = drawing.segments[mine]
        if not (len(segs) and len(dots)):
            continue
        row_of = np.full(len(m.vertices), -1, np.int64)
        row_of[drawing.dot_vertices[dots]] = dots
        rows = row_of.take(m.edges.take(drawing.segment_edges[mine], axis=0))
        found = rows >= 0
        # the same bits (0.0 and -0.0 are two points here: their marks would differ)
        ends = np.ascontiguousarray(segs).view(np.int64)
        at = np.ascontiguousarray(drawing.dots.take(np.where(found, rows, 0), axis=0))
        same = (ends == at.view(np.int64)).all(axis=-1)
        out[mine] = np.where(found & same & ~drawing.segment_clipped[mine], rows, -1)
    return out


def volume_depth(view: View, models: list[Model]) -> tuple[float, bool]:
    """(z, closed): how deep the volume's edges are drawn, and whether they end at the
    far plane (which then gets its rectangle).  Far enough to pass the models (and
    the near plane); the far plane where it comes first."""
    zmax = max((float(m.vertices[:, 2].max()) for m in models if len(m.vertices)), default=0.0)
    depth = max(MIN_DEPTH, PASS_FACTOR * zmax, PASS_FACTOR * view.near)
    if view.far is not None and view.far <= depth:
        return view.far, True
    # the volume's far corners are depth times the window's bounds
    reach = max(1.0, abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))
    return min(depth, MAX_COORDINATE / reach), False


def _rectangle(x0: float, x1: float, y0: float, y1: float, z: float) -> np.ndarray:
    """(4, 3): the corners counter-clockwise from (x0, y0), all at depth z."""
    return np.array([(x0, y0, z), (x1, y0, z), (x1, y1, z), (x0, y1, z)], np.float64)


_LOOP = np.array([(0, 1), (1, 2), (2, 3), (3, 0)], np.int64)


def room(view: View, drawing: Drawing, models: Models, strings: ArrayLike | None = None,
         share_ends: bool = False) -> Room:
    """The room of a rendered scene: Figures 3.3, 3.6 and 3.7(a) as one wireframe.

    The wall z = 0 around the eye E, a mark for E, the frame, the view volume's
    edges, the near plane, the picture put back on the frame, the strings from E to
    chosen vertices, and the models, all in the eye's coordinates.

    Parameters
    ----------
    view : View
        The View the drawing was rendered with.
    drawing : Drawing
        ``render(model, view)``, or `composite` of one per model: dot_vertices and
        segment_edges index each item's own model, dot_sources and segment_sources
        say which.
    models : Model or sequence of Model
        As rendered (in the eye's coordinates).
    strings : sequence of (int, int), optional
        (model, vertex) pairs, each one string from E to that vertex (it crosses
        z = 1 at the vertex's mark when the vertex is in view); default
        `default_strings`.
    share_ends : bool
        Let the picture's segments on the frame end at the marks of their vertices
        where an end is that vertex's dot (unclipped, the same point to the bit),
        instead of at vertices of their own: the same segments with fewer vertices
        (and so no dot of their own in `render_room`).  Off by default: the room's
        vertices are then what they always were.

    Returns
    -------
    Room

    Raises
    ------
    ValueError
        When the drawing names items the models do not have, or a string names a
        model or vertex that is not there.
    """
    models = _as_models(models)
    ds, ss = item_sources(drawing, models)
    pairs = default_strings(drawing, models) if strings is None else _string_pairs(strings, models)

    reach = max(abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))
    w = view.width
    c = 0.06 * w                                    # the eye mark's half size
    a = 1.5 * reach                                 # the wall's half size, around E
    depth, closed = volume_depth(view, models)
    x0, x1, y0, y1 = view.xmin, view.xmax, view.ymin, view.ymax

    # vertices: E first (index 0, where the strings and the volume start), then each
    # part's own; edges: part by part in ROOM_PARTS order
    verts: list[np.ndarray] = []
    vinfo: list[tuple] = []                     # (part, source, source_model) arrays

    def vertices(part: int, v: ArrayLike, src: np.ndarray | None = None,
                 sm: np.ndarray | None = None) -> int:
        v = np.asarray(v, np.float64).reshape(-1, 3)
        first = sum(len(b) for b in verts)
        verts.append(v)
        none = np.full(len(v), -1, np.int64)
        vinfo.append((np.full(len(v), part, np.int64),
                      none if src is None else src, none if sm is None else sm))
        return first

    edges: dict[int, list[tuple]] = {p: [] for p in range(len(ROOM_PARTS))}

    def join(part: int, e: ArrayLike, src: np.ndarray | None = None,
             sm: np.ndarray | None = None) -> None:
        e = np.asarray(e, np.int64).reshape(-1, 2)
        none = np.full(len(e), -1, np.int64)
        edges[part].append((e, np.full(len(e), part, np.int64),
                            none if src is None else src, none if sm is None else sm))

    eye = vertices(EYE, [(0, 0, 0), (-c, 0, 0), (c, 0, 0), (0, -c, 0), (0, c, 0),
                         (0, 0, -c), (0, 0, c)])
    join(EYE, np.array([(1, 2), (3, 4), (5, 6)]) + eye)
    join(WALL, _LOOP + vertices(WALL, _rectangle(-a, a, -a, a, 0.0)))
    join(FRAME, _LOOP + vertices(FRAME, _rectangle(x0, x1, y0, y1, 1.0)))
    far = vertices(VOLUME, _rectangle(x0 * depth, x1 * depth, y0 * depth, y1 * depth, depth))
    join(VOLUME, [(eye, far + i) for i in range(4)])
    if closed:
        join(VOLUME, _LOOP + far)
    nr = view.near
    join(NEAR, _LOOP + vertices(NEAR, _rectangle(x0 * nr, x1 * nr, y0 * nr, y1 * nr, nr)))

    marks = picture_to_plane(view, drawing.dots)
    K, M = len(marks), len(drawing.segments)
    if share_ends:
        # an end at its vertex's mark is that vertex; the others get their own
        at = _end_marks(drawing, models, ds, ss)
        own = at < 0
        seg_ends = picture_to_plane(view, drawing.segments[own])
        n_own = len(seg_ends)
        pic = vertices(PICTURE, np.concatenate([marks, seg_ends]),
                       np.concatenate([np.arange(K, dtype=np.int64), np.full(n_own, -1, np.int64)]),
                       np.concatenate([ds, np.repeat(ss, 2).reshape(-1, 2)[own]]))
        ends = pic + at
        ends[own] = pic + K + np.arange(n_own, dtype=np.int64)
        join(PICTURE, ends, np.arange(M, dtype=np.int64), ss)
    else:
        seg_ends = picture_to_plane(view, drawing.segments.reshape(-1, 2))
        pic = vertices(PICTURE, np.concatenate([marks, seg_ends]),
                       np.concatenate([np.arange(K, dtype=np.int64), np.full(2 * M, -1, np.int64)]),
                       np.concatenate([ds, np.repeat(ss, 2)]))
        join(PICTURE, pic + K + np.arange(2 * M, dtype=np.int64).reshape(-1, 2),
             np.arange(M, dtype=np.int64), ss)

    offsets = []
    faces_flat, faces_counts = [], []
    for k, m in enumerate(models):
        nv, ne = len(m.vertices), len(m.edges)
        first = vertices(MODEL, m.vertices, np.arange(nv, dtype=np.int64), np.full(nv, k, np.int64))
        offsets.append(first)
        join(MODEL, m.edges + first, np.arange(ne, dtype=np.int64), np.full(ne, k, np.int64))
        if m.faces:
            faces_flat.append(np.concatenate(m.faces) + first)
            faces_counts.append([len(f) for f in m.faces])
    # the strings end at the models' own vertices: each is one straight edge from E
    if len(pairs):
        ends = np.asarray(offsets, np.int64).take(pairs[:, 0]) + pairs[:, 1]
        join(STRING, np.stack([np.full(len(pairs), eye, np.int64), ends], axis=1),
             pairs[:, 1].copy(), pairs[:, 0].copy())

    blocks = [b for p in range(len(ROOM_PARTS)) for b in edges[p]]
    faces = None
    if faces_flat:
        faces = FaceRuns(np.concatenate(faces_flat), np.concatenate(faces_counts))
    name = "room of " + ", ".join(m.name or "a model" for m in models) if models else "room"
    rm = Model(np.concatenate(verts), np.concatenate([b[0] for b in blocks]), faces, name=name)

    def cat(parts: list[tuple], i: int) -> np.ndarray:
        # a new array already: read-only without another copy
        a = np.concatenate([b[i] for b in parts]).astype(np.int64, copy=False)
        a.setflags(write=False)
        return a

    return Room(rm, cat(blocks, 1), cat(blocks, 2), cat(blocks, 3),
                cat(vinfo, 0), cat(vinfo, 1), cat(vinfo, 2),
                _ro(pairs, np.int64).reshape(-1, 2), view, eye)


def strings_for(view: View, drawing: Drawing, models: Models, *,
                vertex: tuple[int, int] | None = None, edge: tuple[int, int] | None = None) -> np.ndarray:
    """The strings of one picture item: what the room shows while it is hovered.

    Give exactly one of `vertex` and `edge`.

    Parameters
    ----------
    view : View
    drawing : Drawing
    models : Model or sequence of Model
    vertex : (int, int), optional
        (model, vertex): one string, to the vertex (in view or not: one out of view
        shows why it gets no mark, passing outside the frame).
    edge : (int, int), optional
        (model, edge): two strings, in the order of the edge's ends, to the ends of
        its segment (where clipped, the points where the edge meets the side of the
        volume); to its two vertices when the edge is not drawn at all.

    Returns
    -------
    (k, 2, 3) float64
        Each from E = (0, 0, 0) (``[:, 0]``) to a point of the scene (``[:, 1]``),
        in the eye's coordinates.

    Raises
    ------
    ValueError
        For both or neither of vertex and edge, or an item the models do not have.
    """
    models = _as_models(models)
    if (vertex is None) == (edge is None):
        raise ValueError("give exactly one of vertex= and edge=")
    ds, ss = item_sources(drawing, models)
    item = vertex if vertex is not None else edge
    assert item is not None                     # exactly one of them: checked above
    k, i = (int(x) for x in item)
    if not 0 <= k < len(models):
        raise ValueError(f"model {k}: there are {len(models)} models")
    m = models[k]
    out = np.zeros((1 if vertex is not None else 2, 2, 3))
    if vertex is not None:
        if not 0 <= i < len(m.vertices):
            raise ValueError(f"vertex {i} of model {k}, which has {len(m.vertices)} vertices")
        out[0, 1] = m.vertices[i]
        return out
    if not 0 <= i < len(m.edges):
        raise ValueError(f"edge {i} of model {k}, which has {len(m.edges)} edges")
    a, b = m.vertices[m.edges[i]]
    out[:, 1] = a, b
    row = np.flatnonzero((ss == k) & (drawing.segment_edges == i))
    if len(row):
        r = int(row[0])
        for j in np.flatnonzero(drawing.segment_clipped[r]):
            out[j, 1] = _on_edge(a, b, picture_to_plane(view, drawing.segments[r, j])[0])
    return out


def _on_edge(a: np.ndarray, b: np.ndarray, p: np.ndarray) -> np.ndarray:
    """(3,): the point of the edge a -> b on the ray from E through p (least squares:
    the s minimising |(a + s (b - a)) x p|, kept on the edge).  p where the edge runs
    along the ray (an edge through the eye), which has no single such point."""
    d = b - a
    dp = np.cross(d, p)
    den = dp @ dp
    if not den > 1e-30 * (d @ d) * (p @ p):
        return p
    s = -(np.cross(a, p) @ dp) / den
    return a + min(max(s, 0.0), 1.0) * d
