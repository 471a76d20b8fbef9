"""The command line: durer (or python main.py) [MODEL] [--plane P] [--rotate N]
[--precision P] [--snapshot FILE [--room]] [--export-json FILE].

Exit status 0 on success; 2 for a bad model file, a missing or unreadable file, an
unwritable output or bad arguments, each with one line on stderr and no traceback.
Qt is imported only when a window or a snapshot is needed: --export-json is the
core alone and never creates a QApplication.
"""

from __future__ import annotations

import argparse
import json
import os
import sys

import durer_core as dc

from .controller import NO_FACES, STYLES, Controller
from .formats import PICTURE_SUFFIXES, suffix_list
from .messages import describe_file_error
from .viewstate import DEFAULT_STEP, LOAD_ERRORS, Entry, ViewState, drawing_to_json

PROG = "durer"
HEADLESS_FILE = "durer.png"
#: --rotate refuses more steps than this (a million steps of 0.05 rad are about 8 000
#: turns: more is a typo, not an experiment).
MAX_ROTATE = 1_000_000         # exactly as many clicks: about 4 s at most


class UsageError(Exception):
    """Bad arguments; main() turns it into exit status 2."""


class Failure(Exception):
    """A file that cannot be read or written; main() turns it into exit status 2."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):          # argparse would print the usage and exit
        raise UsageError(message)


def invoked_as() -> str:
    """How the user started the program, for --help and the hint after a usage error:
    "durer" (the command pip installs) or "python main.py"."""
    name = os.path.basename(sys.argv[0] if sys.argv else "")
    return "python main.py" if not name or name.endswith(".py") or name == "-c" else name


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog=invoked_as(),
                description="The Dürer renderer's test bed (CGPP 3e, chapter 3). With no "
                            "MODEL it shows the book's cube.")
    p.add_argument("model", nargs="?", metavar="MODEL",
                   help="a model file (.durer, .txt, .obj, .off, .ply)")
    # None, not "xy": the window then keeps the plane the user left it in
    p.add_argument("--plane", choices=dc.PLANES, default=None,
                   help="the plane --rotate and the Rotate buttons turn in (default xy)")
    p.add_argument("--rotate", type=int, default=0, metavar="N",
                   help=f"apply N steps of {DEFAULT_STEP} rad (negative turns back), "
                        "exactly as N clicks of Rotate would")
    p.add_argument("--precision", choices=dc.PRECISIONS, default="float64",
                   help="the renderer's arithmetic (default float64)")
    p.add_argument("--cull-back-faces", action="store_true",
                   help="draw only the faces that face the eye (Exercise 3.3)")
    p.add_argument("--feature-edges", action="store_true",
                   help="hide the edges between two faces whose normals are within the "
                        "feature angle")
    p.add_argument("--feature-angle", type=float, default=None, metavar="DEG",
                   help="the feature angle: the largest angle in degrees between two faces' "
                        "normals (0 flat, 90 a cube's edge, 180 folded back; planes' angle "
                        "where the faces are wound inconsistently) at which their edge is "
                        "hidden, 0 <= DEG <= 180 (default 1); implies --feature-edges")
    p.add_argument("--add", action="append", default=[], metavar="MODEL",
                   help="add another model file to the scene (repeatable), moved like the "
                        "first so that the files' relative positions hold")
    p.add_argument("--halo", action="store_true",
                   help="haloed lines: nearer segments hide the farther ones they cross "
                        "(Exercise 3.4)")
    p.add_argument("--style", choices=STYLES, default="auto",
                   help="how dots and segments are drawn: the book's look, the light one "
                        "of big models, or auto (by size; the default)")
    p.add_argument("--squares", type=int, default=None, metavar="N",
                   help="Dürer's second method: fill N x N squares of the picture, each as "
                        "bright as what the string through its centre touches (needs "
                        "faces); with --snapshot, --export-json or in the window")
    p.add_argument("--light", default=None, metavar="X,Y,Z",
                   help="the graph-paper method's lamp: the direction toward it in the "
                        "eye's coordinates (default 0.3,0.6,-1: above and behind the eye)")
    p.add_argument("--hide", action="append", default=[], choices=("dots", "segments"),
                   help="leave the dots or the segments out of the picture (View ▸ Show "
                        "dots / Show segments; repeatable), e.g. to see the squares alone")
    p.add_argument("--room", action="store_true",
                   help="with --snapshot: show the room beside the picture (the apparatus "
                        "seen from outside, from the default observer)")
    out = p.add_mutually_exclusive_group()
    out.add_argument("--snapshot", metavar="FILE",
                     help="render the window (1200x900 px, fitted) offscreen to FILE "
                          "(.png, .svg or .pdf) and exit")
    out.add_argument("--export-json", metavar="FILE",
                     help="write the drawing as JSON to FILE ('-' for stdout) and exit; "
                          "no window")
    return p


def parse_args(argv) -> argparse.Namespace:
    args = build_parser().parse_args(argv)
    if args.snapshot is not None:
        suffix = os.path.splitext(args.snapshot)[1].lower()
        if suffix not in PICTURE_SUFFIXES:
            raise UsageError(f"--snapshot {args.snapshot}: the file must end in "
                             f"{suffix_list()}")
    if args.squares is not None and not 1 <= args.squares <= dc.MAX_SQUARES:
        raise UsageError(f"--squares {args.squares}: the number of squares along a side must "
                         f"be from 1 to {dc.MAX_SQUARES}")
    if args.light is not None:
        try:
            light = tuple(float(c) for c in args.light.split(","))
            if len(light) != 3:
                raise ValueError(f"three numbers X,Y,Z, got {len(light)}")
            dc.lamp_direction(light)                     # the core's check
        except ValueError as e:
            raise UsageError(f"--light {args.light}: {e}") from None
        args.light = light
    if args.room and args.snapshot is None:
        # the window has View > Show the room; on the command line it only says how
        # the snapshot looks
        raise UsageError("--room needs --snapshot FILE (in the window: View ▸ Show the room)")
    if args.feature_angle is not None:
        try:
            dc.feature_edge_indices(dc.cube(), args.feature_angle)   # the core's check
        except ValueError as e:
            raise UsageError(f"--feature-angle {args.feature_angle:g}: {e}") from None
    if abs(args.rotate) > MAX_ROTATE:
        raise UsageError(f"--rotate {args.rotate}: at most {MAX_ROTATE:,} steps either way")
    return args


def build_controller(args, keep_file_coordinates: bool = False) -> Controller:
    """What the window would start with: the model (or the cube), placed, turned by
    --rotate in --plane (as that many clicks), in --precision, rendered once.  A model
    the core cannot draw fails here, before any window."""
    who = args.model or "cube"
    angle = args.feature_angle
    state = ViewState(precision=args.precision, cull=args.cull_back_faces,
                      features=args.feature_edges or angle is not None,
                      feature_angle=1.0 if angle is None else angle)
    if args.model:
        try:
            state.loaded, notes = dc.load_model_with_notes(args.model)
        except LOAD_ERRORS as e:
            raise Failure(describe_file_error(args.model, e)) from None
        state.path, state.notes = os.path.abspath(args.model), tuple(notes)
        for note in notes:
            print(f"{PROG}: note: {note}", file=sys.stderr)
    added = []
    for path in args.add:
        try:
            model, notes = dc.load_model_with_notes(path)
        except LOAD_ERRORS as e:
            raise Failure(describe_file_error(path, e)) from None
        added.append(Entry(model, os.path.abspath(path), tuple(notes)))
        for note in notes:
            print(f"{PROG}: note: {note}", file=sys.stderr)
    state.added = tuple(added)
    if args.squares is not None:
        if not state.has_faces():
            raise Failure(f"{state.name}: --squares: {dc.NO_FACES_MESSAGE}")
        state.squares, state.squares_n = True, args.squares
    if args.light is not None:
        state.light = args.light
    if state.cull and not state.has_faces():
        print(f"{PROG}: note: {state.name}: {NO_FACES}", file=sys.stderr)
    state.place(keep_file_coordinates)
    if state.place_error:
        print(f"{PROG}: note: {state.name} is drawn in its file's coordinates: "
              f"{state.place_error}", file=sys.stderr)
    if args.rotate:
        state.rotation.step(args.plane or "xy", DEFAULT_STEP, args.rotate)
        center = state.center()
        for entry in state.entries():
            try:
                state.shown(entry.model, center)
            except ValueError as e:  # the core refuses to carry a vertex past 1e300
                name = entry.path or entry.name
                raise Failure(f"{name}: --rotate {args.rotate}: cannot rotate it that far: "
                              f"{e}") from None
    try:
        c = Controller.from_state(state, keep_file_coordinates=keep_file_coordinates,
                                  plane=args.plane or "xy")
    except ValueError as e:
        raise Failure(f"{who}: cannot draw it: {e}") from None
    c.set_style(args.style)
    if args.halo:
        c.set_option("halo", True)
    for name in args.hide:
        c.set_option(name, False)
    return c


def write_json(controller: Controller, path: str) -> None:
    s = controller.state
    doc = drawing_to_json(s.names, s.view, controller.drawing, controller.picture.squares)
    text = json.dumps(doc, indent=1, allow_nan=False) + "\n"
    if path == "-":
        sys.stdout.write(text)
        return
    try:
        with dc.replacing(path, ".json") as tmp:
            with open(tmp, "w", encoding="utf-8") as f:
                f.write(text)
    except OSError as e:
        raise Failure(f"{path}: cannot write: {e.strerror or e}") from None


# -- displays ---------------------------------------------------------------------------
def headless_reason(env=None, platform: str | None = None) -> str | None:
    """Why no window can be shown, or None when one probably can.  (Qt aborts the
    process when it cannot open its display, so this is decided before Qt starts.)"""
    env = os.environ if env is None else env
    platform = sys.platform if platform is None else platform
    qpa = env.get("QT_QPA_PLATFORM", "").strip().lower()
    first = qpa.split(";")[0].split(":")[0]
    if first in ("offscreen", "minimal"):
        return f"QT_QPA_PLATFORM is {first}"
    x11 = bool(env.get("DISPLAY"))
    wayland = bool(env.get("WAYLAND_DISPLAY"))
    if first == "xcb" and not x11:
        return "QT_QPA_PLATFORM is xcb but DISPLAY is not set"
    if first == "wayland" and not wayland:
        return "QT_QPA_PLATFORM is wayland but WAYLAND_DISPLAY is not set"
    if first:
        return None                 # vnc, eglfs, linuxfb...: the user knows best
    if platform.startswith(("linux", "freebsd", "openbsd", "netbsd")) and not (x11 or wayland):
        return "neither DISPLAY nor WAYLAND_DISPLAY is set"
    return None


def _prepare_platform(offscreen: bool) -> None:
    if offscreen:
        os.environ["QT_QPA_PLATFORM"] = "offscreen"
    elif os.environ.get("QT_QPA_PLATFORM", "").strip():
        # The user named a platform.  If its plugin cannot be loaded (xcb without
        # its libraries) or cannot open its display, Qt would abort; with offscreen
        # after it in the list Qt falls back instead, and we notice (see run()).
        qpa = os.environ["QT_QPA_PLATFORM"].strip().rstrip(";")
        names = [part.split(":")[0].strip().lower() for part in qpa.split(";")]
        if "offscreen" not in names and "minimal" not in names:
            os.environ["QT_QPA_PLATFORM"] = qpa + ";offscreen"
    elif sys.platform.startswith("linux"):
        # A display that is set but cannot be opened would abort inside Qt; with a
        # fallback list Qt starts offscreen instead, and we notice (see run()).
        first = "wayland;xcb" if os.environ.get("WAYLAND_DISPLAY") else "xcb"
        os.environ["QT_QPA_PLATFORM"] = first + ";offscreen"


def _qt_app():
    """The QApplication, named for the settings, with the last-resort excepthook in
    place: an exception raised inside Qt (a paint event, a slot) is one line on stderr,
    never a traceback, on the headless and --snapshot paths as in the window."""
    from PySide6.QtWidgets import QApplication

    from . import settings as prefs
    from .excepthook import install_excepthook
    install_excepthook()
    app = QApplication.instance() or QApplication(sys.argv[:1])
    app.setOrganizationName(prefs.ORGANIZATION)
    app.setApplicationName(prefs.APPLICATION)
    return app


def _snapshot(controller: Controller, path: str, room: bool = False) -> None:
    from .snapshot import snapshot
    from .window import MainWindow
    window = MainWindow(controller, persist=False)
    if room:
        window.set_room_shown(True)
    try:
        snapshot(window, path)
    except OSError as e:
        raise Failure(f"{path}: cannot write: {e.strerror or e}") from None
    finally:
        window.close()
        window.deleteLater()


def run(args) -> int:
    if args.export_json is not None:
        write_json(build_controller(args), args.export_json)
        return 0
    if args.snapshot is not None:
        controller = build_controller(args)
        _prepare_platform(offscreen=True)
        _qt_app()
        _snapshot(controller, args.snapshot, room=args.room)
        return 0

    reason = headless_reason()
    if reason is None:
        _prepare_platform(offscreen=False)
        app = _qt_app()
        if app.platformName() in ("offscreen", "minimal"):
            wanted = os.environ.get("QT_QPA_PLATFORM", "").split(";")[0]
            reason = (f"the Qt platform {wanted} could not be started (its plugin or "
                      "its display is missing)" if wanted and wanted != "offscreen"
                      else "no display could be opened")
    else:
        _prepare_platform(offscreen=True)
        app = _qt_app()
    if reason is not None:
        controller = build_controller(args)
        _snapshot(controller, HEADLESS_FILE)
        print(f"{PROG}: no window: {reason}; wrote a snapshot of "
              f"{controller.state.name} to {os.path.abspath(HEADLESS_FILE)}",
              file=sys.stderr)
        return 0

    window = open_window(args)
    window.show()
    return app.exec()


def open_window(args):
    """The interactive window for `args` (a QApplication must exist): the user's
    preferences apply, the model joins the recent files, and an exception nobody
    caught becomes a message box."""
    from . import settings as prefs
    from .window import MainWindow, install_excepthook
    controller = build_controller(
        args, keep_file_coordinates=prefs.keep_file_coordinates())
    install_excepthook()
    window = MainWindow(controller)          # the remembered plane, step and toggles...
    if args.plane:
        window.set_plane(args.plane)         # ...but a --plane given now wins
    c = window.controller                    # and so do the face options given now
    if args.feature_angle is not None:
        c.set_feature_angle(args.feature_angle)
    if args.feature_edges or args.feature_angle is not None:
        c.set_option("features", True)
    if args.cull_back_faces:
        c.set_option("cull", True)
    if args.halo:
        c.set_option("halo", True)
    if args.squares is not None:         # the remembered number of squares gives way
        c.set_squares_n(args.squares)
    for name in args.hide:
        c.set_option(name, False)
    path = controller.state.path
    if path:
        prefs.add_recent_file(path)
        prefs.set_last_folder(path)
        window.rebuild_recent_menu()
    return window


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        return run(parse_args(argv))
    except UsageError as e:
        print(f"{PROG}: {e} (see {invoked_as()} --help)", file=sys.stderr)
    except Failure as e:
        print(f"{PROG}: {e}", file=sys.stderr)
    except SystemExit as e:            # --help
        return e.code if isinstance(e.code, int) else 0
    except Exception as e:             # noqa: BLE001 - a bug; still no traceback
        print(f"{PROG}: internal error: {type(e).__name__}: {e}", file=sys.stderr)
        if os.environ.get("DURER_DEBUG"):
            raise
        return 1
    return 2
