"""The haloed layer leaves out the segments no pixel shows (app/components/buried.py):
the bounds on Qt's raster engine its proof rests on, checked against Qt itself, and
the layer's pixels with and without it, bit for bit."""

import numpy as np
import pytest
import shiboken6
from PySide6.QtCore import QLineF, Qt
from PySide6.QtGui import QColor, QImage, QPainter, QPen, QTransform

import durer_core as dc
from app import layers, style
from app.components import buried
from app.graphpaper import GraphPaper

from ..scenes import generate

#: The window's Fit scale at 1200 x 900 (px per mm) and an offset off the pixel grid.
SCALE, DX, DY = 6.3046875, 37.25, 680.5
SIZE = 64


def _to_mm(p):
    """Pixels (n, 2) -> scene mm under (SCALE, DX, -SCALE, DY)."""
    p = np.asarray(p, np.float64)
    return np.stack([(p[:, 0] - DX) / SCALE, (p[:, 1] - DY) / -SCALE], axis=1)


def _qt_pixels(segments_mm: np.ndarray, pen: QPen, aa: bool, one_call: bool = True) -> np.ndarray:
    """(SIZE, SIZE) uint32: what Qt paints of these segments on a transparent image."""
    img = QImage(SIZE, SIZE, QImage.Format.Format_ARGB32_Premultiplied)
    img.fill(0)
    p = QPainter(img)
    p.setRenderHint(QPainter.RenderHint.Antialiasing, aa)
    p.setWorldTransform(QTransform(SCALE, 0, 0, -SCALE, DX, DY))
    p.setPen(pen)
    a = np.ascontiguousarray(segments_mm, np.float64)
    if one_call:
        p.drawLines(shiboken6.wrapInstance(a.ctypes.data, QLineF), len(a))
    else:
        for i in range(len(a)):
            p.drawLines(shiboken6.wrapInstance(a.ctypes.data + 32 * i, QLineF), 1)
    p.end()
    return np.frombuffer(img.constBits(), np.uint32, count=SIZE * SIZE).reshape(SIZE, SIZE).copy()


def _random_segment(rng, trial, longest=24.0):
    """Device-pixel ends of a random segment inside the small image (axis-parallel and
    diagonal ones now and then, and a few of length 0)."""
    c = rng.uniform(16, SIZE - 16, 2)
    angle = rng.uniform(0, 2 * np.pi) if trial % 7 else rng.choice([0, np.pi / 2, np.pi / 4, np.pi])
    length = 0.0 if trial % 41 == 0 else rng.uniform(0, longest)
    d = 0.5 * length * np.array([np.cos(angle), np.sin(angle)])
    return np.array([c - d, c + d])


def _distance_to_segment(a, b):
    """(SIZE, SIZE): each pixel centre's distance to the segment a-b (pixels)."""
    yy, xx = np.mgrid[0:SIZE, 0:SIZE] + 0.5
    d = b - a
    n2 = float(d @ d)
    t = np.clip(((xx - a[0]) * d[0] + (yy - a[1]) * d[1]) / n2, 0, 1) if n2 > 0 else 0 * xx
    return np.hypot(xx - (a[0] + t * d[0]), yy - (a[1] + t * d[1]))


def test_a_halos_sure_pixels_are_pixels_qt_covers(qapp):
    rng = np.random.default_rng(0)
    for trial in range(1000):
        half = float(rng.choice([buried.MIN_HALO_PX / 2, 1.5, 1.5, 2.2, 4.0]))
        ends = _random_segment(rng, trial)
        mm = _to_mm(ends)
        pen = QPen(QColor(255, 255, 255), 2 * half / SCALE)
        pen.setCapStyle(Qt.PenCapStyle.FlatCap)
        covered = _qt_pixels(mm[None], pen, aa=False) != 0
        w2 = SIZE + (1 << buried.LEVELS)
        later = np.full(w2 * w2, -1, np.int16)
        buried._sure(mm[None], 0, 1, SCALE, DX, -SCALE, DY, SIZE, SIZE, w2, later,
                     w2 * w2 - 1)
        sure = later.reshape(w2, w2)[:SIZE, :SIZE] >= 0
        assert not (sure & ~covered).any(), (trial, ends.tolist(), half)


@pytest.mark.parametrize("aa", [True, False])
def test_a_thin_line_touches_only_pixels_within_its_reach(qapp, aa):
    rng = np.random.default_rng(1)
    pen = QPen(style.SEGMENT_LIGHT, 1.0)
    pen.setCosmetic(True)
    pen.setCapStyle(Qt.PenCapStyle.FlatCap)
    farthest = 0.0
    for trial in range(1000):
        a, b = _random_segment(rng, trial)
        touched = _qt_pixels(_to_mm([a, b])[None], pen, aa) != 0
        if touched.any():
            farthest = max(farthest, float(_distance_to_segment(a, b)[touched].max()))
    # a margin of half a pixel: Qt's are 1.40 (antialiased) and 0.89 px (aliased)
    assert farthest <= layers.LINE_REACH_PX - 0.5
    # the halo lies within its segment's reach too (a part of it, widened by its half)
    assert 1.5 <= layers.LINE_REACH_PX


def test_antialiased_thin_lines_in_one_call_are_each_as_if_alone(qapp):
    """What leaving lines out of a call needs: an antialiased cosmetic line's pixels do
    not depend on the line before it (an aliased one's do: it skips its first pixel
    when the one before ended there, which is why the fast look is not culled)."""
    rng = np.random.default_rng(2)
    pen = QPen(style.SEGMENT_LIGHT, 1.0)
    pen.setCosmetic(True)
    pen.setCapStyle(Qt.PenCapStyle.FlatCap)
    aliased_differs = False
    for _ in range(200):
        p = [rng.uniform(16, SIZE - 16, 2)]
        for _ in range(6):
            p.append(np.clip(p[-1] + rng.uniform(-4, 4, 2), 2, SIZE - 2))
        mm = _to_mm(np.array(p))
        chain = np.stack([mm[:-1], mm[1:]], axis=1)
        assert (_qt_pixels(chain, pen, True) == _qt_pixels(chain, pen, True, one_call=False)).all()
        aliased_differs |= bool((_qt_pixels(chain, pen, False)
                                 != _qt_pixels(chain, pen, False, one_call=False)).any())
    assert aliased_differs


# -- the layer, with and without ------------------------------------------------------

def _strands(rng, count: int, points: int = 12) -> dc.Model:
    """Random smooth strands before the eye, a model of polylines."""
    t = np.linspace(0, 1, points)[None, :, None]
    start = rng.uniform(-0.8, 0.8, (count, 1, 3))
    turn = rng.normal(0, 0.4, (count, 1, 3))
    p = start + turn * t + rng.normal(0, 0.2, (count, 1, 3)) * np.sin(3 * t)
    p[..., 2] += 3.0
    first = np.arange(count)[:, None] * points
    step = np.arange(points - 1)[None, :]
    edges = np.stack([(first + step).ravel(), (first + step + 1).ravel()], axis=1)
    return dc.Model(p.reshape(-1, 3), edges, name="strands")


@pytest.fixture
def haloed_paper(qtbot):
    p = GraphPaper()
    qtbot.addWidget(p)
    p.resize(700, 560)
    p.show()
    qtbot.waitExposed(p)
    p.set_halo(True)
    return p


def _drawing(seg: np.ndarray, mid: np.ndarray) -> dc.Drawing:
    """A Drawing of `seg` (k, 2, 2) mm, no dots, with these midpoint depths."""
    k = len(seg)
    return dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), seg, np.arange(k),
                      np.zeros((k, 2), bool),
                      depths=(np.zeros(0), np.stack([mid, mid], axis=1), mid))


def _layer(paper, bury_from: int, monkeypatch) -> bytes:
    """The haloed layer's pixels as painted on screen, culling from bury_from segments."""
    monkeypatch.setattr(layers, "BURY_FROM", bury_from)
    layer = paper.layer
    layer._halo_image = None
    paper.viewport().repaint()
    return bytes(layer._halo_image[2].constBits())


def _scene(name: str) -> dc.Model:
    if name == "bowl":
        return generate.bowl(150_000)
    if name == "grid":
        return generate.grid(60_000)
    return _strands(np.random.default_rng(int(name[-1])), 6000)


@pytest.mark.parametrize("name", [pytest.param("bowl", marks=pytest.mark.slow), "grid",
                                  pytest.param("strands0", marks=pytest.mark.slow),
                                  pytest.param("strands1", marks=pytest.mark.slow)])
def test_the_culled_layer_is_the_full_one_bit_for_bit(haloed_paper, monkeypatch, name):
    model = _scene(name)
    strokes = []
    draw_runs = layers.ArrayLayer._draw_runs

    def counting(painter, pen, halo_pen, halos, hb, lines, lb):
        strokes.append(len(lines))
        draw_runs(painter, pen, halo_pen, halos, hb, lines, lb)
    monkeypatch.setattr(layers.ArrayLayer, "_draw_runs", staticmethod(counting))
    for turn, zoom in ((0.0, 1.0), (0.4, 1.0), (0.0, 3.0), (0.0, 0.4)):
        d = dc.render(model.rotated("xy", turn))
        haloed_paper.show_drawing(d, model)
        haloed_paper.fit_picture()
        haloed_paper.scale(zoom, zoom)
        strokes.clear()
        full = _layer(haloed_paper, 10**12, monkeypatch)
        assert not strokes
        culled = _layer(haloed_paper, 0, monkeypatch)
        assert culled == full, (name, turn, zoom)
        if name == "bowl" and zoom == 1.0:      # dense at Fit: most segments left out
            assert strokes and strokes[0] < len(d.segments) / 2, strokes


def test_a_thin_picture_is_drawn_whole(haloed_paper, monkeypatch):
    """Few halos cover a pixel (the grid seen whole has none): nothing to leave out, and
    the sure pixels' count says so before any segment is tested."""
    seg = np.array([[[10.0 + i, 10.0], [10.0 + i, 90.0]] for i in range(0, 80, 8)])
    haloed_paper.show_drawing(_drawing(seg, np.arange(len(seg), dtype=float)), dc.cube())
    haloed_paper.fit_picture()
    called = []
    monkeypatch.setattr(layers.ArrayLayer, "_draw_runs",
                        staticmethod(lambda *a: called.append(a)))
    _layer(haloed_paper, 0, monkeypatch)
    assert not called


def test_only_the_halos_of_later_slices_bury(qapp):
    """A short segment inside a band of forty long halos is buried when it is drawn
    before them, not when it is drawn after: the halos of the slices before it erase
    nothing of it (one segment a slice)."""
    band = np.array([[[6.0, 10.5 + i], [58.0, 10.5 + i]] for i in range(40)])
    short = np.array([[[30.0, 30.0], [34.0, 30.0]]])
    for first in (True, False):
        seg = np.concatenate([short, band] if first else [band, short])
        mm = np.ascontiguousarray(_to_mm(seg.reshape(-1, 2)).reshape(-1, 2, 2))
        got = buried.buried(mm, mm, 1, (SIZE, SIZE), (SCALE, DX, -SCALE, DY), 1.5, 2.0)
        assert got[0 if first else -1] == first
    # a reach less than the halo's half-width is not a case the proof covers
    assert not buried.buried(mm, mm, 1, (SIZE, SIZE), (SCALE, DX, -SCALE, DY), 3.0, 2.0).any()
