"""Tools ▸ Measure the trade…: the scene and view on screen rendered in every
strategy × precision, timed and compared with exact (dc.measure_trade), shown as a
table and a log–log plot of time against error, with Copy as CSV and Save plot.

The measurement runs on a worker (app/worker.py) with progress and Cancel.  The plot
is matplotlib's Qt canvas, imported only when the dialog opens (the `plot` extra:
`make run` and `make test` install it); without matplotlib the dialog shows the
table and says how to get the plot.
"""

from __future__ import annotations

import html
import math
import os
import sys
from collections.abc import Callable
from typing import Any

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont, QGuiApplication
from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSpinBox,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

import durer_core as dc

from . import dialogs, wrapping
from .components.controller import Busy
from .worker import QtRunner

#: The folder holding app/: a checkout when its Makefile and pyproject.toml are there.
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
#: The table's columns.
COLUMNS = ("strategy", "precision", "time", "timed on", "max error (mm)",
           "median error (mm)", "wrongly kept", "wrongly dropped", "compared")
#: Save plot's choices.
PLOT_FILTER = "PNG image (*.png);;SVG drawing (*.svg)"
#: Sample and runs the dialog starts with (dc.measure_trade's own), and the spin
#: boxes' ranges: exact on 100,000 edges takes some 6 s
DEFAULT_SAMPLE, DEFAULT_RUNS = 1000, 3
SAMPLE_RANGE = (10, 100_000)
RUNS_RANGE = (1, 20)
#: Each strategy's colour in the plot.
COLOURS = {"vertex": "#1f77b4", "edge": "#d62728"}

Scene = Callable[[], tuple[dc.Model, dc.View, str, str]]


# -- text (no Qt) --------------------------------------------------------------------
def duration(seconds: float | None) -> str:
    """"812 µs", "4.3 ms", "1.25 s"; "—" for None."""
    if seconds is None:
        return "—"
    if seconds < 1e-3:
        return f"{seconds * 1e6:.0f} µs"
    if seconds < 1:
        return f"{seconds * 1e3:.1f} ms"
    return f"{seconds:.2f} s"


def error_text(mm: float | None) -> str:
    """"3.10e-05"; "0" for no error at all; "—" when nothing was compared."""
    if mm is None:
        return "—"
    return "0" if mm == 0 else f"{mm:.2e}"


def row_cells(trade: dc.Trade, r: dc.TradeRow) -> tuple[str, ...]:
    """The table's cells (COLUMNS) for one row of `trade`."""
    if r.refused is not None:
        return (r.strategy, r.precision, "refused", "—", r.refused, "—", "—", "—", "—")
    if r.estimated:
        timed = f"{len(trade.sample):,} sampled edges, scaled"
        time = "≈ " + duration(r.seconds)
    else:
        timed = f"all {trade.edges:,} edges"
        time = duration(r.seconds)
    if r.precision == "exact":
        worst = median = "0 (reference)"
    else:
        worst, median = error_text(r.max_error_mm), error_text(r.median_error_mm)
    return (r.strategy, r.precision, time, timed, worst, median, f"{r.wrongly_kept:,}",
            f"{r.wrongly_dropped:,}", f"{r.compared:,} of {len(trade.sample):,}")


def summary(trade: dc.Trade, name: str, view: dc.View) -> str:
    """What was measured, in sentences: the scene, the sample, the runs."""
    what = f"{name}: " if name else ""
    if trade.sampled:
        sample = (f"Errors against exact over {len(trade.sample):,} edges sampled "
                  f"uniformly from {trade.edges:,} (exact takes about 60 µs an edge); "
                  "exact is timed on them and scaled by vertices + edges.")
    else:
        sample = f"Errors against exact over all {trade.edges:,} edges."
    return (f"{what}{trade.vertices:,} vertices, {trade.edges:,} edges, the window "
            f"x {view.xmin:g}..{view.xmax:g}, y {view.ymin:g}..{view.ymax:g}, near "
            f"{view.near:g}. {sample} Times: the best of {trade.runs} run"
            f"{'' if trade.runs == 1 else 's'} (fewer for a cell slower than half a "
            "second) of the renderer on every edge (back-face "
            "culling, feature edges and hidden lines are not part of it). An error is "
            "the distance between an edge's segment and the exact one (the farthest "
            "any point of either lies from the other); wrongly "
            "kept / dropped: sampled edges drawn that exact leaves out / left out that "
            "exact draws.")


def plot_floor(trade: dc.Trade) -> float:
    """Where an error of 0 goes on the log axis: a decade below the smallest error
    that is not 0 (1e-17 mm when there is none)."""
    errors = [e for r in trade.rows for e in (r.max_error_mm, r.median_error_mm)
              if e is not None and e > 0]
    if not errors:
        return 1e-17
    return 10.0 ** (math.floor(math.log10(min(errors))) - 1)


def plot_points(trade: dc.Trade, which: str) -> dict[str, tuple[list, list, list]]:
    """Per strategy, (errors, seconds, precisions) of its rows that have a time, in
    PRECISIONS order: `which` is "max" or "median"; an error of 0 (exact, or a float
    render right to the bit) at plot_floor."""
    floor = plot_floor(trade)
    out = {}
    for s in dc.STRATEGIES:
        xs, ys, names = [], [], []
        for p in dc.PRECISIONS:
            r = trade.row(s, p)
            e = r.max_error_mm if which == "max" else r.median_error_mm
            if r.seconds is None or e is None:
                continue
            xs.append(e if e > 0 else floor)
            ys.append(r.seconds)
            names.append(p)
        out[s] = (xs, ys, names)
    return out


def is_checkout(root: str = ROOT) -> bool:
    """True when `root` (the folder holding app/) is a source checkout (its Makefile and
    pyproject.toml beside it), not an installed copy in site-packages."""
    return all(os.path.isfile(os.path.join(root, f)) for f in ("Makefile", "pyproject.toml"))


def plot_hint(checkout: bool, python: str) -> str:
    """What the dialog says where matplotlib is missing (rich text): how to get it for
    the way Dürer was started.

    Parameters
    ----------
    checkout : bool
        Dürer runs from a source checkout (``python main.py``, ``make run``), not from
        a ``pip install``.
    python : str
        The interpreter running it (sys.executable): matplotlib must go into that one.

    Returns
    -------
    str
        One paragraph, the commands in bold.
    """
    exe = html.escape(python if " " not in python else f'"{python}"', quote=False)
    add = f"<b>{exe} -m pip install matplotlib</b> adds it to this one"
    where = f"The plot needs matplotlib, which is not installed for this Python ({exe}): "
    if checkout:
        return (where + "in the checkout, <b>make run</b> installs it into .venv/ and "
                "starts Dürer from there, or " + add + ".")
    return where + add + " (as installing Dürer with its plot extra would: <b>pip " \
        "install '.[plot]'</b> in its checkout)."


def matplotlib_canvas() -> tuple[Any, Any] | str:
    """(Figure, FigureCanvasQTAgg), imported now; else what to say instead of the
    plot (plot_hint's words when matplotlib is missing)."""
    try:
        from matplotlib.backends.backend_qtagg import FigureCanvasQTAgg
        from matplotlib.figure import Figure
    except ImportError:
        return plot_hint(is_checkout(), sys.executable)
    except Exception as e:        # noqa: BLE001 - a broken install: the table still works
        return f"The plot could not be made here ({type(e).__name__}: {e}); the table is complete."
    return Figure, FigureCanvasQTAgg


# -- the dialog ----------------------------------------------------------------------
class TradeDialog(QDialog):
    """The trade of the scene that `scene()` gives: (the displayed dc.Model, the
    dc.View, its name, the window's "strategy precision").  measure() measures it
    (again); the last dc.Trade is `trade` (None before, or after a cancel of the
    first)."""

    def __init__(self, scene: Scene, parent: QWidget | None = None):
        super().__init__(parent)
        self.setWindowTitle("Measure the trade")
        self._scene = scene
        self.trade: dc.Trade | None = None
        self.runner = QtRunner(self)
        self.lines: dict[tuple[str, str], Any] = {}        # (strategy, "max"|"median")
        self.summary = QLabel()
        self.summary.setWordWrap(True)
        self.note = QLabel()
        self.note.setWordWrap(True)
        self.table = QTableWidget(0, len(COLUMNS))
        self.table.setHorizontalHeaderLabels(COLUMNS)
        self.table.verticalHeader().setVisible(False)
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.sample_box = _spin(SAMPLE_RANGE, DEFAULT_SAMPLE,
                                "How many edges to compare with exact (about 60 µs an "
                                "edge); every edge when the scene has no more")
        self.runs_box = _spin(RUNS_RANGE, DEFAULT_RUNS, "Renders per cell; the best is kept")
        self.measure_button = QPushButton("&Measure again")
        self.measure_button.clicked.connect(self.measure)
        controls = QHBoxLayout()
        controls.addWidget(QLabel("Edges compared with exact:"))
        controls.addWidget(self.sample_box)
        controls.addWidget(QLabel("Runs:"))
        controls.addWidget(self.runs_box)
        controls.addWidget(self.measure_button)
        controls.addStretch(1)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        self.copy_button = buttons.addButton("&Copy as CSV",
                                             QDialogButtonBox.ButtonRole.ActionRole)
        self.save_button = buttons.addButton("&Save plot…",
                                             QDialogButtonBox.ButtonRole.ActionRole)
        self.copy_button.clicked.connect(self.copy_csv)
        self.save_button.clicked.connect(self.save_plot_dialog)
        buttons.rejected.connect(self.reject)
        layout = self._layout = QVBoxLayout(self)
        layout.addWidget(self.summary)
        layout.addWidget(self.table, 1)
        self.figure, self.canvas, self.plot_hint = self._make_plot()
        plot: QWidget = self.canvas if self.canvas is not None else self.plot_hint
        layout.addWidget(plot, 2)
        layout.addWidget(self.note)
        layout.addLayout(controls)
        layout.addWidget(buttons)
        self.resize(860, 760)
        self._enable()

    def _make_plot(self) -> tuple[Any, Any, Any]:
        found = matplotlib_canvas()
        if isinstance(found, str):
            hint = QLabel(found)
            hint.setWordWrap(True)
            # its command can be selected and copied
            hint.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
            return None, None, hint
        figure_class, canvas_class = found
        figure = figure_class(figsize=(6, 4), layout="constrained")
        canvas = canvas_class(figure)
        canvas.setMinimumHeight(280)
        return figure, canvas, None

    def _enable(self) -> None:
        done = self.trade is not None
        self.copy_button.setEnabled(done)
        self.save_button.setEnabled(done and self.figure is not None)
        if self.figure is None:
            self.save_button.setToolTip("The plot needs matplotlib: the note above says "
                                        "how to get it")

    def done(self, result: int) -> None:
        # closed (Close, Escape, the window's close) while measuring: stop the job, or
        # it would outlive the dialog and touch its deleted progress dialog
        self.runner.cancel()
        super().done(result)

    # -- measuring ------------------------------------------------------------------
    def measure(self) -> bool:
        """Measure the scene on screen now, on the worker; False when cancelled or
        refused (the last measurement then stays)."""
        model, view, name, drawn = self._scene()
        sample, runs = self.sample_box.value(), self.runs_box.value()
        self.measure_button.setEnabled(False)
        if self.trade is None:
            self.summary.setText(f"Measuring {name or 'the scene'} ({len(model.edges):,} "
                                 "edges) in every strategy and precision…")
        try:
            trade = self.runner(lambda progress: dc.measure_trade(
                model, view, sample=sample, runs=runs, progress=progress),
                "Measuring the trade…")
        except dc.Cancelled:
            self.note.setText("Cancelled: nothing measured" + (
                "; the table is the last measurement." if self.trade is not None else "."))
            return False
        except (Busy, ValueError) as e:
            self.note.setText(f"Not measured: {e}")
            return False
        finally:
            self.measure_button.setEnabled(True)
        self.trade = trade
        self.summary.setText(summary(trade, name, view))
        self.note.setText(f"The window draws in {drawn} (the bold row).")
        self._fill_table(trade, drawn)
        self._draw_plot(trade)
        self._enable()
        return True

    def _fill_table(self, trade: dc.Trade, drawn: str) -> None:
        self.table.setRowCount(len(trade.rows))
        for i, r in enumerate(trade.rows):
            bold = f"{r.strategy} {r.precision}" == drawn
            for j, text in enumerate(row_cells(trade, r)):
                item = QTableWidgetItem(text)
                if bold:
                    font = QFont(item.font())
                    font.setBold(True)
                    item.setFont(font)
                if r.refused is not None and j == 4:
                    item.setToolTip(r.refused)
                elif j == 2 and r.runs:
                    item.setToolTip(f"the best of {r.runs} run{'' if r.runs == 1 else 's'}")
                self.table.setItem(i, j, item)
        self.table.resizeColumnsToContents()
        # every row shown, no scroll bar: the table is short
        t = self.table
        height = (t.horizontalHeader().height() + 2 * t.frameWidth()
                  + sum(t.rowHeight(i) for i in range(t.rowCount())))
        if t.horizontalScrollBar().isVisible():
            height += t.horizontalScrollBar().height()
        t.setMinimumHeight(height)
        # and every column, where the screen has room for them
        width = sum(t.columnWidth(j) for j in range(t.columnCount())) + 2 * t.frameWidth()
        screen = self.screen().availableGeometry().width() if self.screen() else width
        margins = self._layout.contentsMargins()
        want = min(width + margins.left() + margins.right() + 4, screen - 40)
        if self.width() < want:
            self.resize(want, self.height())

    def _draw_plot(self, trade: dc.Trade) -> None:
        if self.figure is None:
            return
        fig = self.figure
        fig.clear()
        ax = fig.add_subplot()
        ax.set_xscale("log")
        ax.set_yscale("log")
        self.lines = {}
        named: set[str] = set()
        for which, style, fill in (("max", "-", None), ("median", "--", "none")):
            for s, (xs, ys, names) in plot_points(trade, which).items():
                (line,) = ax.plot(xs, ys, style, marker="o", color=COLOURS[s],
                                  markerfacecolor=fill, label=f"{s}, {which} error")
                line.set_gid(f"{s} {which}")
                self.lines[(s, which)] = line
                if which == "max":
                    # each precision named once: the strategies err alike (the same
                    # arithmetic), so their points share an x
                    for x, y, p in zip(xs, ys, names, strict=True):
                        if p not in named:
                            named.add(p)
                            ax.annotate(p, (x, y), textcoords="offset points",
                                        xytext=(5, 4), fontsize=8)
        floor = plot_floor(trade)
        ax.axvline(floor, color="grey", linestyle=":", linewidth=1)
        ax.annotate("0 (exact)", (floor, 0.02), xycoords=("data", "axes fraction"),
                    rotation=90, fontsize=8, color="grey", xytext=(3, 0),
                    textcoords="offset points")
        ax.set_xlabel("error against exact, mm (0 drawn on the dotted line)")
        ax.set_ylabel("time per render, s (best run)")
        ax.set_title("Time against error, each strategy × precision", fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
        self.canvas.draw_idle()

    # -- out ------------------------------------------------------------------------
    def csv(self) -> str:
        """The last measurement as CSV (dc.Trade.csv); "" before any."""
        return "" if self.trade is None else self.trade.csv()

    def copy_csv(self) -> None:
        QGuiApplication.clipboard().setText(self.csv())
        self.note.setText("Copied the table as CSV.")

    def save_plot(self, path: str) -> bool:
        """Write the plot to `path` (PNG or SVG, by its suffix); an error box and False
        when it cannot be written."""
        if self.figure is None:
            return False
        kind = os.path.splitext(path)[1].lower().lstrip(".")
        if kind not in ("png", "svg"):
            wrapping.show_error(self, "Save plot", f"Cannot save the plot as {path}: "
                                "the name must end in .png or .svg")
            return False
        try:
            self.figure.savefig(path, format=kind, dpi=150)
        except OSError as e:
            wrapping.show_error(self, "Save plot", f"Cannot write {path}: "
                                f"{e.strerror or e}")
            return False
        self.note.setText(f"Saved the plot as {path}")
        return True

    def save_plot_dialog(self) -> None:
        path = dialogs.ask_save_path(self, "Save plot", os.getcwd(), "trade", PLOT_FILTER,
                                     ".png")
        if path:
            self.save_plot(path)


def _spin(bounds: tuple[int, int], value: int, tip: str) -> QSpinBox:
    box = QSpinBox()
    box.setRange(*bounds)
    box.setValue(value)
    box.setGroupSeparatorShown(True)
    box.setToolTip(tip)
    return box


def open_trade_dialog(window: Any) -> TradeDialog:
    """Tools ▸ Measure the trade… for `window` (a MainWindow): its dialog (made once,
    then raised), measuring what the window shows now."""
    dialog = window.findChild(TradeDialog)
    if dialog is None:
        c = window.controller

        def scene() -> tuple[dc.Model, dc.View, str, str]:
            return (c.shown, c.state.view, " + ".join(c.picture.names),
                    f"{c.choices.strategy} {c.choices.precision}")
        dialog = TradeDialog(scene, window)
    dialog.show()
    dialog.raise_()
    dialog.measure()
    return dialog
