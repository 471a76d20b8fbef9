"""Fixtures and helpers for the window's tests: the user's settings never get touched;
a window (make_window, `window`), a paper (`paper`), a controller's announcements
(listen) and the shipped models (MODELS) for every file."""

import pytest
from PySide6.QtCore import QPoint, QRect, QSettings
from PySide6.QtWidgets import QApplication, QLabel

from app import settings as prefs

from ..scenes import MODELS, ROOT  # noqa: F401 - the tree's paths, for every window test


@pytest.fixture(autouse=True)
def isolated_settings(tmp_path_factory, monkeypatch):
    """Point every QSettings (our INI store and the default format) at a fresh folder,
    and make sure the test starts with no recent files, no last folder, no prefs."""
    folder = tmp_path_factory.mktemp("settings")
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    for scope in (QSettings.Scope.UserScope, QSettings.Scope.SystemScope):
        QSettings.setPath(QSettings.Format.IniFormat, scope, str(folder))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(folder))   # for subprocesses
    s = prefs.settings()
    assert s.fileName().startswith(str(folder)), s.fileName()
    s.clear()
    yield folder
    s.clear()


# -- shared helpers -----------------------------------------------------------------
import numpy as np  # noqa: E402

import durer_core as dc  # noqa: E402


def write_tagged(path, vertices, edges, name="test model"):
    """Write a model in the book's tagged format (by hand, so a test of the window does
    not depend on dc.save_model)."""
    lines = [f"name: {name}", f"nVerts: {len(vertices)}", "vertTable:"]
    lines += [f"{i} {x!r} {y!r} {z!r}" for i, (x, y, z) in enumerate(vertices)]
    lines += [f"nEdges: {len(edges)}", "edgeTable:"]
    lines += [f"{j} {a} {b}" for j, (a, b) in enumerate(edges)]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return str(path)


def centred_cube(side=2.0):
    """The cube's edges on vertices centred on the origin, i.e. on the eye."""
    c = dc.cube()
    v = (c.vertices - c.bounding_box_center()) * side
    return v.tolist(), c.edges.tolist()


@pytest.fixture
def boxes(monkeypatch):
    """Record message boxes (title, text) instead of showing them."""
    from app import wrapping
    shown = []
    # every refusal box of the window goes through wrapping.show_error
    monkeypatch.setattr(wrapping, "show_error",
                        lambda parent, title, text: shown.append((title, text)))
    return shown


def listen(c) -> list:
    """Every announcement the controller `c` makes from now on, in order."""
    events: list = []
    c.subscribe(events.append)
    return events


def make_window(qtbot, model=None, *, persist: bool = False, width: int | None = None,
                height: int = 700):
    """A window shown and exposed: the book's cube, or `model` as if opened from a
    file; with `persist` it reads and writes the (isolated) settings; `width` x `height`
    when a width is given."""
    from app.window import MainWindow
    w = MainWindow(persist=persist) if model is None else MainWindow.from_model(model)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    if width is not None:
        w.resize(width, height)
        qtbot.waitUntil(lambda: w.width() == width)
    QApplication.processEvents()
    return w


def type_step(qtbot, w, text: str) -> None:
    """Type `text` into the window's step box and press Return."""
    from PySide6.QtCore import Qt
    box = w.controls.step_box
    box.setFocus()
    box.lineEdit().selectAll()
    qtbot.keyClicks(box.lineEdit(), text)
    qtbot.keyClick(box.lineEdit(), Qt.Key.Key_Return)


@pytest.fixture
def paper(qtbot):
    """A GraphPaper, 640 x 520 and shown, with the book's cube drawn and fitted."""
    from app.graphpaper import GraphPaper
    p = GraphPaper()
    qtbot.addWidget(p)
    p.resize(640, 520)
    p.show()
    qtbot.waitExposed(p)
    m = dc.cube()
    p.show_drawing(dc.render(m, dc.View()), m)
    p.fit_picture()
    return p


@pytest.fixture
def window(qtbot):
    from app.window import MainWindow
    w = MainWindow()
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    yield w
    w.player.stop()


def max_diff(d1, d2) -> float:
    """Largest difference between two Drawings, which must show the same items."""
    assert np.array_equal(d1.dot_vertices, d2.dot_vertices)
    assert np.array_equal(d1.segment_edges, d2.segment_edges)
    assert np.array_equal(d1.segment_clipped, d2.segment_clipped)
    parts = [np.abs(d1.dots - d2.dots).ravel(), np.abs(d1.segments - d2.segments).ravel()]
    return float(np.concatenate(parts + [np.zeros(1)]).max())


# -- what several window tests read off a window --------------------------------------
def checked(w) -> list[str]:
    """The precisions ticked in View > Arithmetic."""
    return [p for p, a in w.controls.precision_actions.items() if a.isChecked()]


def shown_text(label: QLabel) -> str:
    """What a field paints (its text() is the whole text)."""
    return QLabel.text(label)


def fields(w) -> dict:
    s = w.status
    return {"counts": s.counts, "timing": s.timing, "rotation": s.rotation,
            "placement": s.placement, "cursor": s.cursor}


def geometries(w) -> dict[str, QRect]:
    QApplication.processEvents()
    return {k: QRect(f.mapTo(w, QPoint()), f.size()) for k, f in fields(w).items()}
