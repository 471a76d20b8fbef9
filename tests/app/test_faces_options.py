"""Issue 13: Cull back faces and Feature edges only, in the controller, the window
(pytest-qt clicks, remembered toggles) and on the command line."""

import json

import numpy as np
import pytest

import durer_core as dc
from app import cli
from app.components.controller import NO_FACES, Changed, Controller, Picture, Refusal
from app.window import MainWindow

from .conftest import listen


def _tri_cube():
    c = dc.cube()
    tris = [t for a, b, cc, d in c.faces for t in ((a, b, cc), (a, cc, d))]
    return dc.Model(c.vertices, np.vstack([c.edges, [(f[0], f[2]) for f in c.faces]]),
                    tris, name="tri")


def test_cull_renders_a_copy_and_adopts_it():
    c = Controller()
    events = listen(c)
    assert c.set_option("cull", True)
    assert [type(e) for e in events][-2:] == [Picture, Changed]
    assert c.options["cull"] and c.choices.cull
    assert c.drawing.segment_edges.tolist() == [0, 1, 2, 3]
    assert c.set_option("cull", False)
    assert len(c.drawing.segment_edges) == 12


def test_features_number_segments_as_the_shown_models_edges():
    c = Controller(_tri_cube())
    c.rotate(+1, 3)
    full = c.drawing.segment_edges.tolist()
    assert c.set_option("features", True)
    assert c.drawing.segment_edges.tolist() == [e for e in full if e < 12]
    assert len(c.shown.edges) == 18            # Save still writes the whole model
    c.set_option("cull", True)
    assert set(c.drawing.segment_edges.tolist()) <= set(range(12))
    # a 100 degree angle also hides the cube's own folds (90 degrees)
    assert c.set_feature_angle(100) and c.feature_angle == 100
    assert c.drawing.segment_edges.tolist() == []


def test_a_bad_feature_angle_is_refused_and_changes_nothing():
    c = Controller()
    events = listen(c)
    assert not c.set_feature_angle(181)
    assert isinstance(events[-1], Refusal) and "181" in events[-1].status
    assert c.feature_angle == 1.0


def test_culling_a_model_without_faces_says_so_once():
    c = dc.cube()
    ctl = Controller(dc.Model(c.vertices, c.edges, name="bare"))
    events = listen(ctl)
    before = ctl.drawing
    assert ctl.set_option("cull", True)
    said = [e.message for e in events if isinstance(e, Picture)]
    assert said == [NO_FACES]
    np.testing.assert_array_equal(ctl.drawing.segments, before.segments)
    ctl.rotate()
    assert [e.message for e in events if isinstance(e, Picture)] == [NO_FACES, ""]


@pytest.mark.slow
def test_the_menu_toggles_click_and_are_remembered(qtbot):
    w = MainWindow(persist=True)
    qtbot.addWidget(w)
    w.controls.cull_action.trigger()
    assert w.controller.options["cull"] and w.controls.cull_action.isChecked()
    assert w.controller.drawing.segment_edges.tolist() == [0, 1, 2, 3]
    w.controls.features_action.trigger()
    assert w.controller.options["features"]
    w.controller.set_feature_angle(5)
    w.close()
    again = MainWindow(persist=True)
    qtbot.addWidget(again)
    assert again.controls.cull_action.isChecked()
    assert again.controls.features_action.isChecked()
    assert again.controller.feature_angle == 5.0
    assert again.controller.drawing.segment_edges.tolist() == [0, 1, 2, 3]
    # a window that does not persist (--snapshot's) starts plain
    plain = MainWindow(persist=False)
    qtbot.addWidget(plain)
    assert not plain.controls.cull_action.isChecked()
    assert len(plain.controller.drawing.segment_edges) == 12


@pytest.mark.slow
def test_the_status_bar_says_culling_changes_nothing(qtbot):
    c = dc.cube()
    w = MainWindow.from_model(dc.Model(c.vertices, c.edges, name="bare"))
    qtbot.addWidget(w)
    w.controls.cull_action.trigger()
    assert w.statusBar().currentMessage() == NO_FACES


def test_cli_options_with_export_json(tmp_path, capsys):
    out = tmp_path / "d.json"
    assert cli.main(["--cull-back-faces", "--export-json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert [s["edge"] for s in doc["segments"]] == [0, 1, 2, 3]
    assert [d["vertex"] for d in doc["dots"]] == [0, 1, 2, 3]
    model = tmp_path / "tri.obj"
    m = _tri_cube()
    model.write_text("".join(f"v {x!r} {y!r} {z!r}\n" for x, y, z in m.vertices.tolist())
                     + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in
                               (f.tolist() for f in m.faces)))
    assert cli.main([str(model), "--export-json", str(out)]) == 0
    n_all = len(json.loads(out.read_text())["segments"])
    assert cli.main([str(model), "--feature-edges", "--export-json", str(out)]) == 0
    assert len(json.loads(out.read_text())["segments"]) < n_all
    assert cli.main([str(model), "--feature-angle", "100", "--export-json", str(out)]) == 0
    assert json.loads(out.read_text())["segments"] == []
    capsys.readouterr()
    assert cli.main(["--feature-angle", "181", "--export-json", str(out)]) == 2
    assert "at most 180" in capsys.readouterr().err


def test_cli_culling_without_faces_is_one_line_on_stderr(tmp_path, capsys):
    bare = tmp_path / "bare.obj"
    bare.write_text("v 0 0 3\nv 1 0 3\nl 1 2\n")
    assert cli.main([str(bare), "--cull-back-faces", "--export-json", "-"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"durer: note: bare: {NO_FACES}"]
