"""visible_lines in exact precision: the rule of visibility.py decided in Fractions,
pair by pair (a Python loop: the oracle, for small scenes).  Every piece end is the
exact parameter along its edge, correctly rounded to float64 at the end, and so are
its picture position and its distance from the eye."""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from .depths import exact_distance
from .drawing import Drawing
from .exact import ExactFrame

#: Pairs between two progress reports.
BATCH = 256


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _frac(row):
    return tuple(Fraction(c) for c in row)


class _Tri:
    """One triangle's sigma-signed side vectors, normal and |D|; sigma 0: edge-on."""

    def __init__(self, corners, opposite) -> None:
        v0, v1, v2 = (_frac(c) for c in corners)
        vs = (v0, v1, v2)
        # a side is crossed (counts as inside) when the other triangle sharing it
        # lies strictly on the other side of the plane through the eye and the side
        self.inner = []
        for k, (i, j) in enumerate(((1, 2), (2, 0), (0, 1))):
            if opposite[k] is None:
                self.inner.append(False)
                continue
            c = _cross(vs[i], vs[j])
            mine, other = _dot(c, vs[k]), _dot(c, _frac(opposite[k]))
            self.inner.append(mine * other < 0)
        n = _cross(_sub(v1, v0), _sub(v2, v0))
        d = _dot(n, v0)
        self.sigma = (d > 0) - (d < 0)
        sg = self.sigma
        self.C = [tuple(sg * x for x in _cross(p, q)) for p, q in ((v1, v2), (v2, v0), (v0, v1))]
        self.N = tuple(sg * x for x in n)
        self.D = abs(d)


def _interval(a, b, tri: _Tri, near):
    """(lo, hi) of s in (0, 1) that the triangle hides on a + s (b - a), or None."""
    if tri.sigma == 0:
        return None
    lo, hi = Fraction(0), Fraction(1)
    na, nb = _dot(a, tri.N), _dot(b, tri.N)
    funcs = [(_dot(a, c), _dot(b, c), bool(k)) for c, k in zip(tri.C, tri.inner, strict=True)]
    funcs.append((na - tri.D, nb - tri.D, False))
    funcs.append((tri.D * a[2] - near * na, tri.D * b[2] - near * nb, True))
    for fa, fb, closed in funcs:
        pa, pb = (fa >= 0, fb >= 0) if closed else (fa > 0, fb > 0)
        if not (pa or pb):
            return None
        if pa != pb:
            r = fa / (fa - fb)
            if pb:
                lo = max(lo, r)
            else:
                hi = min(hi, r)
        if lo >= hi:
            return None
    return lo, hi


def exact_visible_lines(s, chunked, tick):
    from .visibility import VisibleLines
    f = ExactFrame(s.view)
    near = Fraction(s.view.near)
    # every item's exact clipped ends: the clip's parameters along the edge (t0, t1)
    ends3: list[tuple[tuple, tuple]] = []
    ts: list[tuple[Fraction, Fraction] | None] = []
    for i in range(len(s.ends)):
        m = s.models[s.model[i]]
        if i < s.n_seg:
            e = m.edges[s.edge[i]]
            a, b = _frac(m.vertices[e[0]].tolist()), _frac(m.vertices[e[1]].tolist())
            clip = f.clip(a, b)
            assert clip is not None      # the render kept this edge: some of it is in view
            t0, t1 = clip
            ends3.append((tuple(x + t0 * (y - x) for x, y in zip(a, b, strict=True)),
                          tuple(x + t1 * (y - x) for x, y in zip(a, b, strict=True))))
            ts.append((t0, t1))
        else:
            v = _frac(m.vertices[s.vertex[i]].tolist())
            ends3.append((v, v))
            ts.append(None)
    tris: dict[int, _Tri] = {}
    corners = [[np.ldexp(c, -s.k).tolist() for c in tri] for tri in s.corners]
    verts = np.ldexp(s.all_vertices, -s.k).tolist()
    found: dict[int, list] = {}
    total, chunks = chunked
    done = 0
    for it, tr, looked in chunks:
        mine = s.own(it, tr)
        it, tr = it[~mine], tr[~mine]
        for i, t in zip(it.tolist(), tr.tolist(), strict=True):
            tri = tris.get(t)
            if tri is None:
                tri = tris[t] = _Tri(corners[t], [None if o < 0 else verts[o] for o in s.tri_opp[t].tolist()])
            a, b = ends3[i]
            r = _interval(a, b, tri, near)
            if r is not None:
                found.setdefault(i, []).append((r[0], r[1], t))
        done += looked
        if tick is not None:
            tick(done, total)
    vis, hid, hid_tri = [], [], []
    for i in range(s.n_seg):
        runs = _runs(found.get(i, []))
        pos = Fraction(0)
        for lo, hi, t in runs:
            if lo > pos:
                vis.append((i, pos, lo))
            hid.append((i, lo, hi))
            hid_tri.append(t)
            pos = hi
        if pos < 1:
            vis.append((i, pos, Fraction(1)))
    dots_hidden = {i - s.n_seg: min(v)[2] for i, v in found.items() if i >= s.n_seg}
    n_dot = len(s.ends) - s.n_seg
    vis_d = [k for k in range(n_dot) if k not in dots_hidden]
    hid_d = [k for k in range(n_dot) if k in dots_hidden]
    hd_tri = np.array([dots_hidden[k] for k in hid_d], np.int64)
    ht = np.array(hid_tri, np.int64)
    return VisibleLines(_drawing(s, f, vis, vis_d, ends3, ts), _drawing(s, f, hid, hid_d, ends3, ts),
                        s.tri_model[ht], s.tri_face[ht], s.tri_model[hd_tri], s.tri_face[hd_tri])


def _runs(intervals):
    """The union of open intervals, as (lo, hi, the triangle hiding its start) runs
    in order; intervals that touch are one run (the point between is a single point)."""
    out: list[list] = []
    for lo, hi, t in sorted(intervals):
        if out and lo <= out[-1][1]:
            out[-1][1] = max(out[-1][1], hi)
        else:
            out.append([lo, hi, t])
    return [tuple(r) for r in out]


def _drawing(s, f: ExactFrame, pieces, dot_rows, ends3, ts) -> Drawing:
    segs, clipped, cut, params, seg_d, mid_d = [], [], [], [], [], []
    for i, s0, s1 in pieces:
        a, b = ends3[i]
        t0, t1 = ts[i]
        row_e, row_c, row_k, row_p, row_d, pts = [], [], [], [], [], []
        for k, sv in enumerate((s0, s1)):
            p = tuple(x + sv * (y - x) for x, y in zip(a, b, strict=True))
            pts.append(p)
            if sv == k:                     # the clipped segment's own end
                row_e.append(s.ends[i, k].tolist())
                row_c.append(bool(s.clipped[i, k]))
                row_k.append(False)
                row_p.append(float(s.params[i, k]))
                row_d.append(float(s.drawings[s.model[i]].segment_depths[
                    _row_in_drawing(s, i), k]))
            else:
                row_e.append(list(f.picture(p)))
                row_c.append(False)
                row_k.append(True)
                row_p.append(float(t0 + sv * (t1 - t0)))
                row_d.append(exact_distance(p))
        segs.append(row_e)
        clipped.append(row_c)
        cut.append(row_k)
        params.append(row_p)
        seg_d.append(row_d)
        mid_d.append(exact_distance([(x + y) / 2 for x, y in zip(*pts, strict=True)]))
    items = np.array([p[0] for p in pieces], np.int64)
    d_items = np.array(dot_rows, np.int64) + s.n_seg
    dot_d = [float(s.drawings[s.model[j]].dot_depths[_dot_in_drawing(s, j)]) for j in d_items]
    return Drawing(s.ends[d_items, 0], s.vertex[d_items],
                   np.array(segs, np.float64).reshape(-1, 2, 2), s.edge[items],
                   np.array(clipped, bool).reshape(-1, 2), scale=s.scale,
                   dot_sources=s.model[d_items], segment_sources=s.model[items],
                   depths=(np.array(dot_d, np.float64), np.array(seg_d, np.float64).reshape(-1, 2),
                           np.array(mid_d, np.float64)),
                   params=np.array(params, np.float64).reshape(-1, 2),
                   segment_cut=np.array(cut, bool).reshape(-1, 2))


def _row_in_drawing(s, i: int) -> int:
    """The row of item i (a segment) in its model's own Drawing."""
    k = int(s.model[i])
    return i - sum(len(d.segments) for d in s.drawings[:k])


def _dot_in_drawing(s, j: int) -> int:
    k = int(s.model[j])
    return j - s.n_seg - sum(len(d.dots) for d in s.drawings[:k])
