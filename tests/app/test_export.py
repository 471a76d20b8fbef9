"""Exports: true-scale SVG and PDF, PNG at 254 dpi, written atomically."""

import math
import os
import re
import shutil
import subprocess
import zlib
from xml.etree import ElementTree

import numpy as np
import pytest
from PySide6.QtCore import QRectF
from PySide6.QtGui import QColor, QImage, QPainter
from PySide6.QtSvg import QSvgRenderer

import durer_core as dc
from app import export as export_module
from app import style
from app.export import export_picture
from app.graphpaper import GraphPaper

MM_PER_PT = 25.4 / 72


@pytest.fixture
def export_paper(qtbot):
    p = GraphPaper()
    qtbot.addWidget(p)
    p.resize(300, 200)            # the export does not depend on the window
    m = dc.cube()
    p.show_drawing(dc.render(m, dc.View()), m)
    p.zoom_by(3.7)                # ... nor on its zoom
    return p


def _close(c: QColor, ref: QColor, tol=40) -> bool:
    return max(abs(c.red() - ref.red()), abs(c.green() - ref.green()),
               abs(c.blue() - ref.blue())) <= tol


def _assert_cube_pixels(img: QImage, rect: QRectF, px_per_mm: float):
    """The cube's edges and dots where the core puts them, at px_per_mm with the
    export's top-left corner at the rect's (left, top in y-up terms)."""
    d = dc.render(dc.cube(), dc.View())

    def at(x, y):
        return img.pixelColor(math.floor((x - rect.left()) * px_per_mm),
                              math.floor((rect.bottom() - y) * px_per_mm))

    for a, b in d.segments:
        assert _close(at((a[0] + b[0]) / 2, (a[1] + b[1]) / 2), style.SEGMENT_COLOR)
    for x, y in d.dots:
        assert _close(at(x, y), style.DOT_FILL)
    assert _close(at(47.5, 52.5), style.PAPER, tol=20)


def test_svg_is_at_true_scale(export_paper, tmp_path):
    path = tmp_path / "cube.svg"
    export_picture(export_paper, str(path))
    root = ElementTree.parse(path).getroot()
    r = export_paper.picture_rect()
    w_mm = float(re.fullmatch(r"([\d.]+)mm", root.get("width")).group(1))
    h_mm = float(re.fullmatch(r"([\d.]+)mm", root.get("height")).group(1))
    assert w_mm == pytest.approx(r.width(), abs=0.2)
    assert h_mm == pytest.approx(r.height(), abs=0.2)
    vb = [float(v) for v in root.get("viewBox").split()]
    assert vb[2] / w_mm == pytest.approx(10) and vb[3] / h_mm == pytest.approx(10)
    # Draw the SVG back at its own 10 units per mm: the cube is where it belongs.
    renderer = QSvgRenderer(str(path))
    assert renderer.isValid()
    img = QImage(round(vb[2]), round(vb[3]), QImage.Format.Format_ARGB32)
    img.fill(0xFFFFFFFF)
    painter = QPainter(img)
    renderer.render(painter)
    painter.end()
    _assert_cube_pixels(img, r, 10.0)


def _pdf_pages(data: bytes):
    return re.findall(rb"/MediaBox\s*\[\s*([\d.\s-]+)\]", data)


def test_pdf_is_one_page_at_true_scale(export_paper, tmp_path):
    path = tmp_path / "cube.pdf"
    export_picture(export_paper, str(path))
    data = path.read_bytes()
    assert data.startswith(b"%PDF")
    boxes = _pdf_pages(data)
    assert len(boxes) == 1
    x0, y0, x1, y1 = (float(v) for v in boxes[0].split())
    r = export_paper.picture_rect()
    assert (x1 - x0) * MM_PER_PT == pytest.approx(r.width(), abs=0.5)
    assert (y1 - y0) * MM_PER_PT == pytest.approx(r.height(), abs=0.5)
    # The page's content maps device pixels to points and the scene's mm to device
    # pixels; together 1 scene mm must be 1 mm on the page.
    streams = []
    for m in re.finditer(rb"stream\r?\n(.*?)endstream", data, re.S):
        try:
            streams.append(zlib.decompress(m.group(1)))
        except zlib.error:
            pass
    page = next(s for s in streams if b" cm" in s)
    cms = re.findall(rb"([-\d.]+) 0 0 ([-\d.]+) [-\d.]+ [-\d.]+ cm", page)
    pt_per_px = float(cms[0][0])
    px_per_mm = float(cms[1][0])
    assert pt_per_px * px_per_mm * MM_PER_PT == pytest.approx(1.0, rel=1e-6)


@pytest.mark.slow
def test_png_is_254_dpi_and_shows_the_cube(export_paper, tmp_path):
    path = tmp_path / "cube.png"
    export_picture(export_paper, str(path))
    img = QImage(str(path))
    assert not img.isNull()
    r = export_paper.picture_rect()
    assert (img.width(), img.height()) == (round(r.width() * 10), round(r.height() * 10))
    assert img.dotsPerMeterX() == img.dotsPerMeterY() == 10000       # 254 dpi
    _assert_cube_pixels(img, r, 10.0)


@pytest.mark.slow
def test_a_huge_picture_is_a_smaller_png_that_still_says_its_size(export_paper, tmp_path,
                                                                  monkeypatch):
    monkeypatch.setattr(export_module, "MAX_PNG_PX", 1500)      # keeps the test quick
    m = dc.cube()
    export_paper.show_drawing(dc.render(m, dc.View(scale=300)), m)
    path = tmp_path / "big.png"
    export_picture(export_paper, str(path))
    img = QImage(str(path))
    assert max(img.width(), img.height()) == 1500
    # Its recorded resolution still gives the picture's size in mm.
    assert img.width() / img.dotsPerMeterX() * 1000 == pytest.approx(
        export_paper.picture_rect().width(), rel=1e-3)


def test_hidden_dots_stay_hidden_in_the_export(export_paper, tmp_path):
    export_paper.set_dots_visible(False)
    path = tmp_path / "no-dots.png"
    export_picture(export_paper, str(path))
    img = QImage(str(path))
    r = export_paper.picture_rect()
    # The middle of vertex 0's dot shows the segments that meet there instead.
    c = img.pixelColor(math.floor((70 - r.left()) * 10), math.floor((r.bottom() - 30) * 10))
    assert _close(c, style.SEGMENT_COLOR) and not _close(c, style.DOT_FILL)


@pytest.mark.parametrize("name", ["UPPER.PNG", "Mixed.Svg", "x.PdF"])
def test_the_extension_is_case_insensitive(export_paper, tmp_path, name):
    export_picture(export_paper, str(tmp_path / name))
    assert (tmp_path / name).stat().st_size > 1000


@pytest.mark.parametrize("name", ["cube.jpg", "cube", "cube.png.txt"])
def test_an_unknown_extension_names_the_known_ones(export_paper, tmp_path, name):
    with pytest.raises(ValueError) as info:
        export_picture(export_paper, str(tmp_path / name))
    assert all(ext in str(info.value) for ext in (".png", ".svg", ".pdf"))
    assert list(tmp_path.iterdir()) == []


def test_the_file_gets_ordinary_permissions(export_paper, tmp_path):
    umask = os.umask(0o022)
    try:
        export_picture(export_paper, str(tmp_path / "p.svg"))
    finally:
        os.umask(umask)
    assert (tmp_path / "p.svg").stat().st_mode & 0o777 == 0o644


def _old_file(tmp_path, name):
    old = tmp_path / name
    old.write_bytes(b"the previous export")
    return old


@pytest.mark.parametrize("name", ["a.png", "a.svg", "a.pdf"])
def test_a_failed_replace_leaves_the_old_file_and_no_litter(export_paper, tmp_path, monkeypatch,
                                                            name):
    old = _old_file(tmp_path, name)

    def fail(src, dst):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(export_module.os, "replace", fail)
    with pytest.raises(OSError):
        export_picture(export_paper, str(old))
    assert old.read_bytes() == b"the previous export"
    assert [p.name for p in tmp_path.iterdir()] == [name]


def test_a_failed_png_encode_leaves_the_old_file(export_paper, tmp_path, monkeypatch):
    old = _old_file(tmp_path, "a.png")
    monkeypatch.setattr(export_module.QImage, "save", lambda self, *a: False)
    with pytest.raises(OSError, match="PNG"):
        export_picture(export_paper, str(old))
    assert old.read_bytes() == b"the previous export"
    assert [p.name for p in tmp_path.iterdir()] == ["a.png"]


def test_painting_that_raises_leaves_the_old_file(export_paper, tmp_path, monkeypatch):
    old = _old_file(tmp_path, "a.svg")

    def boom(*args):
        raise RuntimeError("painting went wrong")

    monkeypatch.setattr(export_module, "paint_paper", boom)
    with pytest.raises(RuntimeError):
        export_picture(export_paper, str(old))
    assert old.read_bytes() == b"the previous export"
    assert [p.name for p in tmp_path.iterdir()] == ["a.svg"]


def test_a_missing_folder_is_an_oserror(export_paper, tmp_path):
    with pytest.raises(OSError):
        export_picture(export_paper, str(tmp_path / "no" / "such" / "dir" / "a.png"))


# -- issue 10: the SVG looks the same outside Qt ------------------------------------------
def _pixels(path) -> np.ndarray:
    img = QImage(str(path)).convertToFormat(QImage.Format.Format_RGB888)
    rows = [np.frombuffer(img.constScanLine(y), np.uint8, img.width() * 3)
            for y in range(img.height())]
    return np.array(rows, dtype=float).reshape(img.height(), img.width(), 3)


def test_svg_strokes_have_real_widths_not_non_scaling_ones(export_paper, tmp_path):
    out = tmp_path / "p.svg"
    export_picture(export_paper, str(out))
    text = out.read_text(encoding="utf-8")
    assert "non-scaling-stroke" not in text
    # the grid's 0.12 mm hairlines: 0.12 units in a group drawn at 10 units per mm
    widths = set(re.findall(r'stroke="#78a5cd"[^>]*stroke-width="([^"]*)"[^>]*'
                            r'transform="matrix\(10,0,0,-10,', text))
    assert widths == {"0.12"}


def test_real_stroke_widths_leaves_scaling_strokes_alone():
    svg = ('<g stroke-width="1.2" transform="matrix(10,0,0,-10,1,2)">\n'
           '<polyline vector-effect="non-scaling-stroke" points="0,0 1,1"/>\n</g>\n'
           '<g stroke-width="0.6" transform="matrix(10,0,0,-10,1,2)">\n'
           '<polyline vector-effect="none" points="0,0 1,1"/>\n</g>\n')
    out = export_module.real_stroke_widths(svg)
    assert 'stroke-width="0.12"' in out and 'stroke-width="0.6"' in out
    assert "non-scaling" not in out and 'vector-effect="none"' in out


@pytest.mark.slow
def test_svg_rendered_by_librsvg_looks_like_the_png_export(export_paper, tmp_path):
    rsvg = shutil.which("rsvg-convert")
    if rsvg is None:
        why = "rsvg-convert not installed (apt-get install librsvg2-bin)"
        if os.environ.get("CI"):
            pytest.fail(f"{why}; CI must compare the SVG with librsvg")
        pytest.skip(why)
    export_picture(export_paper, str(tmp_path / "p.svg"))
    export_picture(export_paper, str(tmp_path / "p.png"))
    subprocess.run([rsvg, "--dpi-x", "254", "--dpi-y", "254", "--background-color",
                    "white", "-o", str(tmp_path / "r.png"), str(tmp_path / "p.svg")],
                   check=True, timeout=60)
    png, svg = _pixels(tmp_path / "p.png"), _pixels(tmp_path / "r.png")
    assert svg.shape == png.shape == (1280, 1280, 3)             # 128 mm at 10 px per mm
    # the same picture: hairlines were ~10x too thick and dots dark rings before
    assert np.abs(svg - png).mean() / 255 < 0.03
    # a dot's centre is plum in both, not the outline's dark magenta
    x, y = dc.render(dc.cube(), dc.View()).dots[0]
    px = (round((x + 14) * 10), round((114 - y) * 10))
    for img in (png, svg):
        r, g, b = img[px[1], px[0]]
        assert abs(r - style.DOT_FILL.red()) < 30 and abs(b - style.DOT_FILL.blue()) < 30


@pytest.mark.parametrize("width, cosmetic", [(0.1, False), (0.45, False), (0.6, False),
                                             (2.0, False), (0.0, True), (1.0, True),
                                             (1.5, True)])
def test_svg_dashes_are_the_pens_pattern_times_the_width_written(qapp, width, cosmetic):
    # QSvgGenerator multiplies a pen's pattern by its width unless the width rounds to
    # 0 (then it writes the pattern as it is); a cosmetic pen's in pixels of a group
    # whose width the export divides by its scale: each way, dashes / width = pattern
    from PySide6.QtCore import QBuffer, QLineF, QSize
    from PySide6.QtGui import QColor, QPainter, QPen
    from PySide6.QtSvg import QSvgGenerator

    from app.export import real_stroke_widths
    buf = QBuffer()
    buf.open(QBuffer.OpenModeFlag.WriteOnly)
    gen = QSvgGenerator()
    gen.setOutputDevice(buf)
    gen.setSize(QSize(100, 100))
    painter = QPainter(gen)
    painter.scale(10, 10)
    pen = QPen(QColor("red"), width)
    pen.setCosmetic(cosmetic)
    pen.setDashPattern([3.0, 1.5])
    painter.setPen(pen)
    painter.drawLine(QLineF(0, 0, 5, 5))
    painter.end()
    svg = real_stroke_widths(bytes(buf.data().data()).decode())
    groups = re.findall(r'<g\b[^>]*stroke-dasharray="([^"]+)"[^>]*stroke-width="([^"]+)"',
                        svg)
    assert len(groups) == 1
    dashes, written = groups[0]
    assert [float(x) / float(written) for x in dashes.split(",")] == \
        pytest.approx([3.0, 1.5], rel=1e-4)
