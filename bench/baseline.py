"""The baseline: projection with no clipping at all (the issue's reference)."""

import numpy as np


def baseline(P: np.ndarray, E: np.ndarray) -> np.ndarray:
    """P : (n, 3) float64, E : (m, 2) int -> (m, 2, 2) picture mm, book view, no clipping."""
    x = P[:, 0] / P[:, 2]
    y = P[:, 1] / P[:, 2]
    pv = np.stack([100 * (1 - (x + 0.5)), 100 * (y + 0.5)], 1)
    seg = pv[E]
    return seg
