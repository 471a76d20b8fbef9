"""app/components/memory.py: a freed picture's arrays go back to the system (issue 27, item 4)."""

import os
import subprocess
import sys

import pytest

from .conftest import ROOT

SCRIPT = r"""
import sys
import numpy as np
if sys.argv[1] == "fixed":
    from app.components.memory import fix_mmap_threshold
    assert fix_mmap_threshold()
def rss_mb():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS"):
            return int(line.split()[1]) / 1024
a = np.ones(4_000_000)      # 32 MB, mmapped; freeing it raises glibc's threshold
del a
b = np.ones(2_000_000)      # 16 MB: from the heap once the threshold moved
before = rss_mb()
del b
print(before - rss_mb())
"""


@pytest.mark.slow
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="glibc's malloc")
def test_a_freed_big_array_is_given_back_once_the_threshold_is_fixed():
    def given_back(mode: str) -> float:
        out = subprocess.run([sys.executable, "-c", SCRIPT, mode], capture_output=True,
                             text=True, check=True).stdout
        return float(out.split()[-1])
    assert given_back("fixed") >= 15          # the 16 MB left with the array
    assert given_back("default") < 1          # glibc kept it in its heap


@pytest.mark.slow
def test_the_window_fixes_it(qtbot):
    from app.components import memory
    from app.window import MainWindow
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    assert memory._done == sys.platform.startswith("linux")


HUGE_PAGES = r"""
import sys
import numpy as np
get = np._core.multiarray._get_madvise_hugepage
before = get()
from app.components.memory import no_huge_page_advice
assert no_huge_page_advice() and no_huge_page_advice()
print(before, get())
"""


@pytest.mark.skipif(not hasattr(__import__("numpy")._core.multiarray, "_get_madvise_hugepage"),
                    reason="numpy without its huge-page switch")
def test_numpy_stops_advising_huge_pages():
    out = subprocess.run([sys.executable, "-c", HUGE_PAGES], capture_output=True, text=True,
                         check=True, env={**os.environ, "NUMPY_MADVISE_HUGEPAGE": "1"}).stdout
    assert out.split() == ["True", "False"]


@pytest.mark.slow
@pytest.mark.skipif(not hasattr(__import__("numpy")._core.multiarray, "_get_madvise_hugepage"),
                    reason="numpy without its huge-page switch")
def test_the_window_and_the_command_line_turn_the_advice_off(qtbot):
    import numpy as np

    from app.window import MainWindow
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    assert np._core.multiarray._get_madvise_hugepage() is False
    script = ("import numpy as np, contextlib, io\nfrom app import cli\n"
              "with contextlib.redirect_stdout(io.StringIO()):\n    cli.main(['--version'])\n"
              "print(np._core.multiarray._get_madvise_hugepage())")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                         check=True, cwd=ROOT, env={**os.environ, "NUMPY_MADVISE_HUGEPAGE": "1"})
    assert out.stdout.split()[-1] == "False"
