"""The Drawings of visible_lines, with several pieces per edge, in what takes
Drawings: composite, Halo, the hit index and the JSON."""

from __future__ import annotations

import json

import numpy as np

import durer_core as dc
from app.components.hitindex import HitIndex
from app.components.viewstate import drawing_to_json

from ..scenes import MODELS


def lute_scene():
    return [dc.load_model(MODELS / "lute.durer"), dc.load_model(MODELS / "candlestick-front.durer")]


def test_several_pieces_of_one_edge_and_the_ends_they_share():
    vl = dc.visible_lines(lute_scene(), dc.View())
    both = dc.composite([vl.visible, vl.hidden])
    # (composite numbers the sources by its inputs: the models are the pieces' own)
    model = np.concatenate([vl.visible.segment_sources, vl.hidden.segment_sources])
    key = model * 10 ** 6 + both.segment_edges
    _, counts = np.unique(key, return_counts=True)
    assert counts.max() >= 3                          # an edge in three pieces or more
    # pieces of one edge meet end to end where visibility cut them: the visible one's
    # cut end is the hidden one's, to the bit, in picture and in params
    cut = both.segment_cut
    assert cut.any()
    for r in np.flatnonzero(cut[: len(vl.visible.segments), 1])[:50]:
        same = np.flatnonzero(key == key[r])
        nxt = same[np.argmin(np.where(both.segment_params[same, 0] >= both.segment_params[r, 1],
                                      both.segment_params[same, 0], np.inf))]
        assert both.segment_params[nxt, 0] == both.segment_params[r, 1]
        assert np.array_equal(both.segments[nxt, 0], both.segments[r, 1])
        assert cut[nxt, 0]
    # composite keeps params and cut ends with the pieces
    assert np.array_equal(both.segment_params[: len(vl.visible.segments)],
                          vl.visible.segment_params)
    assert both.segment_depths.shape == (len(both.segments), 2)


def test_a_render_has_its_clip_parameters_as_params():
    m = dc.cube().translated((0.3, 0.0, 0.0))
    v = dc.View(xmin=-0.2, xmax=0.2, ymin=-0.2, ymax=0.2)
    for prec in ("float64", "exact"):
        d = dc.render(m, v, precision=prec)
        p = d.segment_params
        assert d.segment_clipped.any()
        assert np.array_equal(p[~d.segment_clipped], np.where(
            np.tile([True, False], (len(p), 1))[~d.segment_clipped], 0.0, 1.0))
        ends = m.vertices[m.edges[d.segment_edges]]
        q = ends[:, :1] + p[:, :, None] * (ends[:, 1] - ends[:, 0])[:, None]
        mm = np.stack([100 * (1 - (q[..., 0] / q[..., 2] + 0.2) / 0.4),
                       100 * (q[..., 1] / q[..., 2] + 0.2) / 0.4], axis=-1)
        assert np.allclose(mm, d.segments, atol=1e-9)
    hand = dc.Drawing(np.zeros((0, 2)), [], [[[0, 0], [1, 1]]], [0], [[False, True]])
    assert hand.segment_params[0, 0] == 0 and np.isnan(hand.segment_params[0, 1])
    assert not hand.segment_cut.any()


def test_halo_takes_pieces_and_pulls_back_only_at_shared_vertices():
    vl = dc.visible_lines(lute_scene(), dc.View())
    h = dc.Halo(vl.visible)
    assert sorted(h.order.tolist()) == list(range(len(vl.visible.segments)))
    s = h.segments(1.0, 0.2)
    assert np.isfinite(s).all()
    # no neighbour where visibility cut a piece, so no pull-back there
    d = vl.visible
    rows = np.flatnonzero(d.segment_cut[:, 0])
    assert len(rows)
    assert (h.cot[rows, 0] == -np.inf).all()
    inv = np.argsort(h.order)
    whole = rows[np.hypot(*(d.segments[rows, 1] - d.segments[rows, 0]).T) > 5.0]
    whole = whole[h.cot[whole, 1] == -np.inf]
    assert np.array_equal(s[inv[whole], 0], d.segments[whole, 0])
    # pieces of one edge put end to end share nothing there (no 180-degree "neighbour")
    both = dc.composite([vl.visible, vl.hidden])
    hb = dc.Halo(both)
    rows = np.flatnonzero(both.segment_cut.any(axis=1) & ~both.segment_clipped.any(axis=1))
    ends = both.segment_cut[rows]
    assert (hb.cot[rows][ends] == -np.inf).all()


def test_the_hit_index_finds_the_piece_under_the_pointer():
    vl = dc.visible_lines(lute_scene(), dc.View())
    both = dc.composite([vl.visible, vl.hidden])
    idx = HitIndex(both.dots, both.segments, both.scale)
    rng = np.random.default_rng(0)
    for r in rng.choice(len(both.segments), 60, replace=False):
        a, b = both.segments[r]
        if np.hypot(*(b - a)) < 1e-3:
            continue
        x, y = (a + b) / 2
        hit = idx.nearest_segment(x, y, 1e-9)
        assert hit is not None
        # the piece found covers the point: it is r, or lies along it there
        c, d = both.segments[hit]
        cross = (d[0] - c[0]) * (y - c[1]) - (d[1] - c[1]) * (x - c[0])
        assert abs(cross) < 1e-6 * max(1.0, np.hypot(*(d - c)))


def test_the_json_writes_visible_and_hidden_pieces_with_their_params():
    models = lute_scene()
    vl = dc.visible_lines(models, dc.View())
    doc = drawing_to_json(["lute", "candlestick"], dc.View(), vl.visible, hidden=vl.hidden)
    back = json.loads(json.dumps(doc))
    assert len(back["segments"]) == len(vl.visible.segments)
    assert len(back["hidden"]) == len(vl.hidden.segments)
    e = back["hidden"][0]
    assert set(e) == {"edge", "model", "mm", "clipped", "depths", "params"}
    assert e["params"] == vl.hidden.segment_params[0].tolist()
    assert back["segments"][3]["params"] == vl.visible.segment_params[3].tolist()
    # without hidden lines the document is as it was
    plain = drawing_to_json(["lute", "candlestick"], dc.View(), dc.render(models[0]))
    assert "hidden" not in plain and "params" not in plain["segments"][0]
