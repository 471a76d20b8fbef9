"""Several models in one scene (Exercise 3.1(a)): Add, Remove, Reload, Save, placement,
rotation about the scene's centre, per-model drawings kept, tooltips, the command line."""

import json

import numpy as np
import pytest
from PySide6.QtCore import QPointF

import durer_core as dc
from app import cli
from app.components.controller import Controller, Note, Picture, Refusal

from .conftest import MODELS, centred_cube, listen, write_tagged

LUTE, FRONT = str(MODELS / "lute.durer"), str(MODELS / "candlestick-front.durer")




def composite_of(models, **kw):
    return dc.composite([dc.render(m, **kw) for m in models])


def same(d1, d2) -> bool:
    return all(np.array_equal(getattr(d1, a), getattr(d2, a))
               for a in ("dots", "dot_vertices", "dot_sources", "segments", "segment_edges",
                         "segment_sources", "segment_clipped", "dot_depths",
                         "segment_depths"))


def test_add_composites_the_models_in_file_coordinates():
    c = Controller(dc.load_model(LUTE), LUTE)
    events = listen(c)
    assert c.add(FRONT)
    assert isinstance(events[-1], Picture)
    lute, front = dc.load_model(LUTE), dc.load_model(FRONT)
    assert c.models == ["lute", "candlestick"]
    assert same(c.drawing, composite_of([lute, front]))
    assert c.state.name == "lute + candlestick"
    assert c.origin() == "lute.durer + candlestick-front.durer"
    # the candlestick stands in front of the lute: its nearest point is nearer
    d = c.drawing
    assert d.segment_depths[d.segment_sources == 1].min() < d.segment_depths[
        d.segment_sources == 0].min()


def test_added_models_get_the_first_ones_offset(tmp_path):
    v, e = centred_cube()
    first = write_tagged(tmp_path / "a.durer", v, e, name="a")
    second = write_tagged(tmp_path / "b.durer", [(x + 3, y, z) for x, y, z in v], e, name="b")
    c = Controller(dc.load_model(first), first)
    offset = c.state.offset.copy()
    assert c.state.placed_by == "auto" and np.any(offset)
    assert c.add(second)
    assert np.array_equal(c.state.offset, offset)
    shown = c.picture.models
    # the two keep their files' relative position: 3 apart in x
    assert np.array_equal(shown[1].vertices - shown[0].vertices,
                          np.tile([3.0, 0.0, 0.0], (8, 1)))
    # with Keep file coordinates nobody moves
    c.set_keep_file_coordinates(True)
    assert np.array_equal(c.picture.models[1].vertices, dc.load_model(second).vertices)


def test_rotation_turns_the_whole_scene_about_its_common_centre():
    c = Controller(dc.load_model(LUTE), LUTE)
    c.add(FRONT)
    c.rotate(+1, 3)
    lute, front = dc.load_model(LUTE), dc.load_model(FRONT)
    centre = dc.scene_center([lute, front])
    r = dc.Rotation()
    r.step("xy", 0.05, 3)
    want = [r.apply(m, centre) for m in (lute, front)]
    for got, w in zip(c.picture.models, want, strict=True):
        assert np.array_equal(got.vertices, w.vertices)
    assert same(c.drawing, composite_of(want))


def test_a_model_that_did_not_change_is_not_rendered_again(monkeypatch):
    c = Controller(dc.load_model(LUTE), LUTE)
    first = c.caches.drawn[0][2]
    calls = []
    real = dc.render
    monkeypatch.setattr(dc, "render", lambda m, *a, **k: calls.append(m.name) or real(m, *a, **k))
    c.add(FRONT)
    assert calls == ["candlestick"]                 # the lute's drawing was kept
    assert c.caches.drawn[0][2] is first
    calls.clear()
    c.rotate()                                      # a turn changes both
    assert sorted(calls) == ["candlestick", "lute"]


def test_remove_takes_one_out_and_keeps_the_others_where_they_are():
    c = Controller(dc.load_model(LUTE), LUTE)
    c.add(FRONT)
    assert c.remove(0)
    assert c.models == ["candlestick"] and c.state.path == FRONT
    assert same(c.drawing, dc.render(dc.load_model(FRONT)))
    events = listen(c)
    assert not c.remove(0)                          # the last one stays
    assert isinstance(events[-1], Note) and "only model" in events[-1].text
    with pytest.raises(IndexError):
        c.remove(3)


def test_reload_reads_every_file_or_changes_nothing(tmp_path):
    v = [(-0.2, -0.2, 2.0), (0.3, -0.2, 2.0), (0.3, 0.3, 2.5)]
    a = write_tagged(tmp_path / "a.durer", v, [(0, 1), (1, 2)], name="a")
    b = write_tagged(tmp_path / "b.durer", v, [(0, 2)], name="b")
    c = Controller(dc.load_model(a), a)
    c.add(b)
    write_tagged(tmp_path / "b.durer", v, [(0, 2), (0, 1)], name="b")
    assert c.reload()
    assert len(c.picture.models[1].edges) == 2
    before = c.drawing
    (tmp_path / "a.durer").write_text("nonsense\n")
    events = listen(c)
    assert not c.reload()
    assert isinstance(events[-1], Refusal) and "a.durer" in events[-1].text
    assert c.drawing is before and c.models == ["a", "b"]


def test_save_writes_the_scene_as_one_tagged_file(tmp_path):
    c = Controller(dc.load_model(LUTE), LUTE)
    c.add(FRONT)
    c.rotate()
    out = tmp_path / "scene.durer"
    assert c.save(str(out))
    back = dc.load_model(str(out))
    assert back.name == "lute + candlestick"
    shown = c.picture.models
    assert np.abs(back.vertices - np.concatenate([m.vertices for m in shown])).max() <= 1e-12
    assert len(back.edges) == sum(len(m.edges) for m in shown)


def test_frame_centres_the_whole_scene():
    c = Controller(dc.load_model(LUTE), LUTE)
    c.add(FRONT)
    assert c.frame()
    whole = dc.concatenate([dc.load_model(LUTE), dc.load_model(FRONT)])
    assert np.array_equal(c.state.offset, dc.frame_offset(whole, dc.View()))


def test_cull_says_no_faces_only_when_no_model_has_them(tmp_path):
    v = [(-0.2, -0.2, 2.0), (0.3, -0.2, 2.0), (0.3, 0.3, 2.5)]
    wire = write_tagged(tmp_path / "w.durer", v, [(0, 1), (1, 2)], name="w")
    c = Controller(dc.load_model(wire), wire)
    c.add(LUTE)
    events = listen(c)
    assert c.set_option("cull", True)
    pictures = [e for e in events if isinstance(e, Picture)]
    assert pictures and pictures[-1].message == ""


# -- the window ------------------------------------------------------------------------
@pytest.mark.slow
def test_add_and_remove_through_the_menus(window, monkeypatch):
    window.open_model(LUTE)
    monkeypatch.setattr("app.dialogs.QFileDialog.getOpenFileName",
                        lambda parent, title, start, filters: (FRONT, "Models"))
    window.controls.add_action.trigger()
    assert window.controller.models == ["lute", "candlestick"]
    assert window.windowTitle().startswith("lute + candlestick")
    entries = [a for a in window.controls.remove_menu.actions()]
    assert [a.text() for a in entries] == ["&1  lute", "&2  candlestick"]
    assert all(a.isEnabled() for a in entries)
    entries[0].trigger()
    assert window.controller.models == ["candlestick"]
    assert not window.controls.remove_menu.isEnabled()


def test_a_bad_added_file_changes_nothing(window, boxes, tmp_path):
    bad = tmp_path / "bad.durer"
    bad.write_text("nonsense\n")
    before = window.current_drawing()
    assert not window.add_model(str(bad))
    assert boxes and boxes[-1][0] == "Cannot add model" and "bad.durer" in boxes[-1][1]
    assert window.current_drawing() is before and window.controller.models == ["cube"]


@pytest.mark.slow
def test_tooltips_name_the_model_and_give_the_depth(window):
    cube = dc.cube()
    small = dc.Model(cube.vertices * [0.3, 0.3, 1.0] + [0.3, 0.0, 3.0], cube.edges,
                     name="small")
    window.controller.add_model(small)
    d = window.current_drawing()
    for source, name in ((0, "cube"), (1, "small")):
        k = int(np.flatnonzero(d.dot_sources == source)[0])
        text = window.paper.item_tooltip_at(QPointF(*d.dots[k]))
        v = int(d.dot_vertices[k])
        model = (cube, small)[source]
        assert text.startswith(f"{name}: vertex {v}  ")
        assert text.endswith(f", {np.linalg.norm(model.vertices[v]):.2f} from the eye")
    assert window.controller.remove(1)
    k = 3
    text = window.paper.item_tooltip_at(QPointF(*window.current_drawing().dots[k]))
    assert text == "vertex 3  (0.5, -0.5, 2.5) \u2192 (30.00, 30.00) mm, 2.60 from the eye"


def test_the_halo_toggle_reaches_the_canvas_and_is_remembered(window):
    assert not window.paper.layer.halo
    window.controls.halo_action.trigger()
    assert window.controller.options["halo"] and window.paper.layer.halo
    window.controls.halo_action.trigger()
    assert not window.paper.layer.halo


# -- the command line ----------------------------------------------------------------------
@pytest.mark.slow
def test_cli_add_composites_and_the_json_names_the_models(tmp_path):
    out = tmp_path / "d.json"
    assert cli.main([LUTE, "--add", FRONT, "--export-json", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["models"] == ["lute", "candlestick"]
    want = composite_of([dc.load_model(LUTE), dc.load_model(FRONT)])
    assert [d["model"] for d in doc["dots"]] == want.dot_sources.tolist()
    assert [s["depths"] for s in doc["segments"]] == want.segment_depths.tolist()
    assert [s["mm"] for s in doc["segments"]] == want.segments.tolist()


def test_cli_add_of_a_missing_or_bad_file_is_exit_2(tmp_path, capsys):
    assert cli.main([LUTE, "--add", str(tmp_path / "nope.durer"), "--export-json", "-"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "nope.durer" in err[0]
    bad = tmp_path / "bad.obj"
    bad.write_text("v 1 2\n")
    assert cli.main(["--add", str(bad), "--export-json", "-"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "bad.obj" in err[0] and "bad.obj:1:" in err[0]


@pytest.mark.slow
def test_cli_halo_snapshot_differs_from_the_plain_one_only_near_the_lines(tmp_path):
    from PySide6.QtGui import QImage
    halo, plain = tmp_path / "h.png", tmp_path / "p.png"
    assert cli.main([LUTE, "--add", FRONT, "--halo", "--style", "light",
                     "--snapshot", str(halo)]) == 0
    assert cli.main([LUTE, "--add", FRONT, "--style", "light", "--snapshot", str(plain)]) == 0

    def pixels(path):
        img = QImage(str(path)).convertToFormat(QImage.Format.Format_RGB32)
        return np.frombuffer(img.constBits(), np.uint8).reshape(
            img.height(), img.width(), 4)[:, :, :3].astype(int)
    a, b = pixels(halo), pixels(plain)
    changed = np.abs(a - b).max(axis=2) > 8
    # the halos cut lines and clear the graph paper beside them: many pixels of the
    # paper, none of the menus and the toolbar (the status bar's timings may differ)
    assert changed[60:-30].sum() > 2000
    assert not changed[:60].any()


def test_models_joining_or_leaving_a_turned_scene_do_not_move_the_others():
    c = Controller(dc.load_model(LUTE), LUTE)
    c.add(FRONT)
    c.rotate(+1, 10)
    lute_before = c.picture.models[0].vertices.copy()
    assert c.remove(1)
    assert np.array_equal(c.picture.models[0].vertices, lute_before)
    assert c.add(FRONT)
    assert np.array_equal(c.picture.models[0].vertices, lute_before)
    c.rotate(+1)                        # and it goes on turning about that same point
    r = dc.Rotation()
    r.step("xy", 0.05, 11)
    centre = dc.scene_center([dc.load_model(LUTE), dc.load_model(FRONT)])
    np.testing.assert_allclose(c.picture.models[0].vertices,
                               r.apply(dc.load_model(LUTE), centre).vertices, atol=1e-12)
    c.reset()
    assert np.array_equal(c.picture.models[0].vertices, dc.load_model(LUTE).vertices)


def test_reload_of_unchanged_files_renders_nothing_again(monkeypatch):
    c = Controller(dc.load_model(LUTE), LUTE)
    c.add(FRONT)
    calls = []
    real = dc.render
    monkeypatch.setattr(dc, "render", lambda m, *a, **k: calls.append(m.name) or real(m, *a, **k))
    assert c.reload()
    assert calls == []


def test_cli_rotate_names_the_model_that_cannot_turn_so_far(tmp_path, capsys):
    far = write_tagged(tmp_path / "far.durer", [(0, 0, 9e299), (0, 9e299, 9e299)], [(0, 1)],
                       name="far")
    assert cli.main([str(MODELS / "cube.durer"), "--add", far, "--rotate", "20", "--plane", "yz",
                     "--export-json", "-"]) == 2
    err = capsys.readouterr().err.strip()
    assert "far.durer" in err and "cannot rotate it that far" in err


def test_save_suggests_the_scenes_names_joined(tmp_path):
    from app import dialogs
    c = Controller(dc.load_model(LUTE), LUTE)
    c.add(FRONT)
    assert dialogs.suggested_stem(c.state, str(tmp_path), ".durer") == "lute+candlestick"
    c.rotate()
    assert dialogs.suggested_stem(c.state, str(tmp_path), ".durer") == \
        "lute+candlestick-rotated"


def test_the_halo_plan_is_made_with_the_render_not_in_the_paint(monkeypatch):
    c = Controller(dc.load_model(LUTE), LUTE)
    assert c.picture.halo is None
    calls = []
    real = dc.render
    monkeypatch.setattr(dc, "render", lambda m, *a, **k: calls.append(1) or real(m, *a, **k))
    assert c.set_option("halo", True)
    assert calls == []                          # the kept drawing, only the plan is new
    plan = c.picture.halo
    assert isinstance(plan, dc.Halo) and plan.drawing is c.drawing
    assert np.array_equal(plan.order, dc.Halo(c.drawing).order)
    c.rotate()
    assert c.picture.halo.drawing is c.drawing and c.picture.halo is not plan
    assert c.set_option("halo", False) and c.picture.halo is None
