"""Tools ▸ Measure the trade… (app/tradedialog.py, issue 29 item 3): the table against
errors computed here with the test's own exact oracle, the plot's lines against the
table, Copy as CSV, Save plot as PNG and SVG, Cancel, and the dialog without
matplotlib (imported only when the dialog opens)."""

import builtins
import csv
import io
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest
from PySide6.QtCore import QTimer
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import QPushButton

import durer_core as dc
from app import dialogs, tradedialog, worker
from app.tradedialog import TradeDialog
from app.window import MainWindow

from ..core import oracle
from .conftest import ROOT

# the offscreen platform cannot raise a window or pass on size hints (a real one can)
pytestmark = [pytest.mark.qt_log_ignore("This plugin does not support (raise|propagateSizeHints)"),
              pytest.mark.slow]      # seconds each: make test-fast leaves them out


def _scene():
    """A small scene in front of the eye: edges inside the window and edges crossing
    its right side (clipped there), in float32 measurably off exact."""
    rng = np.random.default_rng(11)
    z = rng.uniform(2, 4, (24, 1))
    inside = np.hstack([rng.uniform(-0.4, 0.4, (24, 2)) * z, z])
    z = rng.uniform(2, 4, (8, 1))
    out = np.hstack([rng.uniform(0.6, 0.9, (8, 1)) * z, rng.uniform(-0.3, 0.3, (8, 1)) * z, z])
    e = [(i, i + 1) for i in range(0, 23, 2)] + [(i, 24 + i) for i in range(8)]
    return dc.Model(np.vstack([inside, out]), np.array(e), name="test scene")


@pytest.fixture
def win(qtbot):
    w = MainWindow.from_model(_scene())
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    yield w
    w.player.stop()
    for d in w.findChildren(TradeDialog):
        d.close()              # no dialog of this test keeps the focus for the next
    w.close()                  # stops a measurement still running (as a user's close)


def _open(win) -> TradeDialog:
    win.controls.trade_action.trigger()            # Tools ▸ Measure the trade…
    d = win.findChild(TradeDialog)
    assert d is not None and d.isVisible()
    return d


def _expected(model, view, precision, strategy):
    """(max, median, wrongly kept, wrongly dropped, compared) of dc.render against the
    oracle's exact ends over every edge: an edge's error is its distance from the exact
    segment (dc.segment_distance, tested on its own)."""
    d = dc.render(model, view, precision=precision, strategy=strategy)
    got = dict(zip(d.segment_edges.tolist(), d.segments, strict=True))
    pts = oracle.exact_scene(model.vertices.tolist())
    errors, kept, dropped = [], 0, 0
    for j, (i0, i1) in enumerate(model.edges.tolist()):
        a, b = pts[i0], pts[i1]
        t = oracle.interval(view, a, b)
        if t is None:
            kept += j in got
            continue
        if j not in got:
            dropped += 1
            continue
        want = np.array([[float(c) for c in oracle.picture(view, oracle.point(a, b, s))]
                         for s in t])
        errors.append(float(dc.segment_distance(got[j][None], want[None])[0]))
    return max(errors), float(np.median(errors)), kept, dropped, len(errors)


def _cells(d: TradeDialog) -> list[list[str]]:
    t = d.table
    return [[t.item(i, j).text() for j in range(t.columnCount())] for i in range(t.rowCount())]


def test_the_table_grades_each_cell_against_exact_as_computed_here(win):
    d = _open(win)
    model, view = win.controller.shown, win.controller.state.view
    rows = _cells(d)
    assert [tuple(r[:2]) for r in rows] == [(s, p) for s in dc.STRATEGIES for p in dc.PRECISIONS]
    assert [d.table.horizontalHeaderItem(j).text() for j in range(d.table.columnCount())] == \
        list(tradedialog.COLUMNS)
    n = len(model.edges)
    for cells, r in zip(rows, d.trade.rows, strict=True):
        assert r.seconds > 0 and cells[2] != "—" and cells[3] == f"all {n} edges"
        if r.precision == "exact":
            assert cells[4:] == ["0 (reference)", "0 (reference)", "0", "0", f"{n} of {n}"]
            continue
        mx, med, kept, dropped, compared = _expected(model, view, r.precision, r.strategy)
        assert (r.max_error_mm, r.median_error_mm) == (mx, med)          # exactly
        assert cells[4:] == [f"{mx:.2e}", f"{med:.2e}", str(kept), str(dropped),
                             f"{compared} of {n}"]
    # float32 is off by some 1e-6 mm, float64 by some 1e-14: what the table says
    assert 1e-9 < d.trade.row("vertex", "float32").max_error_mm < 1e-3
    assert d.trade.row("vertex", "float64").max_error_mm < 1e-12
    assert f"all {n} edges" in d.summary.text() and "test scene" in d.summary.text()
    # the window's own arithmetic is the bold row, and its picture is untouched
    bold = [d.table.item(i, 0).font().bold() for i in range(d.table.rowCount())]
    assert bold == [False, True, False, False, False, False]      # vertex float64
    assert "vertex float64" in d.note.text()


def test_a_big_scene_is_compared_on_a_sample_and_the_dialog_says_how_many(win, monkeypatch):
    rng = np.random.default_rng(0)
    e = rng.integers(0, 3000, (6000, 2))
    m = dc.Model(rng.uniform(-1, 1, (3000, 3)) + [0, 0, 4], e[e[:, 0] != e[:, 1]])
    assert win.controller.show_model(m)
    monkeypatch.setattr(tradedialog, "DEFAULT_SAMPLE", 200)
    d = _open(win)
    m_edges = len(win.controller.shown.edges)
    assert len(d.trade.sample) == 200 and d.trade.sampled
    assert f"over 200 edges sampled uniformly from {m_edges:,}" in d.summary.text()
    exact = _cells(d)[2]
    assert exact[2].startswith("≈ ") and exact[3] == "200 sampled edges, scaled"
    # the errors are those of the sampled edges
    c = dc.compare_with_exact(win.controller.shown, dc.render(win.controller.shown,
                              win.controller.state.view, precision="float32"),
                              win.controller.state.view, d.trade.sample)
    assert d.trade.row("vertex", "float32").max_error_mm == c.max_error_mm


def test_the_plot_draws_the_tables_numbers(win):
    pytest.importorskip("matplotlib")
    d = _open(win)
    assert d.canvas is not None and d.plot_hint is None
    floor = tradedialog.plot_floor(d.trade)
    for s in dc.STRATEGIES:
        for which in ("max", "median"):
            line = d.lines[(s, which)]
            rows = [d.trade.row(s, p) for p in dc.PRECISIONS]
            want_x = [(r.max_error_mm if which == "max" else r.median_error_mm) or floor
                      for r in rows]
            assert list(line.get_xdata()) == want_x
            assert list(line.get_ydata()) == [r.seconds for r in rows]
    ax = d.figure.axes[0]
    assert ax.get_xscale() == ax.get_yscale() == "log"
    # exact is drawn at the floor, a decade below the smallest error
    assert floor < d.trade.row("vertex", "float64").median_error_mm / 9


def test_copy_as_csv_puts_every_row_on_the_clipboard_in_full(win):
    d = _open(win)
    QGuiApplication.clipboard().clear()
    d.copy_button.click()
    text = QGuiApplication.clipboard().text()
    assert text == d.trade.csv()
    rows = list(csv.DictReader(io.StringIO(text)))
    model, view = win.controller.shown, win.controller.state.view
    assert [(r["strategy"], r["precision"]) for r in rows] == [
        (s, p) for s in dc.STRATEGIES for p in dc.PRECISIONS]
    for r in rows:
        assert float(r["seconds"]) > 0 and r["estimated"] == "false" and r["refused"] == ""
        if r["precision"] == "exact":
            assert float(r["max_error_mm"]) == 0.0
            continue
        mx, med, kept, dropped, compared = _expected(model, view, r["precision"], r["strategy"])
        assert (float(r["max_error_mm"]), float(r["median_error_mm"])) == (mx, med)
        assert (int(r["wrongly_kept"]), int(r["wrongly_dropped"]), int(r["compared"])) == \
            (kept, dropped, compared)


@pytest.mark.parametrize("suffix", [".png", ".svg"])
def test_save_plot_writes_a_valid_file(win, tmp_path, monkeypatch, suffix):
    pytest.importorskip("matplotlib")
    d = _open(win)
    path = str(tmp_path / f"trade{suffix}")
    asked = []
    monkeypatch.setattr(dialogs, "ask_save_path",
                        lambda *a: asked.append(a[3:]) or path)
    d.save_button.click()
    assert asked == [("trade", tradedialog.PLOT_FILTER, ".png")]
    with open(path, "rb") as f:
        data = f.read()
    if suffix == ".png":
        assert data.startswith(b"\x89PNG\r\n\x1a\n") and len(data) > 10_000
        from PySide6.QtGui import QImage
        image = QImage(path)
        assert not image.isNull() and image.width() > 500
    else:
        root = ET.fromstring(data)
        assert root.tag.endswith("svg")
        ids = {el.get("id") for el in root.iter()}
        assert {"vertex max", "edge max", "vertex median", "edge median"} <= ids
    assert path in d.note.text()


def test_save_plot_refuses_another_suffix_and_an_unwritable_place(win, tmp_path, boxes):
    pytest.importorskip("matplotlib")
    d = _open(win)
    assert not d.save_plot(str(tmp_path / "trade.pdf"))
    assert not d.save_plot(str(tmp_path / "no such folder" / "trade.png"))
    assert [t for t, _ in boxes] == ["Save plot", "Save plot"]
    assert "must end in .png or .svg" in boxes[0][1]
    assert "Cannot write" in boxes[1][1] and "no such folder" in boxes[1][1]


def test_cancel_stops_the_measurement_and_measure_again_makes_it(win, monkeypatch):
    rng = np.random.default_rng(0)
    e = rng.integers(0, 20_000, (40_000, 2))
    m = dc.Model(rng.uniform(-1, 1, (20_000, 3)) + [0, 0, 4], e[e[:, 0] != e[:, 1]])
    assert win.controller.show_model(m)
    before = win.current_drawing()
    # every edge compared with exact: some 6 s at least, if nobody stopped it
    monkeypatch.setattr(tradedialog, "DEFAULT_SAMPLE", 40_000)
    monkeypatch.setattr(worker, "SHOW_AFTER_MS", 0)
    seen = {}

    def press_cancel_once_shown():
        d = win.findChild(TradeDialog)
        progress = None if d is None else d.runner.dialog
        if progress is not None and progress.isVisible() and d.runner.running:
            seen["value"] = progress.value()
            progress.findChild(QPushButton).click()          # as the user does
            poll.stop()
    poll = QTimer()
    poll.timeout.connect(press_cancel_once_shown)
    poll.start(50)
    d = _open(win)
    poll.stop()
    assert "value" in seen                        # it was shown, and Cancel pressed
    # how soon (within 10 s of the menu item) is bench/bench_responsive.py's
    assert d.trade is None and d.table.rowCount() == 0
    assert d.note.text() == "Cancelled: nothing measured."
    assert not d.copy_button.isEnabled() and not d.save_button.isEnabled()
    assert win.current_drawing() is before
    d.sample_box.setValue(50)
    d.runs_box.setValue(1)
    d.measure_button.click()
    assert d.trade is not None and len(d.trade.sample) == 50 and d.trade.runs == 1
    assert d.table.rowCount() == 6 and d.copy_button.isEnabled()
    # a second Tools ▸ Measure the trade raises the same dialog and measures again
    win.controls.trade_action.trigger()
    assert win.findChildren(TradeDialog) == [d]


@pytest.mark.parametrize("error, says", [
    # run from this checkout: what works here (durer itself is not on PyPI)
    (ImportError, ["<b>make run</b> installs it", f"{sys.executable} -m pip install matplotlib"]),
    # a broken install (a Qt binding it cannot use, say): said, and the table works
    (RuntimeError, ["The plot could not be made here (RuntimeError: broken matplotlib"]),
])
def test_without_matplotlib_the_dialog_shows_the_table_and_says_how_to_get_the_plot(
        win, monkeypatch, error, says):
    real = builtins.__import__

    def no_matplotlib(name, *args, **kwargs):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise error(f"broken matplotlib: {name!r}")
        return real(name, *args, **kwargs)
    monkeypatch.setattr(builtins, "__import__", no_matplotlib)
    for name in [n for n in sys.modules if n == "matplotlib" or n.startswith("matplotlib.")]:
        monkeypatch.delitem(sys.modules, name)
    d = _open(win)
    assert d.canvas is None and d.figure is None
    assert d.plot_hint is not None and d.plot_hint.isVisible()
    hint = d.plot_hint.text()
    assert all(part in hint for part in says), hint
    from PySide6.QtCore import Qt
    assert d.plot_hint.textInteractionFlags() & Qt.TextInteractionFlag.TextSelectableByMouse
    assert d.table.rowCount() == 6 and d.copy_button.isEnabled()
    assert not d.save_button.isEnabled()


def test_the_plot_hint_names_what_works_where_durer_runs(tmp_path):
    # a checkout (python main.py, make run) has make run; an installed copy has pip,
    # for the very Python that runs it; neither names a 'durer' on PyPI, which is
    # not there to install
    assert tradedialog.is_checkout(ROOT)
    assert not tradedialog.is_checkout(str(tmp_path))
    here = tradedialog.plot_hint(True, "/opt/py/bin/python3")
    there = tradedialog.plot_hint(False, "/opt/py/bin/python3")
    assert "<b>make run</b>" in here and "make run" not in there
    for hint in (here, there):
        assert "<b>/opt/py/bin/python3 -m pip install matplotlib</b>" in hint
        assert "durer[plot]" not in hint
    assert "'.[plot]'" in there
    spaced = tradedialog.plot_hint(False, "C:/Program Files/Python/python.exe")
    assert '<b>"C:/Program Files/Python/python.exe" -m pip install matplotlib</b>' in spaced


def test_importing_the_app_and_opening_the_window_does_not_import_matplotlib():
    code = ("import sys\n"
            "from PySide6.QtWidgets import QApplication\n"
            "app = QApplication([])\n"
            "import durer_core as dc\n"
            "from app.window import MainWindow\n"
            "w = MainWindow.from_model(dc.cube())\n"
            "w.show(); app.processEvents()\n"
            "print('before', 'matplotlib' in sys.modules)\n"
            "w.trade_dialog(); app.processEvents()\n"
            "try:\n"
            "    import matplotlib  # noqa: F401\n"
            "    installed = True\n"
            "except ImportError:\n"
            "    installed = False\n"
            "print('after', installed and 'matplotlib.backends.backend_qtagg' in sys.modules,"
            " installed)\n")
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, env=env, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.split("\n")
    assert "before False" in lines
    # and the dialog does import it, where it is installed: the check above can fail
    assert "after True True" in lines or "after False False" in lines
