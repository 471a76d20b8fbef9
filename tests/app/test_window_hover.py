"""Hovering the paper: a tooltip refreshed with the drawing, and a moved model's tooltips."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QEvent, QPointF
from PySide6.QtWidgets import QApplication, QToolTip

import durer_core as dc

from .conftest import centred_cube
from .conftest import make_window as make


# -- a stale tooltip --------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.qt_log_ignore("This plugin does not support raise")
def test_a_new_drawing_refreshes_or_hides_the_papers_tooltip(qtbot, monkeypatch):
    w = make(qtbot)
    paper = w.paper
    dot = QPointF(*w.current_drawing().dots[0])
    where = paper.viewport().mapToGlobal(paper.mapFromScene(dot))
    monkeypatch.setattr("app.graphpaper.QCursor.pos", staticmethod(lambda: where))
    from PySide6.QtGui import QHelpEvent
    QApplication.sendEvent(paper.viewport(), QHelpEvent(
        QEvent.Type.ToolTip, paper.viewport().mapFromGlobal(where), where))
    first = paper.item_tooltip_at(dot)
    assert QToolTip.isVisible() and QToolTip.text() == first
    w.rotate_step(+1)                          # the dot moves away from the mouse
    now = paper.item_tooltip_at(paper.scene_at(QPointF(paper.viewport().mapFromGlobal(where))))
    if now is None:
        assert not QToolTip.isVisible() or QToolTip.text() != first
    else:
        assert QToolTip.text() == now != first


# -- tooltips of a moved model give the file's coordinates too ------------------------
@pytest.mark.slow
def test_tooltip_of_a_placed_model_gives_the_file_coordinates(qtbot):
    v, e = centred_cube(1.0)
    w = make(qtbot)
    assert w.controller.show_model(dc.Model(v, e, name="centred"))     # placed
    d = w.current_drawing()
    i = int(d.dot_vertices[0])
    tip = w.paper.item_tooltip_at(QPointF(*d.dots[0]))
    file = ", ".join(f"{c:g}" for c in v[i])
    shown = w.controller.shown.vertices[i]
    assert f"(file: {file})" in tip
    assert f"{shown[2]:g}" in tip                     # the moved z comes first
    # the cube, not moved, has no "file:" part
    assert w.controller.show_model(dc.cube())
    assert "file:" not in w.paper.item_tooltip_at(QPointF(*w.current_drawing().dots[0]))
