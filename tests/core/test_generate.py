"""models/generate.py: the big scenes, at the size asked for, in front of the eye."""


import numpy as np
import pytest

import durer_core as dc

from ..scenes import generate


@pytest.mark.parametrize("edges", [1, 500, 20_000])
def test_the_grid_is_a_height_field_in_grid_order(edges):
    m = generate.grid(edges)
    n = int(round(np.sqrt(len(m.vertices))))
    assert n * n == len(m.vertices) and len(m.edges) == 2 * n * (n - 1)
    assert abs(len(m.edges) - edges) <= max(4 * n, 4)
    # every edge joins a vertex to its right or lower neighbour, rows in order
    d = m.edges[:, 1] - m.edges[:, 0]
    assert set(np.unique(d).tolist()) <= {1, n}
    assert (np.diff(m.edges[d == 1, 0]) >= 0).all()
    assert (m.vertices[:, 2] > 1).all()


@pytest.mark.parametrize("wireframe", [True, False])
def test_the_bowl_holds_its_spaghetti(wireframe):
    m = generate.bowl(10_000, wireframe=wireframe)
    assert 9_000 <= len(m.edges) <= 10_000
    centre = np.array([0, 0, generate.DEPTH])
    r = np.linalg.norm(m.vertices - centre, axis=1)
    assert (r <= 1 + 1e-12).all() and (m.vertices[:, 1] <= 1e-12).all()   # below the rim
    # strands are polylines: consecutive vertices, never a jump between strands
    base = len(generate._bowl_wireframe()[0]) if wireframe else 0
    strands = m.edges[m.edges[:, 0] >= base]
    assert (strands[:, 1] - strands[:, 0] == 1).all()
    assert not ((strands[:, 1] - base) % generate.STRAND_VERTICES == 0).any()
    d = dc.render(m)
    assert len(d.segments) == len(m.edges)            # the whole bowl is in view


def test_the_command_line_writes_a_file_that_loads_back(tmp_path, capsys):
    out = tmp_path / "bowl.durer"
    assert generate.main(["bowl", "3000", str(out), "--seed", "3"]) == 0
    assert "bowl.durer: bowl of spaghetti" in capsys.readouterr().out
    assert dc.load_model(str(out)) == generate.bowl(3000, seed=3)
    with pytest.raises(SystemExit):
        generate.main(["grid", "0", str(out)])


@pytest.mark.slow
@pytest.mark.parametrize("faces", [100, 5_000, 40_000])
def test_the_tubes_and_the_sphere_are_closed_wound_outward_and_in_view(faces):
    from .solids import closed_parts
    for m in (generate.tubes(faces), generate.sphere(faces)):
        assert 0.4 * faces <= len(m.faces) <= 1.05 * faces, (m.name, len(m.faces))
        parts = closed_parts(m)
        assert all(p.unpaired == [] and p.volume > 0 for p in parts), m.name
        # every side of every face is an edge, once
        assert len(m.edges) == len({tuple(sorted(e)) for e in m.edges.tolist()})
        assert len(m.edges) == sum(len(f) for f in m.faces) // 2
        assert len(dc.render(m).dots) == len(m.vertices)          # wholly in view
    t = generate.tubes(faces)
    strands = int(t.name.split("(")[1].split()[0])
    assert len(parts) >= 1 and len(closed_parts(t)) == strands


@pytest.mark.slow
def test_the_tubes_follow_the_bowls_strands():
    # thin: every tube vertex lies within the radius of its strand's polyline
    t = generate.tubes(20_000, seed=4, sides=5, radius=0.01)
    rings = t.vertices.reshape(-1, 5, 3)
    centre = rings.mean(axis=1, keepdims=True)
    assert np.allclose(np.linalg.norm(rings - centre, axis=2), 0.01, rtol=1e-9)
    r = np.linalg.norm(centre.reshape(-1, 3) - [0, 0, generate.DEPTH], axis=1)
    assert (r <= 0.95 + 1e-9).all()
