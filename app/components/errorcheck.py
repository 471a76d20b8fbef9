"""View ▸ Error against exact and File ▸ Compare with a renderer…: what is compared
with the exact answer, and the answer (no Qt).

    check(picture, limit, renderer=None, progress=None) -> Checked

For the Picture on screen: the exact answer (dc.render in "exact") of a sample of its
edges (every one up to LIMIT; past it every clipped edge of every model up to the
limit and the rest uniformly over all the models' edges, dc.sample_edges) and of their
vertices, then the picture's dots and segments against it, and a renderer's (a
student's function) segments against it.
The results are kept by (model, edge) and (model, vertex), so they colour any later
drawing of the same scene (a rotate click: the old colours until the new answer).

What is checked: with Feature edges only, Cull back faces or hidden lines, the edges
the picture draws (an edge either side leaves out is then not seen); otherwise every
edge of the scene, so an edge the picture drops but the exact answer draws shows as
missing.  With culling the exact dots are those of the vertices the picture dots.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

import durer_core as dc

from .controller import Picture
from .rendering import HiddenLines

#: progress(done, total) -> False to stop (dc.Cancelled is raised), else None
Progress = Callable[[int, int], "bool | None"]

#: Past this many edges, the exact answer is computed for a sample of this many.
LIMIT = 2_000


@dataclass(frozen=True, eq=False)
class Keyed:
    """Errors kept by item, to colour any drawing of the scene.

    keys    : (j,) int64 sorted, model * span + index (edge or vertex)
    error   : (j,) float64 mm, NaN where only one side draws it
    only    : (j,) bool, drawn by the compared side but not by the exact answer
    """
    keys: np.ndarray
    error: np.ndarray
    only: np.ndarray
    span: int

    @staticmethod
    def of(sources: np.ndarray | None, ids: np.ndarray, error: np.ndarray, only: np.ndarray,
           span: int) -> "Keyed":
        keep = ~np.isnan(error) | only
        keys = np.asarray(sources, np.int64)[keep] * span + np.asarray(ids, np.int64)[keep]
        order = np.argsort(keys, kind="stable")
        return Keyed(keys[order], np.asarray(error)[keep][order], np.asarray(only)[keep][order],
                     span)

    def lookup(self, sources: np.ndarray | None, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(error (k,) NaN where not known, only (k,) bool) of the items (sources, ids)."""
        q = np.asarray(sources, np.int64) * self.span + np.asarray(ids, np.int64)
        error = np.full(len(q), np.nan)
        only = np.zeros(len(q), bool)
        if not len(self.keys) or not len(q):
            return error, only
        at = np.minimum(np.searchsorted(self.keys, q), len(self.keys) - 1)
        hit = self.keys[at] == q
        error[hit] = self.error[at[hit]]
        only[hit] = self.only[at[hit]]
        return error, only


@dataclass(frozen=True, eq=False)
class Reference:
    """The exact answer for a picture's sample.

    picture          : the Picture it was made for
    exact            : dc.Drawing of the sampled edges and vertices, numbered as the
                       picture's (sources, edges, vertices)
    checked_edges    : (j, 2) int64 (model, edge) pairs sampled
    checked_vertices : (i, 2) int64 (model, vertex) pairs sampled
    candidates       : how many edges the sample was drawn from
    seconds          : what the exact render took
    """
    picture: Picture
    exact: dc.Drawing
    checked_edges: np.ndarray
    checked_vertices: np.ndarray
    candidates: int
    seconds: float

    @property
    def sampled(self) -> bool:
        return len(self.checked_edges) < self.candidates


@dataclass(frozen=True, eq=False)
class Result:
    """One side (the picture, or a renderer) against the exact answer.

    segments, dots : Keyed errors
    missing        : dc.Drawing of the exact answer's items this side does not draw
                     (its segments drawn dashed, its dots as rings)
    worst          : the largest error (mm) among the matched items
    one_side       : how many items one side draws and the other does not
    edges_checked, vertices_checked : how many were compared
    """
    segments: Keyed
    dots: Keyed
    missing: dc.Drawing
    worst: float
    one_side: int
    edges_checked: int
    vertices_checked: int


@dataclass(frozen=True, eq=False)
class Answer:
    """What a renderer drew for the picture: its Drawing (segments only, sources and
    edges numbered as the picture's), or why it could not be had (`error`: the
    message; the drawing then has nothing)."""
    name: str
    drawing: dc.Drawing | None
    error: str = ""
    seconds: float = 0.0


@dataclass(frozen=True, eq=False)
class Checked:
    """A check's outcome: the reference, the picture's Result (View ▸ Error against
    exact; None when not asked), the renderer's Answer and Result (None without one,
    or when its answer is an error)."""
    reference: Reference
    picture: Result | None
    answer: Answer | None
    renderer: Result | None


def _span(models: tuple) -> int:
    return 1 + max([1] + [max(len(m.vertices), len(m.edges)) for m in models])


def reference(picture: Picture, limit: int = LIMIT, progress: Progress | None = None
              ) -> Reference:
    """The exact answer for a sample of the picture's edges (see the module).

    Parameters
    ----------
    picture : Picture
    limit : int
        At most this many edges in all: every model's clipped edges first, then the
        rest uniformly over all the models' (see _sample); every vertex when the
        models have no more than this many in all, else the sampled edges' ends.
    progress : callable, optional
        progress(done, total) -> False to stop (dc.Cancelled is raised).

    Returns
    -------
    Reference
    """
    t0 = time.perf_counter()
    models, choices, d = picture.models, picture.choices, picture.drawing
    drawn_only = choices.features or choices.cull or picture.hidden is not None
    seg_sources, seg_edges = d.segment_sources, d.segment_edges
    if isinstance(picture.hidden, HiddenLines):
        h = picture.hidden.hidden
        seg_sources = np.concatenate([seg_sources, h.segment_sources])
        seg_edges = np.concatenate([seg_edges, h.segment_edges])
    candidates, clipped = [], []
    for k, m in enumerate(models):
        mine = seg_sources == k
        if drawn_only:
            candidates.append(np.unique(seg_edges[mine]))
        else:
            candidates.append(np.arange(len(m.edges), dtype=np.int64))
        cut = d.segment_clipped.any(axis=1) & (d.segment_sources == k)
        clipped.append(np.unique(d.segment_edges[cut]))
    total = sum(len(c) for c in candidates)
    samples = _sample(candidates, clipped, limit)
    every_vertex = sum(len(m.vertices) for m in models) <= limit
    parts, edge_pairs, vertex_pairs, plans = [], [], [], []
    for k, (m, sample) in enumerate(zip(models, samples, strict=True)):
        needed = np.unique(m.edges.take(sample, axis=0))
        dots = np.arange(len(m.vertices), dtype=np.int64) if every_vertex else needed
        if choices.cull:
            dots = np.intersect1d(dots, d.dot_vertices[d.dot_sources == k])
        plans.append((m, sample, np.union1d(needed, dots), dots))
    done = 0
    whole = max(sum(len(p[1]) + len(p[2]) for p in plans), 1)
    for k, (m, sample, used, dots) in enumerate(plans):
        sub = dc.Model(m.vertices.take(used, axis=0),
                       np.searchsorted(used, m.edges.take(sample, axis=0)).reshape(-1, 2))
        shifted = None if progress is None else \
            (lambda n, _t, base=done: progress(base + n, whole))
        e = dc.render(sub, picture.state.view, precision="exact", progress=shifted)
        dot_v = used.take(e.dot_vertices)
        keep = np.isin(dot_v, dots)
        parts.append(dc.Drawing(e.dots[keep], dot_v[keep], e.segments,
                                sample.take(e.segment_edges), e.segment_clipped, e.scale))
        edge_pairs.append(np.stack([np.full(len(sample), k), sample], axis=1))
        vertex_pairs.append(np.stack([np.full(len(dots), k), dots], axis=1))
        done += len(sample) + len(used)
    exact = dc.composite(parts) if parts else dc.render(dc.Model(np.zeros((0, 3)), []),
                                                        picture.state.view)
    return Reference(picture, exact, np.concatenate(edge_pairs).astype(np.int64).reshape(-1, 2),
                     np.concatenate(vertex_pairs).astype(np.int64).reshape(-1, 2), total,
                     time.perf_counter() - t0)


def _sample(candidates: list[np.ndarray], clipped: list[np.ndarray], limit: int
            ) -> list[np.ndarray]:
    """Which edges of each model to check: all of them up to `limit` in all; past it
    the clipped ones of every model first (up to the limit; past it that many spread
    evenly over them), then the rest drawn uniformly from every model's together
    (dc.sample_edges over the models' candidates one after the other).

    Parameters
    ----------
    candidates : list of (c_k,) int64
        Each model's edges that may be checked, ascending.
    clipped : list of (j_k,) int64
        Each model's edges that clipping moved an end of.
    limit : int
        At most this many edges in all.

    Returns
    -------
    list of (s_k,) int64
        Each model's sampled edges, ascending; the s_k add up to min(limit, Σ c_k).
    """
    sizes = np.array([len(c) for c in candidates], dtype=np.int64)
    starts = np.concatenate([[0], np.cumsum(sizes)])
    first = np.concatenate([np.zeros(0, np.int64)] + [
        start + np.flatnonzero(np.isin(cand, cut))
        for start, cand, cut in zip(starts[:-1], candidates, clipped, strict=True)])
    pick = dc.sample_edges(int(starts[-1]), first, limit, seed=0)
    return [cand.take(pick[(pick >= lo) & (pick < hi)] - lo)
            for cand, lo, hi in zip(candidates, starts[:-1], starts[1:], strict=True)]


def _float_sample(ref: Reference) -> dc.Drawing:
    """The picture's arithmetic on the sampled edges alone (for a picture whose
    segments are hidden lines' pieces, which match no exact segment one to one)."""
    p = ref.picture
    parts = []
    for k, m in enumerate(p.models):
        sample = ref.checked_edges[ref.checked_edges[:, 0] == k, 1]
        used = ref.checked_vertices[ref.checked_vertices[:, 0] == k, 1]
        used = np.union1d(used, np.unique(m.edges.take(sample, axis=0)))
        sub = dc.Model(m.vertices.take(used, axis=0),
                       np.searchsorted(used, m.edges.take(sample, axis=0)).reshape(-1, 2))
        f = dc.render(sub, p.state.view, precision=p.choices.precision,
                      strategy=p.choices.strategy)
        parts.append(dc.Drawing(f.dots, used.take(f.dot_vertices), f.segments,
                                sample.take(f.segment_edges), f.segment_clipped, f.scale))
    return dc.composite(parts)


def compare(ref: Reference, drawing: dc.Drawing, dots: bool = True) -> Result:
    """`drawing` (numbered as the picture's) against the reference's exact answer."""
    span = _span(ref.picture.models)
    c = dc.compare_drawings(drawing, ref.exact, checked_edges=ref.checked_edges,
                            checked_vertices=ref.checked_vertices, dots=dots)
    e = ref.exact
    missing = dc.Drawing(e.dots[c.dot_missing], e.dot_vertices[c.dot_missing],
                         e.segments[c.segment_missing], e.segment_edges[c.segment_missing],
                         e.segment_clipped[c.segment_missing], e.scale,
                         np.asarray(e.dot_sources)[c.dot_missing],
                         np.asarray(e.segment_sources)[c.segment_missing])
    return Result(Keyed.of(drawing.segment_sources, drawing.segment_edges, c.segment_error,
                           c.segment_only, span),
                  Keyed.of(drawing.dot_sources, drawing.dot_vertices, c.dot_error,
                           c.dot_only, span),
                  missing, c.worst, c.one_side, c.edges_checked, c.vertices_checked)


def picture_result(ref: Reference) -> Result:
    """The picture on screen against the exact answer."""
    p = ref.picture
    drawing = p.drawing if p.hidden is None else _float_sample(ref)
    return compare(ref, drawing)


def check(picture: Picture, limit: int = LIMIT, renderer: Callable | None = None,
          name: str = "", errors: bool = True, progress: Progress | None = None) -> Checked:
    """The reference for `picture`; the picture against it when `errors`; and, with a
    `renderer` (fn(vertices, edges, view)), its answer against it."""
    answer = None
    if renderer is not None:
        from .comparing import run_renderer
        answer = run_renderer(renderer, name, picture)
    ref = reference(picture, limit, progress)
    mine = picture_result(ref) if errors else None
    theirs = None
    if answer is not None and answer.drawing is not None:
        theirs = compare(ref, answer.drawing, dots=False)
    return Checked(ref, mine, answer, theirs)


def checked_text(result: Result, ref: Reference) -> str:
    """ "2,000 of 10,000 edges and 3,611 vertices" (what was checked)."""
    edges = (f"{result.edges_checked:,} of {ref.candidates:,} edges" if ref.sampled
             else f"{result.edges_checked:,} edge{'s' if result.edges_checked != 1 else ''}")
    if result.vertices_checked:
        edges += f" and {result.vertices_checked:,} vertices"
    return edges


def status_text(result: Result, ref: Reference, who: str = "") -> str:
    """The status bar's line: "float32 vs exact: worst 3.1e-05 mm, 2,000 of 10,000
    edges and 3,611 vertices checked; 2 drawn by one side only"."""
    text = (f"{who or 'vs exact'}: worst {format_mm(result.worst)}, "
            f"{checked_text(result, ref)} checked")
    if result.one_side:
        text += f"; {result.one_side:,} drawn by one side only"
    return text


def format_mm(error: float) -> str:
    """3.1e-05 mm; 0 mm for none."""
    return "0 mm" if error == 0 else f"{error:.2g} mm" if error >= 0.01 else f"{error:.1e} mm"


def error_line(error: float, only: bool, known: bool = True, who: str = "here") -> str:
    """The tooltip's line for one item (`who` drew it: "here", "by it")."""
    if only:
        return f"drawn {who} but not by the exact answer"
    if not known or np.isnan(error):
        return "not checked (outside the sample)"
    return f"{format_mm(error)} from exact"
