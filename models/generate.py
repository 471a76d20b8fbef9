"""Big scenes, made at any size (nothing big is committed):

    python models/generate.py bowl 1000000 spaghetti.durer     # the book's bowl of spaghetti
    python models/generate.py grid 1000000 grid.durer          # a wavy height field

Both are written in the tagged format and lie in front of the eye, so they open where
they are.  `bowl(edges)` and `grid(edges)` return a dc.Model for scripts and tests.

The bowl: many smooth random curves (strands, as polylines) inside a hemispherical
bowl, with the bowl's own wireframe if asked; the book's example of a scene so complex
that the second method, with its fixed number of grid squares, wins (section 3.2).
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
    # each strand: a smooth random walk (a sum of a few random sines) inside the bowl
    t = np.linspace(0, 1, STRAND_VERTICES)
    k = np.arange(1, 5)
    amp = rng.normal(0, 0.5, (strands, 3, len(k))) / k
    ph = rng.uniform(0, 2 * np.pi, (strands, 3, len(k)))
    wave = (amp[..., None] * np.sin(2 * np.pi * k[None, None, :, None] * t + ph[..., None])
            ).sum(axis=2)                                  # (strands, 3, STRAND_VERTICES)
    p = np.transpose(wave, (0, 2, 1)) + rng.normal(0, 0.3, (strands, 1, 3))
    # into the bowl: inside the unit ball, and below its rim (y <= 0)
    r = np.linalg.norm(p, axis=2, keepdims=True)
    p = p / np.maximum(1.0, r / 0.95)
    p[..., 1] = -np.abs(p[..., 1])
    verts = p.reshape(-1, 3) + [0.0, 0.0, DEPTH]
    first = base + np.arange(strands)[:, None] * STRAND_VERTICES
    step = np.arange(STRAND_VERTICES - 1)[None, :]
    e = np.stack([(first + step).ravel(), (first + step + 1).ravel()], axis=1)
    parts_v.append(verts)
    parts_e.append(e)
    return dc.Model(np.concatenate(parts_v), np.concatenate(parts_e),
                    name=f"bowl of spaghetti ({strands} strands)")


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
    ap.add_argument("kind", choices=("bowl", "grid"))
    ap.add_argument("edges", type=int, help="about how many edges")
    ap.add_argument("path", help="the .durer file to write")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--no-wireframe", action="store_true", help="bowl: strands only")
    args = ap.parse_args(argv)
    if args.edges < 1:
        ap.error("edges must be at least 1")
    if args.kind == "bowl":
        m = bowl(args.edges, args.seed, wireframe=not args.no_wireframe)
    else:
        m = grid(args.edges, args.seed)
    dc.save_model(m, args.path)
    print(f"{args.path}: {m.name}, {len(m.vertices):,} vertices, {len(m.edges):,} edges")
    return 0


if __name__ == "__main__":
    sys.exit(main())
