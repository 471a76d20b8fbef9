"""View ▸ Error against exact and File ▸ Compare with a renderer…, in the window.

Overlay keeps what the window shows over the picture: after each new picture (a
rotate click, a new model, another precision) it asks a Background job (on a thread,
its progress and Cancel in the status bar) for the exact answer of a sample of the
picture's edges (app/components/errorcheck.py) and, when a renderer is compared, for that
renderer's answer; until the job is done the old colours stay, mapped onto the new
picture by edge and vertex; a picture that comes while a job runs is checked once it
is done (the latest only).  The status bar says how many items were checked and the
worst error, the title which renderer is compared, the tooltips how far an item is
from exact (and, for a compared renderer's segment, both answers).

Loading a renderer runs its code: only when the user picks it (CompareDialog says so)
or presses Reload the compared renderer (F6); the load runs in the job too, so a
module that hangs leaves the window free.  A renderer that raises, returns NaN or the
wrong shape gets a message box, and the picture stays as it is.
"""

from __future__ import annotations

import os
import weakref
from dataclasses import replace
from typing import Any, Callable

import numpy as np
from PySide6.QtCore import QObject, QPointF
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QFileDialog,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QStatusBar,
    QVBoxLayout,
    QWidget,
)

import durer_core as dc

from .background import Background
from .components import errorcheck
from .components.comparing import load_renderer, spec_error
from .components.controller import Picture
from .components.errorcheck import Checked, error_line, format_mm
from .overlaylayer import OverlayLayer

#: The message after Cancel: short enough for the message field of a 1024 px wide
#: window; the status field says whose numbers and colours are shown (STALE).
STOPPED = "Stopped: colours not updated"
#: The status field's words for numbers (and colours) of an earlier picture than the
#: one on screen: while its answer is computed, or after Cancel.
STALE = "of the previous picture"


class Overlay(QObject):
    """window: what to tell (say(text), error(title, text), show_title()); paper: the
    GraphPaper to draw on; status_bar: where the job's progress and the result go."""

    def __init__(self, window: Any, paper: Any, status_bar: QStatusBar):
        super().__init__(window)
        self._window = window
        self._paper = paper
        self.layer = OverlayLayer(paper.scene())
        self.background = Background(status_bar, self)
        self.background.cancelled = self._cancelled
        self.label = QLabel()
        self.label.setMaximumWidth(560)
        self.label.setStyleSheet("QLabel { padding: 0 8px; }")
        status_bar.addPermanentWidget(self.label)
        self.label.hide()
        paper.tooltip_hook = self.tooltip
        self.errors_on = False
        self.spec: str | None = None        # the renderer compared (kept after a failure)
        self._fn: Callable | None = None    # its function, once loaded
        self._load = False                  # the next job loads it (afresh)
        self._picture: Picture | None = None     # the one on screen, lightened
        self._source: weakref.ref | None = None  # the one on screen itself
        self._look, self._dots, self._segments = "book", True, True
        self._checked: Checked | None = None
        self.limit = errorcheck.LIMIT

    # -- what the window tells it ---------------------------------------------------
    def show(self, picture: Picture, errors: bool, look: str, dots: bool = True,
             segments: bool = True) -> None:
        """A new picture, or new options (`errors`: View ▸ Error against exact; the
        drawing style's `look`, Show dots and Show segments): keep the colours, mapped
        onto it, and ask for its answer when it has none yet."""
        if self._source is None or self._source() is not picture:
            # a new picture: kept without its halo plan, squares and room, which only
            # the canvas needs (a haloed click at 1e6 edges must not hold two plans)
            self._source = weakref.ref(picture)
            self._picture = replace(picture, halo=None, squares=None, room=None)
        self.errors_on = bool(errors)
        self._look, self._dots, self._segments = look, dots, segments
        self._paint()
        self._ask()

    @property
    def comparing(self) -> bool:
        """A renderer is compared (loaded, or to be loaded by the next job)."""
        return self._fn is not None or self._load

    @property
    def wanted(self) -> bool:
        return self.errors_on or self.comparing

    def compare_with(self, spec: str) -> bool:
        """Compare with the renderer `spec` names (FILE.py:NAME or module:NAME): load it
        (running its code) and draw its answer; False, with a message, for a spec that
        is not one."""
        problem = spec_error(spec)
        if problem:
            self._window.error("Cannot compare", problem)
            return False
        self.spec, self._fn, self._load = spec, None, True
        self._checked = None if self._checked is None else Checked(
            self._checked.reference, self._checked.picture, None, None)
        self._window.show_compare(spec)
        self._ask(force=True)
        return True

    def compare_with_function(self, fn: Callable, name: str) -> None:
        """Compare with a function already loaded (--compare loads it first)."""
        self.spec, self._fn, self._load = name, fn, False
        self._window.show_compare(name)
        self._ask(force=True)

    def reload(self) -> bool:
        """Reload the compared renderer (F6): its file read again, its answer drawn."""
        if self.spec is None:
            self._window.say("No renderer is compared: File ▸ Compare with a renderer… "
                             "first")
            return False
        return self.compare_with(self.spec)

    def stop_comparing(self) -> None:
        self.spec, self._fn, self._load = None, None, False
        if self._checked is not None:
            self._checked = Checked(self._checked.reference, self._checked.picture, None, None)
        self._window.show_compare(None)
        self._paint()
        if self.background.running and not self.errors_on:
            self.background.cancel()

    def settle(self, timeout_s: float = 300.0) -> bool:
        """Wait until every answer asked for has come (--snapshot, tests)."""
        while True:
            if not self.background.wait(timeout_s):
                return False
            if not self._ask():
                return True

    def close(self) -> None:
        self.background.cancel()

    # -- the job --------------------------------------------------------------------
    def _ask(self, force: bool = False) -> bool:
        """Start a job for the picture on screen when it has no answer yet; True when
        one was started (or one runs: the latest picture is checked after it)."""
        p = self._picture
        if p is None or not self.wanted:
            return False
        c = self._checked
        have = (c is not None and c.reference.picture is p
                and (not self.errors_on or c.picture is not None)
                and (not self.comparing or c.answer is not None) and not self._load)
        if have and not force:
            return False
        if self.background.running and not force:
            return True                 # _done asks again for the picture then on screen
        # forced (another renderer, F6): the running job is dropped, this one starts
        fn, load, spec, errors = self._fn, self._load, self.spec, self.errors_on

        def job(progress: errorcheck.Progress) -> tuple:
            renderer = fn
            if load and spec is not None:
                renderer = load_renderer(spec)
            return (spec if load else None, renderer,
                    errorcheck.check(p, self.limit, renderer, spec or "", errors, progress))
        what = ("Loading and running " + os.path.basename((spec or "").split(":")[0]) + "…"
                if load else "Computing the exact answer…")
        self.background.start(job, what, self._done, self._failed)
        if self._checked is not None and self._picture is not None:
            self._show_status(self._checked)     # "checking this one", not "stopped"
        return True

    def _done(self, result: tuple) -> None:
        loaded, fn, checked = result
        if loaded is not None and loaded == self.spec and self._load:
            self._fn, self._load = fn, False
        if checked.answer is not None and checked.answer.name != self.spec:
            checked = Checked(checked.reference, checked.picture, None, None)   # another's
        self._checked = checked
        answer = checked.answer
        failed = answer is not None and bool(answer.error)
        if failed:
            self._fn = None                 # Reload (F6) tries again
        self._paint()                       # the picture behind the box: without it
        self._window.show_title()
        if failed:
            self._window.error("The compared renderer failed",
                               f"{answer.error}\n\nThe picture is the reference renderer's "
                               "alone; fix the renderer and press F6 (Reload the compared "
                               "renderer).")
        self._ask()

    def _failed(self, e: BaseException) -> None:
        if isinstance(e, dc.Cancelled):
            self._window.say(STOPPED)
            self._paint()
            return
        if self._load:                       # it could not be loaded
            self._load = False
            self._fn = None
            self._window.error("Cannot load the renderer", str(e))
        else:
            self._window.error("Cannot check the picture", f"{type(e).__name__}: {e}")
        self._paint()
        self._window.show_title()

    def _cancelled(self) -> None:
        self._load = False
        self._window.say(STOPPED)
        self._paint()

    # -- showing --------------------------------------------------------------------
    def _paint(self) -> None:
        p, c = self._picture, self._checked
        if p is None or not self.wanted or c is None:
            self.layer.clear()
            self._show_status(None)
            return
        fresh = c.reference.picture is p
        mine = c.picture if self.errors_on else None
        theirs = c.answer.drawing if (self.comparing and c.answer is not None
                                      and c.answer.drawing is not None) else None
        self.layer.show(p.drawing, self._look, mine, theirs,
                        c.renderer if theirs is not None else None, fresh,
                        self._dots, self._segments)
        self._show_status(c)

    def _show_status(self, c: Checked | None) -> None:  # noqa: C901 - one field's words
        """The status bar's field: how many items were checked, the worst error, how
        many one side only draws; for the picture, the compared renderer, or both."""
        if c is None:
            self.label.setText("")
            self.label.hide()
            return
        mine = c.picture if self.errors_on else None
        theirs = c.renderer if self.comparing else None
        failed = self.spec is not None and c.answer is not None and bool(c.answer.error)
        name = os.path.basename(self.spec or "")
        precision = c.reference.picture.choices.precision
        parts = []
        if mine is not None:
            parts.append(errorcheck.status_text(mine, c.reference, f"{precision} vs exact"))
        if theirs is not None:
            parts.append(errorcheck.status_text(theirs, c.reference, f"{name} vs exact"))
        full = "\n".join(parts)
        lines = []               # two lines at most, beside the bar's two rows
        for who, r in ((precision, mine), (name, theirs)):
            if r is not None:
                lines.append(f"{who} vs exact: worst {format_mm(r.worst)}"
                             + (f", {r.one_side:,} by one side only" if r.one_side else ""))
        # an earlier picture's numbers (a rotate click, then Cancel) say so, in place
        # of what was checked, so the field grows no wider
        stale = c.reference.picture is not self._picture
        waiting = "checking this one" if self.background.running else "stopped"
        if lines:
            done = mine if mine is not None else theirs
            assert done is not None
            if len(lines) == 1:
                lines.append(f"{STALE}: {waiting}" if stale else
                             errorcheck.checked_text(done, c.reference) + " checked")
            elif stale:
                lines = [f"{line} (previous picture)" for line in lines]
            else:
                lines[0] += f" ({errorcheck.checked_text(done, c.reference)})"
        if failed:
            lines.append(f"{name}: failed (see its message)")
        text = "\n".join(lines[:2] if not failed else lines[:1] + lines[-1:])
        if stale and full:
            now = ("its own answer is being computed" if self.background.running else
                   "its own was stopped; the next change asks again")
            full = f"For the previous picture, not the one on screen ({now}):\n{full}"
        self.label.setText(text)
        self.label.setToolTip(full or text)
        self.label.setVisible(bool(text))

    def title_note(self) -> str:
        """" — comparing examples/mine.py:render" for the title, or ""."""
        return f" — comparing {self.spec}" if self.spec is not None else ""

    def status_text(self) -> str:
        return "" if self.label.isHidden() else self.label.text()

    # -- hover ------------------------------------------------------------------------
    def tooltip(self, scene_pos: QPointF, tolerance: float, text: str | None) -> str | None:
        """The paper's tooltip with what the overlay knows added: how far the item is
        from exact, and for a compared renderer's segment both answers."""
        c, p = self._checked, self._picture
        if c is None or p is None or not self.wanted:
            return text
        x, y = float(scene_pos.x()), float(scene_pos.y())
        theirs = c.answer.drawing if (self.comparing and c.answer is not None) else None
        if theirs is not None:
            row = self.layer.their_row_at(x, y, tolerance)
            if row is not None:
                return self._their_text(c, theirs, row) + (f"\n\nunder it: {text}" if text else "")
        if text is None or not self.errors_on or c.picture is None:
            return text
        hit = self._paper.layer.item_at(QPointF(x, y), tolerance)
        if hit is None:
            return text
        kind, row = hit
        d = p.drawing
        if kind == "dot":
            err, only = c.picture.dots.lookup(np.asarray(d.dot_sources)[row:row + 1],
                                              d.dot_vertices[row:row + 1])
        else:
            err, only = c.picture.segments.lookup(np.asarray(d.segment_sources)[row:row + 1],
                                                  d.segment_edges[row:row + 1])
        return f"{text}\n{error_line(float(err[0]), bool(only[0]))}"

    def _their_text(self, c: Checked, theirs: dc.Drawing, row: int) -> str:
        k, e = int(np.asarray(theirs.segment_sources)[row]), int(theirs.segment_edges[row])
        seg = theirs.segments[row]
        ref = c.reference
        name = os.path.basename(self.spec or "")
        lines = [f"{name}: edge {e}: {_segment(seg)}"]
        checked = ((ref.checked_edges[:, 0] == k) & (ref.checked_edges[:, 1] == e)).any()
        if not checked:
            lines.append("exact: not checked (outside the sample)")
        else:
            ex = ref.exact
            mine = np.flatnonzero((ex.segment_sources == k) & (ex.segment_edges == e))
            lines.append("exact:  " + (_segment(ex.segments[mine[0]]) if len(mine) else "nothing"))
            if c.renderer is not None:
                err, only = c.renderer.segments.lookup(np.array([k]), np.array([e]))
                lines.append(error_line(float(err[0]), bool(only[0]), who="by it"))
        return "\n".join(lines)


def _segment(seg: np.ndarray) -> str:
    (x0, y0), (x1, y1) = np.asarray(seg).tolist()
    return f"({x0:.6g}, {y0:.6g}) → ({x1:.6g}, {y1:.6g}) mm"


class CompareDialog(QDialog):
    """File ▸ Compare with a renderer…: which function, and that loading it runs it."""

    def __init__(self, spec: str, parent: QWidget | None = None):
        super().__init__(parent)
        self.setWindowTitle("Compare with a renderer")
        layout = QVBoxLayout(self)
        intro = QLabel(
            "Your renderer, drawn over the picture and coloured by its distance from the "
            "exact answer: a function <tt>render(vertices, edges, view)</tt> returning a "
            "<tt>dc.Drawing</tt> or <tt>(segments, segment_edges)</tt>, as "
            "<tt>durer --check</tt> takes it.<br><br>"
            "Give <tt>FILE.py:FUNCTION</tt> or <tt>package.module:FUNCTION</tt>. "
            "<b>Loading it runs its code</b>, as <tt>python FILE.py</tt> would: "
            "choose only code you trust. F6 loads it again after you edit it.")
        intro.setWordWrap(True)
        layout.addWidget(intro)
        row = QHBoxLayout()
        self.field = QLineEdit(spec)
        self.field.setPlaceholderText("examples/clip_then_divide.py:render")
        self.field.setMinimumWidth(380)
        row.addWidget(self.field)
        browse = QPushButton("Browse…")
        browse.clicked.connect(self._browse)
        row.addWidget(browse)
        layout.addLayout(row)
        self.problem = QLabel("")
        self.problem.setStyleSheet("QLabel { color: #a02020; }")
        self.problem.setWordWrap(True)
        layout.addWidget(self.problem)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Cancel)
        self.run_button = buttons.addButton("Load and run it",
                                            QDialogButtonBox.ButtonRole.AcceptRole)
        buttons.accepted.connect(self._accept)
        buttons.rejected.connect(self.reject)
        layout.addWidget(buttons)

    def spec(self) -> str:
        return self.field.text().strip()

    def _browse(self) -> None:
        start = self.spec().rpartition(":")[0] or os.getcwd()
        path, _ = QFileDialog.getOpenFileName(self, "Your renderer", start,
                                              "Python files (*.py);;All files (*)")
        if path:
            name = self.spec().rpartition(":")[2] or "render"
            self.field.setText(f"{path}:{name}")

    def _accept(self) -> None:
        problem = spec_error(self.spec()) if self.spec() else "give the renderer first"
        if problem:
            self.problem.setText(problem)
            return
        self.accept()
