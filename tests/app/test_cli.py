"""python main.py: exit codes, --export-json, --snapshot, and the headless default."""

import json
import os
import re
import struct
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPointF
from PySide6.QtGui import QColor, QImage

import durer_core as dc
from app import cli, style
from app.snapshot import snapshot
from app.window import MainWindow, last_resort_hook

from .conftest import MODELS, ROOT, centred_cube, write_tagged

MAIN = str(ROOT / "main.py")


def run_main(*args, cwd=None, env=None, timeout=60):
    e = dict(os.environ) if env is None else env
    return subprocess.run([sys.executable, MAIN, *args], cwd=cwd or ROOT, env=e,
                          capture_output=True, text=True, timeout=timeout)


def png_size(path) -> tuple[int, int]:
    data = Path(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def one_line_error(err: str) -> str:
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith("durer: ")
    return lines[0]


# -- --export-json ----------------------------------------------------------------------
def read_json(tmp_path, *args):
    out = tmp_path / "d.json"
    assert cli.main([*args, "--export-json", str(out)]) == 0
    return json.loads(out.read_text(encoding="utf-8"))


def check_json(doc, expected: dc.Drawing, view: dc.View | None = None):
    view = dc.View() if view is None else view
    assert doc["view"] == view.as_dict()
    assert [d["vertex"] for d in doc["dots"]] == expected.dot_vertices.tolist()
    assert [d["mm"] for d in doc["dots"]] == expected.dots.tolist()      # exactly
    assert [s["edge"] for s in doc["segments"]] == expected.segment_edges.tolist()
    assert [s["mm"] for s in doc["segments"]] == expected.segments.tolist()
    assert [s["clipped"] for s in doc["segments"]] == expected.segment_clipped.tolist()
    # the distances from the eye (Exercise 3.1), read back bit for bit
    assert [d["depth"] for d in doc["dots"]] == expected.dot_depths.tolist()
    assert [s["depths"] for s in doc["segments"]] == expected.segment_depths.tolist()
    assert [d["model"] for d in doc["dots"]] == expected.dot_sources.tolist()
    assert [s["model"] for s in doc["segments"]] == expected.segment_sources.tolist()


def test_export_json_is_the_cores_drawing_of_the_cube(tmp_path):
    doc = read_json(tmp_path)
    assert doc["models"] == ["cube"]
    assert set(doc) == {"models", "view", "dots", "segments"}
    assert set(doc["dots"][0]) == {"vertex", "model", "mm", "depth"}
    assert set(doc["segments"][0]) == {"edge", "model", "mm", "clipped", "depths"}
    assert doc["dots"][3]["depth"] == pytest.approx(2.598, abs=1e-3)
    check_json(doc, dc.render(dc.cube()))
    assert doc["view"]["far"] is None
    assert doc["dots"][3]["vertex"] == 3
    assert doc["dots"][3]["mm"] == pytest.approx([30.0, 30.0], abs=1e-12)   # Figure 3.7b


@pytest.mark.slow
def test_export_json_rotate_is_n_clicks(tmp_path, qtbot):
    doc = read_json(tmp_path, "--rotate", "-7", "--plane", "yz", "--precision", "exact")
    r = dc.Rotation()
    for _ in range(7):
        r.step("yz", -0.05)
    check_json(doc, dc.render(r.apply(dc.cube()), precision="exact"))
    # ... and N clicks of the window's button give the very same numbers
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    w.controller.set_plane("yz")
    w.controls.set_option("precision", "exact")
    for _ in range(7):
        w.controls.rotate_minus_action.trigger()
    check_json(doc, w.current_drawing())
    near = dc.render(dc.cube().rotated("yz", -0.35))
    assert np.abs(np.array([d["mm"] for d in doc["dots"]]) - near.dots).max() < 1e-12


def test_export_json_to_stdout(capsys):
    assert cli.main(["--export-json", "-"]) == 0
    assert json.loads(capsys.readouterr().out)["models"] == ["cube"]


def test_export_json_places_an_origin_centred_model(tmp_path):
    v, e = centred_cube()
    path = write_tagged(tmp_path / "centred.durer", v, e, name="centred")
    doc = read_json(tmp_path, path)
    loaded = dc.load_model(path)
    assert dc.needs_framing(loaded, dc.View())
    check_json(doc, dc.render(dc.frame_model(loaded, dc.View())))
    assert doc["models"] == ["centred"] and len(doc["dots"]) == 8


@pytest.mark.slow
def test_export_json_creates_no_qapplication(tmp_path):
    out = tmp_path / "d.json"
    code = ("import sys; from app.cli import main; rc = main(['--export-json', %r]); "
            "print(rc, any(m.startswith('PySide6') for m in sys.modules))" % str(out))
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                       text=True, timeout=60)
    assert r.stdout.split() == ["0", "False"], r.stderr
    assert json.loads(out.read_text())["models"] == ["cube"]


# -- exit codes -----------------------------------------------------------------------
@pytest.mark.parametrize("args", [
    ["--plane", "zz"], ["--rotate", "x"], ["--precision", "float16"], ["--frobnicate"],
    ["--snapshot", "a.gif"], ["--snapshot", "a.png", "--export-json", "a.json"],
    ["a.durer", "b.durer"],
])
def test_bad_arguments_exit_2_with_one_line(args, capsys):
    assert cli.main(args) == 2
    captured = capsys.readouterr()
    one_line_error(captured.err)
    assert captured.out == ""


def test_help_exits_0(capsys):
    assert cli.main(["--help"]) == 0
    assert "--export-json" in capsys.readouterr().out


@pytest.mark.slow
def test_unwritable_output_exits_2(tmp_path, capsys):
    assert cli.main(["--export-json", str(tmp_path / "no" / "d.json")]) == 2
    assert str(tmp_path / "no" / "d.json") in one_line_error(capsys.readouterr().err)
    assert cli.main(["--snapshot", str(tmp_path / "no" / "s.png")]) == 2
    assert "s.png" in one_line_error(capsys.readouterr().err)
    assert list(tmp_path.iterdir()) == []


def test_missing_and_bad_model_files_exit_2(tmp_path, capsys):
    missing = tmp_path / "missing.durer"
    assert cli.main([str(missing), "--export-json", str(tmp_path / "d.json")]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert str(missing) in line and "No such file" in line
    bad = tmp_path / "bad.durer"
    bad.write_text("vertTable:\n0 0 0 1\n1 0 zero 1\n", encoding="utf-8")
    assert cli.main([str(bad), "--export-json", str(tmp_path / "d.json")]) == 2
    assert f"{bad}:3:" in one_line_error(capsys.readouterr().err)
    assert cli.main([str(tmp_path), "--snapshot", str(tmp_path / "s.png")]) == 2
    one_line_error(capsys.readouterr().err)
    assert not (tmp_path / "d.json").exists() and not (tmp_path / "s.png").exists()


@pytest.mark.slow
def test_bad_arguments_in_a_real_process_exit_2_without_traceback():
    r = run_main("--rotate", "lots")
    assert r.returncode == 2
    assert "--rotate" in one_line_error(r.stderr)


# -- --snapshot -------------------------------------------------------------------------
@pytest.mark.slow
def test_snapshot_in_a_subprocess_is_1200_by_900(tmp_path):
    out = tmp_path / "shot.png"
    r = run_main("--snapshot", str(out), "--rotate", "2")
    assert r.returncode == 0, r.stderr
    assert r.stderr == "" and r.stdout == ""
    assert png_size(out) == (1200, 900)
    assert [p.name for p in tmp_path.iterdir()] == ["shot.png"]      # no temp file left


@pytest.mark.slow
def test_snapshot_svg_and_pdf(qtbot, tmp_path):
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    snapshot(w, str(tmp_path / "s.svg"))
    snapshot(w, str(tmp_path / "s.pdf"))
    svg = (tmp_path / "s.svg").read_text(encoding="utf-8")
    assert "<svg" in svg and 'viewBox="0 0 1200 900"' in svg
    assert (tmp_path / "s.pdf").read_bytes().startswith(b"%PDF")
    with pytest.raises(ValueError):
        snapshot(w, str(tmp_path / "s.bmp"))


def close(c: QColor, ref: QColor, tol=40) -> bool:
    return all(abs(a - b) <= tol for a, b in zip(c.getRgb()[:3], ref.getRgb()[:3], strict=True))


@pytest.mark.slow
def test_snapshot_pixels_show_the_cubes_edges_where_the_core_put_them(qtbot, tmp_path):
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    out = tmp_path / "s.png"
    snapshot(w, str(out))
    img = QImage(str(out))
    assert (img.width(), img.height()) == (1200, 900)
    paper = w.paper

    def pixel(x_mm, y_mm):
        p = paper.viewportTransform().map(QPointF(x_mm, y_mm))
        q = paper.viewport().mapTo(w, p.toPoint())
        return img.pixelColor(q)

    d = w.current_drawing()
    for seg in d.segments:
        for t in (0.3, 0.5, 0.7):      # along the segment, away from the dots
            x, y = seg[0] + t * (seg[1] - seg[0])
            assert close(pixel(x, y), style.SEGMENT_COLOR), (seg, t, pixel(x, y).name())
    for x, y in d.dots:
        assert close(pixel(x, y), style.DOT_FILL), ((x, y), pixel(x, y).name())
    # inside the front face, between the edges: paper, not ink
    for x, y in [(52.5, 47.5), (33.5, 52.5), (47.5, 66.5)]:       # off the grid lines
        c = pixel(x, y)
        assert not close(c, style.SEGMENT_COLOR, 20) and not close(c, style.DOT_FILL, 20)
        assert min(c.getRgb()[:3]) > 150, c.name()


# -- headless ---------------------------------------------------------------------------
def headless_env(**changes):
    env = dict(os.environ)
    for k, v in changes.items():
        if v is None:
            env.pop(k, None)
        else:
            env[k] = v
    return env


@pytest.mark.parametrize("env", [
    {"QT_QPA_PLATFORM": "offscreen"},
    {"QT_QPA_PLATFORM": None, "DISPLAY": None, "WAYLAND_DISPLAY": None},
    # a display that is named but cannot be opened: Qt's fallback list, not an abort
    {"QT_QPA_PLATFORM": None, "DISPLAY": ":97", "WAYLAND_DISPLAY": None},
    # the user names xcb for a display that is not there (or xcb's libraries are
    # missing): offscreen is appended to their choice, so Qt falls back, no abort
    {"QT_QPA_PLATFORM": "xcb", "DISPLAY": ":97", "WAYLAND_DISPLAY": None},
], ids=["offscreen", "no-display", "dead-display", "named-xcb-dead-display"])
@pytest.mark.slow
def test_headless_default_writes_durer_png_in_cwd(tmp_path, env):
    r = run_main(cwd=tmp_path, env=headless_env(**env))
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    assert "no window" in r.stderr and "durer.png" in r.stderr
    assert png_size(tmp_path / "durer.png") == (1200, 900)


def test_creating_the_qapplication_installs_the_last_resort_hook(monkeypatch):
    """--snapshot and the headless snapshot never open_window(): _qt_app, which every
    path that starts Qt goes through, must install the hook itself."""
    monkeypatch.setattr(sys, "excepthook", sys.__excepthook__)
    cli._qt_app()
    assert sys.excepthook is last_resort_hook


# Exceptions raised inside Qt go to sys.excepthook, whose default prints a traceback.
# A slot (the window's repaint-timing slot): Qt carries on, the snapshot is written.
_RAISE_IN_A_SLOT = """
import sys
from app import cli, window
def boom(self, paint_s):
    raise RuntimeError("boom")
window.MainWindow._painted = boom
sys.exit(cli.main(sys.argv[1:]))
"""
# A virtual override nested in the window's paint: PySide also passes the error on to
# the Python caller (window.render), which main() reports as an internal error.
_RAISE_IN_A_PAINT_OVERRIDE = _RAISE_IN_A_SLOT.replace(
    "self, paint_s", "self, painter, rect").replace(
    "window.MainWindow._painted", "window.GraphPaper.drawForeground")


def _run_code(code, args, cwd):
    env = headless_env(QT_QPA_PLATFORM="offscreen", DURER_DEBUG=None, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, "-c", code, *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=60)


@pytest.mark.slow
@pytest.mark.parametrize("args", [["--snapshot", "s.png"], []], ids=["snapshot", "headless"])
def test_an_error_in_a_slot_on_the_snapshot_paths_is_one_line(tmp_path, args):
    r = _run_code(_RAISE_IN_A_SLOT, args, tmp_path)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr
    errors = [line for line in r.stderr.splitlines() if "boom" in line]
    assert errors and set(errors) == {"durer: unexpected error: RuntimeError: boom"}
    assert (tmp_path / ("s.png" if args else "durer.png")).exists()


@pytest.mark.slow
def test_an_error_in_a_paint_override_during_a_snapshot_shows_no_traceback(tmp_path):
    r = _run_code(_RAISE_IN_A_PAINT_OVERRIDE, ["--snapshot", "s.png"], tmp_path)
    assert r.returncode in (0, 1), r.stderr          # 1: reported as a bug, one line
    assert "Traceback" not in r.stderr
    # Which of our two one-line reports it reaches depends on the binding: PySide6
    # 6.11 and 6.12 hand the error to the excepthook as well, 6.8 only to the caller.
    assert re.search(r"^durer: (unexpected|internal) error: RuntimeError: .*boom$",
                     r.stderr, re.MULTILINE), r.stderr


@pytest.mark.slow
def test_headless_with_a_bad_model_exits_2(tmp_path):
    (tmp_path / "bad.obj").write_text("v 0 0 1\nl 1 9\n", encoding="utf-8")
    r = run_main("bad.obj", cwd=tmp_path, env=headless_env(QT_QPA_PLATFORM="offscreen"))
    assert r.returncode == 2
    assert "bad.obj" in one_line_error(r.stderr)
    assert not (tmp_path / "durer.png").exists()


@pytest.mark.parametrize("env, reason", [
    ({"QT_QPA_PLATFORM": "minimal", "DISPLAY": ":0"}, "minimal"),
    ({"DISPLAY": "", "WAYLAND_DISPLAY": ""}, "DISPLAY"),
    ({"QT_QPA_PLATFORM": "xcb"}, "DISPLAY"),
    ({"DISPLAY": ":0"}, None),
    ({"WAYLAND_DISPLAY": "wayland-0"}, None),
    ({"QT_QPA_PLATFORM": "vnc"}, None),
])
def test_headless_reason(env, reason):
    got = cli.headless_reason(env, "linux")
    assert (got is None) if reason is None else (reason in got)
    assert cli.headless_reason({}, "win32") is None


# -- the interactive window -----------------------------------------------------------
@pytest.mark.slow
def test_the_window_a_model_argument_opens(qtbot, monkeypatch):
    monkeypatch.setattr(sys, "excepthook", sys.excepthook)
    path = str(MODELS / "book-sample.durer")
    w = cli.open_window(cli.parse_args([path, "--plane", "yz", "--rotate", "2"]))
    qtbot.addWidget(w)
    assert w.controller.plane == "yz" and w.controls.plane_box.currentText() == "yz"
    assert w.controller.state.rotation.total("yz") == pytest.approx(0.1)
    assert np.any(w.controller.state.offset)                         # placed in front of the eye
    from app import settings as prefs
    assert prefs.recent_files() == [path]
    assert sys.excepthook is last_resort_hook            # ours, not pytest-qt's
    # "Keep file coordinates" is the user's preference, and the window honours it
    prefs.set_bool("keep_file_coordinates", True)
    w2 = cli.open_window(cli.parse_args([path]))
    qtbot.addWidget(w2)
    assert not np.any(w2.controller.state.offset) and w2.controls.keep_coords_action.isChecked()


@pytest.mark.slow
def test_rotate_draws_only_the_turned_pose(tmp_path):
    """--rotate is N clicks and then one render: a model whose file pose overflows
    float32 but whose turned pose does not is drawn (nothing renders the file pose)."""
    path = write_tagged(tmp_path / "wide.durer", [(-3.5e38, 0, 1), (3.5e38, 0, 2)], [(0, 1)])
    r = run_main(path, "--precision", "float32", "--export-json", "-")
    assert r.returncode == 2 and "overflow float32" in one_line_error(r.stderr)
    r = run_main(path, "--precision", "float32", "--rotate", "16", "--export-json", "-")
    assert r.returncode == 0, r.stderr
    rotation = dc.Rotation()
    rotation.step("xy", 0.05, 16)
    want = dc.render(rotation.apply(dc.load_model(path)), precision="float32")
    assert [s["mm"] for s in json.loads(r.stdout)["segments"]] == want.segments.tolist()


def test_notes_go_to_stderr_and_the_exit_is_still_0(tmp_path, capsys):
    model = Path(__file__).resolve().parents[1] / "core" / "fixtures" / "tolerated" / \
        "vcg-extra-values.ply"
    assert cli.main([str(model), "--export-json", str(tmp_path / "d.json")]) == 0
    assert capsys.readouterr().err.splitlines() == [
        f"durer: note: {model}:11: 4 rows, from this one on, hold more values than the "
        f"header declares for the element: the extra values are ignored",
        f"durer: note: {model}:17: 2 lines, from this one on, after the last row the header "
        f"counts are ignored"]
    assert json.loads((tmp_path / "d.json").read_text())["models"] == ["vcg-extra-values"]


@pytest.mark.slow
def test_style_draws_the_snapshot_in_the_look_asked_for(tmp_path):
    shots = {}
    for look in ("book", "light"):
        out = tmp_path / f"{look}.png"
        r = run_main("--style", look, "--snapshot", str(out),
                     env=headless_env(QT_QPA_PLATFORM="offscreen"))
        assert r.returncode == 0, r.stderr
        shots[look] = QImage(str(out))
    # the book's plum dots are in the one and not in the other
    def plum(img):
        return sum(img.pixelColor(x, y) == QColor("plum")
                   for x in range(0, img.width(), 2) for y in range(0, img.height(), 2))
    assert plum(shots["book"]) > 100 and plum(shots["light"]) == 0
    r = run_main("--style", "fancy", "--export-json", "-")
    assert r.returncode == 2 and "--style" in one_line_error(r.stderr)
