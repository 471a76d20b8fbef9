"""look_at: the rigid motion that puts an observer where the book puts its eye.

The book's eye sits at the origin looking down +z with y up, in right-handed
coordinates, so +x points to the eye's *left*; Listing 3.5 mirrors X
(X = scale * (1 - ...)) exactly so that the picture is what the eye sees, not its
mirror image.  look_at therefore builds a proper rotation (det +1): its first row is
up x forward, the observer's left, and anything to the observer's right comes out on
the right of the picture.  A reflection (det -1) would be the only way to get the
other hand, and it would mirror the room.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

#: up is refused as parallel to the line of sight when the sine of the angle between
#: them is below this: the observer's left would be mostly rounding.
PARALLEL_SINE = 1e-9


def _point(a: ArrayLike, name: str) -> np.ndarray:
    try:
        p = np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be 3 numbers, got {a!r}") from None
    if p.shape != (3,):
        raise ValueError(f"{name} must be 3 numbers, got shape {p.shape}")
    if not np.isfinite(p).all():
        raise ValueError(f"{name} must be finite, got {tuple(p.tolist())}")
    return p


def _unit(v: np.ndarray) -> np.ndarray:
    # divide by the largest component first: the norm of 1e200-sized vectors overflows
    m = np.abs(v).max()
    v = v / m
    return v / np.sqrt(v @ v)


def look_at(eye: ArrayLike, target: ArrayLike,
            up: ArrayLike = (0, 1, 0)) -> tuple[np.ndarray, np.ndarray]:
    """The rigid motion that puts an observer at the book's eye, looking down +z.

    P -> R @ P + t puts `eye` at the origin, `target` on the +z axis and `up` in the
    y >= 0 half of the plane x = 0 (toward +y on the picture).  Apply it to a model
    as ``model.transformed(R, center=(0, 0, 0)).translated(t)``.

    Parameters
    ----------
    eye, target, up : (3,) array-like
        Finite, model units (up: a direction).

    Returns
    -------
    R : (3, 3) float64
        A rotation: orthonormal, det +1.
    t : (3,) float64

    Raises
    ------
    ValueError
        When eye == target (no line of sight), up is zero or parallel to the line of
        sight (nothing says which way is up), or an input is not finite.
    """
    e, g, u = _point(eye, "eye"), _point(target, "target"), _point(up, "up")
    with np.errstate(over="ignore"):
        d = g - e
    if not np.isfinite(d).all():
        raise ValueError("the eye and the target are too far apart: their distance overflows")
    if not d.any():
        raise ValueError(f"the eye equals the target {tuple(g.tolist())}: there is no line of sight")
    if not u.any():
        raise ValueError("up must not be zero")
    f = _unit(d)
    u = _unit(u)
    left = np.cross(u, f)
    if np.sqrt(left @ left) < PARALLEL_SINE:
        raise ValueError(f"up {tuple(np.asarray(up, float).tolist())} is parallel to the line of sight "
                         "from the eye to the target: it cannot say which way is up")
    left = _unit(left)
    # cross products of nearly parallel vectors carry rounding relative to the small
    # result: one Gram-Schmidt pass brings the rows orthogonal to a few ulps
    left = _unit(left - (left @ f) * f)
    r = np.stack([left, np.cross(f, left), f])
    r[1] = _unit(r[1])
    t = -(r @ e)
    return r, t
