"""Render benchmarks: render() against the no-clipping baseline, and the
strategy x precision x size table with errors against the exact renderer
(dc.measure_trade, as the window's Tools > Measure the trade).

    .venv/bin/python bench/bench_render.py [--quick]

Times are the best of several runs (the machine is shared; the best run is the one
least disturbed).  Errors are the largest and median, over a sample of edges, of
each edge's larger distance in mm between a segment end and the exact (Fraction)
end (dc.compare_with_exact).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from baseline import baseline, clip_floor  # noqa: E402
from scenes import grid_scene, inside_scene, random_scene, straddle_scene  # noqa: E402

import durer_core as dc  # noqa: E402


def best_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def targets(m: int, repeat: int) -> None:
    print(f"## render() against the baseline, {m:,} edges (best of {repeat})\n")
    print("| scene | baseline ms | render ms | ratio | target |")
    print("|---|---:|---:|---:|---:|")
    for name, make, target in (("mostly inside", inside_scene, 2.0),
                               ("a mesh in mesh order (the wavy grid)", grid_scene, 2.0),
                               ("every edge straddles a plane", straddle_scene, 5.0)):
        v, e = make(m)
        model = dc.Model(v, e)
        with np.errstate(divide="ignore", invalid="ignore"):
            tb = best_time(lambda model=model: baseline(model.vertices, model.edges), repeat)
        tr = best_time(lambda model=model: dc.render(model), repeat)
        ok = "met" if tr / tb <= target else "MISSED"
        print(f"| {name} | {tb * 1e3:.1f} | {tr * 1e3:.1f} | {tr / tb:.2f}x | "
              f"<= {target:g}x {ok} |")
    print()


def straddling(sizes, repeat: int) -> None:
    """render() on the scene where every edge straddles a plane, by size, against the
    baseline and against the floor (the baseline plus one gather, one divide and the
    projection of every edge's clipped end), all timed turn about in this process."""
    print(f"## every edge straddles a plane: render() against the baseline and the "
          f"floor (best of {repeat}, turn about)\n")
    print("| edges | baseline ms | floor ms | render ms | floor / baseline | "
          "render / baseline | render / floor | aim |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for m in sizes:
        v, e = straddle_scene(m)
        model = dc.Model(v, e)
        reps = max(1, 100_000 // m)           # small scenes: the best of several calls
        times: dict[str, list[float]] = {"base": [], "floor": [], "render": []}
        calls = {"base": lambda model=model: baseline(model.vertices, model.edges),
                 "floor": lambda model=model: clip_floor(model.vertices, model.edges),
                 "render": lambda model=model: dc.render(model)}
        with np.errstate(divide="ignore", invalid="ignore"):
            for _ in range(repeat):
                for name, fn in calls.items():
                    times[name].append(best_time(fn, reps))
        tb, tf, tr = (min(times[k]) for k in ("base", "floor", "render"))
        ok = "met" if tr / tb <= 3 else "missed"
        print(f"| {m:,} | {tb * 1e3:.2f} | {tf * 1e3:.2f} | {tr * 1e3:.2f} | {tf / tb:.2f}x | "
              f"{tr / tb:.2f}x | {tr / tf:.2f}x | <= 3x {ok} |")
    print()


def _mm(x: float | None) -> str:
    return "-" if x is None else f"{x:.2e}"


def table(sizes, repeat: int, exact_limit: int) -> None:
    """dc.measure_trade on random scenes: float times on the whole scene, errors over
    1000 sampled edges; exact (the reference) timed on the whole scene up to
    exact_limit edges."""
    print("## strategy x precision x size (random scenes crossing every plane)\n")
    print("| edges | strategy | precision | ms | max error mm | median error mm | "
          "drawn by one side only |")
    print("|---:|---|---|---:|---:|---:|---:|")
    for m in sizes:
        v, e = random_scene(m)
        model = dc.Model(v, e)
        trade = dc.measure_trade(model, sample=1000, runs=repeat, seed=5)
        for r in trade.rows:
            if r.precision == "exact":         # the reference itself: time only
                if m > exact_limit:
                    continue
                t = r.seconds if not r.estimated else best_time(
                    lambda model=model, r=r: dc.render(model, precision="exact",
                                                       strategy=r.strategy), 1)
                print(f"| {m:,} | {r.strategy} | {r.precision} | {t * 1e3:.1f} | "
                      f"(reference) | (reference) | |")
                continue
            print(f"| {m:,} | {r.strategy} | {r.precision} | {r.seconds * 1e3:.1f} | "
                  f"{_mm(r.max_error_mm)} | {_mm(r.median_error_mm)} | "
                  f"{r.wrongly_kept + r.wrongly_dropped} |", flush=True)
    print()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller sizes, fewer runs")
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}, numpy {np.__version__}\n")
    if args.quick:
        targets(100_000, 3)
        straddling([10_000, 100_000], 3)
        table([1_000, 10_000], 3, 1_000)
    else:
        targets(1_000_000, 7)
        straddling([10_000, 100_000, 1_000_000], 7)
        table([1_000, 10_000, 100_000, 1_000_000], 5, 10_000)
    return 0


if __name__ == "__main__":
    sys.exit(main())
