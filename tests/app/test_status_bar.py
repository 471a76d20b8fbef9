"""The status bar: its fields, their widths and elision, counts, rotation, placement and messages."""

from __future__ import annotations

from types import SimpleNamespace

import pytest
from PySide6.QtCore import QEvent, QPoint, QRect, QSize
from PySide6.QtGui import QContextMenuEvent
from PySide6.QtWidgets import QApplication, QLabel

import durer_core as dc
from app import statusbar
from app.window import DEFAULT_SIZE, MainWindow

from .conftest import centred_cube, fields, geometries, shown_text
from .conftest import make_window as make


# -- the status bar ---------------------------------------------------------------------
@pytest.mark.slow
def test_counts_hint_and_timing_stay_readable_at_the_default_width(qtbot):
    w = make(qtbot)
    w.resize(DEFAULT_SIZE)
    far = dc.Model([(0, 0, -5), (1, 0, -5), (0, 1, -5)], [(0, 1), (1, 2)], name="behind")
    w.controller.set_keep_file_coordinates(True)
    w.controller.show_model(far)
    for plane in ("xy", "yz", "xz"):                  # more than half a turn, 3 planes
        w.controller.set_plane(plane)
        w.rotate_step(+1, count=25)
    w.statusBar().clearMessage()
    QApplication.processEvents()          # the repaint that completes the timing...
    w.status.update_timing(0.0123, 7.24)  # ...then a slow one, as a 28 000-edge model
    assert "nothing in view" in w.status.counts.text()
    fields = (w.status.counts, w.status.timing, w.status.cursor)
    # the layout runs once the bar has processed the shown counts' LayoutRequest
    qtbot.waitUntil(lambda: not any(f.is_elided() for f in fields), timeout=2000)
    assert "draw 7.24 s" in QLabel.text(w.status.timing)
    # what gave way is a less important field, with its whole text in the tooltip
    elided = [f for f in (w.status.rotation, w.status.placement) if f.is_elided()]
    for f in elided:
        assert f.toolTip().startswith(f.text())
    bar = w.statusBar()
    for f in (w.status.counts, w.status.timing, w.status.cursor):
        assert bar.rect().contains(f.geometry())              # not cut at the edge


@pytest.mark.slow
def test_hidden_dots_and_segments_say_so(qtbot):
    w = make(qtbot)
    assert "8 dots · 12 segments" in w.status.counts.text()
    w.controls.dots_action.trigger()
    assert "8 dots hidden · 12 segments ·" in w.status.counts.text()
    w.controls.segments_action.trigger()
    assert "8 dots hidden · 12 segments hidden" in w.status.counts.text()
    w.rotate_step(+1)                                       # and it stays said
    assert "8 dots hidden" in w.status.counts.text()
    w.controls.dots_action.trigger()
    assert "8 dots · 12 segments hidden" in w.status.counts.text()


@pytest.mark.slow
def test_a_size_set_from_outside_is_kept_even_beyond_the_screen(qtbot):
    # --snapshot sizes its offscreen window 1200 x 900, more than the 800 x 800
    # offscreen screen: fitting the screen is for the window's own first size only
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    w.resize(1200, 900)
    w.show()
    qtbot.waitExposed(w)
    qtbot.wait(50)
    assert w.size() == QSize(1200, 900)


# -- the rotation field ----------------------------------------------------------------
@pytest.mark.slow
def test_rotation_field_names_the_right_menu_and_shows_the_whole_text(qtbot):
    w = make(qtbot)
    assert "Rotate ▸ Reset rotation" in w.status.rotation.toolTip()
    assert "View ▸ Reset" not in w.status.rotation.toolTip()
    w.rotate_step(+1)
    w.controller.set_plane("yz")
    w.rotate_step(+1)
    w.resize(480, 320)
    qtbot.waitUntil(lambda: w.width() <= 600)
    QApplication.processEvents()
    full = "rotation: " + w.controller.state.rotation.describe()
    assert w.status.rotation.text() == full
    if w.status.rotation.is_elided():
        assert w.status.rotation.toolTip().startswith(full)


# -- long status texts elide, with the whole text to read ---------------------------
@pytest.mark.slow
def test_a_long_message_elides_with_the_whole_text_in_the_tooltip(qtbot):
    w = make(qtbot)
    w.resize(700, 600)
    QApplication.processEvents()
    text = "Opened something.obj: moved by (+0, +0, +1.75) to be in front of the eye " * 3
    w.statusBar().showMessage(text)
    QApplication.processEvents()
    assert w.statusBar().toolTip() == text


def test_fields_elide_instead_of_being_cut_at_a_small_width(qtbot):
    w = make(qtbot)
    w.resize(480, 320)
    QApplication.processEvents()
    for lab in (w.status.rotation, w.status.placement, w.status.timing, w.status.cursor):
        fm = lab.fontMetrics()
        shown = QLabel_text(lab)
        assert fm.horizontalAdvance(shown) <= lab.contentsRect().width() + 1
        if lab.is_elided():
            assert shown.endswith("…") and lab.toolTip().startswith(lab.text())


def QLabel_text(lab):
    from PySide6.QtWidgets import QLabel
    return QLabel.text(lab)


def test_zooming_by_keys_blanks_a_cursor_position_that_is_no_longer_true(qtbot, monkeypatch):
    w = make(qtbot)
    # the mouse is not over the paper: said, not left to where an earlier test put it
    monkeypatch.setattr("app.graphpaper.QCursor.pos", staticmethod(lambda: QPoint(-10_000, -10_000)))
    w.status.update_cursor(731.11, -460.0)
    w.controls.zoom_in_action.trigger()
    assert "—" in w.status.cursor.text()


# -- nothing in view / placement claims -----------------------------------------------
@pytest.mark.slow
def test_an_empty_picture_says_so_with_a_hint(qtbot):
    v, e = centred_cube(1.0)
    w = make(qtbot)
    w.controller.set_keep_file_coordinates(True)
    assert w.controller.show_model(dc.Model(v, e))
    assert "nothing in view" in w.status.counts.text()
    assert "Frame model (Ctrl+F)" in w.status.counts.text()
    w.controller.frame()
    assert "nothing in view" not in w.status.counts.text()


@pytest.mark.slow
def test_a_tiny_model_placement_does_not_claim_80_percent(qtbot):
    s = 1e-9
    v = [(-s, -s, -s), (s, -s, -s), (s, s, s), (-s, s, s)]
    w = make(qtbot)
    assert w.controller.show_model(dc.Model(v, [(0, 1), (1, 2), (2, 3)]))     # placed
    tip = w.status.placement.toolTip()
    assert "80 %" not in tip and "less than 1 %" in tip


# -- row widths and counts ---------------------------------------------------------------
def test_row_widths_share_a_row_and_never_run_off_it():
    assert statusbar.row_widths(1000, [None, 200, 300]) == [500, 200, 300]
    # too narrow for the fixed fields and the rest's minimum: they shrink in proportion
    widths = statusbar.row_widths(400, [None, 200, 300], min_rest=100)
    assert widths == [100, 120, 180] and sum(widths) == 400
    assert sum(statusbar.row_widths(50, [None, 200, 300], min_rest=100)) == 50
    assert statusbar.row_widths(0, [None, 10]) == [0, 0]
    # the elastic field gives way first, down to 40 % of what it wants
    assert statusbar.row_widths(500, [None, 200, 200], [False, True, False],
                                min_rest=200) == [200, 100, 200]
    assert statusbar.row_widths(400, [None, 200, 200], [False, True, False],
                                min_rest=200) == [201, 57, 142]
    # the rest keeps 30 % of a wide row by default
    assert statusbar.row_widths(1000, [None, 400, 400])[0] == 300


def test_counts_have_thousands_separators():
    bar = statusbar.StatusBar()
    f = statusbar.StatusFields(bar)
    model = [SimpleNamespace(vertices=range(1_000_000), edges=range(1_001_112))]
    d = SimpleNamespace(dots=range(999_000), segments=range(1_001_112), n_clipped=12_345)
    f.update_drawing(model, d, marks=False)
    assert f.counts.text() == ("1,000,000 vertices · 1,001,112 edges → 999,000 dots · "
                               "1,001,112 segments · 12,345 clipped")
    f.update_drawing(model, d, dots_left_out=True, marks=False)
    assert "999,000 dots not drawn · 1,001,112 segments" in f.counts.text()


@pytest.mark.slow
def test_a_1e6_edge_models_counts_rotation_and_placement_are_whole_at_1024_px(qtbot):
    w = make(qtbot, width=1024 - 16)              # a 1024 px screen, less the window's frame
    model = [SimpleNamespace(vertices=range(1_000_000), edges=range(1_001_112))]
    d = SimpleNamespace(dots=range(1_000_000), segments=range(1_001_112), n_clipped=0)
    w.status.update_drawing(model, d, dots_left_out=True, marks=False)
    rotation = dc.Rotation()
    rotation.step("xy", 0.25)
    w.status.update_rotation(rotation)
    w.status.update_placement("auto", (0.0, 0.0, 2.75), 0.8)
    w.status.update_timing(2.95, 3.05)
    w.statusBar().showMessage("Opened spaghetti.durer: moved by (+0, +0, +2.75) to be "
                              "in front of the eye (the file is unchanged)")
    QApplication.processEvents()
    for name in ("counts", "rotation", "placement", "timing", "cursor"):
        f = getattr(w.status, name)
        assert not f.is_elided(), (name, f.text(), f.width())
    assert w.status.counts.text().startswith("1,000,000 vertices · 1,001,112 edges")


@pytest.mark.slow
def test_a_message_has_its_own_place_and_no_field_moves_or_hides(qtbot):
    w = make(qtbot, width=1100)
    before = geometries(w)
    bar = w.statusBar()
    bar.showMessage("Feature angle 20°", 5000)
    QApplication.processEvents()
    assert shown_text(w.status.message) == "Feature angle 20°"
    message = QRect(w.status.message.mapTo(w, QPoint()), w.status.message.size())
    assert geometries(w) == before                          # nothing moved
    for name, f in fields(w).items():
        assert f.isVisible(), name                           # nor was hidden for it
        assert not message.intersects(geometries(w)[name]), name
    # ... nor when it goes, nor when the texts change (a rotate, the timing)
    bar.clearMessage()
    w.rotate_step(+1)
    w.status.update_timing(0.5, 12.5)
    w.status.update_cursor(-1234.5, 6789.25)
    assert geometries(w) == before
    assert shown_text(w.status.message) == ""


@pytest.mark.slow
def test_a_message_given_before_the_window_shows_does_not_cover_the_counts(qtbot):
    """At start the controller's first message came before show(): Qt showed the
    hidden counts again and drew the message over them."""
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    w.statusBar().showMessage("Feature angle 20°", 5000)
    w.show()
    qtbot.waitExposed(w)
    QApplication.processEvents()
    message = QRect(w.status.message.mapTo(w, QPoint()), w.status.message.size())
    counts = QRect(w.status.counts.mapTo(w, QPoint()), w.status.counts.size())
    assert w.status.counts.isVisible() and not message.intersects(counts)
    # the bar paints no message of its own over the fields: its image where the
    # counts are is the counts' own
    img = w.statusBar().grab().toImage()
    label = w.status.counts.grab().toImage()
    at = w.status.counts.mapTo(w.statusBar(), QPoint())
    assert img.copy(QRect(at, label.size())) == label


@pytest.mark.slow
@pytest.mark.parametrize("width", [700, 480])
def test_at_a_small_width_no_field_runs_off_the_edge(qtbot, width):
    w = make(qtbot, width=width, height=500)
    w.statusBar().showMessage("Reload cancelled: nothing changed")
    QApplication.processEvents()
    bar = w.statusBar()
    for name, f in list(fields(w).items()) + [("message", w.status.message)]:
        r = QRect(f.mapTo(bar, QPoint()), f.size())
        assert bar.rect().contains(r), (name, r, bar.rect())
        fm = f.fontMetrics()
        assert fm.horizontalAdvance(shown_text(f)) <= f.contentsRect().width() + 1, name


@pytest.mark.slow
def test_the_cursor_field_blanks_when_a_menu_covers_the_paper(qtbot):
    w = make(qtbot)
    vp = w.paper.viewport()
    w.paper.cursor_moved.emit(13.67, 92.33)
    assert "13.67" in w.status.cursor.text()
    # the paper's context menu opens under the mouse: no Leave comes for a popup
    asked = []
    w.paper.customContextMenuRequested.connect(asked.append)
    w.controls.paper_menu.popup = lambda pos: None          # no real popup in a test
    QApplication.sendEvent(vp, QContextMenuEvent(QContextMenuEvent.Reason.Mouse,
                                                 QPoint(40, 40), vp.mapToGlobal(QPoint(40, 40))))
    assert asked and w.status.cursor.text() == "x —  y — mm"
    w.paper.cursor_moved.emit(13.67, 92.33)
    QApplication.sendEvent(vp, QEvent(QEvent.Type.Leave))
    assert w.status.cursor.text() == "x —  y — mm"


@pytest.mark.slow
def test_hovering_over_a_field_gives_its_tooltip_even_with_a_message(qtbot):
    w = make(qtbot, width=700, height=500)
    long = "Exported /home/user/" + "folder/" * 20 + "cube-rotated.png"
    w.statusBar().showMessage(long)
    QApplication.processEvents()
    assert shown_text(w.status.message) != long
    # the path loses its middle, so the start and the end stay (app/wrapping.py)
    assert shown_text(w.status.message).startswith("Exported /home/")
    assert shown_text(w.status.message).endswith(".png")
    assert w.statusBar().toolTip() == long
    assert "mouse position" in w.status.cursor.toolTip()
