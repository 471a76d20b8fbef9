"""--snapshot x.svg and x.pdf: written as Export writes them."""

from __future__ import annotations

import pytest

from app.window import MainWindow


# -- --snapshot x.svg --------------------------------------------------------------------
def _pixels(path):
    import numpy as np
    from PySide6.QtGui import QImage
    img = QImage(str(path)).convertToFormat(QImage.Format.Format_RGB888)
    rows = [np.frombuffer(img.constScanLine(y), np.uint8, img.width() * 3)
            for y in range(img.height())]
    return np.array(rows, dtype=float).reshape(img.height(), img.width(), 3)


@pytest.mark.slow
def test_an_svg_snapshot_is_written_as_export_writes_svg(qtbot, tmp_path):
    import os
    import re
    import shutil
    import subprocess

    import numpy as np

    from app.snapshot import snapshot
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    snapshot(w, str(tmp_path / "s.svg"))
    snapshot(w, str(tmp_path / "s.png"))
    text = (tmp_path / "s.svg").read_text(encoding="utf-8")
    assert "non-scaling-stroke" not in text
    # the paper is lines, not one bitmap of the view (icons and the menu bar are small)
    sizes = [(float(a), float(b)) for a, b in
             re.findall(r'<image\b[^>]*?width="([^"]*)" height="([^"]*)"', text)]
    assert sizes and max(a * b for a, b in sizes) <= 1200 * 30, sizes
    assert w.paper.cacheMode() == w.paper.CacheModeFlag.CacheBackground     # put back

    rsvg = shutil.which("rsvg-convert")
    if rsvg is None:
        why = "rsvg-convert not installed (apt-get install librsvg2-bin)"
        if os.environ.get("CI"):
            pytest.fail(f"{why}; CI must compare the SVG snapshot with librsvg")
        pytest.skip(why)
    subprocess.run([rsvg, "--background-color", "white", "-o", str(tmp_path / "r.png"),
                    str(tmp_path / "s.svg")], check=True, timeout=60)
    png, svg = _pixels(tmp_path / "s.png"), _pixels(tmp_path / "r.png")
    assert svg.shape == png.shape == (900, 1200, 3)

    def outline(img):
        """Pixels of the dots' dark magenta outline (the plum fill and the paper are
        light, the green segments have green)."""
        return int(((img[..., 1] < 60) & (img[..., 0] > 60) & (img[..., 2] > 60)).sum())
    # librsvg drew the hairline outlines as rings eight times as dark and wide
    assert abs(outline(svg) - outline(png)) <= 0.3 * outline(png), (outline(svg), outline(png))
    strong = (np.abs(svg - png).max(axis=2) > 64).mean()
    assert strong < 0.004, strong                     # the same picture, text and all


@pytest.mark.slow
def test_a_pdf_snapshot_has_the_paper_in_lines_too(qtbot, tmp_path):
    import re

    from app.snapshot import snapshot
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    snapshot(w, str(tmp_path / "s.pdf"))
    data = (tmp_path / "s.pdf").read_bytes()
    images = [(int(a), int(b)) for a, b in re.findall(rb"/Width (\d+)\s*/Height (\d+)", data)]
    assert images and max(a * b for a, b in images) <= 1200 * 30, images   # icons only
