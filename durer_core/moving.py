"""Inline Exercise 3.1: moving the models so that every point, or none, gets a mark.

The book asks how to move the lute so that "touches boundary of frame" is true for
every point (a) or for none (b).  These helpers give the size of one move and say,
for a drawing, which of the two cases it is in.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ._typing import Models
from .drawing import Drawing
from .model import Model

#: One move is this fraction of the scene's bounding-box diagonal; a fine one FINE.
STEP = 1 / 20
FINE = 1 / 200


def move_step(models: Models, fine: bool = False) -> float:
    """How far one arrow-key press moves the models (Inline Exercise 3.1).

    Parameters
    ----------
    models : Model or sequence of Model
    fine : bool
        A fine step: 1/200 of the diagonal instead of 1/20.

    Returns
    -------
    float
        Model units: 1/20 of the diagonal of the bounding box of all their vertices.
        A scene of one point (or none) has no diagonal; then the unit, the distance
        from the eye to the frame, stands in.
    """
    models = [models] if isinstance(models, Model) else list(models)
    boxes = [b for b in (m.bounding_box() for m in models) if b is not None]
    diag = 0.0
    if boxes:
        lo = np.min([b[0] for b in boxes], axis=0)
        hi = np.max([b[1] for b in boxes], axis=0)
        # halves, scaled by the largest: hi - lo and its square overflow near MAX_COORDINATE
        half = hi / 2 - lo / 2
        big = float(np.abs(half).max())
        diag = 2.0 * big * float(np.sqrt(((half / big) ** 2).sum())) if big > 0 else 0.0
    if not diag > 0:
        diag = 1.0
    return diag * (FINE if fine else STEP)


@dataclass(frozen=True)
class MarkCount:
    """How many of a scene's vertices got a mark (Inline Exercise 3.1).

    Attributes
    ----------
    marked : int
        Vertices that got a mark (a dot).
    total : int
        Vertices of the scene.
    """

    marked: int
    total: int

    @property
    def none(self) -> bool:
        """bool: no vertex gets a mark, every string touches the frame (Exercise 3.1(a))."""
        return self.marked == 0

    @property
    def every(self) -> bool:
        """bool: every vertex gets a mark, and there is one (Exercise 3.1(b))."""
        return self.total > 0 and self.marked == self.total


def mark_count(drawing: Drawing, models: Models) -> MarkCount:
    """How many of the models' vertices got a mark in a drawing.

    Parameters
    ----------
    drawing : Drawing
        One dot per vertex in view; with back faces culled, hidden vertices get none.
    models : Model or sequence of Model
        The scene the drawing was made of.

    Returns
    -------
    MarkCount
    """
    models = [models] if isinstance(models, Model) else list(models)
    return MarkCount(len(drawing.dots), sum(len(m.vertices) for m in models))
