"""The last resort for an exception nobody caught."""

from __future__ import annotations

import os
import sys
import traceback

from PySide6.QtWidgets import QApplication, QMessageBox


def install_excepthook() -> None:
    """A last resort: an exception nobody caught becomes a message box (or one line
    on stderr when there is no screen), never a traceback in the user's face.
    DURER_DEBUG=1 prints the traceback too, for developers."""
    def hook(kind, value, tb):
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
            QMessageBox.critical(app.activeWindow(), "Unexpected error",
                                 f"Something went wrong that should not have:\n\n{line}\n\n"
                                 "The window is still usable; please report this.")
        except Exception:       # noqa: BLE001 - the hook must never raise
            pass
    sys.excepthook = hook
