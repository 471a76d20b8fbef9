"""An exact oracle for render_squares, in Fractions, written apart from it: each
polygon is intersected whole (its plane, then a point-in-polygon test in the
coordinate plane its normal is closest to), not through triangles.

The rays are the exact ones of the issue: square [i, j] looks along
(xmin + w (1 - (j + 1/2) / n), ymin + h (i + 1/2) / n, 1).  A point on a polygon's
outline is inside it, so a ray through a side shared by two faces touches both,
at the same depth; then, as at any tie, the lowest (model, face) wins.
"""

from __future__ import annotations

from fractions import Fraction as F


def ray(view, n, i, j):
    w, h = F(view.xmax) - F(view.xmin), F(view.ymax) - F(view.ymin)
    return (F(view.xmin) + w * (1 - F(2 * j + 1, 2 * n)), F(view.ymin) + h * F(2 * i + 1, 2 * n), F(1))


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def normal(poly):
    """Newell's normal of a polygon (list of Fraction triples)."""
    n = (F(0), F(0), F(0))
    for a, b in zip(poly, poly[1:] + poly[:1], strict=True):
        c = _cross(_sub(a, poly[0]), _sub(b, poly[0]))
        n = (n[0] + c[0], n[1] + c[1], n[2] + c[2])
    return n


def _in_polygon(q, pts):
    """Whether the 2D point q lies in the polygon pts or on its outline."""
    inside = False
    for a, b in zip(pts, pts[1:] + pts[:1], strict=True):
        cr = (b[0] - a[0]) * (q[1] - a[1]) - (b[1] - a[1]) * (q[0] - a[0])
        if cr == 0 and min(a[0], b[0]) <= q[0] <= max(a[0], b[0]) \
                and min(a[1], b[1]) <= q[1] <= max(a[1], b[1]):
            return True                               # on a side: inside
        if (a[1] > q[1]) != (b[1] > q[1]):
            x = a[0] + (q[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])
            if x > q[0]:
                inside = not inside
    return inside


def hit(poly, d, near, far):
    """The z of the point where the ray t d (t > 0) meets the planar polygon, if it
    does within near <= z (<= far); else None.  Edge-on polygons are not hit."""
    nv = normal(poly)
    nd = _dot(nv, d)
    if nd == 0:
        return None
    t = _dot(nv, poly[0]) / nd
    if t <= 0 or t < near or (far is not None and t > far):
        return None
    p = (t * d[0], t * d[1], t * d[2])
    drop = max(range(3), key=lambda a: abs(nv[a]))
    u, v = [a for a in range(3) if a != drop]
    return t if _in_polygon((p[u], p[v]), [(q[u], q[v]) for q in poly]) else None


def exact_squares(models, view, n):
    """{(i, j): (z, model, face)} of the squares whose ray touches a face; the rest
    touch nothing."""
    polys = []
    for mi, m in enumerate(models):
        pts = [tuple(F(float(c)) for c in row) for row in m.vertices.tolist()]
        for fi, f in enumerate(m.faces):
            polys.append((mi, fi, [pts[k] for k in f.tolist()]))
    near = F(view.near)
    far = None if view.far is None else F(view.far)
    out = {}
    for i in range(n):
        for j in range(n):
            d = ray(view, n, i, j)
            best = None
            for mi, fi, poly in polys:
                z = hit(poly, d, near, far)
                if z is not None and (best is None or (z, mi, fi) < best):
                    best = (z, mi, fi)
            if best is not None:
                out[(i, j)] = best
    return out


def check(models, view, n, squares):
    """Assert that squares (render_squares' answer) touches the same face in every
    square as the oracle, at the same depth to 1e-12; returns how many were hit."""
    want = exact_squares(models, view, n)
    for i in range(n):
        for j in range(n):
            got = (int(squares.model[i, j]), int(squares.face[i, j]))
            if (i, j) not in want:
                assert got == (-1, -1), f"square ({i}, {j}): {got} hit, but the ray touches nothing"
                continue
            z, mi, fi = want[(i, j)]
            assert got == (mi, fi), f"square ({i}, {j}): {got} hit, the oracle says {(mi, fi)}"
            assert abs(squares.point[i, j, 2] - float(z)) <= 1e-12 * float(z), (i, j)
    return len(want)
