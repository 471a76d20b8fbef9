"""How long load_model takes on big files (run: .venv/bin/python bench/bench_load.py).

Generates, in a temporary directory, files with about 1e6 edges:
  tagged    a .durer file: a vertTable and a 1e6-row edgeTable
  obj-l     an OBJ wireframe: v lines and 1e6 two-point `l` lines
  obj-quads an OBJ quad grid as Blender writes it (v, vt, vn, f i/t/n), ~1e6 edges
and prints the best of three load times.  The target is 2 s for the first two.
Nothing is committed: the files are made afresh each run.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import durer_core as dc  # noqa: E402
from durer_core.files import READERS  # noqa: E402

EDGES = 1_000_000


def _vertices(n, rng):
    v = rng.uniform(-1, 1, (n, 3))
    v[:, 2] += 3.0
    return v


def write_tagged(path, rng):
    n = EDGES // 2
    v = _vertices(n, rng)
    e = np.stack([np.arange(EDGES) % n, (np.arange(EDGES) * 7 + 1) % n], axis=1)
    e[e[:, 0] == e[:, 1], 1] += 1
    e %= n
    dc.save_model(dc.Model(v, e, name="bench"), path)


def write_obj_lines(path, rng):
    n = EDGES // 2
    v = _vertices(n, rng)
    a = np.arange(EDGES) % n
    b = (a * 7 + 1 + np.arange(EDGES) // n) % n
    b[a == b] = (b[a == b] + 1) % n
    with open(path, "w") as f:
        f.write("# wireframe\no bench\n")
        f.writelines(f"v {x!r} {y!r} {z!r}\n" for x, y, z in v.tolist())
        f.writelines(f"l {i + 1} {j + 1}\n" for i, j in zip(a.tolist(), b.tolist(), strict=True))


def write_obj_quads(path, rng):
    k = int(np.sqrt(EDGES / 2)) + 1         # k x k vertices: 2 k (k - 1) edges
    xs, ys = np.meshgrid(np.linspace(-1, 1, k), np.linspace(-1, 1, k))
    with open(path, "w") as f:
        f.write("# Blender 4.1\nmtllib grid.mtl\no Grid\n")
        f.writelines(f"v {x:.6f} {y:.6f} 3.000000\n" for x, y in zip(xs.ravel(), ys.ravel(), strict=True))
        f.write("vn -0.0000 -0.0000 1.0000\nvt 0.5 0.5\ns 0\nusemtl Material\n")
        for r in range(k - 1):
            base = r * k
            f.writelines(f"f {base + c + 1}/1/1 {base + c + 2}/1/1 {base + c + k + 2}/1/1 "
                         f"{base + c + k + 1}/1/1\n" for c in range(k - 1))


def best_of(fn, repeat=3):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t)
    return min(times), result


def main():
    rng = np.random.default_rng(1)
    rows = []
    with tempfile.TemporaryDirectory() as d:
        for label, ext, writer in (("tagged", ".durer", write_tagged),
                                   ("obj-l", ".obj", write_obj_lines),
                                   ("obj-quads", ".obj", write_obj_quads)):
            path = os.path.join(d, label + ext)
            writer(path, rng)
            size = os.path.getsize(path)
            data = open(path, "rb").read()
            parse_t, parsed = best_of(lambda data=data, ext=ext, path=path: READERS[ext](data, path))
            total_t, m = best_of(lambda path=path: dc.load_model(path))
            rows.append((label, size / 1e6, len(m.vertices), len(m.edges), len(m.faces),
                         parse_t, total_t))
    print(f"{os.cpu_count()} CPUs, numpy {np.__version__}, Python {sys.version.split()[0]}")
    print(f"{'file':<10} {'MB':>6} {'vertices':>9} {'edges':>9} {'faces':>8} "
          f"{'parse s':>8} {'load s':>7}")
    for label, mb, nv, ne, nf, p, t in rows:
        verdict = "met" if t <= 2.0 else "MISSED"
        print(f"{label:<10} {mb:6.1f} {nv:9d} {ne:9d} {nf:8d} {p:8.2f} {t:7.2f}  "
              f"<= 2 s {verdict}")
    print("parse = reading and checking the file; load = parse + building the Model "
          "(best of three each, so load can come out below parse).  Target: 2 s.")


if __name__ == "__main__":
    main()
