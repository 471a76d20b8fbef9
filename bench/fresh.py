"""A benchmark's cell in a fresh interpreter: the script run again with the cell's
arguments, its last stdout line read as JSON (so that one cell's memory and caches
never reach the next, and a cell that runs too long is cut)."""

from __future__ import annotations

import json
import subprocess
import sys


def in_a_process(script: str, args: list[str], timeout_s: float) -> dict | None:
    """Run `script` with `args` in a fresh interpreter; None when it took longer than
    `timeout_s` seconds."""
    try:
        out = subprocess.run([sys.executable, script, *args], capture_output=True,
                             text=True, timeout=timeout_s, check=True)
    except subprocess.TimeoutExpired:
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])
