"""models/generate.py: the big scenes, at the size asked for, in front of the eye."""

import importlib.util
from pathlib import Path

import numpy as np
import pytest

import durer_core as dc

PATH = Path(__file__).resolve().parents[2] / "models" / "generate.py"
spec = importlib.util.spec_from_file_location("generate", PATH)
generate = importlib.util.module_from_spec(spec)
spec.loader.exec_module(generate)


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
