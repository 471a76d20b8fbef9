"""The speed/accuracy trade, measured: time per method and size, error per precision,
and a log-log plot of the times.

    .venv/bin/python bench/bench_trade.py [--quick] [--plot docs/bench-trade.png]
    .venv/bin/python bench/bench_trade.py --accuracy      # the error table only

Times: the book's per-vertex loops (Listing 3.6, ported literally to Python), the
naive numpy baseline (no clipping), and render() with strategy vertex and edge in
float32, float64 and exact, at 1e3 ... 1e6 edges, on three scenes (mostly inside, in
random order; every edge straddling a plane; the wavy grid in mesh order).  Each cell
runs in a process of its own (its time and peak RSS cannot leak into the next) and is
killed after 60 s.  Exact precision runs only up to 1e5 edges (about 60 us an edge).

Errors (dc.compare_with_exact, as the window's Tools > Measure the trade): float32
and float64 against exact, over up to 1000 sampled edges of scenes
that push each precision: random, a far model, a scene hugging the near plane, long
edges clipped at the near plane through a 0.1-wide window, edges from near the eye to
far away (their visible pieces a tiny fraction of them), and coordinates near 1e200.
The plot needs matplotlib (`pip install -e '.[bench]'`); the tables do not.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, ROOT)
sys.path.insert(0, os.path.join(ROOT, "models"))

import fresh  # noqa: E402
import plotting  # noqa: E402

TIMEOUT_S = 60
METHODS = ("listing 3.6", "baseline", "vertex float32", "vertex float64", "vertex exact",
           "edge float32", "edge float64", "edge exact")
SCENES = ("inside", "straddle", "grid")
EXACT_MAX = 100_000


def listing_3_6(vtable, etable, xmin=-0.5, xmax=0.5, ymin=-0.5, ymax=0.5, scale=100.0):
    """Listing 3.6, line by line: a Python loop per vertex and per edge (the Dots and
    Segments it adds to the canvas become tuples in lists)."""
    n_points, n_edges = len(vtable), len(etable)
    picture_vertices = [None] * n_points
    dots, segments = [], []
    for i in range(n_points):
        x = vtable[i][0]
        y = vtable[i][1]
        z = vtable[i][2]
        xprime = x / z
        yprime = y / z
        picture_vertices[i] = (scale * (1 - (xprime - xmin) / (xmax - xmin)),
                               scale * (yprime - ymin) / (ymax - ymin))
        dots.append(picture_vertices[i])
    for i in range(n_edges):
        n1 = etable[i][0]
        n2 = etable[i][1]
        segments.append((picture_vertices[n1], picture_vertices[n2]))
    return dots, segments


def make_scene(name: str, m: int):
    import generate
    import numpy as np
    from scenes import inside_scene, straddle_scene

    import durer_core as dc
    if name == "grid":
        g = generate.grid(m)
        return np.array(g.vertices), np.array(g.edges)
    v, e = (inside_scene if name == "inside" else straddle_scene)(m)
    dc.Model(v, e)                                   # the same checks for every scene
    return v, e


def time_cell(method: str, scene: str, m: int) -> dict:
    """In the cell's own process: the best of a few runs, and the peak RSS."""
    import resource
    import time

    import numpy as np
    from baseline import baseline

    import durer_core as dc
    v, e = make_scene(scene, m)
    if method == "listing 3.6":
        vt, et = v.tolist(), e.tolist()          # the book's arrays, not numpy's
        run = lambda: listing_3_6(vt, et)        # noqa: E731
    elif method == "baseline":
        def run():
            with np.errstate(divide="ignore", invalid="ignore"):
                baseline(v, e)
    else:
        model = dc.Model(v, e)
        strategy, precision = method.split()
        run = lambda: dc.render(model, strategy=strategy, precision=precision)  # noqa: E731
    runs = 1 if method.endswith("exact") or m >= 1_000_000 and method == "listing 3.6" else 5
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        run()
        times.append(time.perf_counter() - t)
    return {"s": min(times), "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def in_a_process(args: list[str]) -> dict | None:
    """Run this file with `args` in a fresh interpreter; None when it took too long."""
    return fresh.in_a_process(os.path.abspath(__file__), args, TIMEOUT_S)


def times_table(sizes) -> dict:
    print("## Time per method (best of 5 runs; exact and the 1e6 loops: one run)\n")
    results: dict = {}
    for scene in SCENES:
        print(f"### {scene}\n")
        print("| method | " + " | ".join(f"{m:,} edges" for m in sizes) + " |")
        print("|---|" + "---:|" * len(sizes))
        for method in METHODS:
            cells = []
            for m in sizes:
                if method.endswith("exact") and m > EXACT_MAX:
                    cells.append("not run")
                    continue
                r = in_a_process(["--cell", method, scene, str(m)])
                results[(scene, method, m)] = r
                cells.append("over 60 s" if r is None else _ms(r["s"]))
            print(f"| {method} | " + " | ".join(cells) + " |", flush=True)
        print()
    return results


def _ms(s: float) -> str:
    return f"{s * 1e3:.1f} ms" if s < 1 else f"{s:.2f} s"


# -- accuracy -----------------------------------------------------------------------
def near_and_far_scene(n: int, far_exponent: float, seed: int = 9):
    """(vertices (2n, 3), edges (n, 2)): each edge has one end within distance 1 of
    the eye (a third inside the book's view volume, a third anywhere in the unit
    ball, a third behind the eye) and the other up to 10**far_exponent away (half in
    any direction, half toward the window), in either order: the visible piece can be
    far below 2**-53 of its edge."""
    import numpy as np
    rng = np.random.default_rng(seed)

    def unit(k):
        d = rng.normal(size=(k, 3))
        return d / np.linalg.norm(d, axis=1)[:, None]
    k = n // 3
    z = 10.0 ** rng.uniform(-3, 0, k)
    inside = np.stack([rng.uniform(-0.5, 0.5, k) * z, rng.uniform(-0.5, 0.5, k) * z, z], 1)
    ball = unit(k) * 10.0 ** rng.uniform(-4, 0, (k, 1))
    behind = unit(n - 2 * k) * 10.0 ** rng.uniform(-4, 0, (n - 2 * k, 1))
    behind[:, 2] = -np.abs(behind[:, 2])
    near = np.concatenate([inside, ball, behind])
    rng.shuffle(near)
    h = n // 2
    toward = np.stack([rng.uniform(-1, 1, n - h), rng.uniform(-1, 1, n - h), np.ones(n - h)], 1)
    direction = np.concatenate([unit(h), toward / np.linalg.norm(toward, axis=1)[:, None]])
    far = direction * 10.0 ** rng.uniform(0, far_exponent, (n, 1))
    swap = rng.random(n) < 0.5
    v = np.empty((2 * n, 3))
    v[0::2] = np.where(swap[:, None], far, near)
    v[1::2] = np.where(swap[:, None], near, far)
    return v, np.arange(2 * n).reshape(n, 2)


def accuracy_scenes():
    """(name, model, view) of scenes that push a precision to its limits."""
    import numpy as np
    from scenes import near_aperture_scene, random_scene

    import durer_core as dc
    rng = np.random.default_rng(9)
    v, e = random_scene(100_000)
    yield "random, crossing every plane and the eye", dc.Model(v, e), dc.View()
    far = rng.uniform(-0.5, 0.5, (5000, 3)) + [0, 0, 1e7]          # size 1 at z = 1e7
    fe = rng.integers(0, 5000, (10_000, 2))
    fe = fe[fe[:, 0] != fe[:, 1]]
    w = 0.6e-7
    yield ("a far model (size 1 at z = 1e7)", dc.Model(far, fe),
           dc.View(xmin=-w, xmax=w, ymin=-w, ymax=w))
    near = 1e-3
    hug = np.stack([rng.uniform(-0.4, 0.4, 5000) * near * 2, rng.uniform(-0.4, 0.4, 5000)
                    * near * 2, near * rng.uniform(0.5, 2.0, 5000)], axis=1)
    yield "hugging the near plane (z from near/2 to 2 near)", dc.Model(hug, fe), dc.View(near=near)
    view = dc.View(xmin=0.95, xmax=1.05, ymin=-0.05, ymax=0.05, near=1e-3)
    lv, le = near_aperture_scene(2000, seed=9)
    yield "long edges clipped at the near plane, 0.1-wide window", dc.Model(lv, le), view
    nv, ne = near_and_far_scene(5000, 30)
    yield ("one end within 1 of the eye, the other out to 1e30", dc.Model(nv, ne),
           dc.View())
    big = rng.uniform(-1, 1, (5000, 3)) * 1e200 + [0, 0, 3e200]
    yield "coordinates near 1e200", dc.Model(big, fe), dc.View()


def accuracy_table() -> None:
    import numpy as np

    import durer_core as dc
    print("## Error against exact (mm; 1000 sampled edges; 'differ': edges one side draws "
          "and the other does not)\n")
    print("| scene | float32 max | float32 median | differ | float64 max | float64 median "
          "| differ |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    rng = np.random.default_rng(5)
    for name, model, view in accuracy_scenes():
        sample = np.sort(rng.choice(len(model.edges), size=min(1000, len(model.edges)),
                                    replace=False))
        cells = []
        for precision in ("float32", "float64"):
            try:
                d = dc.render(model, view, precision=precision)
            except ValueError as e:
                cells += [f"refused: {str(e).split(';')[0]}", "", ""]
                continue
            c = dc.compare_with_exact(model, d, view, sample)
            cells += [_mm(c.max_error_mm), _mm(c.median_error_mm),
                      str(c.wrongly_kept + c.wrongly_dropped)]
        print(f"| {name} | " + " | ".join(cells) + " |", flush=True)
    print()


def _mm(x: float | None) -> str:
    return "-" if x is None else f"{x:.2e}"


def plot(results: dict, sizes, path: str) -> None:
    fig, axes = plotting.figure(len(SCENES), (13, 4.6))
    for ax, scene in zip(axes, SCENES, strict=True):
        for method in METHODS:
            pts = [(m, results[(scene, method, m)]["s"]) for m in sizes
                   if results.get((scene, method, m))]
            if pts:
                xs, ys = zip(*pts, strict=True)
                ax.loglog(xs, ys, marker="o", label=method)
        ax.set_title(scene)
    plotting.finish(fig, axes, "edges", "Dürer renderer: time per method", path)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="1e3 and 1e4 edges only")
    ap.add_argument("--plot", metavar="PNG", help="write the log-log plot here")
    ap.add_argument("--accuracy", action="store_true", help="the error table only")
    ap.add_argument("--cell", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.cell:
        method, scene, m = args.cell
        print(json.dumps(time_cell(method, scene, int(m))))
        return 0
    import numpy as np
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}, numpy {np.__version__}\n")
    if args.accuracy:
        accuracy_table()
        return 0
    sizes = [1_000, 10_000] if args.quick else [1_000, 10_000, 100_000, 1_000_000]
    results = times_table(sizes)
    accuracy_table()
    if args.plot:
        plot(results, sizes, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
