"""A correct renderer a student could write: clip in 3D, then divide (about 40 lines).

    durer --check examples/clip_then_divide.py:render

Each plane of the view volume is a signed distance that is >= 0 inside (z - near,
x - xmin z, xmax z - x, ...).  An edge is cut where a distance changes sign (Liang and
Barsky's parameters), and only what is left, all of it at z >= near > 0, is divided.
"""

import numpy as np


def render(vertices, edges, view):
    """vertices : (n, 3) float64, edges : (m, 2) int64, view : durer_core.View ->
    (segments (k, 2, 2) mm, segment_edges (k,))."""
    a, b = vertices[edges[:, 0]], vertices[edges[:, 1]]          # (m, 3) each

    def distances(p):                                            # (m, planes)
        x, y, z = p.T
        d = [z - view.near, x - view.xmin * z, view.xmax * z - x,
             y - view.ymin * z, view.ymax * z - y]
        if view.far is not None:
            d.append(view.far - z)
        return np.stack(d, axis=1)

    da, db = distances(a), distances(b)
    t0, t1 = np.zeros(len(edges)), np.ones(len(edges))
    with np.errstate(divide="ignore", invalid="ignore"):
        t = da / (da - db)                       # where the edge meets each plane
    entering, leaving = (da < 0) & (db >= 0), (da >= 0) & (db < 0)
    t0 = np.max(np.where(entering, t, 0.0), axis=1, initial=0.0)
    t1 = np.min(np.where(leaving, t, 1.0), axis=1, initial=1.0)
    outside = ((da < 0) & (db < 0)).any(axis=1)  # both ends beyond one plane
    keep = ~outside & (t0 < t1) & (a != b).any(axis=1)
    a, b, t0, t1 = a[keep], b[keep], t0[keep, None], t1[keep, None]
    p, q = a + t0 * (b - a), a + t1 * (b - a)    # the visible part's two ends

    def picture(p):                              # Listing 3.5, for z >= near > 0
        z = np.maximum(p[:, 2], view.near)       # rounding may leave a hair in front
        xp = np.clip(p[:, 0] / z, view.xmin, view.xmax)
        yp = np.clip(p[:, 1] / z, view.ymin, view.ymax)
        return np.stack([view.scale * (1 - (xp - view.xmin) / (view.xmax - view.xmin)),
                         view.scale * (yp - view.ymin) / (view.ymax - view.ymin)], axis=1)

    return np.stack([picture(p), picture(q)], axis=1), np.flatnonzero(keep)
