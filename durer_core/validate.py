"""The checks of what a user gives the core: a feature angle, a lamp, a number of
squares.  Each returns the value as the core uses it or raises a ValueError that says
what is wrong; the core's own functions (feature_edges, render_squares) call them, and
so do the app's controller, dialogs and command line, so that one rule is said one way.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np

#: The most squares along a side (2000 x 2000 rays; the window offers up to 1000).
MAX_SQUARES = 2000


def validate_feature_angle(angle: Any) -> float:
    """Check a feature angle: the largest angle between two faces' normals that hides their edge.

    Parameters
    ----------
    angle : number
        Degrees.

    Returns
    -------
    float
        The angle, a finite number with 0 <= angle <= 180.

    Raises
    ------
    ValueError
        Saying what is wrong, for anything else.
    """
    try:
        a = float(angle)
    except (TypeError, ValueError):
        raise ValueError(f"the feature angle must be a number of degrees, got {angle!r}") \
            from None
    if not (math.isfinite(a) and 0 <= a <= 180):      # the accepted range: [0, 180]
        raise ValueError(f"the feature angle must be at least 0 and at most 180 "
                         f"degrees, got {angle!r}")
    return a


def validate_light(light: Any) -> np.ndarray:
    """Check a lamp's direction: 3 finite numbers, not all 0 (its length does not matter).

    Parameters
    ----------
    light : sequence of 3 numbers
        The direction toward the lamp, in the eye's coordinates.

    Returns
    -------
    (3,) float64

    Raises
    ------
    ValueError
        Saying what is wrong, for anything else.
    """
    try:
        # each one through float(): numpy would read None as NaN ("3 finite numbers")
        a = np.array([float(c) for c in light], dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"the light must be 3 numbers, got {light!r}") from None
    if a.shape != (3,) or not np.isfinite(a).all():
        raise ValueError(f"the light must be 3 finite numbers, got {light!r}")
    if not a.any():
        raise ValueError("the light must not be (0, 0, 0): it gives no direction")
    return a


def validate_square_count(n: Any) -> int:
    """Check a number of squares along a side: a whole number from 1 to MAX_SQUARES.

    Parameters
    ----------
    n : int
        Not a bool, not a float.

    Returns
    -------
    int

    Raises
    ------
    ValueError
        Saying what is wrong, for anything else.
    """
    if isinstance(n, (bool, np.bool_)) or not isinstance(n, numbers.Integral) \
            or not 1 <= int(n) <= MAX_SQUARES:
        raise ValueError(f"the number of squares must be a whole number from 1 to "
                         f"{MAX_SQUARES}, got {n!r}")
    return int(n)
