"""Faces as triangles, for the graph-paper method (render_squares).

A convex face becomes a fan from its first vertex; a face with a reflex corner is
clipped ear by ear in the plane its Newell normal is closest to.  Every triangle
remembers the face it came from, so the caller reports the polygon's own index.
"""

from __future__ import annotations

import math

import numpy as np

from .model import Model


class FaceTable:
    """The faces of one model in a flat layout: `flat` (every face's vertex indices,
    one face after another), `starts` and `counts` (f,) int64."""

    def __init__(self, model: Model):
        faces = model.faces
        self.counts = np.fromiter(map(len, faces), dtype=np.int64, count=len(faces))
        self.flat = np.concatenate(faces) if faces else np.zeros(0, np.int64)
        self.starts = np.cumsum(self.counts) - self.counts


def triangulate(model: Model, table: FaceTable | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(triangles (t, 3) int64 vertex indices, face_of (t,) int64), the triangles of
    every face in face order.  A triangle keeps its face's winding."""
    r = FaceTable(model) if table is None else table
    if not len(r.counts):
        return np.zeros((0, 3), np.int64), np.zeros(0, np.int64)
    if (r.counts == 3).all():                       # most big meshes: nothing to do
        return r.flat.reshape(-1, 3), np.arange(len(r.counts), dtype=np.int64)
    convex = _convex(model.vertices, r)
    tris, owner = [_fan(r, np.flatnonzero(convex))], []
    owner.append(np.repeat(np.flatnonzero(convex), r.counts[convex] - 2))
    for k in np.flatnonzero(~convex).tolist():
        idx = r.flat[r.starts[k]:r.starts[k] + r.counts[k]]
        t = ear_clip(model.vertices[idx])
        tris.append(idx[t])
        owner.append(np.full(len(t), k, np.int64))
    tris, owner = np.concatenate(tris), np.concatenate(owner)
    # face order, so that the triangles of one face stay together and ties between
    # triangles are settled by the face index alone
    order = np.argsort(owner, kind="stable")
    return tris[order], owner[order]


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


def _convex(vertices: np.ndarray, r: FaceTable) -> np.ndarray:
    """(f,) bool: no corner of the face turns against its Newell normal (triangles
    always; a corner on a straight line counts as convex, its fan triangle is empty)."""
    out = r.counts == 3
    big = np.flatnonzero(~out)
    if not len(big):
        return out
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
    out[big] = np.minimum.reduceat(turn, ends - k) >= 0
    return out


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
    out = []

    def cross(a, b, c):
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
        a, b, c = left[best - 1], left[best], left[(best + 1) % m]
        out.append((a, b, c))
        left.pop(best)
    out.append(tuple(left))
    return np.array(out, dtype=np.int64)
