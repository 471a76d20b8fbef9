"""render(model, view) -> Drawing: the Duerer renderer, with clipping.

One projection feeds both the dots and the segments.  The "vertex" strategy projects
each vertex once and gathers per edge; the "edge" strategy projects both ends of every
edge (the book's trade-off, section 3.3.1).  Both do the same arithmetic on the same
numbers, so they agree to the bit.
"""

from __future__ import annotations

import numpy as np

from .clip import Frame
from .drawing import Drawing
from .exact import render_exact
from .model import Model
from .view import View

PRECISIONS = ("float32", "float64", "exact")
STRATEGIES = ("vertex", "edge")

# Largest magnitude (of a coordinate times the window's extent) that the clipping
# arithmetic may meet; past it the scene is rescaled by a power of two.
_LIMIT = {"float64": 2.0 ** 1000, "float32": 2.0 ** 100}


def render(model: Model, view: View | None = None, *, precision: str = "float64",
           strategy: str = "vertex") -> Drawing:
    """Project and clip `model` through `view` (default View()).

    precision : "float32", "float64" or "exact" (fractions.Fraction, correctly rounded)
    strategy  : "vertex" (project each vertex once) or "edge" (both ends of every edge)
    Outputs are float64 in every precision.
    """
    if precision not in PRECISIONS:
        raise ValueError(f"precision must be one of {', '.join(PRECISIONS)}, got {precision!r}")
    if strategy not in STRATEGIES:
        raise ValueError(f"strategy must be one of {', '.join(STRATEGIES)}, got {strategy!r}")
    if not isinstance(model, Model):
        raise TypeError(f"render() needs a Model, got {type(model).__name__}")
    view = View() if view is None else view
    if precision == "exact":
        parts = render_exact(model.vertices, model.edges, view)
    else:
        parts = _render_float(model.vertices, model.edges, view, precision, strategy)
    dots, dot_v, segs, seg_e, seg_c = parts
    return Drawing(dots, dot_v, segs, seg_e, seg_c, scale=view.scale)


def _scene_scale(vertices: np.ndarray, view: View, precision: str) -> float:
    """A power of two s such that s * |P| * max(1, |window|) stays below the limit."""
    if len(vertices) == 0:
        return 1.0
    m = float(np.abs(vertices).max())
    if precision == "float32" and m > float(np.finfo(np.float32).max):
        raise ValueError(f"coordinates up to {m:g} overflow float32; use float64")
    w = max(1.0, abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))
    limit = _LIMIT[precision]
    if m <= limit / w:
        return 1.0
    # m / (limit / w), without forming m * w, which could overflow
    k = int(np.ceil(np.log2(m) - np.log2(limit / w)))
    return float(2.0 ** -k)


def _render_float(vertices, edges, view, precision, strategy):
    dtype = np.float32 if precision == "float32" else np.float64
    s = _scene_scale(vertices, view, precision)
    f = Frame(view, dtype, s)
    if precision == "float32" and not (f.width > 0 and f.height > 0):
        raise ValueError("the window is too narrow for float32 at this position")
    p = (vertices * s if s != 1.0 else vertices).astype(dtype, copy=False)
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    code = f.outcodes(x, y, z)
    inside = np.flatnonzero(code == 0)
    pi = p[inside]
    du, dv = f.project(pi[:, 0], pi[:, 1], pi[:, 2])
    dots = _to_mm(du, dv, view.scale)

    m = len(edges)
    ca = code.take(edges[:, 0]) if m else np.zeros(0, np.uint8)
    cb = code.take(edges[:, 1]) if m else np.zeros(0, np.uint8)
    accept = (ca | cb) == 0
    cand = np.flatnonzero(~accept & ((ca & cb) == 0))
    acc = np.flatnonzero(accept)

    if strategy == "vertex":
        # projected vertices, gathered per edge; rows of vertices outside are unused
        pv = np.empty((len(p), 2), dtype=np.float64)
        pv[inside] = dots
        seg_acc = pv.take(edges.take(acc, axis=0), axis=0)
    else:
        ends = p.take(edges.take(acc, axis=0).ravel(), axis=0)
        eu, ev = f.project(ends[:, 0], ends[:, 1], ends[:, 2])
        seg_acc = _to_mm(eu, ev, view.scale).reshape(-1, 2, 2)

    ec = edges.take(cand, axis=0)
    vis, cu, cv, cclip = f.clip(p.take(ec[:, 0], axis=0), p.take(ec[:, 1], axis=0))
    seg_c = np.stack([_to_mm(cu[:, 0], cv[:, 0], view.scale),
                      _to_mm(cu[:, 1], cv[:, 1], view.scale)], axis=1)
    cvis = cand[vis]

    # merge the two kinds back into ascending edge order
    keep = accept.copy()
    keep[cvis] = True
    seg_edges = np.flatnonzero(keep)
    rank = np.cumsum(keep) - 1
    segs = np.empty((len(seg_edges), 2, 2), dtype=np.float64)
    clipped = np.zeros((len(seg_edges), 2), dtype=bool)
    segs[rank[acc]] = seg_acc
    segs[rank[cvis]] = seg_c
    clipped[rank[cvis]] = cclip
    return dots, inside.astype(np.int64), segs, seg_edges, clipped


def _to_mm(u, v, scale: float) -> np.ndarray:
    """(n, 2) float64 millimetres from picture fractions."""
    out = np.empty((len(u), 2), dtype=np.float64)
    out[:, 0] = u
    out[:, 1] = v
    out *= scale
    return out
