"""File > Models: the shelf in models/, each model one click away (no dialog)."""

from pathlib import Path

import pytest
from PySide6.QtWidgets import QMenu

import durer_core as dc
from app.components import shelf

from .conftest import MODELS

SHIPPED = sorted(p for p in MODELS.iterdir() if p.suffix.lower() in dc.MODEL_SUFFIXES)


def entries(window):
    return [(a.text(), a.data()) for a in window.controls.models_menu.actions()]


@pytest.mark.slow
def test_the_menu_lists_every_shipped_model_by_name_sorted(window):
    listed = entries(window)
    assert sorted(Path(p) for _, p in listed) == SHIPPED
    names = [dc.load_model(p).name or Path(p).stem for _, p in listed]
    for (label, path), name in zip(listed, names, strict=True):
        # a name two files share is told apart by the file
        want = name if names.count(name) == 1 else f"{name} ({Path(path).name})"
        assert label == want
    assert len({t for t, _ in listed}) == len(listed)
    assert [t for t, _ in listed] == sorted((t for t, _ in listed), key=str.casefold)
    assert ("lute", str(MODELS / "lute.durer")) in listed
    # the book's sample file has no name: its stem stands in
    assert ("book-sample", str(MODELS / "book-sample.durer")) in listed
    # found by title: PySide6 6.8's QAction.menu() hands back a wrapper already deleted
    file_menu = next(m for m in window.findChildren(QMenu)
                     if m.title().replace("&", "") == "File")
    assert window.controls.models_menu.menuAction() in file_menu.actions()


@pytest.mark.slow
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_triggering_an_entry_opens_that_model(window, boxes, path):
    action = next(a for a in window.controls.models_menu.actions() if a.data() == str(path))
    action.trigger()
    assert boxes == []
    assert window.controller.state.path == str(path)
    assert window.controller.state.loaded == dc.load_model(path)


def test_a_bad_file_on_the_shelf_is_listed_and_says_why_when_opened(window, boxes, tmp_path):
    (tmp_path / "broken.durer").write_text("nVerts: 2\nvertTable:\n0 1 2 3\n")
    (tmp_path / "notes.md").write_text("not a model")
    window.controls.show_models(shelf.shelf(str(tmp_path)))
    assert entries(window) == [("broken", str(tmp_path / "broken.durer"))]
    before = window.controller.state.loaded
    window.controls.models_menu.actions()[0].trigger()
    assert len(boxes) == 1 and window.controller.state.loaded == before


def test_an_empty_shelf_says_so(window, tmp_path):
    window.controls.show_models(shelf.shelf(str(tmp_path / "missing")))
    (only,) = window.controls.models_menu.actions()
    assert only.text() == "(no models found)" and not only.isEnabled()
