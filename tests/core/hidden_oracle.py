"""An exact oracle for visible_lines, in Fractions, written apart from it: each face
is taken whole (planar polygons: its plane, then a strict point-in-polygon test in
the coordinate plane its normal is closest to), not through triangles, and each edge
is cut at every parameter where anything could change (its line of sight crossing
the plane through the eye and a polygon's side, crossing a face's plane, or the
crossing point passing the near plane); each piece between two cuts is then judged
by its midpoint, and neighbours judged alike are joined.

A point P is hidden when some face meets the open segment from the eye to P at a
point X inside the polygon with z_X >= near.  Inside means strictly inside, or on a
side that the face shares with exactly one other face of its model lying on the
other side of the plane through the eye and that side (the line of sight crosses
the surface there), or at a corner both of whose sides are such; elsewhere on the
outline is not inside (ties favour visibility).
"""

from __future__ import annotations

from fractions import Fraction as F

from tests.core.oracle import interval, point
from tests.core.squares_oracle import _cross, _dot, normal


def polygons(models):
    """[(model, face, [Fraction triples], crossed)] of the scene; crossed[i] says
    whether the side from corner i to corner i + 1 is crossed, not grazed (above)."""
    out = []
    for mi, m in enumerate(models):
        pts = [tuple(F(float(c)) for c in row) for row in m.vertices.tolist()]
        faces = [f.tolist() for f in m.faces]
        owners: dict = {}
        for fi, f in enumerate(faces):
            for a, b in zip(f, f[1:] + f[:1], strict=True):
                owners.setdefault(frozenset((a, b)), []).append(fi)

        def centroid(f, pts=pts):
            return tuple(sum(pts[k][c] for k in f) / len(f) for c in range(3))

        for fi, f in enumerate(faces):
            crossed = []
            for a, b in zip(f, f[1:] + f[:1], strict=True):
                who = owners[frozenset((a, b))]
                if len(who) != 2:
                    crossed.append(False)
                    continue
                other = who[0] if who[1] == fi else who[1]
                c = _cross(pts[a], pts[b])
                crossed.append(_dot(c, centroid(f)) * _dot(c, centroid(faces[other])) < 0)
            out.append((mi, fi, [pts[k] for k in f], crossed))
    return out


def _in_polygon(q, pts, crossed) -> bool:
    """q inside the 2D polygon pts: strictly, or on a crossed side, or at a corner
    between two crossed sides."""
    inside = False
    k = len(pts)
    for i, (a, b) in enumerate(zip(pts, pts[1:] + pts[:1], strict=True)):
        if q == a:
            return crossed[i] and crossed[i - 1]
        if q == b:
            return crossed[i] and crossed[(i + 1) % k]
        cr = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
        if cr == 0 and min(a[0], b[0]) <= q[0] <= max(a[0], b[0]) \
                and min(a[1], b[1]) <= q[1] <= max(a[1], b[1]):
            return crossed[i]
        if (a[1] > q[1]) != (b[1] > q[1]):
            x = a[0] + (q[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if x > q[0]:
                inside = not inside
    return inside


def hider(polys, p, near):
    """(model, face) of a face hiding the point p (Fraction triple), or None."""
    for mi, fi, poly, crossed in polys:
        n = normal(poly)
        np_ = _dot(n, p)
        if np_ == 0:
            continue
        mu = _dot(n, poly[0]) / np_                 # X = mu p lies in the plane
        if not (0 < mu < 1):
            continue
        x = (mu * p[0], mu * p[1], mu * p[2])
        if x[2] < near:
            continue
        drop = max(range(3), key=lambda a: abs(n[a]))
        u, v = [a for a in range(3) if a != drop]
        if _in_polygon((x[u], x[v]), [(q[u], q[v]) for q in poly], crossed):
            return mi, fi
    return None


def _roots(a, b, polys, near):
    """Every t in (0, 1) where a + t (b - a) could change between hidden and not."""
    out = set()

    def linear(f0, f1):                             # f(t) = f0 + t (f1 - f0)
        if f0 != f1:
            t = f0 / (f0 - f1)
            if 0 < t < 1:
                out.add(t)

    for _, _, poly, _ in polys:
        n = normal(poly)
        h = _dot(n, poly[0])
        linear(_dot(n, a) - h, _dot(n, b) - h)
        linear(a[2] * h - near * _dot(n, a), b[2] * h - near * _dot(n, b))
        for p, q in zip(poly, poly[1:] + poly[:1], strict=True):
            c = _cross(p, q)
            linear(_dot(c, a), _dot(c, b))
    return sorted(out)


def edge_pieces(view, models, k, e):
    """[(t0, t1, hidden)] exact pieces of edge e of model k along the edge (0 at its
    first vertex), in order, neighbours of one kind joined; [] if not drawn."""
    m = models[k]
    pts = [tuple(F(float(c)) for c in row) for row in m.vertices[m.edges[e]].tolist()]
    a, b = pts
    r = interval(view, a, b)
    if r is None:
        return []
    t0, t1 = r
    ca, cb = point(a, b, t0), point(a, b, t1)
    polys = polygons(models)
    near = F(view.near)
    cuts = [F(0)] + _roots(ca, cb, polys, near) + [F(1)]
    out = []
    for s0, s1 in zip(cuts, cuts[1:], strict=False):
        hidden = hider(polys, point(ca, cb, (s0 + s1) / 2), near) is not None
        u0, u1 = t0 + s0 * (t1 - t0), t0 + s1 * (t1 - t0)
        if out and out[-1][2] == hidden:
            out[-1] = (out[-1][0], u1, hidden)
        else:
            out.append((u0, u1, hidden))
    return out


def vertex_hidden(view, models, k, v) -> bool:
    p = tuple(F(float(c)) for c in models[k].vertices[v].tolist())
    return hider(polygons(models), p, F(view.near)) is not None
