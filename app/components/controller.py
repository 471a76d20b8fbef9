"""The controller: everything the window shows, and every command that changes it.
No Qt here (--export-json runs this without loading Qt, and the tests drive it with
no window).

It owns the ViewState (loaded model, file, placement, rotation, view), the user's
Choices (every display option and its numbers, app/components/options.py), the caches of the
renders (app/components/rendering.py), the Rotate plane and step and the Picture on screen.  A
command works on a copy of the state (or new Choices), renders it, and adopts it only
if the core accepts it; then it announces, to every subscribed callback, one of:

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
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import Callable

import durer_core as dc

from . import options as opts
from . import rendering
from .messages import describe_file_error, format_offset
from .options import STYLES, Choices
from .rendering import PoseError, render
from .viewstate import DEFAULT_STEP, LOAD_ERRORS, MAX_STEP, MIN_STEP, Entry, Pose, ViewState

#: A render that asks more work than this (rendering.work: its edges, and what the
#: room, halos, hidden lines and the graph-paper method add), or any in exact
#: precision, goes through the runner (the window's runs it on a worker thread, with
#: a progress bar after 0.3 s); so does one with the room shown past
#: rendering.ROOM_EDGES (its reduced copy).
SLOW_EDGES = 200_000


class Busy(RuntimeError):
    """The runner is still busy with another job (a key pressed during a load)."""


def run_here(job, title: str = ""):
    """The runner without a window: the job, in place, with no progress to show."""
    return job(None)


#: The graph-paper method casts rays for every face: past this many faces, on the
#: runner (a worker with a progress dialog).
SLOW_FACES = 100_000
#: What culling says of a model without faces (status bar; stderr on the CLI).
NO_FACES = "this model has no faces: culling changes nothing"


@dataclass(frozen=True)
class Rendering:
    precision: str


@dataclass(frozen=True)
class Picture:
    """drawing  : the dc.Drawing to draw, the scene's models' drawings composited (its
                 dot_sources and segment_sources index `models`); with hidden lines
                 dashed or removed, the visible pieces (`hidden` has the others)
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
    choices: Choices = Choices()
    squares: dc.Squares | None = None
    halo: dc.Halo | None = None
    room: rendering.RoomPicture | None = None
    hidden: rendering.HiddenLines | None = None   # hidden lines dashed or removed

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
    render_failed: the core refused to draw (Play stops on it)
    pose         : what it refused is a pose past the coordinate limit"""
    title: str | None
    text: str
    status: str
    timeout_ms: int
    render_failed: bool = False
    pose: bool = False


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
    (None: no file).  It is placed as Open would place it, and drawn with `choices`
    (default: every option's default; `precision` overrides theirs).  Raises the
    core's ValueError when it cannot be drawn."""

    def __init__(self, model: dc.Model | None = None, path: str | None = None, *,
                 keep_file_coordinates: bool = False, precision: str | None = None,
                 choices: Choices | None = None, plane: str = "xy"):
        choices = Choices() if choices is None else choices
        if precision is not None:
            choices = replace(choices, precision=_checked_precision(precision))
        _checked_precision(choices.precision)
        state = ViewState(loaded=dc.cube() if model is None else model,
                          path=None if path is None else os.path.abspath(path))
        state.place(keep_file_coordinates)
        self._listeners: list[Callable[[Event], None]] = []
        self.keep_file_coordinates = bool(keep_file_coordinates)
        self.plane = "xy"
        self.set_plane(plane)
        self.step = DEFAULT_STEP
        #: runner(job, title) -> job(progress)'s result (or its exception, raised);
        #: the window installs one that keeps itself alive meanwhile (app/worker.py)
        self.runner = run_here
        self._adopted = 0              # how many states have been adopted, to spot a race
        self._batch: list | None = None
        #: the window's last line of defence: an exception other than ValueError from
        #: the core during a command becomes a refusal (the picture is unchanged)
        #: instead of reaching the last-resort hook; off, it propagates (the command
        #: line reports it as an internal error, exit 1)
        self.last_resort = False
        r = render(state, choices)
        self.state, self.choices, self.caches = state, choices, r.caches
        self.picture = _picture(state, choices, r)

    # -- listening ------------------------------------------------------------------
    def subscribe(self, listener: Callable[[Event], None]) -> None:
        self._listeners.append(listener)

    def unsubscribe(self, listener: Callable[[Event], None]) -> None:
        self._listeners.remove(listener)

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
        read = self._read(path, "Opening", "open")      # said with the path as given
        return read is not None and self.show_model(read[0], os.path.abspath(path), read[1])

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
        except Exception as e:              # noqa: BLE001 - a bug; see last_resort
            if not self.last_resort:
                raise
            text = f"reading it failed: {_failure(e)}; nothing changed"
            self._announce(Refusal(f"Cannot {action} model", f"{path}: {text}",
                                   f"Could not {action} {os.path.basename(path)}", 10000))
        return None

    def show_model(self, model: dc.Model, path: str | None = None, notes=()) -> bool:
        """Show `model` exactly as if it had been opened from `path` (None: no file),
        with the dc.FileNotes that reading it gave."""
        # the view stays as the user set it, and so do the Choices (not the state's)
        state = ViewState(loaded=model, path=None if path is None else os.path.abspath(path),
                          view=self.state.view, notes=tuple(notes))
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
        read = self._read(path, "Adding", "add")
        return read is not None and self.add_model(read[0], os.path.abspath(path), read[1])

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
            except Exception as err:        # noqa: BLE001 - a bug; see last_resort
                if not self.last_resort:
                    raise
                self._announce(Refusal("Cannot reload model",
                                       f"{path}: reading it failed: {_failure(err)}; "
                                       "nothing changed", "Reload failed: nothing changed",
                                       10000))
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
        return self.set_option("precision", _checked_precision(precision))

    @property
    def options(self) -> dict:
        """Every display option of the table (app/components/options.py) as it stands, a copy:
        set them with set_option."""
        return {o.key: getattr(self.choices, o.key) for o in opts.OPTIONS}

    @property
    def style(self) -> str:
        return self.choices.style

    def set_option(self, name: str, value) -> bool:
        """A display option of the table (app/components/options.py): a toggle (True/False) or a
        choice (one of its values).  One that only the paint shows changes the
        Choices and announces Changed("options"); one that changes the render (its
        row's `renders`) is drawn and adopted only if the core accepts it.  False when
        refused; ValueError for a name or value the table does not have."""
        row = opts.BY_KEY.get(name)
        if row is None:
            raise ValueError(f"option must be one of {', '.join(opts.BY_KEY)}, got {name!r}")
        value = row.check(bool(value) if not row.is_choice else value)
        if getattr(self.choices, name) == value:
            return True
        choices = replace(self.choices, **{name: value})
        if not row.renders:
            self.choices = choices
            self._announce(Changed("options"))
            return True
        state = self.state.copy()
        message = ""
        if name == "cull" and value and not state.has_faces():
            message = NO_FACES
        if name == "squares" and value and not state.has_faces():
            # there is nothing for a string to touch: say so and leave it off
            self._announce(Refusal(None, dc.NO_FACES_MESSAGE, _sentence(dc.NO_FACES_MESSAGE),
                                   10000))
            self._announce(Changed("options"))
            return False
        ok = self._adopt(state, message, 10000 if message else 0, choices=choices)
        if ok or not row.is_choice:
            self._announce(Changed("options"))       # a refusal puts the tick back
        return ok

    def set_choices(self, choices: Choices) -> bool:
        """Every choice at once (the preferences at a start): one render, adopted only
        if the core accepts it.  False when refused."""
        if choices == self.choices:
            return True
        if choices.squares and not self.state.has_faces():
            choices = replace(choices, squares=False)
        ok = self._adopt(self.state.copy(), choices=choices)
        self._announce(Changed("options"))
        return ok

    def _set_number(self, key: str, value, what: str, message: str) -> bool:
        """A Setting of the table (feature angle, squares, lamp), checked by the core's
        rule; `message` is said when the option it goes with is on."""
        row = opts.SETTING_BY_KEY[key]
        try:
            value = row.check(value)
        except (TypeError, ValueError) as e:
            self._announce(Refusal(None, str(e), f"{what} not changed: {e}", 10000))
            return False
        if value == getattr(self.choices, key):
            return True
        shown = row.implies is None or getattr(self.choices, row.implies)
        if not self._adopt(self.state.copy(), message.format(value) if shown else "", 5000,
                           choices=replace(self.choices, **{key: value})):
            return False
        self._announce(Changed("options"))
        return True

    @property
    def squares_n(self) -> int:
        return self.choices.squares_n

    def set_squares_n(self, n) -> bool:
        """How many squares along a side the graph-paper method fills (1 to
        dc.MAX_SQUARES, dc.validate_square_count; the window's dialog offers
        SQUARES_RANGE; the default makes 1 mm squares on the book's 100 mm picture).
        False, with the reason, when refused."""
        return self._set_number("squares_n", n, "Squares", "{0} × {0} squares")

    def set_light(self, light) -> bool:
        """The graph-paper method's lamp, (x, y, z) toward it in the eye's coordinates
        (finite, not zero: dc.validate_light).  False when refused."""
        return self._set_number("light", light, "Lamp", "")

    @property
    def feature_angle(self) -> float:
        return self.choices.feature_angle

    def set_feature_angle(self, degrees: float) -> bool:
        """Feature edges only hides an edge whose two faces' normals are at most
        `degrees` apart (0 <= degrees <= 180, dc.validate_feature_angle, the core's
        rule); refused (False) otherwise."""
        return self._set_number("feature_angle", degrees, "Feature angle",
                                "Feature angle {0:g}°")

    def set_room_observer(self, observer) -> None:
        """Where the room is seen from after a drag or the wheel (a dc.Observer): the
        next renders keep it while the same models are shown in the same view.  No
        render: the room view draws its own picture from there."""
        if self.caches.observer:
            models, view, _ = self.caches.observer
            self.caches = replace(self.caches, observer=(models, view, observer))

    def set_style(self, name: str) -> None:
        """How the canvas draws the same Drawing (STYLES)."""
        if name not in STYLES:
            raise ValueError(f"style must be one of {', '.join(STYLES)}, got {name!r}")
        self.set_option("style", name)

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
            state.rotation = state.rotation.step(self.plane, self.step, n)
        return self._adopt(state, refused="Cannot rotate further")

    def reset(self) -> bool:
        """Back to the loaded pose (placement stays)."""
        state = self.state.copy()
        state.rotation = Pose()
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
        state.move(axis, step if sign >= 0 else -step)
        return self._adopt(state, f"Moved {'+' if sign >= 0 else '−'}{step:.4g} in "
                                  f"{self.AXES[axis]}: {format_offset(state.moved)} in all",
                           3000, refused="Cannot move further")

    def reset_position(self) -> bool:
        """View > Reset position: undo the arrow keys' moves (placement and rotation stay)."""
        if not self.state.moved.any():
            return True
        state = self.state.copy()
        state.unmove()
        return self._adopt(state, "Position reset: the moves are undone", 3000)

    # -- adopting -------------------------------------------------------------------------
    @contextmanager
    def batch(self):
        """Commands inside change the state and the choices without drawing them;
        leaving draws everything once, adopted only if the core accepts it (refused:
        all of it goes back as it was, said as the last command would say it).  The
        command line's way: its flags are the window's commands, with one render.  An
        exception inside drops the changes."""
        before = (self.state, self.choices, self.keep_file_coordinates)
        self._batch = []
        try:
            yield self
        except BaseException:
            self._batch = None
            self.state, self.choices, self.keep_file_coordinates = before
            raise
        pending, self._batch = self._batch, None
        if not pending:
            return
        state, choices = self.state, self.choices
        self.state, self.choices = before[:2]
        message, timeout_ms, refused = pending[-1]
        self._adopt(state, message, timeout_ms, refused, choices=choices)

    def _adopt(self, state: ViewState, message: str = "", timeout_ms: int = 0,
               refused: str | None = None, choices: Choices | None = None) -> bool:
        """Render `state` with `choices` (default: the ones in use); adopt and announce
        both if the core accepts them.  A refusal goes to a message box, or, with
        `refused` ("Cannot rotate further"), to the status bar only."""
        choices = self.choices if choices is None else choices
        if self._batch is not None:
            self.state, self.choices = state, choices
            self._batch.append((message, timeout_ms, refused))
            return True
        if choices.squares and not state.has_faces():
            # first: a long "Opened ..." message is elided at its end
            note = _sentence(dc.NO_FACES_MESSAGE)
            message = f"{note}. {message}" if message else note
            timeout_ms = max(timeout_ms, 15000)
        self._announce(Rendering(choices.precision))
        adopted = self._adopted
        caches = self.caches
        asked = self.choices            # paint-only options changed meanwhile are kept

        def release():
            # the old picture's halo plan cannot serve the new one: let it go while the
            # new one is made (issue 27; a refused render then makes it again, lazily)
            nonlocal caches
            caches = replace(caches, halo=())
            self.caches = replace(self.caches, halo=())
            self.picture = replace(self.picture, halo=None)

        def job(progress):
            return render(state, choices, caches, progress, release)
        try:
            if _slow(state, choices):
                r = self.runner(job, f"Rendering in {choices.precision}…")
            else:                       # quick: no thread, no nested event loop
                r = job(None)
        except (dc.Cancelled, Busy) as e:
            self._announce(Note(_stopped("Drawing", e), 5000))
            return False
        except ValueError as e:
            pose = isinstance(e, PoseError)
            if refused is None:
                self._announce(Refusal("Cannot draw this", str(e), f"Not drawn: {e}",
                                       10000, render_failed=True, pose=pose))
            else:
                self._announce(Refusal(None, str(e), f"{refused}: {e}", 15000,
                                       render_failed=True, pose=pose))
            return False
        except Exception as e:              # noqa: BLE001 - a bug; see last_resort
            if not self.last_resort:
                raise
            text = f"the renderer failed: {_failure(e)}; the picture is unchanged"
            self._announce(Refusal("Cannot draw this", text, f"Not drawn: {text}", 15000,
                                   render_failed=True))
            return False
        if self._adopted != adopted:
            # a quicker command was adopted while this render ran: it is the user's
            # latest word, and this older state must not undo it
            self._announce(Note("A later change came first: this one was not shown", 5000))
            return False
        choices = _painted_meanwhile(choices, asked, self.choices)
        self.state, self.choices, self.caches = state, choices, r.caches
        self._adopted += 1
        self.picture = _picture(state, choices, r, message, timeout_ms)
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


def _picture(state: ViewState, choices: Choices, r, message: str = "",
             timeout_ms: int = 0) -> Picture:
    moved = state.is_moved()
    entries = state.entries()
    notes = tuple(n for e in entries for n in e.notes)
    if r.room is not None and r.room.note:
        # "room: 15,000 of 1,001,112 edges": the room view draws a reduced copy
        message = f"{message} · {r.room.note}" if message else r.room.note
    return Picture(r.drawing, r.shown, tuple(e.model if moved else None for e in entries),
                   tuple(e.name for e in entries), state, r.render_s, message, timeout_ms,
                   notes, choices, r.squares, r.halo, r.room, r.hidden)


def _painted_meanwhile(rendered: Choices, asked: Choices, now: Choices) -> Choices:
    """The Choices to adopt with a render made with `rendered` (asked for when the
    controller's were `asked`): with the paint-only options (a row that does not
    render: Show dots, the style) the user changed while it ran on the worker (its
    progress dialog is not modal) as they are `now`."""
    changed = {o.key: getattr(now, o.key) for o in opts.OPTIONS
               if not o.renders and getattr(now, o.key) != getattr(asked, o.key)}
    return replace(rendered, **changed) if changed else rendered


def _slow(state: ViewState, choices: Choices) -> bool:
    """Whether a render of `state` with `choices` goes through the runner: by the work
    it asks (rendering.work against SLOW_EDGES), the graph-paper method past
    SLOW_FACES faces, a reduced room."""
    return (rendering.work(state, choices) > SLOW_EDGES
            or (choices.squares and state.face_count() > SLOW_FACES)
            or (choices.room and state.edge_count() > rendering.ROOM_EDGES))


def _failure(e: BaseException) -> str:
    """An unexpected exception in one line: "RecursionError: maximum recursion..."."""
    text = " ".join(str(e).split())
    return f"{type(e).__name__}: {text}" if text else type(e).__name__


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
