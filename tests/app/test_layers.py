"""ArrayLayer: every dot and segment painted from the Drawing's arrays, hovered through
a grid index, in the book's look or the light one."""

import numpy as np
import pytest
from PySide6.QtCore import QPointF
from PySide6.QtWidgets import QGraphicsScene

import durer_core as dc
from app.layers import ArrayLayer

from .conftest import MODELS


@pytest.fixture
def scene(qapp):
    s = QGraphicsScene()
    yield s
    s.clear()


def _cube():
    m = dc.cube()
    return dc.render(m, dc.View()), m


def test_two_items_paint_every_dot_and_segment(scene):
    n_scene = len(scene.items())
    layer = ArrayLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    assert layer.n_dots == 8 and layer.n_segments == 12
    # one for segments, one for dots, one for the hovered item (issue 15's highlight)
    assert len(scene.items()) == n_scene + 3
    # a new drawing reuses them, and the same buffers are what Qt reads
    m2 = m.rotated("xy", 0.05)
    layer.set_drawing(dc.render(m2, dc.View()), m2)
    assert len(scene.items()) == n_scene + 3
    layer.clear()
    assert layer.n_dots == layer.n_segments == 0
    assert layer.tooltip_at(QPointF(70, 30), 1.0) is None


def test_dots_are_stacked_above_segments(scene):
    layer = ArrayLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    # Vertex 0 at (70, 30) is where edges 0, 3 and 4 start: the dot answers.
    assert layer.tooltip_at(QPointF(70, 30)).startswith("vertex 0 ")
    assert layer._dot_item.zValue() > layer._segment_item.zValue()


def test_tooltip_of_a_dot_and_of_a_segment(scene):
    layer = ArrayLayer(scene)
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
    layer = ArrayLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    # Between vertex 4 (64.29, 35.71) and vertex 0 (70, 30), off edge 4 which joins
    # them: both dots are within reach, the nearer one answers.
    assert layer.tooltip_at(QPointF(67.0, 33.5), tolerance=10.0).startswith("vertex 4 ")
    assert layer.tooltip_at(QPointF(68.5, 32.5), tolerance=10.0).startswith("vertex 0 ")


def test_hidden_items_tell_nothing(scene):
    layer = ArrayLayer(scene)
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
    layer = ArrayLayer(scene)
    m = dc.Model([(0, 0, 2), (2, 0, 2)], [(0, 1)])
    layer.set_drawing(dc.render(m, dc.View()), m)
    text = layer.tooltip_at(QPointF(25, 50))
    assert text.startswith("edge 0: 0–1") and "clipped" in text and "vertex 1" in text


def grid_model(n: int) -> dc.Model:
    """An n x n wavy grid in front of the eye, in grid order: 2 n (n - 1) edges."""
    u, v = np.meshgrid(np.linspace(-0.4, 0.4, n), np.linspace(-0.4, 0.4, n), indexing="ij")
    z = 2.0 + 0.1 * np.sin(6 * u) * np.cos(6 * v)
    verts = np.stack([u * z, v * z, z], axis=-1).reshape(-1, 3)
    idx = np.arange(n * n).reshape(n, n)
    edges = np.concatenate([np.stack([idx[:-1].ravel(), idx[1:].ravel()], 1),
                            np.stack([idx[:, :-1].ravel(), idx[:, 1:].ravel()], 1)])
    return dc.Model(verts, edges)


def test_big_pictures_draw_light_and_small_ones_like_the_book(scene):
    layer = ArrayLayer(scene)
    d, m = _cube()
    layer.set_drawing(d, m)
    assert layer.look == "book" and layer.dots_drawn()
    big = grid_model(60)                                   # 3600 dots, 7080 segments
    db = dc.render(big, dc.View())
    layer.set_drawing(db, big)
    assert layer.look == "light" and layer.dots_drawn()
    layer.set_style("book")
    assert layer.look == "book"
    layer.set_style("auto")
    huge = grid_model(230)                                 # 52 900 dots: left out
    dh = dc.render(huge, dc.View())
    layer.set_drawing(dh, huge)
    assert layer.look == "light" and not layer.dots_drawn()
    # dots left out tell nothing: hovering a vertex gives one of its edges
    x, y = dh.dots[1000]
    assert layer.tooltip_at(QPointF(x, y), 0.2).startswith("edge ")
    layer.set_style("light")                               # asked for: every dot
    assert layer.dots_drawn()
    assert layer.tooltip_at(QPointF(x, y), 0.2).startswith(f"vertex {dh.dot_vertices[1000]} ")
    with pytest.raises(ValueError, match="style must be one of"):
        layer.set_style("fancy")


@pytest.mark.parametrize("look", ["book", "light"])
def test_hit_testing_in_both_looks(scene, look):
    layer = ArrayLayer(scene)
    m = grid_model(40)
    d = dc.render(m, dc.View())
    layer.set_drawing(d, m)
    layer.set_style(look)
    rng = np.random.default_rng(0)
    for k in rng.integers(0, len(d.dots), 20):
        x, y = d.dots[k]
        assert layer.tooltip_at(QPointF(x, y), 0.1).startswith(f"vertex {d.dot_vertices[k]} ")
    for j in rng.integers(0, len(d.segments), 20):
        (x0, y0), (x1, y1) = d.segments[j]
        mid = QPointF((x0 + x1) / 2, (y0 + y1) / 2)
        layer.set_dots_visible(False)
        text = layer.tooltip_at(mid, 0.01)
        e = int(d.segment_edges[j])
        a, b = m.edges[e]
        # crossing segments may share the midpoint: the one answering runs through it
        assert text.startswith("edge ")
        layer.set_dots_visible(True)
        if text.startswith(f"edge {e}: "):
            assert f"{a}–{b}" in text


def test_auto_picks_the_light_look_by_how_crowded_the_picture_is(scene):
    """Issue 25: the lute's 639 dots and segments got the book's 3 mm dots, which hide
    its 6 mm segments; the count alone (under 5000) said "book"."""
    from app.components.controller import Controller
    from app.layers import CROWDED_DOTS, crowded
    layer = ArrayLayer(scene)
    for name, look in (("lute.durer", "light"), ("sphere.durer", "light"),
                       ("cube.durer", "book"), ("icosahedron.off", "book"),
                       ("tetrahedron.durer", "book")):
        c = Controller(dc.load_model(MODELS / name))
        layer.set_drawing(c.drawing, c.shown)
        assert layer.look == look, name
        assert len(c.drawing.dots) + len(c.drawing.segments) < 5000
    # the rule: mean segment length against CROWDED_DOTS dot diameters, in mm
    seg = np.array([[[0, 0], [11.9, 0]], [[0, 0], [0, 12.1]]])       # mean 12.0 mm
    assert not crowded(seg, np.zeros((0, 2)), 100, 12.0 / CROWDED_DOTS)
    assert crowded(seg, np.zeros((0, 2)), 100, 12.01 / CROWDED_DOTS)
    # dots alone: the picture's side shared among them
    assert crowded(np.zeros((0, 2, 2)), np.zeros((400, 2)), 100, 3.0)      # 5 mm apart
    assert not crowded(np.zeros((0, 2, 2)), np.zeros((25, 2)), 100, 3.0)   # 20 mm
    assert not crowded(np.zeros((0, 2, 2)), np.zeros((0, 2)), 100, 3.0)
    # a picture enlarged is as crowded as the book's: the ink grows with it
    lute = dc.load_model(MODELS / "lute.durer")
    big = Controller(lute)
    big.set_view(dc.View(scale=1000.0))
    layer.set_drawing(big.drawing, big.shown)
    assert layer.look == "light"
