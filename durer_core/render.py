"""render(model, view) -> Drawing: the Duerer renderer, with clipping.

One projection feeds both the dots and the segments.  The "vertex" strategy projects
each vertex once and gathers per edge; the "edge" strategy projects both ends of every
edge (the book's trade-off, section 3.3.1).  Both do the same arithmetic on the same
numbers, so they agree to the bit.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np

from . import clip
from ._typing import Progress
from .clip import LIMIT, Frame
from .depths import FloatDepths
from .drawing import Drawing
from .exact import render_exact
from .faces import culled
from .model import Model
from .progress import report
from .view import View

#: The arithmetic render() can do: float32, float64 (with double-double refinement
#: where clipping needs it) and exact (fractions.Fraction, correctly rounded).
PRECISIONS = ("float32", "float64", "exact")
#: Project each vertex once and gather per edge, or both ends of every edge (§3.3.1).
STRATEGIES = ("vertex", "edge")
#: (rows, t, flip, refined) of a render in which clipping moved no end
#: (rows (c,), t (c, 2), flip (c, 2), refined (rows (r,), end (r,), points (r, 3))):
#: the ends clipping moved, numbered by the drawing's segments (see _segments)
Moved = tuple[np.ndarray, np.ndarray, np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]
_NOTHING_CLIPPED: Moved = (np.zeros(0, np.int64), np.zeros((0, 2)), np.zeros((0, 2), bool),
                    (np.zeros(0, np.int64), np.zeros(0, np.int8), np.zeros((0, 3))))

def render(model: Model, view: View | None = None, *, precision: str = "float64",
           strategy: str = "vertex", progress: Progress = None,
           cull_back_faces: bool = False) -> Drawing:
    """Project and clip a model through a view: the Dürer renderer (Listing 3.6).

    Edges are clipped in 3D to the view volume before anything is divided, and only
    what lies in front of the eye is divided.

    Parameters
    ----------
    model : Model
    view : View, optional
        Default ``View()``.
    precision : {"float64", "float32", "exact"}
        The arithmetic; "exact" uses fractions.Fraction and rounds correctly at the end.
    strategy : {"vertex", "edge"}
        Project each vertex once and gather per edge, or both ends of every edge;
        they agree to the bit.
    progress : callable, optional
        ``progress(done, total) -> bool | None``, called as the render goes (every few
        hundred edges in exact precision, at the start and the end otherwise);
        returning False stops it with `Cancelled`.
    cull_back_faces : bool
        Draw only what faces the eye (Exercise 3.3): a face is visible when
        (P0 - E) . n < 0, E the eye at the origin and n = (P1 - P0) x (P2 - P0) (its
        Newell normal when P0, P1, P2 are collinear), decided in `precision`;
        edge-on is not visible.  An edge is drawn when one of its faces is visible
        or it belongs to none; a vertex gets a dot when it belongs to a visible
        face, to a face-less edge or to no edge.  A model without faces is unaffected.

    Returns
    -------
    Drawing
        float64 in every precision, mm: one dot per visible vertex, one segment per
        drawn edge (clipped ends marked).

    Raises
    ------
    ValueError
        For a precision or strategy not listed, or a float32 window too wide for it.
    TypeError
        When `model` is not a Model.
    Cancelled
        When `progress` returned False.

    Examples
    --------
    >>> import durer_core as dc
    >>> d = dc.render(dc.cube(), dc.View())
    >>> d.segments.shape, d.dots.shape
    ((12, 2, 2), (8, 2))
    >>> d.dots[0].round(3)          # vertex 0, (-0.5, -0.5, 2.5): X = 100 (1 - (-0.2 + 0.5))
    array([70., 30.])
    """
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {', '.join(PRECISIONS)}, got {precision!r}")
    if strategy not in STRATEGIES:
        raise ValueError(f"strategy must be one of {', '.join(STRATEGIES)}, got {strategy!r}")
    if not isinstance(model, Model):
        raise TypeError(f"render() needs a Model, got {type(model).__name__}")
    view = View() if view is None else view
    edges, kept, dotted = model.edges, None, None
    if cull_back_faces and model.faces:
        kept, dotted = culled(model, precision)
        edges = edges.take(kept, axis=0)
    # Drawing's depths and params: the arrays, or what computes them when first asked
    depths: object
    params: object
    if precision == "exact":
        dots, dot_v, segs, seg_e, seg_c, exact, params = render_exact(model.vertices, edges,
                                                                      view, progress)
    else:
        total = len(model.vertices) + len(edges)
        report(progress, 0, total)
        dots, dot_v, segs, seg_e, seg_c, moved = _render_float(model, edges, view, precision,
                                                               strategy)
        report(progress, total, total)
    if kept is not None:
        # the culled render numbered the kept edges 0, 1, ...: give back the model's
        # own numbers (still ascending), and drop the dots of hidden vertices
        seg_e = kept.take(seg_e)
        assert dotted is not None           # culled() gave it with kept
        show = dotted.take(dot_v)
        dots, dot_v = dots[show], dot_v[show]
        if precision == "exact":
            exact = (exact[0][show], exact[1], exact[2])
    if precision == "exact":
        depths = exact
    else:
        # computed when first asked for (hover, haloed lines, JSON), not on every click
        depths = FloatDepths(model.vertices, model.edges, dot_v, seg_e, *moved)
        params = partial(_float_params, len(segs), *moved)
    return Drawing(dots, dot_v, segs, seg_e, seg_c, scale=view.scale, depths=depths,
                   params=params)


def _float_params(m: int, rows: np.ndarray, t: np.ndarray, flip: np.ndarray,
                  refined: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None) -> np.ndarray:
    """(m, 2): each segment's ends along its edge, from the first vertex, given the
    rows clipping moved and their t and flip (as float_depths takes them: each t
    measured from the vertex the end was interpolated from, its own unless flipped)."""
    p = np.zeros((m, 2))
    p[:, 1] = 1.0
    if len(rows):
        t = np.asarray(t, dtype=np.float64)
        flip = np.asarray(flip, dtype=bool)
        p[rows, 0] = np.where(flip[:, 0], 1.0 - t[:, 0], t[:, 0])
        p[rows, 1] = np.where(flip[:, 1], t[:, 1], 1.0 - t[:, 1])
    return p


def _scene_exponent(model: Model, view: View, precision: str) -> int:
    """k such that the scene times 2**k (which changes no projection, and is exact
    barring underflow) keeps every distance of the clipping arithmetic finite: down
    when |P| * max(1, |window|) could pass the type's limit, up when the whole scene
    is so small that its numbers would be subnormal (or zero, in float32)."""
    m = model.max_abs
    info = np.finfo(np.float32 if precision == "float32" else np.float64)
    if precision == "float32":
        if m > float(info.max):
            raise ValueError(f"coordinates up to {m:g} overflow float32; use float64")
        # before the empty scene's early return: the Frame casts the window even then
        wmax = max(abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))
        if wmax > LIMIT["float32"]:
            raise ValueError(f"window bounds up to {wmax:g} are beyond what float32 can "
                             "clip with; use float64")
    if m == 0:
        return 0
    w = max(1.0, abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))
    limit = LIMIT[precision]
    if m > limit / w:
        # m / (limit / w), without forming m * w, which could overflow
        return -int(np.ceil(np.log2(m) - np.log2(limit / w)))
    if m < float(info.tiny) * 2.0 ** 60:
        return -math.frexp(m)[1]                  # brings the largest to [0.5, 1)
    return 0


def _render_float(model: Model, edges: np.ndarray, view: View, precision: str, strategy: str
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, Moved]:
    vertices = model.vertices
    dtype = np.float32 if precision == "float32" else np.float64
    k = _scene_exponent(model, view, precision)
    f = Frame(view, dtype, k)
    if precision == "float32" and not (f.width > 0 and f.height > 0):
        raise ValueError("the window is too narrow for float32 at this position")
    p = np.ldexp(vertices, k) if k else vertices
    x, y, z = p.T.astype(dtype, order="C")          # one pass: three contiguous rows
    dist, code = f.classify(x, y, z)
    inside = np.flatnonzero(code == 0)

    if strategy == "vertex":
        # project each vertex once (the dots), then gather per edge
        if len(inside) == len(x):
            # every vertex is in view, so every edge is as it is: the baseline's work
            pv = _project_every(f, x, y, z, view.scale)
            return (pv, inside.astype(np.int64), pv.take(edges, axis=0),
                    np.arange(len(edges), dtype=np.int64), np.zeros((len(edges), 2), bool),
                    _NOTHING_CLIPPED)
        if 10 * len(inside) >= 9 * len(x):
            # nearly all in view: projecting every vertex costs less than gathering
            # the inside ones and scattering them back; the rows of the others are
            # never read (their edges are clipped or dropped)
            pv = _project_every(f, x, y, z, view.scale)
            dots = pv.take(inside, axis=0)
        else:
            dots = _project_mm(f, x, y, z, inside, view.scale)
            pv = np.zeros((len(x), 2), dtype=np.float64)
            pv[inside] = dots
        ea, eb = edges[:, 0], edges[:, 1]
        codes = code.take(edges)
        pairs = edges
    else:
        dots = _project_mm(f, x, y, z, inside, view.scale)
        # project both ends of every edge: the edge list's ends become the points
        flat = edges.ravel()
        x, y, z = x.take(flat), y.take(flat), z.take(flat)
        dist, code = f.classify(x, y, z)
        ins = np.flatnonzero(code == 0)
        pv = np.zeros((len(x), 2), dtype=np.float64)
        pv[ins] = _project_mm(f, x, y, z, ins, view.scale)
        ea = np.arange(0, len(flat), 2)
        eb = ea + 1
        codes = code.reshape(-1, 2)
        pairs = None
    segs, seg_edges, clipped, moved = _segments(f, x, y, z, dist, pv, pairs, ea, eb, codes,
                                                view.scale)
    return dots, inside.astype(np.int64), segs, seg_edges, clipped, moved


def _project_every(f: Frame, x: np.ndarray, y: np.ndarray, z: np.ndarray,
                   scale: float) -> np.ndarray:
    """(n, 2) mm of every point, with the same arithmetic as _project_mm: exact for
    the points inside the volume, meaningless (never read) for the others, whose z
    may be 0 or negative."""
    out = np.empty((len(x), 2), dtype=np.float64)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        for s in range(0, len(x), clip.CHUNK):     # a block at a time: in cache
            rows = slice(s, s + clip.CHUNK)
            _to_mm(*f.project(x[rows], y[rows], z[rows]), scale, out=out[rows])
    return out


def _project_mm(f: Frame, x: np.ndarray, y: np.ndarray, z: np.ndarray, rows: np.ndarray,
                scale: float) -> np.ndarray:
    """(k, 2) mm of the points `rows`, which lie inside the volume."""
    out = np.empty((len(rows), 2), dtype=np.float64)
    for s in range(0, len(rows), clip.CHUNK):
        r = rows[s:s + clip.CHUNK]
        _to_mm(*f.project(x.take(r), y.take(r), z.take(r)), scale, out=out[s:s + clip.CHUNK])
    return out


def _segments(f: Frame, x: np.ndarray, y: np.ndarray, z: np.ndarray, dist: np.ndarray,
              pv: np.ndarray, pairs: np.ndarray | None, ea: np.ndarray, eb: np.ndarray,
              codes: np.ndarray, scale: float
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, Moved]:
    """Segments of edges ea[i] -> eb[i] over points x, y, z : (n,), in edge order.

    pv    : (n, 2) mm of the points, valid where they are inside
    pairs : (m, 2) the edges as indices into the points, or None when edge i is
            the points 2i, 2i + 1 (so pv.reshape(m, 2, 2) is already per edge)
    codes : (m, 2) uint8, C-contiguous: the outcodes of the edges' two ends

    Returns (segments (M, 2, 2), segment edges (M,), clipped (M, 2), moved), moved =
    (rows (c,), t (c, 2), flip (c, 2), refined): rows are the segments that clipping
    touched, t and flip where their ends lie along their edges, and refined = (rows
    (r,), end (r,), points (r, 3)) the ends recomputed in double-double (Frame.clip).
    """
    m = len(codes)
    # both ends' codes at once, as one 16-bit word per edge
    pair = codes.view(np.uint16).reshape(-1)
    accept = pair == 0
    cmask = ~accept & ((pair & (pair >> 8) & 0xFF) == 0)
    cand = np.flatnonzero(cmask)
    if len(cand) == m:                   # every edge needs clipping: no gathers
        vis, seg_c, cclip, t, flip, refined = f.clip(x, y, z, dist, pv, ea, eb, codes[:, 0],
                                                     codes[:, 1], scale)
    else:
        cc = codes.take(cand, axis=0)
        vis, seg_c, cclip, t, flip, refined = f.clip(x, y, z, dist, pv, ea.take(cand),
                                                     eb.take(cand), cc[:, 0], cc[:, 1], scale)
    cvis = cand[vis]
    if len(cvis) == m:                   # everything was clipped and is visible
        return seg_c, cvis, cclip, _moved(np.arange(m), t, flip, refined)
    n_acc = int(np.count_nonzero(accept))
    keep = accept.copy()
    keep[cvis] = True
    seg_edges = np.flatnonzero(keep)
    clipped = np.zeros((len(seg_edges), 2), dtype=bool)
    if 2 * n_acc >= m:
        # mostly accepted: gather every edge in one pass, patch the clipped, drop the rest
        segs = pv.take(pairs, axis=0) if pairs is not None else pv.reshape(-1, 2, 2)
        segs[cvis] = seg_c
        if len(seg_edges) < m:
            segs = segs.take(seg_edges, axis=0)      # 5x faster than segs[keep]
            r = np.searchsorted(seg_edges, cvis)
        else:
            r = cvis
        clipped[r] = cclip
        return segs, seg_edges, clipped, _moved(r, t, flip, refined)
    # mostly clipped or dropped: gather only the accepted edges
    rank = np.cumsum(keep) - 1
    acc = np.flatnonzero(accept)
    segs = np.empty((len(seg_edges), 2, 2), dtype=np.float64)
    if pairs is not None:
        segs[rank.take(acc)] = pv.take(pairs.take(acc, axis=0), axis=0)
    else:
        segs[rank.take(acc)] = pv.reshape(-1, 2, 2).take(acc, axis=0)
    r = rank.take(cvis)
    segs[r] = seg_c
    clipped[r] = cclip
    return segs, seg_edges, clipped, _moved(r, t, flip, refined)


def _moved(rows: np.ndarray, t: np.ndarray, flip: np.ndarray,
           refined: tuple[np.ndarray, np.ndarray, np.ndarray]) -> Moved:
    """Frame.clip's account of the moved ends, numbered by the drawing's segments
    (rows: the segment of each clipped edge)."""
    return rows, t, flip, (rows.take(refined[0]), refined[1], refined[2])


def _to_mm(u: np.ndarray, v: np.ndarray, scale: float,
           out: np.ndarray | None = None) -> np.ndarray:
    """(n, 2) float64 millimetres from picture fractions (into out, when given)."""
    if out is None:
        out = np.empty((len(u), 2), dtype=np.float64)
    out[:, 0] = u
    out[:, 1] = v
    out *= scale
    return out
