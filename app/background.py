"""A job beside the window, not in its way: the exact answer for View ▸ Error against
exact, a compared renderer's (app/overlay.py).

Unlike QtRunner (app/worker.py), which the controller waits on behind a modal progress
dialog, a Background job leaves the window free: rotate, zoom, Play go on, and the
job's answer comes when it is ready, through `done(result)` on the GUI thread (or
`failed(exception)`).  After SHOW_AFTER_MS it shows its progress in the status bar:
a label, a bar and a Cancel button.  Cancel makes the job's progress callback return
False (the exact render then raises dc.Cancelled); a job that never asks (a student's
function that hangs) is left to finish on its own daemon thread, its answer dropped —
Python cannot stop a thread — and the window is free at once.
"""

from __future__ import annotations

import threading
import time
from typing import Any, Callable

from PySide6.QtCore import QObject, QTimer
from PySide6.QtWidgets import QApplication, QLabel, QProgressBar, QStatusBar, QToolButton

#: The status bar's progress appears only for jobs longer than this (ms).
SHOW_AFTER_MS = 300
#: How often the job is looked at (ms).
POLL_MS = 40


class Background(QObject):
    """One job at a time on a daemon thread, its progress in `status_bar`."""

    def __init__(self, status_bar: QStatusBar, parent: QObject | None = None):
        super().__init__(parent)
        self._label = QLabel()
        self._bar = QProgressBar()
        self._bar.setMaximumWidth(120)
        self._bar.setMaximumHeight(16)
        self._button = QToolButton()
        self._button.setText("Cancel")
        self._button.setToolTip("Stop computing this answer (the old colours stay)")
        self._button.clicked.connect(self.cancel)
        for w in (self._label, self._bar, self._button):
            status_bar.addPermanentWidget(w)
            w.hide()
        self._timer = QTimer(self)
        self._timer.setInterval(POLL_MS)
        self._timer.timeout.connect(self._poll)
        self._job: _Job | None = None
        self.cancelled = lambda: None        # called when the user cancels

    @property
    def running(self) -> bool:
        return self._job is not None

    def start(self, job: Callable[[Any], Any], label: str,
              done: Callable[[Any], None], failed: Callable[[BaseException], None]) -> None:
        """Run job(progress) on a thread; then done(result) or failed(exception) here.
        A job still running is abandoned first (its answer dropped)."""
        self._drop()
        self._job = _Job(job, label, done, failed)
        self._label.setText(label)
        self._bar.setRange(0, 0)
        self._timer.start()

    def cancel(self) -> None:
        """Stop the job: its progress says stop, and its answer, if one comes, is
        dropped."""
        if self._job is None:
            return
        self._drop()
        self.cancelled()

    def wait(self, timeout_s: float = 120.0) -> bool:
        """Process events until no job runs (for --snapshot and tests); False if one
        still runs after `timeout_s`."""
        end = time.monotonic() + timeout_s
        while self._job is not None and time.monotonic() < end:
            QApplication.processEvents()
            self._poll()
            time.sleep(0.005)
        return self._job is None

    def _drop(self) -> None:
        if self._job is not None:
            self._job.cancel.set()
        self._job = None
        self._timer.stop()
        for w in (self._label, self._bar, self._button):
            w.hide()

    def _poll(self) -> None:
        job = self._job
        if job is None:
            return
        if not job.finished.is_set():
            if (time.monotonic() - job.started) * 1000 >= SHOW_AFTER_MS:
                for w in (self._label, self._bar, self._button):
                    w.show()
                done, total = job.done, job.total
                if total:
                    self._bar.setRange(0, 1000)
                    self._bar.setValue(int(1000 * done / total))
            return
        self._drop()
        if job.error is not None:
            job.failed(job.error)
        else:
            job.done_cb(job.result)


class _Job:
    """The thread's side: the job, its progress and its outcome."""

    def __init__(self, job: Callable[[Any], Any], label: str, done: Callable[[Any], None],
                 failed: Callable[[BaseException], None]):
        self.label = label
        self.done_cb, self.failed = done, failed
        self.cancel = threading.Event()
        self.finished = threading.Event()
        self.done, self.total = 0, 0
        self.result: Any = None
        self.error: BaseException | None = None
        self.started = time.monotonic()
        threading.Thread(target=self._run, args=(job,), daemon=True,
                         name="durer-check").start()

    def _progress(self, done: int, total: int) -> bool | None:
        self.done, self.total = done, total
        return False if self.cancel.is_set() else None

    def _run(self, job: Callable[[Any], Any]) -> None:
        try:
            self.result = job(self._progress)
        except BaseException as e:           # noqa: BLE001 - handed to the GUI thread
            self.error = e
        finally:
            self.finished.set()
