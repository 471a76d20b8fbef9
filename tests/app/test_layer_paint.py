"""What the array layer paints: skipping off-screen segments changes no pixel, and the
light look exports as 0.1 mm lines and 0.3 mm dots."""

import numpy as np
import pytest
from PySide6.QtGui import QColor, QImage

import durer_core as dc
from app import style
from app.export import export_picture
from app.graphpaper import GraphPaper

from .test_layers import grid_model


@pytest.fixture
def big_paper(qtbot):
    p = GraphPaper()
    qtbot.addWidget(p)
    p.resize(640, 520)
    p.show()
    qtbot.waitExposed(p)
    m = grid_model(80).rotated("xz", 0.3)
    p.show_drawing(dc.render(m, dc.View()), m)
    p.fit_picture()
    return p


def _grab(paper) -> QImage:
    paper.viewport().repaint()
    return paper.viewport().grab().toImage()


@pytest.mark.slow
@pytest.mark.parametrize("zoom", [1.0, 10.0])
@pytest.mark.parametrize("look", ["book", "light"])
def test_skipping_what_is_off_screen_changes_no_pixel(big_paper, monkeypatch, zoom, look):
    big_paper.set_style(look)
    big_paper.zoom_by(zoom)
    layer = big_paper.layer
    culled = _grab(big_paper)
    seen = []
    original = type(layer)._lines_in

    def everything(self, exposed):
        seen.append(len(original(self, exposed)))
        return self._lines
    monkeypatch.setattr(type(layer), "_lines_in", everything)
    full = _grab(big_paper)
    assert seen, "the segments were not painted"
    if zoom > 1:
        assert seen[-1] < layer.n_segments        # zoomed in, most of them are skipped
    assert culled == full


def _count(img: QImage, color: QColor, tol: int = 40) -> int:
    # the converted image must outlive the view of its pixels (constBits does not keep
    # it alive: once freed memory is unmapped, app/components/memory.py, the view reads nothing)
    rgb = img.convertToFormat(QImage.Format.Format_RGB32)
    a = np.frombuffer(rgb.constBits(), np.uint8).reshape(img.height(), img.width(),
                                                           4)[:, :, :3].astype(int)
    want = np.array([color.blue(), color.green(), color.red()])
    return int((np.abs(a - want).max(axis=2) <= tol).sum())


@pytest.mark.slow
def test_the_light_look_exports_thin_lines_and_small_dots(big_paper, tmp_path):
    book, light = tmp_path / "book.png", tmp_path / "light.png"
    big_paper.set_style("book")
    export_picture(big_paper, str(book))
    big_paper.set_style("light")
    export_picture(big_paper, str(light))
    b, lt = QImage(str(book)), QImage(str(light))
    # the book's plum dots are gone (but for antialiased edges of the small dark ones),
    # the light look's green is there
    plum = _count(b, style.DOT_FILL, 10)
    assert plum > 1000 and _count(lt, style.DOT_FILL, 10) < plum / 100
    # without the dots: 0.1 mm lines at 10 px per mm cover far less paper than the
    # book's 0.6 mm ones
    big_paper.set_dots_visible(False)
    export_picture(big_paper, str(light))
    big_paper.set_style("book")
    export_picture(big_paper, str(book))
    thin = _count(QImage(str(light)), style.SEGMENT_LIGHT)
    thick = _count(QImage(str(book)), style.SEGMENT_COLOR)
    assert 1000 < thin < thick / 3


@pytest.mark.slow
def test_the_status_bar_says_when_the_light_look_leaves_the_dots_out(qtbot):
    from app.window import MainWindow
    w = MainWindow.from_model(grid_model(230))              # 52 900 dots
    qtbot.addWidget(w)
    assert "52,900 dots not drawn" in w.status.counts.text()
    w.controls.style_actions["light"].trigger()             # asked for: all of them
    assert w.paper.layer.dots_drawn()
    assert "52,900 dots ·" in w.status.counts.text()
    w.controls.style_actions["auto"].trigger()
    assert "52,900 dots not drawn" in w.status.counts.text()
