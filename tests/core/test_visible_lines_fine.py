"""The finer depth map (visocclude.fine_size), built for a big scene whose occluders
are thinner than the pairs' grid's squares (the tubes): what it culls is hidden whole
(the Fraction oracle), and the float64 answer is the one without culling, piece for
piece and dot for dot.  The scenes here are small, so the size rule is lowered."""

from __future__ import annotations

import numpy as np
import pytest

import durer_core as dc
from durer_core import visocclude
from tests.core.test_visible_lines_behind import all_pieces
from tests.core.test_visible_lines_cull import check_sound, culled, without_culling
from tests.scenes import generate

pytestmark = pytest.mark.slow


@pytest.fixture
def fine_always(monkeypatch):
    monkeypatch.setattr(visocclude, "FINE_ITEMS", 0)


def test_the_tubes_get_no_map_on_the_pairs_grid_below_the_size_rule():
    m = generate.tubes(3_000)
    assert len(m.edges) < visocclude.FINE_ITEMS
    _, c = culled([m], dc.View())
    assert len(c.items) == 0 and len(c.triangles) == 0


def test_the_fine_map_culls_the_thin_tubes_soundly(fine_always):
    # 1,516 faces: the oracle's cost grows fast with them (18 s an edge at 2,274)
    m = generate.tubes(2_000)
    view = dc.View()
    n_items, _ = check_sound([m], view, limit=4)
    assert n_items >= 20, n_items             # (37 edges; none without the map)
    vl, plain = dc.visible_lines(m, view), without_culling([m], view)
    assert all_pieces(vl) == all_pieces(plain)
    for name in ("visible", "hidden"):
        assert np.array_equal(np.sort(getattr(vl, name).dot_vertices),
                              np.sort(getattr(plain, name).dot_vertices))


def test_the_fine_map_changes_nothing_with_near_and_far_planes(fine_always):
    m = generate.tubes(6_000)
    view = dc.View(near=0.5, far=3.0)
    vl, plain = dc.visible_lines(m, view), without_culling([m], view)
    assert all_pieces(vl) == all_pieces(plain)
    for name in ("visible", "hidden"):
        assert np.array_equal(np.sort(getattr(vl, name).dot_vertices),
                              np.sort(getattr(plain, name).dot_vertices))
