"""Issue 21: every preference is checked when read; a bad one gets its default, the
status bar says once which were reset, and the next start finds the file repaired."""

import os

import pytest

from app import cli
from app import settings as prefs
from app.window import MainWindow

BAD = {"show_dots": "maybe", "show_squares": "sometimes", "plane": "up", "step": "100",
       "geometry": "hello", "squares_n": "0", "precision": "float16", "style": "fancy",
       "feature_angle": "flat", "show_room": "2", "strategy": "diagonal",
       "recent": "relative/file.durer", "keep_file_coordinates": "perhaps"}


def write_ini(values: dict) -> str:
    """The INI file as a user's editor would leave it (not through QSettings)."""
    path = prefs.settings().fileName()
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w", encoding="utf-8") as f:
        f.write("[General]\n" + "".join(f"{k}={v}\n" for k, v in values.items()))
    return path


@pytest.mark.parametrize("key", sorted(BAD))
def test_one_bad_preference_falls_back_to_its_default(key):
    write_ini({key: BAD[key]})
    start = prefs.read_start()
    if key != "geometry":                        # the window checks its own
        assert start.reset == (key,)
    assert start.choices == prefs.read_start().choices
    assert (start.plane, start.step, start.keep_file_coordinates) == ("xy", 0.05, False)
    assert prefs.recent_files() == []


@pytest.mark.slow
def test_geometry_hello_does_not_stop_a_start_and_every_bad_one_is_reset_once(qtbot):
    path = write_ini(BAD | {"show_halo": "true"})        # and a good one stays
    w = MainWindow()
    qtbot.addWidget(w)
    message = w.statusBar().currentMessage()
    assert message.startswith("Preferences that could not be read were reset to their "
                              "defaults: ")
    assert sorted(message.split(": ", 1)[1].split(", ")) == sorted(BAD)
    c = w.controller
    assert c.options["dots"] and not c.options["squares"] and c.choices.halo
    assert (c.plane, c.step, c.choices.precision, c.style) == ("xy", 0.05, "float64", "auto")
    assert not w.room_panel.shown()
    w.close()
    prefs.settings().sync()
    with open(path, encoding="utf-8") as f:
        text = f.read()
    for key, value in BAD.items():
        assert f"{key}={value}\n" not in text         # repaired
    again = MainWindow()
    qtbot.addWidget(again)
    assert "could not be read" not in again.statusBar().currentMessage()
    assert again.controller.choices.halo


@pytest.mark.slow
def test_the_command_line_window_says_so_too(qtbot):
    write_ini({"step": "-1", "plane": "up"})
    w = cli.open_window(cli.parse_args([]))
    qtbot.addWidget(w)
    assert w.statusBar().currentMessage().endswith("defaults: plane, step")
    assert (w.controller.plane, w.controller.step) == ("xy", 0.05)


def test_an_absurd_recent_files_list_is_reset(qtbot, tmp_path):
    files = [str(tmp_path / f"m{i}.durer") for i in range(prefs.MAX_RECENT + 5)]
    write_ini({"recent": ", ".join(files)})
    assert prefs.read_start().reset == ("recent",)
    assert prefs.recent_files() == []
    write_ini({"recent": ", ".join(files[:3])})
    assert prefs.read_start().reset == ()
    assert prefs.recent_files() == files[:3]


@pytest.mark.slow
def test_a_saved_precision_the_model_cannot_take_still_opens_the_window(qtbot, tmp_path,
                                                                         boxes):
    """float32 saved, then a model float32 cannot hold: the window opens in float64
    with the core's reason in a message box (not exit 2 before any window), and the
    file keeps the user's choices for the next model."""
    vast = tmp_path / "vast.obj"
    vast.write_text("v 0 0 1e39\nv 1e39 0 1e39\nv 0 1e39 1e39\nf 1 2 3\n")
    path = write_ini({"precision": "float32", "show_halo": "true"})
    w = cli.open_window(cli.parse_args([str(vast)]))
    qtbot.addWidget(w)
    c = w.controller
    assert c.state.path == str(vast)
    assert c.choices.precision == "float64" and not c.choices.halo
    assert [t for t, _ in boxes] == ["Cannot draw this"]
    assert "overflow float32" in boxes[0][1]
    w.close()
    with open(path, encoding="utf-8") as f:
        text = f.read()
    assert "precision=float32" in text and "show_halo=true" in text


@pytest.mark.slow
def test_saved_choices_are_drawn_by_the_window_with_its_progress(qtbot, tmp_path,
                                                                 monkeypatch):
    """A slow saved choice (exact precision) renders through the window's runner (a
    progress dialog with Cancel), not before any window with none; a flag still wins."""
    from app import worker
    titles = []

    def run(self, job, title="Working…"):
        titles.append(title)
        return job(None)
    monkeypatch.setattr(worker.QtRunner, "__call__", run)
    write_ini({"precision": "exact", "show_cull": "true"})
    w = cli.open_window(cli.parse_args(["--style", "light"]))
    qtbot.addWidget(w)
    c = w.controller
    assert (c.choices.precision, c.choices.cull, c.choices.style) == ("exact", True, "light")
    assert titles == ["Rendering in exact…"]
