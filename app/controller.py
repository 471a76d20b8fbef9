"""The controller: everything the window shows, and every command that changes it.
No Qt here (--export-json runs this without loading Qt, and the tests drive it with
no window).

It owns the ViewState (loaded model, file, placement, rotation, view, precision), the
Rotate plane and step, the display options and the Picture on screen.  A command
works on a copy of the state, renders it, and adopts it only if the core accepts it;
then it announces, to every subscribed callback, one of:

    Rendering(precision)   a render is about to start (the window may show a busy cursor)
    Picture                the new picture, adopted
    Refusal                nothing changed, and why (for a message box or the status bar)
    Note                   a message that changes nothing (Saved ..., no file to reload)
    Changed(what)          a setting that needs no render: plane, step, options, keep

Announcements arrive before the command returns, so a caller that checks the return
value sees a window that already shows the result.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Callable

import numpy as np

import durer_core as dc

from .messages import describe_file_error, format_offset
from .viewstate import DEFAULT_STEP, LOAD_ERRORS, MAX_STEP, MIN_STEP, Entry, ViewState

#: A render of more edges than this, or any in exact precision, goes through the
#: runner (the window's runs it on a worker thread, with a progress bar after 0.3 s).
SLOW_EDGES = 200_000


class Busy(RuntimeError):
    """The runner is still busy with another job (a key pressed during a load)."""


def run_here(job, title: str = ""):
    """The runner without a window: the job, in place, with no progress to show."""
    return job(None)


#: The display options set_option takes, and their defaults.  "cull" (Cull back
#: faces) and "features" (Feature edges only) change the Drawing, so they re-render;
#: "halo" (Haloed lines, Exercise 3.4) draws the same one otherwise, but its order is
#: made with the render (seconds at 1e6 segments: on the worker, not in a paint).
OPTIONS = {"dots": True, "segments": True, "cull": False, "features": False, "halo": False,
           "squares": False}
#: The options that are the ViewState's (rendered), not only the canvas's.
RENDERED_OPTIONS = ("cull", "features", "squares", "halo")
#: The graph-paper method casts rays for every face: past this many faces, on the
#: runner (a worker with a progress dialog).
SLOW_FACES = 100_000
#: What culling says of a model without faces (status bar; stderr on the CLI).
NO_FACES = "this model has no faces: culling changes nothing"

#: How the canvas draws (app/layers.py): "auto" picks the book's look for small
#: pictures and a light one (1 px lines, small dots) for big ones.
STYLES = ("auto", "book", "light")
STYLE_NAMES = {"auto": "Automatic (by size)", "book": "The book's (round dots, thick lines)",
               "light": "Light (1 px lines, every dot)"}


@dataclass(frozen=True)
class Rendering:
    precision: str


@dataclass(frozen=True)
class Picture:
    """drawing  : the dc.Drawing to draw, the scene's models' drawings composited (its
                 dot_sources and segment_sources index `models`)
    models     : the displayed dc.Models (placed and turned), for tooltips
    sources    : per model, the loaded dc.Model when its coordinates differ from the
                 displayed one's (the tooltips then give the file's too), else None
    names      : what to call each model ("lute", "candlestick")
    state      : the ViewState it was drawn from (read it, do not change it)
    render_s   : seconds the core took
    message    : what to say in the status bar ("" for nothing), for timeout_ms
    notes      : the dc.FileNotes from reading the shown files (what they tolerated)
    """
    drawing: dc.Drawing
    models: tuple
    sources: tuple
    names: tuple
    state: ViewState
    render_s: float
    message: str = ""
    timeout_ms: int = 0
    notes: tuple = ()

    @property
    def squares(self):
        """The graph-paper method's dc.Squares (View > Graph-paper method), or None."""
        return self.state.squares_result()

    @property
    def halo(self):
        """The dc.Halo of `drawing` (View > Haloed lines), or None."""
        return self.state.halo_plan(self.drawing)

    @property
    def model(self) -> dc.Model:
        """The displayed scene as one dc.Model (what Save writes): the lone model
        itself, or the models concatenated, named "lute + candlestick"."""
        if len(self.models) == 1:
            return self.models[0]
        return dc.concatenate(self.models, name=" + ".join(self.names))


@dataclass(frozen=True)
class Refusal:
    """title      : a message box's title, with `text` in it; None when the status bar
                    is enough (a refused rotation, an unframeable model)
    status       : the status bar's message, for timeout_ms
    render_failed: the core refused to draw (Play stops on it)"""
    title: str | None
    text: str
    status: str
    timeout_ms: int
    render_failed: bool = False


@dataclass(frozen=True)
class Note:
    text: str
    timeout_ms: int


@dataclass(frozen=True)
class Changed:
    what: str          # "plane", "step", "options" (and style) or "keep_file_coordinates"


Event = Rendering | Picture | Refusal | Note | Changed


class Controller:
    """model : the dc.Model to show first (the book's cube by default), from `path`
    (None: no file).  It is placed as Open would place it.  Raises the core's
    ValueError when it cannot be drawn in `precision`."""

    def __init__(self, model: dc.Model | None = None, path: str | None = None, *,
                 keep_file_coordinates: bool = False, precision: str = "float64"):
        state = ViewState(loaded=dc.cube() if model is None else model,
                          path=None if path is None else os.path.abspath(path),
                          precision=_checked_precision(precision))
        state.place(keep_file_coordinates)
        self._start(state, keep_file_coordinates)

    @classmethod
    def from_state(cls, state: ViewState, *, keep_file_coordinates: bool = False,
                   plane: str = "xy") -> "Controller":
        """A controller showing `state` as it is (placed and turned already: the
        command line's --rotate), rendered once.  Raises the core's ValueError."""
        c = cls.__new__(cls)
        c._start(state, keep_file_coordinates, plane)
        return c

    def _start(self, state: ViewState, keep_file_coordinates: bool, plane: str = "xy"):
        _checked_precision(state.precision)
        self._listeners: list[Callable[[Event], None]] = []
        self.keep_file_coordinates = bool(keep_file_coordinates)
        self.plane = "xy"
        self.set_plane(plane)
        self.step = DEFAULT_STEP
        # the canvas-only options; cull and features live in the ViewState they render
        self._shown_options = {k: v for k, v in OPTIONS.items() if k not in RENDERED_OPTIONS}
        self.style = "auto"
        #: runner(job, title) -> job(progress)'s result (or its exception, raised);
        #: the window installs one that keeps itself alive meanwhile (app/worker.py)
        self.runner = run_here
        self._adopted = 0              # how many states have been adopted, to spot a race
        d, shown, render_s = state.render()
        self.state = state
        self.picture = _picture(state, d, shown, render_s)

    # -- listening ------------------------------------------------------------------
    def subscribe(self, listener: Callable[[Event], None]) -> None:
        self._listeners.append(listener)

    def _announce(self, event: Event) -> None:
        for listener in list(self._listeners):
            listener(event)

    @property
    def drawing(self) -> dc.Drawing:
        return self.picture.drawing

    @property
    def shown(self) -> dc.Model:
        return self.picture.model

    def origin(self) -> str:
        """Where the model came from, for the title: its file's name, "built in" for
        the book's cube, else "no file"."""
        if self.state.added:
            return " + ".join(os.path.basename(e.path) if e.path else e.name
                              for e in self.state.entries())
        if self.state.path:
            return os.path.basename(self.state.path)
        return "built in" if self.state.loaded == dc.cube() else "no file"

    # -- models in and out ------------------------------------------------------------
    def open(self, path: str) -> bool:
        """Load `path` and show it, placed, unrotated, in the view and precision in use.
        A file that cannot be read changes nothing."""
        path = os.path.abspath(path)
        read = self._read(path, "Opening", "open")
        return read is not None and self.show_model(read[0], path, read[1])

    def _load(self, path: str, verb: str):
        return self.runner(lambda progress: dc.load_model_with_notes(path, progress),
                           f"{verb} {os.path.basename(path)}…")

    def _read(self, path: str, verb: str, action: str):
        """(model, notes) of `path`, or None when it cannot be read (said as a refusal
        to `action` it: "Cannot open model") or the read was cancelled."""
        try:
            return self._load(path, verb)
        except LOAD_ERRORS as e:
            self._announce(Refusal(f"Cannot {action} model", describe_file_error(path, e),
                                   f"Could not {action} {os.path.basename(path)}", 10000))
        except (dc.Cancelled, Busy) as e:
            self._announce(Note(_stopped(action.capitalize(), e), 5000))
        return None

    def show_model(self, model: dc.Model, path: str | None = None, notes=()) -> bool:
        """Show `model` exactly as if it had been opened from `path` (None: no file),
        with the dc.FileNotes that reading it gave."""
        # the view, the precision and the drawing options stay as the user set them
        s = self.state
        state = ViewState(loaded=model, path=None if path is None else os.path.abspath(path),
                          view=s.view, precision=s.precision, notes=tuple(notes),
                          cull=s.cull, features=s.features, feature_angle=s.feature_angle,
                          squares=s.squares, squares_n=s.squares_n, light=s.light,
                          halo=s.halo)
        state.place(self.keep_file_coordinates)
        what = f"Opened {os.path.basename(path)}" if path else f"Showing {state.name}"
        return self._adopt(state, *self._placement_message(state, what))

    # -- several models (Exercise 3.1(a)) --------------------------------------------
    @property
    def models(self) -> list[str]:
        """The scene's models' names, in order."""
        return self.state.names

    def add(self, path: str) -> bool:
        """File > Add model: read `path` and add it to the scene, moved by the same
        offset as the first model (none with Keep file coordinates), so that the
        files' relative positions hold.  A file that cannot be read changes nothing."""
        path = os.path.abspath(path)
        read = self._read(path, "Adding", "add")
        return read is not None and self.add_model(read[0], path, read[1])

    def add_model(self, model: dc.Model, path: str | None = None, notes=()) -> bool:
        """Add `model` (from `path`, None: no file) to the scene, as add() would."""
        state = self.state.copy()
        state.keep_pivot()
        entry = Entry(model, None if path is None else os.path.abspath(path), tuple(notes))
        state.added = state.added + (entry,)
        what = f"Added {os.path.basename(path) if path else entry.name}"
        if state.placed_by and any(state.offset):
            what += f", moved by {format_offset(state.offset)} like the first model"
        return self._adopt(state, what, 8000)

    def remove(self, index: int) -> bool:
        """File > Remove model: take the scene's model `index` out (the last one
        cannot go: there is always something to draw).  The others stay where they
        are."""
        entries = self.state.entries()
        if not 0 <= index < len(entries):
            raise IndexError(f"there is no model {index} (the scene has {len(entries)})")
        if len(entries) == 1:
            self._announce(Note(f"{entries[0].name} is the only model: open another "
                                "instead of removing it", 5000))
            return False
        state = self.state.copy()
        state.keep_pivot()
        gone = entries.pop(index)
        state.set_entries(entries)
        return self._adopt(state, f"Removed {gone.name}", 5000)

    def reload(self) -> bool:
        """Read the scene's files again, keeping the rotation (students edit a file in
        another window and press F5).  If any of them cannot be read, nothing changes."""
        entries = self.state.entries()
        if not any(e.path for e in entries):
            who = "The built-in cube" if self.origin() == "built in" else self.state.name
            self._announce(Note(f"{who} has no file to reload", 5000))
            return False
        fresh = []
        for e in entries:
            if not e.path:
                fresh.append(e)
                continue
            path = e.path
            try:
                model, notes = self._load(path, "Reloading")
            except LOAD_ERRORS as err:
                # replaces an older "Reloaded ..." that would now say the opposite
                self._announce(Refusal("Cannot reload model", describe_file_error(path, err),
                                       f"Reload failed: {os.path.basename(path)} is "
                                       "unchanged on screen", 10000))
                return False
            except (dc.Cancelled, Busy) as err:
                self._announce(Note(_stopped("Reload", err), 5000))
                return False
            # an unchanged file keeps its model (and so its drawing: nothing to render)
            fresh.append(Entry(e.model if model == e.model else model, path, tuple(notes)))
        state = self.state.copy()
        state.set_entries(fresh)
        path = state.path or next(e.path for e in entries if e.path)
        if state.placed_by == "frame":
            try:
                state.frame()
            except ValueError:       # the edited model cannot be moved: as Open would
                state.place(self.keep_file_coordinates)
        else:
            state.place(self.keep_file_coordinates)
        n_files = sum(1 for e in entries if e.path)
        label = os.path.basename(path) if n_files == 1 else f"{n_files} files"
        return self._adopt(state, *self._placement_message(state, f"Reloaded {label}"))

    def save(self, path: str) -> bool:
        """Write the displayed (placed and turned) model in the tagged format: a name
        without a suffix gets .durer, any other suffix is refused (the core writes only
        the tagged format, whatever the name says)."""
        suffix = os.path.splitext(path)[1]
        if not suffix:
            path += dc.SAVE_SUFFIXES[0]
        elif suffix.lower() not in dc.SAVE_SUFFIXES:
            self._announce(Refusal(
                "Cannot save model",
                f"{os.path.basename(path)}: models are saved in the book's tagged format, "
                f"as .durer (or .txt). Dürer reads {suffix} files but does not write "
                f"them; choose a name ending in .durer.", "Not saved", 5000))
            return False
        try:
            dc.save_model(self.shown, path)
        except (OSError, ValueError) as e:
            self._announce(Refusal("Cannot save model", describe_file_error(path, e),
                                   "Not saved", 5000))
            return False
        self._announce(Note(f"Saved {path}", 5000))
        return True

    # -- placement, view, precision -------------------------------------------------------
    def frame(self) -> bool:
        """View > Frame model: centre the model in the window at ~80 % fill, keeping
        the rotation."""
        state = self.state.copy()
        try:
            state.frame()
        except ValueError as e:
            self._announce(Refusal(None, str(e), f"Cannot frame the model: {e}", 15000))
            return False
        state.place_error = ""
        return self._adopt(state, f"Framed: moved by {format_offset(state.offset)} "
                                  "(the file is unchanged)", 10000)

    def set_keep_file_coordinates(self, keep: bool) -> bool:
        """Draw models where their files put them (True) or place them (False)."""
        self.keep_file_coordinates = bool(keep)
        self._announce(Changed("keep_file_coordinates"))
        state = self.state.copy()
        state.place(self.keep_file_coordinates)
        return self._adopt(state, *self._placement_message(
            state, "File coordinates" if keep else "Automatic placement"))

    def set_view(self, view: dc.View) -> bool:
        """Use `view`; the model stays where it is in the room."""
        state = self.state.copy()
        state.view = view
        return self._adopt(state)

    def set_precision(self, precision: str) -> bool:
        """Render in `precision`; a precision the model cannot be drawn in is refused
        with the core's message and the old one stays."""
        precision = _checked_precision(precision)
        if precision == self.state.precision:
            return True
        state = self.state.copy()
        state.precision = precision
        return self._adopt(state)

    @property
    def options(self) -> dict[str, bool]:
        """Every display option (OPTIONS) as it stands: a copy, set them with set_option."""
        return {**self._shown_options, "cull": self.state.cull,
                "features": self.state.features, "squares": self.state.squares,
                "halo": self.state.halo}

    def set_option(self, name: str, on: bool) -> bool:
        """A display option (OPTIONS): dots and segments are what the canvas shows of
        the same Drawing; cull and features render a new one, adopted only if the
        core accepts it.  False when refused."""
        if name not in self.options:
            raise ValueError(f"option must be one of {', '.join(self.options)}, got {name!r}")
        if name in RENDERED_OPTIONS:
            if getattr(self.state, name) == bool(on):
                return True
            state = self.state.copy()
            setattr(state, name, bool(on))
            message = ""
            if name == "cull" and on and not state.has_faces():
                message = NO_FACES
            if name == "squares" and on and not state.has_faces():
                # there is nothing for a string to touch: say so and leave it off
                self._announce(Refusal(None, dc.NO_FACES_MESSAGE, _sentence(dc.NO_FACES_MESSAGE),
                                       10000))
                self._announce(Changed("options"))
                return False
            if not self._adopt(state, message, 10000 if message else 0):
                self._announce(Changed("options"))       # the tick goes back
                return False
            self._announce(Changed("options"))
            return True
        if self._shown_options[name] != bool(on):
            self._shown_options[name] = bool(on)
            self._announce(Changed("options"))
        return True

    @property
    def squares_n(self) -> int:
        return self.state.squares_n

    def set_squares_n(self, n) -> bool:
        """How many squares along a side the graph-paper method fills (1 to
        dc.MAX_SQUARES, as the core takes; the window's dialog offers SQUARES_RANGE; the
        default makes 1 mm squares on the book's 100 mm picture).  False, with the
        reason, when refused."""
        lo, hi = 1, dc.MAX_SQUARES
        if isinstance(n, bool) or not isinstance(n, int) or not lo <= n <= hi:
            text = f"the number of squares must be a whole number from {lo} to {hi}, got {n!r}"
            self._announce(Refusal(None, text, f"Squares not changed: {text}", 10000))
            return False
        if n == self.state.squares_n:
            return True
        state = self.state.copy()
        state.squares_n = n
        if not self._adopt(state, f"{n} × {n} squares" if state.squares else "", 5000):
            return False
        self._announce(Changed("options"))
        return True

    def set_light(self, light) -> bool:
        """The graph-paper method's lamp, (x, y, z) toward it in the eye's coordinates
        (finite, not zero: the core's check).  False when refused."""
        try:
            light = tuple(float(c) for c in light)
            dc.lamp_direction(light)                 # the core's check
        except (TypeError, ValueError) as e:
            self._announce(Refusal(None, str(e), f"Lamp not changed: {e}", 10000))
            return False
        state = self.state.copy()
        state.light = light
        return self._adopt(state)

    @property
    def feature_angle(self) -> float:
        return self.state.feature_angle

    def set_feature_angle(self, degrees: float) -> bool:
        """Feature edges only hides an edge whose two faces' normals are at most
        `degrees` apart (0 <= degrees <= 180, the core's rule); refused (False)
        otherwise."""
        try:
            degrees = float(degrees)
            dc.feature_edge_indices(dc.cube(), degrees)         # the core's check
        except (TypeError, ValueError) as e:
            self._announce(Refusal(None, str(e), f"Feature angle not changed: {e}", 10000))
            return False
        if degrees == self.state.feature_angle:
            return True
        state = self.state.copy()
        state.feature_angle = degrees
        if not self._adopt(state, f"Feature angle {degrees:g}°", 5000):
            return False
        self._announce(Changed("options"))
        return True

    def set_style(self, name: str) -> None:
        """How the canvas draws the same Drawing (STYLES)."""
        if name not in STYLES:
            raise ValueError(f"style must be one of {', '.join(STYLES)}, got {name!r}")
        if name != self.style:
            self.style = name
            self._announce(Changed("options"))

    # -- rotation (Exercise 3.7) ---------------------------------------------------------
    def set_plane(self, plane: str) -> None:
        if plane not in dc.PLANES:
            raise ValueError(f"plane must be one of {', '.join(dc.PLANES)}, got {plane!r}")
        if plane != self.plane:
            self.plane = plane
            self._announce(Changed("plane"))

    def set_step(self, radians: float) -> None:
        radians = float(radians)
        if not (MIN_STEP <= radians <= MAX_STEP):      # also false for NaN
            raise ValueError(f"the step must be an angle from {MIN_STEP} to 2π rad, "
                             f"got {radians!r}")
        if radians != self.step:
            self.step = radians
            self._announce(Changed("step"))

    def rotate(self, sign: int = +1, count: int = 1) -> bool:
        """What `count` Rotate clicks do (sign < 0: -step): R = plane_rotation(plane,
        ±step) @ R each time, bit for bit as the clicks, then one render.  A pose that
        would carry a vertex past the coordinate limit is refused and the old one stays."""
        n = int(count) * (1 if sign >= 0 else -1)
        state = self.state.copy()
        if n:
            state.rotation.step(self.plane, self.step, n)
        return self._adopt(state, refused="Cannot rotate further")

    def reset(self) -> bool:
        """Back to the loaded pose (placement stays)."""
        state = self.state.copy()
        state.rotation.reset()
        state.pivot = None
        return self._adopt(state)

    # -- moving (Inline Exercise 3.1) ---------------------------------------------------
    #: The arrow keys' axes: what a move along each does, for the status bar.
    AXES = "xyz"

    def move_step(self, fine: bool = False) -> float:
        """One arrow-key press: dc.move_step of the scene's models as loaded (so that
        the step is the same whatever the pose and however far they were moved)."""
        return dc.move_step([e.model for e in self.state.entries()], fine)

    def move(self, axis: int, sign: int = +1, fine: bool = False) -> bool:
        """Move every model of the scene by one step (move_step, 1/20 of the scene's
        diagonal; fine: 1/200) along the eye's axis x, y or z (0, 1, 2), `sign` < 0
        backwards.  The move joins ViewState.moved and the pose is drawn again from the
        loaded models; a move past the coordinate limit is refused."""
        if axis not in (0, 1, 2):
            raise ValueError(f"axis must be 0, 1 or 2 (x, y, z), got {axis!r}")
        state = self.state.copy()
        step = self.move_step(fine)
        state.moved[axis] += step if sign >= 0 else -step
        # three steps out and three back come to 0, not to 2.8e-17 of rounding
        state.moved[np.abs(state.moved) <= 1e-9 * step] = 0.0
        return self._adopt(state, f"Moved {'+' if sign >= 0 else '−'}{step:.4g} in "
                                  f"{self.AXES[axis]}: {format_offset(state.moved)} in all",
                           3000, refused="Cannot move further")

    def reset_position(self) -> bool:
        """View > Reset position: undo the arrow keys' moves (placement and rotation stay)."""
        if not self.state.moved.any():
            return True
        state = self.state.copy()
        state.moved = np.zeros(3)
        return self._adopt(state, "Position reset: the moves are undone", 3000)

    # -- adopting -------------------------------------------------------------------------
    def _adopt(self, state: ViewState, message: str = "", timeout_ms: int = 0,
               refused: str | None = None) -> bool:
        """Render `state`; adopt and announce it if the core accepts it.  A refusal
        goes to a message box, or, with `refused` ("Cannot rotate further"), to the
        status bar only."""
        if state.squares and not state.has_faces():
            # first: a long "Opened ..." message is elided at its end
            note = _sentence(dc.NO_FACES_MESSAGE)
            message = f"{note}. {message}" if message else note
            timeout_ms = max(timeout_ms, 15000)
        self._announce(Rendering(state.precision))
        adopted = self._adopted
        try:
            if (state.precision == "exact" or state.edge_count() > SLOW_EDGES
                    or (state.squares and state.face_count() > SLOW_FACES)):
                d, shown, render_s = self.runner(state.render,
                                                 f"Rendering in {state.precision}…")
            else:                       # quick: no thread, no nested event loop
                d, shown, render_s = state.render()
        except (dc.Cancelled, Busy) as e:
            self._announce(Note(_stopped("Drawing", e), 5000))
            return False
        except ValueError as e:
            if refused is None:
                self._announce(Refusal("Cannot draw this", str(e), f"Not drawn: {e}",
                                       10000, render_failed=True))
            else:
                self._announce(Refusal(None, str(e), f"{refused}: {e}", 15000,
                                       render_failed=True))
            return False
        if self._adopted != adopted:
            # a quicker command was adopted while this render ran: it is the user's
            # latest word, and this older state must not undo it
            self._announce(Note("A later change came first: this one was not shown", 5000))
            return False
        self.state = state
        self._adopted += 1
        self.picture = _picture(state, d, shown, render_s, message, timeout_ms)
        self._announce(self.picture)
        return True

    @staticmethod
    def _placement_message(state: ViewState, what: str) -> tuple[str, int]:
        if state.place_error:
            return (f"{what}: shown in file coordinates, it could not be moved in front "
                    f"of the eye: {state.place_error}", 20000)
        if state.placed_by == "auto":
            return (f"{what}: moved by {format_offset(state.offset)} to be in front of "
                    "the eye (the file is unchanged)", 15000)
        return what, 5000


def _picture(state: ViewState, d: dc.Drawing, shown: list, render_s: float,
             message: str = "", timeout_ms: int = 0) -> Picture:
    moved = state.is_moved()
    entries = state.entries()
    notes = tuple(n for e in entries for n in e.notes)
    return Picture(d, tuple(shown), tuple(e.model if moved else None for e in entries),
                   tuple(e.name for e in entries), state, render_s, message, timeout_ms,
                   notes)


def _sentence(text: str) -> str:
    """The core's message as the status bar says it: "The graph-paper method needs..."."""
    return text[:1].upper() + text[1:]


def _stopped(what: str, e: BaseException) -> str:
    """The status bar's word for a job that did not finish: nothing changed."""
    if isinstance(e, Busy):
        return f"{what} not started: still busy with the last one; nothing changed"
    return f"{what} cancelled: nothing changed"


def _checked_precision(precision: str) -> str:
    if precision not in dc.PRECISIONS:
        raise ValueError(f"precision must be one of {', '.join(dc.PRECISIONS)}, "
                         f"got {precision!r}")
    return precision
