"""The generated models of the shelf, and the script that writes them:

    python models/shelf.py            # rewrites lute, candlestick, sphere, nonconvex, room

Each function returns a dc.Model whose faces wind counter-clockwise seen from outside
and whose face-bearing parts are closed (every edge in exactly two faces, once each
way), so that back-face culling and feature edges give a clean picture.  The files
are generated, never edited by hand: tests/core/test_shelf.py checks that this script
reproduces them byte for byte.
"""

from __future__ import annotations

import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import durer_core as dc  # noqa: E402
from durer_core.files import tagged  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


class Parts:
    """Vertices, faces and face-less edges gathered part by part; the model's edges
    are every face's sides (each once) followed by the face-less ones."""

    def __init__(self):
        self.vertices: list[np.ndarray] = []
        self.faces: list[list[int]] = []
        self.lines: list[tuple[int, int]] = []
        self.count = 0

    def add_vertices(self, v) -> np.ndarray:
        """Append vertices (k, 3); returns their indices."""
        v = np.asarray(v, dtype=np.float64).reshape(-1, 3)
        self.vertices.append(v)
        idx = np.arange(self.count, self.count + len(v))
        self.count += len(v)
        return idx

    def add_face(self, *idx) -> None:
        self.faces.append([int(i) for i in idx])

    def add_line(self, a, b) -> None:
        self.lines.append((int(a), int(b)))

    def model(self, name: str, matrix=None, offset=(0.0, 0.0, 0.0)) -> dc.Model:
        m = np.eye(3) if matrix is None else np.asarray(matrix)
        v = np.concatenate(self.vertices) @ m.T + offset
        # round away the last bits of the trigonometry, so the file reads cleanly
        v = np.round(v, 6) + 0.0
        seen, edges = set(), []
        for f in self.faces:
            for a, b in zip(f, f[1:] + f[:1], strict=True):
                if (b, a) not in seen and (a, b) not in seen:
                    seen.add((a, b))
                    edges.append((a, b))
        edges += self.lines
        return dc.Model(v, edges, self.faces, name=name)


def revolve(p: Parts, profile, segments: int, start=0.0, stop=2 * np.pi):
    """A surface of revolution about the y axis: points (r cos θ, y, r sin θ) for each
    (r, y) of `profile`, θ in `segments` steps from `start` to `stop` (a full turn, or
    an open shell).  A profile running from bottom to top gives outward faces; a row
    with r = 0 is one pole vertex, its quads triangles.  Returns the rows of indices."""
    full = np.isclose(stop - start, 2 * np.pi)
    n_theta = segments if full else segments + 1
    theta = start + (stop - start) * np.arange(n_theta) / segments
    rows = []
    for r, y in profile:
        if r == 0:
            i = p.add_vertices([0.0, y, 0.0])[0]
            rows.append(np.full(n_theta, i))
        else:
            pts = np.stack([r * np.cos(theta), np.full(n_theta, y), r * np.sin(theta)], axis=1)
            rows.append(p.add_vertices(pts))
    cols = range(segments)
    for a, b in zip(rows, rows[1:], strict=False):
        for j in cols:
            k = (j + 1) % n_theta
            # the quad (a_j, a_k, b_k, b_j) turns y x θ-wise: outward for a profile
            # running upward; poles make it a triangle
            quad = [a[j], b[j], b[k], a[k]]
            quad = [q for i, q in enumerate(quad) if q not in quad[:i]]
            p.add_face(*quad)
    return rows


def _rotation(axis: str, degrees: float) -> np.ndarray:
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
    m = np.eye(3)
    m[i, i] = m[j, j] = c
    m[i, j], m[j, i] = -s, s
    return m


def box(p: Parts, origin, ex, ey, ez) -> None:
    """A closed parallelepiped: origin + a ex + b ey + c ez for a, b, c in {0, 1};
    (ex, ey, ez) right-handed so the faces below wind outward."""
    o, ex, ey, ez = (np.asarray(a, np.float64) for a in (origin, ex, ey, ez))
    hexahedron(p, [o + a * ex + b * ey + c * ez for c in (0, 1) for b in (0, 1) for a in (0, 1)])


def hexahedron(p: Parts, corners) -> None:
    """A closed six-faced solid from 8 corners listed as index a + 2b + 4c, a, b, c in
    {0, 1}, along three right-handed directions (a box, or a tapering one)."""
    i = p.add_vertices(corners)
    for f in ((0, 2, 3, 1), (4, 5, 7, 6), (0, 1, 5, 4), (2, 6, 7, 3), (0, 4, 6, 2), (1, 3, 7, 5)):
        p.add_face(*i[list(f)])


# -- the lute ---------------------------------------------------------------------------
#: Body length, its largest half-width and the number of ribs of the bowl.
BODY, HALF_WIDTH, RIBS = 1.0, 0.34, 11
NECK, PEGBOX, PEGBOX_BEND = 0.62, 0.34, 78.0
STRINGS, PEGS = 6, 6
#: Steps along the body's profile, points round the rosette.
PROFILE, ROSETTE = 12, 16
#: The pose in degrees: rolled about the long axis (the ribs show), the soundboard tipped
#: up, the neck turned away, and the whole picture turned so the neck runs diagonally.
POSE = (-35.0, 50.0, -30.0, -25.0)
#: How far from the eye the lute's bounding box's centre lies.
DEPTH = 2.1


def _pear(s):
    """Half-width of the body at s in [0, 1] from tail to neck: round at the tail,
    widest at about 0.38, narrowing to the neck's width."""
    # sqrt(s) (1.15 - s) peaks at s = 1.15 / 3 with the value below
    peak = np.sqrt(1.15 / 3) * (1.15 - 1.15 / 3)
    return HALF_WIDTH * np.sqrt(s) * (1.15 - s) / peak


def lute() -> dc.Model:
    """Dürer's lute: a bowl of RIBS ribs, a soundboard with a sunken rosette, bridge,
    neck, a pegbox bent back PEGBOX_BEND degrees with pegs, and face-less strings.

    Local frame: the soundboard in the plane z = 0, the body from y = 0 (tail) to
    y = BODY (neck), the bowl behind it (z > 0), x across.  Then turned three-quarter,
    lying as in the woodcut, centred at depth 3.5 on the line of sight."""
    p = Parts()
    s = np.concatenate([[0.0], 0.5 - 0.5 * np.cos(np.linspace(0, np.pi, PROFILE + 1)[1:])])
    prof = [(_pear(t), BODY * t) for t in s]       # r = 0 at the tail: one pole vertex
    # the bowl: θ from 0 (+x edge) through the back (z > 0) to π (-x edge); each rib a
    # strip between two meridians.  The revolve winds a bottom-to-top profile outward.
    rows = revolve(p, prof, RIBS, 0.0, np.pi)
    tail = rows[0][0]
    right = [r[0] for r in rows[1:]]               # x > 0 edge, tail to neck
    left = [r[-1] for r in rows[1:]]               # x < 0 edge
    top = rows[-1]
    # the neck end of the bowl: a half disk (its outside faces +y)
    p.add_face(*top[::-1])
    # the soundboard, a pear ring (outline) around a round rosette hole, stitched by
    # angle about the rosette's centre; its outside faces -z (toward the strings)
    # (the half disk's straight side closes it across the neck end)
    outline = [tail] + right + left[::-1]
    verts = np.concatenate(p.vertices)
    c = np.array([0.0, 0.6 * BODY, 0.0])
    ring_r, depth, n_ring = 0.11, 0.03, ROSETTE
    a = np.linspace(0, 2 * np.pi, n_ring, endpoint=False)
    circle = np.stack([ring_r * np.cos(a), c[1] + ring_r * np.sin(a), np.zeros(n_ring)], axis=1)
    ring = p.add_vertices(circle)
    floor = p.add_vertices(circle + [0.0, 0.0, depth])
    _stitch(p, outline, verts[outline], list(ring), circle, c)
    # the rosette: a shallow round well, walls facing its axis, floor facing -z
    for j in range(n_ring):
        k = (j + 1) % n_ring
        p.add_face(ring[j], floor[j], floor[k], ring[k])
    p.add_face(*floor[::-1])
    # the bridge, a bar on the soundboard where the strings end
    bw = 0.16
    box(p, (-bw, 0.16 * BODY, -0.025), (2 * bw, 0, 0), (0, 0.035, 0), (0, 0, 0.025))
    # the neck: from the body's end up, its fingerboard flush with the soundboard
    w0, w1, thick = _pear(1.0) * 0.95, 0.075, 0.07
    y0, y1 = BODY, BODY + NECK
    hexahedron(p, [(x * w, y, z) for z in (0, thick) for y, w in ((y0, w0), (y1, w1))
                   for x in (-1, 1)])
    # the pegbox, bent back from the neck's top: a tapering box along d, thick along m
    b = np.radians(PEGBOX_BEND)
    d = np.array([0.0, np.cos(b), np.sin(b)])
    m = np.array([0.0, -np.sin(b), np.cos(b)])
    o = np.array([0.0, y1, 0.0])
    pw0, pw1, pt = w1, 0.045, 0.05
    # corners along -x, d, -m: right-handed, as hexahedron wants
    hexahedron(p, [o + [x * w, 0, 0] + u * d + v * m for v in (0.0, -pt)
                   for u, w in ((0.0, pw0), (PEGBOX, pw1)) for x in (1, -1)])
    # pegs: short stubs out of both sides of the pegbox, alternating sides
    for k in range(PEGS):
        u = PEGBOX * (0.2 + 0.7 * k / (PEGS - 1))
        w = pw0 + (pw1 - pw0) * u / PEGBOX
        side = 1 if k % 2 == 0 else -1
        q = o + u * d - 0.5 * pt * m
        ends = p.add_vertices([q + [side * w, 0, 0], q + [side * (w + 0.08), 0, 0]])
        p.add_line(*ends)
    # strings: from the bridge over the soundboard to the neck's top, off the wood
    xs = np.linspace(-0.06, 0.06, STRINGS)
    for x in xs:
        ends = p.add_vertices([(x * 1.6, 0.175 * BODY, -0.03), (x * 0.9, y1, -0.008)])
        p.add_line(*ends)
    # lying on a table three-quarter as in the woodcut: neck to the left, soundboard up
    # toward the viewer, the bowl's side showing
    roll, tip, turn, rise = POSE
    r = (_rotation("z", rise) @ _rotation("y", turn) @ _rotation("x", tip) @ _rotation("z", -90)
         @ _rotation("y", roll))
    v = np.concatenate(p.vertices) @ r.T
    offset = np.array([0.0, 0.0, DEPTH]) - (v.min(axis=0) + v.max(axis=0)) / 2
    # centre the picture, not the box: shift across until the projection is centred
    for _ in range(20):
        w = v + offset
        q = w[:, :2] / w[:, 2:]
        offset[:2] -= (q.min(axis=0) + q.max(axis=0)) / 2 * DEPTH
    return p.model("lute", r, offset)


def _stitch(p: Parts, a_idx, a_pts, b_idx, b_pts, centre) -> None:
    """Triangles filling the plane ring between an outer loop a and an inner loop b,
    both counter-clockwise in (x, y) and star-shaped about `centre`: the two loops are
    walked together in order of angle about it, each step a triangle.  The triangles
    face -z (reversed), the soundboard's outside."""
    def by_angle(pts):
        ang = np.mod(np.arctan2(pts[:, 1] - centre[1], pts[:, 0] - centre[0]), 2 * np.pi)
        first = int(np.argmin(ang))
        order = np.roll(np.arange(len(pts)), -first)
        ang = ang[order]
        return np.append(order, order[0]), np.append(ang, ang[0] + 2 * np.pi)
    A, aa = by_angle(a_pts)
    B, bb = by_angle(b_pts)
    i = j = 0
    while i < len(A) - 1 or j < len(B) - 1:
        if j == len(B) - 1 or (i < len(A) - 1 and aa[i + 1] <= bb[j + 1]):
            tri = (a_idx[A[i]], a_idx[A[i + 1]], b_idx[B[j]])
            i += 1
        else:
            tri = (a_idx[A[i]], b_idx[B[j + 1]], b_idx[B[j]])
            j += 1
        p.add_face(*tri[::-1])


# -- the woodcut's room -----------------------------------------------------------------
#: The table: half its width, its near and far edges (z), and its thickness; its top
#: is where the lute's lowest point lies.  The wall: a slab behind it (a wall has a
#: back too, so it is a closed solid like the rest), larger than the view there.
#: Both are turned ROOM_TURN degrees about the vertical through (0, 0, ROOM_PIVOT),
#: so the wall recedes to one side, away from the lamp, and the lit soundboard
#: stands out against it; every corner stays in front of the eye (z > 0.1), so the
#: window shows the room where it is instead of framing it.
TABLE_HALF_WIDTH, TABLE_Z, TABLE_THICKNESS = 2.5, (1.2, 3.9), 0.08
WALL_HALF, WALL_Z = 7.0, (4.0, 4.15)
ROOM_TURN, ROOM_PIVOT = 30.0, 2.4


def room() -> dc.Model:
    """The woodcut's room (Dürer, 'Man drawing a lute', 1525, as the chapter tells
    it): the lute lying on a table in front of a wall, so that the string from the
    eye through any square of the default view touches the lute, the table or the
    wall.  The lute comes first, with its own vertex and face numbers."""
    lu = lute()
    p = Parts()
    p.add_vertices(lu.vertices)
    for f in lu.faces:
        p.add_face(*f)
    sides = {frozenset(e) for f in lu.faces for e in zip(f.tolist(), np.roll(f, -1).tolist(),
                                                          strict=True)}
    for a, b in lu.edges.tolist():
        if frozenset((a, b)) not in sides:           # the strings and pegs
            p.add_line(a, b)
    turn = _rotation("y", ROOM_TURN)
    pivot = np.array([0.0, 0.0, ROOM_PIVOT])

    def slab(origin, size):
        o, (sx, sy, sz) = np.asarray(origin, np.float64), size
        corners = [o + (a * sx, b * sy, c * sz) for c in (0, 1) for b in (0, 1) for a in (0, 1)]
        hexahedron(p, [pivot + turn @ (q - pivot) for q in corners])

    top = float(lu.vertices[:, 1].min())             # the lute rests on the table
    z0, z1 = TABLE_Z
    slab((-TABLE_HALF_WIDTH, top - TABLE_THICKNESS, z0), (2 * TABLE_HALF_WIDTH, TABLE_THICKNESS, z1 - z0))
    w0, w1 = WALL_Z
    slab((-WALL_HALF, -WALL_HALF, w0), (2 * WALL_HALF, 2 * WALL_HALF, w1 - w0))
    return p.model("the woodcut's room")


# -- the others -------------------------------------------------------------------------
def sphere(meridians: int = 16, parallels: int = 12, radius: float = 0.8) -> dc.Model:
    """A UV sphere (the book's faceted sphere): `parallels` bands from pole to pole,
    `meridians` around, quads between triangles at the poles; centred at depth 3."""
    p = Parts()
    lat = np.linspace(-np.pi / 2, np.pi / 2, parallels + 1)
    prof = [(0.0 if k in (0, parallels) else radius * np.cos(t), radius * np.sin(t))
            for k, t in enumerate(lat)]
    revolve(p, prof, meridians)
    return p.model(f"UV sphere {meridians}x{parallels}", offset=(0.0, 0.0, 3.0))


def candlestick(segments: int = 24) -> dc.Model:
    """A turned brass candlestick with its candle, one closed surface of revolution
    (base, knop, stem, drip pan, candle), and the wick as a face-less edge; standing
    upright at depth 3, for compositing with the lute."""
    p = Parts()
    prof = [(0.0, 0.0), (0.30, 0.0), (0.30, 0.04), (0.22, 0.07), (0.08, 0.12),
            (0.06, 0.30), (0.10, 0.34), (0.06, 0.38), (0.05, 0.52), (0.18, 0.55),
            (0.18, 0.58), (0.045, 0.58), (0.045, 1.05), (0.0, 1.05)]
    rows = revolve(p, prof, segments)
    wick = p.add_vertices([(0.0, 1.12, 0.0)])
    p.add_line(rows[-1][0], wick[0])
    return p.model("candlestick", offset=(0.0, -0.56, 3.0))


def nonconvex() -> dc.Model:
    """Exercise 3.3(c): an L-shaped block, seen from the eye at the origin, whose
    step face is front-facing yet hidden.

    Side view (y up, z away from the eye): a tall block in front (z 2.5..3, y -0.8..0.2)
    and a low one behind it (z 3..4, y -0.8..-0.3), one solid, x from -0.5 to 0.5.
    The step's top (y = -0.3, normal +y) has (P0 - E) . n = -0.3 < 0, so the back-face
    test calls it visible; but every line of sight to it passes through the tall front
    block first, so the eye cannot see it."""
    p = Parts()
    # the L profile in (y, z), counter-clockwise seen from -x; it starts at a convex
    # corner so that every face's first three vertices give its outward normal
    prof = [(-0.8, 2.5), (-0.8, 4.0), (-0.3, 4.0), (-0.3, 3.0), (0.2, 3.0), (0.2, 2.5)]
    right = p.add_vertices([(0.5, y, z) for y, z in prof])
    left = p.add_vertices([(-0.5, y, z) for y, z in prof])
    p.add_face(*left)
    p.add_face(right[0], *right[1:][::-1])
    n = len(prof)
    for j in range(n):
        k = (j + 1) % n
        p.add_face(left[j], right[j], right[k], left[k])
    return p.model("nonconvex L block (Exercise 3.3c)")


#: file name -> (the function, the comment lines that say what the model is)
SHELF = {
    "lute.durer": (lute, [
        "Duerer's lute (the woodcut 'Man drawing a lute', 1525): a pear-shaped bowl of",
        f"{RIBS} ribs, a soundboard with a sunken rosette and a bridge, a neck, a pegbox",
        f"bent back {PEGBOX_BEND:g} degrees with pegs, and {STRINGS} strings (face-less edges).",
        "Closed parts wound counter-clockwise from outside; made by models/shelf.py."]),
    "room.durer": (room, [
        "The woodcut's room: Duerer's lute (as in lute.durer, its faces first) lying on a",
        "table in front of a wall, so that every square of the default view touches the",
        "lute, the table or the wall, as the chapter's graph-paper method has it.  The",
        "table and the wall are closed boxes; made by models/shelf.py."]),
    "candlestick.durer": (candlestick, [
        "A turned candlestick with its candle (one closed surface of revolution) and a",
        "wick (a face-less edge); made by models/shelf.py."]),
    "sphere.durer": (sphere, [
        "A faceted sphere (CGPP 3e section 3.3): a UV sphere of radius 0.8 at depth 3,",
        "16 meridians by 12 bands, quads and polar triangles; made by models/shelf.py."]),
    "nonconvex.durer": (nonconvex, [
        "Exercise 3.3(c): back-face culling alone is right only for convex shapes.",
        "An L-shaped block: a tall part in front (z 2.5..3) and a low step behind (z 3..4).",
        "Face 4, the step's top (y = -0.3, outward normal +y), has (P0 - E) . n = -0.3 < 0",
        "for the eye E at the origin, so culling keeps it as a front face; yet the tall",
        "front part hides it entirely: every line of sight to it passes through that part.",
        "Made by models/shelf.py."]),
}


def file_bytes(name: str) -> bytes:
    """The file `name` of SHELF as this script writes it: the comment lines, then the
    model in the tagged format."""
    make, comment = SHELF[name]
    return ("".join(f"# {line}\n" for line in comment)).encode("utf-8") + tagged.write(make())


def main(argv=None) -> int:
    for name in SHELF:
        path = os.path.join(HERE, name)
        with open(path, "wb") as f:
            f.write(file_bytes(name))
        m = dc.load_model(path)
        print(f"{name}: {m.name}, {len(m.vertices)} vertices, {len(m.edges)} edges, "
              f"{len(m.faces)} faces")
    return 0


if __name__ == "__main__":
    sys.exit(main())
