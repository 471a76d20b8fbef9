"""The baseline: projection with no clipping at all (the issue's reference)."""

import numpy as np


def baseline(P: np.ndarray, E: np.ndarray) -> np.ndarray:
    """P : (n, 3) float64, E : (m, 2) int -> (m, 2, 2) picture mm, book view, no clipping."""
    x = P[:, 0] / P[:, 2]
    y = P[:, 1] / P[:, 2]
    pv = np.stack([100 * (1 - (x + 0.5)), 100 * (y + 0.5)], 1)
    seg = pv[E]
    return seg


def clip_floor(P: np.ndarray, E: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The least that clipping every edge in 3D adds to the baseline: each edge's two
    ends gathered, their distances to one plane (here x + 0.5 z, the book's left
    plane), the parameter (one divide), the point a + t (b - a) and its x/z, y/z.
    No outcodes, no choice of plane, no visibility, no refinement: a floor, not a
    clipper.  Returns (the baseline's segments (m, 2, 2), the points' x/z, y/z (m, 2))."""
    seg = baseline(P, E)
    a, b = P.take(E[:, 0], axis=0), P.take(E[:, 1], axis=0)
    da = a[:, 0] + 0.5 * a[:, 2]
    db = b[:, 0] + 0.5 * b[:, 2]
    t = da / (da - db)
    q = b - a
    q *= t[:, None]
    q += a
    return seg, q[:, :2] / q[:, 2:]
