"""How long the face features take on 1e6 faces (run: .venv/bin/python bench/bench_faces.py).

Two meshes of 1e6 faces each, made afresh:
  grid-tri   a flat 500 x 1000 grid of squares split in triangles (every diagonal and
             every inner edge coplanar: only the boundary is a feature edge)
  sphere-q   a UV sphere of 1000 x 1000 quads, open at the poles (every fold under
             0.4 degrees: only the two rims remain)
and prints the best of three times of dc.feature_edges (angle 1) and of
dc.render(..., cull_back_faces=True) beside a plain render, and feature_edges' CPU
time.  feature_edges must take at most 2 s on each (BOUND_S; the grid is the same
coplanar 500 x 1000 grid as tests/core/test_feature_edges.py's million-face test,
which checks what is kept), counted in the process's CPU time, so that what other
programs on a shared machine do does not count (it runs on one thread, so on a quiet
machine that is its wall time): the script exits 1 past it.  With --quick (1e5
faces, one timing each) the bound is not checked; it is for 1e6 faces.
"""

from __future__ import annotations

import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import durer_core as dc  # noqa: E402
from durer_core.model import FaceRuns  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_render import best_time  # noqa: E402

#: seconds dc.feature_edges may take on each mesh of 1e6 faces, best of three
BOUND_S = 2.0


def _edges_of(flat, k):
    f = flat.reshape(-1, k)
    sides = np.stack([f, np.roll(f, -1, axis=1)], axis=2).reshape(-1, 2)
    return np.unique(np.sort(sides, axis=1), axis=0)


def grid_tri(nx=500, ny=1000):
    x, y = np.meshgrid(np.linspace(-0.4, 0.4, nx + 1), np.linspace(-0.4, 0.4, ny + 1),
                       indexing="ij")
    v = np.column_stack([x.ravel(), y.ravel(), np.full(x.size, 3.0)])
    idx = np.arange(x.size).reshape(nx + 1, ny + 1)
    a, b = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel()
    c, d = idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    flat = np.stack([np.column_stack([a, c, b]), np.column_stack([a, d, c])], 1).ravel()
    return dc.Model(v, _edges_of(flat, 3), FaceRuns(flat, np.full(len(flat) // 3, 3)))


def sphere_quads(nu=1000, nv=1000):
    u = np.linspace(0, 2 * np.pi, nu, endpoint=False)
    t = np.linspace(0.01, np.pi - 0.01, nv + 1)
    uu, tt = np.meshgrid(u, t, indexing="ij")
    v = np.column_stack([np.sin(tt).ravel() * np.cos(uu).ravel(),
                         np.sin(tt).ravel() * np.sin(uu).ravel(),
                         np.cos(tt).ravel() + 3.0])
    idx = np.arange(v.shape[0]).reshape(nu, nv + 1)
    nxt = np.roll(idx, -1, axis=0)
    flat = np.column_stack([idx[:, :-1].ravel(), idx[:, 1:].ravel(),
                            nxt[:, 1:].ravel(), nxt[:, :-1].ravel()]).ravel()
    return dc.Model(v, _edges_of(flat, 4), FaceRuns(flat, np.full(len(flat) // 4, 4)))


def best_wall_and_cpu(fn, repeat: int) -> tuple[float, float]:
    """The least wall time and the least CPU time of this process (s) over the same
    `repeat` calls of `fn`."""
    wall, cpu = [], []
    for _ in range(repeat):
        t, c = time.perf_counter(), time.process_time()
        fn()
        wall.append(time.perf_counter() - t)
        cpu.append(time.process_time() - c)
    return min(wall), min(cpu)


def main(quick: bool) -> int:
    """Print the table; 1 if feature_edges took more than BOUND_S on a full-size mesh."""
    # --quick: 1e5 faces each (a tenth of each side's cells), one timing each
    shrink, runs = (10, 1) if quick else (1, 3)
    print(f"{'mesh':<10} {'faces':>9} {'edges':>9} {'feature_edges':>14} "
          f"{'kept':>9} {'render':>8} {'culled':>8} {'feature cpu':>12}")
    over = []
    for name, make, size in (("grid-tri", grid_tri, (500 // shrink, 1000)),
                             ("sphere-q", sphere_quads, (1000 // shrink, 1000))):
        m = make(*size)
        kept = len(dc.feature_edges(m).edges)
        tf, cpu = best_wall_and_cpu(lambda m=m: dc.feature_edges(m), runs)
        tr = best_time(lambda m=m: dc.render(m), runs)
        tc = best_time(lambda m=m: dc.render(m, cull_back_faces=True), runs)
        print(f"{name:<10} {len(m.faces):>9,} {len(m.edges):>9,} {tf:>13.2f}s "
              f"{kept:>9,} {tr:>7.2f}s {tc:>7.2f}s {cpu:>11.2f}s", flush=True)
        if not quick and cpu > BOUND_S:
            over.append(f"{name} {cpu:.2f} s")
    if quick:
        print(f"(--quick: the {BOUND_S:g} s bound on feature_edges is for 1e6 faces, "
              "not checked)")
    elif over:
        print(f"feature_edges over its {BOUND_S:g} s bound (CPU): {', '.join(over)}")
    else:
        print(f"feature_edges within its {BOUND_S:g} s bound (CPU) on both meshes")
    return 1 if over else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:2] == ["--quick"]))
