"""A bug in the core during a command is a refusal, not a crash, and the picture stays
(issue 21, item 8: the last line of defence)."""

import sys

import pytest

import durer_core as dc
from app.components.controller import Controller, Refusal
from app.window import MainWindow

from .conftest import MODELS, listen


@pytest.fixture
def win(qtbot):
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    return w


# -- the last line of defence -----------------------------------------------------------
@pytest.mark.slow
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


@pytest.mark.slow
def test_a_bug_in_the_graph_paper_method_is_a_refusal_too(win, monkeypatch, boxes):
    monkeypatch.setattr(dc, "render_squares", lambda *a, **k: 1 / 0)
    win.controls.squares_action.trigger()
    assert not win.controller.options["squares"]
    assert not win.controls.squares_action.isChecked()           # the tick went back
    assert "the renderer failed: ZeroDivisionError" in boxes[-1][1]


@pytest.mark.slow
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
    events = listen(c)
    monkeypatch.setattr(dc, "render", lambda *a, **k: 1 / 0)
    with pytest.raises(ZeroDivisionError):
        c.rotate(+1)
    assert not any(isinstance(e, Refusal) for e in events)


@pytest.mark.slow
def test_a_bug_in_a_reader_on_reload_is_a_refusal(win, monkeypatch, boxes):
    path = str(MODELS / "cube.durer")
    assert win.open_model(path)
    before = win.current_drawing()
    monkeypatch.setattr(dc, "load_model_with_notes",
                        lambda *a: (_ for _ in ()).throw(MemoryError()))
    assert not win.controller.reload()
    assert boxes[-1][0] == "Cannot reload model" and "MemoryError" in boxes[-1][1]
    assert win.current_drawing() is before
