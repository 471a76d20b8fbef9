"""The last resort for an exception nobody caught (one raised in a Qt slot or event
handler, which Python hands to sys.excepthook instead of unwinding)."""

from __future__ import annotations

import os
import sys
import traceback
from typing import cast

from PySide6.QtWidgets import QApplication

from . import wrapping


def last_resort_hook(kind, value, tb) -> None:
    """sys.excepthook while Dürer runs: one line on stderr and, when there is a screen,
    one message box; never a traceback in the user's face.  DURER_DEBUG=1 prints the
    traceback too, for developers; Ctrl+C keeps Python's own behaviour."""
    if issubclass(kind, KeyboardInterrupt):
        sys.__excepthook__(kind, value, tb)
        return
    line = f"{kind.__name__}: {value}"
    print(f"durer: unexpected error: {line}", file=sys.stderr)
    if os.environ.get("DURER_DEBUG"):
        traceback.print_exception(kind, value, tb)
    app = QApplication.instance()
    if app is None or QApplication.platformName() in ("offscreen", "minimal"):
        return
    try:
        # instance() is typed as the QCoreApplication it may be; activeWindow() is
        # QApplication's (a bare QCoreApplication raises here, which the except takes)
        wrapping.show_error(cast(QApplication, app).activeWindow(), "Unexpected error",
                             f"Something went wrong that should not have:\n\n{line}\n\n"
                             "The window is still usable; please report this.")
    except Exception:       # noqa: BLE001 - the hook must never raise
        pass


def install_excepthook() -> None:
    """Make last_resort_hook sys.excepthook (app.cli does it as soon as it creates
    the QApplication, for the window, --snapshot and the headless snapshot alike)."""
    sys.excepthook = last_resort_hook
