"""Hidden lines (issue 30): visible_lines against the targets, and the trade between
reading visibility from the graph paper's squares and computing it exactly.

    .venv/bin/python bench/bench_hidden.py [--quick] [--plot docs/bench-hidden.png]

Times: every cell runs in a process of its own (killed after TIMEOUT_S), the model
built beforehand, best of 3 (one run past 5 s), in wall-clock seconds and in the
process's CPU seconds (what the run itself cost, however busy the machine).
Because the machine is shared, each cell also times, in the same process, render()
of the same scene and render_squares(n=200) of it, and gives visible_lines as
ratios of those.  The 1e6 rows run visible_lines on a worker thread with a progress
callback, as the window does, and give the peak RSS of their process (the model
included), and that peak as visible_lines returned (rss_lines_mb: render_squares,
timed after it with the answer held, may peak higher).

The trade (Spot and the tubes): the squares sample visibility at n x n points.  Each
drawn segment is sampled at SAMPLES points; a sample point is judged visible from
the squares when the ray of the square holding its picture position hits one of the
segment's own faces, hits nothing, or hits nothing nearer than the point (z of the
hit >= z of the point, less a hair); the exact lines say whether it lies in a
visible piece.  The share of visible length misjudged is the picture length the
samples stand for where the two disagree, over the total drawn length.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "models"))

import fresh  # noqa: E402

TIMEOUT_S = 240
#: (scene, size asked): the size is faces for the sphere and the tubes.
CELLS = [("lute", 0), ("lute+candlestick", 0), ("spot", 0),
         ("sphere", 6_700), ("tubes", 6_600),
         ("sphere", 66_700), ("tubes", 66_000),
         ("sphere", 667_000), ("tubes", 660_000)]
QUICK = CELLS[:5]
SQUARES = (100, 200, 400, 700, 1000)
SAMPLES = 16


def make(scene: str, size: int):
    import generate

    import durer_core as dc
    path = os.path.join(ROOT, "models")
    if scene == "lute":
        return [dc.load_model(os.path.join(path, "lute.durer"))]
    if scene == "lute+candlestick":
        return [dc.load_model(os.path.join(path, "lute.durer")),
                dc.load_model(os.path.join(path, "candlestick-front.durer"))]
    if scene == "spot":
        return [dc.frame_model(dc.load_model(os.path.join(path, "spot.obj")), dc.View())]
    return [generate.sphere(size) if scene == "sphere" else generate.tubes(size)]


def _best(run, times=3):
    """(best wall seconds, out, best CPU seconds of the process): the machine is
    shared, and CPU time is what the run itself cost."""
    import time
    best = cpu = None
    for _ in range(times):
        t, c = time.perf_counter(), time.process_time()
        out = run()
        s, sc = time.perf_counter() - t, time.process_time() - c
        best = s if best is None else min(best, s)
        cpu = sc if cpu is None else min(cpu, sc)
        if s > 5:
            break
    return best, out, cpu


def time_cell(scene: str, size: int) -> dict:
    import resource
    import threading

    import durer_core as dc
    models = make(scene, size)
    view = dc.View()
    edges = sum(len(m.edges) for m in models)
    big = edges > 500_000
    if big:
        # on a worker thread with progress, as the window runs a slow render
        import time
        calls = []
        box = {}

        def work():
            t, c = time.perf_counter(), time.process_time()
            box["vl"] = dc.visible_lines(models, view, progress=lambda d, n: calls.append(d))
            box["s"], box["cpu"] = time.perf_counter() - t, time.process_time() - c
        th = threading.Thread(target=work)
        th.start()
        th.join()
        s, vl, cpu = box["s"], box["vl"], box["cpu"]
    else:
        s, vl, cpu = _best(lambda: dc.visible_lines(models, view))
        calls = []
    # the peak so far is visible_lines' own (the model included): render_squares,
    # next, may peak higher with the answer still held
    rss_lines = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    r, _, _ = _best(lambda: [dc.render(m, view) for m in models])
    q, _, _ = _best(lambda: dc.render_squares(models, view, n=200), 1 if big else 3)
    return {"s": s, "cpu": cpu, "edges": edges, "faces": sum(len(m.faces) for m in models),
            "render": r, "squares200": q, "visible": len(vl.visible.segments),
            "hidden": len(vl.hidden.segments), "progress_calls": len(calls),
            "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "rss_lines_mb": rss_lines}


def trade_cell(scene: str, n: int) -> dict:
    """Time and misjudged share for the squares at n, and the exact lines' time."""

    import durer_core as dc
    models = make(scene, 20_000 if scene == "tubes" else 0)
    view = dc.View()
    s_lines, vl, _ = _best(lambda: dc.visible_lines(models, view))
    s_sq, sq, _ = _best(lambda: dc.render_squares(models, view, n=n))
    return {"n": n, "lines": s_lines, "squares": s_sq,
            "misjudged": misjudged(models, view, vl, sq)}


def misjudged(models, view, vl, sq) -> float:
    """The share of drawn length whose visibility the squares get wrong (module)."""
    import numpy as np

    import durer_core as dc
    both = dc.composite([vl.visible, vl.hidden])
    hidden = np.repeat([False, True], [len(vl.visible.segments), len(vl.hidden.segments)])
    src = np.concatenate([vl.visible.segment_sources, vl.hidden.segment_sources])
    wrong = total = 0.0
    n = sq.n
    f = (np.arange(SAMPLES) + 0.5) / SAMPLES
    for k, m in enumerate(models):
        rows = np.flatnonzero(src == k)
        if not len(rows):
            continue
        e = m.edges[both.segment_edges[rows]]
        a, b = m.vertices[e[:, 0]], m.vertices[e[:, 1]]
        p = both.segment_params[rows]
        t = p[:, :1] + f[None, :] * (p[:, 1:] - p[:, :1])                  # (r, S)
        pts = a[:, None] + t[..., None] * (b - a)[:, None]                   # (r, S, 3)
        mm = both.segments[rows]
        xy = mm[:, :1] + f[None, :, None] * (mm[:, 1:] - mm[:, :1])          # (r, S, 2)
        j = np.clip((xy[..., 0] / sq.scale * n).astype(int), 0, n - 1)
        i = np.clip((xy[..., 1] / sq.scale * n).astype(int), 0, n - 1)
        hit_model, hit_face, hit = sq.model[i, j], sq.face[i, j], sq.point[i, j]
        faces = _faces_of_edges(m, both.segment_edges[rows])               # (r, 2)
        own = (hit_model == k) & ((hit_face == faces[:, :1]) | (hit_face == faces[:, 1:]))
        with np.errstate(invalid="ignore"):
            nearer = hit[..., 2] < pts[..., 2] * (1 - 1e-9)
        seen = (hit_model < 0) | own | ~nearer
        length = np.hypot(*(mm[:, 1] - mm[:, 0]).T) / SAMPLES
        wrong += float((length[:, None] * (seen == hidden[rows][:, None])).sum())
        total += float(length.sum()) * SAMPLES
    return wrong / total if total else 0.0


def _faces_of_edges(m, edges):
    """(len(edges), 2): up to two faces having each edge as a side (-1 if fewer)."""
    import numpy as np
    out = np.full((len(m.edges), 2), -1, np.int64)
    n = len(m.vertices)
    seen = {}
    for fi, face in enumerate(m.faces):
        f = face.tolist()
        for x, y in zip(f, f[1:] + f[:1], strict=True):
            seen.setdefault(min(x, y) * n + max(x, y), []).append(fi)
    keys = m.edges.min(axis=1) * n + m.edges.max(axis=1)
    for ei, key in enumerate(keys.tolist()):
        fs = seen.get(key, [])[:2]
        out[ei, :len(fs)] = fs
    return out[edges]


def in_a_process(args: list[str]) -> dict | None:
    """Run this file with `args` in a fresh interpreter; None when it took too long."""
    return fresh.in_a_process(os.path.abspath(__file__), args, TIMEOUT_S)


def _s(s: float) -> str:
    return f"{s * 1e3:.0f} ms" if s < 1 else f"{s:.2f} s"


def times_table(cells) -> None:
    print("## visible_lines against the targets\n")
    print("| scene | faces | edges | visible_lines | CPU | ÷ render | ÷ squares n=200 | pieces "
          "visible / hidden | peak RSS |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for scene, size in cells:
        r = in_a_process(["--cell", scene, str(size)])
        if r is None:
            print(f"| {scene} | ~{size:,} | | over {TIMEOUT_S} s | | | | | |", flush=True)
            continue
        extra = f" (worker, {r['progress_calls']} progress calls)" if r["progress_calls"] else ""
        print(f"| {scene} | {r['faces']:,} | {r['edges']:,} | {_s(r['s'])}{extra} | "
              f"{_s(r['cpu'])} | "
              f"{r['s'] / r['render']:.0f}× | {r['s'] / r['squares200']:.1f}× | "
              f"{r['visible']:,} / {r['hidden']:,} | {r['rss_mb']:.0f} MB |", flush=True)
    print()


def trade_table(squares) -> dict:
    print("## The trade: visibility read from the squares against the exact lines\n")
    print("| scene | n | squares | exact lines | visible length misjudged |")
    print("|---|---:|---:|---:|---:|")
    out = {}
    for scene in ("spot", "tubes"):
        for n in squares:
            r = in_a_process(["--trade", scene, str(n)])
            out[(scene, n)] = r
            if r is None:
                print(f"| {scene} | {n} | over {TIMEOUT_S} s | | |", flush=True)
                continue
            print(f"| {scene} | {n} | {_s(r['squares'])} | {_s(r['lines'])} | "
                  f"{100 * r['misjudged']:.2f} % |", flush=True)
    print()
    return out


def plot(trade: dict, squares, path: str) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(11, 4.4))
    for scene, colour in (("spot", "tab:blue"), ("tubes", "tab:orange")):
        rows = [(n, trade[(scene, n)]) for n in squares if trade.get((scene, n))]
        if not rows:
            continue
        ns = [n for n, _ in rows]
        ax_t.loglog(ns, [r["squares"] for _, r in rows], "o-", color=colour,
                    label=f"{scene}: squares")
        ax_t.loglog(ns, [min(r["lines"] for _, r in rows)] * len(ns), "--", color=colour,
                    label=f"{scene}: exact lines")
        ax_m.loglog(ns, [100 * max(r["misjudged"], 1e-6) for _, r in rows], "o-",
                    color=colour, label=scene)
    ax_t.set_ylabel("seconds (best run)")
    ax_m.set_ylabel("visible length misjudged (%)")
    for ax in (ax_t, ax_m):
        ax.set_xlabel("squares a side (n)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Hidden lines: the squares' sampled visibility against exact lines "
                 f"({platform.machine()}, {os.cpu_count()} cores, shared)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"plot: {path}\n")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="up to 1e4 edges; n = 100, 200")
    ap.add_argument("--plot", metavar="PNG", help="write the trade's plot here")
    ap.add_argument("--only", choices=("times", "trade"), help="one part only")
    ap.add_argument("--cell", nargs=2, help=argparse.SUPPRESS)
    ap.add_argument("--trade", nargs=2, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.cell:
        print(json.dumps(time_cell(args.cell[0], int(args.cell[1]))))
        return 0
    if args.trade:
        print(json.dumps(trade_cell(args.trade[0], int(args.trade[1]))))
        return 0
    import numpy as np
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}, numpy {np.__version__}\n")
    if args.only != "trade":
        times_table(QUICK if args.quick else CELLS)
    if args.only != "times":
        squares = SQUARES[:2] if args.quick else SQUARES
        trade = trade_table(squares)
        if args.plot:
            plot(trade, squares, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
