"""Tooltip text: what a person reads when hovering a dot or a segment."""

import math

import pytest

import durer_core as dc
from app.components.tooltips import edge_tooltip, format_coord, format_mm, format_point3, vertex_tooltip


@pytest.mark.parametrize("x, text", [
    (0.5, "0.5"), (-0.5, "-0.5"), (2.5, "2.5"), (3.0, "3"), (0.0, "0"), (-0.0, "0"),
    (64.2857142857143, "64.2857"), (0.1 + 0.2, "0.3"), (-1 / 3, "-0.3333"),
    (1e-7, "1e-07"), (-2.5e-12, "-2.5e-12"), (12345678.0, "1.235e+07"),
    (0.00004, "4e-05"), (1234.5, "1234.5"), (math.nan, "?"), (math.inf, "?"),
])
def test_model_coordinates_read_like_a_person_wrote_them(x, text):
    assert format_coord(x) == text


@pytest.mark.parametrize("x, text", [
    (30.0, "30.00"), (64.2857142857143, "64.29"), (-0.001, "0.00"), (-0.006, "-0.01"),
    (100, "100.00"), (math.nan, "?")])
def test_picture_coordinates_have_two_decimals_and_no_negative_zero(x, text):
    assert format_mm(x) == text


def test_vertex_tooltip_names_the_vertex_its_source_and_its_dot():
    m = dc.cube()
    d = dc.render(m, dc.View())
    i = int(list(d.dot_vertices).index(3))
    text = vertex_tooltip(3, m.vertices[3], d.dots[i])
    assert text.startswith("vertex 3 ")
    assert "(0.5, -0.5, 2.5)" in text           # the 3D source
    assert "(30.00, 30.00) mm" in text          # the book's cube: vertex 3 at (30, 30)
    assert "→" in text


def test_edge_tooltip_names_the_edge_its_vertices_and_both_ends():
    m = dc.cube()
    d = dc.render(m, dc.View())
    j = int(list(d.segment_edges).index(2))
    a, b = m.edges[2]
    text = edge_tooltip(2, (a, b), d.segments[j], d.segment_clipped[j],
                        sources=m.vertices[[a, b]])
    first = text.splitlines()[0]
    assert first.startswith("edge 2: 2–3 ")
    assert "(30.00, 70.00) → (30.00, 30.00) mm" in first
    assert "clipped" not in text
    assert "from (0.5, 0.5, 2.5) to (0.5, -0.5, 2.5)" in text


def test_a_clipped_edge_says_which_end_was_moved():
    # One end inside the window, the other far to its side: clipping moves the
    # second end (toward vertex 1) onto the picture's edge.
    m = dc.Model([(0, 0, 2), (2, 0, 2)], [(0, 1)])
    d = dc.render(m, dc.View())
    assert d.segment_clipped.tolist() == [[False, True]]
    text = edge_tooltip(0, m.edges[0], d.segments[0], d.segment_clipped[0])
    assert "clipped" in text and "vertex 1" in text and "vertex 0" not in text
    assert "(50.00, 50.00) → (0.00, 50.00) mm" in text


def test_both_ends_clipped():
    text = edge_tooltip(7, (4, 9), ((0, 10), (100, 10)), (True, True))
    assert "clipped at both ends" in text


def test_a_point_with_three_coordinates():
    assert format_point3((1, -0.0, 1 / 7)) == "(1, 0, 0.1429)"


def test_the_book_examples_with_depths():
    assert vertex_tooltip(3, (0.5, -0.5, 2.5), (30, 30), depth=2.598) == \
        "vertex 3  (0.5, -0.5, 2.5) → (30.00, 30.00) mm, 2.60 from the eye"
    assert edge_tooltip(2, (2, 3), ((30, 70), (30, 30)), depths=(2.598, 2.598)) == \
        "edge 2: 2–3  (30.00, 70.00) → (30.00, 30.00) mm, 2.60 → 2.60 from the eye"


def test_unknown_depths_are_left_out_and_extremes_use_exponents():
    from app.components.tooltips import format_depth
    assert vertex_tooltip(0, (0, 0, 1), (50, 50), depth=float("nan")) == \
        "vertex 0  (0, 0, 1) → (50.00, 50.00) mm"
    assert "from the eye" not in edge_tooltip(0, (0, 1), ((0, 0), (1, 1)),
                                              depths=(1.0, float("nan")))
    assert [format_depth(d) for d in (0.0, 0.004, 2.598, 1e300, None)] == \
        ["0.00", "0.004", "2.60", "1e+300", ""]
