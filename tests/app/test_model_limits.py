"""Models at the limits: unnamed ones, ones too big to place, rotations past the
coordinate limit, --rotate's bound."""

import json
import os

import numpy as np
import pytest

import durer_core as dc
from app import cli
from app.components.controller import Controller

from .conftest import make_window as make
from .conftest import max_diff, write_tagged


# -- unnamed models are called after their file --------------------------------------
@pytest.mark.slow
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


# -- models that cannot be placed, rotations that would overflow ---------------------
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
    w = make(qtbot, model=big)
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


# -- --rotate: a bound and a fast path -------------------------------------------------
def test_rotate_count_is_bounded(capsys):
    assert cli.main(["--rotate", "100000000000", "--export-json", "-"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--rotate" in err


@pytest.mark.slow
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
