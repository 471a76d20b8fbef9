"""The scene as visible_lines sees it: its drawn segments and dots (the items) and
its faces' triangles, with what the rule needs to know of them: which edges are sides
of which faces, which triangle sides are crossed by the line of sight (shared with a
triangle on the other side of it), and which back faces hide nothing more because
they belong to a closed surface wholly beyond the near plane."""

from __future__ import annotations

import math

import numpy as np

from .model import Model
from .triangulate import FaceTable, triangulate
from .view import View
from .visgrid import _expand, stable_sort


def scaled(x: np.ndarray, k: int) -> np.ndarray:
    """x * 2**k, the same bits as np.ldexp(x, k) (a product by a power of two is
    exact, or correctly rounded below the normal range, as ldexp is), at a fraction
    of its cost: ldexp is a call per number."""
    if -1000 < k < 1000:
        return np.multiply(x, 2.0 ** k)
    return np.ldexp(x, k)


#: Rows whose temporaries are made at once, where each row's numbers are its own
#: (some megabytes a temporary: reused, not fresh memory each time).
BLOCK = 1 << 16


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(k,) row-wise a . b, always summed x + y + z in that order (so that the two
    triangles sharing a side get exactly opposite e_k)."""
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]



class Scene:
    """The scene's items (its drawn segments, then its dots) and its triangles, in
    the eye's coordinates times 2**k (k: the largest coordinate to [0.5, 1), so that
    no product of three coordinates overflows or underflows).

    Items: ends (N, 2, 2) mm as render() drew them, A and B (N, 3) their clipped 3D
    ends (unscaled; a dot's A = B = its vertex), model (N,), edge (N,) the model's
    edge (-1 for a dot), vertex (N,) the dot's vertex (-1 for a segment), and, for
    the segments, clipped (n_seg, 2) and params (n_seg, 2) from the render.
    Triangles: corners (T, 3, 3) scaled, tri_model, tri_face (T,), tri_vertices
    (T, 3).  incidence: sorted keys edge_gid * F + face_gid of every (edge, face)
    whose face has that edge as a side."""

    def __init__(self, models, drawings, view: View) -> None:
        self.models, self.drawings, self.view = models, drawings, view
        self.scale = float(view.scale)
        big = max((m.max_abs for m in models), default=0.0)
        self.k = -math.frexp(big)[1] if big > 0 else 0
        ends, a, b, model, edge, vertex, clipped, params = [], [], [], [], [], [], [], []
        for i, (m, d) in enumerate(zip(models, drawings, strict=True)):
            e = m.edges.take(d.segment_edges, axis=0)
            va, vb = m.vertices.take(e[:, 0], axis=0), m.vertices.take(e[:, 1], axis=0)
            p = d.segment_params
            c = d.segment_clipped
            # each clipped end from its own vertex, as the depths are (computed
            # for the clipped rows only: the same numbers, without six temporaries
            # of the whole drawing's size)
            ra, rb = np.flatnonzero(c[:, 0]), np.flatnonzero(c[:, 1])
            na = va[ra] + p[ra, :1] * (vb[ra] - va[ra])
            nb = vb[rb] + (1 - p[rb, 1:]) * (va[rb] - vb[rb])
            va[ra], vb[rb] = na, nb                   # (the gathers are ours)
            aa, bb = va, vb
            ends.append(d.segments)
            a.append(aa)
            b.append(bb)
            model.append(np.full(len(e), i, np.int64))
            edge.append(d.segment_edges)
            vertex.append(np.full(len(e), -1, np.int64))
            clipped.append(c)
            params.append(p)
        self.n_seg = sum(len(x) for x in edge)
        for i, (m, d) in enumerate(zip(models, drawings, strict=True)):
            v = m.vertices.take(d.dot_vertices, axis=0)
            ends.append(np.repeat(d.dots[:, None, :], 2, axis=1))
            a.append(v)
            b.append(v)
            model.append(np.full(len(v), i, np.int64))
            edge.append(np.full(len(v), -1, np.int64))
            vertex.append(d.dot_vertices)
        cat = _cat
        self.ends = cat(ends, (2, 2), np.float64)
        self.A, self.B = cat(a, (3,), np.float64), cat(b, (3,), np.float64)
        self.model, self.edge = cat(model, (), np.int64), cat(edge, (), np.int64)
        self.vertex = cat(vertex, (), np.int64)
        self.clipped = cat(clipped, (2,), bool)
        self.params = cat(params, (2,), np.float64)
        # each segment end's vertex (-1 where clipping moved it), and which dots are
        # at no such end (only those need testing as items of their own in float64)
        ev = [np.where(d.segment_clipped, -1, m.edges.take(d.segment_edges, axis=0))
              for m, d in zip(models, drawings, strict=True)]
        self.end_vertex = cat(ev, (2,), np.int64)
        self.n_vertex = max((len(m.vertices) for m in models), default=0) + 1
        self.dot_key = self.model[self.n_seg:] * self.n_vertex + self.vertex[self.n_seg:]
        self.lonely = self._lonely(np.ones(self.n_seg, bool))
        self._item_gid: np.ndarray | None = None
        self._item_sv: np.ndarray | None = None
        self._tri_sv: np.ndarray | None = None
        self._tri_three: np.ndarray | None = None
        #: (6, N) the items' ends scaled, a row per coordinate (visibility's to make)
        self.scaled_ends: np.ndarray | None = None
        self._tri_fgid: np.ndarray | None = None
        self._triangles()

    def _triangles(self) -> None:
        corners, tm, tf, tv, tc, inc, tw, fs = [], [], [], [], [], [], [], []
        self.edge_offset = np.cumsum([0] + [len(m.edges) for m in self.models])
        self.face_offset = np.cumsum([0] + [len(m.faces) for m in self.models])
        self.n_faces = int(self.face_offset[-1])
        for i, m in enumerate(self.models):
            if not m.faces:
                continue
            table = FaceTable(m)
            tris, face_of = triangulate(m)
            corners.append(scaled(m.vertices, self.k).take(tris, axis=0))
            tm.append(np.full(len(tris), i, np.int64))
            tf.append(face_of)
            tv.append(tris)
            opp, twin = _neighbours(m, tris)
            tc.append(opp)
            tw.append(np.where(twin >= 0, twin + sum(len(x) for x in tv[:-1]), -1))
            fs.append(table.counts[face_of])
            inc.append(_incidence(m, table, self.edge_offset[i], self.face_offset[i],
                                  self.n_faces))
        self.corners = _cat(corners, (3, 3), np.float64)
        self.tri_model, self.tri_face = _cat(tm, (), np.int64), _cat(tf, (), np.int64)
        self.tri_vertices = _cat(tv, (3,), np.int64)
        # per side: the one other triangle that has it (-1 if none or several), and
        # each triangle's face's number of corners
        self.tri_twin = _cat(tw, (3,), np.int64)
        self.tri_face_size = _cat(fs, (), np.int64)
        # per side: the opposite corner of the one other triangle sharing it (-1 if
        # none, or several), as an index into the scene's stacked vertices
        opp = _cat(tc, (3,), np.int64)
        self.vertex_offset = np.cumsum([0] + [len(m.vertices) for m in self.models])
        base = self.vertex_offset[self.tri_model][:, None]
        self.tri_opp = np.where(opp >= 0, opp + base, -1)
        self.all_vertices = scaled(_cat([m.vertices for m in self.models], (3,), np.float64),
                                   self.k)
        self.tri_inner = _crossed_sides(self.corners, self.tri_opp, self.all_vertices)
        near = float(np.ldexp(self.view.near, self.k))
        self.tri_redundant, self.tri_comp = _redundant(self.corners, self.tri_model,
                                                       self.tri_vertices, self.vertex_offset,
                                                       near)
        self.incidence = np.sort(_cat(inc, (), np.int64))

    def drop_triangles(self) -> None:
        """Let go of what only the pairs need (the triangles' geometry and
        neighbours, the incidences, the render's drawings) before the pieces are
        assembled: some 450 MB at 1e6 edges, the peak's share.  Kept: the items,
        and each triangle's model and face (to name the face hiding a piece)."""
        for name in ("corners", "tri_vertices", "tri_twin", "tri_face_size", "tri_opp",
                     "all_vertices", "tri_inner", "tri_redundant", "tri_comp",
                     "incidence", "drawings", "scaled_ends"):
            setattr(self, name, None)
        self._item_gid = self._tri_fgid = None
        self._item_sv = self._tri_sv = self._tri_three = None

    def edge_gid(self, items: np.ndarray) -> np.ndarray:
        """(k,) the items' edges numbered over the scene (-1 for dots)."""
        e = self.edge[items]
        return np.where(e >= 0, self.edge_offset[self.model[items]] + e, -1)

    def behind_segments(self, live: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """((n_seg,) bool, (n_seg,) int64): the segments hidden whole, ends apart, by the closed surface
        they lie on: their edge is a side of exactly two triangles, both back faces of
        a closed surface wholly beyond the near plane (tri_redundant) none of whose
        triangles is seen edge-on (live (T,) False).

        Why: just before a point P inside such an edge, the line of sight is on the
        inner side of both triangles' planes (their outward normals point away from
        the eye), so inside the surface whether the edge is convex or not; the eye
        being outside, the line entered it at a point strictly nearer than P, through
        a front triangle or a side two front ones share (crossed, so inside: hidden),
        or a corner (one point of the edge at most).  A fold between a front and a
        back triangle is passed, not crossed, and with no triangle edge-on no line
        runs along one.  The ends are vertices that may lie on the outline: they are
        decided as dots.  The second array: each such segment's surface (tri_comp)."""
        n_seg = self.n_seg
        out = np.zeros(n_seg, bool)
        if not n_seg or not len(self.corners):
            return out, np.zeros(n_seg, np.int64)
        bad = np.bincount(self.tri_comp[~live], minlength=int(self.tri_comp.max()) + 1) > 0
        sure = self.tri_redundant & ~bad[self.tri_comp]
        if not sure.any():
            return out, np.zeros(n_seg, np.int64)
        n = int(self.vertex_offset[-1])
        v = self.tri_vertices + self.vertex_offset[self.tri_model][:, None]
        a, b = v.reshape(-1), v[:, [1, 2, 0]].reshape(-1)
        side = np.minimum(a, b) * n + np.maximum(a, b)
        side_sure = np.repeat(sure, 3)
        side, order = stable_sort(side)
        side_sure = side_sure[order]
        # the edge's own vertices (a clipped segment's too), numbered over the scene
        ge = np.empty((n_seg, 2), np.int64)
        for k, m in enumerate(self.models):
            rows = np.flatnonzero(self.model[:n_seg] == k)
            if len(rows):
                ge[rows] = m.edges.take(self.edge[rows], axis=0) + self.vertex_offset[k]
        key = ge.min(axis=1) * n + ge.max(axis=1)
        lo, hi = np.searchsorted(side, key, "left"), np.searchsorted(side, key, "right")
        cnt = hi - lo
        n_sure = np.cumsum(np.r_[0, side_sure])
        comp = self.tri_comp[order[np.minimum(lo, len(order) - 1)] // 3]
        return (cnt == 2) & (n_sure[hi] - n_sure[lo] == 2), comp

    def lonely_without(self, dropped: np.ndarray) -> np.ndarray:
        """(n_dots,) bool: the dots at no end of a segment but those dropped
        (n_seg,) bool: they must be tested as items of their own."""
        if not dropped.any():
            return self.lonely
        return self._lonely(~dropped)

    def _lonely(self, kept: np.ndarray) -> np.ndarray:
        """(n_dots,) bool: the dots at no end of the segments kept (n_seg,) bool (a
        mask over the vertices' keys, not unique and isin: 2 M keys at 1e6 edges)."""
        at_end = np.zeros(len(self.models) * self.n_vertex + 1, bool)
        # (+ 1: a clipped end's vertex -1 gives its model's unused key just below)
        at_end[(self.model[:self.n_seg][kept, None] * self.n_vertex
                + self.end_vertex[kept]).ravel() + 1] = True
        return ~at_end[self.dot_key + 1]

    def own(self, items: np.ndarray, tris: np.ndarray) -> np.ndarray:
        """(k,) bool: the item is a side of the triangle's face, or a dot of one of
        its corners: pairs that never hide."""
        if self._item_gid is None:
            self._own_tables()
        assert self._tri_fgid is not None and self._item_gid is not None
        assert self._item_sv is not None and self._tri_sv is not None
        assert self._tri_three is not None          # made with _item_gid, just above
        gid = self._item_gid.take(items)
        out = np.zeros(len(items), bool)
        # a face of three corners has for sides exactly the pairs of its corners:
        # an edge of two distinct vertices is one when both are the triangle's
        # (a gather and compare, not a search among the incidences)
        u = self._item_sv.take(items, axis=0)
        quick = self._tri_three.take(tris) & (u[:, 0] != u[:, 1]) & (gid >= 0)
        rows = np.flatnonzero(quick)
        if len(rows):
            tv, ur = self._tri_sv.take(tris[rows], axis=0), u[rows]
            out[rows] = ((tv == ur[:, :1]).any(axis=1)) & ((tv == ur[:, 1:]).any(axis=1))
        rows = np.flatnonzero(~quick & (gid >= 0))
        inc = self.incidence
        if len(rows) and len(inc):
            key = gid[rows] * max(self.n_faces, 1) + self._tri_fgid.take(tris[rows])
            pos = np.minimum(np.searchsorted(inc, key), len(inc) - 1)
            out[rows] = inc.take(pos) == key
        # a dot of one of the triangle's corners (the few dots only)
        dots = np.flatnonzero(self.vertex.take(items) >= 0)
        if len(dots):
            i, t = items[dots], tris[dots]
            v = self.vertex[i][:, None]
            out[dots] |= (self.model[i] == self.tri_model[t]) & (self.tri_vertices[t] == v).any(axis=1)
        return out

    def _own_tables(self) -> None:
        """own()'s look-ups: each item's edge numbered over the scene and its two
        vertices (-1 for a dot), each triangle's face numbered over the scene, its
        corners, and whether its face has three corners (vertices numbered over
        the scene)."""
        self._item_gid = self.edge_gid(np.arange(len(self.edge)))
        self._tri_fgid = self.face_offset[self.tri_model] + self.tri_face
        small = np.int32 if int(self.vertex_offset[-1]) < 2 ** 31 else np.int64
        sv = np.full((len(self.edge), 2), -1, small)
        for k, m in enumerate(self.models):
            rows = np.flatnonzero((self.model == k) & (self.edge >= 0))
            if len(rows):
                sv[rows] = m.edges.take(self.edge[rows], axis=0) + self.vertex_offset[k]
        self._item_sv = sv
        self._tri_sv = (self.tri_vertices + self.vertex_offset[self.tri_model][:, None]
                        ).astype(small)
        self._tri_three = self.tri_face_size == 3


def _cat(parts, tail, dtype) -> np.ndarray:
    """One array of the parts (as dtype, each reshaped to (-1,) + tail); a single
    part as it is when it needs no conversion (the scene's arrays are read only:
    half a gigabyte of copies at 1e6 edges saved)."""
    parts = [np.asarray(p, dtype=dtype).reshape((-1,) + tail) for p in parts]
    if len(parts) == 1:
        return parts[0]
    return np.concatenate(parts) if parts else np.zeros((0,) + tail, dtype)


def _neighbours(m: Model, tris: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(opposite, twin), each (t, 3) int64: for each triangle's side opposite corner
    k (sides 1-2, 2-0, 0-1), the corner opposite it in the one other triangle of the
    model that has that side, and that triangle; -1 where no other triangle, or more
    than one, has it."""
    n = len(m.vertices)
    t = len(tris)
    sides = [(1, 2), (2, 0), (0, 1)]
    key = np.concatenate([np.minimum(tris[:, i], tris[:, j]) * n + np.maximum(tris[:, i], tris[:, j])
                          for i, j in sides])
    opp = np.concatenate([tris[:, k] for k in range(3)])
    ks, order = stable_sort(key)
    out = np.full(3 * t, -1, np.int64)
    twin = np.full(3 * t, -1, np.int64)
    if len(ks) > 1:
        same = ks[1:] == ks[:-1]
        # runs of exactly two: a pair i, i + 1 not joined to i - 1 or i + 2
        before = np.concatenate([[False], same[:-1]])
        after = np.concatenate([same[1:], [False]])
        pair = np.flatnonzero(same & ~before & ~after)
        a, b = order[pair], order[pair + 1]
        out[a], out[b] = opp[b], opp[a]
        twin[a], twin[b] = b % t, a % t
    return out.reshape(3, t).T.copy(), twin.reshape(3, t).T.copy()


def _redundant(corners, tri_model, tri_vertices, offset,
               near) -> tuple[np.ndarray, np.ndarray]:
    """((T,) bool, (T,) int64): the back faces that can hide nothing a front face does not, so
    need not be tested: those of a closed surface wound one way throughout (every
    side met once in each direction), in front of the near plane all of it (so the
    eye is outside it and nothing cuts it open).  Along a line of sight from outside,
    the surface is entered through a front face before it is left through a back one.
    Each connected part is judged alone, its outside told by its signed volume; the
    second array labels each triangle's connected part."""
    out = np.zeros(len(corners), bool)
    if not len(corners):
        return out, np.zeros(0, np.int64)
    v = tri_vertices + offset[tri_model][:, None]          # scene-wide vertex numbers
    n = int(offset[-1])
    a = v.reshape(-1)
    b = v[:, [1, 2, 0]].reshape(-1)
    directed = a * n + b
    sd, order = stable_sort(directed)
    once = np.ones(len(sd), bool)
    once[1:] &= sd[1:] != sd[:-1]
    once[:-1] &= sd[:-1] != sd[1:]
    ok_dir = np.zeros(len(sd), bool)
    ok_dir[order] = once
    rev = b * n + a
    pos = np.minimum(np.searchsorted(sd, rev), len(sd) - 1)
    paired = (sd[pos] == rev) & ok_dir & ok_dir[order[pos]]
    comp = _components(a, b, n)
    tri_comp = comp[v[:, 0]]
    k = int(comp.max()) + 1
    bad = np.bincount(comp[a[~paired]], minlength=k) > 0
    c = corners
    vol = np.empty(len(c))
    for lo in range(0, len(c), BLOCK):              # (small temporaries, reused)
        b_ = c[lo:lo + BLOCK]
        vol[lo:lo + BLOCK] = np.einsum("ij,ij->i", b_[:, 0], np.cross(b_[:, 1], b_[:, 2]))
    total = np.bincount(tri_comp, weights=vol, minlength=k)
    zmin = np.full(k, np.inf)
    np.minimum.at(zmin, tri_comp, c[:, :, 2].min(axis=1))
    good = ~bad & (zmin >= near) & (total != 0)
    d = vol                                            # det(V0, V1, V2) = n . V0
    outward = np.sign(total)[tri_comp]
    # front: the outward normal toward the eye, n . V0 < 0 (outward sign applied)
    return good[tri_comp] & (d * outward > 0), tri_comp


def _components(a: np.ndarray, b: np.ndarray, n: int) -> np.ndarray:
    """(n,) int64: a label per vertex, equal for vertices joined by the sides a-b
    (hooking the larger root under the smaller, and pointer jumping)."""
    parent = np.arange(n, dtype=np.int64)
    while True:
        pa, pb = parent[a], parent[b]
        diff = pa != pb
        if not diff.any():
            return parent
        lo, hi = np.minimum(pa[diff], pb[diff]), np.maximum(pa[diff], pb[diff])
        parent[hi] = lo
        while True:
            nxt = parent[parent]
            if np.array_equal(nxt, parent):
                break
            parent = nxt


def _crossed_sides(corners: np.ndarray, opp: np.ndarray, verts: np.ndarray) -> np.ndarray:
    """(T, 3) bool: the sides where the line of sight crosses the surface rather than
    grazes it: shared with one other triangle whose opposite corner lies strictly on
    the other side of the plane through the eye and the side.  A point seen exactly
    through such a side is inside (a closed mesh has no cracks); through any other
    side, it is on the outline, and visible."""
    out = np.zeros(opp.shape, bool)
    for k, (i, j) in enumerate(((1, 2), (2, 0), (0, 1))):
        every = np.flatnonzero(opp[:, k] >= 0)
        for lo in range(0, len(every), BLOCK):      # (small temporaries, reused)
            rows = every[lo:lo + BLOCK]
            c = np.cross(corners[rows, i], corners[rows, j])
            mine = _dot(c, corners[rows, k])
            other = _dot(c, verts[opp[rows, k]])
            out[rows, k] = ((mine > 0) & (other < 0)) | ((mine < 0) & (other > 0))
    return out


def _incidence(m: Model, table: FaceTable, e0: int, f0: int, n_faces: int) -> np.ndarray:
    """Keys (edge + e0) * n_faces + (face + f0) of every edge that is a side of a face."""
    n = len(m.vertices)
    counts, flat, starts = table.counts, table.flat, table.starts
    nxt = np.arange(1, len(flat) + 1, dtype=np.int64)
    nxt[starts + counts - 1] = starts
    a, b = flat, flat.take(nxt)
    side = np.minimum(a, b) * n + np.maximum(a, b)
    face = np.repeat(np.arange(len(counts), dtype=np.int64), counts)
    side, order = stable_sort(side)
    face = face[order]
    ekey = m.edges.min(axis=1) * n + m.edges.max(axis=1)
    lo, hi = np.searchsorted(side, ekey, "left"), np.searchsorted(side, ekey, "right")
    edge, pos = _expand(hi - lo)
    return (edge + e0) * n_faces + (face[lo[edge] + pos] + f0)
