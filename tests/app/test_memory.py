"""app/components/memory.py: a freed picture's arrays go back to the system (issue 27, item 4)."""

import subprocess
import sys

import pytest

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
