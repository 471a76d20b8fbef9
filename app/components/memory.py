"""Big arrays go back to the system when freed (no Qt).

A rotate click at 1e6 edges frees one picture's arrays (8-32 MB each) and makes the
next one's.  glibc's malloc serves blocks past its mmap threshold (128 KiB) with mmap
and unmaps them on free, but it raises that threshold to the size of each mmapped
block freed (up to 32 MB): after the first click, every array up to 32 MB comes
from the heap, whose freed holes it keeps, and the window's resident memory grew by
some 50 MB a click at 1e6 edges (285, 340, 387 MB after three clicks of the grid;
208 MB each time with the threshold fixed).  Setting the threshold once turns that
adjustment off.  Elsewhere than glibc this does nothing.

Each such block is fresh memory, and numpy advises the kernel to back every array of
4 MB or more with huge pages.  Where the kernel honours that advice by compacting memory
on the spot (Linux's default, transparent_hugepage/defrag = madvise), a fresh array can
cost several times its arithmetic: a haloed rotate click at 1e6 edges took 2.1–2.2 s of
CPU with the advice and 1.7–1.8 s without, a plain one 0.7–1.2 s of wall clock against
0.56–0.63 (bench_window.py --halo bowl 1000000, in turns).  The window turns it off.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import sys

#: glibc's mallopt parameter for the mmap threshold, and the value kept (its default).
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD = 128 * 1024

_done = False
_pages_done = False


def fix_mmap_threshold() -> bool:
    """Keep glibc's mmap threshold at MMAP_THRESHOLD (once per process); True when
    it was set."""
    global _done
    if _done:
        return True
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6")
        mallopt = libc.mallopt
    except (OSError, AttributeError):
        return False                  # not glibc (musl has no mallopt)
    mallopt.argtypes = (ctypes.c_int, ctypes.c_int)
    mallopt.restype = ctypes.c_int
    _done = bool(mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD))
    return _done


def no_huge_page_advice() -> bool:
    """Stop numpy advising huge pages for its big arrays (once per process; only speed
    changes); True when numpy has the switch (a private one: without it, nothing)."""
    global _pages_done
    if _pages_done:
        return True
    import numpy as np
    multiarray = getattr(getattr(np, "_core", None), "multiarray", None)
    setter = getattr(multiarray, "_set_madvise_hugepage", None)
    if setter is None:
        return False
    setter(False)
    _pages_done = True
    return True
