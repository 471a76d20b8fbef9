"""View ▸ Hidden lines in the app (issue 30, item 5): the table's row and its flag, the
render's pieces (dc.visible_lines of the displayed models), the dashed pieces on real
pixels, hover naming the face that hides a piece, the JSON's "segments" and "hidden",
the SVG's dashes, the preference, and the worker for big scenes."""

import json
import re
import threading
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPointF
from PySide6.QtGui import QColor, QImage

import durer_core as dc
from app import cli
from app import settings as prefs
from app.components import controller as ctl
from app.components import options as opts
from app.components.controller import Controller
from app.components.tooltips import hidden_piece_tooltip
from app.export import export_picture
from app.layers import HIDDEN_DASHES
from app.window import MainWindow

from .conftest import MODELS

LUTE, CANDLE = str(MODELS / "lute.durer"), str(MODELS / "candlestick-front.durer")
NONCONVEX = str(MODELS / "nonconvex.durer")


def turned_cube() -> Controller:
    """The book's cube turned 0.3 rad in xy and 0.3 in yz: three faces seen."""
    c = Controller()
    c.set_plane("xy")
    c.rotate(+1, 6)
    c.set_plane("yz")
    c.rotate(+1, 6)
    return c


def same_pieces(a: dc.Drawing, b: dc.Drawing) -> None:
    assert np.array_equal(a.segments, b.segments)
    assert np.array_equal(a.segment_edges, b.segment_edges)
    assert np.array_equal(a.segment_sources, b.segment_sources)
    assert np.array_equal(a.segment_params, b.segment_params)
    assert np.array_equal(a.dot_vertices, b.dot_vertices)
    assert np.array_equal(a.dot_sources, b.dot_sources)


# -- the table's row -------------------------------------------------------------------
def test_the_row_is_a_rendered_choice_with_its_flag_and_preference():
    row = opts.BY_KEY["hidden_lines"]
    assert row.values == ("shown", "dashed", "removed") and row.default == "shown"
    assert row.renders and row.flag == "--hidden-lines" and row.pref_key == "hidden_lines"
    assert opts.Choices().hidden_lines == "shown"
    with pytest.raises(ValueError, match="hidden_lines must be one of shown, dashed"):
        opts.choices_of({"hidden_lines": "dotted"})


# -- the render ------------------------------------------------------------------------
def test_shown_draws_every_edge_whole_as_before():
    c = turned_cube()
    assert c.picture.hidden is None and len(c.drawing.segments) == 12


@pytest.mark.parametrize("mode", ["dashed", "removed"])
def test_dashed_and_removed_draw_the_cores_visible_pieces(mode):
    c = turned_cube()
    assert c.set_option("hidden_lines", mode)
    vl = dc.visible_lines(list(c.picture.models), c.state.view)
    h = c.picture.hidden
    assert h.mode == mode and c.drawing is h.visible
    same_pieces(c.drawing, vl.visible)
    same_pieces(h.hidden, vl.hidden)
    assert np.array_equal(h.hidden_face, vl.hidden_face)
    # a turned cube: the edges of its faces toward the eye, whole, the others hidden
    front = dc.render(c.picture.models[0], c.state.view, cull_back_faces=True)
    assert np.array_equal(c.drawing.segment_edges, front.segment_edges)
    assert np.array_equal(c.drawing.segments, front.segments)
    n = len(front.segment_edges)
    assert 0 < n < 12 and len(h.hidden.segments) == 12 - n
    assert np.array_equal(np.sort(np.concatenate([c.drawing.segment_edges,
                                                  h.hidden.segment_edges])), np.arange(12))
    assert np.array_equal(c.drawing.segment_params, np.tile([0.0, 1.0], (n, 1)))
    assert c.set_option("hidden_lines", "shown")
    assert c.picture.hidden is None and len(c.drawing.segments) == 12


def test_exact_precision_cuts_in_fractions():
    c = turned_cube()
    assert c.set_precision("exact") and c.set_option("hidden_lines", "removed")
    vl = dc.visible_lines(list(c.picture.models), c.state.view, precision="exact")
    same_pieces(c.drawing, vl.visible)
    same_pieces(c.picture.hidden.hidden, vl.hidden)


def test_dashed_to_removed_does_not_cut_the_edges_again(monkeypatch):
    c = turned_cube()
    calls = []
    real = dc.visible_lines
    monkeypatch.setattr(dc, "visible_lines", lambda *a, **k: calls.append(1) or real(*a, **k))
    c.set_option("hidden_lines", "dashed")
    c.set_option("hidden_lines", "removed")
    assert len(calls) == 1 and c.picture.hidden.mode == "removed"
    c.rotate(+1)
    assert len(calls) == 2


def test_several_models_each_piece_names_its_own_model():
    """The candlestick in front of the lute: the pieces' models are the two Drawings'
    own segment_sources, and the candlestick hides part of the lute."""
    c = Controller()
    assert c.open(LUTE) and c.add(CANDLE)
    assert c.set_option("hidden_lines", "dashed")
    models = list(c.picture.models)
    vl = dc.visible_lines(models, c.state.view)
    h = c.picture.hidden
    same_pieces(c.drawing, vl.visible)
    same_pieces(h.hidden, vl.hidden)
    lute_hidden_by_candle = (h.hidden.segment_sources == 0) & (h.hidden_model == 1)
    assert lute_hidden_by_candle.any()
    for d in (c.drawing, h.hidden):
        for k in (0, 1):
            mine = d.segment_sources == k
            assert (d.segment_edges[mine] < len(models[k].edges)).all()


def test_feature_edges_are_cut_and_named_as_the_displayed_models_edges():
    c = Controller()
    assert c.open(str(MODELS / "sphere.durer"))
    c.set_option("features", True)
    c.set_option("hidden_lines", "removed")
    m = c.picture.models[0]
    kept = dc.feature_edge_indices(m, c.choices.feature_angle)
    vl = dc.visible_lines(m.with_edges(m.edges.take(kept, axis=0)), c.state.view)
    assert np.array_equal(c.drawing.segment_edges, kept.take(vl.visible.segment_edges))
    assert np.array_equal(c.drawing.segments, vl.visible.segments)
    assert np.isin(c.picture.hidden.hidden.segment_edges, kept).all()


def test_culling_draws_only_what_culling_draws_and_every_face_still_hides():
    c = Controller()
    assert c.open(NONCONVEX)
    c.set_option("cull", True)
    c.set_option("hidden_lines", "removed")
    vl = dc.visible_lines(list(c.picture.models), c.state.view, cull_back_faces=True)
    same_pieces(c.drawing, vl.visible)
    culled = dc.render(c.picture.models[0], c.state.view, cull_back_faces=True)
    # the counterexample: culling keeps a face that is partly hidden
    assert len(c.picture.hidden.hidden.segments) > 0
    assert set(c.drawing.segment_edges) <= set(culled.segment_edges)


def test_a_big_scene_cuts_its_edges_on_the_worker(qtbot, monkeypatch):
    monkeypatch.setattr(ctl, "SLOW_EDGES", 0)          # every scene counts as big
    threads = []
    real = dc.visible_lines
    monkeypatch.setattr(dc, "visible_lines", lambda *a, **k: threads.append(
        threading.current_thread()) or real(*a, **k))
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    w.controls.hidden_lines_actions["dashed"].trigger()
    assert w.controller.choices.hidden_lines == "dashed"
    assert len(threads) == 1 and threads[0] is not threading.main_thread()


# -- the window ------------------------------------------------------------------------
@pytest.fixture
def cube_window(window):
    """The window on the turned cube, the book's look, 10 px per mm."""
    c = window.controller
    c.set_plane("xy")
    c.rotate(+1, 6)
    c.set_plane("yz")
    c.rotate(+1, 6)
    c.set_option("dots", False)
    window.paper.set_style("book")
    window.paper._set_px_per_mm(10.0)
    window.paper.centerOn(QPointF(50, 50))
    return window


def grab(window) -> QImage:
    p = window.paper
    p.viewport().repaint()
    return p.viewport().grab().toImage().convertToFormat(QImage.Format.Format_RGB32)


def inked_along(window, seg, blank: QImage) -> list[bool]:
    """Whether the paper differs from `blank` (the same picture without the hidden
    pieces) at each of 200 points along the middle 60% of `seg` (2, 2) mm, within a
    pixel of it (a 1 px line lies between pixel centres)."""
    img = grab(window)
    a, b = np.asarray(seg[0]), np.asarray(seg[1])
    out = []
    for t in np.linspace(0.2, 0.8, 200):
        q = window.paper.mapFromScene(QPointF(*(a + t * (b - a))))
        differs = False
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                c = QColor(img.pixel(q.x() + dx, q.y() + dy))
                p = QColor(blank.pixel(q.x() + dx, q.y() + dy))
                differs |= max(abs(c.red() - p.red()), abs(c.green() - p.green()),
                               abs(c.blue() - p.blue())) > 40
        out.append(differs)
    return out


@pytest.mark.slow
def test_the_menu_draws_hidden_pieces_dashed_or_not_at_all(cube_window):
    w = cube_window
    w.controls.hidden_lines_actions["removed"].trigger()
    assert w.controls.hidden_lines_actions["removed"].isChecked()
    blank = grab(w)
    w.controls.hidden_lines_actions["dashed"].trigger()
    h = w.controller.picture.hidden
    assert w.controls.hidden_lines_actions["dashed"].isChecked()
    for seg in h.hidden.segments:
        ink = inked_along(w, seg, blank)
        # dashes: ink and gaps along the hidden piece, in runs
        assert sum(ink) > 40 and len(ink) - sum(ink) > 20, ink
        runs = sum(1 for x, y in zip(ink, ink[1:], strict=False) if x != y)
        assert runs >= 6
    seg = h.hidden.segments[0]
    w.controls.hidden_lines_actions["removed"].trigger()
    assert not any(inked_along(w, seg, blank))
    w.controls.segments_action.trigger()           # Show segments off: no dashes either
    assert not w.controller.options["segments"]
    bare = grab(w)
    w.controls.hidden_lines_actions["dashed"].trigger()
    assert not any(inked_along(w, seg, bare))
    w.controls.segments_action.trigger()
    assert any(inked_along(w, seg, blank))


@pytest.mark.slow
def test_hovering_a_hidden_piece_names_its_edge_and_the_face_hiding_it(cube_window):
    w = cube_window
    w.controls.hidden_lines_actions["dashed"].trigger()
    h = w.controller.picture.hidden
    m = w.controller.picture.models[0]
    for j in range(len(h.hidden.segments)):
        a, b = h.hidden.segments[j]
        text = w.paper.item_tooltip_at(QPointF(*((a + b) / 2)))
        e = int(h.hidden.segment_edges[j])
        v0, v1 = m.edges[e]
        assert text.startswith(f"edge {e}: {v0}\u2013{v1}, hidden from 0 to 1 of it")
        assert text.endswith(f"hidden behind face {int(h.hidden_face[j])} of model 0")
    w.controls.hidden_lines_actions["removed"].trigger()
    a, b = h.hidden.segments[0]
    assert w.paper.item_tooltip_at(QPointF(*((a + b) / 2))) is None


def test_the_hidden_piece_tooltip_text():
    text = hidden_piece_tooltip(2, (2, 3), ((30, 70), (30, 30)), (0.25, 1.0), 4, 1,
                                model_name="candlestick", depths=(2.598, 3.0))
    assert text == ("edge 2: 2\u20133, hidden from 0.25 to 1 of it  (30.00, 70.00) \u2192 "
                    "(30.00, 30.00) mm, 2.60 \u2192 3.00 from the eye\n"
                    "hidden behind face 4 of model 1 (candlestick)")


@pytest.mark.slow
def test_the_choice_is_remembered(qtbot):
    w = MainWindow()
    qtbot.addWidget(w)
    w.controls.hidden_lines_actions["removed"].trigger()
    assert prefs.read_start().choices.hidden_lines == "removed"
    w2 = MainWindow()
    qtbot.addWidget(w2)
    assert w2.controller.choices.hidden_lines == "removed"
    assert w2.controls.hidden_lines_actions["removed"].isChecked()
    assert w2.controller.picture.hidden.mode == "removed"


@pytest.mark.slow
def test_the_svg_export_draws_dashes_as_dashes(cube_window, tmp_path):
    w = cube_window
    plain = tmp_path / "plain.svg"
    export_picture(w.paper, str(plain))
    assert "stroke-dasharray" not in plain.read_text(encoding="utf-8")
    w.controls.hidden_lines_actions["dashed"].trigger()
    dashed = tmp_path / "dashed.svg"
    export_picture(w.paper, str(dashed))
    text = dashed.read_text(encoding="utf-8")
    groups = re.findall(r'<g\b[^>]*stroke-dasharray="([^"]+)"[^>]*stroke-width="([^"]+)"',
                        text)
    assert len(groups) == 1, "one dashed pen: the hidden pieces'"
    dashes, width = groups[0]
    # SVG's dashes are lengths: the pen's pattern (in pen widths) times its width,
    # so they look on the page as on the screen
    numbers = [float(x) / float(width) for x in re.split(r"[ ,]+", dashes.strip())]
    assert numbers == pytest.approx(HIDDEN_DASHES, rel=1e-5)
    w.controls.hidden_lines_actions["removed"].trigger()
    removed = tmp_path / "removed.svg"
    export_picture(w.paper, str(removed))
    assert "stroke-dasharray" not in removed.read_text(encoding="utf-8")


# -- the command line and the JSON -----------------------------------------------------
def test_cli_json_with_hidden_lines_dashed(tmp_path):
    out = tmp_path / "cube.json"
    assert cli.main(["--rotate", "6", "--hidden-lines", "dashed",
                     "--export-json", str(out)]) == 0
    doc = json.loads(out.read_text(encoding="utf-8"))
    c = Controller()
    c.rotate(+1, 6)
    vl = dc.visible_lines(list(c.picture.models), c.state.view)
    for key, d in (("segments", vl.visible), ("hidden", vl.hidden)):
        got = doc[key]
        assert len(got) == len(d.segments)
        for entry, s, e, k, p in zip(got, d.segments.tolist(), d.segment_edges.tolist(),
                                     d.segment_sources.tolist(), d.segment_params.tolist(),
                                     strict=True):
            assert (entry["mm"], entry["edge"], entry["model"], entry["params"]) == (s, e, k, p)
    assert len(doc["dots"]) == len(vl.visible.dots)


def test_cli_json_removed_holds_the_hidden_pieces_too_and_shown_has_none(tmp_path):
    removed, shown = tmp_path / "r.json", tmp_path / "s.json"
    assert cli.main(["--hidden-lines", "removed", "--export-json", str(removed)]) == 0
    assert cli.main(["--export-json", str(shown)]) == 0
    r = json.loads(removed.read_text(encoding="utf-8"))
    s = json.loads(shown.read_text(encoding="utf-8"))
    # the book's cube straight on: the front face seen, the rest behind it
    assert len(r["segments"]) == 4 and len(r["hidden"]) == 8
    assert "hidden" not in s and len(s["segments"]) == 12 and "params" not in s["segments"][0]


def test_cli_refuses_a_bad_hidden_lines_value(capsys):
    assert cli.main(["--hidden-lines", "dotted", "--export-json", "-"]) == 2
    err = capsys.readouterr().err
    assert "--hidden-lines" in err and "dotted" in err


@pytest.mark.slow
def test_cli_snapshot_with_hidden_lines(tmp_path):
    out = tmp_path / "nonconvex.png"
    assert cli.main([NONCONVEX, "--hidden-lines", "dashed", "--snapshot", str(out)]) == 0
    assert QImage(str(out)).width() > 0


@pytest.mark.slow
def test_cli_svg_snapshot_dashes_keep_their_length_beside_the_width(tmp_path):
    out = tmp_path / "cube.svg"
    assert cli.main(["--rotate", "6", "--hidden-lines", "dashed", "--snapshot", str(out)]) == 0
    text = out.read_text(encoding="utf-8")
    groups = re.findall(r'<g\b[^>]*stroke-dasharray="([^"]+)"[^>]*stroke-width="([^"]+)"',
                        text)
    assert len(groups) == 1
    dashes, width = groups[0]
    numbers = [float(x) / float(width) for x in re.split(r"[ ,]+", dashes.strip())]
    assert numbers == pytest.approx(HIDDEN_DASHES, rel=1e-4)


def test_a_bad_preference_falls_back_to_shown():
    path = prefs.settings().fileName()
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    Path(path).write_text("[General]\nhidden_lines=dotted\n", encoding="utf-8")
    start = prefs.read_start()
    assert start.reset == ("hidden_lines",) and start.choices.hidden_lines == "shown"
