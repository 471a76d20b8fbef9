"""File ▸ Compare with a renderer… and --compare (issue 29, item 4): a student's
renderer drawn over the reference, coloured by its error; one that raises, returns NaN
or the wrong shape gets a message and the picture stays."""

import json
import textwrap

import numpy as np
import pytest
from PySide6.QtCore import QPointF

import durer_core as dc
from app.components.controller import Controller
from app.window import MainWindow

from .conftest import MODELS, ROOT
from .test_cli import one_line_error, run_main
from .test_overlay import _exact_segment, _hausdorff, _magenta, render_mm

# seconds each (make test-fast leaves them out; make test and CI run them)
pytestmark = pytest.mark.slow

EXAMPLES = ROOT / "examples"

BROKEN = {
    "raises": "def render(vertices, edges, view):\n    return 1 / 0\n",
    "nan": textwrap.dedent("""\
        import numpy as np
        def render(vertices, edges, view):
            s = np.zeros((len(edges), 2, 2))
            s[0, 0, 0] = np.nan
            return s, np.arange(len(edges))
        """),
    "shape": textwrap.dedent("""\
        import numpy as np
        def render(vertices, edges, view):
            return np.zeros((len(edges), 4)), np.arange(len(edges))
        """),
}
SAYS = {"raises": "ZeroDivisionError: division by zero (at ", "nan": "NaN or inf",
        "shape": "(k, 2, 2)"}


def _behind(model):
    """The cube with its back through the eye's plane: edges that need clipping."""
    v = model.vertices - model.bounding_box_center()
    return dc.Model(v * [1.0, 1.0, 1.0] + [0.1, 0.05, 0.3], model.edges)


def _window(qtbot, model=None):
    model = _behind(dc.cube()) if model is None else model
    w = MainWindow(Controller(model, keep_file_coordinates=True), persist=False)
    qtbot.addWidget(w)
    return w


@pytest.mark.parametrize("kind", sorted(BROKEN))
def test_a_broken_renderer_gets_a_message_and_the_picture_stays(qtbot, boxes, tmp_path, kind):
    path = tmp_path / f"{kind}.py"
    path.write_text(BROKEN[kind], encoding="utf-8")
    w = _window(qtbot)
    before = w.controller.drawing
    assert w.overlay.compare_with(f"{path}:render")
    assert w.overlay.settle(60)
    assert len(boxes) == 1 and SAYS[kind] in boxes[0][1] and str(path) in boxes[0][1]
    assert w.controller.drawing is before
    assert w.overlay.layer.their_colours == {}             # nothing of it is drawn
    # still named, so that F6 tries again once it is fixed
    assert w.controls.reload_renderer_action.isEnabled()
    path.write_text((EXAMPLES / "clip_then_divide.py").read_text(), encoding="utf-8")
    w.controls.reload_renderer_action.trigger()
    assert w.overlay.settle(60)
    assert len(boxes) == 1 and w.overlay.layer.their_colours
    assert "comparing" in w.windowTitle() and f"{kind}.py:render" in w.windowTitle()


def test_a_renderer_that_cannot_be_loaded_says_why(qtbot, boxes, tmp_path):
    path = tmp_path / "bad.py"
    path.write_text("def render(:\n", encoding="utf-8")
    w = _window(qtbot)
    w.overlay.compare_with(f"{path}:render")
    assert w.overlay.settle(60)
    assert boxes and boxes[0][0] == "Cannot load the renderer" and "SyntaxError" in boxes[0][1]
    boxes.clear()
    w.overlay.compare_with("nowhere/at/all.py:render")
    assert w.overlay.settle(60)
    assert boxes and "no such file" in boxes[0][1]


def test_listing_3_6_is_drawn_over_the_reference_its_wrong_segments_apart(qtbot, boxes):
    w = _window(qtbot)
    assert w.overlay.compare_with(f"{EXAMPLES / 'listing_3_6.py'}:render")
    assert w.overlay.settle(60)
    assert boxes == []
    c = w.overlay._checked
    theirs = c.answer.drawing
    assert len(theirs.segments) == 12              # it draws every edge, unclipped
    colours = w.overlay.layer.their_colours
    # the edges crossing the near plane are far off (red) or kept wrongly (magenta)
    d = w.controller.drawing
    clipped = set(d.segment_edges[d.segment_clipped.any(axis=1)].tolist())
    assert clipped
    err, only = c.renderer.segments.lookup(theirs.segment_sources, theirs.segment_edges)
    for e, x, o in zip(theirs.segment_edges.tolist(), err, only, strict=True):
        if e in clipped:
            assert o or x > 1.0
        elif not o:
            assert x < 1e-9
    assert max(colours) == 16 or -1 in colours
    assert "listing_3_6.py:render vs exact: worst" in w.overlay.status_text()
    # both answers in the tooltip of one of its segments
    row = int(np.flatnonzero(~only & (err > 1.0))[0]) if (~only & (err > 1.0)).any() else 0
    mid = theirs.segments[row].mean(axis=0)
    tip = w.paper.item_tooltip_at(QPointF(*mid))
    assert tip.startswith("listing_3_6.py:render: edge") and "\nexact:" in tip


def test_a_correct_renderer_agrees_and_follows_the_rotation(qtbot, boxes):
    w = _window(qtbot)
    w.overlay.compare_with(f"{EXAMPLES / 'clip_then_divide.py'}:render")
    assert w.overlay.settle(60)
    r = w.overlay._checked.renderer
    assert r.worst < 1e-9 and r.one_side == 0
    assert set(w.overlay.layer.their_colours) <= set(range(8))    # below 1e-8 mm
    first = w.overlay._checked.answer.drawing
    w.rotate_step(+1)
    assert w.overlay.settle(60)
    again = w.overlay._checked
    assert again.reference.picture.drawing is w.controller.picture.drawing
    assert not np.array_equal(again.answer.drawing.segments, first.segments)
    w.overlay.stop_comparing()
    assert w.overlay.layer.their_colours == {} and "comparing" not in w.windowTitle()
    assert not w.controls.reload_renderer_action.isEnabled()


def test_a_renderer_that_drops_edges_has_them_drawn_dashed(qtbot, boxes, tmp_path):
    path = tmp_path / "half.py"
    path.write_text(textwrap.dedent(f"""\
        import importlib.util
        spec = importlib.util.spec_from_file_location("c", {str(EXAMPLES / 'clip_then_divide.py')!r})
        c = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(c)
        def render(vertices, edges, view):
            s, e = c.render(vertices, edges, view)
            return s[e % 2 == 0], e[e % 2 == 0]
        """), encoding="utf-8")
    model = dc.cube()
    w = _window(qtbot, model)
    w.overlay.compare_with(f"{path}:render")
    assert w.overlay.settle(60)
    marks = w.overlay.layer.their_missing
    assert len(marks) == 6                                     # the odd edges
    view = w.controller.state.view
    for e in range(1, 12, 2):                # each the exact segment (the oracle's)
        exact = _exact_segment(model, view, e)
        assert min(_hausdorff(m, exact) for m in marks) < 1e-9
    # painted dashed: along the middle of each, magenta dashes over the picture's own
    # segment, with gaps between them (a solid line would be "drawn by it only")
    k = 20.0
    lo, hi = marks.min(axis=(0, 1)) - 1, marks.max(axis=(0, 1)) + 1
    on = _magenta(render_mm(w, lo, hi, k))
    for s in marks:
        t = np.linspace(0.2, 0.8, int(np.hypot(*(s[1] - s[0])) * k))
        p = s[0] + t[:, None] * (s[1] - s[0])
        hit = on[((p[:, 1] - lo[1]) * k).astype(int), ((p[:, 0] - lo[0]) * k).astype(int)]
        runs = np.count_nonzero(np.diff(hit.astype(int)) == 1)
        # a dash and a gap are some 1.2 mm: ~0.5 dashes a mm of the middle 60 %
        assert 0.35 < hit.mean() < 0.85 and runs >= max(3, 0.3 * np.hypot(*(s[1] - s[0]))), \
            (hit.mean(), runs)


def test_the_dialog_says_that_loading_runs_the_code(qtbot):
    from app.overlay import CompareDialog
    d = CompareDialog("")
    qtbot.addWidget(d)
    from PySide6.QtWidgets import QLabel
    text = " ".join(label.text() for label in d.findChildren(QLabel))
    assert "runs its code" in text and "trust" in text
    assert d.run_button.text() == "Load and run it"
    d.field.setText("no colon")
    d.run_button.click()
    assert d.result() == 0 and "MODULE_OR_FILE:FUNCTION" in d.problem.text()


def test_a_renderer_that_hangs_can_be_cancelled(qtbot, boxes, tmp_path):
    path = tmp_path / "slow.py"
    path.write_text("import time\ndef render(vertices, edges, view):\n"
                    "    time.sleep(30)\n", encoding="utf-8")
    w = _window(qtbot)
    w.overlay.compare_with(f"{path}:render")
    qtbot.wait(400)
    assert w.overlay.background.running
    assert not w.overlay.background._button.isHidden()       # its Cancel, in the bar
    assert w.rotate_step(+1)                                  # the window is free
    w.overlay.background._button.click()
    assert not w.overlay.background.running and boxes == []


# -- the command line ------------------------------------------------------------------
@pytest.mark.parametrize("kind", sorted(BROKEN))
def test_compare_on_the_command_line_fails_with_exit_2(tmp_path, kind):
    path = tmp_path / f"{kind}.py"
    path.write_text(BROKEN[kind], encoding="utf-8")
    r = run_main("--compare", f"{path}:render", "--snapshot", str(tmp_path / "s.png"))
    assert r.returncode == 2 and SAYS[kind] in one_line_error(r.stderr)
    assert not (tmp_path / "s.png").exists()


def test_compare_on_the_command_line_makes_a_snapshot(tmp_path):
    out = tmp_path / "s.png"
    r = run_main("--compare", f"{EXAMPLES / 'clip_then_divide.py'}:render",
                 "--error-against-exact", "--snapshot", str(out))
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10_000


@pytest.mark.parametrize("args, says", [
    (("--compare", "nocolon"), "MODULE_OR_FILE:FUNCTION"),
    (("--compare", "x.py:render", "--export-json", "-"), "--export-json"),
    (("--compare", "nosuch_module_here:render", "--snapshot", "/nonexistent/s.png"),
     "no such module"),
])
def test_compare_usage_errors(args, says, tmp_path):
    r = run_main(*args)
    assert r.returncode == 2 and says in one_line_error(r.stderr)


def test_error_against_exact_flag_with_export_json_changes_nothing():
    a = run_main("--export-json", "-", "--error-against-exact")
    b = run_main("--export-json", "-")
    assert a.returncode == 0 and a.stdout == b.stdout and json.loads(a.stdout)


def test_another_renderer_chosen_while_one_runs_is_the_one_drawn(qtbot, boxes):
    w = _window(qtbot)
    w.overlay.compare_with(f"{EXAMPLES / 'clip_then_divide.py'}:render")
    w.overlay.compare_with(f"{EXAMPLES / 'listing_3_6.py'}:render")      # before the first is done
    assert w.overlay.settle(60)
    assert w.overlay._checked.answer.name.endswith("listing_3_6.py:render")
    assert "listing_3_6.py:render" in w.windowTitle() and boxes == []


def test_two_models_are_compared_each_by_its_own_edges(qtbot, boxes):
    w = MainWindow(persist=False)
    qtbot.addWidget(w)
    assert w.open_model(str(MODELS / "lute.durer"))
    assert w.add_model(str(MODELS / "candlestick-front.durer"))
    w.controller.set_option("error", True)
    w.overlay.compare_with(f"{EXAMPLES / 'clip_then_divide.py'}:render")
    assert w.overlay.settle(120)
    c = w.overlay._checked
    assert set(c.answer.drawing.segment_sources.tolist()) == {0, 1}
    assert c.renderer.worst < 1e-9 and c.renderer.one_side == 0
    assert c.picture.worst < 1e-9 and c.picture.one_side == 0
