"""Big scenes, made at any size (nothing big is committed):

    python models/generate.py bowl 1000000 spaghetti.durer     # the book's bowl of spaghetti
    python models/generate.py grid 1000000 grid.durer          # a wavy height field
    python models/generate.py tubes 1000000 tubes.durer        # the bowl's strands as tubes
    python models/generate.py sphere 1000000 sphere.durer      # a UV sphere of triangles

All are written in the tagged format and lie in front of the eye, so they open where
they are (the number is edges for bowl and grid, faces for tubes and sphere).
`bowl(edges)`, `grid(edges)`, `tubes(faces)` and `sphere(faces)` return a dc.Model for
scripts and tests.

The bowl: many smooth random curves (strands, as polylines) inside a hemispherical
bowl, with the bowl's own wireframe if asked; the book's example of a scene so complex
that the second method, with its fixed number of grid squares, wins (section 3.2).
The tubes: the same strands swept into thin closed tubes (triangles along, a polygon
cap at each end, wound outward), so that the graph-paper method, which needs faces,
has spaghetti to touch.  The sphere: a closed UV sphere of triangles, at any size.
The grid: a height field in grid order, each vertex joined to its right and lower
neighbours, so consecutive edges share vertices as a real mesh's do.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import durer_core as dc  # noqa: E402
from durer_core.model import FaceRuns  # noqa: E402

#: Where the scenes sit: centred on the line of sight, about this far from the eye.
DEPTH = 3.0
#: Vertices per strand of spaghetti (edges per strand: one fewer).
STRAND_VERTICES = 64


def grid(edges: int, seed: int = 0) -> dc.Model:
    """A wavy n x n height field with about `edges` edges (2 n (n - 1) of them)."""
    n = max(2, int(round((1 + np.sqrt(1 + 2 * edges)) / 2)))
    u, v = np.meshgrid(np.linspace(-1, 1, n), np.linspace(-1, 1, n), indexing="ij")
    rng = np.random.default_rng(seed)
    phase = rng.uniform(0, 2 * np.pi, 2)
    h = 0.15 * np.sin(5 * u + phase[0]) * np.cos(4 * v + phase[1])
    # a sheet of ground tilted toward the eye (0.6 rad), so that its waves show
    c, s = np.cos(0.6), np.sin(0.6)
    verts = np.stack([u, c * h - s * v, s * h + c * v + DEPTH], axis=-1).reshape(-1, 3)
    idx = np.arange(n * n).reshape(n, n)
    across = np.stack([idx[:, :-1].ravel(), idx[:, 1:].ravel()], axis=1)
    down = np.stack([idx[:-1].ravel(), idx[1:].ravel()], axis=1)
    # in grid order: row by row, each row's edges together
    e = np.empty((len(across) + len(down), 2), dtype=np.int64)
    e[: len(across)] = across
    e[len(across):] = down
    return dc.Model(verts, e, name=f"wavy grid {n}x{n}")


def bowl(edges: int, seed: int = 0, wireframe: bool = True) -> dc.Model:
    """Strands of spaghetti in a hemispherical bowl of radius 1, with about `edges`
    edges in all (the bowl's wireframe, when asked, takes a few hundred of them)."""
    rng = np.random.default_rng(seed)
    parts_v, parts_e, base = [], [], 0
    if wireframe:
        v, e = _bowl_wireframe()
        parts_v.append(v)
        parts_e.append(e)
        base = len(v)
        edges -= len(e)
    strands = max(1, edges // (STRAND_VERTICES - 1))
    p = _strands(rng, strands, STRAND_VERTICES)
    verts = p.reshape(-1, 3)
    first = base + np.arange(strands)[:, None] * STRAND_VERTICES
    step = np.arange(STRAND_VERTICES - 1)[None, :]
    e = np.stack([(first + step).ravel(), (first + step + 1).ravel()], axis=1)
    parts_v.append(verts)
    parts_e.append(e)
    return dc.Model(np.concatenate(parts_v), np.concatenate(parts_e),
                    name=f"bowl of spaghetti ({strands} strands)")


def _strands(rng, strands: int, points: int) -> np.ndarray:
    """(strands, points, 3): smooth random walks (sums of a few random sines) inside
    the unit ball below its rim (y <= 0), at depth DEPTH."""
    t = np.linspace(0, 1, points)
    k = np.arange(1, 5)
    amp = rng.normal(0, 0.5, (strands, 3, len(k))) / k
    ph = rng.uniform(0, 2 * np.pi, (strands, 3, len(k)))
    wave = (amp[..., None] * np.sin(2 * np.pi * k[None, None, :, None] * t + ph[..., None])
            ).sum(axis=2)                                  # (strands, 3, points)
    p = np.transpose(wave, (0, 2, 1)) + rng.normal(0, 0.3, (strands, 1, 3))
    r = np.linalg.norm(p, axis=2, keepdims=True)
    p = p / np.maximum(1.0, r / 0.95)
    p[..., 1] = -np.abs(p[..., 1])
    return p + [0.0, 0.0, DEPTH]


def tubes(faces: int, seed: int = 0, sides: int = 6, radius: float = 0.006) -> dc.Model:
    """The bowl's spaghetti as closed tubes with about `faces` faces: each strand a
    tube of `sides` sides (2 triangles per side and segment) capped by a `sides`-gon
    at each end; strands are shortened when there are too few faces for one."""
    rng = np.random.default_rng(seed)
    per_seg = 2 * sides
    segs = int(min(STRAND_VERTICES - 1, max(1, (faces - 2) // per_seg)))
    strands = max(1, faces // (segs * per_seg + 2))
    p = _strands(rng, strands, segs + 1)                   # (s, k, 3)
    tangent = np.gradient(p, axis=1)
    tangent /= np.linalg.norm(tangent, axis=2, keepdims=True)
    # a frame carried along each strand (parallel transport), so the tube never twists
    normal = np.empty_like(p)
    start = np.cross(tangent[:, 0], [0.0, 0.0, 1.0])
    weak = np.linalg.norm(start, axis=1) < 0.1
    start[weak] = np.cross(tangent[weak, 0], [1.0, 0.0, 0.0])
    normal[:, 0] = start / np.linalg.norm(start, axis=1, keepdims=True)
    for i in range(1, segs + 1):
        q = normal[:, i - 1] - np.einsum("ij,ij->i", normal[:, i - 1], tangent[:, i])[:, None] * tangent[:, i]
        normal[:, i] = q / np.linalg.norm(q, axis=1, keepdims=True)
    binormal = np.cross(tangent, normal)
    a = 2 * np.pi * np.arange(sides) / sides
    # ring point = centre + r (cos a n + sin a b): a turns right-handedly about the tangent
    ring = p[:, :, None] + radius * (np.cos(a)[:, None] * normal[:, :, None]
                                     + np.sin(a)[:, None] * binormal[:, :, None])
    verts = ring.reshape(-1, 3)                            # strand, point, side
    idx = np.arange(len(verts)).reshape(strands, segs + 1, sides)
    nxt = np.roll(idx, -1, axis=2)
    a0, b0, c0, d0 = idx[:, :-1], nxt[:, :-1], nxt[:, 1:], idx[:, 1:]
    # (A, next side, next ring) points out: e_theta x tangent = e_radial
    walls = np.concatenate([np.stack([a0, b0, c0], -1).reshape(-1, 3),
                            np.stack([a0, c0, d0], -1).reshape(-1, 3)])
    caps = np.concatenate([idx[:, 0, ::-1], idx[:, -1]])      # facing back, facing forward
    faces_ = FaceRuns(np.concatenate([walls.ravel(), caps.ravel()]),
                      np.r_[np.full(len(walls), 3), np.full(len(caps), sides)])
    edges = np.unique(np.concatenate([_sides(walls), _sides(caps)]), axis=0)
    return dc.Model(verts, edges, faces_, name=f"bowl of spaghetti as tubes ({strands} strands)")


def sphere(faces: int, radius: float = 0.8) -> dc.Model:
    """A closed UV sphere of about `faces` triangles at depth DEPTH: p parallels, 2p
    meridians, two triangles per quad and fans at the poles, wound outward."""
    p = max(3, int(round(np.sqrt(faces / 4))))
    m = 2 * p
    lat = np.linspace(-np.pi / 2, np.pi / 2, p + 1)[1:-1]
    lon = np.linspace(0, 2 * np.pi, m, endpoint=False)
    la, lo = np.meshgrid(lat, lon, indexing="ij")
    v = np.stack([radius * np.cos(la) * np.cos(lo), radius * np.sin(la),
                  radius * np.cos(la) * np.sin(lo)], axis=-1).reshape(-1, 3)
    v = np.concatenate([v, [[0.0, -radius, 0.0], [0.0, radius, 0.0]]]) + [0.0, 0.0, DEPTH]
    south, north = len(v) - 2, len(v) - 1
    idx = np.arange((p - 1) * m).reshape(p - 1, m)
    nx = np.roll(idx, -1, axis=1)
    a, b, c, d = idx[:-1], nx[:-1], nx[1:], idx[1:]
    # rings go y-up, longitude turns x toward z: (a, d, c) has (d - a) x (c - a) outward
    f = np.concatenate([np.stack([a, d, c], -1).reshape(-1, 3), np.stack([a, c, b], -1).reshape(-1, 3),
                        np.stack([np.full(m, south), idx[0], nx[0]], -1),
                        np.stack([np.full(m, north), nx[-1], idx[-1]], -1)])
    return dc.Model(v, _sides(f), f, name=f"UV sphere of {len(f)} triangles")


def _sides(faces: np.ndarray) -> np.ndarray:
    """(e, 2): every side of the faces (f, k), each once."""
    pairs = np.stack([faces, np.roll(faces, -1, axis=1)], axis=-1).reshape(-1, 2)
    return np.unique(np.sort(pairs, axis=1), axis=0)


def _bowl_wireframe(rings: int = 8, meridians: int = 24):
    """(vertices, edges) of the lower half of the unit sphere at depth DEPTH."""
    lat = np.linspace(0, np.pi / 2, rings + 1)[1:]        # below the rim, pole included
    lon = np.linspace(0, 2 * np.pi, meridians, endpoint=False)
    la, lo = np.meshgrid(lat, lon, indexing="ij")
    v = np.stack([np.cos(la) * np.cos(lo), -np.sin(la), np.cos(la) * np.sin(lo)], axis=-1)
    v = v.reshape(-1, 3) + [0.0, 0.0, DEPTH]
    idx = np.arange(rings * meridians).reshape(rings, meridians)
    around = np.stack([idx.ravel(), np.roll(idx, -1, axis=1).ravel()], axis=1)
    down = np.stack([idx[:-1].ravel(), idx[1:].ravel()], axis=1)
    return v, np.concatenate([around, down])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("kind", choices=("bowl", "grid", "tubes", "sphere"))
    ap.add_argument("edges", type=int, help="about how many edges (bowl, grid) or faces (tubes, sphere)")
    ap.add_argument("path", help="the .durer file to write")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-wireframe", action="store_true", help="bowl: strands only")
    args = ap.parse_args(argv)
    if args.edges < 1:
        ap.error("edges must be at least 1")
    if args.kind == "bowl":
        m = bowl(args.edges, args.seed, wireframe=not args.no_wireframe)
    elif args.kind == "tubes":
        m = tubes(args.edges, args.seed)
    elif args.kind == "sphere":
        m = sphere(args.edges)
    else:
        m = grid(args.edges, args.seed)
    dc.save_model(m, args.path)
    print(f"{args.path}: {m.name}, {len(m.vertices):,} vertices, {len(m.edges):,} edges, "
          f"{len(m.faces):,} faces")
    return 0


if __name__ == "__main__":
    sys.exit(main())
