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
def paper(qtbot):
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


def is_paper(c: QColor) -> bool:
    p = style.PAPER
    return max(abs(c.red() - p.red()), abs(c.green() - p.green()),
               abs(c.blue() - p.blue())) <= 6


CROSS = [[[30, 50], [70, 50]], [[50, 30], [50, 70]]]          # horizontal, vertical


@pytest.mark.parametrize("near", [0, 1])
def test_the_nearer_of_two_crossing_segments_cuts_the_farther(paper, near):
    depths = [5.0, 5.0]
    depths[near] = 2.0
    img, at = grab(paper, drawing(CROSS, depths))
    assert is_ink(colour_at(img, at(50, 50)))                 # the crossing: the nearer's ink
    # 0.8 mm from the crossing, inside the nearer's halo (1.2 mm) and outside its line
    along = {0: [(49.2, 50), (50.8, 50)], 1: [(50, 49.2), (50, 50.8)]}
    for x, y in along[near]:
        assert is_ink(colour_at(img, at(x, y))), "the nearer segment is whole"
    for x, y in along[1 - near]:
        assert is_paper(colour_at(img, at(x, y))), "the farther one is cut"
    # far from the crossing both are whole
    assert is_ink(colour_at(img, at(35, 50))) and is_ink(colour_at(img, at(50, 35)))


def test_without_halos_both_crossing_segments_are_whole(paper):
    paper.set_halo(False)
    img, at = grab(paper, drawing(CROSS, [5.0, 2.0]))
    for x, y in [(49.2, 50), (50.8, 50), (50, 49.2), (50, 50.8)]:
        assert is_ink(colour_at(img, at(x, y)))


def star(angles_deg, depths, centre=(50.0, 50.0), length=15.0):
    c = np.array(centre)
    seg = [[c, c + length * np.array([math.cos(math.radians(a)), math.sin(math.radians(a))])]
           for a in angles_deg]
    return drawing(seg, depths)


def test_around_a_shared_vertex_every_line_keeps_its_ink(paper):
    # five segments from one vertex, two of them 25 degrees apart, at different depths:
    # an unshortened halo of a nearer one would eat the farther ones near the vertex
    angles = [0, 25, 100, 200, 300]
    img, at = grab(paper, star(angles, [6.0, 2.0, 4.0, 3.0, 5.0]))
    for a in angles:
        for r in (0.4, 1.0, 2.0, 3.0, 5.0):
            x = 50 + r * math.cos(math.radians(a))
            y = 50 + r * math.sin(math.radians(a))
            assert is_ink(colour_at(img, at(x, y))), f"segment at {a} deg, {r} mm out"


@pytest.mark.parametrize("depths", [(3.0, 3.0), (2.0, 4.0), (4.0, 2.0)])
def test_the_order_of_two_segments_meeting_at_a_vertex_changes_no_pixel(paper, depths):
    a, b = 10, 40
    one, _ = grab(paper, star([a, b], list(depths)))
    two, _ = grab(paper, star([b, a], list(depths[::-1])))
    assert one == two



def test_a_short_stub_along_a_segment_leaves_it_its_halo(paper):
    # the near vertical segment, and a 3 mm stub from its top end back along it (an
    # edge seen end-on next to it): the far horizontal one must still be cut
    seg = CROSS + [[[50, 70], [50, 67]]]
    img, at = grab(paper, drawing(seg, [5.0, 2.0, 1.0]))
    assert is_paper(colour_at(img, at(49.2, 50))) and is_paper(colour_at(img, at(50.8, 50)))


@pytest.mark.parametrize("a, b", [(10, 40), (10, 170), (5, 20), (0, 90)])
def test_which_of_two_segments_at_a_vertex_is_drawn_first_changes_at_most_one_level(paper, a, b):
    # their halos never reach each other's lines; only where the two antialiased inks
    # overlap at the vertex can 8-bit blending round one level differently
    one, _ = grab(paper, star([a, b], [2.0, 4.0]))
    two, _ = grab(paper, star([a, b], [4.0, 2.0]))

    def arr(img):
        return np.frombuffer(img.constBits(), np.uint8).reshape(
            img.height(), img.width(), 4)[:, :, :3].astype(int)
    assert np.abs(arr(one) - arr(two)).max() <= 1
