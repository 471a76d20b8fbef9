"""check_renderer(render, tolerance=1e-9) -> CheckReport: a renderer someone wrote,
put through the named cases of checkcases.py and graded against the exact answer.

The renderer is called as render(vertices, edges, view), with read-only (n, 3)
float64 and (m, 2) int64 arrays and a View, and returns a Drawing or a pair
(segments (k, 2, 2) mm in Listing 3.5's picture coordinates, segment_edges (k,)).
Anything else, and any exception, is that case's failure; the run goes on.

How an edge is graded (d the segment drawn, N the exact answer, in mm): the error is
the largest distance from a point of d to N and from a point of N to d (the Hausdorff
distance: a segment's ends may come in either order).  Whether an edge is drawn at all
is decided at the volume's boundary, where a hair decides; so an edge may be drawn
if a window `tolerance` mm larger shows it (G) and may be left out if a window
`tolerance` mm smaller does not (S), and what is drawn is measured against G above and
S below: error = max(distance of d's ends from G, distance of S's ends from d).  With
the default 1e-9 mm that band is far below anything visible.  A drawn segment no
longer than the tolerance (a zero-length edge, a sliver) is never wrong by itself.
"""

from __future__ import annotations

import math
import os
import time
import traceback
import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Any, TypeVar

import numpy as np
from numpy.typing import ArrayLike

from .checkcases import CASE_NAMES, Case, cases
from .drawing import Drawing
from .exact import ExactFrame
from .model import Model
from .render import render as dc_render
from .view import View

#: a renderer's call is repeated (for its time) until it has run this long, or 5 times
_TIMED_S = 0.02
#: ... and at least twice when the first call took less than this
_WARM_S = 0.5

_T = TypeVar("_T")


@dataclass(frozen=True)
class CaseResult:
    """One case's grade, in `CheckReport.cases` (and `.case(name)`, `.failures`).

    Attributes
    ----------
    name, about : str
        The case (one of CASE_NAMES) and what it is, in a sentence.
    passed : bool
    edges : int
        The case's edges.
    checked : int
        How many of them were compared with the exact answer.
    reference : str
        What they were compared with: "exact", or "exact, on N edges sampled from M".
    max_error_mm : float
        The largest error over the checked edges, mm: 0 when none; nan when the
        renderer gave no usable answer.
    worst_edge : int or None
        The edge of that error (None when no edge is wrong at all).
    worst_vertices : ((x, y, z), (x, y, z)) or None
        That edge's two vertices, model units.
    drawn, expected : ((X0, Y0), (X1, Y1)) or None
        For the worst edge, what the renderer drew and the exact answer, mm (None for
        nothing drawn).
    wrongly_kept : int
        Edges drawn that should not be (the exact answer draws nothing).
    wrongly_dropped : int
        Edges left out that should be drawn.
    non_finite : int
        Segments with a NaN or an infinity in them.
    exception : str or None
        "Type: message (where)" when the call failed or its answer broke the
        protocol, else None.
    seconds : float or None
        The renderer's time on the case (its best of a few calls), s; None when it
        raised.
    render_seconds : float
        dc.render's (float64) on the same case, s.
    warnings : tuple of str
        What numpy warned during the renderer's calls, each once.
    """

    name: str
    about: str
    passed: bool
    edges: int
    checked: int
    reference: str
    max_error_mm: float
    worst_edge: int | None
    worst_vertices: tuple | None
    drawn: tuple | None
    expected: tuple | None
    wrongly_kept: int
    wrongly_dropped: int
    non_finite: int
    exception: str | None
    seconds: float | None
    render_seconds: float
    warnings: tuple[str, ...] = ()

    @property
    def time_ratio(self) -> float | None:
        """float or None: the renderer's time over dc.render's on the same case (None
        when it has no time)."""
        if self.seconds is None or self.render_seconds <= 0:
            return None
        return self.seconds / self.render_seconds

    def problems(self, tolerance: float) -> list[str]:
        """What went wrong, in sentences.

        Parameters
        ----------
        tolerance : float
            mm: an error above it is one.

        Returns
        -------
        list of str
            Empty when the case passed.
        """
        out = []
        if self.exception:
            out.append(self.exception)
        if self.non_finite:
            out.append(f"{self.non_finite} segment{_s(self.non_finite)} with NaN or inf "
                       "(a division by zero, or 0/0)")
        if self.wrongly_kept:
            out.append(f"{self.wrongly_kept} edge{_s(self.wrongly_kept)} drawn that should "
                       "not be (wrongly kept)")
        if self.wrongly_dropped:
            out.append(f"{self.wrongly_dropped} edge{_s(self.wrongly_dropped)} left out "
                       "that should be drawn (wrongly dropped)")
        if not self.exception and self.max_error_mm > tolerance:
            out.append(f"the largest error is {self.max_error_mm:.3g} mm (the tolerance is "
                       f"{tolerance:g} mm)")
        return out

    def as_dict(self, tolerance: float) -> dict:
        """The case as JSON-ready data, as ``--check --json`` writes it.

        Parameters
        ----------
        tolerance : float
            mm, the report's: it words `problems`.

        Returns
        -------
        dict
            The fields by name (worst_vertices as worst_edge_vertices, NaN and inf as
            None),
            time_ratio and problems.
        """
        return {"case": self.name, "about": self.about, "passed": self.passed,
                "edges": self.edges, "checked": self.checked, "reference": self.reference,
                "max_error_mm": _num(self.max_error_mm), "worst_edge": self.worst_edge,
                "worst_edge_vertices": _nums(self.worst_vertices),
                "drawn": _nums(self.drawn), "expected": _nums(self.expected),
                "wrongly_kept": self.wrongly_kept, "wrongly_dropped": self.wrongly_dropped,
                "non_finite": self.non_finite, "exception": self.exception,
                "seconds": self.seconds, "render_seconds": self.render_seconds,
                "time_ratio": self.time_ratio, "warnings": list(self.warnings),
                "problems": self.problems(tolerance)}


@dataclass(frozen=True)
class CheckReport:
    """What `check_renderer` answers: one CaseResult per named case, in order.

    Attributes
    ----------
    renderer : str
        The name of the renderer checked.
    tolerance : float
        mm.
    cases : tuple of CaseResult
    """

    renderer: str
    tolerance: float
    cases: tuple[CaseResult, ...]

    @property
    def passed(self) -> bool:
        """bool: whether every case passed."""
        return all(c.passed for c in self.cases)

    @property
    def failures(self) -> tuple[CaseResult, ...]:
        """tuple of CaseResult: the cases that failed, in order."""
        return tuple(c for c in self.cases if not c.passed)

    def case(self, name: str) -> CaseResult:
        """The result of the case called `name`.

        Parameters
        ----------
        name : str
            One of CASE_NAMES.

        Returns
        -------
        CaseResult

        Raises
        ------
        KeyError
            When no case of the report is called `name`; the message lists the cases.
        """
        for c in self.cases:
            if c.name == name:
                return c
        raise KeyError(f"no case named {name!r}; the cases are: {', '.join(CASE_NAMES)}")

    def table(self) -> str:
        """The cases as a table for people.

        Returns
        -------
        str
            A header, then a line per case (its result, largest error in mm, edges
            wrongly kept and dropped, NaN/inf segments, time against dc.render,
            exception), and a last line with the count.
        """
        head = ("case", "result", "max error mm", "kept", "dropped", "NaN/inf", "time",
                "exception")
        rows = [head]
        for c in self.cases:
            ratio = c.time_ratio
            rows.append((c.name, "pass" if c.passed else "FAIL",
                         "-" if c.exception else f"{c.max_error_mm:.2e}",
                         str(c.wrongly_kept), str(c.wrongly_dropped), str(c.non_finite),
                         "-" if ratio is None else f"{ratio:.2g}x",
                         c.exception.split(":")[0] if c.exception else ""))
        widths = [max(len(r[i]) for r in rows) for i in range(len(head))]
        lines = ["  ".join(cell.ljust(w) if i < 2 or i == len(head) - 1 else cell.rjust(w)
                           for i, (cell, w) in enumerate(zip(r, widths, strict=True))).rstrip()
                 for r in rows]
        lines.insert(1, "-" * len(lines[0]))
        n_ok = sum(c.passed for c in self.cases)
        lines.append(f"{n_ok} of {len(self.cases)} cases pass.  kept / dropped: edges "
                     "wrongly kept / dropped; time: against dc.render (float64) on the "
                     "same case")
        return "\n".join(lines)

    def card(self) -> str:
        """The report card for people.

        Returns
        -------
        str
            For each failing case, what it is, what went wrong, and for its worst edge
            what was drawn and what the right answer is; one sentence when all pass.
        """
        if self.passed:
            return (f"Every case is within {self.tolerance:g} mm of the exact answer.")
        parts = []
        for c in self.failures:
            lines = [f"{c.name}: FAIL", f"  the case: {c.about}"]
            for p in c.problems(self.tolerance):
                lines.append(f"  wrong: {p}")
            for w in c.warnings:
                lines.append(f"  numpy warned: {w}")
            if c.worst_edge is not None:
                assert c.worst_vertices is not None     # _run_case sets both or neither
                a, b = c.worst_vertices
                lines.append(f"  worst edge: {c.worst_edge}, from {_point(a)} to {_point(b)}")
                lines.append(f"    you drew:   {_segment(c.drawn)}")
                lines.append(f"    the answer: {_segment(c.expected)}")
                if c.drawn is not None and not np.isfinite(c.drawn).all():
                    lines.append("    error:      not a number: what was drawn is NaN or inf")
                else:
                    lines.append(f"    error:      {c.max_error_mm:.3g} mm")
            parts.append("\n".join(lines))
        return "\n\n".join(parts)

    def text(self) -> str:
        """The whole report for people.

        Returns
        -------
        str
            A heading, `table()` and `card()`.
        """
        head = (f"Checking {self.renderer} against the exact renderer, tolerance "
                f"{self.tolerance:g} mm")
        return f"{head}\n\n{self.table()}\n\n{self.card()}\n"

    def as_dict(self) -> dict:
        """The report as JSON-ready data, as ``--check --json`` writes it.

        Returns
        -------
        dict
            renderer, tolerance_mm, passed, and cases: each case's
            `CaseResult.as_dict`.
        """
        return {"renderer": self.renderer, "tolerance_mm": self.tolerance,
                "passed": self.passed,
                "cases": [c.as_dict(self.tolerance) for c in self.cases]}


def check_renderer(render: Callable[[np.ndarray, np.ndarray, View], object], tolerance: float = 1e-9, *,
                   name: str | None = None, only: Iterable[str] | None = None) -> CheckReport:
    """Grade a renderer someone wrote against the exact one, case by named case.

    Parameters
    ----------
    render : callable
        ``render(vertices, edges, view)`` with read-only (n, 3) float64 and (m, 2)
        int64 arrays and a View, returning a Drawing or a pair (segments (k, 2, 2)
        mm, segment_edges (k,)).  Anything else, and any exception, fails that case;
        the run goes on.
    tolerance : float
        mm, finite and >= 0: the largest error (the Hausdorff distance between the
        drawn and the exact segment) a case may show.
    name : str, optional
        How the report names the renderer; default its qualified name.
    only : iterable of str, optional
        The cases to run, by name; default all of them.

    Returns
    -------
    CheckReport

    Raises
    ------
    TypeError
        When `render` is not callable.
    ValueError
        For a bad tolerance or an unknown case name.

    Examples
    --------
    >>> import durer_core as dc
    >>> report = dc.check_renderer(lambda v, e, view: dc.render(dc.Model(v, e), view),
    ...                            only=["the book's cube"])
    >>> report.passed
    True
    """
    if not callable(render):
        raise TypeError(f"check_renderer() needs a function, got {type(render).__name__}")
    tolerance = float(tolerance)
    if not (math.isfinite(tolerance) and tolerance >= 0):
        raise ValueError(f"the tolerance must be a finite number of mm >= 0, got {tolerance!r}")
    if only is not None:
        unknown = [n for n in only if n not in CASE_NAMES]
        if unknown:
            raise ValueError(f"no case named {unknown[0]!r}; the cases are: "
                             f"{', '.join(CASE_NAMES)}")
    results = []
    for i, case in enumerate(_cases()):
        if only is None or case.name in only:
            results.append(_run_case(render, case, _reference(i), tolerance))
    label = name or getattr(render, "__qualname__", None) or repr(render)
    return CheckReport(label, tolerance, tuple(results))


@lru_cache(maxsize=1)
def _cases() -> tuple[Case, ...]:
    return cases()


# -- the exact answer ---------------------------------------------------------------
@dataclass(frozen=True, eq=False)
class _Reference:
    """For the checked edges (ascending): the exact segments (c, 2, 2) mm, and (c,)
    whether there is one (rows without are zero); dc.render's time on the case."""

    index: int
    checked: np.ndarray
    segments: np.ndarray
    has: np.ndarray
    render_seconds: float


@lru_cache(maxsize=32)
def _reference(index: int) -> _Reference:
    case = _cases()[index]
    checked = np.arange(len(case.edges)) if case.sample is None else case.sample
    segs, has = _exact(case, ExactFrame(case.view), checked)
    # what dc.render costs from the same arrays: the Model's checks and the render
    seconds = _timed(lambda: dc_render(Model(case.vertices, case.edges), case.view))[1]
    return _Reference(index, checked, segs, has, seconds)


def _exact(case: Case, frame: ExactFrame | None, edges: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray]:
    """(segments (k, 2, 2) mm, has (k,) bool): `edges` clipped exactly by `frame` (None:
    an empty volume) and mapped to the picture by the case's own view."""
    segs = np.zeros((len(edges), 2, 2))
    has = np.zeros(len(edges), dtype=bool)
    if frame is None:
        return segs, has
    picture = ExactFrame(case.view).picture
    memo: dict[int, tuple] = {}

    def point(i: int) -> tuple:
        p = memo.get(i)
        if p is None:
            p = memo[i] = tuple(Fraction(c) for c in case.vertices[i].tolist())
        return p
    for r, (i0, i1) in enumerate(case.edges[edges].tolist()):
        a, b = point(i0), point(i1)
        t = frame.clip(a, b)
        if t is not None:
            segs[r] = [picture(tuple(ca + s * (cb - ca) for ca, cb in zip(a, b, strict=True)))
                       for s in t]
            has[r] = True
    return segs, has


@lru_cache(maxsize=64)
def _band_frames(index: int, tolerance: float) -> tuple[ExactFrame | None, ExactFrame | None]:
    """The exact frames of the case's window grown and shrunk by the tolerance: each
    side moved by tolerance / scale of the window's width (None: nothing left)."""
    view = _cases()[index].view
    f = ExactFrame(view)
    margin = Fraction(tolerance) / f.scale * (f.xmax - f.xmin)
    return _moved(view, margin), _moved(view, -margin)


@lru_cache(maxsize=8192)
def _band(index: int, tolerance: float, edge: int) -> tuple[np.ndarray | None, ...]:
    """(G, S) for one edge: its exact segment (2, 2) mm, or None, through the window
    grown and shrunk by the tolerance, mapped by the case's own view."""
    case = _cases()[index]
    out = []
    for frame in _band_frames(index, tolerance):
        segs, has = _exact(case, frame, np.array([edge]))
        out.append(segs[0] if has[0] else None)
    return tuple(out)


def _outside_grown(case: Case, edges: np.ndarray, tolerance: float) -> np.ndarray:
    """(k,) bool: the edges wholly outside one plane of the window grown by the
    tolerance (or the near plane), certainly, whatever float64's rounding: the band
    cannot draw them, so they need no exact band."""
    v = case.view
    margin = tolerance / v.scale * (v.xmax - v.xmin) * (1 + 1e-9)
    a, b = case.vertices[edges[:, 0]], case.vertices[edges[:, 1]]
    out = np.zeros(len(edges), dtype=bool)
    with np.errstate(over="ignore", invalid="ignore"):
        for p, s, bound in ((2, 1, 0.0), (0, 1, v.xmin - margin), (0, -1, v.xmax + margin),
                            (1, 1, v.ymin - margin), (1, -1, v.ymax + margin)):
            ends = []
            for q in (a, b):
                if p == 2:
                    d, size = q[:, 2] - v.near, np.abs(q[:, 2]) + v.near
                else:
                    d = s * (q[:, p] - bound * q[:, 2])
                    size = np.abs(q[:, p]) + np.abs(bound * q[:, 2])
                # four units of rounding of the terms, and then some
                ends.append(d < -8 * 2.0 ** -53 * size)
            out |= ends[0] & ends[1]
    return out


def _moved(view: View, margin: Fraction) -> ExactFrame | None:
    """The view's exact frame with each side of its window moved out by `margin`
    (in, when negative); None when moving in leaves no window."""
    f = ExactFrame(view)
    f.xmin, f.xmax = f.xmin - margin, f.xmax + margin
    f.ymin, f.ymax = f.ymin - margin, f.ymax + margin
    if f.xmin >= f.xmax or f.ymin >= f.ymax:
        return None
    return f


# -- running one case ---------------------------------------------------------------
class _Broken(Exception):
    """The renderer's answer breaks the protocol (the message says how)."""


def _run_case(render: Callable[[np.ndarray, np.ndarray, View], object], case: Case,
              ref: _Reference, tolerance: float) -> CaseResult:
    base: dict[str, Any] = dict(name=case.name, about=case.about, edges=len(case.edges),
                checked=len(ref.checked),
                reference="exact" if case.sample is None else
                f"exact, on {len(ref.checked):,} edges sampled from {len(case.edges):,}",
                render_seconds=ref.render_seconds)
    caught: list[str] = []
    # copies of their own, read-only: whatever the renderer does to them (even making
    # them writeable again) cannot reach the cases the next renderer gets
    vertices, edges = _read_only(case.vertices), _read_only(case.edges)
    try:
        answer, seconds = _timed(lambda: render(vertices, edges, case.view), caught)
    except (Exception, SystemExit) as e:    # noqa: BLE001 - the renderer's own bug: it fails
        return _broken(base, describe_exception(e), None, caught)
    try:
        segs, seg_e = _answer(answer, len(case.edges))
    except _Broken as e:
        return _broken(base, f"its answer breaks the protocol: {e}", seconds, caught)
    finite = np.isfinite(segs).all(axis=(1, 2))
    non_finite = int(np.count_nonzero(~finite))
    err, kept, dropped, worst, drawn = _grade(segs[finite], seg_e[finite], ref, tolerance,
                                              seg_e[~finite])
    if non_finite and (worst is None or err <= tolerance):
        # nothing else is wrong: show the first segment with a NaN or inf
        first = np.flatnonzero(~finite)[0]
        hit = np.flatnonzero(ref.checked == seg_e[first])
        if len(hit):
            worst, drawn = int(hit[0]), _pair(segs[first])
    worst_edge = expected = verts = None
    if worst is not None:
        worst_edge = int(ref.checked[worst])
        expected = _pair(ref.segments[worst]) if ref.has[worst] else None
        i0, i1 = case.edges[worst_edge]
        verts = (tuple(case.vertices[i0].tolist()), tuple(case.vertices[i1].tolist()))
    passed = non_finite == 0 and kept == 0 and dropped == 0 and err <= tolerance
    return CaseResult(**base, passed=passed, max_error_mm=err, worst_edge=worst_edge,
                      worst_vertices=verts, drawn=drawn, expected=expected,
                      wrongly_kept=kept, wrongly_dropped=dropped, non_finite=non_finite,
                      exception=None, seconds=seconds, warnings=_unique(caught))


def _broken(base: dict, message: str, seconds: float | None, caught: list[str]) -> CaseResult:
    return CaseResult(**base, passed=False, max_error_mm=math.nan, worst_edge=None,
                      worst_vertices=None, drawn=None, expected=None, wrongly_kept=0,
                      wrongly_dropped=0, non_finite=0, exception=message, seconds=seconds,
                      warnings=_unique(caught))


def _timed(call: Callable[[], _T], caught: list[str] | None = None) -> tuple[_T, float]:
    """(the first call's result, the best time of a few calls).  numpy's warnings are
    recorded in `caught`, not raised (they are symptoms; what they cause is graded)."""
    best, first = math.inf, []                # first: the first call's result
    total, runs = 0.0, 0
    # twice at least when it is quick, so that a first call's warming up (numpy's
    # first use of a function, the caches) is not what is timed
    while runs < 5 and (runs == 0 or total < _TIMED_S or runs == 1 and total < _WARM_S):
        with warnings.catch_warnings(record=True) as seen:
            warnings.simplefilter("always")
            try:
                t = time.perf_counter()
                r = call()
                dt = time.perf_counter() - t
            finally:
                if caught is not None:
                    caught.extend(str(w.message) for w in seen)
        if runs == 0:
            first.append(r)
        best, total, runs = min(best, dt), total + dt, runs + 1
    return first[0], best


def _read_only(a: np.ndarray) -> np.ndarray:
    a = a.copy()
    a.setflags(write=False)
    return a


def describe_exception(e: BaseException, skip_files: Iterable[str] = ()) -> str:
    """What a renderer's exception says, and where in the renderer it was raised.

    Parameters
    ----------
    e : BaseException
        The exception, with its traceback.
    skip_files : iterable of str
        Files whose frames are not the place to name (the caller's own); numpy's
        and this file's are always skipped.

    Returns
    -------
    str
        "Type: message (at file:line)", the line being the deepest of the traceback
        in none of those files (the renderer's own, or what it called); the deepest
        of all when every frame is in one of them.
    """
    where = ""
    numpy_dir = os.path.dirname(np.__file__)
    skipped = {os.path.abspath(f) for f in (__file__, *skip_files)}
    frames: list[traceback.FrameSummary] = traceback.extract_tb(e.__traceback__)
    frames = [f for f in frames if not f.filename.startswith(numpy_dir)
              and os.path.abspath(f.filename) not in skipped] or frames
    if frames:
        f = frames[-1]
        path = f.filename
        try:
            rel = os.path.relpath(path)
            path = rel if not rel.startswith("..") else path
        except ValueError:             # another drive (Windows)
            pass
        where = f" (at {path}:{f.lineno})"
    return f"{type(e).__name__}: {e}{where}"


def _answer(answer: object, m: int) -> tuple[np.ndarray, np.ndarray]:
    """(segments (k, 2, 2) float64, segment_edges (k,) int64) from a renderer's answer,
    or _Broken saying what is wrong with it."""
    if isinstance(answer, Drawing):
        return np.asarray(answer.segments), np.asarray(answer.segment_edges)
    if not isinstance(answer, (tuple, list)) or len(answer) != 2:
        what = (f"a {type(answer).__name__} of {len(answer)}"
                if isinstance(answer, (tuple, list)) else f"a {type(answer).__name__}")
        raise _Broken(f"it returned {what}, not a Drawing or a pair (segments, "
                      "segment_edges)")
    try:
        segs = np.asarray(answer[0])
        seg_e = np.asarray(answer[1])
    except Exception as e:             # noqa: BLE001 - ragged lists and the like
        raise _Broken(f"its answer is not two arrays: {type(e).__name__}: {e}") from None
    if segs.size == 0 and seg_e.size == 0:
        return np.zeros((0, 2, 2)), np.zeros(0, dtype=np.int64)
    if segs.dtype.kind not in "iuf" or segs.ndim != 3 or segs.shape[1:] != (2, 2):
        raise _Broken(f"segments must be a (k, 2, 2) array of numbers (mm); got shape "
                      f"{segs.shape}, dtype {segs.dtype}")
    if seg_e.dtype.kind not in "iu" or seg_e.ndim != 1:
        raise _Broken(f"segment_edges must be a (k,) array of integers; got shape "
                      f"{seg_e.shape}, dtype {seg_e.dtype}")
    if len(seg_e) != len(segs):
        raise _Broken(f"{len(segs)} segments but {len(seg_e)} segment_edges")
    if len(seg_e) and (seg_e.min() < 0 or seg_e.max() >= m):
        bad = seg_e[(seg_e < 0) | (seg_e >= m)][0]
        raise _Broken(f"segment_edges has {bad}, but the edges are numbered 0 to {m - 1}"
                      if m else f"segment_edges has {bad}, but the model has no edges")
    return segs.astype(np.float64), seg_e.astype(np.int64)


# -- grading ------------------------------------------------------------------------
def _grade(segs: np.ndarray, seg_e: np.ndarray, ref: _Reference, tolerance: float,
           broken_edges: np.ndarray) -> tuple[float, int, int, int | None, tuple | None]:
    """(max error mm, wrongly kept, wrongly dropped, worst row of ref or None, what was
    drawn for it) for finite segments (k, 2, 2) of edges seg_e (k,).  Edges with a
    non-finite segment (broken_edges) are counted there, not as dropped.

    First against the exact answer alone (G = S = N), which can only overstate the
    errors; then, for the edges that come out wrong, against the band."""
    c = len(ref.checked)
    row = np.searchsorted(ref.checked, seg_e)
    on = row < c
    on[on] = ref.checked[row[on]] == seg_e[on]
    d, r = segs[on], row[on]
    drawn = np.zeros(c, dtype=bool)
    drawn[r] = True
    if len(broken_edges):
        b = np.searchsorted(ref.checked, broken_edges)
        ok = b < c
        ok[ok] = ref.checked[b[ok]] == broken_edges[ok]
        drawn[b[ok]] = True
    g = (ref.segments, ref.has)
    errors, per_segment = _errors(d, r, drawn, ref.has, g, g, tolerance)
    wrong = np.flatnonzero(errors > tolerance)
    wrong = _may_be_rescued(wrong, d, r, ref, tolerance)
    if len(wrong):
        g_seg, g_has = ref.segments.copy(), ref.has.copy()
        s_seg, s_has = ref.segments.copy(), ref.has.copy()
        for k in wrong.tolist():
            grown, shrunk = _band(ref.index, tolerance, int(ref.checked[k]))
            g_has[k], s_has[k] = grown is not None, shrunk is not None
            if grown is not None:
                g_seg[k] = grown
            if shrunk is not None:
                s_seg[k] = shrunk
        errors, per_segment = _errors(d, r, drawn, ref.has, (g_seg, g_has), (s_seg, s_has),
                                      tolerance)
    bad = errors > tolerance
    kept = int(np.count_nonzero(bad & drawn & ~ref.has))
    dropped = int(np.count_nonzero(bad & ~drawn & ref.has))
    worst = int(np.argmax(errors)) if c and errors.max() > 0 else None
    what = None
    if worst is not None and drawn[worst]:
        mine = np.flatnonzero(r == worst)
        if len(mine):
            what = _pair(d[mine[np.argmax(per_segment[mine])]])
    return float(np.max(errors, initial=0.0)), kept, dropped, worst, what


def _may_be_rescued(wrong: np.ndarray, d: np.ndarray, r: np.ndarray, ref: _Reference,
                    tolerance: float) -> np.ndarray:
    """The rows of `wrong` that the band might put right: not certainly outside the
    grown window, and with every end drawn within 2 tolerances of the picture square
    (what the grown window shows reaches no farther than one)."""
    case = _cases()[ref.index]
    if not len(wrong):
        return wrong
    wrong = wrong[~_outside_grown(case, case.edges[ref.checked[wrong]], tolerance)]
    lo, hi = -2 * tolerance, case.view.scale + 2 * tolerance
    far_out = ((d < lo) | (d > hi)).any(axis=(1, 2))
    hopeless = np.zeros(len(ref.checked), dtype=bool)
    hopeless[r[far_out]] = True
    return wrong[~hopeless[wrong]]


def _errors(d: np.ndarray, r: np.ndarray, drawn: np.ndarray, n_has: np.ndarray,
            grown: tuple[np.ndarray, np.ndarray], shrunk: tuple[np.ndarray, np.ndarray],
            tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    """((c,) error of each checked edge, (k,) error of each drawn segment d (k, 2, 2)
    of row r (k,)), against G = grown and S = shrunk, each (segments, has); n_has
    (c,) says where the exact answer has a segment."""
    (g_seg, g_has), (s_seg, s_has) = grown, shrunk
    c = len(g_has)
    length = np.hypot(*(d[:, 1] - d[:, 0]).T) if len(d) else np.zeros(0)
    # what is drawn: how far it strays beyond G, and how much of S it misses.  Where
    # the exact answer has nothing, a drawn segment is wrong by its length at most (no
    # longer than the tolerance, it is a point: a zero-length edge, a sliver)
    beyond = np.maximum(_to_segment(d[:, 0], g_seg[r]), _to_segment(d[:, 1], g_seg[r]))
    beyond = np.where(n_has[r], beyond, np.where(g_has[r], np.minimum(beyond, length), length))
    beyond[~n_has[r] & (length <= tolerance)] = 0.0
    short = np.maximum(_to_segment(s_seg[r, 0], d), _to_segment(s_seg[r, 1], d))
    per_segment = np.maximum(beyond, np.where(s_has[r], short, 0.0))
    errors = np.zeros(c)
    np.maximum.at(errors, r, per_segment)
    # what is left out: as much as S has
    missing = ~drawn & s_has
    s_len = np.hypot(*(s_seg[:, 1] - s_seg[:, 0]).T) if c else np.zeros(0)
    errors[missing] = np.where(s_len[missing] > tolerance, s_len[missing], 0.0)
    return errors, per_segment


def _to_segment(p: np.ndarray, s: np.ndarray) -> np.ndarray:
    """(k,): the distance of points p (k, 2) from segments s (k, 2, 2)."""
    if len(p) == 0:
        return np.zeros(0)
    a, b = s[:, 0], s[:, 1]
    ab = b - a
    den = np.einsum("ij,ij->i", ab, ab)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(den > 0, np.einsum("ij,ij->i", p - a, ab) / den, 0.0)
    t = np.clip(np.nan_to_num(t), 0.0, 1.0)
    foot = np.hypot(*(p - (a + t[:, None] * ab)).T)
    # the nearer end too, exactly: a point drawn right on an end is 0 away, not a
    # rounding of the foot's parameter away
    ends = np.minimum(np.hypot(*(p - a).T), np.hypot(*(p - b).T))
    return np.minimum(foot, ends)


# -- text -----------------------------------------------------------------------------
def _pair(seg: ArrayLike) -> tuple:
    return tuple(tuple(float(c) for c in end) for end in np.asarray(seg).tolist())


def _num(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else x


def _nums(t: tuple | None) -> list | None:
    if t is None:
        return None
    return [_nums(x) if isinstance(x, tuple) else _num(x) for x in t]


def _point(p: Iterable[float]) -> str:
    return "(" + ", ".join(f"{c:.6g}" for c in p) + ")"


def _segment(seg: tuple | None) -> str:
    if seg is None:
        return "nothing"
    (x0, y0), (x1, y1) = seg
    return f"({x0:.9g}, {y0:.9g}) to ({x1:.9g}, {y1:.9g}) mm"


def _unique(items: Iterable[str]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(items))


def _s(n: int) -> str:
    return "" if n == 1 else "s"
