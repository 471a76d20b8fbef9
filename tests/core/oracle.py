"""An exact oracle for the renderer, written apart from durer_core.exact.

It clips by intersecting, for each plane, the interval of t in [0, 1] where the
plane's signed distance d(t) = (1 - t) d(a) + t d(b) is >= 0, all in Fractions.
"""

from fractions import Fraction as F


def planes(view):
    xmin, xmax, ymin, ymax = (F(view.xmin), F(view.xmax), F(view.ymin), F(view.ymax))
    near = F(view.near)
    ps = [lambda p: p[2] - near,
          lambda p: p[0] - xmin * p[2], lambda p: xmax * p[2] - p[0],
          lambda p: p[1] - ymin * p[2], lambda p: ymax * p[2] - p[1]]
    if view.far is not None:
        far = F(view.far)
        ps.append(lambda p: far - p[2])
    return ps


def inside(view, p):
    return all(d(p) >= 0 for d in planes(view))


def picture(view, p):
    """Exact picture coordinates (Fractions) of a point with z > 0."""
    x, y, z = p
    w = F(view.xmax) - F(view.xmin)
    h = F(view.ymax) - F(view.ymin)
    s = F(view.scale)
    return (s * (1 - (x / z - F(view.xmin)) / w), s * (y / z - F(view.ymin)) / h)


def interval(view, a, b):
    """(t0, t1) with t0 < t1: the part of a->b inside the volume, or None."""
    lo, hi = F(0), F(1)
    for d in planes(view):
        da, db = d(a), d(b)
        slope = db - da
        if slope == 0:
            if da < 0:
                return None
            continue
        root = -da / slope           # d(root) == 0
        if slope > 0:
            lo = max(lo, root)
        else:
            hi = min(hi, root)
    if a == b or lo >= hi:
        return None
    return lo, hi


def point(a, b, t):
    return tuple(ca + t * (cb - ca) for ca, cb in zip(a, b, strict=True))


def exact_scene(vertices):
    return [tuple(F(float(c)) for c in row) for row in vertices]


def min_plane_distance(view, p):
    """The smallest |signed distance| of p to any plane (a Fraction)."""
    return min(abs(d(p)) for d in planes(view))


EPS = {"float64": 2.0 ** -53, "float32": 2.0 ** -24}
# how close to a plane (relative to the point's size) a decision may go either way
NEAR_PLANE = {"float64": 2.0 ** -40, "float32": 2.0 ** -14}


def bound(view, precision, max_p, depth):
    """The accuracy contract for one output point, in mm, with max_p the largest
    |coordinate| of its vertex or edge and depth the z of the point.

    float64: scale (1e-13 + 8 u (1 + R / w) + 64 u^2 max|P| / (z w)), u = 2**-53, R the
    window's largest |bound| and w its width.  Clipped ends are refined in
    double-double wherever float64 could pass 1e-13 of the picture; the second term is
    the rounding of x/z and of Listing 3.5, the third what double-double leaves.
    float32 (never refined): 16 eps scale max|P| / (z w)."""
    w = F(view.xmax) - F(view.xmin)
    # max|P| / (z w) in Fractions first: for tiny scenes the product would underflow
    magnified = float(F(max_p) / (depth * w))
    u = EPS[precision]
    if precision == "float64":
        reach = max(abs(F(view.xmin)), abs(F(view.xmax)), abs(F(view.ymin)), abs(F(view.ymax)))
        return view.scale * (1e-13 + 8 * u * float(1 + reach / w) + 64 * u * u * magnified)
    return 16 * u * view.scale * magnified


def decision_bound(view, precision, max_p, depth):
    """How long (mm) a sliver may be that float64 or float32 drops or adds by deciding
    "visible" from rounded parameters: 16 eps scale max|P| (1 + R) / (z w).  (A point
    moving along an edge by dt moves x/z by up to dt |b - a| (1 + R) / z.)"""
    w = F(view.xmax) - F(view.xmin)
    reach = max(abs(F(view.xmin)), abs(F(view.xmax)), abs(F(view.ymin)), abs(F(view.ymax)))
    return 16 * EPS[precision] * view.scale * float(F(max_p) * (1 + reach) / (depth * w))


def compare(model, view, drawing, precision, factor=1.0, skip_within=None):
    """Check a float drawing against the exact oracle.  Items within rounding of a
    plane (skip_within times their size; NEAR_PLANE by default) are skipped, since
    their decisions may go either way.  Returns (worst error in mm, items checked)."""
    pts = exact_scene(model.vertices)
    w = max(1.0, abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))

    def near_plane(p):
        size = max(float(abs(c)) for c in p) * (1 + w) + view.near
        tol = NEAR_PLANE[precision] if skip_within is None else skip_within
        return float(min_plane_distance(view, p)) <= tol * size

    worst, checked = 0.0, 0
    dots = dict(zip(drawing.dot_vertices.tolist(), drawing.dots.tolist(), strict=True))
    for i, p in enumerate(pts):
        if near_plane(p):
            continue
        if not inside(view, p):
            assert i not in dots, f"vertex {i} is outside but has a dot"
            continue
        assert i in dots, f"vertex {i} is inside but has no dot"
        ex = picture(view, p)
        err = max(abs(float(F(dots[i][k]) - ex[k])) for k in range(2))
        lim = bound(view, precision, max(abs(float(c)) for c in p), p[2]) * factor
        assert err <= lim, f"dot {i}: error {err:g} mm > {lim:g}"
        worst, checked = max(worst, err), checked + 1

    segs = {j: (s, c) for j, s, c in zip(drawing.segment_edges.tolist(),
                                          drawing.segments.tolist(),
                                          drawing.segment_clipped.tolist(), strict=True)}
    for j, (i0, i1) in enumerate(model.edges.tolist()):
        a, b = pts[i0], pts[i1]
        if near_plane(a) or near_plane(b):
            continue
        max_p = max(float(abs(c)) for c in a + b)
        r = interval(view, a, b)
        if r is None:
            if j in segs:                    # may be kept only if it has ~zero length
                (p0, p1), _ = segs[j]
                length = float(np.hypot(p1[0] - p0[0], p1[1] - p0[1]))
                lim = decision_bound(view, precision, max_p, F(view.near)) * factor
                assert length <= lim, f"edge {j}: drawn ({length:g} mm) but invisible"
            continue
        ends = [point(a, b, t) for t in r]
        ex = [picture(view, q) for q in ends]
        if j not in segs:
            length = float(max(abs(ex[0][0] - ex[1][0]), abs(ex[0][1] - ex[1][1])))
            lim = decision_bound(view, precision, max_p, min(q[2] for q in ends)) * factor
            assert length <= lim, f"edge {j}: visible ({length:g} mm) but not drawn"
            continue
        got, clipped = segs[j]
        assert clipped == [r[0] > 0, r[1] < 1], f"edge {j}: clipped flags {clipped}"
        for k in range(2):
            err = max(abs(float(F(got[k][c]) - ex[k][c])) for c in range(2))
            lim = bound(view, precision, max_p, ends[k][2]) * factor
            assert err <= lim, f"edge {j} end {k}: error {err:g} mm > {lim:g}"
            worst = max(worst, err)
        checked += 1
    return worst, checked


def check_float64_contract(model, view, min_checked=50, **compare_args):
    """Both strategies' float64 drawings of `model` within 1e-9 mm of the oracle, over
    at least min_checked items each; returns the drawings."""
    import durer_core as dc
    drawings = []
    for strategy in dc.STRATEGIES:
        d = dc.render(model, view, strategy=strategy)
        worst, checked = compare(model, view, d, "float64", **compare_args)
        assert checked >= min_checked
        assert worst <= 1e-9, worst
        drawings.append(d)
    return drawings


import numpy as np  # noqa: E402  (used by compare only)
