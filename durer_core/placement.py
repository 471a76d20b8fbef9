"""Placing a model in front of the eye.

Many real files are centred on the origin, which is the eye, and would show nothing
(the book itself moves its cube "by adding 3 to each z-coordinate").  These functions
find a translation (never a rotation or a scale) that brings such a model into view.
"""

from __future__ import annotations

import numpy as np

from .model import Model
from .view import View


def needs_framing(model: Model, view: View) -> bool:
    """True when the model's bounding box is not wholly in front of the near plane."""
    if len(model.vertices) == 0:
        return False
    return bool(model.vertices[:, 2].min() < view.near)


def frame_offset(model: Model, view: View, fill: float = 0.8) -> np.ndarray:
    """(3,) float64: the translation that puts the model's bounding-box centre on the
    ray from the eye through the window's centre, at the depth where the box's front
    face spans about `fill` of the window.  Zeros for an empty model."""
    if not 0 < fill <= 1:
        raise ValueError(f"fill must be in (0, 1], got {fill!r}")
    v = model.vertices
    if len(v) == 0:
        return np.zeros(3)
    lo, hi = v.min(axis=0), v.max(axis=0)
    center = lo / 2 + hi / 2
    half = hi / 2 - lo / 2                       # cannot overflow, unlike (hi - lo) / 2
    h = float(max(half[0], half[1]))            # what the window has to hold
    depth_half = float(half[2])
    if h > 0:
        # the front face at depth z - depth_half projects to 2h / (z - depth_half),
        # which should be fill * width
        z = depth_half + 2 * h / (fill * view.width)
    else:                                        # a point or a line along z
        z = depth_half + 1.0
    z = max(z, depth_half + 2 * view.near)       # keep the front in front of near
    cx = view.xmin / 2 + view.xmax / 2
    cy = view.ymin / 2 + view.ymax / 2
    target = np.array([cx * z, cy * z, z])
    return target - center


def frame_model(model: Model, view: View, fill: float = 0.8) -> Model:
    """The model translated by frame_offset()."""
    if len(model.vertices) == 0:
        return model
    return model.translated(frame_offset(model, view, fill))
