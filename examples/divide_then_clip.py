"""Divide first, clip in 2D: the bug real renderers shipped (datoviz #150, Makie #3651,
pygfx #251).

    durer --check examples/divide_then_clip.py:render

Every vertex is divided by its z, and each segment is then clipped to the window in
the picture plane (Liang and Barsky in 2D).  For an edge wholly in front of the eye
that is right, since projection keeps straight lines straight.  For an edge with an
end behind the eye it is not: that end comes back mirrored, and the segment between
the two pictures is not the picture of the edge (which goes off to infinity where it
crosses z = 0).  Nothing here knows about the near plane.
"""

import numpy as np


def render(vertices, edges, view):
    """vertices : (n, 3) float64, edges : (m, 2) int64, view : durer_core.View ->
    (segments (k, 2, 2) mm, segment_edges (k,))."""
    x, y, z = vertices[:, 0], vertices[:, 1], vertices[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        xy = np.stack([x / z, y / z], axis=1)               # divide first ...
    a, b = xy[edges[:, 0]], xy[edges[:, 1]]                  # (m, 2) each
    d = b - a
    lo = np.array([view.xmin, view.ymin])
    hi = np.array([view.xmax, view.ymax])
    # ... then clip in 2D: a + t d stays in lo <= . <= hi for t in [t0, t1]
    p = np.concatenate([-d, d], axis=1)                     # (m, 4)
    q = np.concatenate([a - lo, hi - a], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = q / p                                        # where a + t d meets each side
    t0 = np.max(np.where(p < 0, t, 0.0), axis=1, initial=0.0)
    t1 = np.min(np.where(p > 0, t, 1.0), axis=1, initial=1.0)
    keep = ~((p == 0) & (q < 0)).any(axis=1) & (t0 <= t1)
    a, d, t0, t1 = a[keep], d[keep], t0[keep, None], t1[keep, None]
    ends = np.stack([a + t0 * d, a + t1 * d], axis=1)       # (k, 2, 2) in x/z, y/z
    w, h = view.xmax - view.xmin, view.ymax - view.ymin
    picture = np.stack([view.scale * (1 - (ends[..., 0] - view.xmin) / w),
                        view.scale * (ends[..., 1] - view.ymin) / h], axis=-1)
    return picture, np.flatnonzero(keep)
