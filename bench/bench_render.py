"""Render benchmarks: render() against the no-clipping baseline, and the
strategy x precision x size table with errors against the exact renderer.

    .venv/bin/python bench/bench_render.py [--quick]

Times are the best of several runs (the machine is shared; the best run is the one
least disturbed).  Errors are the largest and median distance in mm between a
segment end and the exact (Fraction) answer, over a sample of edges.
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


def errors(model: dc.Model, d: dc.Drawing, sample: np.ndarray, view: dc.View | None = None):
    """(max, median end error in mm, disagreements) of `d` against exact over the
    edges `sample`; a disagreement is an edge one side draws and the other does not
    (allowed only within rounding of a plane)."""
    sub = dc.Model(model.vertices, model.edges[sample])
    ex = dc.render(sub, view, precision="exact")
    got = dict(zip(d.segment_edges.tolist(), d.segments, strict=True))
    want = {int(sample[j]): s for j, s in zip(ex.segment_edges.tolist(), ex.segments, strict=True)}
    errs = [np.abs(got[e] - s).max() for e, s in want.items() if e in got]
    in_sample = set(sample.tolist())
    disagree = len(set(want) ^ (set(got) & in_sample))
    if not errs:
        return float("nan"), float("nan"), disagree
    return float(np.max(errs)), float(np.median(errs)), disagree


def table(sizes, repeat: int, exact_limit: int) -> None:
    print("## strategy x precision x size (random scenes crossing every plane)\n")
    print("| edges | strategy | precision | ms | max error mm | median error mm | "
          "drawn by one side only |")
    print("|---:|---|---|---:|---:|---:|---:|")
    rng = np.random.default_rng(5)
    for m in sizes:
        v, e = random_scene(m)
        model = dc.Model(v, e)
        sample = np.sort(rng.choice(m, size=min(m, 1000), replace=False))
        for strategy in dc.STRATEGIES:
            for precision in dc.PRECISIONS:
                if precision == "exact" and m > exact_limit:
                    continue
                reps = 1 if precision == "exact" else repeat
                t = best_time(lambda model=model, precision=precision, strategy=strategy:
                              dc.render(model, precision=precision, strategy=strategy), reps)
                if precision == "exact":         # the reference itself: time only
                    print(f"| {m:,} | {strategy} | {precision} | {t * 1e3:.1f} | "
                          f"(reference) | (reference) | |")
                    continue
                d = dc.render(model, precision=precision, strategy=strategy)
                mx, med, dis = errors(model, d, sample)
                print(f"| {m:,} | {strategy} | {precision} | {t * 1e3:.1f} | "
                      f"{mx:.2e} | {med:.2e} | {dis} |")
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
