"""Save and Export ask before replacing the final name (the one the suffix made), and
only then (issue 21, item 3)."""

import pytest
from PySide6.QtWidgets import QFileDialog, QMessageBox

import durer_core as dc
from app import dialogs
from app.components.formats import EXPORT_FILTER, SAVE_FILTER
from app.window import MainWindow


@pytest.fixture
def win(qtbot):
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    return w


class Dialog:
    """QFileDialog.getSaveFileName answering `names` in turn (what the user typed)."""

    def __init__(self, monkeypatch, names, chosen):
        self.names, self.starts = list(names), []
        monkeypatch.setattr(QFileDialog, "getSaveFileName", staticmethod(self.ask))
        self.chosen = chosen

    def ask(self, parent, title, start, filters):
        self.starts.append(start)
        return (self.names.pop(0), self.chosen) if self.names else ("", "")


def answer(monkeypatch, *replies):
    asked = []
    replies = list(replies)

    def question(parent, title, text, buttons, default):
        asked.append(text)
        return replies.pop(0)
    monkeypatch.setattr(QMessageBox, "question", staticmethod(question))
    return asked


# -- the final name is asked about --------------------------------------------------
@pytest.mark.slow
def test_export_asks_before_replacing_the_name_the_suffix_made(win, tmp_path, monkeypatch):
    precious = tmp_path / "precious.png"
    precious.write_bytes(b"keep me")
    d = Dialog(monkeypatch, [str(tmp_path / "precious")], "PNG image (*.png)")
    asked = answer(monkeypatch, QMessageBox.StandardButton.No)
    win.export_dialog()
    assert precious.read_bytes() == b"keep me"
    assert asked == ["precious.png already exists.\nDo you want to replace it?"]
    assert d.starts[1] == str(precious)          # No: back to the dialog, with that name


@pytest.mark.slow
def test_save_replaces_the_final_name_only_when_told_to(win, tmp_path, monkeypatch):
    precious = tmp_path / "precious.durer"
    precious.write_text("keep me")
    Dialog(monkeypatch, [str(tmp_path / "precious")] * 2, "Dürer model (*.durer)")
    asked = answer(monkeypatch, QMessageBox.StandardButton.No, QMessageBox.StandardButton.Yes)
    win.save_dialog()
    assert len(asked) == 2
    assert dc.load_model(str(precious)).name == "cube"        # replaced on the Yes


def test_no_question_for_a_new_name_or_one_typed_in_full(tmp_path, monkeypatch):
    (tmp_path / "old.png").write_bytes(b"x")
    asked = answer(monkeypatch)
    Dialog(monkeypatch, [str(tmp_path / "new")], "PNG image (*.png)")
    assert dialogs.ask_save_path(None, "Export", str(tmp_path), "a", EXPORT_FILTER, ".png") \
        == str(tmp_path / "new.png")
    # the dialog asked about a name typed with its suffix itself
    Dialog(monkeypatch, [str(tmp_path / "old.png")], "PNG image (*.png)")
    assert dialogs.ask_save_path(None, "Export", str(tmp_path), "a", EXPORT_FILTER, ".png") \
        == str(tmp_path / "old.png")
    Dialog(monkeypatch, [str(tmp_path / "x")], "")
    assert dialogs.ask_save_path(None, "Save", str(tmp_path), "a", SAVE_FILTER, ".durer") \
        == str(tmp_path / "x.durer")
    assert asked == []
