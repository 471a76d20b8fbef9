"""The graph-paper method's squares in an SVG: each square one flat colour in a
viewer that smooths images (librsvg, Chrome), as in the PNG, not a blur across it."""

import os
import shutil
import subprocess

import numpy as np
import pytest
from PySide6.QtGui import QImage

import durer_core as dc
from app.components.controller import Controller
from app.window import MainWindow


def _pixels(path) -> np.ndarray:
    img = QImage(str(path)).convertToFormat(QImage.Format.Format_RGB888)
    rows = [np.frombuffer(img.constScanLine(y), np.uint8, img.width() * 3)
            for y in range(img.height())]
    return np.array(rows, dtype=float).reshape(img.height(), img.width(), 3)


@pytest.mark.slow
def test_the_squares_of_an_svg_are_flat_in_a_smoothing_viewer(qtbot, tmp_path):
    from app.snapshot import snapshot
    rsvg = shutil.which("rsvg-convert")
    if rsvg is None:
        why = "rsvg-convert not installed (apt-get install librsvg2-bin)"
        if os.environ.get("CI"):
            pytest.fail(f"{why}; CI must compare the SVG snapshot with librsvg")
        pytest.skip(why)
    spot = os.path.join(os.path.dirname(__file__), "..", "..", "models", "spot.obj")
    c = Controller(dc.load_model(spot))
    assert c.set_option("squares", True) and c.set_squares_n(24)
    assert c.set_option("dots", False) and c.set_option("segments", False)
    w = MainWindow(c, persist=False)
    qtbot.addWidget(w)
    snapshot(w, str(tmp_path / "s.svg"))
    snapshot(w, str(tmp_path / "s.png"))
    subprocess.run([rsvg, "--background-color", "white", "-o", str(tmp_path / "r.png"),
                    str(tmp_path / "s.svg")], check=True, timeout=60)
    png, svg = _pixels(tmp_path / "s.png"), _pixels(tmp_path / "r.png")
    assert svg.shape == png.shape
    # the squares' pixels: grey (the paper is near-white, its lines blue), with a
    # margin of 3 px from any other colour, so the drawing of the lines does not count
    grey = (png.max(axis=2) - png.min(axis=2) < 10) & (png.mean(axis=2) < 225)
    inner = grey.copy()
    for dy in range(-3, 4):
        for dx in range(-3, 4):
            inner &= np.roll(np.roll(grey, dy, axis=0), dx, axis=1)
    assert inner.sum() > 10_000
    off = np.abs(svg - png).max(axis=2)[inner]
    # smoothed, a 24 x 24 image stretched over 100 mm blurred every square's edges
    assert (off > 40).mean() < 0.02, (off > 40).mean()
