"""How soon closing the window stops a slow render (run: .venv/bin/python
bench/bench_cancel.py).

The window renders 40 000 random edges in exact arithmetic on its worker (about 6 s
whole) and is closed 150 ms in: the job stops at its next progress report, within a
batch of edges and a paint.  The bound is 3 s from the click (0.3 s alone, up to 1.1 s
in a loaded test suite); tests/app/test_worker.py checks that the job is cancelled, this
how soon.  Prints the best of three and exits 1 past the bound.
"""

from __future__ import annotations

import os
import sys
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

import numpy as np  # noqa: E402
from PySide6.QtCore import QTimer  # noqa: E402
from PySide6.QtWidgets import QApplication  # noqa: E402

import durer_core as dc  # noqa: E402
from app.window import MainWindow  # noqa: E402

#: seconds from the click to the job's end, at most
BOUND_S = 3.0


def busy_model(vertices: int = 2000) -> dc.Model:
    """The tests' model: 40 000 random edges on `vertices` vertices in front of the eye
    (2000 for test_worker's exact render, 20 000 for test_trade_dialog's Cancel)."""
    rng = np.random.default_rng(0)
    e = rng.integers(0, vertices, (40_000, 2))
    return dc.Model(rng.uniform(-1, 1, (vertices, 3)) + [0, 0, 4], e[e[:, 0] != e[:, 1]])


def close_during_exact_render() -> float:
    """Seconds from asking for the exact render to its job's end, the window closed
    150 ms in."""
    w = MainWindow(persist=False)
    w.show()
    assert w.controller.show_model(busy_model())
    t = time.perf_counter()
    QTimer.singleShot(150, w.close)
    w.controls.set_option("precision", "exact")
    took = time.perf_counter() - t
    assert not w.runner.running
    w.deleteLater()
    return took


def main() -> int:
    app = QApplication.instance() or QApplication([])
    best = min(close_during_exact_render() for _ in range(3))
    app.processEvents()
    ok = best < BOUND_S
    print("| what | best of 3 | bound |\n| --- | --- | --- |\n"
          f"| close during an exact render of 40 000 edges | {best:.2f} s | {BOUND_S:.0f} s"
          f"{'' if ok else ' (over)'} |")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
