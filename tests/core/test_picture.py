"""The core's objects as pictures for Jupyter: SVG of a Drawing, PNG of Squares."""

import re
import shutil
import struct
import subprocess
import xml.etree.ElementTree as ET
import zlib

import numpy as np
import pytest

import durer_core as dc
from durer_core.picture import FRAME_GREY, drawing_svg, squares_png

SVG = "{http://www.w3.org/2000/svg}"


def _turned_cube():
    return dc.cube().rotated("xz", 0.4).rotated("yz", 0.3)


def _path_points(element) -> np.ndarray:
    """(n, 2, 2): the M x y L x y pairs of one <path>."""
    nums = [float(v) for v in re.findall(r"-?\d+(?:\.\d+)?", element.get("d"))]
    return np.array(nums).reshape(-1, 2, 2)


def _classed(root, name):
    return [e for e in root.iter(f"{SVG}path") if e.get("class") == name]


def test_a_drawing_shows_its_segments_and_dots_at_true_scale():
    d = dc.render(_turned_cube(), dc.View())
    root = ET.fromstring(d._repr_svg_())
    # the square plus 14 mm on every side, in mm, as Export makes it
    assert root.get("width") == "128mm" and root.get("height") == "128mm"
    assert root.get("viewBox") == "-14 -14 128 128"
    (path,) = _classed(root, "segments")
    drawn = _path_points(path)
    # SVG's y runs down: a picture point (X, Y) is at (X, scale - Y), to 0.001 mm
    expected = d.segments.copy()
    expected[..., 1] = d.scale - expected[..., 1]
    np.testing.assert_allclose(drawn, expected, atol=5e-4)
    circles = list(root.iter(f"{SVG}circle"))
    centres = np.array([[float(c.get("cx")), float(c.get("cy"))] for c in circles])
    np.testing.assert_allclose(centres, np.c_[d.dots[:, 0], d.scale - d.dots[:, 1]], atol=5e-4)
    assert {c.get("r") for c in circles} == {"1.5"}
    assert path.get("stroke-width") == "0.6"


def test_a_big_picture_draws_an_even_subset_and_says_so():
    rng = np.random.default_rng(3)
    n = 1000
    segs = rng.uniform(0, 100, (n, 2, 2))
    d = dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), segs, np.arange(n),
                   np.zeros((n, 2), bool))
    root = ET.fromstring(drawing_svg(d, max_items=100))
    (path,) = _classed(root, "segments")
    drawn = _path_points(path)
    assert len(drawn) == 100
    # the first and the last are kept, and the rest spread between them
    np.testing.assert_allclose(drawn[0, :, 0], segs[0, :, 0], atol=5e-4)
    np.testing.assert_allclose(drawn[-1, :, 0], segs[-1, :, 0], atol=5e-4)
    (caption,) = [t for t in root.iter(f"{SVG}text") if t.get("class") == "caption"]
    assert caption.text == "showing 100 of 1,000 segments"
    # below the limit, no caption
    small = ET.fromstring(drawing_svg(d, max_items=1000))
    assert not [t for t in small.iter(f"{SVG}text") if t.get("class") == "caption"]


def test_nothing_non_finite_reaches_the_picture():
    segs = np.array([[[1.0, 2.0], [3.0, 4.0]], [[np.nan, 0.0], [1.0, 1.0]]])
    d = dc.Drawing(np.array([[np.inf, 1.0], [5.0, 5.0]]), np.arange(2), segs, np.arange(2),
                   np.zeros((2, 2), bool))
    svg = drawing_svg(d)
    assert "nan" not in svg.lower() and "inf" not in svg.lower()
    root = ET.fromstring(svg)
    assert len(_path_points(_classed(root, "segments")[0])) == 1
    assert len(list(root.iter(f"{SVG}circle"))) == 1


def test_an_empty_drawing_is_the_paper_alone():
    d = dc.render(dc.cube().translated((0.0, 0.0, -50.0)), dc.View())
    root = ET.fromstring(d._repr_svg_())
    assert not _classed(root, "segments") and not list(root.iter(f"{SVG}circle"))
    assert any(r.get("width") == "100" for r in root.iter(f"{SVG}rect"))   # the square


def test_a_bigger_picture_is_the_book_figure_enlarged():
    view = dc.View(scale=1000.0)
    root = ET.fromstring(dc.render(_turned_cube(), view)._repr_svg_())
    assert root.get("width") == "1280mm"
    assert _classed(root, "segments")[0].get("stroke-width") == "6"
    assert {c.get("r") for c in root.iter(f"{SVG}circle")} == {"15"}


def test_visible_lines_draw_the_hidden_pieces_dashed_under_the_visible_ones():
    lines = dc.visible_lines(_turned_cube(), dc.View())
    root = ET.fromstring(lines._repr_svg_())
    (hidden,) = _classed(root, "hidden")
    (visible,) = _classed(root, "segments")
    assert hidden.get("stroke-dasharray")
    assert len(_path_points(hidden)) == len(lines.hidden.segments) > 0
    assert len(_path_points(visible)) == len(lines.visible.segments)
    paths = list(root.iter(f"{SVG}path"))
    assert paths.index(hidden) < paths.index(visible)
    # the hidden vertex has no dot
    assert len(list(root.iter(f"{SVG}circle"))) == len(lines.visible.dots) == 7


def _read_png(data: bytes) -> np.ndarray:
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, chunks = 8, {}
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind, body = data[pos + 4:pos + 8], data[pos + 8:pos + 8 + n]
        (crc,) = struct.unpack(">I", data[pos + 8 + n:pos + 12 + n])
        assert crc == zlib.crc32(kind + body) & 0xFFFFFFFF
        chunks.setdefault(kind, b"")
        chunks[kind] += body
        pos += 12 + n
    w, h, depth, colour = struct.unpack(">IIBB", chunks[b"IHDR"][:10])
    assert (depth, colour) == (8, 0)
    rows = np.frombuffer(zlib.decompress(chunks[b"IDAT"]), np.uint8).reshape(h, w + 1)
    assert not rows[:, 0].any()
    return rows[:, 1:]


def test_squares_show_as_a_png_with_the_top_row_first():
    sq = dc.render_squares(_turned_cube(), dc.View(), n=20)
    framed = _read_png(sq._repr_png_())
    assert framed.shape == (402, 402)          # 20 px a square, in a 1 px frame
    inner = np.ones(framed.shape, bool)
    inner[1:-1, 1:-1] = False
    assert (framed[inner] == FRAME_GREY).all()
    pixels = framed[1:-1, 1:-1]
    blocks = pixels[::20, ::20]
    np.testing.assert_array_equal(blocks, np.rint(sq.grey[::-1] * 255).astype(np.uint8))
    assert (pixels.reshape(20, 20, 20, 20) == blocks[:, None, :, None]).all()


def test_a_large_n_keeps_one_pixel_a_square():
    sq = dc.render_squares(_turned_cube(), dc.View(), n=500)
    assert _read_png(squares_png(sq)).shape == (502, 502)


@pytest.mark.skipif(shutil.which("rsvg-convert") is None, reason="needs librsvg's rsvg-convert")
def test_librsvg_draws_the_segments_green(tmp_path):
    d = dc.render(_turned_cube(), dc.View())
    (tmp_path / "d.svg").write_text(d._repr_svg_())
    subprocess.run(["rsvg-convert", "-w", "1280", str(tmp_path / "d.svg"),
                    "-o", str(tmp_path / "d.png")], check=True)
    from PySide6.QtGui import QImage  # reading the PNG only; the core never does
    image = QImage(str(tmp_path / "d.png"))
    # the midpoint of a visible segment, 10 px per mm, origin 14 mm in
    (x0, y0), (x1, y1) = d.segments[0]
    px = round((14 + (x0 + x1) / 2) * 10)
    py = round((14 + d.scale - (y0 + y1) / 2) * 10)
    c = image.pixelColor(px, py)
    assert (c.red(), c.green(), c.blue()) == (143, 188, 143)      # darkseagreen
