"""The menus: Help, the paper's context menu, the Precision ticks, and the settings
remembered between runs."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QTimer
from PySide6.QtGui import QContextMenuEvent
from PySide6.QtWidgets import QApplication, QMenu

import durer_core as dc
from app import actions, version

from .conftest import ROOT, checked, max_diff, type_step
from .conftest import make_window as make


# -- Help, the context menu, remembered settings ----------------------------------------
def docs_keyboard_rows():
    """The table of the documentation's Keyboard section (docs/window.md)."""
    text = (ROOT / "docs" / "window.md").read_text(encoding="utf-8")
    section = text.split("\n## Keyboard\n", 1)[1].split("\n#", 1)[0]
    rows = [line for line in section.splitlines() if line.startswith("|")][2:]
    return [tuple(c.strip() for c in r.strip("|").split("|")) for r in rows]


@pytest.mark.slow
@pytest.mark.qt_log_ignore("This plugin does not support propagateSizeHints")
def test_help_keyboard_shortcuts_is_the_docs_table(qtbot):
    assert docs_keyboard_rows() == list(actions.KEYBOARD)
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


@pytest.mark.slow
def test_about_names_the_version(qtbot, monkeypatch):
    import tomllib
    want = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["version"]
    assert version() == want
    shown = []
    monkeypatch.setattr("app.window.QMessageBox.about",
                        lambda parent, title, text: shown.append(text))
    make(qtbot).about()
    assert f"Dürer</b> {want}" in shown[0]


@pytest.mark.slow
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


@pytest.mark.slow
def test_plane_step_and_toggles_are_remembered_between_runs(qtbot):
    w = make(qtbot, persist=True)
    w.controller.set_plane("yz")
    type_step(qtbot, w, "0,125")
    w.controls.dots_action.trigger()
    w.close()
    again = make(qtbot, persist=True)
    assert (again.controller.plane, again.controller.step) == ("yz", 0.125)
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
    assert (fresh.controller.plane, fresh.controller.step, fresh.controller.options["dots"]) == \
        ("xy", 0.05, True)
    assert max_diff(fresh.current_drawing(), dc.render(dc.cube())) == 0


# -- the Precision menu ticks exactly the scene's precision -------------------------
@pytest.mark.slow
def test_a_refused_precision_leaves_one_tick_and_float32_works_later(qtbot, boxes):
    huge = dc.Model([(0, 0, 2), (1e299, 0, 1e299)], [(0, 1)], name="huge")
    w = make(qtbot, model=huge)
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


def mnemonic(text: str) -> str | None:
    """The letter after a single '&' ('&&' is a literal ampersand), lower-cased."""
    k = text.replace("&&", "").find("&")
    return None if k < 0 else text.replace("&&", "")[k + 1].lower()


def test_every_menu_item_has_a_mnemonic_of_its_own(qtbot):
    # Alt+V then a letter must reach one item: two items on one letter make Qt cycle
    # between them and a user's key press land on the wrong one
    w = make(qtbot)
    menus = [m for m in w.findChildren(QMenu) if m.actions()] + [w.controls.paper_menu]
    assert {m.title().replace("&", "") for m in menus} >= {
        "File", "View", "Rotate", "Tools", "Help", "Drawing style", "Hidden lines", "Arithmetic"}
    for menu in menus:
        acts = [a for a in menu.actions() if not a.isSeparator() and a.isVisible()]
        items = [a.text() for a in acts]
        letters = [mnemonic(t) for t in items if mnemonic(t)]
        assert len(set(letters)) == len(letters), (menu.title(), items)
        assert all(letter.isalnum() for letter in letters), (menu.title(), items)
        # the shelf's entries and greyed placeholders ("(no recent files)") may go without
        if menu.title() != "&Models":
            assert all(mnemonic(a.text()) for a in acts if a.isEnabled()), (menu.title(), items)
    bar = [a.text() for a in w.menuBar().actions()]
    assert len({mnemonic(t) for t in bar}) == len(bar)


def test_an_ampersand_in_a_file_name_is_shown_not_taken_for_a_mnemonic(qtbot, tmp_path):
    w = make(qtbot, persist=True)
    path = tmp_path / "R&D cube.durer"
    cube = dc.cube()
    dc.save_model(dc.Model(cube.vertices, cube.edges, cube.faces, name="R&D cube"), str(path))
    w.open_model(str(path))
    qtbot.waitUntil(lambda: "R&D cube" in w.windowTitle())
    recent = next(m for m in w.findChildren(QMenu) if m.title().replace("&", "") == "Open Recent")
    first = recent.actions()[0]
    assert first.text() == "&1  R&&D cube.durer" and mnemonic(first.text()) == "1"
    removing = next(m for m in w.findChildren(QMenu) if m.title().replace("&", "") == "Remove model")
    assert [a.text() for a in removing.actions()] == ["&1  R&&D cube"]
