"""The room (issue 15): the apparatus of Figures 3.3, 3.6 and 3.7(a) as one Model."""

import numpy as np
import pytest

import durer_core as dc

from ..scenes import MODELS

PART = {name: k for k, name in enumerate(dc.ROOM_PARTS)}


def lute():
    m = dc.load_model(MODELS / "lute.durer")
    return dc.frame_model(m, dc.View()) if dc.needs_framing(m, dc.View()) else m


def composite(models, view):
    return dc.composite([dc.render(m, view) for m in models])


def scenes():
    v = dc.View()
    off = dc.View(-0.2, 0.6, 0.1, 0.9, near=0.5, far=6.0, scale=250)
    aside = dc.cube().translated((0.9, 0.3, 0))             # sticks out of the left side
    return [("cube", v, [dc.cube()], dc.render(dc.cube(), v)),
            ("lute", v, [lute()], dc.render(lute(), v)),
            ("off-centre, clipped", off, [aside], dc.render(aside, off)),
            ("two models", v, [dc.cube(), aside], composite([dc.cube(), aside], v))]


SCENES = scenes()
IDS = [s[0] for s in SCENES]


def test_the_books_cube_gets_exactly_the_four_near_corners_as_in_figure_3_7a():
    m, v = dc.cube(), dc.View()
    r = dc.room(v, dc.render(m, v), [m])
    assert r.strings.tolist() == [[0, 0], [0, 1], [0, 2], [0, 3]]
    ends = r.model.edges[r.edges_of("string")]
    assert (ends[:, 0] == r.eye).all()
    np.testing.assert_array_equal(r.model.vertices[ends[:, 1]], m.vertices[:4])


def test_collinear_dots_on_the_hull_get_no_string():
    # the cube with a vertex in the middle of each edge of its near face: those dots
    # lie on the hull's edges but are not its corners
    c = dc.cube()
    mids = (c.vertices[[0, 1, 2, 3]] + c.vertices[[1, 2, 3, 0]]) / 2
    m = dc.Model(np.concatenate([c.vertices, mids]), c.edges)
    r = dc.room(dc.View(), dc.render(m, dc.View()), [m])
    assert r.strings[:, 1].tolist() == [0, 1, 2, 3]


def test_at_most_32_strings_spread_along_the_hull():
    t = np.linspace(0, 2 * np.pi, 400, endpoint=False)
    ring = np.stack([0.3 * np.cos(t), 0.3 * np.sin(t), np.full_like(t, 2.0)], axis=1)
    m = dc.Model(ring, np.zeros((0, 2)))
    d = dc.render(m, dc.View())
    r = dc.room(dc.View(), d, [m])
    assert len(r.strings) == 32
    angles = np.sort(t[r.strings[:, 1]])
    gaps = np.diff(np.concatenate([angles, [angles[0] + 2 * np.pi]]))
    assert gaps.max() < 1.5 * (2 * np.pi / 32) and gaps.min() > 0.5 * (2 * np.pi / 32)


@pytest.mark.parametrize("name, view, models, drawing", SCENES, ids=IDS)
def test_every_string_runs_from_e_to_its_vertex_through_its_mark(name, view, models, drawing):
    r = dc.room(view, drawing, models)
    assert len(r.strings) >= 3
    ds = drawing.dot_sources
    e = r.model.edges[r.edges_of("string")]
    np.testing.assert_array_equal(r.model.vertices[e[:, 0]], 0.0)
    reach = max(abs(view.xmin), abs(view.xmax), abs(view.ymin), abs(view.ymax))
    for (k, v), end in zip(r.strings, e[:, 1], strict=True):
        p = models[k].vertices[v]
        np.testing.assert_array_equal(r.model.vertices[end], p)
        # the string meets z = 1 at p / z; its mark is the dot's picture position
        dot = np.flatnonzero((ds == k) & (drawing.dot_vertices == v))
        assert len(dot) == 1
        mark = dc.picture_to_plane(view, drawing.dots[dot])[0]
        np.testing.assert_allclose(p / p[2], mark, rtol=0, atol=1e-12 * reach)


@pytest.mark.parametrize("name, view, models, drawing", SCENES, ids=IDS)
def test_the_picture_on_the_frame_projects_back_onto_the_drawing(name, view, models, drawing):
    r = dc.room(view, drawing, models)
    pic = r.edges_of("picture")
    assert len(pic) == len(drawing.segments)
    # the picture's vertices lie on the frame, z = 1 exactly
    assert (r.model.vertices[r.model.edges[pic]][..., 2] == 1).all()
    again = dc.render(r.model.with_edges(r.model.edges[pic]), view)
    assert len(again.segments) == len(drawing.segments)
    rows = r.source[pic][again.segment_edges]
    np.testing.assert_allclose(again.segments, drawing.segments.take(rows, axis=0),
                               rtol=0, atol=1e-9 * view.scale)
    # and the marks are the dots
    marks = np.flatnonzero((r.vertex_part == PART["picture"]) & (r.vertex_source >= 0))
    assert r.vertex_source[marks].tolist() == list(range(len(drawing.dots)))
    back = dc.render(dc.Model(r.model.vertices[marks], np.zeros((0, 2))), view)
    np.testing.assert_allclose(back.dots, drawing.dots, rtol=0, atol=1e-9 * view.scale)


@pytest.mark.parametrize("name, view, models, drawing", SCENES, ids=IDS)
def test_part_source_and_source_model_agree(name, view, models, drawing):
    r = dc.room(view, drawing, models)
    n, m = len(r.model.vertices), len(r.model.edges)
    for a, size in ((r.part, m), (r.source, m), (r.source_model, m), (r.vertex_part, n),
                    (r.vertex_source, n), (r.vertex_source_model, n)):
        assert a.shape == (size,) and a.dtype == np.int64 and not a.flags.writeable
    assert (np.diff(r.part) >= 0).all()                 # stored part by part, in ROOM_PARTS order
    assert set(r.part.tolist()) == set(range(len(dc.ROOM_PARTS)))
    assert r.vertex_part[r.eye] == PART["eye"] and (r.model.vertices[r.eye] == 0).all()
    # the models, edge for edge and vertex for vertex
    me = r.edges_of("model")
    assert len(me) == sum(len(x.edges) for x in models)
    for e, src, k in zip(me, r.source[me], r.source_model[me], strict=True):
        np.testing.assert_array_equal(r.model.vertices[r.model.edges[e]],
                                      models[k].vertices[models[k].edges[src]])
    mv = np.flatnonzero(r.vertex_part == PART["model"])
    for i in mv:
        k, s = r.vertex_source_model[i], r.vertex_source[i]
        np.testing.assert_array_equal(r.model.vertices[i], models[k].vertices[s])
    # the strings name their vertex
    for e in r.edges_of("string"):
        k, s = r.source_model[e], r.source[e]
        np.testing.assert_array_equal(r.model.vertices[r.model.edges[e, 1]], models[k].vertices[s])
    # the picture names its segment and its model
    ss = drawing.segment_sources
    pic = r.edges_of("picture")
    assert r.source[pic].tolist() == list(range(len(drawing.segments)))
    assert r.source_model[pic].tolist() == list(ss)
    # the apparatus comes from nowhere
    rest = np.isin(r.part, [PART[p] for p in ("wall", "eye", "frame", "volume", "near")])
    assert (r.source[rest] == -1).all() and (r.source_model[rest] == -1).all()
    # the room's faces are the models' faces, renumbered
    assert len(r.model.faces) == sum(len(x.faces) for x in models)


@pytest.mark.parametrize("name, view, models, drawing", SCENES, ids=IDS)
def test_the_apparatus_is_where_the_view_puts_it(name, view, models, drawing):
    r = dc.room(view, drawing, models)
    p = r.model.vertices
    frame = p[r.model.edges[r.edges_of("frame")]].reshape(-1, 3)
    assert sorted({tuple(x) for x in frame.tolist()}) == sorted(
        (x, y, 1.0) for x in (view.xmin, view.xmax) for y in (view.ymin, view.ymax))
    assert (p[r.model.edges[r.edges_of("wall")]][..., 2] == 0).all()
    assert (p[r.model.edges[r.edges_of("near")]][..., 2] == view.near).all()
    vol = r.model.edges[r.edges_of("volume")]
    rays = vol[vol[:, 0] == r.eye]
    assert len(rays) == 4
    ends = p[rays[:, 1]]
    deepest = max(x.vertices[:, 2].max() for x in models)
    if view.far is not None and view.far < deepest:
        assert (ends[:, 2] == view.far).all() and len(vol) == 8      # closed by the far plane
    else:
        assert (ends[:, 2] > deepest).all() and len(vol) == 4        # passes the models
    # each ray goes through a corner of the frame
    np.testing.assert_allclose(sorted(map(tuple, ends[:, :2] / ends[:, 2:])),
                               sorted((x, y) for x in (view.xmin, view.xmax) for y in (view.ymin, view.ymax)),
                               rtol=1e-15)


def test_far_plane_beyond_the_models_leaves_the_volume_open():
    v = dc.View(far=100.0)
    r = dc.room(v, dc.render(dc.cube(), v), [dc.cube()])
    assert len(r.edges_of("volume")) == 4
    assert r.model.vertices[:, 2].max() < 100


def test_strings_can_be_chosen():
    m, v = dc.cube(), dc.View()
    r = dc.room(v, dc.render(m, v), [m], strings=[(0, 6), (0, 7)])
    assert r.strings.tolist() == [[0, 6], [0, 7]]
    assert r.source[r.edges_of("string")].tolist() == [6, 7]
    assert len(dc.room(v, dc.render(m, v), m, strings=[]).edges_of("string")) == 0


@pytest.mark.parametrize("strings, says", [([(1, 0)], "model 1"), ([(0, 8)], "vertex 8"),
                                           ([(0, -1)], "vertex -1"), ([("a", 0)], "pairs")])
def test_bad_strings_are_refused(strings, says):
    m, v = dc.cube(), dc.View()
    with pytest.raises(ValueError, match=says):
        dc.room(v, dc.render(m, v), [m], strings=strings)


def test_a_drawing_of_other_models_is_refused():
    v = dc.View()
    with pytest.raises(ValueError, match="was the drawing made from these models"):
        dc.room(v, dc.render(lute(), v), [dc.cube()])


def test_an_empty_picture_has_a_room_without_strings():
    m = dc.cube().translated((0, 0, -10))                   # behind the eye
    d = dc.render(m, dc.View())
    assert len(d.dots) == 0
    r = dc.room(dc.View(), d, [m])
    assert len(r.strings) == 0 and len(r.edges_of("picture")) == 0
    assert len(r.edges_of("model")) == 12


def test_hovering_a_vertex_gives_its_string():
    m, v = dc.cube(), dc.View()
    d = dc.render(m, v)
    s = dc.strings_for(v, d, [m], vertex=(0, 6))
    np.testing.assert_array_equal(s, [[(0, 0, 0), m.vertices[6]]])
    out = dc.strings_for(v, d, [m.translated((5, 0, 0))], vertex=(0, 6))   # out of view: still
    np.testing.assert_array_equal(out[0, 1], m.vertices[6] + (5, 0, 0))


def test_hovering_an_edge_in_view_gives_the_strings_to_its_vertices():
    m, v = dc.cube(), dc.View()
    s = dc.strings_for(v, dc.render(m, v), [m], edge=(0, 5))          # edge 5 joins 1 and 5
    np.testing.assert_array_equal(s[:, 0], 0.0)
    np.testing.assert_array_equal(s[:, 1], m.vertices[[1, 5]])


def test_a_clipped_edge_gets_strings_to_where_it_meets_the_side_of_the_volume():
    v = dc.View()
    m = dc.cube().translated((0.9, 0.3, 0))
    d = dc.render(m, v)
    clipped = np.flatnonzero(d.segment_clipped.any(axis=1))
    assert len(clipped) >= 3
    for row in clipped:
        e = int(d.segment_edges[row])
        s = dc.strings_for(v, d, [m], edge=(0, e))
        a, b = m.vertices[m.edges[e]]
        for j in range(2):
            q = s[j, 1]
            if not d.segment_clipped[row, j]:
                np.testing.assert_array_equal(q, m.vertices[m.edges[e, j]])
                continue
            # on the edge ...
            u = (q - a) @ (b - a) / ((b - a) @ (b - a))
            assert 0 <= u <= 1
            np.testing.assert_allclose(q, a + u * (b - a), rtol=0, atol=1e-13)
            # ... on a side of the volume (x = xmax z or y = ymax z here) ...
            assert min(abs(v.xmax * q[2] - q[0]), abs(v.ymax * q[2] - q[1])) < 1e-13
            # ... and through the segment's end on the frame
            mark = dc.picture_to_plane(v, d.segments[row, j])[0]
            np.testing.assert_allclose(q / q[2], mark, rtol=0, atol=1e-12)
    # an edge that is not drawn at all: strings to its vertices
    gone = sorted(set(range(12)) - set(d.segment_edges.tolist()))
    assert gone
    s = dc.strings_for(v, d, [m], edge=(0, gone[0]))
    np.testing.assert_array_equal(s[:, 1], m.vertices[m.edges[gone[0]]])


def test_strings_for_refuses_what_is_not_there():
    m, v = dc.cube(), dc.View()
    d = dc.render(m, v)
    with pytest.raises(ValueError, match="exactly one"):
        dc.strings_for(v, d, [m])
    with pytest.raises(ValueError, match="exactly one"):
        dc.strings_for(v, d, [m], vertex=(0, 1), edge=(0, 1))
    with pytest.raises(ValueError, match="edge 12"):
        dc.strings_for(v, d, [m], edge=(0, 12))
    with pytest.raises(ValueError, match="model 1"):
        dc.strings_for(v, d, [m], vertex=(1, 0))


def test_two_models_string_to_their_own_vertices():
    v = dc.View()
    a, b = dc.cube(), dc.cube().translated((0.9, 0.3, 0))
    d = composite([a, b], v)
    r = dc.room(v, d, [a, b])
    assert set(r.strings[:, 0].tolist()) == {0, 1}
    s = dc.strings_for(v, d, [a, b], vertex=(1, 0))
    np.testing.assert_array_equal(s[0, 1], b.vertices[0])


def test_a_clipped_edge_of_the_second_model_strings_to_that_model():
    v = dc.View()
    a, b = dc.cube(), dc.cube().translated((0.9, 0.3, 0))
    d = composite([a, b], v)
    rows = np.flatnonzero((d.segment_sources == 1) & d.segment_clipped.any(axis=1))
    assert len(rows)
    row = int(rows[0])
    e = int(d.segment_edges[row])
    s = dc.strings_for(v, d, [a, b], edge=(1, e))
    p, q = b.vertices[b.edges[e]]
    for j in range(2):
        end = s[j, 1]
        # on model 1's edge, not on model 0's edge of the same number
        assert np.linalg.norm(np.cross(end - p, q - p)) < 1e-12
        mark = dc.picture_to_plane(v, d.segments[row, j])[0]
        np.testing.assert_allclose(end / end[2], mark, rtol=0, atol=1e-12)


@pytest.mark.parametrize("model", [dc.cube(), dc.cube().translated((0.9, 0.3, 0)),
                                   dc.cube().translated((0.0, -0.0, 0.0))],
                         ids=["cube", "clipped cube", "signed zeros"])
def test_shared_ends_draw_the_same_picture_on_the_frame_with_fewer_vertices(model):
    view = dc.View()
    d = dc.render(model, view)
    whole, shared = dc.room(view, d, [model]), dc.room(view, d, [model], share_ends=True)
    pic = dc.ROOM_PARTS.index("picture")
    for r in (whole, shared):
        assert (r.part == pic).sum() == len(d.segments)
    ends = [r.model.vertices[r.model.edges[r.edges_of("picture")]] for r in (whole, shared)]
    assert ends[0].tobytes() == ends[1].tobytes()
    # an unclipped end is its vertex's mark; a clipped one keeps a vertex of its own
    own = int(d.segment_clipped.sum())
    assert len(whole.model.vertices) - len(shared.model.vertices) == 2 * len(d.segments) - own
    marks = np.flatnonzero((shared.vertex_part == pic) & (shared.vertex_source >= 0))
    assert len(marks) == len(d.dots)
    e = shared.model.edges[shared.edges_of("picture")]
    assert np.isin(e[~d.segment_clipped], marks).all()
    assert not np.isin(e[d.segment_clipped], marks).any()
    # the room drawn: the same segments, the marks' dots the same
    o = dc.Observer.default(whole)
    assert dc.Observer.default(shared) == o
    a, b = dc.render_room(whole, o), dc.render_room(shared, o)
    assert a.drawing.segments.tobytes() == b.drawing.segments.tobytes()
    assert np.array_equal(a.segment_source, b.segment_source)
    shown = [rd.drawing.dots[(rd.dot_part == pic) & (rd.dot_source >= 0)] for rd in (a, b)]
    assert shown[0].tobytes() == shown[1].tobytes()


def test_shared_ends_of_two_models_draw_the_same_picture_on_the_frame():
    view = dc.View()
    models = [dc.cube(), dc.cube().translated((0.7, 0.2, 1.0))]
    d = dc.composite([dc.render(m, view) for m in models])
    whole, shared = dc.room(view, d, models), dc.room(view, d, models, share_ends=True)
    ends = [r.model.vertices[r.model.edges[r.edges_of("picture")]] for r in (whole, shared)]
    assert ends[0].tobytes() == ends[1].tobytes()
    own = int(d.segment_clipped.sum())
    assert len(whole.model.vertices) - len(shared.model.vertices) == 2 * len(d.segments) - own
