"""Regression tests for the QA report on the window (one section per item): each
would have caught the problem the tester found."""

import json
import os
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QImage, QKeySequence
from PySide6.QtWidgets import QApplication

import durer_core as dc
from app import cli, statusbar, style
from app import graphpaper as gp
from app import paper as paper_mod
from app.components.controller import Controller
from app.dialogs import ViewDialog
from app.export import export_picture
from app.window import SAVE_FILTER, MainWindow

from .conftest import centred_cube, max_diff, write_tagged

ROOT = Path(__file__).resolve().parents[2]


def make(qtbot, model=None):
    w = MainWindow(persist=False) if model is None else MainWindow.from_model(model)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    return w


def checked(w):
    return [p for p, a in w.controls.precision_actions.items() if a.isChecked()]


# -- 1. the Precision menu ticks exactly the scene's precision ----------------------
def test_a_refused_precision_leaves_one_tick_and_float32_works_later(qtbot, boxes):
    huge = dc.Model([(0, 0, 2), (1e299, 0, 1e299)], [(0, 1)], name="huge")
    w = make(qtbot, huge)
    for _ in range(2):                                  # refused twice, both times clean
        w.controls.precision_actions["float32"].trigger()
        assert w.controller.choices.precision == "float64"
        assert checked(w) == ["float64"]
        assert w.controls.precision_actions["float32"].actionGroup().checkedAction() \
            is w.controls.precision_actions["float64"]
    assert len(boxes) == 2                              # the second try was not ignored
    w.controller.set_view(dc.View())                               # any other change...
    w.controller.show_model(dc.cube())                  # ...then a model float32 can draw
    w.controls.precision_actions["float32"].trigger()
    assert w.controller.choices.precision == "float32" and checked(w) == ["float32"]


# -- 2. Rotate uses the angle the step box shows ------------------------------------
def test_rotate_uses_a_typed_step_without_enter(qtbot):
    w = make(qtbot)
    le = w.controls.step_box.lineEdit()
    w.controls.step_box.setFocus()
    le.selectAll()
    qtbot.keyClicks(le, "0.2")                          # no Enter
    button = w.controls.toolbar.widgetForAction(w.controls.rotate_plus_action)
    qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert w.controller.state.rotation.total("xy") == pytest.approx(0.2)
    assert max_diff(w.current_drawing(), dc.render(dc.cube().rotated("xy", 0.2))) <= 1e-12


def test_a_comma_in_the_step_is_a_decimal_point_not_a_thousands_separator(qtbot):
    w = make(qtbot)
    le = w.controls.step_box.lineEdit()
    le.selectAll()
    qtbot.keyClicks(le, "0,3")
    qtbot.keyClick(le, Qt.Key.Key_Return)
    assert w.controller.step == pytest.approx(0.3)


# -- 3. big pictures --------------------------------------------------------------------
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


# -- 4. unnamed models are called after their file -----------------------------------
def test_an_unnamed_model_is_called_after_its_file(qtbot, tmp_path, monkeypatch):
    path = tmp_path / "house.obj"
    path.write_text("v 0 0 2\nv 1 0 2\nv 0 1 2\nl 1 2\nl 2 3\n", encoding="utf-8")
    w = make(qtbot)
    assert w.open_model(str(path))
    assert w.controller.state.name == "house"
    assert w.windowTitle().startswith("house (house.obj)")
    seen = []
    monkeypatch.setattr("app.dialogs.QFileDialog.getSaveFileName",
                        lambda parent, title, start, filters: (seen.append(start), ("", ""))[1])
    w.save_dialog()
    w.export_dialog()
    assert [os.path.basename(s) for s in seen] == ["house.durer", "house.png"]
    out = tmp_path / "d.json"
    assert cli.main([str(path), "--export-json", str(out)]) == 0
    assert json.loads(out.read_text())["models"] == ["house"]


# -- 6. timing, busy cursor, Play that cannot keep up --------------------------------
def test_status_tells_render_and_draw_time(qtbot):
    w = make(qtbot)
    assert " · draw " in w.status.timing.text()
    assert w.status.timing.text().startswith("float64: render ")


@pytest.mark.parametrize("precision", ["float32", "exact", "float64"])
def test_the_timing_field_names_the_precision_in_use(qtbot, precision):
    w = make(qtbot)
    w.controls.set_option("precision", "exact" if precision == "float64" else "float64")
    assert w.controls.set_option("precision", precision)
    text = w.status.timing.text()
    assert text.startswith(f"{precision}: render ") and " · draw " in text
    w.paper.painted.emit(0.01)                     # the repaint's update keeps the name
    text = w.status.timing.text()
    assert text.startswith(f"{precision}: render ") and " · draw " in text


def test_play_stops_with_a_message_when_a_frame_is_too_slow(qtbot, monkeypatch):
    monkeypatch.setattr("app.play.PLAY_MAX_FRAME_S", 0.0)
    w = make(qtbot)
    w.controls.play_action.trigger()
    qtbot.waitUntil(lambda: not w.player.is_playing(), timeout=3000)
    assert "Play stopped" in w.statusBar().currentMessage()


def test_exact_renders_show_a_busy_cursor(qtbot, monkeypatch):
    w = make(qtbot)
    calls = []
    monkeypatch.setattr("app.play.QApplication.setOverrideCursor",
                        lambda c: calls.append(c.shape()))
    monkeypatch.setattr("app.play.QApplication.restoreOverrideCursor",
                        lambda: calls.append("restore"))
    w.controls.precision_actions["exact"].trigger()
    assert calls == [Qt.CursorShape.WaitCursor]           # until the slow paint is done
    qtbot.waitUntil(lambda: calls == [Qt.CursorShape.WaitCursor, "restore"], timeout=3000)


def test_a_repaint_of_the_old_frame_does_not_end_the_busy_cursor(qtbot, monkeypatch):
    # the worker's progress loop repaints the old picture while the exact render runs:
    # under load that repaint came first and took the cursor away (a flaky test above)
    w = make(qtbot)
    calls = []
    monkeypatch.setattr("app.play.QApplication.setOverrideCursor",
                        lambda c: calls.append(c.shape()))
    monkeypatch.setattr("app.play.QApplication.restoreOverrideCursor",
                        lambda: calls.append("restore"))
    w.signals.rendering.connect(lambda r: w.paper.painted.emit(0.01))
    w.controls.precision_actions["exact"].trigger()
    assert calls == [Qt.CursorShape.WaitCursor]
    qtbot.waitUntil(lambda: calls == [Qt.CursorShape.WaitCursor, "restore"], timeout=3000)


def test_draw_time_includes_painting_the_canvas(qtbot):
    w = make(qtbot)
    w.rotate_step(+1)
    render_s, update_s = w.clock.pending           # what the click measured, whatever
    w.paper.painted.emit(0.25)                     # as the view's next repaint reports
    assert w.status.timing.text() == (f"float64: render {statusbar.format_ms(render_s)}"
                                      f" · draw {statusbar.format_ms(update_s + 0.25)}")
    assert w.clock.last_s == render_s + update_s + 0.25
    assert w.clock.pending is None                 # one repaint is counted once


def test_play_stops_when_painting_a_frame_is_too_slow(qtbot):
    w = make(qtbot)
    w.controls.play_action.trigger()
    w.rotate_step(+1)
    w.paper.painted.emit(0.8)                      # a 28 000-edge model's repaint
    assert not w.player.is_playing()
    assert "0.8 s" in w.statusBar().currentMessage()


# -- 7, 13. the rotation field ---------------------------------------------------------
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


# -- 8. long status texts elide, with the whole text to read ------------------------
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


def test_zooming_by_keys_blanks_a_cursor_position_that_is_no_longer_true(qtbot):
    w = make(qtbot)
    w.status.update_cursor(731.11, -460.0)
    w.controls.zoom_in_action.trigger()                      # the mouse is not over the paper
    assert "—" in w.status.cursor.text()


# -- 9. tooltips of a moved model give the file's coordinates too ---------------------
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


# -- 10. nothing in view / placement claims -------------------------------------------
def test_an_empty_picture_says_so_with_a_hint(qtbot):
    v, e = centred_cube(1.0)
    w = make(qtbot)
    w.controller.set_keep_file_coordinates(True)
    assert w.controller.show_model(dc.Model(v, e))
    assert "nothing in view" in w.status.counts.text()
    assert "Frame model (Ctrl+F)" in w.status.counts.text()
    w.controller.frame()
    assert "nothing in view" not in w.status.counts.text()


def test_a_tiny_model_placement_does_not_claim_80_percent(qtbot):
    s = 1e-9
    v = [(-s, -s, -s), (s, -s, -s), (s, s, s), (-s, s, s)]
    w = make(qtbot)
    assert w.controller.show_model(dc.Model(v, [(0, 1), (1, 2), (2, 3)]))     # placed
    tip = w.status.placement.toolTip()
    assert "80 %" not in tip and "less than 1 %" in tip


# -- 11. models that cannot be placed, rotations that would overflow -----------------
def test_a_model_too_big_to_place_opens_in_file_coordinates(qtbot, tmp_path, boxes):
    path = write_tagged(tmp_path / "max.durer",
                        [(-1e300, -1e300, -1e300), (1e300, 1e300, 1e300)], [(0, 1)])
    w = make(qtbot)
    assert w.open_model(path)
    assert not boxes
    assert not np.any(w.controller.state.offset)
    assert "file coordinates" in w.statusBar().currentMessage()
    assert "cannot be placed" in w.status.placement.text()
    assert not w.controller.frame() and not boxes          # on demand: a message, no box
    assert "Cannot frame" in w.statusBar().currentMessage()


def test_a_rotation_past_the_coordinate_limit_is_refused_in_the_status_bar(qtbot, boxes):
    big = dc.Model([(-1e300, -1e300, 1.0), (1e300, 1e300, 2.0)], [(0, 1)])
    w = make(qtbot, big)
    before = w.current_drawing()
    assert not w.rotate_step(+1, count=16)              # 0.8 rad: the corner passes 1e300
    assert not boxes
    assert w.statusBar().currentMessage().startswith("Cannot rotate further")
    assert w.current_drawing() is before and w.controller.state.rotation.is_identity()


def test_cli_rotation_past_the_limit_is_one_line_exit_2(tmp_path, capsys):
    path = write_tagged(tmp_path / "big.durer", [(-1e300, -1e300, 1.0), (1e300, 1e300, 2.0)],
                        [(0, 1)])
    assert cli.main([path, "--rotate", "16", "--export-json", "-"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "cannot rotate it that far" in err


# -- 12. --rotate: a bound and a fast path ---------------------------------------------
def test_rotate_count_is_bounded(capsys):
    assert cli.main(["--rotate", "100000000000", "--export-json", "-"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--rotate" in err


def test_many_steps_are_exactly_the_clicks_and_one_turn_by_the_total():
    c = Controller()                     # what --rotate -100000 --plane xz drives
    c.set_plane("xz")
    assert c.rotate(+1, count=-100_000)
    assert c.state.rotation.total("xz") == pytest.approx(-5_000.0)
    assert max_diff(c.drawing, dc.render(dc.cube().rotated("xz", -5_000.0))) <= 1e-9
    a, b = Controller(), Controller()
    a.rotate(+1, count=2000)
    for _ in range(2000):
        b.rotate(+1)
    assert np.array_equal(a.state.rotation.matrix, b.state.rotation.matrix)
    assert max_diff(a.drawing, b.drawing) == 0.0


# -- 14. Save model as / the View dialog's numbers -----------------------------------
def test_save_offers_and_writes_only_the_tagged_format(qtbot, tmp_path, boxes):
    assert "All files" not in SAVE_FILTER and "*.durer" in SAVE_FILTER
    w = make(qtbot)
    assert not w.controller.save(str(tmp_path / "cube.obj"))
    assert not (tmp_path / "cube.obj").exists()
    assert "tagged format" in boxes[0][1] and "save_model" not in boxes[0][1]
    assert w.controller.save(str(tmp_path / "cube"))
    assert (tmp_path / "cube.durer").exists()


def test_a_no_suffix_name_from_the_dialog_gets_durer(qtbot, tmp_path, monkeypatch):
    w = make(qtbot)
    monkeypatch.setattr("app.dialogs.QFileDialog.getSaveFileName",
                        lambda *a: (str(tmp_path / "mine"), "Dürer models (*.durer *.txt)"))
    w.save_dialog()
    assert (tmp_path / "mine.durer").exists()


@pytest.mark.parametrize("text", ["1_000", "1,000", "inf", "0x10", "١"])
def test_view_dialog_takes_plain_numbers_only(qtbot, text):
    d = ViewDialog(dc.View())
    qtbot.addWidget(d)
    d.edits["near"].setText(text)
    d.accept()
    assert d.result() != 1 and "near must be a number" in d.error_label.text()


def test_view_dialog_note_has_normal_contrast(qtbot):
    d = ViewDialog(dc.View())
    qtbot.addWidget(d)
    from PySide6.QtWidgets import QLabel
    notes = [lab for lab in d.findChildren(QLabel) if "square" in lab.text()]
    assert notes and all("mid" not in lab.styleSheet() for lab in notes)


# -- 15. zoom ----------------------------------------------------------------------------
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


def test_at_the_highest_zoom_the_paper_still_has_numbers(qtbot):
    w = make(qtbot)
    w.paper.centerOn(30.3, 30.3)
    w.paper.zoom_by(1e6)
    assert w.paper.px_per_mm() == gp.MAX_PX_PER_MM
    w.paper.centerOn(30.3, 30.3)
    assert _label_pixels(w.paper.viewport().grab().toImage()) > 20
    assert paper_mod._label_step(gp.MAX_PX_PER_MM, 11.0) < 1
    assert paper_mod._label_step(gp.PX_PER_MM * 2, 11.0) == 10      # the book's 10 mm
