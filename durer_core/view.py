"""The view: a pinhole eye at the origin looking down +z, a square window in the
picture plane z = 1, a near plane and an optional far plane, and the picture's size."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

#: Relative tolerance for "the window is square" (the book requires width = height
#: so that nothing is distorted).
SQUARE_TOLERANCE = 1e-9


@dataclass(frozen=True)
class View:
    """The camera: a square window on the plane z = 1, near and far planes, a picture size.

    The view volume is the closed pyramid through the window, cut by the near plane
    (and the far plane when given)::

        z >= near,  xmin*z <= x <= xmax*z,  ymin*z <= y <= ymax*z  (z <= far)

    Picture coordinates (mm, y up) follow Listing 3.5 exactly::

        X = scale * (1 - (x/z - xmin) / (xmax - xmin))
        Y = scale * (y/z - ymin) / (ymax - ymin)

    so (xmin, ymin, 1) lands at (scale, 0) and (xmax, ymax, 1) at (0, scale).  The
    book's Inline Exercise 3.5 claims (0, 1) and (1, 0); its own formula and shipped
    program say otherwise, and we follow the formula.

    Parameters
    ----------
    xmin, xmax, ymin, ymax : float
        The window on z = 1, in model units; it must be square (relative
        tolerance 1e-9) so that nothing is distorted.
    near : float
        The near plane z = near, > 0 (the eye is at z = 0).
    far : float, optional
        The far plane, > near; None for none.
    scale : float
        The picture square's side, mm, > 0.

    Raises
    ------
    ValueError
        For a value that is not a finite number, xmax <= xmin, ymax <= ymin, a window
        that is not square or whose width overflows, near <= 0, far <= near, scale <= 0.

    Examples
    --------
    >>> import durer_core as dc
    >>> dc.View().as_dict()
    {'xmin': -0.5, 'xmax': 0.5, 'ymin': -0.5, 'ymax': 0.5, 'near': 0.001, 'far': None, 'scale': 100.0}
    """

    xmin: float = -0.5
    xmax: float = 0.5
    ymin: float = -0.5
    ymax: float = 0.5
    near: float = 0.001
    far: float | None = None
    scale: float = 100.0

    def __post_init__(self) -> None:
        for name in ("xmin", "xmax", "ymin", "ymax", "near", "scale"):
            _set_float(self, name)
        if self.far is not None:
            _set_float(self, "far")
        if self.xmax <= self.xmin:
            raise ValueError(f"xmax ({self.xmax!r}) must be greater than xmin ({self.xmin!r})")
        if self.ymax <= self.ymin:
            raise ValueError(f"ymax ({self.ymax!r}) must be greater than ymin ({self.ymin!r})")
        w, h = self.xmax - self.xmin, self.ymax - self.ymin
        if not (math.isfinite(w) and math.isfinite(h)):
            raise ValueError("the window is too wide: its width overflows a float")
        if abs(w - h) > SQUARE_TOLERANCE * max(w, h):
            raise ValueError(
                f"the window must be square: width {w!r} and height {h!r} differ "
                "(the picture would be distorted)")
        if self.near <= 0:
            raise ValueError(f"near ({self.near!r}) must be greater than 0: the eye is at z = 0")
        if self.far is not None and self.far <= self.near:
            raise ValueError(f"far ({self.far!r}) must be greater than near ({self.near!r})")
        if self.scale <= 0:
            raise ValueError(f"scale ({self.scale!r}) must be greater than 0")

    @property
    def width(self) -> float:
        """float: xmax - xmin, the window's side on z = 1."""
        return self.xmax - self.xmin

    def as_dict(self) -> dict:
        """The seven settings by name, as the JSON and the preferences store them.

        Returns
        -------
        dict
            xmin, xmax, ymin, ymax, near, scale : float; far : float or None.
        """
        return {"xmin": self.xmin, "xmax": self.xmax, "ymin": self.ymin, "ymax": self.ymax,
                "near": self.near, "far": self.far, "scale": self.scale}


def _set_float(view: View, name: str) -> None:
    value = getattr(view, name)
    try:
        f = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(f):
        raise ValueError(f"{name} must be finite, got {value!r}")
    object.__setattr__(view, name, f)


def picture_to_plane(view: View, xy: ArrayLike) -> np.ndarray:
    """The inverse of Listing 3.5: picture points back onto the frame's plane z = 1.

    X is mirrored as in the forward formula::

        x = xmin + (1 - X/scale) * (xmax - xmin),  y = ymin + (Y/scale) * (ymax - ymin)

    written as the forward formula undone step by step, so that a round trip through
    render() comes back to a few ulps of the window's extent.

    Parameters
    ----------
    view : View
    xy : (k, 2) or (2,) array-like
        Picture points, mm.

    Returns
    -------
    (k, 3) float64
        Points (x, y, 1), model units: where the strings cross the frame.

    Raises
    ------
    ValueError
        For points of another shape.
    """
    p = np.asarray(xy, dtype=np.float64)
    if p.shape == (2,):
        p = p.reshape(1, 2)
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"picture points must have shape (k, 2), got {p.shape}")
    out = np.ones((len(p), 3), dtype=np.float64)
    out[:, 0] = view.xmin + (1.0 - p[:, 0] / view.scale) * (view.xmax - view.xmin)
    out[:, 1] = view.ymin + (p[:, 1] / view.scale) * (view.ymax - view.ymin)
    return out
