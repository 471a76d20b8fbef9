"""Haloed lines on real pixels (Exercise 3.4): the nearer of two crossing segments cuts
the farther, a halo leaves the lines that share its ends alone, and the order of two
segments meeting only at a vertex changes no pixel."""

import math

import numpy as np
import pytest
from PySide6.QtCore import QPointF
from PySide6.QtGui import QColor, QImage

import durer_core as dc
from app import style
from app.graphpaper import GraphPaper

PX_PER_MM = 10.0


def drawing(segments, mid_depths):
    """A Drawing of `segments` (k, 2, 2) mm, no dots, with these midpoint depths."""
    seg = np.asarray(segments, dtype=np.float64)
    mid = np.asarray(mid_depths, dtype=np.float64)
    k = len(seg)
    return dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), seg, np.arange(k),
                      np.zeros((k, 2), bool),
                      depths=(np.zeros(0), np.stack([mid, mid], axis=1), mid))


@pytest.fixture
def halo_paper(qtbot):
    p = GraphPaper()
    qtbot.addWidget(p)
    p.resize(600, 600)
    p.show()
    qtbot.waitExposed(p)
    p.set_dots_visible(False)
    p.set_style("book")
    p.set_halo(True)
    p._set_px_per_mm(PX_PER_MM)
    p.centerOn(QPointF(50, 50))
    return p


def grab(paper, d) -> tuple[QImage, object]:
    paper.show_drawing(d, dc.cube())
    paper.viewport().repaint()
    img = paper.viewport().grab().toImage().convertToFormat(QImage.Format.Format_RGB32)
    return img, lambda x, y: paper.mapFromScene(QPointF(x, y))


def colour_at(img: QImage, pos) -> QColor:
    return QColor(img.pixel(pos.x(), pos.y()))


def is_ink(c: QColor) -> bool:
    ink = style.SEGMENT_COLOR
    return max(abs(c.red() - ink.red()), abs(c.green() - ink.green()),
               abs(c.blue() - ink.blue())) <= 30


def blank(paper):
    """The paper with nothing on it: what a halo's gap must show (grid lines too)."""
    img, at = grab(paper, drawing(np.zeros((0, 2, 2)), np.zeros(0)))
    return lambda x, y: colour_at(img, at(x, y))


def same(c: QColor, p: QColor, tol: int = 6) -> bool:
    return max(abs(c.red() - p.red()), abs(c.green() - p.green()),
               abs(c.blue() - p.blue())) <= tol


# off the 1 mm grid, so that a gap shows plain paper as well as a grid line would
X0, Y0 = 47.3, 52.7
CROSS = [[[30.3, Y0], [70.3, Y0]], [[X0, 30.3], [X0, 70.3]]]          # horizontal, vertical


@pytest.mark.parametrize("near", [0, 1])
def test_the_nearer_of_two_crossing_segments_cuts_the_farther(halo_paper, near):
    background = blank(halo_paper)
    depths = [5.0, 5.0]
    depths[near] = 2.0
    img, at = grab(halo_paper, drawing(CROSS, depths))
    assert is_ink(colour_at(img, at(X0, Y0)))                 # the crossing: the nearer's ink
    # 0.7 mm from the crossing, inside the nearer's halo (0.9 mm) and outside its line
    along = {0: [(X0 - 0.7, Y0), (X0 + 0.7, Y0)], 1: [(X0, Y0 - 0.7), (X0, Y0 + 0.7)]}
    for x, y in along[near]:
        assert is_ink(colour_at(img, at(x, y))), "the nearer segment is whole"
    for x, y in along[1 - near]:
        # the farther one is cut, and the paper shows through, as it was
        assert same(colour_at(img, at(x, y)), background(x, y)), "the farther one is cut"
    # far from the crossing both are whole
    assert is_ink(colour_at(img, at(35.3, Y0))) and is_ink(colour_at(img, at(X0, 35.3)))


def test_a_halo_cuts_segments_only_never_the_paper_or_the_picture_square(halo_paper):
    # a near segment along the picture square's bottom edge and over grid lines: its
    # halo must leave the paper exactly as it was, only the line itself is new
    halo_paper.centerOn(QPointF(50, 5))
    background = blank(halo_paper)
    seg = [[[20.0, 0.0], [80.0, 0.0]], [[20.0, 10.0], [80.0, 10.0]]]
    img, at = grab(halo_paper, drawing(seg, [2.0, 2.0]))
    for x in (30.0, 50.5, 70.0):
        for y in (0.7, -0.7, 10.7, 9.3):      # inside the halos (0.9 mm), outside the lines
            assert same(colour_at(img, at(x, y)), background(x, y), tol=2), (x, y)


def test_without_halos_both_crossing_segments_are_whole(halo_paper):
    halo_paper.set_halo(False)
    img, at = grab(halo_paper, drawing(CROSS, [5.0, 2.0]))
    for x, y in [(X0 - 0.7, Y0), (X0 + 0.7, Y0), (X0, Y0 - 0.7), (X0, Y0 + 0.7)]:
        assert is_ink(colour_at(img, at(x, y)))


def star(angles_deg, depths, centre=(50.0, 50.0), length=15.0):
    c = np.array(centre)
    seg = [[c, c + length * np.array([math.cos(math.radians(a)), math.sin(math.radians(a))])]
           for a in angles_deg]
    return drawing(seg, depths)


def test_around_a_shared_vertex_every_line_keeps_its_ink(halo_paper):
    # five segments from one vertex, two of them 25 degrees apart, at different depths:
    # an unshortened halo of a nearer one would eat the farther ones near the vertex
    angles = [0, 25, 100, 200, 300]
    img, at = grab(halo_paper, star(angles, [6.0, 2.0, 4.0, 3.0, 5.0]))
    for a in angles:
        for r in (0.4, 1.0, 2.0, 3.0, 5.0):
            x = 50 + r * math.cos(math.radians(a))
            y = 50 + r * math.sin(math.radians(a))
            assert is_ink(colour_at(img, at(x, y))), f"segment at {a} deg, {r} mm out"


@pytest.mark.parametrize("depths", [(3.0, 3.0), (2.0, 4.0), (4.0, 2.0)])
def test_the_order_of_two_segments_meeting_at_a_vertex_changes_no_pixel(halo_paper, depths):
    a, b = 10, 40
    one, _ = grab(halo_paper, star([a, b], list(depths)))
    two, _ = grab(halo_paper, star([b, a], list(depths[::-1])))
    assert one == two



def test_a_short_stub_along_a_segment_leaves_it_its_halo(halo_paper):
    # the near vertical segment, and a 3 mm stub from its top end back along it (an
    # edge seen end-on next to it): the far horizontal one must still be cut
    background = blank(halo_paper)
    seg = CROSS + [[[X0, 70.3], [X0, 67.3]]]
    img, at = grab(halo_paper, drawing(seg, [5.0, 2.0, 1.0]))
    for x in (X0 - 0.7, X0 + 0.7):
        assert same(colour_at(img, at(x, Y0)), background(x, Y0))


@pytest.mark.slow
@pytest.mark.parametrize("a, b", [(10, 40), (10, 170), (5, 20), (0, 90)])
def test_which_of_two_segments_at_a_vertex_is_drawn_first_changes_at_most_one_level(halo_paper, a, b):
    # their halos never reach each other's lines; only where the two antialiased inks
    # overlap at the vertex can 8-bit blending round one level differently
    one, _ = grab(halo_paper, star([a, b], [2.0, 4.0]))
    two, _ = grab(halo_paper, star([a, b], [4.0, 2.0]))

    def arr(img):
        return np.frombuffer(img.constBits(), np.uint8).reshape(
            img.height(), img.width(), 4)[:, :, :3].astype(int)
    assert np.abs(arr(one) - arr(two)).max() <= 1


@pytest.mark.parametrize("zoom", [1.0, 4.0])
def test_slices_without_halos_drawn_in_one_call_paint_the_same_pixels(qtbot, monkeypatch, zoom):
    # a 20,000-edge grid seen whole at 1 px lines: most of its 2000 depth slices have no
    # halo (each shortened to nothing), and a run of them is one drawLines; slice by
    # slice, as before, every pixel is the same
    from app import layers

    from ..scenes import generate
    m = generate.grid(20000)
    d = dc.render(m)
    images = []
    for merge in (True, False):
        monkeypatch.setattr(layers, "_line_by_line", lambda pen, merge=merge: merge)
        p = GraphPaper()
        qtbot.addWidget(p)
        p.resize(500, 400)
        p.show()
        qtbot.waitExposed(p)
        p.set_halo(True)
        p.show_drawing(d, m)
        p.fit_picture()
        p.zoom_by(zoom)
        p.viewport().repaint()
        img = p.viewport().grab().toImage().convertToFormat(QImage.Format.Format_RGB32)
        images.append(np.frombuffer(img.constBits(), np.uint32,
                                    count=img.width() * img.height()).copy())
        assert p.layer.look == "light"
    assert np.array_equal(images[0], images[1])
    assert len(np.unique(images[0])) > 3            # lines were drawn
