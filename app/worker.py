"""Long work off the GUI thread: loading a file, rendering in exact precision.

The controller runs the slow part of a command through a runner, runner(job, title),
where job(progress) does the work and returns its result.  Without a window the
runner just calls the job.  The window's runner, QtRunner, runs it on a worker
thread and meanwhile keeps the window alive (it repaints, the clock ticks); after
about 0.3 s a progress dialog shows how far the job is (not while a menu is open: it
waits until the menu closes) and offers Cancel, which makes
the job's progress callback return False, so the core raises durer_core.Cancelled.
A job of several stages says when the next begins with progress.stage(text) (the
halo plan after the render): the dialog then says `text` and counts from nothing
again, busy until the stage reports its own progress.
The dialog is not modal: the window's menus stay usable meanwhile (Help opens at once
while a 1e6-edge render with the room works), and another command that needs the
worker is refused as busy.
The command then goes on with the result (or the exception) exactly as if the job had
run in place: the old model stays on screen until the new one is adopted, and a
failed or cancelled job changes nothing.
"""

from __future__ import annotations

import threading
import time
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

from PySide6.QtCore import QEventLoop, QObject, Qt, QTimer, Signal
from PySide6.QtWidgets import QApplication, QProgressDialog, QWidget

import durer_core as dc

from .components.controller import Busy

#: The progress dialog appears only for jobs longer than this (ms).
SHOW_AFTER_MS = 300
#: How often the dialog reads the job's progress (ms).
POLL_MS = 50
#: Qt's own timer for showing the dialog, out of the way (poll() shows it).
NEVER_MS = 2**31 - 1


class _Done(QObject):
    finished = Signal()


class QtRunner:
    def __init__(self, parent: QWidget):
        self._parent = parent
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="durer-job")
        self._running = False
        self._cancel = threading.Event()
        self.dialog: QProgressDialog | None = None     # the last one, for tests

    @property
    def running(self) -> bool:
        return self._running

    def __call__(self, job, title: str = "Working…"):
        if self._running:
            raise Busy("another job is running")
        self._running = True
        # what the job's thread reports and poll() reads: counts, and the stage's text
        state: dict[str, Any] = {"done": 0, "total": 0, "label": None}
        cancel = self._cancel = threading.Event()

        def progress(done, total):
            state["done"], state["total"] = done, total
            return False if cancel.is_set() else None

        def stage(text: str) -> None:
            state["done"], state["total"], state["label"] = 0, 0, text
            if cancel.is_set():
                raise dc.Cancelled("cancelled")
        # jobs look the stage up with getattr(progress, "stage", None)
        progress.stage = stage          # type: ignore[attr-defined]  # a function's attribute

        done = _Done()
        loop = QEventLoop()
        done.finished.connect(loop.quit, Qt.ConnectionType.QueuedConnection)
        dialog = QProgressDialog(title, "Cancel", 0, 0, self._parent)
        dialog.setWindowTitle("Dürer")
        # not modal: the menus work while the job does (Help, the View menu's paint-only
        # toggles); a command that needs the worker meanwhile is told it is busy, and a
        # quicker one adopted meanwhile wins (the controller drops the older result).
        # Shown without taking the focus, so an open menu stays open (issue 23, item 4)
        dialog.setWindowModality(Qt.WindowModality.NonModal)
        dialog.setAttribute(Qt.WidgetAttribute.WA_ShowWithoutActivating, True)
        # shown by poll() after SHOW_AFTER_MS, not by Qt's own timer: never while a
        # menu is open, which a new window would close under the user's pointer
        dialog.setMinimumDuration(NEVER_MS)
        started = time.monotonic()
        dialog.setAutoClose(False)
        dialog.setAutoReset(False)
        dialog.canceled.connect(cancel.set)
        self.dialog = dialog

        def poll() -> None:
            if dialog.wasCanceled():        # the button, Escape, or cancel() itself
                cancel.set()
            if (not dialog.isVisible() and QApplication.activePopupWidget() is None
                    and time.monotonic() - started >= SHOW_AFTER_MS / 1000):
                dialog.show()
            label = state["label"]
            if label is not None and label != dialog.labelText():
                dialog.setLabelText(label)
                dialog.setMaximum(0)        # busy, until the stage counts
                dialog.setValue(0)
            if state["total"]:
                # QProgressDialog counts in int: per mille of the job
                dialog.setMaximum(1000)
                dialog.setValue(int(1000 * state["done"] / state["total"]))
        timer = QTimer()
        timer.setInterval(POLL_MS)
        timer.timeout.connect(poll)

        future: Future = self._pool.submit(job, progress)
        future.add_done_callback(lambda _f: done.finished.emit())
        try:
            timer.start()
            if not future.done():
                loop.exec()
        finally:
            timer.stop()
            dialog.close()
            dialog.deleteLater()
            self._running = False
        return future.result()        # the job's result, or its exception raised here

    def cancel(self) -> None:
        """Stop the running job, if any, as its Cancel button would (the window
        closing): the job raises Cancelled at its next progress report."""
        if self._running:
            self._cancel.set()
