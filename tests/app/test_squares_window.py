"""Dürer's second method in the app: View ▸ Graph-paper method, its squares on the
paper, their tooltips, the room's ray, --squares, --light and the JSON's "squares"."""

import json

import numpy as np
import pytest
from PySide6.QtCore import QPointF
from PySide6.QtGui import QImage

import durer_core as dc
from app import cli
from app.components.controller import Controller, Picture, Refusal
from app.squareslayer import square_tooltip, squares_image

from .conftest import MODELS, listen

ROOM, LUTE = str(MODELS / "room.durer"), str(MODELS / "lute.durer")




def test_the_option_renders_the_cores_squares_of_the_displayed_scene():
    c = Controller()
    assert c.picture.squares is None
    assert c.set_option("squares", True)
    sq = c.picture.squares
    want = dc.render_squares([dc.cube()], dc.View(), n=100)
    assert sq.n == 100 and np.array_equal(sq.face, want.face)
    assert np.array_equal(sq.grey, want.grey)
    c.rotate(+1, 3)                      # a new pose, new squares
    r = dc.Rotation()
    r.step("xy", 0.05, 3)
    assert np.array_equal(c.picture.squares.face,
                          dc.render_squares([r.apply(dc.cube())], dc.View(), n=100).face)
    assert c.set_squares_n(40) and c.picture.squares.n == 40
    assert c.set_option("squares", False) and c.picture.squares is None


def test_squares_are_not_cast_again_when_nothing_they_depend_on_changed(monkeypatch):
    c = Controller()
    c.set_option("squares", True)
    calls = []
    real = dc.render_squares
    monkeypatch.setattr(dc, "render_squares", lambda *a, **k: calls.append(1) or real(*a, **k))
    c.set_option("cull", True)           # the Drawing changes, the squares do not
    assert calls == []
    c.rotate()
    assert calls == [1]


def test_a_scene_without_faces_is_refused_with_the_cores_message(tmp_path):
    wire = tmp_path / "w.durer"
    wire.write_text("nVerts: 2\nvertTable:\n0 0 0 2\n1 1 0 2\nnEdges: 1\nedgeTable:\n0 0 1\n")
    c = Controller(dc.load_model(str(wire)), str(wire))
    events = listen(c)
    assert not c.set_option("squares", True)
    refusals = [e for e in events if isinstance(e, Refusal)]
    assert refusals and refusals[0].text == dc.NO_FACES_MESSAGE
    assert refusals[0].status == "The graph-paper method needs faces; this model has none"
    assert not c.options["squares"]


def test_opening_a_faceless_model_with_squares_on_says_so(tmp_path):
    wire = tmp_path / "w.durer"
    wire.write_text("nVerts: 2\nvertTable:\n0 0 0 2\n1 1 0 2\nnEdges: 1\nedgeTable:\n0 0 1\n")
    c = Controller()
    c.set_option("squares", True)
    events = listen(c)
    assert c.open(str(wire))
    p = [e for e in events if isinstance(e, Picture)][-1]
    # said first: the end of a long message is elided in the status bar
    assert p.message.startswith("The graph-paper method needs faces; this model has none")
    assert (p.squares.face == -1).all()


@pytest.mark.parametrize("n", [0, 2001, 2.5, True, "7"])
def test_a_bad_number_of_squares_is_refused(n):
    c = Controller()
    events = listen(c)
    assert not c.set_squares_n(n)
    assert isinstance(events[-1], Refusal) and c.squares_n == 100


def test_the_lamp_is_the_cores_and_a_zero_lamp_is_refused():
    c = Controller()
    c.set_option("squares", True)
    assert c.set_light((0.0, 0.0, -1.0))
    want = dc.render_squares([dc.cube()], dc.View(), n=100, light=(0.0, 0.0, -1.0))
    assert np.array_equal(c.picture.squares.grey, want.grey)
    events = listen(c)
    assert not c.set_light((0, 0, 0)) and isinstance(events[-1], Refusal)


def test_the_image_puts_row_0_at_the_bottom_and_leaves_untouched_squares_clear():
    sq = dc.render_squares([dc.cube()], dc.View(), n=10)
    img = squares_image(sq)
    assert (img.width(), img.height()) == (10, 10)
    for i in range(10):
        for j in range(10):
            a = img.pixelColor(j, i).alpha()         # image row i is squares row i
            assert (a == 255) == (sq.face[i, j] >= 0)


@pytest.fixture
def room_in_squares(window):
    """The window showing the woodcut's room in squares alone (no dots, no segments)."""
    c = window.controller
    c.open(ROOM)
    c.set_option("squares", True)
    c.set_option("dots", False)
    c.set_option("segments", False)
    return window


@pytest.mark.slow
def test_the_squares_lie_where_their_centres_are_on_the_paper(room_in_squares):
    window = room_in_squares
    c = window.controller
    sq = c.picture.squares
    window.paper.fit_picture()
    window.paper.viewport().repaint()
    img = window.paper.viewport().grab().toImage().convertToFormat(QImage.Format.Format_RGB32)
    # sample the centres of a few squares: darker grey squares come out darker
    n, s = sq.n, sq.scale
    samples = [(i, j) for i in (5, 50, 95) for j in (5, 50, 95)]
    values = []
    for i, j in samples:
        pos = window.paper.mapFromScene(QPointF((j + 0.5) * s / n, (i + 0.5) * s / n))
        values.append(img.pixelColor(pos.x(), pos.y()).lightness())
    greys = [sq.grey[i, j] for i, j in samples]
    order = np.argsort(greys)
    assert all(values[order[k]] <= values[order[k + 1]] + 2 for k in range(len(order) - 1))


@pytest.mark.slow
def test_hovering_a_square_says_what_the_string_touched(room_in_squares):
    window = room_in_squares
    c = window.controller
    sq = c.picture.squares
    i, j = 70, 30
    s, n = sq.scale, sq.n
    text = window.paper.item_tooltip_at(QPointF((j + 0.5) * s / n, (i + 0.5) * s / n))
    assert text == square_tooltip(sq, i, j, c.models)
    f, k = int(sq.face[i, j]), int(sq.model[i, j])
    assert text.startswith(f"square ({i}, {j}): face {f} of {c.models[k]} at (")
    assert text.endswith(f"from the eye, grey {sq.grey[i, j]:.2f}")
    assert f"{sq.depth[i, j]:.2f} from the eye" in text


def test_hovering_a_square_draws_its_ray_in_the_room(window):
    c = window.controller
    c.set_option("squares", True)
    c.set_option("dots", False)
    c.set_option("segments", False)
    window.controller.set_option("room", True)
    sq = c.picture.squares
    i, j = 50, 50                         # the middle of the cube's front face
    window.paper.hover_at(QPointF((j + 0.5) * sq.scale / sq.n, (i + 0.5) * sq.scale / sq.n))
    assert window.room.hovered == ("square", i, j)
    ray = window.room.strings[0]
    assert np.array_equal(ray, dc.square_ray(sq, c.state.view, i, j))
    assert np.array_equal(ray[0], [0, 0, 0]) and np.array_equal(ray[1], sq.point[i, j])


@pytest.mark.slow
def test_the_menu_toggle_and_the_squares_dialog(window, monkeypatch):
    window.controls.squares_action.trigger()
    assert window.controller.options["squares"]
    assert window.paper.squares_item.squares is window.controller.picture.squares
    monkeypatch.setattr("app.window.QInputDialog.getInt", lambda *a, **k: (25, True))
    window.controls.squares_n_action.trigger()
    assert window.controller.squares_n == 25 and window.paper.squares_item.squares.n == 25
    window.controls.squares_action.trigger()
    assert window.paper.squares_item.squares is None


# -- the command line ------------------------------------------------------------------
def test_cli_squares_json_rows_from_the_bottom(tmp_path):
    out = tmp_path / "d.json"
    assert cli.main(["--squares", "12", "--light", "0,1,-1", "--export-json", str(out)]) == 0
    doc = json.loads(out.read_text())
    want = dc.render_squares([dc.cube()], dc.View(), n=12, light=(0, 1, -1))
    assert doc["squares"]["n"] == 12
    assert doc["squares"]["grey"] == want.grey.tolist()
    assert doc["squares"]["face"] == want.face.tolist()
    assert doc["squares"]["model"] == want.model.tolist()


def test_cli_without_squares_writes_none():
    doc = cli.build_controller(cli.parse_args([]))
    assert doc.picture.squares is None


@pytest.mark.parametrize("argv, words", [
    (["--squares", "0"], "--squares 0"),
    (["--squares", "5000"], "--squares 5000"),
    (["--squares", "10", "--light", "0,0,0"], "--light 0,0,0"),
    (["--squares", "10", "--light", "1,2"], "--light 1,2"),
    (["--squares", "10", "--light", "a,b,c"], "--light a,b,c"),
])
def test_cli_refuses_bad_squares_and_lamps(argv, words, capsys):
    assert cli.main(argv + ["--export-json", "-"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and words in err[0]


def test_cli_squares_of_a_faceless_model_is_exit_2(tmp_path, capsys):
    wire = tmp_path / "w.obj"
    wire.write_text("v 0 0 2\nv 1 0 2\nl 1 2\n")
    assert cli.main([str(wire), "--squares", "10", "--export-json", "-"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and dc.NO_FACES_MESSAGE in err[0]


@pytest.mark.slow
def test_cli_hide_and_snapshot(tmp_path):
    out = tmp_path / "s.png"
    assert cli.main([ROOM, "--squares", "20", "--hide", "dots", "--hide", "segments",
                     "--snapshot", str(out)]) == 0
    img = QImage(str(out))
    assert not img.isNull()
