"""Make the pictures of the documentation again, from the commands the pages give.

Each page says beside a picture how it was made (`python main.py ... --snapshot
docs/NAME.png`); this finds those commands in docs/*.md and runs them, so that the
pictures follow the look of the window instead of going stale:

    .venv/bin/python docs/figures.py            # every picture
    .venv/bin/python docs/figures.py --list     # the commands, nothing run
    .venv/bin/python docs/figures.py lute.png   # the pictures named

tests/docs/test_figures.py checks that every command still parses.
"""

from __future__ import annotations

import argparse
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# a command in backticks, possibly wrapped over lines, that writes a snapshot into docs/
COMMAND = re.compile(r"`(python main\.py\s[^`]*?--snapshot\s+(docs/[\w.-]+\.(?:png|svg|pdf))[^`]*)`")


def commands() -> dict[str, list[str]]:
    """{picture path: argv after main.py}, from every page of docs/, in page order."""
    found: dict[str, list[str]] = {}
    for page in sorted((ROOT / "docs").glob("*.md")):
        for m in COMMAND.finditer(page.read_text(encoding="utf-8")):
            found.setdefault(m.group(2), shlex.split(" ".join(m.group(1).split()))[2:])
    return found


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("names", nargs="*", help="pictures to make (default: all)")
    ap.add_argument("--list", action="store_true", help="print the commands, run nothing")
    args = ap.parse_args(argv)
    todo = {p: a for p, a in commands().items()
            if not args.names or Path(p).name in args.names}
    unknown = set(args.names) - {Path(p).name for p in todo}
    if unknown:
        print(f"figures: no page makes {', '.join(sorted(unknown))}", file=sys.stderr)
        return 2
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    failed = 0
    for argv_ in todo.values():
        line = "python main.py " + shlex.join(argv_)
        print(line, flush=True)
        if not args.list:
            done = subprocess.run([sys.executable, "main.py", *argv_], cwd=ROOT, env=env)
            failed += done.returncode != 0
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
