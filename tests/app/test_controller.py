"""The controller without a window: every command, what it announces, and that a
refusal changes nothing.  (tests/app/conftest.py loads Qt for the other tests, so the
"no Qt" promise is checked in a fresh interpreter.)"""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import durer_core as dc
from app.components.controller import Changed, Controller, Note, Picture, Refusal, Rendering

from .conftest import MODELS, ROOT, centred_cube, listen, max_diff, write_tagged


@pytest.mark.slow
def test_the_controller_and_the_cli_load_no_qt():
    code = ("import sys, app.components.controller, app.components.viewstate, "
            "app.components.formats, app.cli; "
            "print(sorted(m for m in sys.modules if m.startswith('PySide6')))")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                       text=True, timeout=60)
    assert r.stdout.strip() == "[]", r.stderr


def test_it_starts_with_the_books_cube_unmoved():
    c = Controller()
    assert max_diff(c.drawing, dc.render(dc.cube())) == 0.0
    assert c.picture.sources == (None,) and not np.any(c.state.offset)
    assert c.state.name == "cube" and c.origin() == "built in"
    assert (c.plane, c.step, c.options) == ("xy", 0.05, {"dots": True, "segments": True,
                                                         "cull": False, "features": False,
                                                         "halo": False, "squares": False, "fast_look": True,
                                                         "style": "auto",
                                                         "precision": "float64",
                                                         "room": False,
                                                         "strategy": "vertex",
                         "hidden_lines": "shown", "error": False})


def test_open_places_an_origin_centred_model_and_announces_it(tmp_path):
    v, e = centred_cube()
    path = write_tagged(tmp_path / "c.durer", v, e, name="centred")
    c = Controller()
    events = listen(c)
    assert c.open(path)
    assert [type(x) for x in events] == [Rendering, Picture]
    p = events[-1]
    loaded = dc.load_model(path)
    assert p is c.picture and p.sources[0] == loaded
    assert np.array_equal(c.state.offset, dc.frame_offset(loaded, dc.View()))
    assert max_diff(p.drawing, dc.render(dc.frame_model(loaded, dc.View()))) == 0.0
    assert p.message.startswith("Opened c.durer: moved by (") and p.timeout_ms > 0
    assert c.origin() == "c.durer"


def test_a_file_that_cannot_be_read_is_refused_and_changes_nothing(tmp_path):
    bad = tmp_path / "bad.durer"
    bad.write_text("vertTable:\n0 0 zero 1\n", encoding="utf-8")
    c = Controller()
    c.rotate(+1)
    before, state = c.picture, c.state
    events = listen(c)
    assert not c.open(str(bad))
    assert not c.open(str(tmp_path / "missing.obj"))
    assert [type(x) for x in events] == [Refusal, Refusal]
    assert events[0].title == "Cannot open model" and f"{bad}:2:" in events[0].text
    assert "No such file" in events[1].text and not events[0].render_failed
    assert c.picture is before and c.state is state


def test_a_model_shown_from_memory_is_placed_as_if_opened(tmp_path):
    v, e = centred_cube()
    path = write_tagged(tmp_path / "c.durer", v, e, name="centred")
    from_file, from_memory = Controller(), Controller()
    from_file.open(path)
    assert from_memory.show_model(dc.load_model(path))
    assert max_diff(from_memory.drawing, from_file.drawing) == 0.0
    assert np.array_equal(from_memory.state.offset, from_file.state.offset)
    assert from_memory.origin() == "no file" and from_memory.state.path is None


def test_rotate_refused_past_the_coordinate_limit_keeps_the_pose():
    c = Controller(dc.Model([(-1e300, -1e300, 1.0), (1e300, 1e300, 2.0)], [(0, 1)]))
    before = c.picture
    events = listen(c)
    assert not c.rotate(+1, count=16)
    r = events[-1]
    assert isinstance(r, Refusal) and r.title is None and r.render_failed
    assert r.status.startswith("Cannot rotate further: ")
    assert c.picture is before and c.state.rotation.is_identity()


def test_rotate_minus_and_reset():
    c = Controller()
    c.set_plane("yz")
    c.set_step(0.1)
    assert c.rotate(-1, count=2)
    assert max_diff(c.drawing, dc.render(dc.cube().rotated("yz", -0.2))) <= 1e-12
    assert c.reset()
    assert max_diff(c.drawing, dc.render(dc.cube())) == 0.0


def test_a_refused_precision_keeps_the_old_one():
    c = Controller(dc.Model([(0, 0, 2), (1e39, 0, 1e39)], [(0, 1)], name="huge"))
    events = listen(c)
    assert not c.set_precision("float32")
    assert c.choices.precision == "float64"
    assert events[-1].title == "Cannot draw this" and "float32" in events[-1].text
    assert c.set_precision("exact") and c.choices.precision == "exact"
    with pytest.raises(ValueError):
        c.set_precision("float16")


def test_view_changes_keep_the_model_where_it_is():
    c = Controller()
    c.frame()
    offset = c.state.offset.copy()
    view = dc.View(-0.25, 0.25, -0.25, 0.25, far=3.0, scale=120.0)
    assert c.set_view(view)
    assert c.state.view == view and np.array_equal(c.state.offset, offset)
    assert max_diff(c.drawing, dc.render(dc.cube().translated(offset), view)) == 0.0


def test_frame_keeps_the_rotation_and_a_model_too_big_is_refused():
    c = Controller()
    c.rotate(+1)
    assert c.frame()
    offset = dc.frame_offset(dc.cube(), dc.View())
    assert np.array_equal(c.state.offset, offset) and c.state.placed_by == "frame"
    assert c.picture.message.startswith("Framed: moved by")
    huge = Controller(dc.Model([(-1e300, -1e300, -1e300), (1e300, 1e300, 1e300)], [(0, 1)]))
    assert huge.state.place_error            # opened in its file's coordinates
    events = listen(huge)
    assert not huge.frame()
    assert events[-1].title is None and events[-1].status.startswith("Cannot frame")


def test_keep_file_coordinates_places_again(tmp_path):
    v, e = centred_cube()
    path = write_tagged(tmp_path / "c.durer", v, e)
    c = Controller()
    c.open(path)
    events = listen(c)
    assert c.set_keep_file_coordinates(True)
    assert isinstance(events[0], Changed) and events[0].what == "keep_file_coordinates"
    assert not np.any(c.state.offset) and c.picture.message == "File coordinates"
    c.open(path)
    assert not np.any(c.state.offset)        # the next file stays put too


def test_reload_keeps_the_rotation_and_a_broken_edit_keeps_the_last_model(tmp_path):
    v = [(-0.2, -0.2, 2.0), (0.3, -0.2, 2.0), (0.3, 0.3, 2.5)]
    path = Path(write_tagged(tmp_path / "t.durer", v, [(0, 1), (1, 2)]))
    c = Controller()
    c.open(str(path))
    c.rotate(+1)
    path.write_text(path.read_text().replace("2 0.3 0.3 2.5", "2 0.35 0.3 2.5"))
    assert c.reload()
    assert c.state.loaded.vertices[2].tolist() == [0.35, 0.3, 2.5]
    assert c.state.rotation.total("xy") == pytest.approx(0.05)
    assert c.picture.message.startswith("Reloaded t.durer")
    before = c.picture
    path.write_text("vertTable:\n0 0 zero 1\n")
    events = listen(c)
    assert not c.reload()
    assert events[-1].title == "Cannot reload model" and c.picture is before


def test_reload_without_a_file_is_a_note():
    c = Controller()
    events = listen(c)
    assert not c.reload()
    assert events == [Note("The built-in cube has no file to reload", 5000)]


def test_save_writes_the_displayed_model_in_the_tagged_format_only(tmp_path):
    c = Controller()
    c.frame()
    c.rotate(+1, count=3)
    events = listen(c)
    assert not c.save(str(tmp_path / "m.obj"))
    assert "tagged format" in events[-1].text and not (tmp_path / "m.obj").exists()
    assert c.save(str(tmp_path / "m"))
    back = dc.load_model(str(tmp_path / "m.durer"))
    assert np.abs(back.vertices - c.shown.vertices).max() <= 1e-12
    assert isinstance(events[-1], Note) and events[-1].text.startswith("Saved ")


def test_settings_announce_a_change_once_and_refuse_nonsense():
    c = Controller()
    events = listen(c)
    c.set_plane("xz")
    c.set_plane("xz")
    c.set_step(0.2)
    c.set_option("dots", False)
    c.set_option("dots", False)
    assert events == [Changed("plane"), Changed("step"), Changed("options")]
    assert c.options == {"dots": False, "segments": True, "cull": False, "features": False,
                         "halo": False, "squares": False, "fast_look": True, "style": "auto",
                         "precision": "float64", "room": False, "strategy": "vertex",
                         "hidden_lines": "shown", "error": False}
    for bad in (lambda: c.set_plane("zz"), lambda: c.set_step(0.0),
                lambda: c.set_step(float("nan")), lambda: c.set_option("haloes", True)):
        with pytest.raises(ValueError):
            bad()
    assert len(events) == 3


# -- notes on what a file needed tolerated (issue 12) -----------------------------------
TOLERATED = ROOT / "tests" / "core" / "fixtures" / "tolerated"


def test_open_and_reload_carry_the_files_notes_in_the_picture(tmp_path):
    c = Controller()
    events = listen(c)
    path = tmp_path / "wire.obj"
    path.write_bytes((TOLERATED / "two-vertex-face.obj").read_bytes())
    assert c.open(str(path))
    picture = [e for e in events if isinstance(e, Picture)][-1]
    assert [str(n) for n in picture.notes] == [
        f"{path}:8: 'f' lists only 2 vertices, here and on 1 more line: each read as an "
        f"edge, as 'l' would be"]
    assert c.rotate(+1) and len(c.picture.notes) == 1          # still the same file
    path.write_text("v 0 0 1\nv 1 0 1\nl 1 2\n")
    assert c.reload() and c.picture.notes == ()
    path.write_bytes((TOLERATED / "two-vertex-face.obj").read_bytes())
    assert c.reload() and len(c.picture.notes) == 1
    assert c.open(str(MODELS / "cube.durer")) and c.picture.notes == ()


def test_slow_work_goes_through_the_runner_and_a_stop_changes_nothing(tmp_path):
    c = Controller()
    events = listen(c)
    jobs = []

    def recording(job, title):
        jobs.append(title)
        return job(None)
    c.runner = recording
    path = write_tagged(tmp_path / "m.durer", *centred_cube())
    assert c.open(path)
    assert jobs == ["Opening m.durer…"]            # a quick float64 render runs in place
    assert c.set_precision("exact")
    assert jobs[-1] == "Rendering in exact…"
    before = c.picture

    def stopping(job, title):
        raise dc.Cancelled("the user said stop")
    c.runner = stopping
    events.clear()
    assert not c.reload() and not c.rotate(+1)
    assert c.picture is before
    assert [e.text for e in events if isinstance(e, Note)] == [
        "Reload cancelled: nothing changed", "Drawing cancelled: nothing changed"]


def test_culling_and_feature_edges_stay_on_for_the_next_model(tmp_path):
    c = Controller()
    assert c.set_option("cull", True) and c.set_option("features", True)
    assert c.set_feature_angle(15)
    culled_cube = c.drawing
    assert len(culled_cube.segments) == 4                 # the front face only
    path = tmp_path / "cube.durer"
    dc.save_model(dc.cube(), str(path))
    assert c.open(str(path))
    assert c.options["cull"] and c.options["features"] and c.feature_angle == 15
    assert c.drawing.segment_edges.tolist() == culled_cube.segment_edges.tolist()
