"""The command line: durer (or python main.py) [MODEL] [--plane P] [--rotate N]
[--precision P] [--window XMIN,XMAX,YMIN,YMAX] [--near N] [--far F] [--scale MM]
[--snapshot FILE [--room]] [--export-json FILE].

The display options' flags come from their rows (app/components/options.py); the window and
planes are read by the Window and planes dialog's rules (app/components/viewfields.py).  A value
may start with a minus sign without "=" (--window -1,1,-1,1).  Everything goes
through the controller, as the window's commands do: open, add, set_view, set_option, ...,
applied once in one batch (Controller.batch: one render); a refusal is one line on
stderr.  Exit status 0 on success; 2 for a bad model file, a missing or unreadable
file, an unwritable output or bad arguments, each with one line on stderr and no
traceback.  Qt is imported only when a window or a snapshot is needed: --export-json
is the core alone and never creates a QApplication.
"""

from __future__ import annotations

import argparse
import errno
import json
import os
import re
import sys
from dataclasses import replace
from typing import cast

import durer_core as dc

from .components import checkcli, viewfields
from .components import options as opts
from .components.controller import NO_FACES, Controller, Refusal
from .components.formats import PICTURE_SUFFIXES, suffix_list
from .components.viewstate import DEFAULT_STEP, drawing_to_json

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

    def parse_known_args(self, args=None, namespace=None):
        # "--window -1,1,-1,1": argparse alone would take the value for an option
        args = sys.argv[1:] if args is None else args
        return super().parse_known_args(join_signed_values(args, self), namespace)


def invoked_as() -> str:
    """How the user started the program, for --help and the hint after a usage error:
    "durer" (the command pip installs) or "python main.py"."""
    name = os.path.basename(sys.argv[0] if sys.argv else "")
    return "python main.py" if not name or name.endswith(".py") or name == "-c" else name


#: The rows (app/components/options.py) shown as `--hide KEY`: the toggles on by default.
HIDE = tuple(o.key for o in opts.OPTIONS if o.flag == "--hide")


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(prog=invoked_as(),
                description="The Dürer renderer's test bed (CGPP 3e, chapter 3). With no "
                            "MODEL it shows the book's cube.",
                epilog="In the window, the options given here win over your saved "
                       "preferences for this run and are not saved; --snapshot and "
                       "--export-json ignore the saved preferences.")
    p.add_argument("--version", action="version", version=f"{PROG} {dc.__version__}",
                   help="say the version and exit")
    p.add_argument("model", nargs="?", metavar="MODEL",
                   help="a model file (.durer, .txt, .obj, .off, .ply)")
    # None, not "xy": the window then keeps the plane the user left it in
    p.add_argument("--plane", choices=dc.PLANES, default=None,
                   help="the plane --rotate and the Rotate buttons turn in (default xy)")
    p.add_argument("--rotate", type=int, default=0, metavar="N",
                   help=f"apply N steps of {DEFAULT_STEP} rad (negative turns back), "
                        "exactly as N clicks of Rotate would")
    p.add_argument("--add", action="append", default=[], metavar="MODEL",
                   help="add another model file to the scene (repeatable), moved like the "
                        "first so that the files' relative positions hold")
    # the table's flags: None when not given (the saved preference or the default then)
    for row in opts.OPTIONS:
        if row.flag is None or row.flag == "--hide":
            continue
        if row.is_choice:
            p.add_argument(row.flag, choices=row.values, default=None, help=row.help)
        else:
            p.add_argument(row.flag, action="store_true", default=None, help=row.help)
    labels = " / ".join(opts.BY_KEY[k].label for k in HIDE)
    p.add_argument("--hide", action="append", default=[], choices=HIDE,
                   help=f"leave the {' or the '.join(HIDE)} out of the picture (View ▸ "
                        f"{labels}; repeatable), e.g. to see the squares alone")
    for setting in opts.SETTINGS:
        p.add_argument(_flag(setting), default=None, metavar=setting.metavar,
                       help=setting.help)
    for flag, metavar, text in VIEW_FLAGS:
        p.add_argument(flag, default=None, metavar=metavar, help=text)
    out = p.add_mutually_exclusive_group()
    out.add_argument("--snapshot", metavar="FILE",
                     help="render the window (1200x900 px, fitted) offscreen to FILE "
                          "(.png, .svg or .pdf) and exit")
    out.add_argument("--export-json", metavar="FILE",
                     help="write the drawing as JSON to FILE ('-' for stdout) and exit; "
                          "no window")
    checkcli.add_arguments(p)          # --check, --tolerance, --json
    p.add_argument("--compare", metavar="MODULE_OR_FILE:FUNCTION", default=None,
                   help="draw your own renderer's segments over the picture, coloured by "
                        "their distance from the exact answer (File ▸ Compare with a "
                        "renderer…): FUNCTION(vertices, edges, view) as --check takes it; "
                        "in the window or a --snapshot. Loading it runs its code")
    return p


#: View ▸ Window and planes… on the command line: (flag, metavar, help).  Read by the
#: dialog's rules (app/components/viewfields.py) and checked by the core's dc.View as a whole.
VIEW_FLAGS = (
    ("--window", "XMIN,XMAX,YMIN,YMAX",
     "the window in the picture plane z = 1: four numbers, comma-separated, making a "
     "square (default -0.5,0.5,-0.5,0.5; View ▸ Window and planes…); the models are "
     "placed for the default window and stay where they are, as after the dialog"),
    ("--near", "N", "the near plane: nothing nearer than z = N is drawn (N > 0; "
     "default 0.001)"),
    ("--far", "F", "the far plane: nothing farther than z = F is drawn (F > near; "
     "default none: no far plane)"),
    ("--scale", "MM", "the picture square's side in mm (> 0; default 100)"),
)

#: A value that starts like a negative number ("-1,1,-1,1", "-.5", "-0.3,0.6,-1"):
#: argparse would take it for an option.
_SIGNED = re.compile(r"-\.?[0-9]")


def _dest(flag: str) -> str:
    return flag.lstrip("-").replace("-", "_")


def join_signed_values(argv, parser: argparse.ArgumentParser) -> list:
    """`argv` with each value that starts with a minus sign and a digit joined to the
    option before it when that option takes a value ("--window", "-1,1,-1,1" becomes
    "--window=-1,1,-1,1"), so argparse does not take it for an option; so is one after
    an abbreviation argparse accepts ("--win").  Nothing after "--" changes."""
    options = {o for a in parser._actions for o in a.option_strings}
    takes_value = {o for a in parser._actions if a.nargs is None for o in a.option_strings}

    def needs_value(arg: str) -> bool:
        if arg in options:
            return arg in takes_value
        named = [o for o in options if o.startswith(arg)] if arg.startswith("--") else []
        return len(named) == 1 and named[0] in takes_value

    out: list[str] = []
    rest = list(argv)
    while rest:
        arg = rest.pop(0)
        if arg == "--":
            return out + [arg] + rest
        if rest and _SIGNED.match(rest[0]) and needs_value(arg):
            arg = f"{arg}={rest.pop(0)}"
        out.append(arg)
    return out


def view_values(args) -> dict:
    """{field: value} of dc.View that --window, --near, --far and --scale give, each
    read by the dialog's rules and the whole checked by dc.View against the default
    view; UsageError with the flags and the message otherwise."""
    values, said = {}, []
    for flag, _metavar, _help in VIEW_FLAGS:
        text = getattr(args, _dest(flag))
        if text is None:
            continue
        said.append(f"{flag} {text}")
        try:
            if flag == "--window":
                values.update(viewfields.parse_window(text))
            else:
                values[_dest(flag)] = viewfields.parse_field(_dest(flag), text)
        except ValueError as e:
            raise UsageError(f"{flag} {text}: {e}") from None
    if values:
        try:
            viewfields.view_with(dc.View(), values)
        except ValueError as e:
            raise UsageError(f"{' '.join(said)}: {e}") from None
    return values


def _flag(setting: opts.Setting) -> str:
    """A setting's flag: every row of opts.SETTINGS has one (Setting types it
    Optional, with None for none)."""
    return cast(str, setting.flag)


def parse_args(argv) -> argparse.Namespace:
    """The arguments, each checked as the controller would (the table's rows, the
    core's dc.validate_*): a settings' value is replaced by what it means."""
    args = build_parser().parse_args(argv)
    if args.snapshot == "-":                  # a picture is no stream: PDF and PNG need a file
        raise UsageError("--snapshot -: a snapshot is written to a file, not to stdout; "
                         f"give a name ending in {suffix_list()}")
    if args.snapshot is not None:
        suffix = os.path.splitext(args.snapshot)[1].lower()
        if suffix not in PICTURE_SUFFIXES:
            raise UsageError(f"--snapshot {args.snapshot}: the file must end in "
                             f"{suffix_list()}")
    for setting in opts.SETTINGS:
        text = getattr(args, _dest(_flag(setting)))
        if text is not None:
            try:
                setattr(args, _dest(_flag(setting)), setting.parse(text))
            except ValueError as e:
                raise UsageError(f"{setting.flag} {text}: {e}") from None
    if args.room and args.snapshot is None:
        # the window has View > Show the room; on the command line it only says how
        # the snapshot looks
        raise UsageError("--room needs --snapshot FILE (in the window: View ▸ Show the room)")
    if abs(args.rotate) > MAX_ROTATE:
        raise UsageError(f"--rotate {args.rotate}: at most {MAX_ROTATE:,} steps either way")
    if args.compare is not None:
        _check_compare_args(args)
    args.view = view_values(args)          # {field: value}, checked by dc.View
    try:
        checkcli.validate(args)
    except ValueError as e:
        raise UsageError(str(e)) from None
    return args


def _check_compare_args(args) -> None:
    """--compare's spec, and that it goes with a window or a snapshot (UsageError)."""
    from .components.comparing import spec_error
    problem = spec_error(args.compare)
    if problem:
        raise UsageError(f"--compare {problem}")
    for flag, given in (("--check", args.check), ("--export-json", args.export_json)):
        if given is not None:
            raise UsageError(f"--compare draws in the window or a --snapshot: it does not "
                             f"go with {flag}")


def compared(args, controller: Controller):
    """(function, spec) of --compare, loaded and tried on the scene, or None; a renderer
    that cannot be loaded is a UsageError, one that raises or returns what cannot be
    drawn a Failure (exit 2 each, with the reason)."""
    if args.compare is None:
        return None
    from .components.comparing import load_renderer, run_renderer
    try:
        fn = load_renderer(args.compare)
    except ValueError as e:
        raise UsageError(f"--compare: {e}") from None
    answer = run_renderer(fn, args.compare, controller.picture)
    if answer.error:
        raise Failure(f"--compare: {answer.error}")
    return fn, args.compare


def given_options(args) -> dict:
    """{key: value} of the table's options and numbers the arguments set (a number's
    flag also turns its option on: --squares N is the graph-paper method)."""
    given = {}
    for setting in opts.SETTINGS:
        value = getattr(args, _dest(_flag(setting)))
        if value is not None:
            given[setting.key] = value
    for row in opts.OPTIONS:
        if row.flag == "--hide":
            if row.key in args.hide:
                given[row.key] = False
        elif row.flag is not None and getattr(args, _dest(row.flag)) is not None:
            given[row.key] = getattr(args, _dest(row.flag))
    for setting in opts.SETTINGS:
        if setting.key in given and setting.implies:
            given[setting.implies] = True
    return given


def build_controller(args, keep_file_coordinates: bool = False, choices=None,
                     plane: str = "xy", step: float = DEFAULT_STEP) -> Controller:
    """What the window would start with: `choices` (default: every option's default),
    then the arguments as the window's commands, applied once with one render: the
    model (or the cube) opened, --add's models added, the view's flags given to
    set_view as the dialog would (the models stay where they were placed), the
    options set, turned by --rotate in --plane (as that many clicks of DEFAULT_STEP).
    A file that cannot be read or a scene the core cannot draw fails here, before any
    window."""
    c = Controller(keep_file_coordinates=keep_file_coordinates, choices=choices,
                   plane=plane)
    c.set_step(step)
    refusals = []

    def listen(event) -> None:
        if isinstance(event, Refusal):
            refusals.append(event)
    c.subscribe(listen)
    try:
        _apply(c, args, step, refusals)
    finally:
        c.unsubscribe(listen)       # the window's controller lives on without it
    state = c.state
    for entry in state.entries():
        for note in entry.notes:
            print(f"{PROG}: note: {note}", file=sys.stderr)
    if c.choices.cull and not state.has_faces():
        print(f"{PROG}: note: {state.name}: {NO_FACES}", file=sys.stderr)
    if state.place_error:
        print(f"{PROG}: note: {state.name} is drawn in its file's coordinates: "
              f"{state.place_error}", file=sys.stderr)
    return c


def _apply(c: Controller, args, step: float, refusals: list) -> None:
    """The arguments as the window's commands, in one batch; a refusal (the last of
    `refusals`) is a Failure."""

    def check(ok: bool, say) -> None:
        if not ok:
            raise Failure(say(refusals[-1].text if refusals else "not done"))

    with c.batch():
        if args.model:
            check(c.open(args.model), str)
        for path in args.add:
            check(c.add(path), str)
        if getattr(args, "view", None):
            check(c.set_view(viewfields.view_with(c.state.view, args.view)), str)
        for key, value in given_options(args).items():
            if key in opts.BY_KEY:
                check(c.set_option(key, value),
                      lambda t, k=key: f"{c.state.name}: --{k}: {t}")
            else:
                check(getattr(c, f"set_{key}")(value), str)
        if args.plane:
            c.set_plane(args.plane)
        if args.rotate:
            c.set_step(DEFAULT_STEP)
            c.rotate(+1, args.rotate)
            c.set_step(step)
    if refusals and refusals[-1].render_failed:
        r, who = refusals[-1], args.model or "cube"
        if r.pose:
            raise Failure(f"{who}: --rotate {args.rotate}: cannot rotate it that far: "
                          f"{r.text}")
        raise Failure(f"{who}: cannot draw it: {r.text}")


def write_json(controller: Controller, path: str) -> None:
    s = controller.state
    hidden = controller.picture.hidden      # hidden lines dashed or removed, else None
    doc = drawing_to_json(s.names, s.view, controller.drawing, controller.picture.squares,
                          hidden=None if hidden is None else hidden.hidden)
    write_text(path, json.dumps(doc, indent=1, allow_nan=False) + "\n")


def write_text(path: str, text: str) -> None:
    """`text` to `path` as every output is written (dc.replacing), or to stdout for
    "-"; Failure (exit 2) that says why when it cannot be written."""
    if path == "-":
        sys.stdout.write(text)
        return
    try:
        with dc.replacing(path, ".json") as tmp:
            with open(tmp, "w", encoding="utf-8") as f:
                f.write(text)
    except OSError as e:
        raise Failure(cannot_write(path, e)) from None


# -- why an output cannot be written ------------------------------------------------------
#: File systems whose files are the kernel's own: nothing can be made in them.
KERNEL_FILE_SYSTEMS = {"proc": "the kernel's process information",
                       "sysfs": "the kernel's view of the devices"}


def cannot_write(path: str, e: OSError) -> str:
    """"PATH: cannot write it: WHY", WHY from the error the write raised and what is
    at the path and its folder.  An output is written to a new file in its folder and
    then put in its place (dc.replacing), so the system's word alone can mislead:
    "No such file or directory" for /proc/version, which exists."""
    said = e.strerror or str(e)
    folder = os.path.dirname(os.path.abspath(path))
    kernel = KERNEL_FILE_SYSTEMS.get(file_system_of(folder) or "")
    if os.path.isdir(path):
        why = "it is a folder"
    elif not os.path.isdir(folder):
        why = (f"{folder} is not a folder" if os.path.exists(folder)
               else f"the folder {folder} does not exist")
    elif kernel is not None:
        # the system's word here ("No such file or directory") is beside the point
        why = f"{folder} holds {kernel}, where no file can be made or replaced"
    elif e.errno == errno.EROFS:
        why = f"{folder} is on a read-only file system"
    elif e.errno in (errno.EACCES, errno.EPERM):
        why = (f"you may not change it ({said})" if os.path.exists(path)
               and not os.access(path, os.W_OK)
               else f"you may not make files in {folder} ({said})")
    elif e.errno == errno.ENOSPC and (os.path.isfile(path) or not os.path.exists(path)):
        why = f"there is no room left on the disk of {folder} ({said})"
    elif e.errno == errno.ENOENT and os.path.exists(path):
        why = (f"no new file can be made in {folder} ({said}), and the output is "
               "written to a new file there before it replaces the old one")
    else:
        why = said
    return f"{path}: cannot write it: {why}"


def file_system_of(folder: str) -> str | None:
    """The type of the file system `folder` is on ("ext4", "proc"), from the
    kernel's list of mounts; None where there is none (not Linux)."""
    try:
        with open("/proc/self/mountinfo", encoding="utf-8", errors="replace") as f:
            lines = f.read().splitlines()
    except OSError:
        return None
    where = os.path.realpath(folder)
    best, kind = "", None
    for line in lines:
        fields = line.split()
        if " - " not in line or len(fields) < 5:
            continue
        point = re.sub(r"\\([0-7]{3})", lambda m: chr(int(m.group(1), 8)), fields[4])
        inside = where == point or where.startswith(point.rstrip("/") + "/")
        if inside and len(point) >= len(best):
            best, kind = point, line.split(" - ", 1)[1].split()[0]
    return kind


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


def _snapshot(controller: Controller, path: str, room: bool = False,
              compare=None) -> None:
    from .snapshot import snapshot
    from .window import MainWindow
    window = MainWindow(controller, persist=False)
    if room:
        window.controller.set_option("room", True)
    if compare is not None:
        window.overlay.compare_with_function(*compare)
    window.overlay.settle()          # the exact answer, the compared one: on the picture
    try:
        snapshot(window, path)
    except OSError as e:
        raise Failure(cannot_write(path, e)) from None
    finally:
        window.close()
        window.deleteLater()


def run(args) -> int:
    if args.check is not None:         # exit 0, 1, 2 or 3: see app/components/checkcli.py
        return checkcli.run(args, PROG, UsageError, write_text)
    if args.export_json is not None:
        write_json(build_controller(args), args.export_json)
        return 0
    if args.snapshot is not None:
        controller = build_controller(args)
        compare = compared(args, controller)
        _prepare_platform(offscreen=True)
        _qt_app()
        _snapshot(controller, args.snapshot, room=args.room, compare=compare)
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
        _snapshot(controller, HEADLESS_FILE, compare=compared(args, controller))
        print(f"{PROG}: no window: {reason}; wrote a snapshot of "
              f"{controller.state.name} to {os.path.abspath(HEADLESS_FILE)}",
              file=sys.stderr)
        return 0

    window = open_window(args)
    window.show()
    return app.exec()


def open_window(args):
    """The interactive window for `args` (a QApplication must exist): the user's
    preferences, then the arguments (which win for this run and are not saved); the
    model joins the recent files, and an exception nobody caught becomes a message
    box."""
    from . import settings as prefs
    from .window import MainWindow, install_excepthook
    start = prefs.read_start()
    # the flags alone before the window; the saved choices are the window's to draw,
    # with its progress dialog and its message for a refusal: a preference (exact
    # precision, float32 for a vast model) must not keep the window away or stop it
    controller = build_controller(args, start.keep_file_coordinates, None,
                                  start.plane, start.step)
    saved = replace(start.choices, **{key: getattr(controller.choices, key)
                                      for key in given_options(args)})
    install_excepthook()
    compare = compared(args, controller)       # exit 2 for one that fails, before a window
    window = MainWindow(controller, restore=False, reset=start.reset, choices=saved)
    if compare is not None:
        window.overlay.compare_with_function(*compare)
    path = controller.state.path
    if path:
        prefs.add_recent_file(path)
        prefs.set_last_folder(path)
        window.rebuild_recent_menu()
    return window


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    from .components.memory import fix_mmap_threshold, no_huge_page_advice
    fix_mmap_threshold()       # before a big file is read (app/components/memory.py)
    no_huge_page_advice()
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
