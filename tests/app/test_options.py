"""The table of display options (app/components/options.py): the rows, the Choices made from
them, and every option set, saved, and read back by a window that starts again."""

import dataclasses

import numpy as np
import pytest

import durer_core as dc
from app import actions, cli
from app import settings as prefs
from app.components import options as opts
from app.components.controller import Controller, Refusal
from app.components.viewstate import Pose
from app.window import MainWindow

from .conftest import listen, write_tagged


def test_the_rows_are_one_of_each():
    keys = [r.key for r in (*opts.OPTIONS, *opts.SETTINGS)]
    assert len(set(keys)) == len(keys)
    assert [f.name for f in dataclasses.fields(opts.Choices)] == keys
    prefs_keys = [r.pref_key for r in (*opts.OPTIONS, *opts.SETTINGS) if r.pref_key]
    assert len(set(prefs_keys)) == len(prefs_keys)
    flags = [r.flag for r in (*opts.OPTIONS, *opts.SETTINGS) if r.flag and r.flag != "--hide"]
    assert len(set(flags)) == len(flags)
    for row in opts.OPTIONS:
        assert row.check(row.default) == row.default
        assert row.section in opts.SECTIONS or row.section is None     # None: no menu
        assert row.parse(row.write(row.default)) == row.default
    for s in opts.SETTINGS:
        assert s.check(s.default) == s.default
    assert opts.Choices().squares_n == opts.DEFAULT_SQUARES


def test_choices_has_a_field_of_the_rows_type_and_default_for_each_row():
    # Choices is written out for the type checker: it must say what the tables say
    rows = [(r.key, type(r.default).__name__, r.default) for r in (*opts.OPTIONS, *opts.SETTINGS)]
    got = [(f.name, f.type, f.default) for f in dataclasses.fields(opts.Choices)]
    assert got == rows
    assert dataclasses.fields(opts.Choices) and opts.Choices.__dataclass_params__.frozen


def test_choices_are_one_frozen_value_changed_with_replace():
    c = opts.Choices()
    with pytest.raises(dataclasses.FrozenInstanceError):
        c.halo = True
    d = dataclasses.replace(c, halo=True, precision="exact")
    assert (c.halo, d.halo, d.precision, d.dots) == (False, True, "exact", True)
    assert opts.choices_of({"cull": True}).cull
    with pytest.raises(ValueError, match="precision"):
        opts.choices_of({"precision": "float16"})
    with pytest.raises(ValueError, match="no option"):
        opts.choices_of({"haloes": True})


#: A value other than the default, for each row of the table that is saved.
OTHER = {"dots": False, "segments": False, "cull": True, "features": True, "halo": True,
         "squares": True, "fast_look": False, "style": "light", "precision": "float32", "room": True,
         "strategy": "edge", "feature_angle": 12.5, "squares_n": 40,
         "hidden_lines": "dashed", "error": True}


def test_every_saved_row_has_another_value_here():
    saved = {r.key for r in (*opts.OPTIONS, *opts.SETTINGS) if r.pref_key}
    assert saved == set(OTHER)


def _set(window, key, value):
    if key in opts.BY_KEY and opts.BY_KEY[key].section is None:
        assert window.controller.set_option(key, value)     # no menu entry (yet)
    elif key in opts.BY_KEY:
        row = opts.BY_KEY[key]
        # the menu's own action, as a user would click it
        if row.is_choice:
            window.controls.choice_actions[key][value].trigger()
        else:
            window.controls.option_actions[key].trigger()
    else:
        assert getattr(window.controller, f"set_{key}")(value)


@pytest.mark.slow
@pytest.mark.parametrize("key", sorted(OTHER))
def test_every_option_is_set_saved_and_read_back_after_a_restart(qtbot, key):
    w = MainWindow()
    qtbot.addWidget(w)
    value = OTHER[key]
    assert getattr(w.controller.choices, key) != value
    _set(w, key, value)
    assert getattr(w.controller.choices, key) == value
    w.close()
    again = MainWindow()                       # a new start reads the file
    qtbot.addWidget(again)
    assert getattr(again.controller.choices, key) == value
    others = dataclasses.replace(again.controller.choices, **{key: getattr(opts.Choices(), key)})
    assert others == opts.Choices()            # and nothing else changed
    if key in opts.BY_KEY and not opts.BY_KEY[key].is_choice:
        assert again.controls.option_actions[key].isChecked() == value
    if key == "room":
        assert not again.room_view.isHidden()


@pytest.mark.slow
def test_the_graph_paper_method_is_restored_with_its_squares(qtbot):
    """show_squares was saved and never read: the method came back off."""
    w = MainWindow()
    qtbot.addWidget(w)
    w.controls.squares_action.trigger()
    w.controller.set_squares_n(30)
    w.close()
    again = MainWindow()
    qtbot.addWidget(again)
    assert again.controller.options["squares"] and again.controller.picture.squares.n == 30


@pytest.mark.slow
def test_flags_win_for_the_run_and_are_not_saved(qtbot, tmp_path):
    prefs.write_choice("style", "book")
    prefs.set_rotate_settings("xz", 0.2)
    w = cli.open_window(cli.parse_args(["--halo", "--style", "light", "--plane", "yz",
                                        "--squares", "20"]))
    qtbot.addWidget(w)
    c = w.controller
    assert (c.choices.halo, c.choices.style, c.plane, c.step) == (True, "light", "yz", 0.2)
    assert c.choices.squares and c.picture.squares.n == 20
    w.controls.dots_action.trigger()            # the user's own change is saved
    w.close()
    again = MainWindow()
    qtbot.addWidget(again)
    c = again.controller
    assert (c.choices.halo, c.choices.style, c.plane, c.choices.squares) == \
        (False, "book", "xz", False)
    assert c.choices.dots is False


def test_help_says_flags_are_not_saved(capsys):
    assert cli.main(["--help"]) == 0
    out = " ".join(capsys.readouterr().out.split())
    assert "win over your saved preferences for this run and are not saved" in out


def test_the_keyboard_table_takes_the_options_keys_from_their_rows(monkeypatch):
    assert ("Ctrl+Shift+O", "Add model…", "H / G", "Haloed lines / Graph-paper method") \
        in actions.KEYBOARD
    assert all(cell for row in actions.KEYBOARD for cell in row)     # no empty cell
    assert ("Ctrl+1", "True scale", "D / S", "Show dots / Show segments") in actions.KEYBOARD
    row = opts.Option("fast", "&Fast look while moving", "tip", False, False, "F")
    monkeypatch.setattr(opts, "OPTIONS", (*opts.OPTIONS, row))
    monkeypatch.setitem(opts.BY_KEY, "fast", row)
    assert actions._keyboard()[-1] == ("", "", "F", "Fast look while moving")


# -- choices apart from caches ----------------------------------------------------------
def test_open_and_add_keep_every_choice(tmp_path):
    path = write_tagged(tmp_path / "tri.durer", [(0, 0, 2), (1, 0, 2), (0, 1, 2)],
                        [(0, 1), (1, 2)])
    c = Controller()
    for key, value in OTHER.items():
        if key in opts.BY_KEY:
            c.set_option(key, value)
        else:
            getattr(c, f"set_{key}")(value)
    chosen = c.choices
    assert c.open(path) and c.choices == chosen
    assert c.add(path) and c.choices == chosen


def test_the_caches_hold_only_what_the_scene_uses(tmp_path):
    path = write_tagged(tmp_path / "tri.durer", [(0, 0, 2), (1, 0, 2), (0, 1, 2)],
                        [(0, 1), (1, 2)])
    c = Controller()
    c.set_option("features", True)
    c.add(path)
    assert len(c.caches.drawn) == 2 and len(c.caches.features) == 2
    cube = c.state.loaded
    c.remove(0)
    assert [m for _, m, _ in c.caches.drawn] == [c.state.loaded]
    assert all(hit[0] is not cube for hit in c.caches.features)
    c.set_option("halo", True)
    assert c.caches.halo[0] is c.drawing and c.picture.halo is c.caches.halo[1]
    c.set_option("halo", False)
    assert c.caches.halo == () and c.picture.halo is None


def test_a_refused_render_leaves_the_caches_as_they_were():
    c = Controller(dc.Model([(0, 0, 2), (1e39, 0, 1e39)], [(0, 1)], name="huge"))
    caches = c.caches
    assert not c.set_precision("float32")
    assert c.caches is caches


def test_the_pose_is_a_frozen_value_stepped_as_the_cores_rotation():
    p = Pose()
    q = p.step("yz", 0.05, 7)
    assert p.is_identity() and not q.is_identity()
    with pytest.raises(ValueError):
        q.matrix[0, 0] = 2.0                    # read-only
    r = dc.Rotation()
    for _ in range(7):
        r.step("yz", 0.05)
    assert np.array_equal(q.matrix, r.matrix)
    assert q.total("yz") == r.total("yz") and q.describe() == r.describe()
    c = Controller()
    before = c.state
    c.rotate(+1)
    assert before.rotation.is_identity()         # the old state is not touched


def test_a_copy_of_the_state_shares_its_values_and_changes_none():
    s = Controller().state
    t = s.copy()
    t.move(0, 0.5)
    t.rotation = t.rotation.step("xy", 0.1)
    assert not s.moved.any() and s.rotation.is_identity()
    with pytest.raises(ValueError):
        s.offset[0] = 1.0


# -- the command line through the controller ----------------------------------------------
def test_the_command_line_reads_each_file_once_and_renders_once(tmp_path, monkeypatch):
    path = write_tagged(tmp_path / "tri.durer", [(0, 0, 2), (1, 0, 2), (0, 1, 2)],
                        [(0, 1), (1, 2)])
    reads, renders = [], []
    load, render = dc.load_model_with_notes, dc.render
    monkeypatch.setattr(dc, "load_model_with_notes",
                        lambda p, *a: reads.append(p) or load(p, *a))
    c = cli.build_controller(cli.parse_args([path, "--add", path, "--rotate", "3",
                                             "--cull-back-faces", "--halo"]))
    monkeypatch.setattr(dc, "render", lambda m, *a, **k: renders.append(m) or render(m, *a, **k))
    assert len(reads) == 2 and c.choices.cull and c.choices.halo
    assert c.state.rotation.total("xy") == pytest.approx(0.15)
    assert renders == []                        # drawn already, once


def test_the_batch_is_one_render_and_a_refusal_undoes_all_of_it():
    c = Controller()
    events = listen(c)
    before = (c.state, c.choices, c.picture)
    with c.batch():
        c.set_option("cull", True)
        c.set_plane("yz")
        c.rotate(+1, 2)
        assert c.picture is before[2]            # nothing drawn yet
    assert c.choices.cull and c.state.rotation.total("yz") == pytest.approx(0.1)
    assert sum(1 for e in events if type(e).__name__ == "Picture") == 1
    big = Controller(dc.Model([(-1e300, -1e300, 1.0), (1e300, 1e300, 2.0)], [(0, 1)]))
    events = listen(big)
    before = (big.state, big.choices, big.picture)
    with big.batch():
        big.set_option("cull", True)
        big.rotate(+1, 16)
    assert (big.state, big.choices, big.picture) == before
    assert isinstance(events[-1], Refusal) and events[-1].pose


def test_the_command_line_leaves_no_listener_on_the_windows_controller(qtbot):
    c = cli.build_controller(cli.parse_args(["--halo"]))
    assert c._listeners == []
