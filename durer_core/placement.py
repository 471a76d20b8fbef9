"""Placing a model in front of the eye.

Many real files are centred on the origin, which is the eye, and would show nothing
(the book itself moves its cube "by adding 3 to each z-coordinate").  These functions
find a translation (never a rotation or a scale) that brings such a model into view.
"""

from __future__ import annotations

import math

import numpy as np

from .model import MAX_COORDINATE, Model
from .view import View


def needs_framing(model: Model, view: View) -> bool:
    """Whether the model's bounding box is not wholly in front of the near plane.

    Parameters
    ----------
    model : Model
    view : View

    Returns
    -------
    bool
        False for an empty model.
    """
    if len(model.vertices) == 0:
        return False
    return bool(model.vertices[:, 2].min() < view.near)


def frame_offset(model: Model, view: View, fill: float = 0.8) -> np.ndarray:
    """The translation that brings a model into view, filling the window's centre.

    It puts the bounding-box centre on the ray from the eye through the window's
    centre, at the depth where the projected box just fits the central `fill` of the
    window.  The box's front stays behind the near plane (2 * near where there is
    room), so a model much smaller than near fills less; with a far plane its back
    stays in front of far, and a box deeper than the space between them is centred
    in it.

    Parameters
    ----------
    model : Model
    view : View
    fill : float
        In (0, 1]: the share of the window's side the projected box spans.

    Returns
    -------
    (3,) float64
        Model units; zeros for an empty model.

    Raises
    ------
    ValueError
        For `fill` outside (0, 1], or when the placed model would pass MAX_COORDINATE.
    """
    if not 0 < fill <= 1:
        raise ValueError(f"fill must be in (0, 1], got {fill!r}")
    v = model.vertices
    if len(v) == 0:
        return np.zeros(3)
    lo, hi = v.min(axis=0), v.max(axis=0)
    center = model.bounding_box_center()        # the one formula rotations use too
    hx, hy, hz = (float(h) for h in hi / 2 - lo / 2)   # cannot overflow, unlike hi - lo
    cx = view.xmin / 2 + view.xmax / 2
    cy = view.ymin / 2 + view.ymax / 2
    # With the centre at z * (cx, cy, 1), a corner (sx hx, sy hy, sz hz) away from it
    # projects at x/z - cx = (sx hx - cx sz hz) / (z + sz hz).  Asking every corner
    # for |x/z - cx| <= fill * width / 2 gives the depth below; the front corners
    # (sz = -1) are the binding ones.
    reach = max(hx + abs(cx) * hz, hy + abs(cy) * hz)
    if reach > 0:
        z = hz + 2 * reach / (fill * view.width)
    else:                                        # a single point
        z = 1.0
    if view.far is not None and 2 * hz > view.far - view.near:
        z = view.near / 2 + view.far / 2         # deeper than near..far: centre it
        offset = np.array([cx * z, cy * z, z]) - center
    else:
        far = math.inf if view.far is None else view.far
        # the front at 2 near where that leaves room, else at near itself
        z_lo = min(hz + 2 * view.near, max(hz + view.near, far - hz))
        z = min(max(z, z_lo), far - hz)
        offset = np.array([cx * z, cy * z, z]) - center
        # the depth limits hold for the translated numbers, rounding included
        for _ in range(4):
            back, front = hi[2] + offset[2], lo[2] + offset[2]
            if back > far:
                offset[2] = np.nextafter(offset[2] - (back - far), -math.inf)
            elif front < view.near:
                offset[2] = np.nextafter(offset[2] + (view.near - front), math.inf)
            else:
                break
    moved = np.maximum(np.abs(lo + offset), np.abs(hi + offset))
    if not np.isfinite(offset).all() or moved.max() > MAX_COORDINATE:
        raise ValueError(
            f"the model is too large to move in front of the eye: its placed coordinates "
            f"would pass the limit of {MAX_COORDINATE:g}")
    return offset


def frame_model(model: Model, view: View, fill: float = 0.8) -> Model:
    """The model translated by `frame_offset`: placed in front of the eye, in view.

    Parameters
    ----------
    model : Model
    view : View
    fill : float
        In (0, 1], as for `frame_offset`.

    Returns
    -------
    Model
        `model` itself when it has no vertices.

    Raises
    ------
    ValueError
        As `frame_offset`: for `fill` outside (0, 1], or when the placed model would
        pass MAX_COORDINATE.
    """
    if len(model.vertices) == 0:
        return model
    return model.translated(frame_offset(model, view, fill))
