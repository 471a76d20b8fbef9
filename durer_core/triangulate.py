"""Faces as triangles, for the graph-paper method (render_squares).

A convex face becomes a fan from its first vertex; a face with a reflex corner is
clipped ear by ear in the plane its Newell normal is closest to.  Every triangle
remembers the face it came from, so the caller reports the polygon's own index.

What does not depend on where the vertices are (the flat face table, the triangles of
the triangle faces, every bigger face's fan) is made once per set of faces and kept
(`prepared`): a turned copy (Model.rotated, transformed, translated) shares its
model's faces, so a rotate click finds it.  Only which bigger faces are convex is asked
again of each pose, and those that are not are ear-clipped in it, so the triangles are
exactly those a fresh triangulation of the pose gives.
"""

from __future__ import annotations

import math
import threading
import weakref
from collections import OrderedDict

import numpy as np

from .model import Model

#: Sets of faces whose pose-free triangles are kept (the scene's models, and a few
#: more): each costs about 80 bytes a triangle.
KEPT = 8


class FaceTable:
    """The faces of one model in a flat layout: `flat` (every face's vertex indices,
    one face after another), `starts` and `counts` (f,) int64."""

    def __init__(self, model: Model) -> None:
        faces = model.faces
        self.counts = np.fromiter(map(len, faces), dtype=np.int64, count=len(faces))
        self.flat = np.concatenate(faces) if faces else np.zeros(0, np.int64)
        self.starts = np.cumsum(self.counts) - self.counts


class Prepared:
    """The pose-free part of a model's triangulation.

    table   : FaceTable
    fan     : three (t,) intp, the corners of every face's fan (v0, v_i, v_i+1) in
              face order (a triangle face is its own), one array per corner; a bigger
              face's slots are overwritten by its ear clips in a pose where it is not
              convex
    face_of : (t,) intp, the face each triangle comes from
    first   : (f,) intp, the first triangle of each face (its k - 2 follow)
    big     : (b,) intp, the faces of more than 3 corners
    """

    def __init__(self, model: Model) -> None:
        r = self.table = FaceTable(model)
        f = len(r.counts)
        k = np.maximum(r.counts - 2, 0)
        self.first = np.cumsum(k) - k
        self.big = np.flatnonzero(r.counts > 3)
        if f and not len(self.big):                    # most big meshes: nothing to do
            fan = r.flat.reshape(-1, 3)
            self.face_of = np.arange(f, dtype=np.intp)
        else:
            fan = _fan(r, np.arange(f))
            self.face_of = np.repeat(np.arange(f, dtype=np.intp), k)
        # a column per corner, contiguous: the rays gather one corner at a time
        f0, f1, f2 = (np.ascontiguousarray(fan[:, a], dtype=np.intp) for a in range(3))
        self.fan = (f0, f1, f2)
        for a in (*self.fan, self.face_of, self.first, self.big):
            a.setflags(write=False)

    def triangles(self, vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Three (t,) intp, the triangles' corners for the pose `vertices` (n, 3): the
        fan, with each bigger face that is not convex there ear-clipped instead."""
        if not len(self.big):
            return self.fan
        concave = self.big[~_convex(vertices, self.table, self.big)]
        if not len(concave):
            return self.fan
        tris = np.stack(self.fan, axis=1)
        r = self.table
        for f in concave.tolist():
            idx = r.flat[r.starts[f]:r.starts[f] + r.counts[f]]
            tris[self.first[f]:self.first[f] + r.counts[f] - 2] = idx[ear_clip(vertices[idx])]
        t0, t1, t2 = (np.ascontiguousarray(tris[:, a]) for a in range(3))
        return t0, t1, t2


_kept: OrderedDict = OrderedDict()
_lock = threading.RLock()


def prepared(model: Model) -> Prepared:
    """The model's Prepared, made once for its faces and found again for every model
    that shares them.  Kept by the identity of the faces' first array, which lives
    exactly as long as some model holds those faces (then the entry goes too); at
    most KEPT sets, the least recently used dropped first."""
    faces = model.faces
    if not faces:
        return Prepared(model)
    key = id(faces[0])
    with _lock:
        entry = _kept.get(key)
        if entry is not None and entry[0]() is faces[0] and entry[1]() is faces[-1] \
                and entry[2] == len(faces):
            _kept.move_to_end(key)
            return entry[3]
    p = Prepared(model)

    def forget(r: weakref.ref, key: int = key) -> None:    # mypy cannot type a lambda with a default
        _forget(key, r)

    with _lock:
        ref = weakref.ref(faces[0], forget)
        _kept[key] = (ref, weakref.ref(faces[-1]), len(faces), p)
        _kept.move_to_end(key)
        while len(_kept) > KEPT:
            _kept.popitem(last=False)
    return p


def _forget(key: int, ref: weakref.ref) -> None:
    with _lock:
        entry = _kept.get(key)
        if entry is not None and entry[0] is ref:
            del _kept[key]


def triangulate(model: Model) -> tuple[np.ndarray, np.ndarray]:
    """(triangles (t, 3) int64 vertex indices, face_of (t,) int64), the triangles of
    every face in face order.  A triangle keeps its face's winding."""
    p = prepared(model)
    if not len(p.face_of):
        return np.zeros((0, 3), np.int64), np.zeros(0, np.int64)
    return np.stack(p.triangles(model.vertices), axis=1).astype(np.int64), p.face_of.astype(np.int64)


def _fan(r: FaceTable, faces: np.ndarray) -> np.ndarray:
    """(Σ (k - 2), 3): the fan (v0, v_i, v_i+1) of each face listed."""
    k = r.counts[faces] - 2
    first = np.repeat(r.starts[faces], k)
    step = np.arange(int(k.sum())) - np.repeat(np.cumsum(k) - k, k)
    return np.stack([r.flat[first], r.flat[first + step + 1], r.flat[first + step + 2]], axis=1)


def newell(vertices: np.ndarray, r: FaceTable, faces: np.ndarray) -> np.ndarray:
    """(len(faces), 3) Newell normals (twice the vector area, taken about each face's
    first vertex) of the faces listed."""
    if not len(faces):
        return np.zeros((0, 3))
    k = r.counts[faces]
    ends = np.cumsum(k)
    pos = np.arange(int(ends[-1])) - np.repeat(ends - k, k)          # corner within face
    first = np.repeat(r.starts[faces], k)
    nxt = np.where(pos + 1 < np.repeat(k, k), pos + 1, 0)
    p0 = vertices[r.flat[first]]
    a = vertices[r.flat[first + pos]] - p0
    b = vertices[r.flat[first + nxt]] - p0
    return np.add.reduceat(np.cross(a, b), ends - k, axis=0)


def _convex(vertices: np.ndarray, r: FaceTable, big: np.ndarray) -> np.ndarray:
    """(b,) bool for the faces `big` (b,) of more than 3 corners: no corner of the
    face turns against its Newell normal (a corner on a straight line counts as
    convex, its fan triangle is empty)."""
    if not len(big):
        return np.zeros(0, bool)
    p = vertices / max(float(np.abs(vertices).max()), 1e-300)       # no overflow near 1e300
    n = newell(p, r, big)
    k = r.counts[big]
    ends = np.cumsum(k)
    pos = np.arange(int(ends[-1])) - np.repeat(ends - k, k)
    kk = np.repeat(k, k)
    base = np.repeat(r.starts[big], k)
    cur = p[r.flat[base + pos]]
    prev = p[r.flat[base + (pos - 1) % kk]]
    nxt = p[r.flat[base + (pos + 1) % kk]]
    turn = np.einsum("ij,ij->i", np.cross(cur - prev, nxt - cur), np.repeat(n, k, axis=0))
    return np.minimum.reduceat(turn, ends - k) >= 0


def ear_clip(points: np.ndarray) -> np.ndarray:
    """(k - 2, 3) indices into points (k, 3) of triangles covering the simple polygon
    they outline, each wound as the polygon is.  Works in the coordinate plane the
    Newell normal is closest to; when rounding or a self-touching outline leaves no
    clean ear, the corner that turns most convexly is cut anyway, so it always ends."""
    k = len(points)
    # by a power of two (exact, barring coordinates below 2**-1022 of the largest: no
    # decision changes), so that the products below cannot overflow up to 1e300
    top = float(np.abs(points).max())
    if top > 0:
        points = np.ldexp(points, -math.frexp(top)[1])
    n = np.cross(points - points[0], np.roll(points, -1, axis=0) - points[0]).sum(axis=0)
    drop = int(np.argmax(np.abs(n)))
    u, v = (drop + 1) % 3, (drop + 2) % 3          # right-handed about the dropped axis
    if n[drop] < 0:                        # look from the side the normal points to
        u, v = v, u
    xy = points[:, [u, v]].tolist()
    left = list(range(k))
    out: list[tuple[int, ...]] = []

    def cross(a: int, b: int, c: int) -> float:
        return (xy[b][0] - xy[a][0]) * (xy[c][1] - xy[a][1]) - (xy[b][1] - xy[a][1]) * (xy[c][0] - xy[a][0])

    while len(left) > 3:
        m = len(left)
        best, best_turn = None, None
        for q in range(m):
            a, b, c = left[q - 1], left[q], left[(q + 1) % m]
            turn = cross(a, b, c)
            if best_turn is None or turn > best_turn:
                best, best_turn = q, turn
            if turn <= 0:
                continue
            if not any(cross(a, b, p) >= 0 and cross(b, c, p) >= 0 and cross(c, a, p) >= 0
                       for p in left if p not in (a, b, c) and xy[p] not in (xy[a], xy[b], xy[c])):
                best = q
                break
        assert best is not None     # m > 3 candidates: the first one sets it
        a, b, c = left[best - 1], left[best], left[(best + 1) % m]
        out.append((a, b, c))
        left.pop(best)
    out.append(tuple(left))
    return np.array(out, dtype=np.int64)
