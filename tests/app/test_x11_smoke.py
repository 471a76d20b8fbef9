"""The window on a real X server (Xvfb, Qt's xcb platform), driven by the X pointer.

Offscreen Qt hides what only a display shows (focus, tooltips, window sizes), so this
starts Xvfb, runs tests/app/x11_driver.py in a process of its own with
QT_QPA_PLATFORM=xcb, and checks what it reports: one Rotate +step click drew the
cube turned by one step, resting on a dot showed that dot's tooltip, and File > Quit
closed the app with status 0.

A third clicks Help while a room render works on the worker (issue 23): the menu
opens while it works and stays open (how soon, within 1 s, bench/bench_responsive.py
measures).

It needs Xvfb and xdotool (Debian: `apt-get install xvfb xdotool` and the xcb
libraries docs/getting-started.md lists; `.ci/run` installs them).  Without them it skips and says
why, except in CI (CI=true), where a missing X server is a failure.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import durer_core as dc

# seconds each (make test-fast leaves them out; make test and CI run them)
pytestmark = pytest.mark.slow

DRIVER = Path(__file__).with_name("x11_driver.py")
SCREEN = "1280x1024x24"
#: A common laptop screen, smaller than the window's default size (issue 10).
SMALL_SCREEN = "1366x768x24"


def _missing_tools() -> list[str]:
    return [t for t in ("Xvfb", "xdotool") if shutil.which(t) is None]


@pytest.fixture
def x_display():
    yield from _xvfb(SCREEN)


@pytest.fixture
def small_x_display():
    yield from _xvfb(SMALL_SCREEN)


def _xvfb(screen: str):
    """A private Xvfb: its display name (":N", chosen by Xvfb itself)."""
    missing = _missing_tools()
    if missing:
        why = (f"no real X server here: {' and '.join(missing)} not installed "
               "(apt-get install xvfb xdotool)")
        if os.environ.get("CI"):
            pytest.fail(f"{why}; CI must run the X11 smoke test")
        pytest.skip(why)
    read, write = os.pipe()
    xvfb = subprocess.Popen(
        ["Xvfb", "-displayfd", str(write), "-screen", "0", screen, "-nolisten", "tcp"],
        pass_fds=(write,), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    os.close(write)
    try:
        with os.fdopen(read) as f:
            number = f.readline().strip()     # written once the server accepts clients
        if not number:
            err = xvfb.stderr.read().decode(errors="replace")[-2000:]
            pytest.fail(f"Xvfb did not start: {err}")
        yield f":{number}"
    finally:
        xvfb.terminate()
        try:
            xvfb.wait(10)
        except subprocess.TimeoutExpired:
            xvfb.kill()
            xvfb.wait()
        xvfb.stderr.close()


def _run_driver(display: str, tmp_path: Path, *args: str, **extra_env: str
                ) -> tuple[dict, subprocess.CompletedProcess]:
    env = dict(os.environ, DISPLAY=display, QT_QPA_PLATFORM="xcb",
               XDG_CONFIG_HOME=str(tmp_path), XDG_RUNTIME_DIR=str(tmp_path), **extra_env)
    env.pop("WAYLAND_DISPLAY", None)
    os.chmod(tmp_path, 0o700)        # Qt wants a private runtime dir
    done = subprocess.run([sys.executable, str(DRIVER), *args], env=env,
                          capture_output=True, text=True, timeout=120)
    lines = done.stdout.strip().splitlines()
    assert lines, f"the driver printed nothing (status {done.returncode}):\n{done.stderr}"
    return json.loads(lines[-1]), done


@pytest.mark.slow
def test_rotate_hover_and_quit_in_a_real_x_window(x_display, tmp_path):
    report, done = _run_driver(x_display, tmp_path)
    context = f"report {report}\nstderr:\n{done.stderr}"
    assert "error" not in report, context
    assert report["platform"] == "xcb", context
    assert report["exposed"], context

    # the click turned the cube by exactly one default step in xy, the drawing the
    # core gives for that pose, to the bit
    assert report["rotated"], context
    rotation = dc.Rotation()
    rotation.step("xy", 0.05)
    want = dc.render(rotation.apply(dc.cube()), dc.View())
    got = report["after"]
    assert got["dot_vertices"] == want.dot_vertices.tolist()
    assert got["dots"] == want.dots.tolist()
    assert got["segment_edges"] == want.segment_edges.tolist()
    assert got["segments"] == want.segments.tolist()
    assert report["before"]["dots"] == dc.render(dc.cube(), dc.View()).dots.tolist()

    # the tooltip Qt showed for the pointer resting on the dot is that dot's
    assert report["tooltip_shown"], context
    k = report["hovered_vertex"]
    x, y = want.dots[list(want.dot_vertices).index(k)]
    assert report["tooltip"] == report["expected_tooltip"], context
    assert report["tooltip"].startswith(f"vertex {k} "), context
    assert f"→ ({x:.2f}, {y:.2f}) mm" in report["tooltip"], context

    # File > Quit ends the application normally, with nothing on stderr from Qt
    assert report["file_menu_opened"], context
    assert report["closed"], context
    assert report["exit_status"] == 0 and done.returncode == 0, context
    assert done.stderr.strip() == "", context


@pytest.mark.slow
def test_on_a_1366x768_screen_the_window_fits_and_the_step_box_takes_what_is_typed(
        small_x_display, tmp_path):
    """Issue 10: the first window fits the screen's available geometry, status bar
    included.  Issue 25: with the keyboard in the step box every printable key is
    typed ("0.3 rad": no rotate, no hidden dots or segments, no Play); Return commits
    the step and gives the keyboard back to the paper, where R, Shift+R and Space
    work; Escape reverts and gives it back too; Tab reaches the step box and the plane
    box; a resize keeps the picture fitted."""
    report, done = _run_driver(small_x_display, tmp_path, "small-screen")
    context = f"report {report}\nstderr:\n{done.stderr}"
    assert "error" not in report, context
    sx, sy, sw, sh = report["screen"]
    fx, fy, fw, fh = report["frame"]
    assert (sw, sh) == (1366, 768), context
    assert sx <= fx and sy <= fy and fx + fw <= sx + sw and fy + fh <= sy + sh, context
    bx, by, bw, bh = report["status_bar"]
    assert report["status_bar_visible"] and fy + by + bh <= sy + sh, context

    assert report["step_box_focused"], context
    assert report["typed_text"] == "0.3 rad rad", context     # the box keeps its unit
    assert report["typed_rotation"] == 0.0, context
    assert report["typed_options"] == [True, True] and not report["typed_playing"], context
    assert report["still_in_step_box"], context

    assert report["step"] == 0.3 and report["step_text"] == "0.3 rad", context
    assert report["paper_focused"], context
    assert report["after_r"] == 0.3 and report["after_shift_r"] == 0.0, context
    assert report["space_plays"] and report["space_pauses"], context
    assert report["step_text_after_space"] == "0.3 rad", context

    assert report["escape_paper_focused"], context
    assert report["escape_step"] == 0.3 and report["escape_text"] == "0.3 rad", context
    assert "step" in report["tab_order"] and "plane" in report["tab_order"], context
    assert report["resized"] and report["fitted_after_resize"], context
    assert report["closed"] and done.returncode == 0, context
    assert done.stderr.strip() == "", context


def test_the_help_menu_opens_while_a_big_room_render_works(x_display, tmp_path):
    """Issue 23, item 4: the progress dialog is not modal, so the menus work while the
    worker renders (the window-modal dialog blocked the menu bar once it showed)."""
    report, done = _run_driver(x_display, tmp_path, "room-menu")
    context = f"report {report}\nstderr:\n{done.stderr}"
    assert "error" not in report, context
    assert report["room_shown"] and report["rotated"], context
    assert report["running_at_click"], context              # the worker was rendering
    assert report["menu_opened"] and report["running_when_opened"], context
    # opened before the job ended; how soon (within 1 s) is bench/bench_responsive.py's
    assert report["menu_still_open"], context               # adopting did not close it
    assert report["closed"] and done.returncode == 0, context
