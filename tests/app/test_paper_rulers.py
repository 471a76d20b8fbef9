"""The paper: rulers and numbers at every zoom, big pictures, and zooming by keys."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QPointF
from PySide6.QtGui import QImage, QKeySequence

import durer_core as dc
from app import graphpaper as gp
from app import paper as paper_mod
from app import style
from app.export import export_picture

from .conftest import make_window as make


# -- the paper at about 30 px per mm ------------------------------------------------------
def test_numbers_every_5_mm_from_about_30_px_per_mm():
    from app import paper
    assert paper._label_step(25.0, paper.SCREEN.font_px) == 10.0
    assert paper._label_step(30.0, paper.SCREEN.font_px) == 5.0


def test_the_1_mm_lines_stand_out_from_the_paper():
    from app import style
    c, p = style.GRID_1MM, style.PAPER
    a = c.alphaF()
    seen = [a * x + (1 - a) * y for x, y in ((c.red(), p.red()), (c.green(), p.green()),
                                              (c.blue(), p.blue()))]
    assert max(abs(s - y) for s, y in zip(seen, (p.red(), p.green(), p.blue()), strict=True)) >= 30


def _paper_marks_and_labels(ppm, centre, size=(400, 300), scale=100.0):
    """The label boxes and the arrowheads' and letters' boxes (device px) of the paper
    at `ppm` px per mm, the viewport of `size` centred on `centre` (scene mm)."""
    from PySide6.QtCore import QRectF
    from PySide6.QtGui import QFontMetricsF, QImage, QPainter, QTransform

    from app import paper
    w, h = size
    frame = QRectF(centre[0] - w / 2 / ppm, centre[1] - h / 2 / ppm, w / ppm, h / ppm)
    t = QTransform(ppm, 0, 0, -ppm, -frame.left() * ppm, frame.bottom() * ppm)
    img = QImage(w, h, QImage.Format.Format_ARGB32)
    p = QPainter(img)
    p.setWorldTransform(t)
    look = paper.SCREEN
    fm = QFontMetricsF(paper._label_font(look))
    labels = [(text, QRectF(x, y - fm.ascent(), fm.horizontalAdvance(text), fm.height()))
              for _, x, y, text in paper._label_rows(p, frame, ppm, scale, look)]
    p.end()
    lfm = QFontMetricsF(paper._letter_font(look))
    marks = [a.boundingRect() for a in paper._arrowheads(t, scale, look)]
    marks += [QRectF(o.x(), o.y() - lfm.ascent(), lfm.horizontalAdvance(c), lfm.height())
              for o, c in paper._letters(t, scale, look)]
    return labels, marks


@pytest.mark.parametrize("ppm", [1.5, 2.0, 2.5, 3.0, 4.0, 6.5, 9.0, 12.0, 15.0, 20.0, 27.0, 30.0, 33.0,
                                 45.0, 60.0, 100.0, 250.0])
@pytest.mark.parametrize("centre", [(108, 0), (110, 0), (0, 108), (0, 110), (100, 100),
                                    (50, 50)])
def test_numbers_stay_clear_of_the_arrowheads_and_letters(qapp, ppm, centre):
    # the issue: at about 30 px per mm "110" hid under the arrows and the X/Y letters
    labels, marks = _paper_marks_and_labels(ppm, centre)
    assert len(marks) == 4
    for text, box in labels:
        hit = [m for m in marks if box.intersects(m)]
        assert not hit, (text, box, hit)


def test_numbers_beside_the_axes_clear_half_an_arrowhead():
    # below the x axis and left of the y axis, a number starts beyond the arrowhead's
    # half width, so one beside the arrow's shaft is never under the arrowhead
    from app import paper
    assert paper._label_gap(paper.SCREEN) > paper._arrow_size(paper.SCREEN)[1]


# -- big pictures -----------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("scale", [1000.0, 1e6, 1e9])
def test_big_pictures_fit_and_the_paper_reaches_past_them(qtbot, scale):
    w = make(qtbot)
    assert w.controller.set_view(dc.View(scale=scale))
    w.paper.fit_picture()
    r = w.paper.picture_rect()
    assert -r.left() == pytest.approx(0.14 * scale)                # margin follows scale
    assert w.paper.sceneRect().contains(r)
    assert w.paper.sceneRect().width() >= 8 * scale
    vp = w.paper.viewport().rect()
    shown = w.paper._visible_rect()
    px = 2 / w.paper.px_per_mm()                                   # scroll bars are ints
    assert shown.contains(r.adjusted(px, px, -px, -px))           # Fit shows it all
    assert w.paper.px_per_mm() == pytest.approx(
        min(vp.width(), vp.height()) / r.width(), rel=1e-6)
    # dots and segments grow with the picture: a dot is 1.5 % of the side, as in the book
    r = 1.5 * scale / 100
    x, y = w.current_drawing().dots[0]
    assert w.paper.layer.tooltip_at(QPointF(x + 0.9 * r, y)).startswith("vertex ")
    assert not (w.paper.layer.tooltip_at(QPointF(x + 1.1 * r, y)) or "").startswith("vertex ")


def test_margin_keeps_its_minimum_for_small_pictures():
    assert paper_mod.margin_mm(100) == 14.0 and paper_mod.margin_mm(10) == 14.0
    assert paper_mod.margin_mm(1000) == pytest.approx(140.0)


def _plum(c):
    return abs(c.red() - style.DOT_FILL.red()) < 25 and abs(c.green() - style.DOT_FILL.green()) \
        < 25 and abs(c.blue() - style.DOT_FILL.blue()) < 25


@pytest.mark.slow
def test_export_of_a_1000_mm_picture_is_the_book_figure_enlarged(qtbot, tmp_path):
    w = make(qtbot)
    w.controller.set_view(dc.View(scale=1000))
    out = tmp_path / "big.png"
    export_picture(w.paper, str(out))
    img = QImage(str(out))
    assert img.width() == img.height() == 4000                     # 1280 mm at 3.125 px/mm
    ppm = 4000 / 1280
    # the cube's dot at (700, 300) mm has a 15 mm radius: plum 10 mm from its centre
    d = w.current_drawing().dots[0]
    cx, cy = (d[0] + 140) * ppm, (1140 - d[1]) * ppm
    assert _plum(img.pixelColor(round(cx + 10 * ppm), round(cy)))
    # the grid is the book's at ten times the size: 10 mm lines, no 1 mm mesh (the
    # paper between two 10 mm lines is plain)
    row = round((1140 - 502.7) * ppm)
    xs = range(round((140 + 500.6) * ppm), round((140 + 504.4) * ppm))
    paper_px = sum(1 for x in xs if img.pixelColor(x, row).lightnessF()
                   > style.PAPER.lightnessF() - 0.02)
    assert paper_px >= 0.9 * len(xs)


# -- zoom --------------------------------------------------------------------------------
@pytest.mark.slow
def test_ctrl_equals_zooms_in(qtbot):
    w = make(qtbot)
    keys = [k.toString(QKeySequence.SequenceFormat.PortableText)
            for k in w.controls.zoom_in_action.shortcuts()]
    assert "Ctrl+=" in keys and "Ctrl++" in keys


def _label_pixels(img) -> int:
    c = style.LABEL
    return sum(1 for x in range(0, img.width(), 1) for y in range(0, img.height(), 2)
               if abs(img.pixelColor(x, y).red() - c.red()) < 20
               and abs(img.pixelColor(x, y).green() - c.green()) < 20
               and abs(img.pixelColor(x, y).blue() - c.blue()) < 20)


@pytest.mark.slow
def test_at_the_highest_zoom_the_paper_still_has_numbers(qtbot):
    w = make(qtbot)
    w.paper.centerOn(30.3, 30.3)
    w.paper.zoom_by(1e6)
    assert w.paper.px_per_mm() == gp.MAX_PX_PER_MM
    w.paper.centerOn(30.3, 30.3)
    assert _label_pixels(w.paper.viewport().grab().toImage()) > 20
    assert paper_mod._label_step(gp.MAX_PX_PER_MM, 11.0) < 1
    assert paper_mod._label_step(gp.PX_PER_MM * 2, 11.0) == 10      # the book's 10 mm
