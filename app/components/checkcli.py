"""durer --check MODULE_OR_FILE:FUNCTION [--tolerance MM] [--json FILE]: a renderer
someone wrote, put through dc.check_renderer's named cases, printed as a table and a
report card.

Exit status 0 when every case is within the tolerance, 1 when one fails, 2 for a usage
error (a module or function that cannot be found or loaded, with the reason), 3 for a
bug in the harness itself (one line on stderr, as other internal errors).  No Qt.
"""

from __future__ import annotations

import importlib
import importlib.util
import json
import math
import os
import sys

import durer_core as dc

CHECK_HELP = ("grade your own renderer: FUNCTION(vertices, edges, view) in a Python file "
              "(path/to/file.py:render) or an importable module (package.module:render), "
              "against the exact renderer on the extremes (behind the eye, crossing z = 0, "
              "1e200, ...), printed as a table and exit (0: every case passes, 1: one "
              "fails). Loading the file or module runs its code, as python would: name only "
              "code you trust")

#: exit statuses of --check (2, a usage error, is the command line's own)
PASSED, FAILED, HARNESS_BUG = 0, 1, 3


def add_arguments(parser) -> None:
    """--check, --tolerance and --json on the command line's parser."""
    parser.add_argument("--check", metavar="MODULE_OR_FILE:FUNCTION", help=CHECK_HELP)
    parser.add_argument("--tolerance", type=float, default=None, metavar="MM",
                        help="with --check: how far from the exact answer a drawing may be, "
                             "in mm (default 1e-9)")
    parser.add_argument("--json", metavar="FILE",
                        help="with --check: also write the report as JSON to FILE ('-' for "
                             "stdout)")


def validate(args) -> None:
    """ValueError with the message when --check's options are used wrongly."""
    check = getattr(args, "check", None)
    if check is None:
        for flag, value in (("--json", args.json), ("--tolerance", args.tolerance)):
            if value is not None:
                raise ValueError(f"{flag} needs --check MODULE_OR_FILE:FUNCTION")
        return
    for flag, given in (("MODEL", args.model), ("--snapshot", args.snapshot),
                        ("--export-json", args.export_json), ("--add", args.add)):
        if given:
            raise ValueError(f"--check runs its own cases: it takes no {flag}")
    module, sep, function = check.rpartition(":")
    if not sep or not module or not function:
        raise ValueError(f"--check {check}: give MODULE_OR_FILE:FUNCTION, e.g. "
                         "examples/listing_3_6.py:render")
    if args.tolerance is not None and not (math.isfinite(args.tolerance)
                                           and args.tolerance >= 0):
        raise ValueError(f"--tolerance {args.tolerance:g}: a number of mm, 0 or more")


def load(spec: str):
    """The function `spec` names (FILE.py:NAME or package.module:NAME), or ValueError
    saying why it cannot be had.  A file's own folder is put first on sys.path while it
    loads, as `python FILE.py` would, so that it can import what lies beside it."""
    where, _, name = spec.rpartition(":")
    if where.endswith(".py") or os.sep in where or "/" in where or os.path.isfile(where):
        module = _load_file(where)
    else:
        module = _load_module(where)
    try:
        fn = getattr(module, name)
    except AttributeError:
        raise ValueError(f"{where} has no {name!r}") from None
    if not callable(fn):
        raise ValueError(f"{where}:{name} is a {type(fn).__name__}, not a function")
    return fn


def _load_file(path: str):
    if not os.path.isfile(path):
        raise ValueError(f"{path}: no such file" if not os.path.exists(path)
                         else f"{path}: not a file")
    stem = os.path.splitext(os.path.basename(path))[0]
    spec = importlib.util.spec_from_file_location(f"durer_check_{stem}", path)
    if spec is None or spec.loader is None:
        raise ValueError(f"{path}: not a Python file")
    module = importlib.util.module_from_spec(spec)
    folder = os.path.dirname(os.path.abspath(path))
    sys.path.insert(0, folder)
    try:
        spec.loader.exec_module(module)
    except (Exception, SystemExit) as e:    # noqa: BLE001 - their code: say what it raised
        raise ValueError(f"{path}: cannot load it: {_reason(e)}") from None
    finally:
        if sys.path and sys.path[0] == folder:
            del sys.path[0]
    return module


def _load_module(name: str):
    cwd = os.getcwd()
    added = cwd not in sys.path
    if added:                          # as `python -m` would find it
        sys.path.insert(0, cwd)
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as e:
        if e.name and name.startswith(e.name):
            raise ValueError(f"{name}: no such module (nor a file of that name)") from None
        raise ValueError(f"{name}: cannot load it: {_reason(e)}") from None
    except (Exception, SystemExit) as e:    # noqa: BLE001 - their code: say what it raised
        raise ValueError(f"{name}: cannot load it: {_reason(e)}") from None
    finally:
        if added and cwd in sys.path:
            sys.path.remove(cwd)


def _reason(e: BaseException) -> str:
    if isinstance(e, SyntaxError):
        return f"SyntaxError: {e.msg} (line {e.lineno})"
    return f"{type(e).__name__}: {e}"


def run(args, prog: str, usage_error, write) -> int:
    """Load, check, print; the exit status.  usage_error is the command line's
    exception for exit status 2 (bad arguments), write(path, text) its writer of an
    output ("-" for stdout; an output that cannot be written is exit 2 too); anything
    else raised here is a bug of the harness: status 3."""
    try:
        fn = load(args.check)
    except ValueError as e:
        raise usage_error(f"--check: {e}") from None
    tolerance = 1e-9 if args.tolerance is None else args.tolerance
    try:
        report = dc.check_renderer(fn, tolerance, name=args.check)
        text = report.text()
        doc = None if args.json is None else json.dumps(report.as_dict(), indent=1,
                                                        allow_nan=False) + "\n"
    except Exception as e:             # noqa: BLE001 - the harness's own bug: one line
        print(f"{prog}: internal error: {type(e).__name__}: {e}", file=sys.stderr)
        if os.environ.get("DURER_DEBUG"):
            raise
        return HARNESS_BUG
    # with --json - the report is the output, and the table goes to stderr
    (sys.stderr if args.json == "-" else sys.stdout).write(text)
    if doc is not None:
        write(args.json, doc)
    return PASSED if report.passed else FAILED
