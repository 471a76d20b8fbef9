"""GraphPaper: mm with y up, zoom and pan, fit and true scale, pixels where the core
says the cube's edges are."""

import math

import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QColor, QHelpEvent, QMouseEvent, QWheelEvent
from PySide6.QtWidgets import QApplication, QToolTip

import durer_core as dc
from app import graphpaper as gp_module
from app import style
from app.graphpaper import FALLBACK_DPI, PX_PER_MM, GraphPaper, sane_dpi


def _vp(paper, x, y) -> QPointF:
    """Viewport pixel (float) of scene mm (x, y)."""
    return paper.viewportTransform().map(QPointF(x, y))


def _image(paper):
    QApplication.processEvents()
    return paper.viewport().grab().toImage()


def _close(c: QColor, ref: QColor, tol=40) -> bool:
    return max(abs(c.red() - ref.red()), abs(c.green() - ref.green()),
               abs(c.blue() - ref.blue())) <= tol


def _pixel(img, p: QPointF) -> QColor:
    return img.pixelColor(math.floor(p.x()), math.floor(p.y()))


def test_scene_is_mm_with_y_up_at_96_dpi_on_zoom_1(qtbot):
    p = GraphPaper()
    qtbot.addWidget(p)
    p.resize(400, 300)
    assert p.px_per_mm() == pytest.approx(96 / 25.4)
    a, b, c = _vp(p, 10, 20), _vp(p, 20, 20), _vp(p, 10, 30)
    assert b.x() - a.x() == pytest.approx(10 * PX_PER_MM)       # x right
    assert b.y() == pytest.approx(a.y())
    assert c.y() - a.y() == pytest.approx(-10 * PX_PER_MM)      # y up: smaller pixel row
    assert c.x() == pytest.approx(a.x())
    # scene_at inverts the mapping without rounding to pixels.
    s = p.scene_at(QPointF(123.25, 77.5))
    back = _vp(p, s.x(), s.y())
    assert (back.x(), back.y()) == pytest.approx((123.25, 77.5), abs=1e-9)


def test_fit_shows_the_picture_square_and_its_margin(paper):
    r = paper.picture_rect()
    assert (r.left(), r.top(), r.width()) == pytest.approx((-14, -14, 128))
    vp = paper.viewport().rect()
    k = paper.px_per_mm()
    assert k == pytest.approx(min(vp.width(), vp.height()) / r.width())
    tl, br = _vp(paper, r.left(), r.bottom()), _vp(paper, r.right(), r.top())
    assert -1 <= tl.x() and br.x() <= vp.width() + 1
    assert -1 <= tl.y() and br.y() <= vp.height() + 1
    # It fills the narrower way (height here) and is centred the other way.
    assert br.y() - tl.y() == pytest.approx(vp.height(), abs=1)
    assert (tl.x() + br.x()) / 2 == pytest.approx(vp.width() / 2, abs=1)


def test_fit_follows_the_drawings_scale(paper):
    m = dc.cube()
    paper.show_drawing(dc.render(m, dc.View(scale=200)), m)
    assert paper.picture_rect().width() == pytest.approx(200 * 1.28)     # 14 % margins
    paper.fit_picture()
    assert paper.px_per_mm() == pytest.approx(paper.viewport().height() / 256)


def _fitted(paper) -> bool:
    """The picture square with its margin fills the viewport the narrow way, centred."""
    r, vp = paper.picture_rect(), paper.viewport().rect()
    k = min(vp.width() / r.width(), vp.height() / r.height())
    c = _vp(paper, r.center().x(), r.center().y())
    return (paper.px_per_mm() == pytest.approx(k)
            and abs(c.x() - vp.width() / 2) <= 1 and abs(c.y() - vp.height() / 2) <= 1)


def test_fit_is_a_mode_that_holds_across_resizes(paper, qtbot):
    """Issue 25: after Fit a smaller window (700 x 480) or a bigger one (maximize)
    still shows the whole picture, re-fitted in the resize event itself."""
    assert paper.is_fitting() and _fitted(paper)
    for w, h in ((700, 480), (300, 260), (1300, 900)):
        paper.resize(w, h)
        qtbot.waitUntil(lambda w=w: paper.width() == w)
        assert paper.is_fitting() and _fitted(paper), (w, h)


def test_a_new_paper_starts_in_the_fit_mode(qtbot):
    p = GraphPaper()
    qtbot.addWidget(p)
    p.resize(500, 400)
    p.show()
    qtbot.waitExposed(p)
    assert p.is_fitting() and _fitted(p)


@pytest.mark.parametrize("how", ["zoom_by", "true_scale", "wheel", "drag"])
def test_zooming_or_panning_leaves_the_fit_mode_and_fit_returns_to_it(paper, qtbot, how):
    if how == "zoom_by":
        paper.zoom_by(1.25)
    elif how == "true_scale":
        paper.true_scale()
    elif how == "wheel":
        _wheel(paper, QPointF(151.0, 97.0), 120)
    else:
        left = Qt.MouseButton.LeftButton
        _mouse(paper, QEvent.Type.MouseButtonPress, QPointF(300, 200), left)
        _mouse(paper, QEvent.Type.MouseMove, QPointF(340, 180), left)
        _mouse(paper, QEvent.Type.MouseButtonRelease, QPointF(340, 180),
               Qt.MouseButton.NoButton)
    assert not paper.is_fitting()
    k, centre = paper.px_per_mm(), paper.scene_at(QPointF(paper.viewport().rect().center()))
    paper.resize(700, 480)
    qtbot.waitUntil(lambda: paper.width() == 700)
    # the user's zoom is kept; the resize anchor keeps the middle of the view
    assert paper.px_per_mm() == pytest.approx(k) and not _fitted(paper)
    assert paper.scene_at(QPointF(paper.viewport().rect().center())).x() == \
        pytest.approx(centre.x(), abs=2 / k)
    paper.fit_picture()
    assert paper.is_fitting() and _fitted(paper)
    paper.resize(640, 520)
    qtbot.waitUntil(lambda: paper.width() == 640)
    assert _fitted(paper)


def test_a_click_without_a_drag_keeps_the_fit_mode(paper):
    left = Qt.MouseButton.LeftButton
    _mouse(paper, QEvent.Type.MouseButtonPress, QPointF(300, 200), left)
    _mouse(paper, QEvent.Type.MouseButtonRelease, QPointF(300, 200), Qt.MouseButton.NoButton)
    assert paper.is_fitting()


def test_true_scale_10_mm_measure_10_mm(paper):
    screen = paper.screen()
    dpi = sane_dpi(screen.physicalDotsPerInch(), screen.devicePixelRatio())
    paper.true_scale()
    ten_mm = _vp(paper, 10, 0).x() - _vp(paper, 0, 0).x()
    assert ten_mm == pytest.approx(10 * dpi / 25.4)


def test_true_scale_falls_back_when_the_screen_reports_nonsense(paper, monkeypatch):
    class Liar:
        def physicalDotsPerInch(self):
            return 0.0

        def devicePixelRatio(self):
            return 1.0

    monkeypatch.setattr(GraphPaper, "screen", lambda self: Liar())
    paper.true_scale()
    ten_mm = _vp(paper, 10, 0).x() - _vp(paper, 0, 0).x()
    assert ten_mm == pytest.approx(10 * FALLBACK_DPI / 25.4)


@pytest.mark.parametrize("dpi, ratio, expected", [
    (110.0, 1.0, 110.0), (220.0, 2.0, 110.0), (0.0, 1.0, FALLBACK_DPI),
    (float("nan"), 1.0, FALLBACK_DPI), (2000.0, 1.0, FALLBACK_DPI),
    (30.0, 1.0, FALLBACK_DPI), (96.0, 0.0, 96.0)])
def test_sane_dpi(dpi, ratio, expected):
    assert sane_dpi(dpi, ratio) == expected


def _wheel(paper, pos: QPointF, delta: int):
    ev = QWheelEvent(pos, QPointF(paper.viewport().mapToGlobal(pos.toPoint())), QPoint(0, 0),
                     QPoint(0, delta), Qt.MouseButton.NoButton, Qt.KeyboardModifier.NoModifier,
                     Qt.ScrollPhase.NoScrollPhase, False)
    QApplication.sendEvent(paper.viewport(), ev)


@pytest.mark.parametrize("delta", [120, -120, 360, -45])
def test_wheel_zooms_around_the_cursor(paper, delta):
    pos = QPointF(151.0, 97.0)
    under = paper.scene_at(pos)
    k = paper.px_per_mm()
    _wheel(paper, pos, delta)
    assert paper.px_per_mm() == pytest.approx(k * 1.2 ** (delta / 120))
    after = _vp(paper, under.x(), under.y())
    # Scroll positions are whole pixels: the point stays within half a pixel.
    assert abs(after.x() - pos.x()) <= 0.5 + 1e-9
    assert abs(after.y() - pos.y()) <= 0.5 + 1e-9


def test_zoom_by_keeps_the_centre_and_has_limits(paper):
    centre = QPointF(paper.viewport().rect().center()) + QPointF(0.5, 0.5)
    under = paper.scene_at(centre)
    paper.zoom_by(3.0)
    after = _vp(paper, under.x(), under.y())
    assert abs(after.x() - centre.x()) <= 0.5 and abs(after.y() - centre.y()) <= 0.5
    paper.zoom_by(1e-12)
    assert paper.px_per_mm() == gp_module.MIN_PX_PER_MM
    for _ in range(50):
        _wheel(paper, QPointF(10, 10), -1200)
    assert paper.px_per_mm() == gp_module.MIN_PX_PER_MM
    paper.zoom_by(1e12)
    assert paper.px_per_mm() == gp_module.MAX_PX_PER_MM
    paper.zoom_by(float("nan"))
    assert paper.px_per_mm() == gp_module.MAX_PX_PER_MM


def _mouse(paper, kind, pos, buttons):
    button = Qt.MouseButton.LeftButton if kind != QEvent.Type.MouseMove else Qt.MouseButton.NoButton
    ev = QMouseEvent(kind, QPointF(pos), QPointF(paper.viewport().mapToGlobal(pos.toPoint())),
                     button, buttons, Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(paper.viewport(), ev)


def test_mouse_move_reports_the_cursor_in_mm(paper, qtbot):
    pos = QPointF(200.0, 150.0)
    expected = paper.scene_at(pos)
    with qtbot.waitSignal(paper.cursor_moved, timeout=1000) as sig:
        _mouse(paper, QEvent.Type.MouseMove, pos, Qt.MouseButton.NoButton)
    assert sig.args == pytest.approx([expected.x(), expected.y()])


def test_dragging_pans_the_paper(paper):
    start, end = QPointF(300, 200), QPointF(380, 150)
    grabbed = paper.scene_at(start)
    left = Qt.MouseButton.LeftButton
    _mouse(paper, QEvent.Type.MouseButtonPress, start, left)
    _mouse(paper, QEvent.Type.MouseMove, QPointF(340, 180), left)
    _mouse(paper, QEvent.Type.MouseMove, end, left)
    _mouse(paper, QEvent.Type.MouseButtonRelease, end, Qt.MouseButton.NoButton)
    now = _vp(paper, grabbed.x(), grabbed.y())
    assert (now.x(), now.y()) == pytest.approx((end.x(), end.y()), abs=1.0)


def test_the_cube_is_drawn_where_the_core_says(paper):
    d = dc.render(dc.cube(), dc.View())
    img = _image(paper)
    for (a, b) in d.segments:
        mid = _vp(paper, (a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
        assert _close(_pixel(img, mid), style.SEGMENT_COLOR), mid
    for x, y in d.dots:
        assert _close(_pixel(img, _vp(paper, x, y)), style.DOT_FILL)
    # Inside the front face, away from edges and grid lines: paper.
    assert _close(_pixel(img, _vp(paper, 47.5, 52.5)), style.PAPER, tol=25)


def test_dots_are_drawn_above_segments_and_both_can_be_hidden(paper):
    # Vertex 0 at (70, 30): three segments end under its dot.
    where = _vp(paper, 70, 30)
    assert _close(_pixel(_image(paper), where), style.DOT_FILL)
    paper.set_dots_visible(False)
    assert _close(_pixel(_image(paper), where), style.SEGMENT_COLOR)
    paper.set_segments_visible(False)
    c = _pixel(_image(paper), where)
    assert not _close(c, style.SEGMENT_COLOR) and not _close(c, style.DOT_FILL)
    paper.set_dots_visible(True)
    paper.set_segments_visible(True)
    assert _close(_pixel(_image(paper), where), style.DOT_FILL)


def test_segments_keep_their_width_in_mm_and_the_grid_stays_thin(paper):
    """0.6 mm of ink is 0.6 mm at any zoom; a grid hairline is one pixel at any zoom."""
    paper.zoom_by(40 / paper.px_per_mm())          # 40 px per mm
    paper.centerOn(30, 50)                         # on edge 2, the vertical x = 30
    img = _image(paper)
    row = math.floor(_vp(paper, 30, 50.5).y())
    centre = math.floor(_vp(paper, 30, 0).x())
    green = {x for x in range(centre - 40, centre + 40)
             if _close(img.pixelColor(x, row), style.SEGMENT_COLOR, tol=30)}
    assert centre in green
    assert len(green) == pytest.approx(0.6 * 40, abs=2)
    # The fine 1 mm line at y = 51 mm is one or two pixel rows thick, not 40.
    x = math.floor(_vp(paper, 33.5, 0).x())
    y51 = _vp(paper, 0, 51).y()
    tinted = [y for y in range(math.floor(y51) - 10, math.floor(y51) + 10)
              if img.pixelColor(x, y).blue() - img.pixelColor(x, y).red() > 8]
    assert 1 <= len(tinted) <= 2


def _darkness(img) -> float:
    """Mean lightness below the paper's, over a patch in the middle of the view."""
    ref = style.PAPER.lightnessF()
    cx, cy = img.width() // 2, img.height() // 2
    vals = [ref - img.pixelColor(x, y).lightnessF()
            for x in range(cx - 100, cx + 100) for y in range(cy - 100, cy + 100)]
    return sum(vals) / len(vals)


@pytest.mark.slow
def test_zoomed_far_out_the_paper_does_not_turn_grey(paper):
    paper.centerOn(-500, -500)               # plain paper, no drawing
    paper.zoom_by(PX_PER_MM / paper.px_per_mm())
    at_zoom_1 = _darkness(_image(paper))
    assert at_zoom_1 > 0.01                  # the grid is there
    for k in (2.0, 0.9, 0.4, 0.2, 0.1):      # px per mm: 1 mm lines thin out, then 5, 10 ...
        paper.zoom_by(k / paper.px_per_mm())
        assert _darkness(_image(paper)) < 1.5 * at_zoom_1, k


def test_show_drawing_reuses_items(paper):
    n = len(paper.scene().items())
    m = dc.cube()
    for k in range(30):
        mk = m.rotated("xy", 0.05 * k)
        paper.show_drawing(dc.render(mk, dc.View()), mk)
    assert len(paper.scene().items()) == n
    d = dc.render(mk, dc.View())
    x, y = d.dots[0]
    assert f"({x:.2f}, {y:.2f}) mm" in paper.item_tooltip_at(QPointF(x, y))


def test_item_tooltip_at_a_vertex_an_edge_and_nothing(paper):
    text = paper.item_tooltip_at(QPointF(30, 30))
    assert text.startswith("vertex 3 ") and "(0.5, -0.5, 2.5)" in text and "30.00" in text
    text = paper.item_tooltip_at(QPointF(50, 70))
    assert text.startswith("edge 1: 1–2") and "(70.00, 70.00) → (30.00, 70.00) mm" in text
    assert paper.item_tooltip_at(QPointF(50, 50)) is None
    # A few pixels off the line still finds it, at any zoom.
    off = 2.5 / paper.px_per_mm()
    assert paper.item_tooltip_at(QPointF(50, 70 + 0.3 + off)).startswith("edge 1:")


@pytest.mark.qt_log_ignore("This plugin does not support raise")
def test_hovering_shows_the_tooltip(paper):
    pos = _vp(paper, 30, 30).toPoint()
    ev = QHelpEvent(QEvent.Type.ToolTip, pos, paper.viewport().mapToGlobal(pos))
    QApplication.sendEvent(paper.viewport(), ev)
    assert QToolTip.text().startswith("vertex 3 ")
    QToolTip.hideText()


def test_a_clipped_edge_on_the_canvas(paper):
    m = dc.Model([(0, 0, 2), (2, 0, 2)], [(0, 1)], name="poke")
    paper.show_drawing(dc.render(m, dc.View()), m)
    text = paper.item_tooltip_at(QPointF(20, 50))
    assert "clipped" in text and "vertex 1" in text and "(0.00, 50.00)" in text


def _same_state_fresh(qtbot, paper, scale_view):
    """A new paper showing what `paper` shows, at its transform and scroll position."""
    q = GraphPaper()
    qtbot.addWidget(q)
    q.resize(paper.size())
    q.show()
    qtbot.waitExposed(q)
    m = dc.cube()
    q.show_drawing(dc.render(m, scale_view), m)
    q.setTransform(paper.transform())
    q.horizontalScrollBar().setValue(paper.horizontalScrollBar().value())
    q.verticalScrollBar().setValue(paper.verticalScrollBar().value())
    return q


def test_the_cached_paper_is_redrawn_after_a_pan(qtbot, paper):
    """The graph paper is kept as a pixmap between rotate clicks; a pan must not
    scroll stale pixels (the axis numbers stick to the edges)."""
    _image(paper)                                    # fill the cache
    paper.horizontalScrollBar().setValue(paper.horizontalScrollBar().value() + 173)
    paper.verticalScrollBar().setValue(paper.verticalScrollBar().value() - 61)
    fresh = _same_state_fresh(qtbot, paper, dc.View())
    assert _image(paper) == _image(fresh)


def test_the_cached_paper_follows_a_new_picture_scale(qtbot, paper):
    _image(paper)
    m = dc.cube()
    v = dc.View(scale=60)
    paper.show_drawing(dc.render(m, v), m)           # the outlined square shrinks
    fresh = _same_state_fresh(qtbot, paper, v)
    assert _image(paper) == _image(fresh)


def test_a_rotate_click_reuses_the_cached_paper(qtbot, paper, monkeypatch):
    _image(paper)
    calls = []
    real = gp_module.paint_paper
    monkeypatch.setattr(gp_module, "paint_paper", lambda *a, **k: (calls.append(1), real(*a, **k)))
    m = dc.cube().rotated("xy", 0.05)
    paper.show_drawing(dc.render(m, dc.View()), m)
    _image(paper)
    assert calls == []


@pytest.mark.parametrize("key", [Qt.Key.Key_Down, Qt.Key.Key_PageDown, Qt.Key.Key_Right])
def test_the_arrows_and_page_keys_do_not_scroll_the_paper_away(qtbot, key):
    # in the room they move the models: on the paper they must not jump to blank paper
    p = GraphPaper()
    qtbot.addWidget(p)
    p.resize(500, 400)
    p.show()
    qtbot.waitExposed(p)
    p.fit_picture()
    before = p.scene_at(QPointF(250, 200))
    qtbot.keyClick(p, key)
    assert p.scene_at(QPointF(250, 200)) == before
