"""Progress and cancelling for long core calls (loading a file, and later rendering).

A caller passes `progress`, a callable progress(done, total) -> bool | None; the core
calls it now and then with done going from 0 up to total in units of its choosing
(bytes of the file, for load_model).  Returning False (not merely a falsy None)
cancels: the call then raises Cancelled and returns nothing.
"""

from __future__ import annotations

from ._typing import Progress


class Cancelled(Exception):
    """A progress callback returned False, so the call stopped early and returned nothing.

    Every long call of the core takes ``progress(done, total) -> bool | None``; not a
    ValueError, since it says nothing about the input.
    """


def report(progress: Progress, done: int, total: int) -> None:
    """Call progress(done, total), if there is one; raise Cancelled when it says stop."""
    if progress is not None and progress(done, total) is False:
        raise Cancelled(f"cancelled at {done} of {total}")
