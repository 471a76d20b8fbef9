"""Two Drawings of the same scene compared item by item: how far apart they are (mm).

A dot is matched with the other drawing's dot of the same vertex (and model), a
segment with the other's segment of the same edge (and model); the distance between
two matched segments is their Hausdorff distance (the farthest any point of either is
from the other), so the ends' order does not matter and a segment cut short counts as
much as one too long.  Items one side draws and the other does not are told apart.

    sample_edges(m, clipped, limit)      which edges to check past `limit`
    compare_drawings(a, b, ...)          a DrawingComparison of a against b
    error_levels(errors)                 the decade of each error, 1e-16 ... 10 mm

Pure numpy: the window's View ▸ Error against exact colours the picture with it, and
File ▸ Compare with a renderer… a student's segments.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from .checkrenderer import _answer, _Broken
from .drawing import Drawing

#: The errors error_levels() tells apart, in mm: one level per decade from the first
#: to the second (below the first: level 0; from the second up: the last level).
ERROR_RANGE = (1e-16, 10.0)
#: How many levels: one per decade of ERROR_RANGE (17).
ERROR_LEVELS = int(round(np.log10(ERROR_RANGE[1] / ERROR_RANGE[0])))


def error_levels(errors: np.ndarray) -> np.ndarray:
    """The decade of each error on the logarithmic scale ERROR_RANGE.

    Parameters
    ----------
    errors : (k,) float
        Distances in mm, 0 or more; NaN for an item not checked.

    Returns
    -------
    (k,) int64
        ``floor(log10(e / 1e-16))`` clipped to 0 … ERROR_LEVELS − 1: level L holds
        the errors from 1e-16·10^L to 1e-16·10^(L+1) mm (0 and everything below 1e-16
        is level 0; 10 mm and more the last level); −1 where the error is NaN.
    """
    e = np.asarray(errors, dtype=np.float64)
    out = np.full(e.shape, -1, dtype=np.int64)
    ok = ~np.isnan(e)
    lo = ERROR_RANGE[0]
    with np.errstate(divide="ignore"):
        # exact powers of ten land on their own decade despite log10's rounding
        decade = np.floor(np.log10(np.maximum(e[ok], lo) / lo) + 1e-9)
    out[ok] = np.clip(decade, 0, ERROR_LEVELS - 1).astype(np.int64)
    return out


def sample_edges(m: int, clipped: np.ndarray, limit: int, seed: int = 0) -> np.ndarray:
    """Which of m edges to check when there are more than `limit`.

    Parameters
    ----------
    m : int
        How many edges.
    clipped : (j,) int
        The edges that matter most (those clipping moved an end of): every one of
        them is taken, up to `limit` (past it, `limit` of them spread evenly).
    limit : int
        How many at most.
    seed : int
        The rest are drawn uniformly with this seed, so the same scene gives the
        same sample.

    Returns
    -------
    (min(m, limit),) int64
        Distinct edge indices, ascending.
    """
    if m <= limit:
        return np.arange(m, dtype=np.int64)
    first = np.unique(np.asarray(clipped, dtype=np.int64))
    first = first[(first >= 0) & (first < m)]
    if len(first) >= limit:
        return first[(np.arange(limit, dtype=np.int64) * len(first)) // limit]
    rest = np.setdiff1d(np.arange(m, dtype=np.int64), first, assume_unique=True)
    rng = np.random.default_rng(seed)
    more = rng.choice(rest, size=limit - len(first), replace=False)
    return np.sort(np.concatenate([first, more]))


@dataclass(frozen=True, eq=False)
class DrawingComparison:
    """A Drawing `a` item by item against another, `b`, of the same scene.

    Attributes
    ----------
    segment_error : (M_a,) float64
        Each of a's segments: its Hausdorff distance (mm) from b's segment of the
        same edge; NaN where it was not checked or b has none (see segment_only).
    segment_only : (M_a,) bool
        a's segments of checked edges that b does not draw.
    segment_match : (M_a,) int64
        The row of b's segment of the same edge, or −1.
    segment_missing : (M_b,) bool
        b's segments whose edge a does not draw.
    dot_error, dot_only, dot_match, dot_missing : (K_a,) or (K_b,)
        The same for the dots (matched by vertex): the distance between the two.
    edges_checked, vertices_checked : int
        How many edges and vertices were compared.
    """
    segment_error: np.ndarray
    segment_only: np.ndarray
    segment_match: np.ndarray
    segment_missing: np.ndarray
    dot_error: np.ndarray
    dot_only: np.ndarray
    dot_match: np.ndarray
    dot_missing: np.ndarray
    edges_checked: int
    vertices_checked: int

    @property
    def worst(self) -> float:
        """The largest error among the matched items (mm), 0.0 when none."""
        e = np.concatenate([self.segment_error, self.dot_error])
        e = e[~np.isnan(e)]
        return float(e.max()) if len(e) else 0.0

    @property
    def one_side(self) -> int:
        """How many items one side draws and the other does not."""
        return int(self.segment_only.sum() + self.segment_missing.sum()
                   + self.dot_only.sum() + self.dot_missing.sum())


def _keys(sources: np.ndarray | None, ids: np.ndarray, span: int) -> np.ndarray:
    return np.asarray(sources, np.int64) * span + np.asarray(ids, np.int64)


def _match(a_keys: np.ndarray, b_keys: np.ndarray) -> np.ndarray:
    """(len(a_keys),) int64: the row of b_keys equal to each a key, or −1."""
    order = np.argsort(b_keys, kind="stable")
    sorted_b = b_keys[order]
    at = np.searchsorted(sorted_b, a_keys)
    at_ok = np.minimum(at, max(len(sorted_b) - 1, 0))
    found = (at < len(sorted_b)) & (sorted_b[at_ok] == a_keys) if len(sorted_b) \
        else np.zeros(len(a_keys), bool)
    return np.where(found, order[at_ok] if len(sorted_b) else -1, -1).astype(np.int64)


def _checked(keys: np.ndarray, checked: np.ndarray | None) -> np.ndarray:
    if checked is None:
        return np.ones(len(keys), bool)
    return np.isin(keys, checked)


def point_segment_distance(p: np.ndarray, s: np.ndarray) -> np.ndarray:
    """The distance of points from segments, row by row.

    Parameters
    ----------
    p : (k, 2) float
    s : (k, 2, 2) float

    Returns
    -------
    (k,) float64
        mm; exactly 0 for a point on an end.
    """
    p = np.asarray(p, np.float64)
    s = np.asarray(s, np.float64)
    if len(p) == 0:
        return np.zeros(0)
    a, b = s[:, 0], s[:, 1]
    ab = b - a
    den = np.einsum("ij,ij->i", ab, ab)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        t = np.where(den > 0, np.einsum("ij,ij->i", p - a, ab) / den, 0.0)
        t = np.clip(np.nan_to_num(t), 0.0, 1.0)
        foot = np.hypot(*(p - (a + t[:, None] * ab)).T)
    ends = np.minimum(np.hypot(*(p - a).T), np.hypot(*(p - b).T))
    return np.minimum(foot, ends)


def segment_distance(s: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The Hausdorff distance between segments, row by row.

    Parameters
    ----------
    s, t : (k, 2, 2) float
        Segments in mm.

    Returns
    -------
    (k,) float64
        The farthest any point of one is from the other: for two segments, the
        largest of the four distances of an end from the other segment.
    """
    s = np.asarray(s, np.float64)
    t = np.asarray(t, np.float64)
    return np.max([point_segment_distance(s[:, 0], t), point_segment_distance(s[:, 1], t),
                   point_segment_distance(t[:, 0], s), point_segment_distance(t[:, 1], s)],
                  axis=0) if len(s) else np.zeros(0)


def compare_drawings(a: Drawing, b: Drawing, *, checked_edges: np.ndarray | None = None,
                     checked_vertices: np.ndarray | None = None,
                     dots: bool = True) -> DrawingComparison:
    """`a` against `b`, item by item (same scene, edges and vertices numbered alike).

    Parameters
    ----------
    a, b : Drawing
        One segment per drawn edge each (as render() gives); the models are told
        apart by their sources.
    checked_edges : (j, 2) int, optional
        The (model, edge) pairs that were checked, when `b` was drawn for a sample
        of the edges only: a's other segments get NaN and are not "only".  Default:
        every edge.
    checked_vertices : (j, 2) int, optional
        The same for the dots, (model, vertex).
    dots : bool
        Compare the dots too (False: a's dots, if any, are all unchecked, and b's
        are not missing).

    Returns
    -------
    DrawingComparison
    """
    span = 1 + max(_largest(x) for x in (a.segment_edges, b.segment_edges, a.dot_vertices,
                                          b.dot_vertices, checked_edges, checked_vertices))

    def keys_of(pairs: np.ndarray) -> np.ndarray:
        pairs = np.asarray(pairs, np.int64).reshape(-1, 2)
        return _keys(pairs[:, 0], pairs[:, 1], span)

    a_seg = _keys(a.segment_sources, a.segment_edges, span)
    b_seg = _keys(b.segment_sources, b.segment_edges, span)
    seg_error, seg_only, seg_match, seg_missing = _compare(
        a_seg, b_seg, _checked(a_seg, None if checked_edges is None else keys_of(checked_edges)),
        lambda i, j: segment_distance(a.segments[i], b.segments[j]))
    a_dot = _keys(a.dot_sources, a.dot_vertices, span)
    b_dot = _keys(b.dot_sources, b.dot_vertices, span)
    if dots:
        dot_error, dot_only, dot_match, dot_missing = _compare(
            a_dot, b_dot, _checked(a_dot, None if checked_vertices is None else keys_of(checked_vertices)),
            lambda i, j: np.hypot(*(a.dots[i] - b.dots[j]).T) if len(i) else np.zeros(0))
    else:
        dot_error = np.full(len(a_dot), np.nan)
        dot_only, dot_missing = np.zeros(len(a_dot), bool), np.zeros(len(b_dot), bool)
        dot_match = np.full(len(a_dot), -1, np.int64)
    n_edges = len(np.union1d(a_seg, b_seg) if checked_edges is None
                  else np.unique(keys_of(checked_edges)))
    n_vertices = 0 if not dots else len(np.union1d(a_dot, b_dot) if checked_vertices is None
                                        else np.unique(keys_of(checked_vertices)))
    return DrawingComparison(seg_error, seg_only, seg_match, seg_missing, dot_error,
                             dot_only, dot_match, dot_missing, n_edges, n_vertices)


def _largest(ids: np.ndarray | None) -> int:
    """The largest index among `ids` ((k,) indices, or (k, 2) pairs: their second
    column), 0 for none."""
    if ids is None:
        return 0
    ids = np.asarray(ids, np.int64)
    if ids.ndim == 2:
        ids = ids[:, 1]
    return int(ids.max()) if len(ids) else 0


def _compare(a_keys: np.ndarray, b_keys: np.ndarray, a_checked: np.ndarray,
             distance: Callable[[np.ndarray, np.ndarray], np.ndarray]
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    match = _match(a_keys, b_keys)
    match[~a_checked] = -1
    error = np.full(len(a_keys), np.nan)
    rows = np.flatnonzero(match >= 0)
    error[rows] = distance(rows, match[rows])
    only = a_checked & (match < 0)
    missing = ~np.isin(b_keys, a_keys[a_checked])
    return error, only, match, missing


def read_segments(answer: Any, m: int) -> tuple[np.ndarray, np.ndarray]:
    """What a renderer returned, as check_renderer reads it.

    Parameters
    ----------
    answer : Drawing or (segments, segment_edges)
        segments (k, 2, 2) numbers (mm), segment_edges (k,) integers (lists are fine).
    m : int
        How many edges the renderer was given.

    Returns
    -------
    segments : (k, 2, 2) float64
    segment_edges : (k,) int64

    Raises
    ------
    ValueError
        Saying what is wrong: not a Drawing or a pair, a wrong shape or type, an edge
        index out of range, or NaN or inf in a segment (which edge).
    """
    try:
        segs, edges = _answer(answer, m)
    except _Broken as e:
        raise ValueError(str(e)) from None
    bad = ~np.isfinite(segs).all(axis=(1, 2))
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise ValueError(f"{int(bad.sum())} of its {len(segs)} segments have NaN or inf "
                         f"(the first: edge {int(edges[k])}, {segs[k].tolist()})")
    return segs, edges
