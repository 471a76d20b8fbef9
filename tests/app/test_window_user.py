"""The window as a user meets it: Fit across resizes, the status bar's fields, typing in
the step box, focus, the dialogs' ranges and names, SVG and PDF snapshots, suggested names."""

from __future__ import annotations

from types import SimpleNamespace

import pytest
from PySide6.QtCore import QEvent, QPoint, QRect, Qt
from PySide6.QtGui import QContextMenuEvent
from PySide6.QtWidgets import QApplication, QLabel

import durer_core as dc
from app import statusbar
from app.window import MainWindow


def make(qtbot, width=None, height=700):
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    if width is not None:
        w.resize(width, height)
        qtbot.waitUntil(lambda: w.width() == width)
    QApplication.processEvents()
    return w


def shown_text(label: QLabel) -> str:
    """What a field paints (its text() is the whole text)."""
    return QLabel.text(label)


def fields(w):
    s = w.status
    return {"counts": s.counts, "timing": s.timing, "rotation": s.rotation,
            "placement": s.placement, "cursor": s.cursor}


def geometries(w) -> dict[str, QRect]:
    QApplication.processEvents()
    return {k: QRect(f.mapTo(w, QPoint()), f.size()) for k, f in fields(w).items()}


# -- 2. Fit is a mode ----------------------------------------------------------------------
def _fitted(paper) -> bool:
    r, vp = paper.picture_rect(), paper.viewport().rect()
    return paper.px_per_mm() == pytest.approx(min(vp.width() / r.width(),
                                                  vp.height() / r.height()))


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


# -- 3. the status bar -------------------------------------------------------------------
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


def test_a_1e6_edge_models_counts_rotation_and_placement_are_whole_at_1024_px(qtbot):
    w = make(qtbot, 1024 - 16)              # a 1024 px screen, less the window's frame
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


def test_a_message_has_its_own_place_and_no_field_moves_or_hides(qtbot):
    w = make(qtbot, 1100)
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


@pytest.mark.parametrize("width", [700, 480])
def test_at_a_small_width_no_field_runs_off_the_edge(qtbot, width):
    w = make(qtbot, width, 500)
    w.statusBar().showMessage("Reload cancelled: nothing changed")
    QApplication.processEvents()
    bar = w.statusBar()
    for name, f in list(fields(w).items()) + [("message", w.status.message)]:
        r = QRect(f.mapTo(bar, QPoint()), f.size())
        assert bar.rect().contains(r), (name, r, bar.rect())
        fm = f.fontMetrics()
        assert fm.horizontalAdvance(shown_text(f)) <= f.contentsRect().width() + 1, name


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


def test_hovering_over_a_field_gives_its_tooltip_even_with_a_message(qtbot):
    w = make(qtbot, 700, 500)
    long = "Exported /home/user/" + "folder/" * 20 + "cube-rotated.png"
    w.statusBar().showMessage(long)
    QApplication.processEvents()
    assert shown_text(w.status.message) != long
    # the path loses its middle, so the start and the end stay (app/wrapping.py)
    assert shown_text(w.status.message).startswith("Exported /home/")
    assert shown_text(w.status.message).endswith(".png")
    assert w.statusBar().toolTip() == long
    assert "mouse position" in w.status.cursor.toolTip()


# -- 1. typing in the step box -----------------------------------------------------------
def _type(qtbot, box, text):
    box.setFocus()
    box.selectAll()                 # Ctrl+A in a spin box: the number, not its suffix
    qtbot.keyClicks(box.lineEdit(), text)


def test_0_3_rad_typed_in_full_is_the_step(qtbot):
    w = make(qtbot)
    box = w.controls.step_box
    _type(qtbot, box, "0.3 rad")
    assert box.lineEdit().text() == "0.3 rad rad"        # the box keeps its own unit
    with qtbot.waitSignal(box.returned, timeout=1000):
        qtbot.keyClick(box.lineEdit(), Qt.Key.Key_Return)
    assert w.controller.step == 0.3 and box.lineEdit().text() == "0.3 rad"
    assert w.statusBar().currentMessage() == ""          # nothing refused
    for typed, step in (("0,25rad", 0.25), ("1e-3 rad", 1e-3), ("0.5", 0.5)):
        _type(qtbot, box, typed)
        qtbot.keyClick(box.lineEdit(), Qt.Key.Key_Return)
        assert w.controller.step == step, typed


def test_escape_puts_the_step_in_use_back_and_gives_the_keyboard_back(qtbot):
    w = make(qtbot)
    box = w.controls.step_box
    _type(qtbot, box, "0.7")
    with qtbot.waitSignal(box.returned, timeout=1000):
        qtbot.keyClick(box.lineEdit(), Qt.Key.Key_Escape)
    assert box.lineEdit().text() == "0.05 rad" and w.controller.step == 0.05
    assert w.statusBar().currentMessage() == ""          # reverted, not refused
    assert w.paper.hasFocus() or QApplication.platformName() == "offscreen"   # see X11


def test_the_step_box_is_as_wide_as_a_step_people_type(qtbot):
    w = make(qtbot)
    box = w.controls.step_box
    fm = box.fontMetrics()
    # Qt sized it for "6.283185307180 rad", 12 decimals that nobody types
    assert box.sizeHint().width() < fm.horizontalAdvance("6.283185307180 rad")
    assert box.width() >= fm.horizontalAdvance("0.000001 rad")


# -- 4. focus ----------------------------------------------------------------------------
def _active(qtbot, w):
    w.activateWindow()
    qtbot.waitUntil(lambda: QApplication.activeWindow() is w)


def test_hiding_the_room_while_it_has_the_keyboard_gives_it_to_the_paper(qtbot):
    w = make(qtbot)
    _active(qtbot, w)
    w.controller.set_option("room", True)
    w.room_view.setFocus()
    qtbot.waitUntil(w.room_view.hasFocus)
    w.controller.set_option("room", False)
    assert QApplication.focusWidget() is w.paper
    assert not w.controls.step_box.lineEdit().hasSelectedText()
    # with the keyboard elsewhere, hiding the room leaves it there
    w.controller.set_option("room", True)
    w.controls.plane_box.setFocus()
    qtbot.waitUntil(w.controls.plane_box.hasFocus)
    w.controller.set_option("room", False)
    assert QApplication.focusWidget() is w.controls.plane_box


def test_play_and_pause_keep_one_width_so_the_toolbar_does_not_shift(qtbot):
    w = make(qtbot, 1300)
    tb = w.controls.toolbar
    button = tb.widgetForAction(w.controls.play_action)
    after = tb.widgetForAction(w.controls.reset_rotation_action)
    before = (button.width(), after.x())
    w.player.toggle()
    QApplication.processEvents()
    assert w.controls.play_action.text() == "Pause"
    assert (button.width(), after.x()) == before
    w.player.stop()
    QApplication.processEvents()
    assert (button.width(), after.x()) == before


# -- 5. dialogs --------------------------------------------------------------------------
@pytest.mark.qt_log_ignore("This plugin does not support propagateSizeHints")
def test_the_feature_angle_dialog_says_its_range_and_refuses_what_is_outside(qtbot):
    from app.dialogs import FEATURE_ANGLE_RANGE, FeatureAngleDialog, parse_feature_angle
    lo, hi = FEATURE_ANGLE_RANGE
    d = FeatureAngleDialog(20.0)
    qtbot.addWidget(d)
    d.show()
    assert f"from {lo:g} to {hi:g}" in "".join(lab.text() for lab in d.findChildren(QLabel))
    d.edit.setText("200")                       # was made 20 without a word
    d.accept()
    assert d.result() != d.DialogCode.Accepted and d.isVisible()
    from app import wrapping
    assert wrapping.plain(d.error_label.text()) == (
        "the feature angle must be a number of degrees from 0 to 180, got 200")
    d.edit.setText("abc")
    d.accept()
    assert "got 'abc'" in wrapping.plain(d.error_label.text())
    d.edit.setText("12,5")
    d.accept()
    assert d.result() == d.DialogCode.Accepted and d.degrees() == 12.5
    assert parse_feature_angle(f"{hi:g}") == hi and parse_feature_angle("0") == lo
    for bad in ("-1", "180.5", "inf", "nan", ""):
        with pytest.raises(ValueError, match="from 0 to 180"):
            parse_feature_angle(bad)


def test_the_window_asks_the_feature_angle_through_the_dialog(qtbot, monkeypatch):
    from app import dialogs
    w = make(qtbot)
    asked = []
    monkeypatch.setattr(dialogs, "run", lambda d: asked.append(d) or (d.edit.setText("30")
                                                                     or d.accept() or True))
    w.feature_angle_dialog()
    assert isinstance(asked[0], dialogs.FeatureAngleDialog)
    assert w.controller.feature_angle == 30.0


def test_the_window_and_planes_error_names_a_field_as_its_label_does(qtbot):
    from PySide6.QtWidgets import QFormLayout

    from app import wrapping
    from app.dialogs import ViewDialog
    d = ViewDialog(dc.View())
    qtbot.addWidget(d)
    form = d.findChild(QFormLayout)
    labels = {form.labelForField(e).text(): key for key, e in d.edits.items()}
    d.edits["xmax"].setText("abc")
    d.accept()
    message = wrapping.plain(d.error_label.text())
    assert message.startswith("xmax must be a number") and "xmax" in labels
    d.edits["xmax"].setText("-2")                          # the core's own message
    d.accept()
    message = wrapping.plain(d.error_label.text())
    assert "xmax" in message and "xmin" in message
    assert all(name in labels for name in ("xmin", "xmax", "ymin", "ymax"))


# -- 6. --snapshot x.svg -----------------------------------------------------------------
def _pixels(path):
    import numpy as np
    from PySide6.QtGui import QImage
    img = QImage(str(path)).convertToFormat(QImage.Format.Format_RGB888)
    rows = [np.frombuffer(img.constScanLine(y), np.uint8, img.width() * 3)
            for y in range(img.height())]
    return np.array(rows, dtype=float).reshape(img.height(), img.width(), 3)


def test_an_svg_snapshot_is_written_as_export_writes_svg(qtbot, tmp_path):
    import os
    import re
    import shutil
    import subprocess

    import numpy as np

    from app.snapshot import snapshot
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    snapshot(w, str(tmp_path / "s.svg"))
    snapshot(w, str(tmp_path / "s.png"))
    text = (tmp_path / "s.svg").read_text(encoding="utf-8")
    assert "non-scaling-stroke" not in text
    # the paper is lines, not one bitmap of the view (icons and the menu bar are small)
    sizes = [(float(a), float(b)) for a, b in
             re.findall(r'<image\b[^>]*?width="([^"]*)" height="([^"]*)"', text)]
    assert sizes and max(a * b for a, b in sizes) <= 1200 * 30, sizes
    assert w.paper.cacheMode() == w.paper.CacheModeFlag.CacheBackground     # put back

    rsvg = shutil.which("rsvg-convert")
    if rsvg is None:
        why = "rsvg-convert not installed (apt-get install librsvg2-bin)"
        if os.environ.get("CI"):
            pytest.fail(f"{why}; CI must compare the SVG snapshot with librsvg")
        pytest.skip(why)
    subprocess.run([rsvg, "--background-color", "white", "-o", str(tmp_path / "r.png"),
                    str(tmp_path / "s.svg")], check=True, timeout=60)
    png, svg = _pixels(tmp_path / "s.png"), _pixels(tmp_path / "r.png")
    assert svg.shape == png.shape == (900, 1200, 3)

    def outline(img):
        """Pixels of the dots' dark magenta outline (the plum fill and the paper are
        light, the green segments have green)."""
        return int(((img[..., 1] < 60) & (img[..., 0] > 60) & (img[..., 2] > 60)).sum())
    # librsvg drew the hairline outlines as rings eight times as dark and wide
    assert abs(outline(svg) - outline(png)) <= 0.3 * outline(png), (outline(svg), outline(png))
    strong = (np.abs(svg - png).max(axis=2) > 64).mean()
    assert strong < 0.004, strong                     # the same picture, text and all


def test_a_pdf_snapshot_has_the_paper_in_lines_too(qtbot, tmp_path):
    import re

    from app.snapshot import snapshot
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    snapshot(w, str(tmp_path / "s.pdf"))
    data = (tmp_path / "s.pdf").read_bytes()
    images = [(int(a), int(b)) for a, b in re.findall(rb"/Width (\d+)\s*/Height (\d+)", data)]
    assert images and max(a * b for a, b in images) <= 1200 * 30, images   # icons only


# -- 8. small things ---------------------------------------------------------------------
def test_the_shelf_names_are_lower_case_like_the_files_say(qtbot):
    from app.components import shelf
    labels = [label for label, _ in shelf.shelf()]
    assert "octahedron" in labels
    # a capital only for an acronym ("UV sphere 16x12")
    assert all(not la[0].isupper() or la.split()[0].isupper() for la in labels), labels


def test_export_and_save_suggest_a_name_by_one_rule_in_the_last_folder_used(
        qtbot, tmp_path, monkeypatch):
    import os

    from app import dialogs
    from app import settings as prefs
    from app.components import shelf
    w = MainWindow(persist=True)
    qtbot.addWidget(w)
    asked = []

    def ask(parent, title, folder, stem, filters, suffix):
        asked.append((title, folder, stem))
        return ""
    monkeypatch.setattr(dialogs, "ask_save_path", ask)
    monkeypatch.chdir(tmp_path)
    assert w.open_model(os.path.join(shelf.FOLDER, "lute.durer"))       # File > Models
    assert w.add_model(os.path.join(shelf.FOLDER, "candlestick-front.durer"))
    assert prefs.last_folder() == shelf.FOLDER
    w.export_dialog()
    w.save_dialog()
    # not "lute _ candlestick", and not the repository's models/ folder
    assert asked == [("Export picture", str(tmp_path), "lute+candlestick"),
                     ("Save model as", str(tmp_path), "lute+candlestick")]
    # the folder Save wrote to is where Export starts next (and the other way)
    out = tmp_path / "out"
    out.mkdir()
    prefs.set_folder("save_folder", str(out / "x.durer"))
    w.rotate_step(+1)
    asked.clear()
    w.export_dialog()
    assert asked == [("Export picture", str(out), "lute+candlestick-rotated")]
    (out / "lute+candlestick-rotated.png").write_bytes(b"")
    asked.clear()
    w.export_dialog()
    assert asked[0][2] == "lute+candlestick-rotated-2"        # nothing is overwritten


def test_output_folder_skips_the_shelf_and_what_is_gone(tmp_path, monkeypatch):
    from app import dialogs
    from app.components import shelf
    monkeypatch.chdir(tmp_path)
    assert dialogs.output_folder(shelf.FOLDER, "", None) == str(tmp_path)
    assert dialogs.output_folder(str(tmp_path / "gone"), shelf.FOLDER) == str(tmp_path)
    (tmp_path / "a").mkdir()
    assert dialogs.output_folder("", str(tmp_path / "a"), shelf.FOLDER) == str(tmp_path / "a")
