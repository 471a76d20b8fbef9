"""The haloed layer of an unchanged drawing is kept (issue 27, item 1): a repaint, or
a hover's repaint of a part of the view, draws the kept image, bit for bit what a
fresh paint draws; a new view, pen or drawing paints afresh."""


import numpy as np
import pytest
from PySide6.QtCore import QRect
from PySide6.QtGui import QImage

from app import layers
from app.window import MainWindow

from ..scenes import generate


@pytest.fixture
def haloed(qtbot, monkeypatch):
    w = MainWindow.from_model(generate.bowl(3000))
    w.controller.set_option("halo", True)
    qtbot.addWidget(w)
    w.resize(640, 520)
    w.show()
    qtbot.waitExposed(w)
    w.paper.fit_picture()
    calls = []
    real = layers.ArrayLayer._draw_haloed

    def counted(*args, **kw):
        calls.append(1)
        return real(*args, **kw)
    monkeypatch.setattr(layers.ArrayLayer, "_draw_haloed", staticmethod(counted))
    w.paper.viewport().repaint()
    return w, calls


def _pixels(w) -> np.ndarray:
    img = w.paper.viewport().grab().toImage().convertToFormat(QImage.Format.Format_RGB32)
    return np.frombuffer(img.constBits(), np.uint32, count=img.width() * img.height()).copy()


def test_a_repaint_of_an_unchanged_drawing_draws_the_kept_layer(haloed):
    w, calls = haloed
    first = _pixels(w)
    n = len(calls)
    for _ in range(3):
        w.paper.viewport().repaint()
    w.paper.viewport().repaint(QRect(100, 80, 60, 50))        # a hover's part of it
    assert len(calls) == n
    assert np.array_equal(_pixels(w), first)


def test_the_kept_layer_is_what_a_fresh_paint_draws(haloed):
    w, calls = haloed
    w.paper.viewport().repaint(QRect(100, 80, 60, 50))
    kept = _pixels(w)
    w.paper.layer._halo_image = None                          # paint afresh
    fresh = _pixels(w)
    assert np.array_equal(kept, fresh)


@pytest.mark.parametrize("change", ["zoom", "rotate", "style", "fast"])
def test_a_new_view_drawing_or_pen_paints_afresh(haloed, change):
    w, calls = haloed
    n = len(calls)
    if change == "zoom":
        w.paper._set_px_per_mm(w.paper.px_per_mm() * 2)
    elif change == "rotate":
        assert w.rotate_step(+1)
    elif change == "style":
        w.paper.set_style("book")
    else:
        w.paper.layer.set_fast(True)
    w.paper.viewport().repaint()
    assert len(calls) == n + 1
    got = _pixels(w)
    w.paper.layer._halo_image = None
    assert np.array_equal(got, _pixels(w))
