"""Big arrays go back to the system when freed (no Qt).

A rotate click at 1e6 edges frees one picture's arrays (8-32 MB each) and makes the
next one's.  glibc's malloc serves blocks past its mmap threshold (128 KiB) with mmap
and unmaps them on free, but it raises that threshold to the size of each mmapped
block freed (up to 32 MB): after the first click, every array up to 32 MB comes
from the heap, whose freed holes it keeps, and the window's resident memory grew by
some 50 MB a click at 1e6 edges (285, 340, 387 MB after three clicks of the grid;
208 MB each time with the threshold fixed).  Setting the threshold once turns that
adjustment off.  Elsewhere than glibc this does nothing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import sys

#: glibc's mallopt parameter for the mmap threshold, and the value kept (its default).
M_MMAP_THRESHOLD = -3
MMAP_THRESHOLD = 128 * 1024

_done = False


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
