"""A haloed click at 1e6 edges holds one halo plan, not two, and paints once (issue 27,
item 1, the window's side): while the new plan is made on the worker the old picture
lets its plan and the layer's arrays go, and the canvas keeps its old frame unpainted."""

import gc
import time
import weakref

import numpy as np
import pytest
from PySide6.QtCore import QTimer
from PySide6.QtGui import QImage

import durer_core as dc
from app.components import controller as controller_module
from app.window import MainWindow

from ..scenes import generate


@pytest.fixture
def haloed(qtbot, monkeypatch):
    monkeypatch.setattr(controller_module, "SLOW_EDGES", 0)     # every render on the worker
    w = MainWindow.from_model(generate.bowl(3000))
    w.controller.set_option("halo", True)
    qtbot.addWidget(w)
    w.resize(640, 520)
    w.show()
    qtbot.waitExposed(w)
    w.paper.fit_picture()
    w.paper.viewport().repaint()           # the layer holds its halo arrays
    return w


def _pixels(w) -> np.ndarray:
    img = w.paper.viewport().grab().toImage().convertToFormat(QImage.Format.Format_RGB32)
    return np.frombuffer(img.constBits(), np.uint32, count=img.width() * img.height()).copy()


def _watch(monkeypatch, on_new_plan):
    real = dc.Halo

    class Watched(real):
        def __init__(self, drawing):
            on_new_plan()
            super().__init__(drawing)
    monkeypatch.setattr(dc, "Halo", Watched)


@pytest.mark.slow
def test_the_old_plan_is_gone_while_the_new_one_is_made(haloed, monkeypatch):
    old = weakref.ref(haloed.controller.picture.halo)
    alive = []

    def check():
        gc.collect()
        alive.append(old() is not None)
    _watch(monkeypatch, check)
    assert haloed.rotate_step(+1)
    assert alive == [False]
    assert haloed.controller.picture.halo is not None     # the new one, with the picture


@pytest.mark.slow
def test_the_canvas_is_not_repainted_while_the_job_runs(haloed, monkeypatch, qtbot):
    paints = []
    haloed.paper.painted.connect(paints.append)
    seen = {}

    def slow():
        seen["before"] = len(paints)
        time.sleep(0.4)                # the event loop runs; the dialog may show
        seen["after"] = len(paints)
    _watch(monkeypatch, slow)
    QTimer.singleShot(20, haloed.paper.viewport().update)     # asks for a repaint meanwhile
    assert haloed.rotate_step(+1)
    assert seen["after"] == seen["before"]
    qtbot.waitUntil(lambda: len(paints) > seen["after"])      # then the new picture, once


@pytest.mark.slow
def test_a_refused_render_after_the_release_still_paints_the_old_halos(haloed, monkeypatch):
    want = _pixels(haloed)

    def refuse():
        raise ValueError("no")
    _watch(monkeypatch, refuse)
    before = haloed.current_drawing()
    assert not haloed.rotate_step(+1)
    assert haloed.current_drawing() is before
    monkeypatch.undo()
    assert np.array_equal(_pixels(haloed), want)          # the plan made again, the same


@pytest.mark.slow
def test_the_title_changes_with_the_picture_not_before(haloed, tmp_path):
    """Opening another file: by the time the title names it, its picture is painted."""
    path = tmp_path / "other.durer"
    dc.save_model(generate.grid(2000), str(path))
    seen = []
    haloed.paper.painted.connect(lambda s: seen.append(("paint", haloed.paper.layer.drawing)))
    haloed.windowTitleChanged.connect(lambda t: seen.append(("title", t)))
    assert haloed.open_model(str(path))
    title = next(i for i, (kind, x) in enumerate(seen) if kind == "title" and "other.durer" in x)
    new = haloed.current_drawing()
    assert any(kind == "paint" and x is new for kind, x in seen[:title])   # painted first
