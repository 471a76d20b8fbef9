"""Models in and out: Open (dialog, recent, drop), bad files, placement, Reload, Save."""

import os
from pathlib import Path

import numpy as np
import PySide6
import pytest
from PySide6.QtCore import QMimeData, QPoint, QPointF, Qt, QUrl
from PySide6.QtGui import QDragEnterEvent, QDropEvent
from PySide6.QtWidgets import QApplication

import durer_core as dc
from app import settings as prefs
from app.window import MainWindow

from .conftest import MODELS, centred_cube, max_diff, write_tagged


@pytest.fixture
def in_front(tmp_path):
    """A model already in front of the eye (it must not move)."""
    v = [(-0.2, -0.2, 2.0), (0.3, -0.2, 2.0), (0.3, 0.3, 2.5), (-0.2, 0.3, 3.0)]
    return write_tagged(tmp_path / "tetra.durer", v, [(0, 1), (1, 2), (2, 3), (3, 0), (0, 2)],
                        name="tetra")


def choose(monkeypatch, path, seen=None):
    def ask(parent, title, start, filters):
        if seen is not None:
            seen.update(start=start, filters=filters)
        return path, "Models"
    monkeypatch.setattr("app.dialogs.QFileDialog.getOpenFileName", ask)


def test_open_through_the_dialog(window, monkeypatch, in_front):
    seen = {}
    choose(monkeypatch, in_front, seen)
    window.controls.open_action.trigger()
    loaded = dc.load_model(in_front)
    assert window.controller.state.loaded == loaded and window.controller.state.path == in_front
    assert max_diff(window.current_drawing(), dc.render(loaded)) == 0.0
    assert not np.any(window.controller.state.offset)                       # already in front
    assert window.windowTitle() == "tetra (tetra.durer) — Dürer"
    assert seen["filters"].startswith("Models (*.durer *.txt *.obj *.off *.ply)")
    assert "All files (*)" in seen["filters"]
    assert prefs.recent_files() == [in_front]
    # the next dialog starts in the folder the last file came from
    window.controls.open_action.trigger()
    assert seen["start"] == os.path.dirname(in_front)
    assert window.status.counts.text().startswith("4 vertices · 5 edges")


def test_a_bad_file_changes_nothing(window, monkeypatch, boxes, tmp_path):
    # an auto-placed model, so a failed open that reset the placement would show
    assert window.open_model(str(MODELS / "book-sample.durer"))
    assert np.any(window.controller.state.offset) and window.controller.state.placed_by == "auto"
    placement = window.status.placement.text()
    window.rotate_step(+1)
    window.rotate_step(+1)
    s = window.controller.state
    before = (s.loaded, s.rotation.matrix.copy(), s.offset.copy(), window.current_drawing(),
              window.windowTitle(), prefs.recent_files())
    bad = tmp_path / "bad.durer"
    bad.write_text("name: bad\nvertTable:\n0 0 0 1\n1 0 0 2\n2 0 zero 3\n", encoding="utf-8")
    choose(monkeypatch, str(bad))
    window.controls.open_action.trigger()
    assert len(boxes) == 1
    title, text = boxes[0]
    assert f"{bad}:5:" in text                           # the loader's file and line
    s = window.controller.state
    after = (s.loaded, s.rotation.matrix, s.offset, window.current_drawing(), window.windowTitle(),
             prefs.recent_files())
    assert after[0] is before[0] and after[3] is before[3]
    assert np.array_equal(after[1], before[1]) and np.array_equal(after[2], before[2])
    assert after[4:] == before[4:]
    assert window.controller.state.rotation.total("xy") == pytest.approx(0.1)
    assert window.controller.state.placed_by == "auto" and window.status.placement.text() == placement


@pytest.mark.slow
@pytest.mark.parametrize("name, error", [
    ("missing.durer", "No such file"), ("folder.durer", "directory"),
    ("model.stl", ".stl"), ("empty.obj", "empty.obj")])
def test_unreadable_files_show_a_message(window, boxes, tmp_path, name, error):
    (tmp_path / "folder.durer").mkdir()
    (tmp_path / "model.stl").write_text("solid x\n")
    (tmp_path / "empty.obj").write_text("")
    before = window.current_drawing()
    assert not window.open_model(str(tmp_path / name))
    assert len(boxes) == 1 and error in boxes[0][1] and name in boxes[0][1]
    assert window.current_drawing() is before and window.controller.state.path is None


def test_an_origin_centred_model_is_placed_in_front(window, monkeypatch):
    path = str(MODELS / "book-sample.durer")
    choose(monkeypatch, path)
    window.controls.open_action.trigger()
    loaded = dc.load_model(path)
    view = window.controller.state.view
    assert dc.needs_framing(loaded, view)
    assert np.array_equal(window.controller.state.offset, dc.frame_offset(loaded, view))
    shown = window.controller.shown
    assert np.allclose(shown.bounding_box_center()[:2], 0.0)          # on the line of sight
    assert shown.vertices[:, 2].min() > view.near
    assert shown.edges.tolist() == loaded.edges.tolist()
    assert np.allclose(shown.vertices - loaded.vertices, window.controller.state.offset)   # moved only
    d = window.current_drawing()
    assert max_diff(d, dc.render(dc.frame_model(loaded, view))) == 0.0
    assert len(d.dots) == 8 and d.n_clipped == 0
    # about 80 % of the window: the front face spans 80 mm of the 100 mm square
    assert d.dots[:, 0].max() - d.dots[:, 0].min() == pytest.approx(80.0)
    assert window.status.placement.text().startswith("auto-placed: moved (")
    assert "moved by" in window.statusBar().currentMessage()


def test_the_book_cube_is_never_moved(window):
    assert not np.any(window.controller.state.offset) and window.controller.state.placed_by == ""
    path = str(MODELS / "cube.durer")
    assert window.open_model(path)
    assert not np.any(window.controller.state.offset)
    assert max_diff(window.current_drawing(), dc.render(dc.cube())) < 1e-12


@pytest.mark.slow
def test_rotation_turns_the_placed_model_about_its_centre(window, tmp_path):
    v, e = centred_cube(side=3.0)
    window.open_model(write_tagged(tmp_path / "c.durer", v, e))
    placed = window.controller.state.placed()
    window.controller.set_plane("xz")
    window.rotate_step(+1, count=3)
    expected = dc.render(placed.rotated("xz", 0.15))
    assert max_diff(window.current_drawing(), expected) <= 1e-12


@pytest.mark.slow
def test_keep_file_coordinates(window, tmp_path, qtbot):
    v, e = centred_cube()
    path = write_tagged(tmp_path / "c.durer", v, e)
    window.open_model(path)
    assert np.any(window.controller.state.offset)
    window.controls.keep_coords_action.trigger()
    assert prefs.get_bool("keep_file_coordinates")
    assert not np.any(window.controller.state.offset)
    assert max_diff(window.current_drawing(), dc.render(dc.load_model(path))) == 0.0
    assert window.status.placement.text() == "not moved"
    # a new window remembers the preference, and a file opened there stays put
    w2 = MainWindow()
    qtbot.addWidget(w2)
    assert w2.controls.keep_coords_action.isChecked()
    w2.open_model(path)
    assert not np.any(w2.controller.state.offset)
    window.controls.keep_coords_action.trigger()                  # back to automatic placement
    assert np.array_equal(window.controller.state.offset, dc.frame_offset(window.controller.state.loaded,
                                                               window.controller.state.view))


@pytest.mark.slow
def test_frame_model_on_demand_keeps_the_rotation(window):
    window.rotate_step(+1)
    window.controls.frame_action.trigger()
    offset = dc.frame_offset(dc.cube(), dc.View())
    assert np.array_equal(window.controller.state.offset, offset)
    expected = dc.render(dc.cube().translated(offset).rotated("xy", 0.05))
    assert max_diff(window.current_drawing(), expected) <= 1e-12
    assert window.status.placement.text().startswith("framed: moved")


def test_reload_reads_the_edited_file_and_keeps_the_rotation(window, boxes, in_front):
    window.open_model(in_front)
    window.rotate_step(+1)
    text = Path(in_front).read_text()
    Path(in_front).write_text(text.replace("3 -0.2 0.3 3.0", "3 -0.25 0.35 3.0"))
    window.controls.reload_action.trigger()
    assert window.controller.state.loaded.vertices[3].tolist() == [-0.25, 0.35, 3.0]
    assert window.controller.state.rotation.total("xy") == pytest.approx(0.05)
    expected = dc.render(dc.load_model(in_front).rotated("xy", 0.05))
    assert max_diff(window.current_drawing(), expected) <= 1e-12
    # a file broken in the editor: a message, and the last good model stays
    before = window.current_drawing()
    Path(in_front).write_text(text.replace("edgeTable:", "edgeTable:\n9 0 99"))
    assert not window.controller.reload()
    assert len(boxes) == 1 and in_front in boxes[0][1]
    assert window.current_drawing() is before


def test_a_failed_reload_replaces_the_reloaded_message(window, boxes, in_front):
    window.open_model(in_front)
    assert window.controller.reload()
    assert window.statusBar().currentMessage().startswith("Reloaded tetra.durer")
    Path(in_front).write_text("name: broken\nvertTable:\n0 0 zero 1\n", encoding="utf-8")
    assert not window.controller.reload()
    message = window.statusBar().currentMessage()
    assert message.startswith("Reload failed: tetra.durer")      # not a stale "Reloaded"
    assert "Reloaded" not in message
    assert len(boxes) == 1 and boxes[0][0] == "Cannot reload model"


def test_reload_of_the_built_in_cube_says_why_not(window):
    assert not window.controller.reload()
    assert "built-in" in window.statusBar().currentMessage()


@pytest.mark.slow
def test_open_recent(window, tmp_path, in_front):
    paths = [write_tagged(tmp_path / f"m{i}.durer", [(0, 0, 2), (0.1, 0, 2)], [(0, 1)],
                          name=f"m{i}") for i in range(10)]
    for p in paths:
        window.open_model(p)
    window.rebuild_recent_menu()
    entries = [a for a in window.controls.recent_menu.actions() if a.data()]
    assert [a.data() for a in entries] == paths[::-1][:prefs.MAX_RECENT]
    assert entries[0].text().startswith("&1  m9.durer")
    os.remove(paths[8])
    window.rebuild_recent_menu()
    entries = [a for a in window.controls.recent_menu.actions() if a.data()]
    assert not entries[1].isEnabled() and "(missing)" in entries[1].text()
    entries[3].trigger()                                   # m6
    assert window.controller.state.path == paths[6]
    assert prefs.recent_files()[:2] == [paths[6], paths[9]]
    clear = [a for a in window.controls.recent_menu.actions() if a.text() == "&Clear list"][0]
    clear.trigger()
    assert prefs.recent_files() == []


#: Qt 6.12 gave QDragEnterEvent a QPointF constructor and deprecated the QPoint one,
#: which was the only one before: each Qt gets the one it does not warn about.
DRAG_POS = (QPointF(100, 100) if PySide6.__version_info__[:2] >= (6, 12)
            else QPoint(100, 100))


def drag_events(path_or_text):
    mime = QMimeData()
    if os.path.sep in path_or_text:
        mime.setUrls([QUrl.fromLocalFile(path_or_text)])
    else:
        mime.setText(path_or_text)
    kw = (Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
          Qt.KeyboardModifier.NoModifier)
    return (QDragEnterEvent(DRAG_POS, *kw), QDropEvent(QPointF(100, 100), *kw), mime)


def test_dropping_a_file_opens_it(window, in_front):
    enter, drop, _mime = drag_events("just text")
    window.dragEnterEvent(enter)
    assert not enter.isAccepted()
    enter, drop, _mime = drag_events(in_front)
    window.dragEnterEvent(enter)
    assert enter.isAccepted()
    window.dropEvent(drop)
    assert window.controller.state.path == in_front


def test_drops_reach_the_window_through_qt(window, in_front):
    """Qt's own event dispatch must find the window's drag and drop handlers, not
    only a direct call."""
    enter, drop, _mime = drag_events(in_front)
    QApplication.sendEvent(window, enter)
    assert enter.isAccepted()
    QApplication.sendEvent(window, drop)
    assert window.controller.state.path == in_front


def test_save_model_as_writes_the_displayed_model(window, monkeypatch, tmp_path):
    window.controller.frame()
    window.rotate_step(+1, count=4)
    monkeypatch.setattr("app.dialogs.QFileDialog.getSaveFileName",
                        lambda *a: (str(tmp_path / "posed"), "Dürer model (*.durer)"))
    window.controls.save_action.trigger()
    back = dc.load_model(str(tmp_path / "posed.durer"))
    shown = window.controller.shown
    assert np.array_equal(back.edges, shown.edges)
    assert np.abs(back.vertices - shown.vertices).max() <= 1e-12
    # and opening what was saved shows the same picture, unmoved
    window.open_model(str(tmp_path / "posed.durer"))
    assert not np.any(window.controller.state.offset)


def test_save_errors_go_to_a_message_box(window, boxes, tmp_path):
    assert not window.controller.save(str(tmp_path / "no" / "x.durer"))
    assert len(boxes) == 1 and "x.durer" in boxes[0][1]


@pytest.mark.parametrize("name", sorted(p.name for p in MODELS.iterdir()
                                         if p.suffix.lower() in dc.MODEL_SUFFIXES))
def test_every_shipped_model_opens_and_rotates(window, boxes, name):
    assert window.open_model(str(MODELS / name)), boxes
    d = window.current_drawing()
    assert len(d.dots) > 0 and len(d.segments) > 0
    for plane in ("xy", "yz", "xz"):
        window.controller.set_plane(plane)
        assert window.rotate_step(+1)
    assert boxes == []


def test_reload_is_only_offered_for_a_file(window, in_front):
    assert not window.controls.reload_action.isEnabled()
    window.open_model(in_front)
    assert window.controls.reload_action.isEnabled()


@pytest.mark.slow
def test_from_model_shows_a_model_as_if_opened_from_a_file(qtbot, tmp_path):
    v, e = centred_cube()
    path = write_tagged(tmp_path / "c.durer", v, e, name="centred")
    opened = MainWindow(persist=False)
    qtbot.addWidget(opened)
    assert opened.open_model(path)
    w = MainWindow.from_model(dc.load_model(path))
    qtbot.addWidget(w)
    assert max_diff(w.current_drawing(), opened.current_drawing()) == 0.0    # placed
    assert w.status.placement.text() == opened.status.placement.text()
    assert w.windowTitle() == "centred (no file) — Dürer"
    d = w.current_drawing()
    assert w.paper.item_tooltip_at(QPointF(*d.dots[0])) == \
        opened.paper.item_tooltip_at(QPointF(*d.dots[0]))
    assert w.rotate_step(+1)
    expected = dc.render(opened.controller.shown.rotated("xy", 0.05))
    assert max_diff(w.current_drawing(), expected) <= 1e-12
    assert not w.controls.reload_action.isEnabled()


def test_the_status_bar_says_what_reading_a_file_tolerated(window, boxes, tmp_path):
    fixture = Path(__file__).resolve().parents[1] / "core" / "fixtures" / "tolerated"
    assert window.status.notes.isHidden()
    path = tmp_path / "vcg.ply"
    path.write_bytes((fixture / "vcg-extra-values.ply").read_bytes())
    enter, drop, _mime = drag_events(str(path))       # a drop opens it as Open does
    window.dragEnterEvent(enter)
    window.dropEvent(drop)
    assert window.status.notes.text() == "read with 2 notes"
    assert not window.status.notes.isHidden()
    tip = window.status.notes.toolTip().splitlines()
    assert tip[1:] == [f"{path}:11: 4 rows, from this one on, hold more values than the "
                       f"header declares for the element: the extra values are ignored",
                       f"{path}:17: 2 lines, from this one on, after the last row the "
                       f"header counts are ignored"]
    wire = tmp_path / "wire.obj"
    wire.write_bytes((fixture / "two-vertex-face.obj").read_bytes().replace(b"f 4 1\n", b""))
    assert window.open_model(str(wire))
    assert window.status.notes.text() == "read with 1 note"
    assert not window.open_model(str(tmp_path / "missing.obj"))
    assert window.status.notes.text() == "read with 1 note" and len(boxes) == 1
    assert window.open_model(str(MODELS / "cube.durer"))
    assert window.status.notes.isHidden() and window.status.notes.text() == ""
