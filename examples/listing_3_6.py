"""The book's Listing 3.6 as printed: divide by z, no clipping.

    durer --check examples/listing_3_6.py:render

Every vertex is divided by its z and put through Listing 3.5's picture coordinates,
and every edge joins its two vertices' pictures.  That is right while the whole model
is in view, and wrong as soon as a point is behind the eye (it comes back mirrored),
at the eye (0/0), or outside the window (nothing cuts the segment at its edge).
"""

import numpy as np


def render(vertices, edges, view):
    """vertices : (n, 3) float64, edges : (m, 2) int64, view : durer_core.View ->
    (segments (m, 2, 2) mm, segment_edges (m,))."""
    x, y, z = vertices[:, 0], vertices[:, 1], vertices[:, 2]
    # for i in 0 .. nPoints: xprime = x / z; yprime = y / z
    xprime = x / z
    yprime = y / z
    # pictureVertices[i] = (scale (1 - (x' - xmin)/(xmax - xmin)), scale (y' - ymin)/(ymax - ymin))
    picture = np.stack([view.scale * (1 - (xprime - view.xmin) / (view.xmax - view.xmin)),
                        view.scale * (yprime - view.ymin) / (view.ymax - view.ymin)], axis=1)
    # for i in 0 .. nEdges: a segment from pictureVertices[n1] to pictureVertices[n2]
    return picture[edges], np.arange(len(edges))
