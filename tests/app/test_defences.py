"""Issue 21, items 3 and 8: Save and Export ask before replacing the final name, and a
bug in the core during a command is a refusal, not a crash."""

import sys

import pytest
from PySide6.QtWidgets import QFileDialog, QMessageBox

import durer_core as dc
from app import dialogs
from app.components.controller import Controller, Refusal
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


# -- 3. the final name is asked about -----------------------------------------------
def test_export_asks_before_replacing_the_name_the_suffix_made(win, tmp_path, monkeypatch):
    precious = tmp_path / "precious.png"
    precious.write_bytes(b"keep me")
    d = Dialog(monkeypatch, [str(tmp_path / "precious")], "PNG image (*.png)")
    asked = answer(monkeypatch, QMessageBox.StandardButton.No)
    win.export_dialog()
    assert precious.read_bytes() == b"keep me"
    assert asked == ["precious.png already exists.\nDo you want to replace it?"]
    assert d.starts[1] == str(precious)          # No: back to the dialog, with that name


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


# -- 8. the last line of defence --------------------------------------------------------
@pytest.mark.parametrize("error", [RecursionError("maximum recursion depth exceeded"),
                                   ZeroDivisionError("float division by zero"),
                                   MemoryError()])
def test_a_bug_in_the_renderer_is_a_refusal_and_the_picture_stays(win, monkeypatch, boxes,
                                                                  error):
    before = win.current_drawing()
    hooked = []
    monkeypatch.setattr(sys, "excepthook", lambda *a: hooked.append(a))
    busy = []
    real = win.clock.before_render
    monkeypatch.setattr(win.clock, "before_render",
                        lambda p: (real("exact"), busy.append(win.clock._busy)))

    def broken(*a, **k):
        raise error
    monkeypatch.setattr(dc, "render", broken)
    assert not win.rotate_step(+1)
    assert busy == [True] and not win.clock._busy          # the busy cursor ended
    assert win.current_drawing() is before and win.controller.state.rotation.is_identity()
    title, text = boxes[-1]
    assert title == "Cannot draw this"
    assert text.startswith(f"the renderer failed: {type(error).__name__}")
    assert text.endswith("; the picture is unchanged")
    assert hooked == []


def test_a_bug_in_the_graph_paper_method_is_a_refusal_too(win, monkeypatch, boxes):
    monkeypatch.setattr(dc, "render_squares", lambda *a, **k: 1 / 0)
    win.controls.squares_action.trigger()
    assert not win.controller.options["squares"]
    assert not win.controls.squares_action.isChecked()           # the tick went back
    assert "the renderer failed: ZeroDivisionError" in boxes[-1][1]


def test_a_bug_in_a_reader_is_a_refusal(win, monkeypatch, boxes, tmp_path):
    path = tmp_path / "m.durer"
    path.write_text("x")
    monkeypatch.setattr(dc, "load_model_with_notes",
                        lambda *a: (_ for _ in ()).throw(RecursionError("deep")))
    assert not win.open_model(str(path))
    assert boxes[-1][0] == "Cannot open model" and "RecursionError: deep" in boxes[-1][1]


def test_without_the_window_a_bug_still_propagates(monkeypatch):
    """The command line reports it as an internal error (exit 1), not as a refusal."""
    c = Controller()
    events = []
    c.subscribe(events.append)
    monkeypatch.setattr(dc, "render", lambda *a, **k: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        c.rotate(+1)
    assert not any(isinstance(e, Refusal) for e in events)


def test_a_bug_in_a_reader_on_reload_is_a_refusal(win, monkeypatch, boxes):
    from pathlib import Path
    path = str(Path(__file__).resolve().parents[2] / "models" / "cube.durer")
    assert win.open_model(path)
    before = win.current_drawing()
    monkeypatch.setattr(dc, "load_model_with_notes",
                        lambda *a: (_ for _ in ()).throw(MemoryError()))
    assert not win.controller.reload()
    assert boxes[-1][0] == "Cannot reload model" and "MemoryError" in boxes[-1][1]
    assert win.current_drawing() is before
