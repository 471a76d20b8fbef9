"""models/shelf.py: the generated models are closed, wound outward, in view, and the
committed files are exactly what the script writes."""

import importlib.util

import numpy as np
import pytest

import durer_core as dc

from ..scenes import MODELS
from .solids import closed_parts

spec = importlib.util.spec_from_file_location("shelf", MODELS / "shelf.py")
shelf = importlib.util.module_from_spec(spec)
spec.loader.exec_module(shelf)


@pytest.mark.parametrize("name", sorted(shelf.SHELF))
def test_the_committed_file_is_the_generated_one(name):
    # regenerate with `python models/shelf.py`; never edit these files by hand
    assert (MODELS / name).read_bytes() == shelf.file_bytes(name)


@pytest.mark.parametrize("name", sorted(shelf.SHELF))
def test_every_part_is_closed_and_wound_outward(name):
    m = dc.load_model(MODELS / name)
    parts = closed_parts(m)
    assert parts and sum(len(p.faces) for p in parts) == len(m.faces)
    for p in parts:
        assert p.unpaired == [] and p.volume > 0
    # every face's first three vertices give its outward normal (what a back-face
    # test computes), the same way as the polygon's Newell normal
    for f in m.faces:
        q = m.vertices[f]
        newell = np.cross(q, np.roll(q, -1, axis=0)).sum(axis=0)
        assert np.dot(np.cross(q[1] - q[0], q[2] - q[0]), newell) > 0


def test_the_lute_has_its_parts_and_fits_the_default_view():
    m = dc.load_model(MODELS / "lute.durer")
    parts = closed_parts(m)
    # the body (bowl, soundboard, rosette), the bridge, the neck, the pegbox
    assert len(parts) == 4
    body = max(parts, key=lambda p: len(p.faces))
    assert len(body.faces) > 100
    in_faces = {int(v) for f in m.faces for v in f}
    lines = [e for e in m.edges.tolist() if e[0] not in in_faces or e[1] not in in_faces]
    assert len(lines) == shelf.STRINGS + shelf.PEGS
    # whole in the default view: window +-0.5 at z = 1, nothing clipped
    d = dc.render(m)
    assert len(d.dots) == len(m.vertices)
    q = m.vertices[:, :2] / m.vertices[:, 2:]
    assert (np.abs(q) < 0.45).all() and (m.vertices[:, 2] > 1).all()


def test_the_nonconvex_face_passes_the_back_face_test_but_is_hidden():
    m = dc.load_model(MODELS / "nonconvex.durer")
    v = m.vertices
    step = m.faces[4]                            # the face the file's comment names
    p0, p1, p2 = v[step[:3]]
    n = np.cross(p1 - p0, p2 - p0)
    assert np.dot(p0, n) < 0                     # (P0 - E) . n < 0 with E = 0: "front"
    # hidden: every line of sight to a point of the face enters the front block
    # (z 2.5..3, y -0.8..0.2, x -0.5..0.5) first
    rng = np.random.default_rng(0)
    w = rng.dirichlet(np.ones(len(step)), 200)
    points = w @ v[step]
    at_front = points * (2.75 / points[:, 2:])    # where each ray is halfway through it
    assert ((np.abs(at_front[:, 0]) < 0.5) & (at_front[:, 1] > -0.8) & (at_front[:, 1] < 0.2)).all()
    assert "Face 4" in (MODELS / "nonconvex.durer").read_text()


def test_every_tagged_model_but_the_books_has_a_name_and_says_what_it_is():
    for path in sorted(MODELS.glob("*.durer")):
        if path.name == "book-sample.durer":
            continue
        text = path.read_text()
        assert text.startswith("#") and dc.load_model(path).name, path.name


def test_the_room_puts_the_lute_on_a_table_before_a_wall_in_every_square():
    room = dc.load_model(MODELS / "room.durer")
    lute = dc.load_model(MODELS / "lute.durer")
    k = len(lute.faces)
    # the lute comes first, numbered as in its own file
    assert np.array_equal(room.vertices[:len(lute.vertices)], lute.vertices)
    assert all(np.array_equal(a, b) for a, b in zip(room.faces[:k], lute.faces, strict=False))
    parts = closed_parts(room)
    assert len(parts) == 6                       # the lute's four, the table, the wall
    table, wall = (p for p in parts if min(p.faces) >= k)
    top = max(room.vertices[room.faces[f]][:, 1].max() for f in table.faces)
    assert top == lute.vertices[:, 1].min()      # lying on it
    for n in (40, 150):
        sq = dc.render_squares(room, n=n)
        assert (sq.face >= 0).all(), f"{(sq.face < 0).sum()} squares touch nothing"
        share = [np.isin(sq.face, f).mean() for f in (np.arange(k), table.faces, wall.faces)]
        assert min(share) > 0.1, share
