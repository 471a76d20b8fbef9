"""The app on a real X server, driven by real input: run by tests/app/test_x11_smoke.py
in a process of its own (Qt's platform is chosen once per process, and the rest of the
suite is offscreen).

    python tests/app/x11_driver.py [small-screen | room-menu]   # DISPLAY set, xcb

It starts the app as `python main.py` does, then moves and clicks the X pointer with
xdotool, so the events come from the X server, not from Qt's own test helpers: it
clicks Rotate +step on the toolbar, rests the pointer on a dot until Qt shows the
tooltip, and quits through the File menu.  In the small-screen mode (a 1366 x 768
Xvfb) it reports where the first window is, types "0.3 rad" in the step box (whose
r, d, s and space must be typed, not obeyed), commits it with Return, presses R,
Shift+R and Space on the paper, reverts a typed step with Escape, walks the controls
with Tab, resizes the window and quits with Ctrl+Q.  In the room-menu mode it shows
a 60,000-edge grid with the room, clicks Rotate and, while the worker renders, opens
the Help menu with the pointer (issue 23).
It prints one JSON report on stdout and exits with the status of the application's event loop.

Widgets are found the way a user finds them, by their visible text, so the driver
does not depend on how the window names its attributes.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.dirname(
    os.path.abspath(__file__)))))

from PySide6.QtCore import QEventLoop, QPoint, QPointF, QRect, QTimer  # noqa: E402
from PySide6.QtWidgets import QApplication, QMenu, QToolBar, QToolTip  # noqa: E402

import durer_core as dc  # noqa: E402
from app import cli  # noqa: E402
from app.window import MainWindow  # noqa: E402

#: How long one step may take to show its effect (a tooltip waits ~700 ms by itself).
STEP_TIMEOUT_S = 10.0


def xdotool(*args: str) -> None:
    subprocess.run(["xdotool", *args], check=True, timeout=10)


def move_and_click(global_pos: QPoint, click: bool = True) -> None:
    xdotool("mousemove", "--sync", str(global_pos.x()), str(global_pos.y()))
    if click:
        xdotool("click", "1")


def wait_for(app: QApplication, condition, timeout: float = STEP_TIMEOUT_S) -> bool:
    """Let Qt handle what the X server sends until `condition()` holds."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        app.processEvents(QEventLoop.ProcessEventsFlag.AllEvents, 50)
        if condition():
            return True
        time.sleep(0.01)
    return False


def plain(text: str) -> str:
    """A menu or action text as shown: without the & of its mnemonic."""
    return text.replace("&", "")


def drawing_report(d: dc.Drawing) -> dict:
    return {"dot_vertices": d.dot_vertices.tolist(), "dots": d.dots.tolist(),
            "segment_edges": d.segment_edges.tolist(), "segments": d.segments.tolist()}


def drive(app: QApplication, window: MainWindow, report: dict) -> None:
    """The user's steps; each records what it saw before the next one starts."""
    report["exposed"] = wait_for(app, lambda: window.isVisible()
                                 and window.windowHandle().isExposed())
    report["screen"] = list(window.screen().availableGeometry().getRect())
    report["before"] = drawing_report(window.current_drawing())

    # 1. Rotate +step, on the toolbar
    toolbar = window.findChild(QToolBar)
    action = next(a for a in toolbar.actions() if plain(a.text()) == "Rotate +step")
    button = toolbar.widgetForAction(action)
    before = window.current_drawing()
    move_and_click(button.mapToGlobal(button.rect().center()))
    report["rotated"] = wait_for(app, lambda: window.current_drawing() is not before)
    report["after"] = drawing_report(window.current_drawing())

    # 2. rest the pointer on the first dot until its tooltip shows
    paper = window.paper
    d = window.current_drawing()
    dot = QPointF(*d.dots[0])
    report["hovered_vertex"] = int(d.dot_vertices[0])
    report["expected_tooltip"] = paper.item_tooltip_at(dot)
    on_screen = paper.viewport().mapToGlobal(paper.mapFromScene(dot))
    move_and_click(on_screen, click=False)
    report["tooltip_shown"] = wait_for(
        app, lambda: QToolTip.isVisible() and bool(QToolTip.text()))
    report["tooltip"] = QToolTip.text()

    # 3. File > Quit, with the pointer
    bar = window.menuBar()
    file_menu = next(m for m in window.findChildren(QMenu) if plain(m.title()) == "File")
    move_and_click(bar.mapToGlobal(bar.actionGeometry(file_menu.menuAction()).center()))
    report["file_menu_opened"] = wait_for(app, file_menu.isVisible)
    quit_action = next(a for a in file_menu.actions() if plain(a.text()) == "Quit")
    move_and_click(file_menu.mapToGlobal(file_menu.actionGeometry(quit_action).center()))
    report["closed"] = wait_for(app, lambda: not window.isVisible())


def drive_small_screen(app: QApplication, window: MainWindow, report: dict) -> None:
    """Issue 10 on a 1366 x 768 screen: the first window fits it, and the window's keys
    work with the keyboard in the step box (typed by the X server, not by Qt)."""
    report["exposed"] = wait_for(app, lambda: window.isVisible()
                                 and window.windowHandle().isExposed())
    wait_for(app, lambda: False, 0.5)              # let the first layout settle
    report["screen"] = list(window.screen().availableGeometry().getRect())
    report["frame"] = list(window.frameGeometry().getRect())
    bar = window.statusBar()
    report["status_bar"] = list(QRect(bar.mapTo(window, QPoint(0, 0)),
                                      bar.size()).getRect())
    report["status_bar_visible"] = bar.isVisible()

    box = window.controls.step_box
    edit = box.lineEdit()
    state = window.controller.state
    move_and_click(edit.mapToGlobal(edit.rect().center()))
    report["step_box_focused"] = wait_for(app, edit.hasFocus)

    # issue 25: while the box has the keyboard every printable key is typed into it;
    # r, d, s and the space do not rotate, hide the dots or segments, or Play
    xdotool("key", "ctrl+a")                        # the number, not the box's unit
    xdotool("type", "0.3 rad")
    wait_for(app, lambda: False, 0.5)               # time for a shortcut to misfire
    report["typed_text"] = edit.text()
    report["typed_rotation"] = window.controller.state.rotation.total("xy")
    report["typed_options"] = [window.controller.options[k] for k in ("dots", "segments")]
    report["typed_playing"] = window.player.is_playing()
    report["still_in_step_box"] = edit.hasFocus()
    del state

    # Return commits it and gives the keyboard back to the paper...
    xdotool("key", "Return")
    report["paper_focused"] = wait_for(app, window.paper.hasFocus)
    report["step"] = window.controller.step
    report["step_text"] = edit.text()
    # ... where the single letters work again
    xdotool("key", "r")
    wait_for(app, lambda: abs(window.controller.state.rotation.total("xy") - 0.3) < 1e-12)
    report["after_r"] = window.controller.state.rotation.total("xy")
    xdotool("key", "shift+r")
    wait_for(app, lambda: abs(window.controller.state.rotation.total("xy")) < 1e-12)
    report["after_shift_r"] = window.controller.state.rotation.total("xy")
    xdotool("key", "space")
    report["space_plays"] = wait_for(app, window.player.is_playing)
    xdotool("key", "space")
    report["space_pauses"] = wait_for(app, lambda: not window.player.is_playing())
    report["step_text_after_space"] = edit.text()

    # Escape drops what was typed and gives the keyboard back too (the pointer moves
    # a little: xdotool's --sync waits for a move that would not come)
    move_and_click(edit.mapToGlobal(edit.rect().center() + QPoint(6, 0)))
    wait_for(app, edit.hasFocus)
    xdotool("key", "ctrl+a")
    xdotool("type", "0.9")
    xdotool("key", "Escape")
    report["escape_paper_focused"] = wait_for(app, window.paper.hasFocus)
    report["escape_step"] = window.controller.step
    report["escape_text"] = edit.text()

    # Tab walks the window's controls: the step box and the plane box are on the way
    seen = []
    for _ in range(4):
        xdotool("key", "Tab")
        wait_for(app, lambda: False, 0.2)
        w = app.focusWidget()
        seen.append("step" if w is box or w is edit else "plane"
                    if w is window.controls.plane_box else "paper"
                    if w is window.paper else type(w).__name__)
    report["tab_order"] = seen

    # a resize keeps the picture fitted (Fit is a mode)
    handle = int(window.winId())
    xdotool("windowsize", str(handle), "700", "480")
    report["resized"] = wait_for(app, lambda: window.width() == 700)
    wait_for(app, lambda: False, 0.3)
    paper = window.paper
    r, vp = paper.picture_rect(), paper.viewport().rect()
    want = min(vp.width() / r.width(), vp.height() / r.height())
    report["fitted_after_resize"] = abs(paper.px_per_mm() - want) < 1e-9 * want

    shot = os.environ.get("DURER_X11_SCREENSHOT")
    if shot:
        subprocess.run(["import", "-window", "root", shot], check=True, timeout=30)
    xdotool("key", "ctrl+q")
    report["closed"] = wait_for(app, lambda: not window.isVisible())


def drive_room_menu(app: QApplication, window: MainWindow, report: dict) -> None:
    """Issue 23, item 4: with the room shown, a Rotate click on a scene past the room's
    reduction goes to the worker; while it works (a slowed dc.render_room, so that it
    surely works long enough), the Help menu clicked with the X pointer opens at once
    and stays open, and the render is adopted after."""
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))), "models"))
    import generate
    report["exposed"] = wait_for(app, lambda: window.isVisible()
                                 and window.windowHandle().isExposed())
    window.controller.show_model(generate.grid(60_000))
    window.controller.set_option("room", True)
    report["room_shown"] = wait_for(app, lambda: not window.runner.running
                                    and window.controller.picture.room is not None)
    real = dc.render_room

    def slow(*args, **kwargs):
        time.sleep(WORK_S)
        return real(*args, **kwargs)
    dc.render_room = slow

    bar = window.menuBar()
    help_menu = next(m for m in window.findChildren(QMenu) if plain(m.title()) == "Help")
    at = bar.mapToGlobal(bar.actionGeometry(help_menu.menuAction()).center())
    seen: dict = {}

    def click_help() -> None:
        seen["clicked"], seen["running_at_click"] = time.monotonic(), window.runner.running
        move_and_click(at)

    def watch() -> None:
        if help_menu.isVisible() and "opened" not in seen:
            seen["opened"], seen["running_when_opened"] = (time.monotonic(),
                                                           window.runner.running)
    watcher = QTimer()
    watcher.timeout.connect(watch)
    watcher.start(10)
    toolbar = window.findChild(QToolBar)
    action = next(a for a in toolbar.actions() if plain(a.text()) == "Rotate +step")
    button = toolbar.widgetForAction(action)
    before = window.controller.state.rotation
    QTimer.singleShot(int(1000 * WORK_S / 4), click_help)
    move_and_click(button.mapToGlobal(button.rect().center()))
    report["rotated"] = wait_for(app, lambda: window.controller.state.rotation != before,
                                 6 * WORK_S)
    watcher.stop()
    dc.render_room = real
    report["running_at_click"] = seen.get("running_at_click", False)
    report["menu_opened"] = "opened" in seen
    report["running_when_opened"] = seen.get("running_when_opened", False)
    report["menu_open_s"] = seen["opened"] - seen["clicked"] if "opened" in seen else None
    report["menu_still_open"] = help_menu.isVisible()
    xdotool("key", "Escape")
    wait_for(app, lambda: not help_menu.isVisible())
    shot = os.environ.get("DURER_X11_SCREENSHOT")
    if shot:
        subprocess.run(["import", "-window", "root", shot], check=True, timeout=30)
    xdotool("key", "ctrl+q")
    report["closed"] = wait_for(app, lambda: not window.isVisible())


#: How long the room-menu mode's slowed room render works (s).
WORK_S = 3.0


def main() -> int:
    """`python main.py` as a user starts it (cli.main: platform fallback, preferences,
    the window, the event loop), with the steps above scheduled once the window is
    built."""
    report: dict = {}
    mode = sys.argv[1] if len(sys.argv) > 1 else "smoke"
    open_window = cli.open_window

    def open_and_drive(args):
        window = open_window(args)
        app = QApplication.instance()
        report["platform"] = app.platformName()
        # a watchdog: whatever goes wrong, the loop ends and the report is printed
        QTimer.singleShot(int(6 * STEP_TIMEOUT_S * 1000), lambda: app.exit(3))

        def steps() -> None:
            try:
                {"small-screen": drive_small_screen, "room-menu": drive_room_menu}.get(
                    mode, drive)(app, window, report)
            except Exception as e:      # noqa: BLE001 - reported, then the loop ends
                report["error"] = f"{type(e).__name__}: {e}"
                app.exit(4)
        QTimer.singleShot(0, steps)
        return window

    cli.open_window = open_and_drive
    status = cli.main([])     # File > Quit closes the last window, which ends the loop
    report["exit_status"] = status
    print(json.dumps(report))
    return status


if __name__ == "__main__":
    sys.exit(main())
