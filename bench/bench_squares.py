"""The chapter's trade-off, measured: the first method (render: every edge projected
and clipped) against the second (render_squares: one ray per square), as scenes
grow from 1e2 to 1e6 faces, at n = 100, 200 and 300 squares a side; and how the
second method's picture converges as n grows.

    .venv/bin/python bench/bench_squares.py [--quick] [--plot docs/bench-squares.png]

Scenes: the book's cube, the shelf's lute, a UV sphere of triangles and the bowl of
spaghetti as thin tubes (models/generate.py), each built in the cell's own process
(nothing big is committed or written).  Every cell runs in a process of its own and
is killed after 60 s; a method and n that took too long at one size is not run at
the larger ones.  Times are the best of 3 runs (one run past 5 s), the model built
beforehand; render_squares' time includes its triangulation and binning.

Rotate clicks (the graph-paper method made interactive): in one process per scene, a
turned copy, `dc.render_squares(model.rotated(...), view, n=200)`, timed turn about
with `dc.render` of the same turned model (the first method); the first call, which
keeps the model's pose-free triangles, apart; the click's extra peak memory over what
was allocated before it (tracemalloc); and, where they are installed (optional, not
in any extra: `pip install open3d embreex`), Open3D's RaycastingScene and Embree
(embreex) built and cast per click on the same rays and triangles, as anchors.

Convergence (on the lute): the share of the 2n picture's squares whose face differs
from that of the n picture's square holding their centre.  (The n picture's own
centres give the same rays at 2n, so comparing there would always agree.)
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, ROOT)
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(ROOT, "models"))

import fresh  # noqa: E402
import plotting  # noqa: E402

TIMEOUT_S = 60
SIZES = (100, 1_000, 10_000, 100_000, 1_000_000)
SQUARES = (100, 200, 300)
METHODS = ("render", "squares", "squares brute")


def make(scene: str, faces: int):
    import generate

    import durer_core as dc
    if scene == "cube":
        return dc.cube()
    if scene == "lute":
        return dc.load_model(os.path.join(ROOT, "models", "lute.durer"))
    return generate.sphere(faces) if scene == "sphere" else generate.tubes(faces)


def time_cell(method: str, scene: str, faces: int, n: int) -> dict:
    import resource
    import time

    import durer_core as dc
    m = make(scene, faces)
    if method == "render":
        run = lambda: dc.render(m)                                         # noqa: E731
    else:
        run = lambda: dc.render_squares(m, n=n, accelerate=method == "squares")  # noqa: E731
    times = []
    for _ in range(3):
        t = time.perf_counter()
        run()
        times.append(time.perf_counter() - t)
        if times[-1] > 5:
            break
    return {"s": min(times), "faces": len(m.faces), "edges": len(m.edges),
            "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}


def in_a_process(args: list[str]) -> dict | None:
    """Run this file with `args` in a fresh interpreter; None when it took too long."""
    return fresh.in_a_process(os.path.abspath(__file__), args, TIMEOUT_S)


def cells(sizes, squares):
    """(scene, asked faces) in order of size."""
    yield "cube", 6
    yield "lute", 209
    for scene in ("sphere", "tubes"):
        for f in sizes:
            yield scene, f


#: Left out of --quick: (method, faces from) whose cells the full run knows take
#: 10 s to over the 60 s cut (brute force from 1e4 faces: 10.5-45 s at n = 100-200).
QUICK_LEAVES_OUT = (("squares brute", 10_000),)


def times_table(sizes, squares, quick: bool = False) -> dict:
    results: dict = {}
    print("## render (segments) against render_squares (rays), seconds\n")
    cols = ["render"] + [f"{m} n={n}" for m in METHODS[1:] for n in squares]
    print("| scene | faces | edges | " + " | ".join(cols) + " | peak RSS |")
    print("|---|---:|---:|" + "---:|" * (len(cols) + 1))
    too_slow: set = set()
    for scene, f in cells(sizes, squares):
        row, info = [], None
        for method in METHODS:
            for n in (squares if method != "render" else [0]):
                key = (scene, method, n)
                if key in too_slow:
                    row.append("skipped")
                    continue
                if quick and any(method == m and f >= lo for m, lo in QUICK_LEAVES_OUT):
                    row.append("left out")
                    continue
                r = in_a_process(["--cell", method, scene, str(f), str(n)])
                results[(scene, f, method, n)] = r
                if r is None:
                    too_slow.add(key)
                    row.append("over 60 s")
                else:
                    info = info or r
                    info["rss_mb"] = max(info["rss_mb"], r["rss_mb"])
                    row.append(_s(r["s"]))
        faces = f"{info['faces']:,}" if info else f"~{f:,}"
        edges = f"{info['edges']:,}" if info else ""
        rss = f"{info['rss_mb']:.0f} MB" if info else ""
        print(f"| {scene} | {faces} | {edges} | " + " | ".join(row) + f" | {rss} |", flush=True)
    print("\n(skipped: that method and n took over 60 s at a smaller size"
          + ("; left out by --quick: " + ", ".join(f"{m} from {lo:,} faces (10 s to over 60 s a cell "
                                                  "in the full run)" for m, lo in QUICK_LEAVES_OUT)
             if quick else "") + ")\n")
    return results


def crossover(results: dict, sizes, squares) -> None:
    print("## Crossover: the smallest scene where the squares (binned) beat render\n")
    print("| scene | " + " | ".join(f"n={n}" for n in squares) + " |")
    print("|---|" + "---:|" * len(squares))
    for scene in ("sphere", "tubes"):
        row = []
        for n in squares:
            hit = f"none up to {sizes[-1]:,} faces"
            for f in sizes:
                r, s = results.get((scene, f, "render", 0)), results.get((scene, f, "squares", n))
                if r and s and s["s"] < r["s"]:
                    hit = f"{s['faces']:,} faces ({_s(s['s'])} vs {_s(r['s'])})"
                    break
            row.append(hit)
        print(f"| {scene} | " + " | ".join(row) + " |")
    print()


CLICKS = 7


def click_cell(scene: str, faces: int, n: int) -> dict:
    """In the cell's own process: medians of CLICKS rotate clicks, turn about."""
    import time
    import tracemalloc

    import numpy as np

    import durer_core as dc
    from durer_core.triangulate import triangulate
    m = make(scene, faces)
    view = dc.View()
    t = time.perf_counter()
    dc.render_squares(m, view, n=n)
    first = time.perf_counter() - t
    anchors = _anchors()
    tris = triangulate(m)[0] if anchors else None
    times: dict = {"render": [], "squares": [], **{k: [] for k in anchors}}
    agree: dict = {k: [] for k in anchors}
    for k in range(CLICKS):
        angle = 0.05 * (k + 1)
        turned = m.rotated("xz", angle)
        t = time.perf_counter()
        dc.render(turned, view)
        times["render"].append(time.perf_counter() - t)
        t = time.perf_counter()
        sq = dc.render_squares(m.rotated("xz", angle), view, n=n)
        times["squares"].append(time.perf_counter() - t)
        for name, cast in anchors.items():
            t = time.perf_counter()
            hit = cast(turned.vertices, tris, _directions(view, n))
            times[name].append(time.perf_counter() - t)
            agree[name].append(float(((hit >= 0) == (sq.face.reshape(-1) >= 0)).mean()))
    tracemalloc.start()
    before = tracemalloc.get_traced_memory()[0]
    dc.render_squares(m.rotated("xz", 0.5), view, n=n)
    extra = (tracemalloc.get_traced_memory()[1] - before) / 2 ** 20
    tracemalloc.stop()
    med = {k: float(np.median(v)) for k, v in times.items()}
    ratio = float(np.median(np.array(times["squares"]) / np.array(times["render"])))
    return {"faces": len(m.faces), "first_s": first, "extra_mb": extra, "ratio": ratio, "s": med,
            "agree": {k: float(np.mean(v)) for k, v in agree.items()}}


def _directions(view, n: int):
    """(n*n, 3) float32: the squares' rays (x', y', 1), square [i, j] at i * n + j."""
    import numpy as np
    j = np.arange(n)
    xs = view.xmin + view.width * (1 - (j + 0.5) / n)
    ys = view.ymin + (view.ymax - view.ymin) * ((j + 0.5) / n)
    d = np.stack(np.broadcast_arrays(xs[None, :], ys[:, None], 1.0), axis=-1)
    return np.ascontiguousarray(d.reshape(-1, 3), dtype=np.float32)


def _anchors() -> dict:
    """{name: cast(vertices, triangles, directions) -> (n*n,) hit triangle or -1}
    for the ray casters installed: each builds its scene and casts, as a click would."""
    import numpy as np
    out = {}
    try:
        import open3d as o3d

        def open3d_cast(v, t, d):
            scene = o3d.t.geometry.RaycastingScene()
            scene.add_triangles(o3d.core.Tensor(v.astype(np.float32)), o3d.core.Tensor(t.astype(np.uint32)))
            rays = np.concatenate([np.zeros_like(d), d], axis=1)
            ids = scene.cast_rays(o3d.core.Tensor(rays))["primitive_ids"].numpy()
            return np.where(ids == np.iinfo(np.uint32).max, -1, ids.astype(np.int64))
        out["Open3D"] = open3d_cast
    except Exception:          # not installed, or its libraries missing (libusb)
        pass
    try:
        from embreex import rtcore_scene
        from embreex.mesh_construction import TriangleMesh

        def embree_cast(v, t, d):
            scene = rtcore_scene.EmbreeScene()
            TriangleMesh(scene, v.astype(np.float32), t.astype(np.int32))
            return scene.run(np.zeros_like(d), d).astype(np.int64)
        out["Embree"] = embree_cast
    except Exception:
        pass
    return out


def clicks_table(sizes, n: int = 200) -> None:
    print(f"## Rotate clicks of the graph-paper method, n = {n} (medians of {CLICKS}, turn about)\n")
    names = list(_anchors())
    print("| scene | faces | dc.render | render_squares click | click / render | first call "
          "| extra peak | " + " | ".join(names + ["agree"] if names else []) + (" |" if names else "|"))
    print("|---|---:|---:|---:|---:|---:|---:|" + "---:|" * (len(names) + bool(names)))
    for scene in ("sphere", "tubes"):
        for f in sizes:
            try:
                out = subprocess.run([sys.executable, os.path.abspath(__file__), "--click", scene, str(f),
                                      str(n)], capture_output=True, text=True, timeout=4 * TIMEOUT_S,
                                     check=True)
            except subprocess.TimeoutExpired:
                print(f"| {scene} | ~{f:,} | skipped: over {4 * TIMEOUT_S} s |", flush=True)
                continue
            r = json.loads(out.stdout.strip().splitlines()[-1])
            s = r["s"]
            cells = [_s(s[k]) for k in names]
            if names:
                cells.append(", ".join(f"{100 * r['agree'][k]:.2f} %" for k in names))
            print(f"| {scene} | {r['faces']:,} | {_s(s['render'])} | {_s(s['squares'])} | "
                  f"{r['ratio']:.1f}x | {_s(r['first_s'])} | {r['extra_mb']:.0f} MB | "
                  + " | ".join(cells) + (" |" if cells else ""), flush=True)
    print("\n(agree: the share of squares where the anchor and render_squares agree on hit or"
          " miss; Open3D and Embree cast in float32)\n" if names else
          "\n(Open3D and Embree not installed: no anchor rows)\n")


def convergence(model, ns=(25, 50, 100, 200, 400)) -> list[tuple[int, float]]:
    """[(n, share)]: for each n, the share of the 2n picture's squares whose face (and
    model) differs from that of the n picture's square holding their centre."""
    import numpy as np

    import durer_core as dc
    out = []
    for n in ns:
        a = dc.render_squares(model, n=n)
        b = dc.render_squares(model, n=2 * n)
        key_a = a.model * (1 << 32) + a.face
        key_b = b.model * (1 << 32) + b.face
        up = np.repeat(np.repeat(key_a, 2, axis=0), 2, axis=1)      # square [i, j] holds [2i.., 2j..]
        out.append((n, float((up != key_b).mean())))
    return out


def convergence_table() -> None:
    import durer_core as dc
    lute = dc.load_model(os.path.join(ROOT, "models", "lute.durer"))
    print("## Convergence on the lute: squares of the 2n picture that the n picture gets wrong\n")
    print("| n | differ from 2n | × n |")
    print("|---:|---:|---:|")
    for n, share in convergence(lute):
        print(f"| {n} | {100 * share:.2f} % | {share * n:.2f} |")
    print("\n(share × n levelling off: the wrong squares lie along the outlines, a band one\n"
          "square wide, so the share falls as 1/n)\n")


def _s(s: float) -> str:
    return f"{s * 1e3:.1f} ms" if s < 1 else f"{s:.2f} s"


def plot(results: dict, sizes, squares, path: str) -> None:
    fig, axes = plotting.figure(2, (12, 4.8))
    styles = {"render": ("k", "-"), "squares": (None, "-"), "squares brute": (None, ":")}
    colours = dict(zip(squares, ("tab:blue", "tab:orange", "tab:green"), strict=False))
    for ax, scene in zip(axes, ("sphere", "tubes"), strict=True):
        for method in METHODS:
            for n in (squares if method != "render" else [0]):
                pts = [(results[k]["faces"], results[k]["s"]) for f in sizes
                       if results.get(k := (scene, f, method, n))]
                if not pts:
                    continue
                xs, ys = zip(*pts, strict=True)
                colour = styles[method][0] or colours[n]
                label = "render (every edge)" if method == "render" else f"{method} n={n}"
                ax.loglog(xs, ys, color=colour, linestyle=styles[method][1], marker="o", ms=3,
                          label=label)
        for other, mark in (("cube", "s"), ("lute", "^")):
            for method, colour in (("render", "k"), ("squares", colours[squares[0]])):
                n = 0 if method == "render" else squares[0]
                r = results.get((other, 6 if other == "cube" else 209, method, n))
                if r:
                    ax.loglog([r["faces"]], [r["s"]], mark, color=colour, mfc="none")
        ax.set_title(f"{scene} (□ cube, △ lute)")
    plotting.finish(fig, axes, "faces", "Dürer's two methods: time against faces, cells over "
                    "60 s left out", path, legend_size=7)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="up to 1e4 faces, n = 100 only")
    ap.add_argument("--plot", metavar="PNG", help="write the log-log plot here")
    ap.add_argument("--cell", nargs=4, help=argparse.SUPPRESS)
    ap.add_argument("--click", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.click:
        scene, f, n = args.click
        print(json.dumps(click_cell(scene, int(f), int(n))))
        return 0
    if args.cell:
        method, scene, f, n = args.cell
        print(json.dumps(time_cell(method, scene, int(f), int(n))))
        return 0
    import numpy as np
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python "
          f"{platform.python_version()}, numpy {np.__version__}\n")
    sizes = SIZES[:3] if args.quick else SIZES
    squares = SQUARES[:1] if args.quick else SQUARES
    clicks_table([100_000] if args.quick else [100_000, 1_000_000])
    results = times_table(sizes, squares, args.quick)
    crossover(results, sizes, squares)
    convergence_table()
    if args.plot:
        plot(results, sizes, squares, args.plot)
    return 0


if __name__ == "__main__":
    sys.exit(main())
