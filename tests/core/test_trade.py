"""The speed/accuracy trade measured (durer_core/trade.py): the errors against an
exact oracle of the test's own (tests/core/oracle.py, Fractions), the wrong keep/drop
decisions, the sample, the rows, progress and Cancel."""

import numpy as np
import pytest

import durer_core as dc

from . import oracle


def _scene(seed: int = 3):
    """Edges inside the volume, edges crossing the window's right side plane (clipped
    there), edges behind the eye (drawn by nobody), and one edge a hair outside the
    right side plane (exactly outside; float32 cannot tell)."""
    rng = np.random.default_rng(seed)
    z = rng.uniform(1, 3, (40, 1))
    inside = np.hstack([rng.uniform(-0.45, 0.45, (40, 2)) * z, z])
    z = rng.uniform(1, 3, (20, 1))
    out = np.hstack([rng.uniform(0.6, 0.9, (20, 1)) * z, rng.uniform(-0.4, 0.4, (20, 1)) * z, z])
    behind = rng.uniform(-1, 1, (10, 3)) - [0, 0, 2]
    hair = np.array([[0.5 * 2 * (1 + 1e-9), 0.1, 2.0], [0.5 * 3 * (1 + 1e-9), -0.1, 3.0]])
    v = np.vstack([inside, out, behind, hair])
    e = [(i, i + 1) for i in range(0, 39, 2)]               # inside to inside
    e += [(i, 40 + i) for i in range(20)]                   # inside to outside
    e += [(60 + i, 61 + i) for i in range(0, 9, 2)]         # behind the eye
    e += [(70, 71)]                                          # the hair outside
    return dc.Model(v, np.array(e))


def _expected(model, view, drawing, sample):
    """(errors (k,), drawn (k,), exact_drawn (k,)) from the oracle: the exact ends,
    correctly rounded (float of a Fraction), and the drawn ones' distance from them."""
    pts = oracle.exact_scene(model.vertices.tolist())
    got = dict(zip(drawing.segment_edges.tolist(), drawing.segments, strict=True))
    errors, drawn, exact = [], [], []
    for j in sample.tolist():
        a, b = (pts[i] for i in model.edges[j])
        t = oracle.interval(view, a, b)
        want = None if t is None else np.array(
            [[float(c) for c in oracle.picture(view, oracle.point(a, b, s))] for s in t])
        drawn.append(j in got)
        exact.append(want is not None)
        if j in got and want is not None:
            # the exact ends from the oracle; the distance as dc.segment_distance
            # measures it (tested on its own in test_compare.py)
            errors.append(float(dc.segment_distance(got[j][None], want[None])[0]))
        else:
            errors.append(np.nan)
    return np.array(errors), np.array(drawn), np.array(exact)


@pytest.mark.parametrize("precision", ["float32", "float64"])
def test_the_errors_are_each_edges_distance_from_the_exact_segment(precision):
    model, view = _scene(), dc.View()
    d = dc.render(model, view, precision=precision)
    sample = np.arange(len(model.edges))
    c = dc.compare_with_exact(model, d, view, sample)
    errors, drawn, exact = _expected(model, view, d, sample)
    np.testing.assert_array_equal(c.sample, sample)
    np.testing.assert_array_equal(c.drawn, drawn)
    np.testing.assert_array_equal(c.exact_drawn, exact)
    np.testing.assert_array_equal(c.errors, errors)            # nan where not both
    both = drawn & exact
    assert c.compared == int(both.sum()) == 40
    assert c.max_error_mm == errors[both].max()
    assert c.median_error_mm == np.median(errors[both])
    assert c.wrongly_kept == int((drawn & ~exact).sum())
    assert c.wrongly_dropped == int((~drawn & exact).sum())
    if precision == "float32":
        # the clipped ends are rounded in float32: measurably off, yet well inside 1e-3 mm
        assert 1e-8 < c.max_error_mm < 1e-3
    else:
        assert c.max_error_mm < 1e-12


@pytest.mark.parametrize("precision, kept", [("float32", 1), ("float64", 0)])
def test_a_hair_outside_a_side_plane_is_a_wrong_keep_in_float32_only(precision, kept):
    model, view = _scene(), dc.View()
    d = dc.render(model, view, precision=precision)
    c = dc.compare_with_exact(model, d, view)
    hair = len(model.edges) - 1
    assert not c.exact_drawn[hair]
    # 1 + 1e-9 is 1 in float32: it draws the edge on the side plane; float64 sees it out
    assert c.drawn[hair] == bool(kept)
    assert (c.wrongly_kept, c.wrongly_dropped) == (kept, 0)
    # an edge drawn that exact drops has no error of its own: it is only counted
    assert np.isnan(c.errors[hair])


def test_a_sample_is_compared_on_its_own_edges_only():
    model, view = _scene(), dc.View()
    d = dc.render(model, view, precision="float32")
    sample = np.array([45, 3, 30, 20])               # unordered: compared ascending
    c = dc.compare_with_exact(model, d, view, sample)
    errors, drawn, exact = _expected(model, view, d, np.sort(sample))
    np.testing.assert_array_equal(c.sample, [3, 20, 30, 45])
    np.testing.assert_array_equal(c.errors, errors)
    np.testing.assert_array_equal(c.drawn, drawn)
    np.testing.assert_array_equal(c.exact_drawn, exact)


def test_a_sample_naming_an_edge_the_model_lacks_says_which():
    model = _scene()
    d = dc.render(model)
    with pytest.raises(ValueError, match="the sample has edge 46, but the model's edges are "
                                         "numbered 0 to 45"):
        dc.compare_with_exact(model, d, dc.View(), [3, 46])


def test_nothing_drawn_by_both_has_no_error_rather_than_nan():
    model = dc.Model([[0, 0, -1], [1, 0, -2]], [[0, 1]])
    c = dc.compare_with_exact(model, dc.render(model), dc.View())
    assert c.compared == 0 and c.max_error_mm is None and c.median_error_mm is None


def test_the_trade_samples_uniformly_without_replacement_sorted_and_repeatably():
    none_first = np.zeros(0, np.int64)
    s = dc.sample_edges(1_000_000, none_first, 1000, seed=4)
    assert len(s) == len(np.unique(s)) == 1000 and np.all(np.diff(s) > 0)
    assert 0 <= s[0] and s[-1] < 1_000_000
    np.testing.assert_array_equal(s, dc.sample_edges(1_000_000, none_first, 1000, seed=4))
    np.testing.assert_array_equal(dc.sample_edges(7, none_first, 1000), np.arange(7))
    with pytest.raises(ValueError, match="at least one edge"):
        dc.measure_trade(_scene(), sample=0)


def test_measure_trade_times_every_cell_and_grades_it_against_exact():
    model, view = _scene(), dc.View()
    trade = dc.measure_trade(model, view, sample=1000, runs=2)
    assert trade.edges == len(model.edges) and not trade.sampled and trade.runs == 2
    assert [(r.strategy, r.precision) for r in trade.rows] == [
        (s, p) for s in dc.STRATEGIES for p in dc.PRECISIONS]
    for r in trade.rows:
        assert r.seconds > 0 and not r.estimated and r.refused is None
        assert r.runs == 2          # a few ms a cell: every run is made
        if r.precision == "exact":
            assert (r.max_error_mm, r.median_error_mm, r.wrongly_kept, r.wrongly_dropped) == \
                (0.0, 0.0, 0, 0)
            continue
        d = dc.render(model, view, precision=r.precision, strategy=r.strategy)
        errors, drawn, exact = _expected(model, view, d, trade.sample)
        both = drawn & exact
        assert r.compared == int(both.sum())
        assert r.max_error_mm == errors[both].max()
        assert r.median_error_mm == np.median(errors[both])
        assert r.wrongly_kept == int((drawn & ~exact).sum())
        assert r.wrongly_dropped == int((~drawn & exact).sum())
    # both strategies do the same arithmetic, so they err alike
    for p in ("float32", "float64"):
        a, b = trade.row("vertex", p), trade.row("edge", p)
        assert (a.max_error_mm, a.median_error_mm) == (b.max_error_mm, b.median_error_mm)
    with pytest.raises(KeyError, match="no row"):
        trade.row("vertex", "float16")


def test_on_a_sample_exact_is_timed_on_it_and_scaled_to_the_whole_model():
    model, view = _scene(), dc.View()
    trade = dc.measure_trade(model, view, sample=10, runs=1, seed=2)
    assert trade.sampled
    uniform = dc.sample_edges(len(model.edges), np.zeros(0, np.int64), 10, seed=2)
    np.testing.assert_array_equal(trade.sample, uniform)
    exact = trade.row("vertex", "exact")
    assert exact.estimated and exact.seconds > 0
    for p in ("float32", "float64"):
        r = trade.row("edge", p)
        d = dc.render(model, view, precision=p, strategy="edge")
        errors, drawn, exact_drawn = _expected(model, view, d, trade.sample)
        both = drawn & exact_drawn
        assert r.compared == int(both.sum())
        assert r.max_error_mm == (errors[both].max() if both.any() else None)


def test_float32_refusing_the_coordinates_is_a_row_that_says_so():
    model = dc.Model([[0, 0, 3e200], [1e200, 0, 4e200]], [[0, 1]])
    trade = dc.measure_trade(model, dc.View(), runs=1)
    r = trade.row("vertex", "float32")
    assert r.seconds is None and r.max_error_mm is None
    assert "overflow float32" in r.refused
    assert trade.row("vertex", "float64").max_error_mm == 0.0 or \
        trade.row("vertex", "float64").max_error_mm < 1e-12
    csv = trade.csv().splitlines()
    assert csv[1].startswith("vertex,float32,,0,false,,,0,0,0,")
    assert "overflow float32" in csv[1]


def test_a_slow_cell_stops_repeating_once_it_took_the_budget(monkeypatch):
    from durer_core import trade as trade_module
    monkeypatch.setattr(trade_module, "CELL_BUDGET_S", 0.0)
    trade = dc.measure_trade(_scene(), runs=3)
    assert [r.runs for r in trade.rows] == [1] * 6 and trade.runs == 3


def test_progress_counts_up_to_its_total_and_false_cancels():
    model = _scene()
    seen = []
    dc.measure_trade(model, runs=2, progress=lambda d, t: seen.append((d, t)))
    totals = {t for _, t in seen}
    assert len(totals) == 1
    done = [d for d, _ in seen]
    assert done == sorted(done) and done[0] == 0 and done[-1] == totals.pop()
    calls = []

    def stop(d, t):
        calls.append(d)
        return False if len(calls) > 3 else None
    with pytest.raises(dc.Cancelled):
        dc.measure_trade(model, runs=2, progress=stop)


def test_csv_has_a_header_and_every_number_in_full():
    trade = dc.measure_trade(_scene(), runs=1)
    lines = trade.csv().splitlines()
    assert lines[0] == ("strategy,precision,seconds,runs,estimated,max_error_mm,"
                        "median_error_mm,wrongly_kept,wrongly_dropped,compared,refused")
    assert len(lines) == 1 + len(trade.rows)
    for line, r in zip(lines[1:], trade.rows, strict=True):
        cells = line.split(",")
        assert cells[:2] == [r.strategy, r.precision]
        assert float(cells[2]) == r.seconds and int(cells[3]) == r.runs == 1
        assert cells[4] == "false" and float(cells[5]) == r.max_error_mm
        assert float(cells[6]) == r.median_error_mm
        assert [int(c) for c in cells[7:10]] == [r.wrongly_kept, r.wrongly_dropped, r.compared]
        assert cells[10] == ""
