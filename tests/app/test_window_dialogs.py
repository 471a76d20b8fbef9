"""The dialogs: Save, Export, Open and their folders and names, Window and planes, Feature angle."""

from __future__ import annotations

import os

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QDialogButtonBox, QLabel

import durer_core as dc
from app import dialogs
from app import settings as prefs
from app.dialogs import ViewDialog
from app.window import SAVE_FILTER, MainWindow

from .conftest import make_window as make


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
    # Return to what has the focus in the dialog (the application's focus widget may
    # still be another test's window, not yet deleted)
    qtbot.keyClick(d.focusWidget() or d, Qt.Key.Key_Return)
    assert d.result() == d.DialogCode.Accepted
    assert d.result_view() == dc.View()


@pytest.mark.slow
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


@pytest.mark.slow
def test_the_save_dialog_comes_back_after_an_obj_name(qtbot, tmp_path, monkeypatch, boxes):
    w = make(qtbot)
    answers = [str(tmp_path / "m.obj"), str(tmp_path / "m.durer")]
    monkeypatch.setattr(dialogs, "ask_save_path", lambda *a: answers.pop(0))
    w.save_dialog()
    assert answers == [] and (tmp_path / "m.durer").exists()
    assert len(boxes) == 1 and ".obj" in boxes[0][1]


@pytest.mark.slow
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


@pytest.mark.slow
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


# -- Save model as / the View dialog's numbers ---------------------------------------
@pytest.mark.slow
def test_save_offers_and_writes_only_the_tagged_format(qtbot, tmp_path, boxes):
    assert "All files" not in SAVE_FILTER and "*.durer" in SAVE_FILTER
    w = make(qtbot)
    assert not w.controller.save(str(tmp_path / "cube.obj"))
    assert not (tmp_path / "cube.obj").exists()
    assert "tagged format" in boxes[0][1] and "save_model" not in boxes[0][1]
    assert w.controller.save(str(tmp_path / "cube"))
    assert (tmp_path / "cube.durer").exists()


@pytest.mark.slow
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


# -- the feature angle dialog, the Window and planes dialog ------------------------------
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


# -- the shelf's names, the names Export and Save suggest --------------------------------
def test_the_shelf_names_are_lower_case_like_the_files_say(qtbot):
    from app.components import shelf
    labels = [label for label, _ in shelf.shelf()]
    assert "octahedron" in labels
    # a capital only for an acronym ("UV sphere 16x12")
    assert all(not la[0].isupper() or la.split()[0].isupper() for la in labels), labels


@pytest.mark.slow
def test_export_and_save_suggest_a_name_by_one_rule_in_the_last_folder_used(
        qtbot, tmp_path, monkeypatch):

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
