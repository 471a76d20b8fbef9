"""How soon the window answers while it works (run: .venv/bin/python
bench/bench_responsive.py).

Two bounds that were asserted in tests, held here instead (the tests keep what
happens; this how soon):

- Cancel of Tools ▸ Measure the trade… (tests/app/test_trade_dialog.py): the dialog
  opened on 40 000 random edges with a sample of 40 000 (every edge against exact,
  some 6 s at least if nobody stopped it), Cancel pressed on the progress dialog as
  soon as it shows: from the menu item to the dialog's "Cancelled" at most 10 s.
- The Help menu during a room render (tests/app/test_x11_smoke.py): on a private
  Xvfb, tests/app/x11_driver.py's room-menu mode clicks Help with the X pointer while
  the worker renders the room of a 60 000-edge grid (its render_room slowed to 3 s):
  from the click to the menu shown at most 1 s. Without Xvfb and xdotool this row
  is skipped and says why (apt-get install xvfb xdotool).

Prints the best of three of each and exits 1 when one is past its bound.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

from PySide6.QtCore import QTimer, QtMsgType, qInstallMessageHandler  # noqa: E402
from PySide6.QtWidgets import QApplication, QPushButton  # noqa: E402

from app import tradedialog, worker  # noqa: E402
from app.tradedialog import TradeDialog  # noqa: E402
from app.window import MainWindow  # noqa: E402

sys.path.insert(0, os.path.join(ROOT, "bench"))
from bench_cancel import busy_model  # noqa: E402  (the tests' busy model, one place)

#: seconds from Tools ▸ Measure the trade… to the cancelled dialog, at most
CANCEL_BOUND_S = 10.0
#: seconds from the click on Help to the menu shown while the worker renders, at most
MENU_BOUND_S = 1.0
DRIVER = os.path.join(ROOT, "tests", "app", "x11_driver.py")
RUNS = 3


def cancel_the_trade() -> float:
    """Seconds from Tools ▸ Measure the trade… to the dialog back, cancelled, Cancel
    pressed on the progress dialog as soon as it shows (polled every 50 ms)."""
    w = MainWindow(persist=False)
    w.show()
    assert w.controller.show_model(busy_model(20_000))
    pressed = []

    def press_cancel_once_shown() -> None:
        d = w.findChild(TradeDialog)
        progress = None if d is None else d.runner.dialog
        if progress is not None and progress.isVisible() and d.runner.running:
            progress.findChild(QPushButton).click()
            pressed.append(True)
            poll.stop()
    poll = QTimer()
    poll.timeout.connect(press_cancel_once_shown)
    poll.start(50)
    t = time.perf_counter()
    w.controls.trade_action.trigger()
    took = time.perf_counter() - t
    poll.stop()
    d = w.findChild(TradeDialog)
    assert pressed and d is not None and d.trade is None, "the measurement was not cancelled"
    d.close()
    w.close()
    w.deleteLater()
    return took


def x_tools_missing() -> list[str]:
    return [t for t in ("Xvfb", "xdotool") if shutil.which(t) is None]


def help_menu_during_a_room_render() -> float:
    """Seconds from the X pointer's click on Help to the menu shown, while the worker
    renders the room (one run of the driver on a private Xvfb)."""
    read, write = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(write), "-screen", "0", "1280x1024x24",
                             "-nolisten", "tcp"], pass_fds=(write,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write)
    try:
        with os.fdopen(read) as f:
            number = f.readline().strip()
        if not number:
            raise RuntimeError("Xvfb did not start")
        with tempfile.TemporaryDirectory() as home:
            os.chmod(home, 0o700)          # Qt wants a private runtime dir
            env = dict(os.environ, DISPLAY=f":{number}", QT_QPA_PLATFORM="xcb",
                       XDG_CONFIG_HOME=home, XDG_RUNTIME_DIR=home)
            env.pop("WAYLAND_DISPLAY", None)
            done = subprocess.run([sys.executable, DRIVER, "room-menu"], env=env,
                                  capture_output=True, text=True, timeout=120)
        lines = done.stdout.strip().splitlines()
        report = json.loads(lines[-1]) if lines else {"error": done.stderr[-2000:]}
        if "error" in report or not (report.get("menu_opened")
                                     and report.get("running_when_opened")):
            raise RuntimeError(f"the Help menu did not open while the worker ran: {report}")
        return float(report["menu_open_s"])
    finally:
        xvfb.terminate()
        try:
            xvfb.wait(10)
        except subprocess.TimeoutExpired:
            xvfb.kill()
            xvfb.wait()


def quiet_offscreen(kind: QtMsgType, context: object, message: str) -> None:
    """Qt's messages on stderr, but for the offscreen platform's "This plugin does not
    support raise()" and the like (a real one can)."""
    if not message.startswith("This plugin does not support"):
        print(message, file=sys.stderr)


def main() -> int:
    qInstallMessageHandler(quiet_offscreen)
    app = QApplication.instance() or QApplication([])
    # every edge compared with exact, the progress dialog shown at once (as the test)
    tradedialog.DEFAULT_SAMPLE = 40_000
    worker.SHOW_AFTER_MS = 0
    cancel = [cancel_the_trade() for _ in range(RUNS)]
    app.processEvents()
    rows = [("Cancel of Measure the trade, 40 000 edges", cancel, CANCEL_BOUND_S)]
    missing = x_tools_missing()
    if not missing:
        rows.append(("Help menu opens during a room render (real X)",
                     [help_menu_during_a_room_render() for _ in range(RUNS)], MENU_BOUND_S))
    ok = all(min(times) < bound for _, times, bound in rows)
    print(f"| what | best of {RUNS} | worst | bound |\n| --- | --- | --- | --- |")
    for what, times, bound in rows:
        over = "" if min(times) < bound else " (over)"
        print(f"| {what} | {min(times):.2f} s | {max(times):.2f} s | {bound:g} s{over} |")
    if missing:
        print(f"| Help menu opens during a room render (real X) | skipped: "
              f"{' and '.join(missing)} not installed (apt-get install xvfb xdotool) | | "
              f"{MENU_BOUND_S:g} s |")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
