"""The pose and framing of what is shown, without Qt: the loaded model, where it is
placed, how it is turned, the view and the precision.  The controller (app/controller.py)
holds one and replaces it only by a copy the core could draw.

The displayed model is always `rotation.apply(loaded.translated(offset))`: every pose
is computed from the loaded model, never by rotating rotated coordinates.  Nothing
here does geometry of its own; it only composes core calls.
"""

from __future__ import annotations

import copy
import math
import os
import time
from dataclasses import dataclass, field

import numpy as np

import durer_core as dc

#: Exercise 3.7's step, and the default of the step spin box.
DEFAULT_STEP = 0.05
#: The Rotate step's range (the step box's, and the controller's): a millionth of a
#: radian to a whole turn.
MIN_STEP = 1e-6
MAX_STEP = 2 * math.pi

#: The exceptions dc.load_model raises for a file it cannot read; all of them mean "bad
#: file" (ModelFormatError is a ValueError, and listed for the reader).
LOAD_ERRORS: tuple[type[BaseException], ...] = (dc.ModelFormatError, OSError, ValueError)


@dataclass
class ViewState:
    """loaded   : the model as read from the file (or dc.cube())
    path      : the file it came from, None for the built-in cube
    offset    : (3,) float64, the placement translation (zeros: file coordinates)
    placed_by : "" when not moved, else why ("auto", "frame")
    rotation  : the accumulated dc.Rotation, about the placed model's box centre
    """

    loaded: dc.Model = field(default_factory=dc.cube)
    path: str | None = None
    offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    placed_by: str = ""
    rotation: dc.Rotation = field(default_factory=dc.Rotation)
    view: dc.View = field(default_factory=dc.View)
    precision: str = "float64"
    #: why the last automatic placement could not move the model ("" when it could)
    place_error: str = ""
    #: what reading `path` tolerated (dc.FileNote each), for the status bar
    notes: tuple = ()
    #: View > Cull back faces (Exercise 3.3) and Feature edges only, with its angle
    cull: bool = False
    features: bool = False
    feature_angle: float = 1.0
    #: (loaded model, angle, kept edge indices): the feature edges are the loaded
    #: shape's, found once, not again on every rotate click (copies share it)
    feature_cache: tuple | None = None

    @property
    def name(self) -> str:
        """What to call the model: its own name ("cube" for dc.cube()), else its file's
        stem ("house" for house.ply), else "untitled"."""
        if self.loaded.name.strip():
            return self.loaded.name
        if self.path:
            stem = os.path.splitext(os.path.basename(self.path))[0]
            if stem:
                return stem
        return "untitled"

    def is_moved(self) -> bool:
        """True when the shown coordinates differ from the file's (placed or turned)."""
        return bool(np.any(self.offset)) or not self.rotation.is_identity()

    def copy(self) -> "ViewState":
        """A copy whose rotation can be stepped without touching this one (models and
        views are immutable and shared)."""
        c = copy.copy(self)
        c.rotation = copy.deepcopy(self.rotation)
        c.offset = np.array(self.offset, dtype=np.float64)
        return c

    # -- placement ----------------------------------------------------------------
    def place(self, keep_file_coordinates: bool = False) -> None:
        """Move the loaded model in front of the eye when it is not already wholly in
        front of the near plane (the book's cube never moves), unless told to keep
        the file's coordinates."""
        self.place_error = ""
        if not keep_file_coordinates and dc.needs_framing(self.loaded, self.view):
            try:
                offset = dc.frame_offset(self.loaded, self.view)
            except ValueError as e:
                # too large to move without passing the coordinate limit: show it
                # where the file puts it, and say why (the window's status bar)
                self.offset = np.zeros(3)
                self.placed_by = ""
                self.place_error = str(e)
                return
            self.offset = np.asarray(offset, np.float64)
            self.placed_by = "auto"
        else:
            self.offset = np.zeros(3)
            self.placed_by = ""

    def frame(self) -> None:
        """View > Frame model: centre the model in the window at ~80 % fill.  Raises
        the core's ValueError (and changes nothing) when it cannot be moved."""
        self.offset = np.asarray(dc.frame_offset(self.loaded, self.view), np.float64)
        self.placed_by = "frame" if np.any(self.offset) else ""

    # -- what is shown ------------------------------------------------------------
    def placed(self) -> dc.Model:
        if not np.any(self.offset):
            return self.loaded
        return self.loaded.translated(self.offset)

    def displayed(self) -> dc.Model:
        return self.rotation.apply(self.placed())

    def feature_edges(self):
        """The indices of the loaded model's feature edges at feature_angle (raises
        the core's ValueError for a bad angle)."""
        c = self.feature_cache
        if c is None or c[0] is not self.loaded or c[1] != self.feature_angle:
            kept = dc.feature_edge_indices(self.loaded, self.feature_angle)
            self.feature_cache = c = (self.loaded, self.feature_angle, kept)
        return c[2]

    def render(self, progress=None) -> tuple[dc.Drawing, dc.Model, float]:
        """(drawing, displayed model, seconds).  Raises the core's ValueError, and
        dc.Cancelled when progress(done, total) returns False."""
        t0 = time.perf_counter()
        shown = self.displayed()
        drawn, kept = shown, None
        if self.features:
            kept = self.feature_edges()
            drawn = shown.with_edges(shown.edges.take(kept, axis=0))
        d = dc.render(drawn, self.view, precision=self.precision, progress=progress,
                      cull_back_faces=self.cull)
        if kept is not None:
            # number the segments as the shown model's edges, for tooltips and Save
            d = dc.Drawing(d.dots, d.dot_vertices, d.segments,
                           kept.take(d.segment_edges), d.segment_clipped, d.scale)
        b = d.bounds()          # min and max carry any NaN or inf; the status bar reuses them
        if b is not None and not (np.isfinite(b[0]).all() and np.isfinite(b[1]).all()):
            # the core promises finite output; never let a NaN reach the screen
            raise ValueError("the renderer produced a non-finite coordinate")
        return d, shown, time.perf_counter() - t0


def drawing_to_json(model_name: str, view: dc.View, d: dc.Drawing) -> dict:
    """The --export-json document (plain floats, so json writes them round-trip)."""
    return {
        "model": model_name,
        "view": view.as_dict(),
        "dots": [{"vertex": int(i), "mm": [float(x), float(y)]}
                 for i, (x, y) in zip(d.dot_vertices.tolist(), d.dots.tolist(), strict=True)],
        "segments": [{"edge": int(j), "mm": [[float(a), float(b)] for a, b in s],
                      "clipped": [bool(c0), bool(c1)]}
                     for j, s, (c0, c1) in zip(d.segment_edges.tolist(),
                                               d.segments.tolist(),
                                               d.segment_clipped.tolist(), strict=True)],
    }
