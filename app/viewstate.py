"""The pose and framing of what is shown, without Qt: the scene's models as loaded,
where they are placed, how they are turned, the view and the precision.  The
controller (app/controller.py) holds one and replaces it only by a copy the core
could draw.

A scene is a list of models (Exercise 3.1(a)): the first one, `loaded`, is placed as
a lone model would be, and every added one gets the same offset, so that the files'
relative positions hold.  Each displayed model is always
`rotation.apply(loaded.translated(offset), center)`, the centre being that of all the
placed models together: every pose is computed from the loaded models, never by
rotating rotated coordinates.  Each model is rendered apart and the drawings are
composited (dc.composite); a model whose pose, view and options did not change keeps
its drawing.  Nothing here does geometry of its own; it only composes core calls.
"""

from __future__ import annotations

import copy
import math
import os
import time
from dataclasses import dataclass, field, replace

import numpy as np

import durer_core as dc

#: Exercise 3.7's step, and the default of the step spin box.
DEFAULT_STEP = 0.05
#: The Rotate step's range (the step box's, and the controller's): a millionth of a
#: radian to a whole turn.
MIN_STEP = 1e-6
MAX_STEP = 2 * math.pi

#: View > Graph-paper method's default: 1 mm squares on the book's 100 mm picture,
#: and the range the window offers (the core takes 1 to dc.MAX_SQUARES).
DEFAULT_SQUARES = 100
SQUARES_RANGE = (10, 1000)
#: The default lamp (above and behind the eye), as the core has it.
DEFAULT_LIGHT = tuple(dc.DEFAULT_LIGHT)

#: The exceptions dc.load_model raises for a file it cannot read; all of them mean "bad
#: file" (ModelFormatError is a ValueError, and listed for the reader).
LOAD_ERRORS: tuple[type[BaseException], ...] = (dc.ModelFormatError, OSError, ValueError)


@dataclass(frozen=True)
class Entry:
    """One model of the scene: as read from `path` (None: no file), with the
    dc.FileNotes reading it gave."""
    model: dc.Model
    path: str | None = None
    notes: tuple = ()

    @property
    def name(self) -> str:
        """What to call it: its own name ("cube" for dc.cube()), else its file's stem
        ("house" for house.ply), else "untitled"."""
        if self.model.name.strip():
            return self.model.name
        if self.path:
            stem = os.path.splitext(os.path.basename(self.path))[0]
            if stem:
                return stem
        return "untitled"


@dataclass
class ViewState:
    """loaded   : the (first) model as read from the file (or dc.cube())
    path      : the file it came from, None for the built-in cube
    added     : the scene's other models, Entry each, in the order they were added
    offset    : (3,) float64, the placement translation of every model (zeros: file
                coordinates)
    placed_by : "" when not moved, else why ("auto", "frame")
    rotation  : the accumulated dc.Rotation, about the placed models' box centre
    moved     : (3,) float64, Inline Exercise 3.1's moves (the room's arrow keys), in
                the eye's coordinates, added to the offset of every model; kept apart
                from the offset so that Reset position undoes exactly the moves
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
    added: tuple = ()
    moved: np.ndarray = field(default_factory=lambda: np.zeros(3))
    #: the last render's per-model (key, loaded model, Drawing): a model whose key is
    #: the same is not rendered again (copies share it; render() replaces, never
    #: mutates, it)
    drawn: tuple = ()
    #: View > Graph-paper method (Dürer's second method, dc.render_squares): on, how
    #: many squares along a side, the lamp; and the last (key, dc.Squares) made
    #: the loaded models' point the rotation turns about, once models joined or left
    #: a turned scene (None: the centre of the scene's bounding box)
    pivot: np.ndarray | None = None
    #: View > Haloed lines, and the (Drawing, dc.Halo) plan made for it: the sorts
    #: take seconds at 1e6 segments, so they are made with the render (on the worker
    #: for big scenes), not in the paint
    halo: bool = False
    halo_made: tuple = ()
    squares: bool = False
    squares_n: int = DEFAULT_SQUARES
    light: tuple = DEFAULT_LIGHT
    squares_made: tuple = ()

    # -- the scene ----------------------------------------------------------------
    def entries(self) -> list[Entry]:
        """Every model of the scene, the first one first."""
        return [Entry(self.loaded, self.path, self.notes), *self.added]

    def set_entries(self, entries) -> None:
        """Make `entries` (at least one) the scene; the first becomes `loaded`."""
        entries = list(entries)
        if not entries:
            raise ValueError("a scene needs at least one model")
        first = entries[0]
        self.loaded, self.path, self.notes = first.model, first.path, tuple(first.notes)
        self.added = tuple(entries[1:])

    @property
    def names(self) -> list[str]:
        return [e.name for e in self.entries()]

    @property
    def name(self) -> str:
        """What to call what is shown: the model's name (Entry.name), or the scene's
        models' names joined: "lute + candlestick"."""
        return " + ".join(self.names)

    def edge_count(self) -> int:
        return sum(len(e.model.edges) for e in self.entries())

    def has_faces(self) -> bool:
        return any(e.model.faces for e in self.entries())

    def is_moved(self) -> bool:
        """True when the shown coordinates differ from the file's (placed or turned)."""
        return (bool(np.any(self.offset)) or bool(np.any(self.moved))
                or not self.rotation.is_identity())

    def copy(self) -> "ViewState":
        """A copy whose rotation can be stepped without touching this one (models and
        views are immutable and shared)."""
        c = copy.copy(self)
        c.rotation = copy.deepcopy(self.rotation)
        c.offset = np.array(self.offset, dtype=np.float64)
        c.moved = np.array(self.moved, dtype=np.float64)
        # a halo plan is for its own drawing, which the copy will not draw again; at
        # 1e6 segments it is 100 MB the old picture keeps anyway
        c.halo_made = ()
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
        """View > Frame model: centre the scene in the window at ~80 % fill.  Raises
        the core's ValueError (and changes nothing) when it cannot be moved."""
        whole = self.loaded if not self.added else dc.concatenate(
            [e.model for e in self.entries()])
        self.offset = np.asarray(dc.frame_offset(whole, self.view), np.float64)
        self.placed_by = "frame" if np.any(self.offset) else ""
        # framing says where the scene goes: the arrow keys' moves start again from it
        self.moved = np.zeros(3)

    # -- what is shown ------------------------------------------------------------
    def placed(self) -> dc.Model:
        return self._placed(self.loaded)

    def shift(self) -> np.ndarray:
        """(3,): what every loaded model is translated by before it is turned: the
        placement offset plus the arrow keys' moves."""
        return self.offset + self.moved if np.any(self.moved) else self.offset

    def _placed(self, model: dc.Model) -> dc.Model:
        shift = self.shift()
        if not np.any(shift):
            return model
        return model.translated(shift)

    def center(self) -> np.ndarray | None:
        """What the rotation turns about: None (the model's own box centre) for a lone
        model, else the centre of all the placed models together.  It moves with
        them, so a move is a translation of the turned scene, whatever its pose."""
        if self.pivot is not None:
            return self.pivot + self.shift()
        if not self.added:
            return None
        return dc.scene_center([e.model for e in self.entries()]) + self.shift()

    def keep_pivot(self) -> None:
        """Before models join or leave a turned scene: go on turning about the centre
        the scene had, so that the models that stay do not move (until Reset
        rotation)."""
        if self.pivot is None and not self.rotation.is_identity():
            c = self.center()
            self.pivot = (self.loaded.bounding_box_center() if c is None
                          else c - self.shift())

    def shown(self, model: dc.Model, center=None) -> dc.Model:
        """One of the scene's models (as loaded) placed, moved and turned about
        `center` (this state's center())."""
        return self.rotation.apply(self._placed(model), center)

    def feature_edges(self, model: dc.Model | None = None):
        """The indices of a loaded model's (default: the first's) feature edges at
        feature_angle (raises the core's ValueError for a bad angle)."""
        model = self.loaded if model is None else model
        cache = dict(self.feature_cache or ())
        hit = cache.get(id(model))
        if hit is None or hit[0] is not model or hit[1] != self.feature_angle:
            hit = (model, self.feature_angle, dc.feature_edge_indices(model, self.feature_angle))
            # only the scene's own models: a long session must not keep old ones alive
            keep = {id(e.model) for e in self.entries()}
            cache = {k: v for k, v in cache.items() if k in keep}
            cache[id(model)] = hit
            self.feature_cache = tuple(cache.items())
        return hit[2]

    def _key(self, entry: Entry, center) -> tuple:
        """What a model's drawing depends on: the same key, the same drawing."""
        # the centre matters only to a turn: adding a model to an unturned scene
        # keeps the others' drawings
        turned = not self.rotation.is_identity()
        return (id(entry.model), self.shift().tobytes(), self.rotation.matrix.tobytes(),
                np.asarray(center).tobytes() if turned and center is not None else None,
                self.view,
                self.precision, self.cull, self.features,
                self.feature_angle if self.features else None)

    def render(self, progress=None) -> tuple[dc.Drawing, list[dc.Model], float]:
        """(drawing, displayed models, seconds): each model rendered apart (or its last
        drawing kept, when nothing it depends on changed) and the drawings composited.
        Raises the core's ValueError, and dc.Cancelled when progress(done, total)
        returns False."""
        t0 = time.perf_counter()
        entries = self.entries()
        center = self.center()
        old = {key: (model, d) for key, model, d in self.drawn}
        shown, parts, drawn = [], [], []
        sizes = [len(e.model.vertices) + len(e.model.edges) for e in entries]
        total, done = sum(sizes), 0
        for entry, size in zip(entries, sizes, strict=True):
            model = self.shown(entry.model, center)
            key = self._key(entry, center)
            hit = old.get(key)
            if hit is not None and hit[0] is entry.model:      # not a new one at an old id
                d = hit[1]
            else:
                d = self._render_one(entry.model, model, _shifted(progress, done, total))
            shown.append(model)
            parts.append(d)
            drawn.append((key, entry.model, d))
            done += size
        self.drawn = tuple(drawn)
        if self.squares:
            self._make_squares(shown, progress)
        d = dc.composite(parts)
        if self.halo:       # a copy starts without a plan: it is for this drawing
            self.halo_made = (d, dc.Halo(d))
        b = d.bounds()          # min and max carry any NaN or inf; the status bar reuses them
        if b is not None and not (np.isfinite(b[0]).all() and np.isfinite(b[1]).all()):
            # the core promises finite output; never let a NaN reach the screen
            raise ValueError("the renderer produced a non-finite coordinate")
        return d, shown, time.perf_counter() - t0

    def halo_plan(self, drawing):
        """The dc.Halo of `drawing` made by the last render with Haloed lines on, else
        None (the canvas then makes one itself)."""
        made = self.halo_made
        return made[1] if self.halo and made and made[0] is drawing else None

    def squares_result(self):
        """The dc.Squares of the last render with the graph-paper method on, else None."""
        return self.squares_made[1] if self.squares and self.squares_made else None

    def face_count(self) -> int:
        return sum(len(e.model.faces) for e in self.entries())

    def _make_squares(self, shown: list, progress) -> None:
        """Dürer's second method for the displayed models; a pose, view, n and lamp it
        has seen already keep their squares (a Play tick of another option, Show dots,
        does not cast 1e4 rays again)."""
        key = (tuple(id(e.model) for e in self.entries()), self.shift().tobytes(),
               self.rotation.matrix.tobytes(), self.view, int(self.squares_n),
               tuple(self.light))
        if self.squares_made and self.squares_made[0] == key and all(
                a is b for a, b in zip(self.squares_made[2], (e.model for e in self.entries()),
                                       strict=False)):
            return
        sq = dc.render_squares(shown, self.view, n=int(self.squares_n), light=self.light,
                               progress=progress)
        self.squares_made = (key, sq, tuple(e.model for e in self.entries()))

    def _render_one(self, loaded: dc.Model, shown: dc.Model, progress) -> dc.Drawing:
        drawn, kept = shown, None
        if self.features:
            kept = self.feature_edges(loaded)
            drawn = shown.with_edges(shown.edges.take(kept, axis=0))
        d = dc.render(drawn, self.view, precision=self.precision, progress=progress,
                      cull_back_faces=self.cull)
        if kept is not None:
            # number the segments as the shown model's edges, for tooltips and Save
            d = replace(d, segment_edges=kept.take(d.segment_edges))
        return d


def _shifted(progress, done: int, total: int):
    """progress for one model of several: its (done, of) counted into the scene's."""
    if progress is None:
        return None
    return lambda k, n: progress(done + k, total)


def squares_to_json(sq) -> dict:
    """The JSON's "squares": n and, row by row from the bottom (row i is Y from
    i scale / n to (i + 1) scale / n), each square's grey, face and model."""
    return {"n": int(sq.n), "grey": sq.grey.tolist(), "face": sq.face.tolist(),
            "model": sq.model.tolist()}


def drawing_to_json(model_names, view: dc.View, d: dc.Drawing, squares=None,
                    hidden: dc.Drawing | None = None) -> dict:
    """The --export-json document (plain floats, so json writes them round-trip).
    model_names : the scene's models' names, in order (one str for a lone model);
    squares : a dc.Squares, written as "squares" (squares_to_json), or None;
    hidden : with hidden lines dashed or removed, the hidden pieces' Drawing
    (d then holds the visible ones): written as "hidden", and every segment entry
    then also has "params", its two ends along its edge."""
    names = [model_names] if isinstance(model_names, str) else list(model_names)
    dots = zip(d.dot_vertices.tolist(), d.dots.tolist(), d.dot_sources.tolist(),
               d.dot_depths.tolist(), strict=True)
    pieces = hidden is not None
    return {
        "models": names,
        "view": view.as_dict(),
        "dots": [{"vertex": int(i), "model": int(k), "mm": [float(x), float(y)],
                  "depth": float(dep)}
                 for i, (x, y), k, dep in dots],
        "segments": _segments_json(d, pieces),
    } | ({} if squares is None else {"squares": squares_to_json(squares)}) \
        | ({"hidden": _segments_json(hidden, True)} if pieces else {})


def _segments_json(d: dc.Drawing, with_params: bool) -> list:
    segs = zip(d.segment_edges.tolist(), d.segments.tolist(), d.segment_clipped.tolist(),
               d.segment_sources.tolist(), d.segment_depths.tolist(),
               d.segment_params.tolist() if with_params else [None] * len(d.segments),
               strict=True)
    return [{"edge": int(j), "model": int(k), "mm": [[float(a), float(b)] for a, b in s],
             "clipped": [bool(c0), bool(c1)], "depths": [float(d0), float(d1)]}
            | ({"params": [float(p[0]), float(p[1])]} if with_params else {})
            for j, s, (c0, c1), k, (d0, d1), p in segs]
