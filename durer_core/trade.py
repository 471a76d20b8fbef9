"""The speed/accuracy trade of render(), measured on one scene and view.

    trade = measure_trade(model, view)       # every strategy x precision
    c = compare_with_exact(model, drawing, view, sample)

compare_with_exact grades a float render against the exact one (fractions.Fraction)
over a sample of edges: each edge's error is the Hausdorff distance (mm) between its
drawn segment and the exact one, as the overlay and check_renderer measure it (the
farthest any point of either is from the other); an edge one side draws and the other does not
is a wrong keep/drop decision.  measure_trade times each strategy and precision (best
of a few runs) and grades each against exact on a uniform sample of edges.  Exact
costs about 60 us an edge, so on a large scene it is timed on the sample alone and the
time scaled up (said by TradeRow.estimated).  The bench (bench/bench_trade.py,
bench/bench_render.py) and the window's Tools > Measure the trade use these.
"""

from __future__ import annotations

import io
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial

import numpy as np

from .compare import sample_edges, segment_distance
from .drawing import Drawing
from .model import Model
from .progress import report
from .render import PRECISIONS, STRATEGIES, render
from .view import View

#: how many edges measure_trade compares with exact, unless told otherwise: exact
#: takes some 0.1 s for them, and 1000 bring the median within a few per cent
DEFAULT_SAMPLE = 1000
#: how many times measure_trade renders each cell (it keeps the best) ...
DEFAULT_RUNS = 3
#: ... unless the runs so far took this long (s): exact on a sample of a large scene
#: takes a few tenths of a second a run, and its best of 3 would triple the wait
CELL_BUDGET_S = 0.5

Progress = Callable[[int, int], bool | None]


@dataclass(frozen=True, eq=False)
class Comparison:
    """A drawing against the exact answer, over the sampled edges (`compare_with_exact`).

    Attributes
    ----------
    sample : (k,) int64
        The model's edges compared, ascending.
    errors : (k,) float64
        mm: each edge's Hausdorff distance from the exact segment; NaN where one
        side (or both) draws nothing of the edge.
    drawn : (k,) bool
        Whether the drawing has a segment of the edge.
    exact_drawn : (k,) bool
        Whether the exact answer has one.
    """

    sample: np.ndarray
    errors: np.ndarray
    drawn: np.ndarray
    exact_drawn: np.ndarray

    @property
    def compared(self) -> int:
        """How many sampled edges both sides draw (those that have an error)."""
        return int(np.count_nonzero(self.drawn & self.exact_drawn))

    @property
    def max_error_mm(self) -> float | None:
        """The largest error over the edges both draw; None when there are none."""
        both = self.errors[self.drawn & self.exact_drawn]
        return float(both.max()) if len(both) else None

    @property
    def median_error_mm(self) -> float | None:
        """The median error over the edges both draw; None when there are none."""
        both = self.errors[self.drawn & self.exact_drawn]
        return float(np.median(both)) if len(both) else None

    @property
    def wrongly_kept(self) -> int:
        """Sampled edges the drawing draws and the exact answer does not."""
        return int(np.count_nonzero(self.drawn & ~self.exact_drawn))

    @property
    def wrongly_dropped(self) -> int:
        """Sampled edges the exact answer draws and the drawing does not."""
        return int(np.count_nonzero(~self.drawn & self.exact_drawn))


@dataclass(frozen=True)
class TradeRow:
    """One strategy and precision of a `Trade`, measured.

    Attributes
    ----------
    strategy, precision : str
        One of STRATEGIES and one of PRECISIONS.
    seconds : float or None
        The best of the runs, for the whole model (None: refused); for exact on a
        sample, estimated (see `estimated`).
    runs : int
        How many renders that best is of (0: refused).
    estimated : bool
        Exact was timed on the sample and scaled to the whole model by vertices +
        edges.
    max_error_mm, median_error_mm : float or None
        mm, over the sampled edges both sides draw (exact: 0, it is the reference;
        None when refused or nothing is compared).
    wrongly_kept, wrongly_dropped : int
        Sampled edges drawn that exact does not draw, and left out that exact draws.
    compared : int
        Sampled edges both sides draw.
    refused : str or None
        The core's message when it refused this precision.
    """

    strategy: str
    precision: str
    seconds: float | None
    runs: int
    estimated: bool
    max_error_mm: float | None
    median_error_mm: float | None
    wrongly_kept: int
    wrongly_dropped: int
    compared: int
    refused: str | None = None


#: Trade.csv()'s columns, in order
CSV_COLUMNS = ("strategy", "precision", "seconds", "runs", "estimated", "max_error_mm",
               "median_error_mm", "wrongly_kept", "wrongly_dropped", "compared", "refused")


@dataclass(frozen=True, eq=False)
class Trade:
    """What `measure_trade` answers: a TradeRow per strategy and precision.

    Attributes
    ----------
    edges, vertices : int
        The model's counts.
    sample : (k,) int64
        The edges compared with exact, ascending (every edge when k == edges).
    runs : int
        Renders asked for per cell (the best is kept; TradeRow.runs says how many
        each had).
    rows : tuple of TradeRow
        One per strategy and precision, in STRATEGIES x PRECISIONS order.
    """

    edges: int
    vertices: int
    sample: np.ndarray
    runs: int
    rows: tuple[TradeRow, ...]

    @property
    def sampled(self) -> bool:
        """Whether only some of the edges were compared with exact."""
        return len(self.sample) < self.edges

    def row(self, strategy: str, precision: str) -> TradeRow:
        """The row of `strategy` and `precision`.

        Parameters
        ----------
        strategy : str
            One of STRATEGIES.
        precision : str
            One of PRECISIONS.

        Returns
        -------
        TradeRow

        Raises
        ------
        KeyError
            When there is no such row.
        """
        for r in self.rows:
            if r.strategy == strategy and r.precision == precision:
                return r
        raise KeyError(f"no row for strategy {strategy!r} and precision {precision!r}")

    def csv(self) -> str:
        """The rows as CSV.

        Returns
        -------
        str
            A header line (CSV_COLUMNS), then a line per row: numbers in full (repr),
            true or false, an empty cell for None.
        """
        out = io.StringIO()
        out.write(",".join(CSV_COLUMNS) + "\n")
        for r in self.rows:
            cells = []
            for name in CSV_COLUMNS:
                v = getattr(r, name)
                if v is None:
                    cells.append("")
                elif isinstance(v, bool):
                    cells.append("true" if v else "false")
                elif isinstance(v, float):
                    cells.append(repr(v))
                elif isinstance(v, str):
                    cells.append('"' + v.replace('"', '""') + '"' if any(
                        c in v for c in ',"\n') else v)
                else:
                    cells.append(str(v))
            out.write(",".join(cells) + "\n")
        return out.getvalue()


def compare_with_exact(model: Model, drawing: Drawing, view: View | None = None,
                       sample: np.ndarray | None = None) -> Comparison:
    """Grade a render against the exact one, over a sample of its edges.

    Parameters
    ----------
    model : Model
        The model drawn.
    drawing : Drawing
        Its render (segment_edges numbering model's edges, one segment at most per
        edge, as render() gives).
    view : View, optional
        The View it was drawn through; default ``View()``.
    sample : (k,) int, optional
        The edges to compare; default every edge (exact costs about 60 us an edge).

    Returns
    -------
    Comparison

    Raises
    ------
    ValueError
        When `sample` names an edge the model does not have.
    """
    view = View() if view is None else view
    m = len(model.edges)
    sample = (np.arange(m, dtype=np.int64) if sample is None
              else np.unique(np.asarray(sample, dtype=np.int64)))
    if len(sample) and (sample[0] < 0 or sample[-1] >= m):
        bad = sample[0] if sample[0] < 0 else sample[-1]
        raise ValueError(f"the sample has edge {bad}, but the model's edges are numbered "
                         f"0 to {m - 1}" if m else f"the sample has edge {bad}, but the "
                         "model has no edges")
    exact_segs, exact_has = _exact_sample(model, view, sample)
    return _compare(drawing, sample, exact_segs, exact_has)


def measure_trade(model: Model, view: View | None = None, *, sample: int = DEFAULT_SAMPLE,
                  runs: int = DEFAULT_RUNS, seed: int = 0,
                  progress: Progress | None = None) -> Trade:
    """The speed/accuracy trade of one scene: every strategy and precision, timed and graded.

    Each cell is the best of a few renders, compared with exact over `sample` edges
    drawn uniformly.

    Parameters
    ----------
    model : Model
        The scene, as one Model.
    view : View, optional
        Default ``View()``.
    sample : int
        How many edges to compare with exact (every edge when the model has no
        more): exact is timed on the whole model then, else on the sample.
    runs : int
        Renders per cell, the best kept (>= 1); fewer for a cell whose runs so far
        took CELL_BUDGET_S.
    seed : int
        The sample's seed (`sample_edges`, with no edge put first).
    progress : callable, optional
        ``progress(done, total) -> bool | None``, called as the cells go; returning
        False stops it with `Cancelled`.

    Returns
    -------
    Trade

    Raises
    ------
    ValueError
        For runs < 1 or a sample of no edge.
    Cancelled
        When progress returned False.
    """
    view = View() if view is None else view
    if runs < 1:
        raise ValueError(f"runs must be at least 1, got {runs}")
    m, n = len(model.edges), len(model.vertices)
    if sample <= 0:
        raise ValueError(f"the sample needs at least one edge, got {sample}")
    # uniform: the trade is of the whole scene (the overlay's sample puts clipped edges first)
    edges = sample_edges(m, np.zeros(0, np.int64), sample, seed)
    whole = len(edges) == m
    # exact on the sampled edges alone, and only their vertices: at 1e6 edges the
    # Fractions of every vertex would take longer than the sample itself
    sub = model if whole else _compact(model, edges)
    cells = len(STRATEGIES) * len(PRECISIONS) * runs
    per = 1000                      # progress units per render, so exact's own count
    total = cells * per
    done = [0]

    def step(k: int, of: int) -> bool | None:
        if progress is None:
            return None
        return progress(done[0] + (per * k // of if of else 0), total)

    def timed(call: Callable[[], Drawing]) -> tuple[float, int, Drawing]:
        best, spent, kept, count = math.inf, 0.0, None, 0
        end = done[0] + per * runs
        while count < runs:
            report(progress, done[0], total)
            t = time.perf_counter()
            kept = call()
            dt = time.perf_counter() - t
            best, spent, count = min(best, dt), spent + dt, count + 1
            done[0] += per
            if spent >= CELL_BUDGET_S:       # a slow cell: its noise is small anyway
                break
        done[0] = end
        assert kept is not None
        return best, count, kept

    rows: dict[tuple[str, str], TradeRow] = {}
    reference: tuple[np.ndarray, np.ndarray] | None = None
    scale_up = (n + m) / max(1, len(sub.vertices) + len(sub.edges))
    for strategy in STRATEGIES:
        s, count, ex = timed(partial(render, sub, view, precision="exact", strategy=strategy,
                                     progress=step))
        if reference is None:
            reference = _segments_of(ex, len(edges))
        rows[(strategy, "exact")] = TradeRow(strategy, "exact", s if whole else s * scale_up,
                                             count, not whole, 0.0, 0.0, 0, 0,
                                             int(np.count_nonzero(reference[1])))
    assert reference is not None
    for strategy in STRATEGIES:
        for precision in PRECISIONS:
            if precision == "exact":
                continue
            try:
                s, count, d = timed(partial(render, model, view, precision=precision,
                                            strategy=strategy, progress=step))
            except ValueError as e:           # float32's range, or a window too narrow
                done[0] = _cell_end(done[0], per, runs)
                rows[(strategy, precision)] = TradeRow(strategy, precision, None, 0, False,
                                                       None, None, 0, 0, 0, str(e))
                continue
            c = _compare(d, edges, *reference)
            del d
            rows[(strategy, precision)] = TradeRow(
                strategy, precision, s, count, False, c.max_error_mm, c.median_error_mm,
                c.wrongly_kept, c.wrongly_dropped, c.compared)
    report(progress, total, total)
    ordered = tuple(rows[(s, p)] for s in STRATEGIES for p in PRECISIONS)
    return Trade(m, n, edges, runs, ordered)


def _cell_end(done: int, per: int, runs: int) -> int:
    """The progress count at the end of the cell that `done` is in (a refused cell
    skips its runs)."""
    return (done // (per * runs) + 1) * per * runs


def _compact(model: Model, edges: np.ndarray) -> Model:
    """The Model of `edges` alone (numbered 0..k-1 in their order) on only the
    vertices they use."""
    e = model.edges[edges]
    used, inverse = np.unique(e, return_inverse=True)
    return Model(model.vertices[used], inverse.reshape(e.shape).astype(np.int64))


def _exact_sample(model: Model, view: View,
                  sample: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(segments (k, 2, 2) mm, has (k,) bool): the exact render of the edges
    `sample`, one row per sampled edge."""
    whole = len(sample) == len(model.edges)
    d = render(model if whole else _compact(model, sample), view, precision="exact")
    return _segments_of(d, len(sample))


def _segments_of(d: Drawing, k: int) -> tuple[np.ndarray, np.ndarray]:
    """(segments (k, 2, 2), has (k,) bool) of an exact drawing whose segment_edges
    number the k sampled edges 0..k-1 (of the compacted model, or of the whole one
    when every edge is sampled)."""
    segs = np.zeros((k, 2, 2))
    has = np.zeros(k, dtype=bool)
    e = np.asarray(d.segment_edges)
    segs[e] = d.segments
    has[e] = True
    return segs, has


def _compare(d: Drawing, sample: np.ndarray, exact_segs: np.ndarray,
             exact_has: np.ndarray) -> Comparison:
    """`d` (of the whole model) against the exact rows of the ascending `sample`."""
    seg_e = np.asarray(d.segment_edges)
    pos = np.searchsorted(seg_e, sample)
    found = pos < len(seg_e)
    found[found] = seg_e[pos[found]] == sample[found]
    errors = np.full(len(sample), np.nan)
    both = found & exact_has
    if both.any():
        got = np.asarray(d.segments)[pos[both]]
        # the Hausdorff distance, as the overlay and check_renderer measure an edge
        errors[both] = segment_distance(got, exact_segs[both])
    return Comparison(sample, errors, found, exact_has.copy())
