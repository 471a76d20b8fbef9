"""The Qt binding survives the calls a canvas makes.

PySide6-Essentials 6.12.0 on Python 3.11 drops a reference to None on every call
that returns None; after a few thousand of them the interpreter aborts with
"Fatal Python error: none_dealloc" (Python 3.12+ hides it: None is immortal there).
A repaint or a rotate click makes that many calls, so the app would die within
seconds.  pyproject.toml pins it away; this test catches a pin that lets it back in.
It runs in a subprocess because the failure kills the interpreter, pytest included.
"""

import os
import subprocess
import sys
import textwrap

import PySide6
import pytest

CALLS = 100_000

SCRIPT = textwrap.dedent(f"""
    import sys
    from PySide6.QtCore import QLineF, QPointF, QRectF
    from PySide6.QtGui import QColor, QImage, QPainter, QPainterPath, QPen
    from PySide6.QtWidgets import QApplication, QGraphicsScene

    app = QApplication([])
    image = QImage(64, 64, QImage.Format.Format_ARGB32)
    painter = QPainter(image)
    pen = QPen(QColor("darkseagreen"), 0.6)
    path = QPainterPath()
    scene = QGraphicsScene()
    line = scene.addLine(QLineF(0, 0, 1, 1), pen)
    n = 0
    while n < {CALLS}:
        # Each of these returns None.
        path.moveTo(n % 50, 1.0)
        path.lineTo(2.0, n % 30)
        painter.setPen(pen)
        painter.drawLine(QLineF(0, 0, n % 64, 5))
        line.setPos(n % 7, 1.0)
        line.setLine(QLineF(0, 0, 2, n % 9))
        pen.setWidthF(0.5 + (n % 3))
        image.setPixel(1, 1, 0xFF00FF00)
        if n % 1000 == 0:
            path = QPainterPath()     # keep the path small
            scene.addLine(QLineF(0, 0, 1, 1), pen)
        n += 8                        # eight None-returning calls per pass
    painter.end()
    print("ok", len(scene.items()))
""")


@pytest.mark.slow
def test_none_returning_calls_do_not_abort_the_interpreter(tmp_path):
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    proc = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                          timeout=120, cwd=tmp_path, env=env)
    assert proc.returncode == 0, (
        f"PySide6 {PySide6.__version__} on Python {sys.version.split()[0]} died after "
        f"None-returning calls (exit {proc.returncode}):\n{proc.stderr[-2000:]}")
    assert proc.stdout.split()[0] == "ok"
    assert int(proc.stdout.split()[1]) == 1 + CALLS // 1000
