"""Fixtures for the window's tests: the user's settings never get touched."""

import pytest
from PySide6.QtCore import QSettings

from app import settings as prefs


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
