"""The pose and framing of what is shown, without Qt: the scene's models as loaded,
where they are placed, how they are turned and the view.  The controller
(app/components/controller.py) holds one and replaces it only by a copy the core could draw;
what the user chose about the drawing is apart (app/components/options.py's Choices), and so is
what renders computed (app/components/rendering.py's Caches).

A scene is a list of models (Exercise 3.1(a)): the first one, `loaded`, is placed as
a lone model would be, and every added one gets the same offset, so that the files'
relative positions hold.  Each displayed model is always
`rotation.apply(loaded.translated(offset), center)`, the centre being that of all the
placed models together: every pose is computed from the loaded models, never by
rotating rotated coordinates.  Each model is rendered apart and the drawings are
composited (dc.composite); a model whose pose, view and options did not change keeps
its drawing.  Nothing here does geometry of its own; it only composes core calls.
Every value a ViewState holds is immutable (models, views, the Pose, read-only
arrays), so a copy is a shallow one.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field, replace
from typing import cast

import numpy as np

import durer_core as dc

#: Exercise 3.7's step, and the default of the step spin box.
DEFAULT_STEP = 0.05
#: The Rotate step's range (the step box's, and the controller's): a millionth of a
#: radian to a whole turn.
MIN_STEP = 1e-6
MAX_STEP = 2 * math.pi

#: The range of graph-paper squares the window offers (the core takes 1 to
#: dc.MAX_SQUARES; the default is options.DEFAULT_SQUARES).
SQUARES_RANGE = (10, 1000)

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


def _frozen(a) -> np.ndarray:
    """A read-only float64 copy: a state's arrays are replaced, never changed."""
    a = np.array(a, dtype=np.float64)
    a.setflags(write=False)
    return a


def _zeros() -> np.ndarray:
    return _frozen(np.zeros(3))


@dataclass(frozen=True, eq=False)
class Pose:
    """The accumulated rotation as a value: a snapshot of a dc.Rotation (its matrix,
    (3, 3) float64, read-only, and the steps taken), stepped into a new Pose.  The
    arithmetic is the core's Rotation's, bit for bit."""
    matrix: np.ndarray = field(default_factory=lambda: _frozen(np.eye(3)))
    steps: tuple = ()

    @classmethod
    def of(cls, rotation: dc.Rotation) -> "Pose":
        return cls(_frozen(rotation.matrix), rotation.steps())

    def rotation(self) -> dc.Rotation:
        """A live dc.Rotation of this pose (changing it changes no Pose)."""
        return dc.Rotation.from_steps(self.matrix, self.steps)

    def step(self, plane: str, angle: float, count: int = 1) -> "Pose":
        r = self.rotation()
        r.step(plane, angle, count)
        return Pose.of(r)

    def total(self, plane: str) -> float:
        return self.rotation().total(plane)

    def is_identity(self) -> bool:
        return bool(np.array_equal(self.matrix, np.eye(3)))

    def describe(self) -> str:
        return self.rotation().describe()

    def net(self):
        return self.rotation().net()

    def apply(self, model: dc.Model, center=None) -> dc.Model:
        return model if self.is_identity() else self.rotation().apply(model, center)


@dataclass
class ViewState:
    """loaded   : the (first) model as read from the file (or dc.cube())
    path      : the file it came from, None for the built-in cube
    added     : the scene's other models, Entry each, in the order they were added
    offset    : (3,) float64, the placement translation of every model (zeros: file
                coordinates)
    placed_by : "" when not moved, else why ("auto", "frame")
    rotation  : the accumulated rotation, a Pose, about the placed models' box centre
    moved     : (3,) float64, Inline Exercise 3.1's moves (the room's arrow keys), in
                the eye's coordinates, added to the offset of every model; kept apart
                from the offset so that Reset position undoes exactly the moves
    """

    loaded: dc.Model = field(default_factory=dc.cube)
    path: str | None = None
    offset: np.ndarray = field(default_factory=_zeros)
    placed_by: str = ""
    rotation: Pose = field(default_factory=Pose)
    view: dc.View = field(default_factory=dc.View)
    #: why the last automatic placement could not move the model ("" when it could)
    place_error: str = ""
    #: what reading `path` tolerated (dc.FileNote each), for the status bar
    notes: tuple = ()
    added: tuple = ()
    moved: np.ndarray = field(default_factory=_zeros)
    #: the loaded models' point the rotation turns about, once models joined or left
    #: a turned scene (None: the centre of the scene's bounding box)
    pivot: np.ndarray | None = None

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

    def face_count(self) -> int:
        return sum(len(e.model.faces) for e in self.entries())

    def has_faces(self) -> bool:
        return any(e.model.faces for e in self.entries())

    def is_moved(self) -> bool:
        """True when the shown coordinates differ from the file's (placed or turned)."""
        return (bool(np.any(self.offset)) or bool(np.any(self.moved))
                or not self.rotation.is_identity())

    def copy(self) -> "ViewState":
        """A copy to change (every value in it is immutable and shared)."""
        return replace(self)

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
                self.offset = _zeros()
                self.placed_by = ""
                self.place_error = str(e)
                return
            self.offset = _frozen(offset)
            self.placed_by = "auto"
        else:
            self.offset = _zeros()
            self.placed_by = ""

    def frame(self) -> None:
        """View > Frame model: centre the scene in the window at ~80 % fill.  Raises
        the core's ValueError (and changes nothing) when it cannot be moved."""
        whole = self.loaded if not self.added else dc.concatenate(
            [e.model for e in self.entries()])
        self.offset = _frozen(dc.frame_offset(whole, self.view))
        self.placed_by = "frame" if np.any(self.offset) else ""
        # framing says where the scene goes: the arrow keys' moves start again from it
        self.moved = _zeros()

    def move(self, axis: int, step: float) -> None:
        """Add `step` to the moves along `axis` (0, 1, 2); three steps out and three
        back come to 0, not to 2.8e-17 of rounding."""
        moved = np.array(self.moved)
        moved[axis] += step
        moved[np.abs(moved) <= 1e-9 * abs(step)] = 0.0
        self.moved = _frozen(moved)

    def unmove(self) -> None:
        """Undo the arrow keys' moves."""
        self.moved = _zeros()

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
            self.pivot = _frozen(self.loaded.bounding_box_center() if c is None
                                 else c - self.shift())

    def shown(self, model: dc.Model, center=None) -> dc.Model:
        """One of the scene's models (as loaded) placed, moved and turned about
        `center` (this state's center())."""
        return self.rotation.apply(self._placed(model), center)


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
    # dot_sources and segment_sources are typed Optional for dc.Drawing's constructor;
    # its __post_init__ fills a None in with zeros, so a Drawing always has them
    dots = zip(d.dot_vertices.tolist(), d.dots.tolist(), _set(d.dot_sources).tolist(),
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
        | ({"hidden": _segments_json(hidden, True)} if hidden is not None else {})


def _set(a: np.ndarray | None) -> np.ndarray:
    """A dc.Drawing's sources array, which __post_init__ has set (see drawing_to_json)."""
    return cast(np.ndarray, a)


def _segments_json(d: dc.Drawing, with_params: bool) -> list:
    segs = zip(d.segment_edges.tolist(), d.segments.tolist(), d.segment_clipped.tolist(),
               _set(d.segment_sources).tolist(), d.segment_depths.tolist(),
               d.segment_params.tolist() if with_params else [None] * len(d.segments),
               strict=True)
    return [{"edge": int(j), "model": int(k), "mm": [[float(a), float(b)] for a, b in s],
             "clipped": [bool(c0), bool(c1)], "depths": [float(d0), float(d1)]}
            | ({"params": [float(p[0]), float(p[1])]} if with_params else {})
            for j, s, (c0, c1), k, (d0, d1), p in segs]
