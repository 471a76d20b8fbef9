"""All benchmarks (`make bench`): rendering, then loading files."""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

if __name__ == "__main__":
    rc = 0
    for script in ("bench_render.py", "bench_load.py"):
        print(f"# {script}\n", flush=True)
        rc |= subprocess.call([sys.executable, os.path.join(HERE, script), *sys.argv[1:2]]
                              if script == "bench_render.py" else
                              [sys.executable, os.path.join(HERE, script)])
    sys.exit(rc)
