"""File ▸ Compare with a renderer… and --compare: a function someone wrote, loaded and
run on the scene on screen (no Qt).

    load_renderer(spec) -> function      FILE.py:NAME or package.module:NAME, loaded
                                         afresh each time (Reload the compared renderer)
    run_renderer(fn, name, picture) -> Answer

The function is what dc.check_renderer accepts: fn(vertices, edges, view) with
`vertices` a read-only (n, 3) float64 array, `edges` a read-only (m, 2) int64 array and
`view` a dc.View, returning a dc.Drawing or (segments (k, 2, 2) mm, segment_edges (k,)).
It gets the scene as displayed, its models one after the other (dc.concatenate), and
its segments are numbered back as the picture's (model, edge).  Loading a file or a
module runs its code: only on the user's explicit choice.
"""

from __future__ import annotations

import os
import sys
import time
from typing import Callable

import numpy as np

import durer_core as dc

from . import checkcli
from .controller import Picture
from .errorcheck import Answer


def spec_error(spec: str) -> str | None:
    """Why `spec` is not MODULE_OR_FILE:FUNCTION, or None."""
    where, sep, name = spec.rpartition(":")
    if not sep or not where or not name:
        return (f"{spec}: give MODULE_OR_FILE:FUNCTION, e.g. "
                "examples/clip_then_divide.py:render")
    return None


def load_renderer(spec: str) -> Callable:
    """The function `spec` names, its module loaded afresh (a module imported before
    is imported again, so an edited file is read anew); ValueError saying why not."""
    problem = spec_error(spec)
    if problem:
        raise ValueError(problem)
    where = spec.rpartition(":")[0]
    is_file = (where.endswith(".py") or os.sep in where or "/" in where
               or os.path.isfile(where))
    if not is_file:
        for name in [n for n in sys.modules if n == where or n.startswith(where + ".")]:
            del sys.modules[name]
    return checkcli.load(spec)


def _read_only(a: np.ndarray) -> np.ndarray:
    a = np.array(a)
    a.setflags(write=False)
    return a


def run_renderer(fn: Callable, name: str, picture: Picture) -> Answer:
    """Call fn on the scene as displayed; its segments as a Drawing numbered as the
    picture's, or the reason it has none (what it raised, a wrong shape, NaN).

    Parameters
    ----------
    fn : callable
        fn(vertices (n, 3), edges (m, 2), view) -> dc.Drawing or (segments, edges).
    name : str
        What to call it ("examples/mine.py:render").
    picture : Picture
        The picture on screen: its displayed models and view.

    Returns
    -------
    Answer
    """
    models = picture.models
    vertices = np.concatenate([m.vertices for m in models]) if models else np.zeros((0, 3))
    offsets = np.cumsum([0] + [len(m.vertices) for m in models])
    edges = np.concatenate([m.edges + offsets[k] for k, m in enumerate(models)]) \
        if models else np.zeros((0, 2), np.int64)
    firsts = np.cumsum([0] + [len(m.edges) for m in models])
    t0 = time.perf_counter()
    try:
        with np.errstate(all="ignore"):       # its NaN is graded, not a warning
            out = fn(_read_only(vertices.astype(np.float64)),
                     _read_only(edges.astype(np.int64).reshape(-1, 2)), picture.state.view)
    except Exception as e:                    # noqa: BLE001 - their code: say what it raised
        return Answer(name, None, f"{name} raised {dc.describe_exception(e, skip_files=(__file__,))}")
    seconds = time.perf_counter() - t0
    try:
        segs, seg_e = dc.read_segments(out, len(edges))
    except ValueError as e:
        return Answer(name, None, f"{name} returned what cannot be drawn: {e}", seconds)
    source = np.searchsorted(firsts, seg_e, side="right") - 1
    drawing = dc.Drawing(np.zeros((0, 2)), np.zeros(0, np.int64), segs,
                         seg_e - firsts[source], np.zeros((len(segs), 2), bool),
                         picture.drawing.scale, segment_sources=source)
    return Answer(name, drawing, "", seconds)
