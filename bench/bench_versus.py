"""render() of this tree against render() of an earlier revision, in one process.

    .venv/bin/python bench/bench_versus.py REV      # e.g. a commit before a change
    .venv/bin/python bench/bench_versus.py REV --precision float32
    .venv/bin/python bench/bench_versus.py REV --edges 10000 --runs 15 --cpu

The revision's durer_core is taken from git (`git archive`) into a temporary folder
and imported under another name, so both renderers run side by side, turn about, on
the same scenes (bench/scenes.py, 1,000,000 edges): the ratio holds even when the
shared machine's speed drifts.  Prints the best time of each and the median of the
pairwise ratios new / old.
"""

from __future__ import annotations

import argparse
import importlib
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
sys.path.insert(0, ROOT)

from scenes import inside_scene, random_scene, straddle_scene  # noqa: E402

import durer_core as new  # noqa: E402


def load_revision(rev: str, folder: str):
    """durer_core as it was at `rev`, imported as durer_core_at_rev."""
    archive = subprocess.run(["git", "-C", ROOT, "archive", rev, "durer_core"],
                             check=True, capture_output=True).stdout
    subprocess.run(["tar", "-x", "-C", folder], input=archive, check=True)
    shutil.move(os.path.join(folder, "durer_core"), os.path.join(folder, "durer_core_at_rev"))
    sys.path.insert(0, folder)
    return importlib.import_module("durer_core_at_rev")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rev", help="the git revision to compare with")
    ap.add_argument("--edges", type=int, default=1_000_000)
    ap.add_argument("--runs", type=int, default=9)
    ap.add_argument("--precision", choices=("float64", "float32"), default="float64")
    ap.add_argument("--cpu", action="store_true",
                    help="time CPU (process_time) rather than the wall clock: steadier "
                         "on a shared, loaded machine")
    args = ap.parse_args()
    clock = time.process_time if args.cpu else time.perf_counter
    with tempfile.TemporaryDirectory() as folder:
        old = load_revision(args.rev, folder)
        print(f"## render() now against {args.rev}, {args.edges:,} edges, "
              f"{args.precision}, {args.runs} runs each, turn about"
              f"{', CPU time' if args.cpu else ''}\n")
        print("| scene | then (best) | now (best) | now / then (median of pairs) |")
        print("|---|---:|---:|---:|")
        for name, make in (("mostly inside", inside_scene),
                           ("every edge straddles a plane", straddle_scene),
                           ("random, crossing every plane", random_scene)):
            v, e = make(args.edges)
            then_model, now_model = old.Model(v, e), new.Model(v, e)
            then, now = [], []
            for _ in range(args.runs):
                for model, render, times in ((then_model, old.render, then),
                                             (now_model, new.render, now)):
                    t = clock()
                    render(model, precision=args.precision)
                    times.append(clock() - t)
            ratios = sorted(b / a for a, b in zip(then, now, strict=True))
            print(f"| {name} | {min(then) * 1e3:.3g} ms | {min(now) * 1e3:.3g} ms | "
                  f"{ratios[len(ratios) // 2]:.2f}x |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
