"""Faces: which ones face the eye (Exercise 3.3) and which edges are worth drawing
(section 3.3.1's "outlines and sharp edges").

Faces are ragged, so everything here works on one flat layout: `flat` (every face's
vertex indices, one face after another), `starts` (where each face begins) and
`counts`; a face's side i runs from flat[i] to nxt[i], the next vertex of the same
face.  Edges meet faces through their unordered vertex pair, as one int64 key
lo * n + hi.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction

import numpy as np
from numpy.typing import DTypeLike

from .model import Model
from .validate import validate_feature_angle


class _Runs:
    """The flat layout of model.faces."""

    def __init__(self, model: Model) -> None:
        faces = model.faces
        self.n = len(model.vertices)
        self.counts = np.fromiter(map(len, faces), dtype=np.int64, count=len(faces))
        self.flat = np.concatenate(faces) if faces else np.zeros(0, np.int64)
        ends = np.cumsum(self.counts)
        self.starts = ends - self.counts
        self.face_of = np.repeat(np.arange(len(faces), dtype=np.int64), self.counts)
        self.nxt = np.arange(1, len(self.flat) + 1, dtype=np.int64)
        self.nxt[ends - 1] = self.starts              # the last vertex closes the face
        a, b = self.flat, self.flat.take(self.nxt)
        self.side_keys = np.minimum(a, b) * self.n + np.maximum(a, b)
        # which way each side runs along its edge (from the lower vertex index?)
        self.forward = a < b


def _edge_keys(edges: np.ndarray, n: int) -> np.ndarray:
    return edges.min(axis=1) * n + edges.max(axis=1)


def _scaled(vertices: np.ndarray, dtype: DTypeLike) -> np.ndarray:
    """The vertices times a power of two that brings the largest to [0.5, 1): the
    signs and directions of the cross and dot products below do not change (barring
    underflow), and products of three coordinates cannot overflow near 1e300."""
    m = float(np.abs(vertices).max()) if vertices.size else 0.0
    k = -math.frexp(m)[1] if m > 0 else 0
    return np.ldexp(vertices, k).astype(dtype)


def _newell(p: np.ndarray, r: _Runs) -> np.ndarray:
    """(f, 3) Newell normals: the sum over each face of (Pi - P0) x (Pi+1 - P0),
    which is twice the polygon's vector area (taken about P0 to lose less to
    rounding than about the origin)."""
    if not len(r.flat):
        return np.zeros((0, 3), p.dtype)
    if (r.counts == 3).all():            # a triangle's is its one cross product
        t = r.flat.reshape(-1, 3)
        p0 = p.take(t[:, 0], axis=0)
        return _cross_rows(p.take(t[:, 1], axis=0) - p0, p.take(t[:, 2], axis=0) - p0)
    p0 = p.take(r.flat.take(r.starts.take(r.face_of)), axis=0)
    a = p.take(r.flat, axis=0) - p0
    b = p.take(r.flat.take(r.nxt), axis=0) - p0
    return np.add.reduceat(_cross_rows(a, b), r.starts, axis=0)


def _cross_rows(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(k, 3) row-wise a x b, by columns (np.cross is several times slower)."""
    ax, ay, az = a.T
    bx, by, bz = b.T
    out = np.empty_like(a)
    np.subtract(ay * bz, az * by, out=out[:, 0])
    np.subtract(az * bx, ax * bz, out=out[:, 1])
    np.subtract(ax * by, ay * bx, out=out[:, 2])
    return out


def _visible_faces_float(model: Model, r: _Runs, dtype: DTypeLike) -> np.ndarray:
    """(f,) bool: (P0 - E) . n < 0 with E = 0 and n = (P1 - P0) x (P2 - P0), or the
    Newell normal where the first three vertices are collinear (n = 0)."""
    p = _scaled(model.vertices, dtype)
    p0 = p.take(r.flat.take(r.starts), axis=0)
    n = _cross_rows(p.take(r.flat.take(r.starts + 1), axis=0) - p0,
                    p.take(r.flat.take(r.starts + 2), axis=0) - p0)
    flat0 = ~n.any(axis=1)
    if flat0.any():
        n[flat0] = _newell(p, r)[flat0]
    return np.einsum("ij,ij->i", p0, n) < 0


def _visible_faces_exact(model: Model) -> np.ndarray:
    """The same rule decided with Fractions (a loop per face: the exact oracle)."""
    pts = model.vertices.tolist()
    out = np.zeros(len(model.faces), dtype=bool)
    for k, face in enumerate(model.faces):
        q = [tuple(Fraction(c) for c in pts[i]) for i in face.tolist()]
        p0 = q[0]
        n = _cross(_sub(q[1], p0), _sub(q[2], p0))
        if not any(n):
            n = (Fraction(0),) * 3
            for a, b in zip(q[1:], q[2:], strict=False):
                n = tuple(x + y for x, y in zip(n, _cross(_sub(a, p0), _sub(b, p0)),
                                                 strict=True))
        out[k] = sum(x * y for x, y in zip(p0, n, strict=True)) < 0
    return out


def _sub(a: Sequence[Fraction], b: Sequence[Fraction]) -> tuple[Fraction, ...]:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _cross(a: Sequence[Fraction], b: Sequence[Fraction]) -> tuple[Fraction, ...]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def culled(model: Model, precision: str) -> tuple[np.ndarray, np.ndarray]:
    """(edges kept : ascending int64 indices, vertices that may get a dot : (n,) bool)
    under back-face culling.  The caller handles a model with no faces."""
    r = _Runs(model)
    if precision == "exact":
        vis = _visible_faces_exact(model)
    else:
        vis = _visible_faces_float(model, r,
                                   np.float32 if precision == "float32" else np.float64)
    side_vis = vis.take(r.face_of)
    order, first, count, pos, found = _sides_of_edges(model, r)
    # how many visible sides each run of equal keys holds, from one cumulative sum
    seen = np.concatenate(([0], np.cumsum(side_vis.take(order))))
    start = first.take(pos)
    shown = found & (seen.take(start + count.take(pos)) > seen.take(start))
    faceless = ~found
    keep = faceless | shown
    dot = np.zeros(r.n, dtype=bool)
    dot[r.flat[side_vis]] = True
    dot[model.edges[faceless].ravel()] = True
    on_edge = np.zeros(r.n, dtype=bool)
    on_edge[model.edges.ravel()] = True
    dot |= ~on_edge
    return np.flatnonzero(keep), dot


def _sides_of_edges(model: Model, r: _Runs) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                    np.ndarray, np.ndarray]:
    """Which faces' sides each edge is, by one sort of the sides' keys: (order of the
    sides, start of each run of one key in that order, the run's length, for each
    edge the run it looks up, whether that run is its key)."""
    order = np.argsort(r.side_keys)
    skeys = r.side_keys.take(order)
    first = np.flatnonzero(np.concatenate(([True], skeys[1:] != skeys[:-1])))
    uniq = skeys.take(first)
    count = np.diff(np.append(first, len(skeys)))
    keys = _edge_keys(model.edges, r.n)
    pos = np.minimum(np.searchsorted(uniq, keys), len(uniq) - 1)
    return order, first, count, pos, uniq.take(pos) == keys


def feature_edge_indices(model: Model, angle: float = 1.0) -> np.ndarray:
    """The indices of the edges `feature_edges` keeps.

    Parameters
    ----------
    model : Model
    angle : float
        The feature angle, degrees in [0, 180] (see `feature_edges`).

    Returns
    -------
    (k,) int64
        Ascending indices into ``model.edges``.

    Raises
    ------
    ValueError
        For an angle outside [0, 180] or not finite.
    """
    a = validate_feature_angle(angle)
    m = len(model.edges)
    if not model.faces or not m:
        return np.arange(m, dtype=np.int64)
    r = _Runs(model)
    order, first, count, pos, found = _sides_of_edges(model, r)
    two = found & (count.take(pos) == 2)
    # every edge is kept except one shared by exactly two faces that meet within `a`
    keep = ~two
    j = np.flatnonzero(two)
    s1 = order.take(first.take(pos.take(j)))         # the edge's two sides
    s2 = order.take(first.take(pos.take(j)) + 1)
    f1, f2 = r.face_of.take(s1), r.face_of.take(s2)
    normals = _newell(_scaled(model.vertices, np.float64), r)
    n1, n2 = normals.take(f1, axis=0), normals.take(f2, axis=0)
    # atan2(|n1 x n2|, n1 . n2): unlike acos it is accurate near 0 and 180
    cross = np.sqrt(np.square(_cross_rows(n1, n2)).sum(axis=1))
    dot = np.einsum("ij,ij->i", n1, n2)
    # two faces wound consistently across the edge run along it in opposite
    # directions: then the angle between their normals (0 flat, 180 folded shut);
    # otherwise the normals' signs mean nothing and only their lines are compared
    odd = np.flatnonzero(r.forward.take(s1) == r.forward.take(s2))   # not consistent
    if odd.size:
        dot[odd] = np.abs(dot.take(odd))
    theta = np.degrees(np.arctan2(cross, dot))
    # a face with no area has no plane to compare; the same face twice is not a fold
    flat = (theta <= a) & (f1 != f2) & n1.any(axis=1) & n2.any(axis=1)
    keep[j] = ~flat
    return np.flatnonzero(keep)


def feature_edges(model: Model, angle: float = 1.0) -> Model:
    """The model with only the edges worth drawing: outlines and sharp edges (§3.3.1).

    Every edge is kept except those shared by exactly two faces that meet at a
    feature angle of `angle` degrees or less (a triangulation's diagonals, for the
    default 1).  The feature angle is the angle
    between the two faces' normals (0 where they lie flat, 90 at a cube's edge, 180
    where they fold back onto each other), as Blender's sharp edges and trimesh's
    face_adjacency_angles measure it, wherever the two faces are wound consistently
    across the edge (they run along it in opposite directions).  Where they are not
    (a mesh wound inconsistently) the normals' signs mean nothing, and the angle is
    the unsigned one between their planes, min(a, 180 - a).  Boundary edges (one
    face), edges of three or more faces and edges of no face stay.

    Parameters
    ----------
    model : Model
    angle : float
        Degrees, in [0, 180].

    Returns
    -------
    Model
        Its vertices and faces shared with `model`, its edges a subset in order.

    Raises
    ------
    ValueError
        For an angle outside [0, 180] or not finite.
    """
    keep = feature_edge_indices(model, angle)
    return model.with_edges(model.edges.take(keep, axis=0))
