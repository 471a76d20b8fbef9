"""Issue 10: the window as a user meets it (one section per item of the issue)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from PySide6.QtCore import QEvent, QPointF, QRect, QSize, Qt, QTimer
from PySide6.QtGui import QContextMenuEvent, QKeyEvent
from PySide6.QtWidgets import QApplication, QDialogButtonBox, QLabel, QMenu, QToolTip

import durer_core as dc
from app import actions, dialogs, stepbox, version
from app import settings as prefs
from app.dialogs import ViewDialog
from app.window import DEFAULT_SIZE, MainWindow, fit_rect, fit_size

from .conftest import max_diff

ROOT = Path(__file__).resolve().parents[2]


def make(qtbot, persist=False):
    w = MainWindow(persist=persist)
    qtbot.addWidget(w)
    w.show()
    qtbot.waitExposed(w)
    return w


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


# -- the step box -----------------------------------------------------------------------
@pytest.mark.parametrize("text, value", [
    ("0.2", 0.2), ("0,3", 0.3), ("1e-3", 1e-3), ("2.5E-2", 0.025), ("0.000001", 1e-6),
    ("6.283185", 6.283185), ("0.00001", 1e-5), ("  0.4 rad ", 0.4), ("1", 1.0)])
def test_the_step_box_takes_decimals_commas_and_exponents(text, value):
    assert stepbox.parse_step(text) == value


@pytest.mark.parametrize("text", ["100", "-0.3", "0.0000001", "0", "1e-7", "6.2832",
                                  "abc", "", "1,000.5", "nan", "inf", "0x10", "1_0"])
def test_the_step_box_refuses_the_rest(text):
    assert stepbox.parse_step(text) is None


def type_step(qtbot, w, text):
    box = w.controls.step_box
    box.setFocus()
    box.lineEdit().selectAll()
    qtbot.keyClicks(box.lineEdit(), text)
    qtbot.keyClick(box.lineEdit(), Qt.Key.Key_Return)


@pytest.mark.parametrize("text", ["100", "-0.3", "0.0000001", "1e-3x"])
def test_a_refused_step_says_why_and_the_box_shows_the_step_in_use(qtbot, text):
    w = make(qtbot)
    type_step(qtbot, w, "0.2")
    assert w.step() == 0.2
    type_step(qtbot, w, text)
    assert w.step() == 0.2
    assert w.statusBar().currentMessage() == \
        "step must be a number between 0.000001 and 6.283185 rad"
    assert w.controls.step_box.lineEdit().text() == "0.2 rad"


def test_exponents_and_tiny_steps_are_used_as_typed(qtbot):
    w = make(qtbot)
    type_step(qtbot, w, "1e-3")
    assert w.step() == 1e-3 and w.controls.step_box.lineEdit().text() == "0.001 rad"
    type_step(qtbot, w, "0.000001")
    assert w.step() == 1e-6
    assert w.rotate_step(-1)
    assert w.controller.state.rotation.total("xy") == -1e-6      # -step turns back


def test_the_controller_refuses_a_step_out_of_range(qtbot):
    w = make(qtbot)
    for bad in (-0.3, 0.0, 1e-7, 7.0, math.inf):
        with pytest.raises(ValueError):
            w.set_step(bad)
    assert w.step() == 0.05


# -- keys with the step box focused ----------------------------------------------------
def shortcut_override_taken(box, key, text, modifiers=Qt.KeyboardModifier.NoModifier):
    """Whether the box claims the key (accepts the ShortcutOverride), keeping it from
    the window's shortcuts."""
    ev = QKeyEvent(QEvent.Type.ShortcutOverride, key, modifiers, text)
    ev.ignore()
    QApplication.sendEvent(box, ev)
    return ev.isAccepted()


def test_the_step_box_takes_every_printable_key_from_the_shortcuts(qtbot):
    """Issue 25 reverses issue 10's rule: while the box has the keyboard, R, Shift+R,
    Space, D and S are typed into it ("0.3 rad"), not obeyed.  Offscreen Qt sends no
    ShortcutOverride of its own (no active window): the real keys are pressed in the
    X11 test (test_x11_smoke.py)."""
    box = make(qtbot).controls.step_box
    shift, none = Qt.KeyboardModifier.ShiftModifier, Qt.KeyboardModifier.NoModifier
    for key, text, mods in ((Qt.Key.Key_R, "r", none), (Qt.Key.Key_R, "R", shift),
                            (Qt.Key.Key_Space, " ", none), (Qt.Key.Key_D, "d", none),
                            (Qt.Key.Key_S, "s", none), (Qt.Key.Key_A, "a", none),
                            (Qt.Key.Key_1, "1", none), (Qt.Key.Key_Period, ".", none),
                            (Qt.Key.Key_Comma, ",", none), (Qt.Key.Key_Minus, "-", none),
                            (Qt.Key.Key_Escape, "\x1b", none)):
        assert shortcut_override_taken(box, key, text, mods), text
    # keys with Ctrl stay the window's (Ctrl+Q, Ctrl+0, Ctrl+R)
    ctrl = Qt.KeyboardModifier.ControlModifier
    for key, text in ((Qt.Key.Key_Q, "\x11"), (Qt.Key.Key_0, "0"), (Qt.Key.Key_R, "\x12")):
        assert not shortcut_override_taken(box, key, text, ctrl), text


def test_digits_are_still_typed_and_return_gives_focus_to_the_paper(qtbot):
    w = make(qtbot)
    type_step(qtbot, w, "0.25")
    assert w.step() == 0.25
    assert w.paper.hasFocus() or QApplication.platformName() == "offscreen"   # see X11
    # not Qt's select-all, which let the next key replace the number
    assert not w.controls.step_box.lineEdit().hasSelectedText()
    assert w.controls.step_box.lineEdit().text() == "0.25 rad"


# -- a stale tooltip --------------------------------------------------------------------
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


# -- dialogs ----------------------------------------------------------------------------
def test_return_after_restore_defaults_presses_ok(qtbot):
    d = ViewDialog(dc.View(scale=200.0))
    qtbot.addWidget(d)
    d.show()
    qtbot.waitExposed(d)
    restore = d.findChild(QDialogButtonBox).button(
        QDialogButtonBox.StandardButton.RestoreDefaults)
    qtbot.mouseClick(restore, Qt.MouseButton.LeftButton)
    assert d.edits["scale"].text() == "100"
    qtbot.keyClick(QApplication.focusWidget() or d, Qt.Key.Key_Return)
    assert d.result() == d.DialogCode.Accepted
    assert d.result_view() == dc.View()


def test_save_suggests_a_new_name_in_the_last_save_folder(qtbot, tmp_path, monkeypatch):
    (tmp_path / "cube-rotated.durer").write_text("x")
    w = make(qtbot, persist=True)
    prefs.set_folder("save_folder", str(tmp_path / "anything.durer"))
    w.rotate_step(+1)
    asked = []

    def ask(parent, title, folder, stem, filters, suffix):
        asked.append((folder, stem))
        return ""
    monkeypatch.setattr(dialogs, "ask_save_path", ask)
    w.save_dialog()
    assert asked == [(str(tmp_path), "cube-rotated-2")]


def test_the_save_dialog_comes_back_after_an_obj_name(qtbot, tmp_path, monkeypatch, boxes):
    w = make(qtbot)
    answers = [str(tmp_path / "m.obj"), str(tmp_path / "m.durer")]
    monkeypatch.setattr(dialogs, "ask_save_path", lambda *a: answers.pop(0))
    w.save_dialog()
    assert answers == [] and (tmp_path / "m.durer").exists()
    assert len(boxes) == 1 and ".obj" in boxes[0][1]


def test_export_starts_in_the_last_export_folder(qtbot, tmp_path, monkeypatch):
    w = make(qtbot, persist=True)
    out = tmp_path / "pics"
    out.mkdir()
    folders = []

    def ask(parent, title, folder, stem, filters, suffix):
        folders.append(folder)
        return str(out / "a.png") if len(folders) == 1 else ""
    monkeypatch.setattr(dialogs, "ask_save_path", ask)
    w.export_dialog()
    w.export_dialog()
    assert folders[1] == str(out) and (out / "a.png").exists()


def test_after_a_failed_open_the_next_starts_in_that_folder(qtbot, tmp_path, monkeypatch,
                                                             boxes):
    w = make(qtbot, persist=True)
    bad = tmp_path / "broken.durer"
    bad.write_text("nonsense\n")
    starts = []

    def ask(parent, start, filters):
        starts.append(start)
        return str(bad) if len(starts) == 1 else ""
    monkeypatch.setattr(dialogs, "ask_open_path", ask)
    w.open_dialog()
    w.open_dialog()
    assert len(boxes) == 1 and starts[1] == str(tmp_path)


# -- Help, the context menu, remembered settings ----------------------------------------
def readme_keyboard_rows():
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("### Keyboard", 1)[1].split("###", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("|")][2:]
    return [tuple(c.strip() for c in r.strip("|").split("|")) for r in rows]


@pytest.mark.qt_log_ignore("This plugin does not support propagateSizeHints")
def test_help_keyboard_shortcuts_is_the_readmes_table(qtbot):
    assert readme_keyboard_rows() == list(actions.KEYBOARD)
    w = make(qtbot)
    # found by title: PySide6 6.8's QAction.menu() hands back a wrapper already deleted
    help_menu = next(m for m in w.findChildren(QMenu) if m.title().replace("&", "") == "Help")
    assert "Keyboard shortcuts" in [a.text().replace("&", "") for a in help_menu.actions()]
    w.controls.shortcuts_action.trigger()
    box = w._shortcuts_box
    assert box.isVisible() and "Ctrl+Shift+W" in box.text()
    box.close()
    # and the table tells the truth about the actions' keys
    c = w.controls
    for action, keys in ((c.open_action, "Ctrl+O"), (c.reload_action, "F5"),
                         (c.save_action, "Ctrl+Shift+S"), (c.export_action, "Ctrl+E"),
                         (c.fit_action, "Ctrl+0"), (c.true_scale_action, "Ctrl+1"),
                         (c.rotate_plus_action, "R"), (c.rotate_minus_action, "Shift+R"),
                         (c.play_action, "Space"), (c.reset_rotation_action, "Ctrl+R"),
                         (c.frame_action, "Ctrl+F"), (c.view_action, "Ctrl+Shift+W"),
                         (c.dots_action, "D"), (c.segments_action, "S"),
                         (c.quit_action, "Ctrl+Q")):
        assert action.shortcut().toString() == keys


def test_about_names_the_version(qtbot, monkeypatch):
    import tomllib
    want = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert version() == want
    shown = []
    monkeypatch.setattr("app.window.QMessageBox.about",
                        lambda parent, title, text: shown.append(text))
    make(qtbot).about()
    assert f"Dürer</b> {want}" in shown[0]


@pytest.mark.qt_log_ignore("This plugin does not support (raise|grabbing)")
def test_right_click_on_the_paper_offers_fit_true_scale_frame_and_export(qtbot):
    w = make(qtbot)
    menu = w.controls.paper_menu
    assert [a.text().replace("&", "") for a in menu.actions()] == \
        ["Fit", "True scale", "Frame model", "Export picture…"]
    shown = []

    def close_it():
        shown.append(QApplication.activePopupWidget())
        menu.close()
    QTimer.singleShot(100, close_it)
    pos = w.paper.viewport().rect().center()
    QApplication.sendEvent(w.paper.viewport(), QContextMenuEvent(
        QContextMenuEvent.Reason.Mouse, pos, w.paper.viewport().mapToGlobal(pos)))
    qtbot.waitUntil(lambda: bool(shown))
    assert shown[0] is menu and isinstance(shown[0], QMenu)


def test_plane_step_and_toggles_are_remembered_between_runs(qtbot):
    w = make(qtbot, persist=True)
    w.set_plane("yz")
    type_step(qtbot, w, "0,125")
    w.controls.dots_action.trigger()
    w.close()
    again = make(qtbot, persist=True)
    assert (again.plane(), again.step()) == ("yz", 0.125)
    assert again.controller.options == {"dots": False, "segments": True, "cull": False,
                                        "features": False, "halo": False, "squares": False, "fast_look": True,
                                        "style": "auto", "precision": "float64",
                                        "room": False, "strategy": "vertex",
                         "hidden_lines": "shown", "error": False}
    assert not again.controls.dots_action.isChecked()
    assert again.controls.plane_box.currentText() == "yz"
    assert again.controls.step_box.lineEdit().text() == "0.125 rad"
    # a window that does not persist (--snapshot) ignores them
    fresh = make(qtbot, persist=False)
    assert (fresh.plane(), fresh.step(), fresh.controller.options["dots"]) == \
        ("xy", 0.05, True)
    assert max_diff(fresh.current_drawing(), dc.render(dc.cube())) == 0


# -- the status bar ---------------------------------------------------------------------
def test_counts_hint_and_timing_stay_readable_at_the_default_width(qtbot):
    w = make(qtbot)
    w.resize(DEFAULT_SIZE)
    far = dc.Model([(0, 0, -5), (1, 0, -5), (0, 1, -5)], [(0, 1), (1, 2)], name="behind")
    w.set_keep_file_coordinates(True)
    w.controller.show_model(far)
    for plane in ("xy", "yz", "xz"):                  # more than half a turn, 3 planes
        w.set_plane(plane)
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


# -- messages wrap at spaces only --------------------------------------------------------
LONG = ("Cannot open /home/user/models/book-sample-as-printed.durer: line 4: edge "
        "1–3 or / -1–-3 must name two vertices")


def _line_texts(text, font, width):
    """The lines of `text` laid out as a word-wrapped label of `width` px lays it out."""
    from PySide6.QtGui import QTextLayout, QTextOption
    layout = QTextLayout(text, font)
    layout.setTextOption(QTextOption(Qt.AlignmentFlag.AlignLeft))
    opt = layout.textOption()
    opt.setWrapMode(QTextOption.WrapMode.WordWrap)
    layout.setTextOption(opt)
    layout.beginLayout()
    lines = []
    while (line := layout.createLine()).isValid():
        line.setLineWidth(width)
        lines.append(text[line.textStart():line.textStart() + line.textLength()])
    layout.endLayout()
    return lines


def _breaks_at_spaces_only(lines):
    return all(a.endswith(" ") or not b for a, b in zip(lines, lines[1:], strict=False))


def test_a_refusal_box_breaks_its_text_at_spaces_only(qtbot):
    from PySide6.QtGui import QFontMetricsF

    from app import wrapping
    box = wrapping.message_box(None, "Cannot open model", LONG)
    qtbot.addWidget(box)
    label = next(lb for lb in box.findChildren(QLabel) if wrapping.plain(lb.text()) == LONG)
    fm = QFontMetricsF(label.font())
    widest = max(fm.horizontalAdvance(w) for w in LONG.split(" "))
    # the plain text would break inside the path and the ranges at these widths ...
    plain_lines = [_line_texts(LONG, label.font(), widest + extra) for extra in (5, 40, 90)]
    assert not all(_breaks_at_spaces_only(ls) for ls in plain_lines)
    # ... the box's text breaks only at spaces, and reads as the message
    for extra in (5, 40, 90):
        lines = _line_texts(label.text(), label.font(), widest + extra)
        assert len(lines) > 1 and _breaks_at_spaces_only(lines), lines
        assert wrapping.plain("".join(lines)) == LONG
    assert box.detailedText() == ""        # nothing was elided


def test_a_path_too_long_for_a_box_loses_its_middle_and_details_give_it_whole(qtbot):
    from app import wrapping
    path = "/home/user/" + "very-long-folder-name/" * 8 + "book-sample-as-printed.durer"
    box = wrapping.message_box(None, "Cannot open model", f"{path}: No such file or directory")
    qtbot.addWidget(box)
    shown = wrapping.plain(box.text())
    assert shown.startswith("/home/user/") and "…" in shown
    assert shown.endswith("printed.durer: No such file or directory")
    assert box.detailedText() == f"{path}: No such file or directory"


def test_the_status_bar_elides_a_path_in_the_middle(qtbot):
    from PySide6.QtGui import QFontMetricsF

    from app import wrapping
    w = make(qtbot)
    fm = QFontMetricsF(w.statusBar().font())
    path = "/home/user/" + "folder/" * 30 + "cube-rotated.png"
    text = wrapping.elide_line(f"Exported {path}", fm, 300)
    assert text.startswith("Exported /home/") and text.endswith("cube-rotated.png")
    assert fm.horizontalAdvance(text) <= 300
    w.statusBar().showMessage(f"Exported {path}", 5000)
    assert w.statusBar().toolTip() == f"Exported {path}"    # the whole of it


def test_the_view_dialogs_message_breaks_at_spaces_only(qtbot):
    from app import wrapping
    d = ViewDialog(dc.View())
    qtbot.addWidget(d)
    d.edits["near"].setText("1-3")
    d.accept()
    text = d.error_label.text()
    assert wrapping.plain(text) == "near must be a number, got '1-3'"
    assert text != wrapping.plain(text)              # "'1-3'" is kept in one piece
