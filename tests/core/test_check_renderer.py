"""dc.check_renderer: the three student renderers of examples/ fail exactly the cases
they should, with the right messages; dc.render passes in float64 and exact, and
float32 at 1e-3 mm fails exactly where docs/benchmarks.md's trade table says; the protocol's
failures are that case's, and the run goes on."""

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

import durer_core as dc
from durer_core.checkcases import CASE_NAMES, RANDOM_EDGES, RANDOM_SAMPLE, cases

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

ALL = set(CASE_NAMES)
#: the book's program has no clipping: it is right only where everything is in view
LISTING_FAILS = ALL - {"the book's cube", "a zero-length edge", "an empty model"}
#: projecting keeps lines straight only in front of the eye: wrong wherever an edge
#: reaches behind the near plane
DIVIDE_FIRST_FAILS = {"behind the eye", "crossing z = 0", "through the eye", "on the near plane",
                      "long edges clipped at the near plane, 0.1-wide window",
                      "1e5 random edges, for time"}
FLOAT32_FAILS = {"long edges clipped at the near plane, 0.1-wide window", "huge, 1e200"}


def example(name):
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.render


def dc_render(precision="float64", strategy="vertex"):
    def render(vertices, edges, view):
        return dc.render(dc.Model(vertices, edges), view, precision=precision,
                         strategy=strategy)
    return render


@pytest.fixture(scope="module")
def listing():
    return dc.check_renderer(example("listing_3_6"), name="listing_3_6")


@pytest.fixture(scope="module")
def divide_first():
    return dc.check_renderer(example("divide_then_clip"))


def failed(report):
    return {c.name for c in report.failures}


def test_the_cases_are_the_issues_fifteen():
    assert tuple(c.name for c in cases()) == CASE_NAMES == (
        "the book's cube", "behind the eye", "crossing z = 0", "through the eye",
        "on the near plane", "an edge in a side plane", "nearly in a side plane",
        "far, z = 1e7", "huge, 1e200", "tiny, 1e-200", "an off-centre window",
        "long edges clipped at the near plane, 0.1-wide window", "a zero-length edge",
        "an empty model", "1e5 random edges, for time")


@pytest.mark.slow
def test_listing_3_6_fails_every_case_that_needs_clipping(listing):
    assert failed(listing) == LISTING_FAILS
    assert not listing.passed
    behind = listing.case("behind the eye")
    # every one of its 60 edges is mirrored into the picture
    assert (behind.wrongly_kept, behind.wrongly_dropped, behind.edges) == (60, 0, 60)
    assert behind.expected is None and behind.drawn is not None
    assert "60 edges drawn that should not be (wrongly kept)" in behind.problems(1e-9)
    eye = listing.case("through the eye")
    # the 20 edges from the vertex at the eye divide 0 by 0; the others are right
    assert eye.non_finite == 20
    assert eye.max_error_mm < 1e-12
    assert "20 segments with NaN or inf (a division by zero, or 0/0)" in eye.problems(1e-9)
    assert "invalid value encountered in divide" in eye.warnings
    assert np.isnan(eye.drawn[0]).all()
    crossing = listing.case("crossing z = 0")
    assert crossing.max_error_mm > 50                     # a line across the picture
    assert crossing.exception is None


def test_the_worst_edge_is_what_was_drawn_and_the_exact_answer(listing):
    case = {c.name: c for c in cases()}["crossing z = 0"]
    r = listing.case("crossing z = 0")
    j = r.worst_edge
    exact = dc.render(dc.Model(case.vertices, case.edges), case.view, precision="exact")
    k = int(np.flatnonzero(exact.segment_edges == j)[0])
    assert np.array_equal(np.array(r.expected), exact.segments[k])
    mine = example("listing_3_6")(case.vertices, case.edges, case.view)[0][j]
    assert np.array_equal(np.array(r.drawn), mine)
    a, b = case.edges[j]
    assert r.worst_vertices == (tuple(case.vertices[a]), tuple(case.vertices[b]))
    # the Hausdorff distance of the two segments
    assert r.max_error_mm == pytest.approx(_hausdorff(mine, exact.segments[k]), rel=1e-12)


@pytest.mark.slow
def test_divide_first_fails_where_an_edge_reaches_behind_the_near_plane(divide_first):
    assert failed(divide_first) == DIVIDE_FIRST_FAILS
    long = divide_first.case("long edges clipped at the near plane, 0.1-wide window")
    # the end behind the eye comes back mirrored, and the 2D clip throws the edge away
    assert (long.wrongly_dropped, long.wrongly_kept) == (150, 0)
    assert long.drawn is None and long.expected is not None
    assert "150 edges left out that should be drawn (wrongly dropped)" in long.problems(1e-9)
    near = divide_first.case("on the near plane")
    assert near.wrongly_kept == 10                # the edges between the eye and the plane
    assert divide_first.case("through the eye").non_finite == 20


def test_the_report_card_says_which_case_what_went_wrong_and_the_worst_edge(listing):
    card = listing.card()
    assert card.startswith("behind the eye: FAIL\n  the case: edges wholly behind the eye")
    for name in LISTING_FAILS:
        assert f"{name}: FAIL" in card
    assert "the book's cube" not in card
    block = card.split("\n\n")[0].splitlines()
    assert block[2] == "  wrong: 60 edges drawn that should not be (wrongly kept)"
    assert block[5].startswith("    you drew:   (") and block[6] == "    the answer: nothing"
    assert "error:      not a number: what was drawn is NaN or inf" in card
    table = listing.table().splitlines()
    assert table[0].split()[:2] == ["case", "result"]
    assert table[2].startswith("the book's cube") and " pass " in table[2]
    assert table[-1].startswith("3 of 15 cases pass.")


def test_the_correct_student_renderer_passes():
    r = dc.check_renderer(example("clip_then_divide"))
    assert r.passed, r.text()
    assert all(c.max_error_mm <= 1e-9 for c in r.cases)
    assert r.card() == "Every case is within 1e-09 mm of the exact answer."


@pytest.mark.slow
@pytest.mark.parametrize("strategy", dc.STRATEGIES)
def test_dc_render_float64_passes(strategy):
    r = dc.check_renderer(dc_render("float64", strategy))
    assert r.passed, r.text()


@pytest.mark.slow
def test_dc_render_exact_passes():
    r = dc.check_renderer(dc_render("exact"))
    assert r.passed, r.text()
    # the exact renderer is the reference: nothing but the float64 rounding of both
    assert max(c.max_error_mm for c in r.cases) == 0.0


@pytest.mark.slow
def test_float32_at_1e_3_fails_exactly_what_the_trade_table_puts_beyond_it():
    r = dc.check_renderer(dc_render("float32"), tolerance=1e-3)
    assert failed(r) == FLOAT32_FAILS
    huge = r.case("huge, 1e200")
    assert huge.exception.startswith("ValueError: coordinates up to 3.97938e+200 overflow "
                                     "float32; use float64")
    long = r.case("long edges clipped at the near plane, 0.1-wide window")
    assert 1e-2 < long.max_error_mm < 1.0
    assert all(c.max_error_mm <= 1e-3 for c in r.cases if c.name not in FLOAT32_FAILS)
    # and at the default 1e-9 mm it fails nearly everything
    assert len(dc.check_renderer(dc_render("float32")).failures) >= 10


@pytest.mark.slow
def test_the_random_case_is_compared_on_a_sample_and_says_so():
    r = dc.check_renderer(dc_render(), only=["1e5 random edges, for time"])
    c = r.cases[0]
    assert (c.edges, c.checked) == (RANDOM_EDGES, RANDOM_SAMPLE)
    assert c.reference == "exact, on 1,000 edges sampled from 100,000"
    assert c.seconds > 0 and c.render_seconds > 0
    assert c.time_ratio == c.seconds / c.render_seconds
    assert r.case("1e5 random edges, for time") is c


# -- the tolerance and the band --------------------------------------------------
def shifted(dx, drop_last=False):
    correct = example("clip_then_divide")

    def render(vertices, edges, view):
        segs, seg_e = correct(vertices, edges, view)
        segs = segs.copy()
        segs[:, :, 0] += dx
        if drop_last and len(seg_e):
            return segs[:-1], seg_e[:-1]
        return segs, seg_e
    return render


def test_a_shift_by_the_tolerance_is_measured_as_it_is():
    cube = ["the book's cube"]
    c = dc.check_renderer(shifted(3e-9), only=cube).cases[0]
    assert not c.passed and c.max_error_mm == pytest.approx(3e-9, rel=1e-4)
    assert c.problems(1e-9) == ["the largest error is 3e-09 mm (the tolerance is 1e-09 mm)"]
    assert dc.check_renderer(shifted(0.5e-9), only=cube).passed
    assert dc.check_renderer(shifted(3e-9), tolerance=5e-9, only=cube).passed


def test_an_edge_left_out_is_wrong_by_its_length():
    r = dc.check_renderer(shifted(0.0, drop_last=True), only=["the book's cube"]).cases[0]
    assert (r.wrongly_dropped, r.wrongly_kept, r.worst_edge) == (0 + 1, 0, 11)
    exact = dc.render(dc.cube(), dc.View(), precision="exact")
    assert r.max_error_mm == pytest.approx(np.hypot(*(exact.segments[11, 1]
                                                      - exact.segments[11, 0])))


@pytest.mark.slow
def test_ends_in_either_order():
    correct = example("clip_then_divide")

    def reversed_ends(vertices, edges, view):
        segs, seg_e = correct(vertices, edges, view)
        return segs[:, ::-1], seg_e
    assert dc.check_renderer(reversed_ends).passed


@pytest.mark.slow
def test_edges_within_the_tolerance_of_the_window_may_go_either_way():
    # drop every edge lying exactly in a side plane: the exact answer draws them (the
    # boundary is inside), but a window 1e-9 mm smaller does not, so this is within
    # the tolerance, while dropping an edge well inside the window is not
    correct = example("clip_then_divide")

    left_out = []

    def strict(vertices, edges, view):
        segs, seg_e = correct(vertices, edges, view)
        x = vertices[edges[seg_e]]
        on_left = (x[:, :, 0] == view.xmin * x[:, :, 2]).all(axis=1)
        left_out.append(int(on_left.sum()))
        return segs[~on_left], seg_e[~on_left]
    name = "an edge in a side plane"
    c = dc.check_renderer(strict, only=[name]).cases[0]
    case = {k.name: k for k in cases()}[name]
    exact = dc.render(dc.Model(case.vertices, case.edges), case.view, precision="exact")
    x = case.vertices[case.edges[exact.segment_edges]]
    drawn_in_left = int((x[:, :, 0] == -0.5 * x[:, :, 2]).all(axis=1).sum())
    assert left_out[0] == drawn_in_left > 10      # ... which the exact answer draws
    assert c.passed and c.wrongly_dropped == 0 and c.max_error_mm < 1e-13


# -- the protocol -------------------------------------------------------------------
def test_what_the_renderer_is_given():
    seen = []

    def spy(vertices, edges, view):
        seen.append((vertices.dtype, vertices.shape[1:], vertices.flags.writeable,
                     edges.dtype, edges.shape[1:], edges.flags.writeable, type(view)))
        vertices[0, 0] = 1.0                        # read-only: this raises
    r = dc.check_renderer(spy)
    assert len(seen) == 15
    assert set(seen) == {(np.dtype(np.float64), (3,), False, np.dtype(np.int64), (2,), False,
                          dc.View)}
    cube = r.case("the book's cube")
    assert cube.exception.startswith("ValueError: assignment destination is read-only (at ")
    assert "test_check_renderer.py:" in cube.exception
    # each case fails on its own, and the run goes on to the next
    assert all(c.exception.startswith("ValueError: assignment destination is read-only")
               for c in r.cases)


@pytest.mark.parametrize("answer, message", [
    (None, "it returned a NoneType, not a Drawing or a pair (segments, segment_edges)"),
    ((1, 2, 3), "it returned a tuple of 3, not a Drawing or a pair"),
    ((np.zeros((12, 4)), np.arange(12)), "segments must be a (k, 2, 2) array of numbers (mm); "
                                          "got shape (12, 4), dtype float64"),
    ((np.zeros((12, 2, 2)), np.zeros(12)), "segment_edges must be a (k,) array of integers; "
                                           "got shape (12,), dtype float64"),
    ((np.zeros((12, 2, 2)), np.arange(11)), "12 segments but 11 segment_edges"),
    ((np.zeros((1, 2, 2)), np.array([12])), "segment_edges has 12, but the edges are "
                                            "numbered 0 to 11"),
    (([[1, 2], [3]], [0]), "its answer is not two arrays"),
])
def test_an_answer_that_breaks_the_protocol_fails_that_case(answer, message):
    r = dc.check_renderer(lambda v, e, view: answer, only=["the book's cube"]).cases[0]
    assert not r.passed and r.seconds is not None
    assert r.exception.startswith("its answer breaks the protocol: " + message)
    assert np.isnan(r.max_error_mm)


@pytest.mark.slow
def test_an_exception_fails_that_case_and_the_run_goes_on():
    def fussy(vertices, edges, view):
        if len(edges) == 0:
            raise ZeroDivisionError("no edges to draw")
        return example("clip_then_divide")(vertices, edges, view)
    r = dc.check_renderer(fussy)
    assert failed(r) == {"an empty model"}
    c = r.case("an empty model")
    assert c.exception.startswith("ZeroDivisionError: no edges to draw (at ")
    assert c.seconds is None and "ZeroDivisionError" in r.table()


def test_a_drawing_or_lists_are_accepted():
    r = dc.check_renderer(lambda v, e, view: dc.render(dc.Model(v, e), view),
                          only=["the book's cube", "an empty model"])
    assert r.passed
    exact = dc.render(dc.cube(), dc.View(), precision="exact")
    as_lists = dc.check_renderer(lambda v, e, view: (exact.segments.tolist(),
                                                     exact.segment_edges.tolist()),
                                 only=["the book's cube"])
    assert as_lists.passed and as_lists.cases[0].max_error_mm == 0.0


def test_bad_arguments():
    with pytest.raises(TypeError, match="needs a function"):
        dc.check_renderer("render")
    with pytest.raises(ValueError, match="the tolerance must be"):
        dc.check_renderer(example("listing_3_6"), tolerance=-1)
    with pytest.raises(ValueError, match="no case named 'cube'"):
        dc.check_renderer(example("listing_3_6"), only=["cube"])


def test_the_report_as_json(listing):
    doc = json.loads(json.dumps(listing.as_dict(), allow_nan=False))
    assert doc["renderer"] == "listing_3_6" and doc["tolerance_mm"] == 1e-9
    assert [c["case"] for c in doc["cases"]] == list(CASE_NAMES)
    eye = doc["cases"][CASE_NAMES.index("through the eye")]
    assert eye["drawn"][0] == [None, None]              # NaN is null
    assert eye["non_finite"] == 20 and eye["passed"] is False
    behind = doc["cases"][CASE_NAMES.index("behind the eye")]
    assert behind["expected"] is None and behind["wrongly_kept"] == 60
    assert behind["problems"][0] == "60 edges drawn that should not be (wrongly kept)"


def _hausdorff(s, t):
    def to_segment(p, seg):
        a, b = seg
        ab = b - a
        u = np.clip(np.dot(p - a, ab) / np.dot(ab, ab), 0, 1) if np.dot(ab, ab) else 0.0
        return np.hypot(*(p - (a + u * ab)))
    return max(max(to_segment(p, t) for p in s), max(to_segment(p, s) for p in t))


def test_the_docs_show_the_card_listing_3_6_gets(listing):
    page = Path(__file__).resolve().parents[2] / "docs" / "students.md"
    section = page.read_text(encoding="utf-8").split("# Your renderer, checked (for students)\n")[1]
    fences = section.split("```\n")
    table, blocks = fences[1], fences[3]
    assert table.splitlines()[0] == ("Checking examples/listing_3_6.py:render against the "
                                     "exact renderer, tolerance 1e-09 mm")

    def cells(text):                     # every column but the time, which varies
        import re
        rows = [re.split(r"\s{2,}", line.strip()) for line in text.splitlines()
                if set(line) != {"-"}]
        return [r[:6] + r[7:] if len(r) >= 7 else r for r in rows]
    assert cells("\n".join(table.splitlines()[2:])) == cells(listing.table())
    assert listing.card().startswith(blocks.rstrip("\n"))
    assert blocks.count(": FAIL\n") == 3


def test_a_renderer_cannot_spoil_the_cases_or_end_the_run():
    import sys

    def vandal(vertices, edges, view):
        vertices.setflags(write=True)           # a copy of its own: allowed, and harmless
        vertices[:] = 0.0
        if len(edges) == 0:
            sys.exit(0)                          # not a pass: that case's failure
        return example("clip_then_divide")(vertices, edges, view)
    r = dc.check_renderer(vandal, only=["the book's cube", "an empty model"])
    assert r.case("an empty model").exception.startswith("SystemExit: 0 (at ")
    assert not r.case("the book's cube").passed              # it drew the zeros
    # the next renderer gets the cases untouched
    assert dc.check_renderer(example("clip_then_divide"), only=["the book's cube"]).passed


def test_an_exception_deep_in_numpy_points_at_the_renderers_line():
    def reduces_nothing(vertices, edges, view):
        return np.max(vertices[:, 2]), None      # an empty array has no max
    c = dc.check_renderer(reduces_nothing, only=["an empty model"]).cases[0]
    assert c.exception.startswith("ValueError: zero-size array to reduction operation maximum")
    assert c.exception.endswith(f"(at {Path(__file__).relative_to(Path.cwd())}:"
                                f"{reduces_nothing.__code__.co_firstlineno + 1})")
