"""The window's size: the first window fits the screen, and Fit is a mode across resizes."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QRect, QSize

from app.window import DEFAULT_SIZE, fit_rect, fit_size

from .conftest import make_window as make


# -- the first window fits the screen ---------------------------------------------------
def test_the_first_size_leaves_room_for_the_frame_on_small_screens():
    assert fit_size(DEFAULT_SIZE, QSize(1920, 1080)) == DEFAULT_SIZE
    small = fit_size(DEFAULT_SIZE, QSize(1366, 768 - 27))          # minus a panel
    assert small.width() == 1100 and small.height() <= 768 - 27 - 40
    # 1600 x 1000 at QT_SCALE_FACTOR=1.5 is a 1067 x 667 logical screen
    scaled = fit_size(DEFAULT_SIZE, QSize(1067, 667))
    assert scaled.width() <= 1067 - 16 and scaled.height() <= 667 - 48


def test_a_frame_off_the_screen_is_moved_in_and_shrunk_only_when_too_big():
    avail = QRect(0, 27, 1366, 741)
    assert fit_rect(QRect(10, 40, 800, 600), avail) == QRect(10, 40, 800, 600)
    assert fit_rect(QRect(900, 500, 800, 600), avail) == QRect(566, 168, 800, 600)
    assert fit_rect(QRect(0, 0, 1116, 868), avail) == QRect(0, 27, 1116, 741)


def test_the_window_fits_the_available_geometry(qtbot):
    w = make(qtbot)
    avail = w.screen().availableGeometry()
    assert avail.contains(w.frameGeometry())
    assert w.statusBar().isVisible()
    assert w.rect().contains(w.statusBar().geometry())


# -- Fit is a mode -------------------------------------------------------------------------
def _fitted(paper) -> bool:
    r, vp = paper.picture_rect(), paper.viewport().rect()
    return paper.px_per_mm() == pytest.approx(min(vp.width() / r.width(),
                                                  vp.height() / r.height()))


@pytest.mark.slow
def test_the_first_window_is_fitted_and_stays_so_when_resized(qtbot):
    w = make(qtbot)
    qtbot.waitUntil(lambda: _fitted(w.paper))
    assert w.paper.is_fitting()
    for size in ((700, 480), (1300, 900), (1024, 700)):     # smaller, "maximized", back
        w.resize(*size)
        qtbot.waitUntil(lambda size=size: w.width() == size[0])
        assert _fitted(w.paper), size
    w.paper.zoom_by(1.25)                                          # the user's zoom holds
    k = w.paper.px_per_mm()
    w.resize(800, 600)
    qtbot.waitUntil(lambda: w.width() == 800)
    assert w.paper.px_per_mm() == pytest.approx(k)
    w.controls.fit_action.trigger()                          # Ctrl+0: the mode again
    w.resize(1000, 650)
    qtbot.waitUntil(lambda: w.width() == 1000)
    assert _fitted(w.paper)
