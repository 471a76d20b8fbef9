"""All benchmarks (`make bench`): rendering, loading files, the window (how soon
closing it stops a slow render, how soon Cancel and the menus answer while it works),
the speed/accuracy trade with its plot
(docs/bench-trade.png), the two methods of the chapter against each other with theirs
(docs/bench-squares.png), and hidden lines with theirs (docs/bench-hidden.png).

`make bench ARGS=--quick` runs every table at its smaller sizes (a few minutes; the
plots are left as they are): render and trade to 1e4 edges, faces at 1e5, the window
at 1e3 and 1e4 edges, the squares to 1e4 faces at n = 100 with their rotate clicks at
1e5, hidden lines at their small sizes, and leaves out the cells the full run knows to
take 10 s to over its 60 s cut (brute-force squares from 1e4 faces), saying so.
bench_load runs whole."""

import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
PLOT = os.path.join(os.path.dirname(HERE), "docs", "bench-trade.png")
SQUARES_PLOT = os.path.join(os.path.dirname(HERE), "docs", "bench-squares.png")
HIDDEN_PLOT = os.path.join(os.path.dirname(HERE), "docs", "bench-hidden.png")

if __name__ == "__main__":
    quick = sys.argv[1:2] == ["--quick"]
    runs = [["bench_render.py"] + (["--quick"] if quick else []),
            ["bench_load.py"],
            ["bench_faces.py"] + (["--quick"] if quick else []),
            ["bench_window.py"] + (["--sizes", "1000,10000"] if quick else []),
            ["bench_cancel.py"],
            ["bench_responsive.py"],
            ["bench_trade.py"] + (["--quick"] if quick else ["--plot", PLOT]),
            ["bench_squares.py"] + (["--quick"] if quick else ["--plot", SQUARES_PLOT]),
            ["bench_hidden.py"] + (["--quick"] if quick else ["--plot", HIDDEN_PLOT])]
    rc, took = 0, []
    for script, *args in runs:
        print(f"# {script}\n", flush=True)
        t = time.perf_counter()
        rc |= subprocess.call([sys.executable, os.path.join(HERE, script), *args])
        took.append((script, time.perf_counter() - t))
    print("# time taken\n\n" + "\n".join(f"- {s}: {t:.0f} s" for s, t in took)
          + f"\n- in all: {sum(t for _, t in took) / 60:.1f} min"
          + (" (--quick: smaller sizes; the full run is `make bench`)" if quick else ""))
    sys.exit(rc)
