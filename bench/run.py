"""All benchmarks (`make bench`): rendering, loading files, the window, the
speed/accuracy trade with its plot (docs/bench-trade.png), the two methods of the
chapter against each other with theirs (docs/bench-squares.png), and hidden lines
with theirs (docs/bench-hidden.png).  `--quick` makes the
render, trade and squares benchmarks small."""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
PLOT = os.path.join(os.path.dirname(HERE), "docs", "bench-trade.png")
SQUARES_PLOT = os.path.join(os.path.dirname(HERE), "docs", "bench-squares.png")
HIDDEN_PLOT = os.path.join(os.path.dirname(HERE), "docs", "bench-hidden.png")

if __name__ == "__main__":
    quick = sys.argv[1:2] == ["--quick"]
    runs = [["bench_render.py"] + (["--quick"] if quick else []),
            ["bench_load.py"],
            ["bench_faces.py"],
            ["bench_window.py"] + (["--sizes", "1000,10000"] if quick else []),
            ["bench_trade.py", "--plot", PLOT] + (["--quick"] if quick else []),
            ["bench_squares.py", "--plot", SQUARES_PLOT] + (["--quick"] if quick else []),
            ["bench_hidden.py", "--plot", HIDDEN_PLOT] + (["--quick"] if quick else [])]
    rc = 0
    for script, *args in runs:
        print(f"# {script}\n", flush=True)
        rc |= subprocess.call([sys.executable, os.path.join(HERE, script), *args])
    sys.exit(rc)
