"""ItemLayer: one scene item per dot and per segment, reused across drawings."""

import numpy as np
import pytest
from PySide6.QtCore import QPointF
from PySide6.QtWidgets import QGraphicsScene

import durer_core as dc
from app.layers import ItemLayer


@pytest.fixture
def scene(qapp):
    s = QGraphicsScene()
    yield s
    s.clear()


def _cube():
    m = dc.cube()
    return dc.render(m, dc.View()), m


def test_one_item_per_dot_and_segment(scene):
    layer = ItemLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    assert layer.n_items == len(d.dots) + len(d.segments) == 8 + 12


def test_a_second_drawing_moves_the_items_instead_of_making_new_ones(scene):
    layer = ItemLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    before = list(scene.items())
    m2 = m.rotated("xy", 0.05)
    d2 = dc.render(m2, dc.View())
    for _ in range(5):
        layer.set_drawing(d2, m2)
    after = list(scene.items())
    assert len(after) == len(before)
    assert set(map(id, after)) == set(map(id, before))
    # ... and they are where the new drawing says.
    x, y = d2.dots[0]
    assert f"({x:.2f}, {y:.2f}) mm" in layer.tooltip_at(QPointF(x, y))


def test_fewer_and_more_items(scene):
    layer = ItemLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    n_scene = len(scene.items())
    # Only the front face: 4 dots, 4 segments.
    front = dc.Model(m.vertices[:4], m.edges[:4], name="front")
    df = dc.render(front, dc.View())
    layer.set_drawing(df, front)
    assert layer.n_items == 8
    assert len(scene.items()) == n_scene - 12
    layer.set_drawing(d, m)
    assert len(scene.items()) == n_scene
    layer.clear()
    assert layer.n_items == 0 and len(scene.items()) == n_scene - 20
    assert layer.tooltip_at(QPointF(70, 30), 1.0) is None


def test_dots_are_stacked_above_segments(scene):
    layer = ItemLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    # Vertex 0 at (70, 30) is where edges 0, 3 and 4 start: a dot and three segments.
    under = [type(i).__name__ for i in scene.items(QPointF(70, 30)) if i.isVisible()]
    assert under[0] == "QGraphicsEllipseItem"
    assert under.count("QGraphicsLineItem") == 3


def test_tooltip_of_a_dot_and_of_a_segment(scene):
    layer = ItemLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    text = layer.tooltip_at(QPointF(30.4, 30.3))
    assert text.startswith("vertex 3 ") and "(0.5, -0.5, 2.5)" in text
    # Half-way along edge 2 (30, 70) -> (30, 30), 0.1 mm off the line's centre.
    text = layer.tooltip_at(QPointF(30.1, 50.0))
    assert text.startswith("edge 2: 2–3") and "(30.00, 70.00) → (30.00, 30.00) mm" in text
    assert layer.tooltip_at(QPointF(50, 50)) is None
    # Near, but not on, the segment: only a tolerance finds it.
    assert layer.tooltip_at(QPointF(31.5, 50.0)) is None
    assert layer.tooltip_at(QPointF(31.5, 50.0), tolerance=2.0).startswith("edge 2:")


def test_with_a_tolerance_the_nearest_dot_wins(scene):
    layer = ItemLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    # Between vertex 4 (64.29, 35.71) and vertex 0 (70, 30), off edge 4 which joins
    # them: both dots are within reach, the nearer one answers.
    assert layer.tooltip_at(QPointF(67.0, 33.5), tolerance=10.0).startswith("vertex 4 ")
    assert layer.tooltip_at(QPointF(68.5, 32.5), tolerance=10.0).startswith("vertex 0 ")


def test_hidden_items_tell_nothing(scene):
    layer = ItemLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    layer.set_dots_visible(False)
    assert layer.tooltip_at(QPointF(30, 30)).startswith("edge ")
    layer.set_segments_visible(False)
    assert layer.tooltip_at(QPointF(30, 30)) is None
    # Items made while hidden are hidden too.
    big = dc.Model(np.vstack([m.vertices, [(0, 0, 3)]]), m.edges)
    layer.set_drawing(dc.render(big, dc.View()), big)
    assert layer.tooltip_at(QPointF(50, 50)) is None
    layer.set_dots_visible(True)
    assert layer.tooltip_at(QPointF(50, 50)).startswith("vertex 8 ")


def test_clipped_segment_tooltip(scene):
    layer = ItemLayer(scene)
    m = dc.Model([(0, 0, 2), (2, 0, 2)], [(0, 1)])
    layer.set_drawing(dc.render(m, dc.View()), m)
    text = layer.tooltip_at(QPointF(25, 50))
    assert text.startswith("edge 0: 0–1") and "clipped" in text and "vertex 1" in text
