"""View ▸ Error against exact (issue 29, item 1): the picture's dots and segments
coloured by their distance from the exact answer, on a sample, on a thread; checked
against the Fraction oracle here."""

from fractions import Fraction as F

import numpy as np
import pytest
from PySide6.QtCore import QPointF

import durer_core as dc
from app.components import errorcheck
from app.components.controller import Controller
from app.window import MainWindow
from tests.core.oracle import interval, picture, point

# seconds each (make test-fast leaves them out; make test and CI run them)
pytestmark = pytest.mark.slow


def _scene(n_edges=300, seed=5):
    """Random edges around the eye's line of sight, many crossing the window's sides
    and the near plane, in file coordinates (nothing moves them)."""
    rng = np.random.default_rng(seed)
    v = rng.uniform(-1.5, 1.5, (n_edges, 3)) + [0, 0, 1.2]
    e = rng.integers(0, n_edges, (n_edges, 2))
    return dc.Model(v, e[e[:, 0] != e[:, 1]])


def _window(qtbot, model, precision="float32", limit=None):
    w = MainWindow(Controller(model, keep_file_coordinates=True, precision=precision),
                   persist=False)
    qtbot.addWidget(w)
    if limit is not None:
        w.overlay.limit = limit
    return w


def _hausdorff(s, t):
    """The farthest any point of segment s (2, 2) is from t, or of t from s (mm)."""
    def to(p, q):
        a, b = q
        ab = b - a
        den = ab @ ab
        u = 0.0 if den == 0 else min(1.0, max(0.0, (p - a) @ ab / den))
        return min(np.hypot(*(p - (a + u * ab))), np.hypot(*(p - a)), np.hypot(*(p - b)))
    return max(to(s[0], t), to(s[1], t), to(t[0], s), to(t[1], s))


def _exact_segment(model, view, e):
    a, b = (tuple(F(x) for x in model.vertices[k].tolist()) for k in model.edges[e])
    t = interval(view, a, b)
    if t is None:
        return None
    return np.array([[float(c) for c in picture(view, point(a, b, s))] for s in t])


def test_the_colours_are_the_decades_of_the_errors_the_oracle_gives(qtbot):
    model = _scene()
    limit = 200
    w = _window(qtbot, model, limit=limit)
    w.controls.option_actions["error"].trigger()
    assert w.controller.choices.error
    assert w.overlay.settle(120)
    d = w.controller.drawing
    view = w.controller.state.view
    # the sample, as the issue says: every clipped edge up to the limit, the rest uniform
    clipped = np.unique(d.segment_edges[d.segment_clipped.any(axis=1)])
    sample = dc.sample_edges(len(model.edges), clipped, limit, seed=0)
    assert len(clipped) < limit and set(clipped) <= set(sample.tolist())
    want: dict[int, list] = {}
    worst, one_side, exact_only = 0.0, 0, []
    for e in sample.tolist():
        exact = _exact_segment(model, view, e)
        rows = np.flatnonzero(d.segment_edges == e)
        if exact is None or not len(rows):
            one_side += (exact is None) != (not len(rows))
            if len(rows):
                want.setdefault(-1, []).append(d.segments[rows[0]])
            elif exact is not None:
                exact_only.append(exact)
            continue
        err = _hausdorff(d.segments[rows[0]], exact)
        worst = max(worst, err)
        level = int(np.clip(np.floor(np.log10(max(err, 1e-16) / 1e-16) + 1e-9), 0, 16))
        want.setdefault(level, []).append(d.segments[rows[0]])
    got = w.overlay.layer.colours
    assert sorted(got) == sorted(want)
    for level, segs in want.items():
        a = np.array(sorted(map(tuple, np.reshape(segs, (-1, 4)))))
        b = np.array(sorted(map(tuple, got[level].reshape(-1, 4))))
        assert np.array_equal(a, b), level
    assert 10 <= max(want) <= 13           # float32: 1e-6 ... 1e-3 mm
    text = w.overlay.status_text()
    assert f"{limit} of {len(model.edges)} edges" in text
    assert errorcheck.format_mm(worst) in text
    assert w.overlay.layer.missing.shape == (0, 2, 2) or one_side
    # the dashed marks are the oracle's segments the picture leaves out, each once
    # (none on this scene; test_the_edges_float32_drops_… has some)
    missing = w.overlay.layer.missing
    assert len(missing) == len(exact_only)
    for s in exact_only:
        assert min(_hausdorff(m, s) for m in missing) < 1e-9


def _level(err):
    """The decade of an error (mm), as the legend reads it: level L from 1e-16·10^L."""
    return int(np.clip(np.floor(np.log10(max(err, 1e-16) / 1e-16) + 1e-9), 0, 16))


def _rows(points):
    """Dots (k, 2) as sorted rows, to compare sets of them."""
    return sorted(map(tuple, np.asarray(points, float).reshape(-1, 2).tolist()))


def test_the_dots_colours_are_the_decades_of_the_errors_the_oracle_gives(qtbot):
    # every vertex is checked (300, under the limit): a dot's error is its distance
    # from the exact picture of its vertex, here in Fractions; a dot of a vertex
    # outside the exact view volume is "only here" (−1), and an exact dot the picture
    # leaves out is a ring
    from tests.core.oracle import inside
    # and 40 vertices a hair from the window's right side, half inside, half outside
    # (by 1e-9 of x): float32 dots them all, the exact answer only the inner half
    rng = np.random.default_rng(4)
    z = rng.uniform(1, 3, 40)
    edge = np.stack([0.5 * z * np.repeat([1 - 1e-9, 1 + 1e-9], 20),
                     rng.uniform(-0.4, 0.4, 40) * z, z], axis=1)
    scene = _scene()
    model = dc.Model(np.vstack([scene.vertices, edge]), scene.edges)
    w = _window(qtbot, model)
    w.controller.set_option("error", True)
    assert w.overlay.settle(120)
    d = w.controller.drawing
    view = w.controller.state.view
    want: dict[int, list] = {}
    rings = []
    dotted = set(d.dot_vertices.tolist())
    for i, xyz in enumerate(model.vertices.tolist()):
        q = tuple(F(c) for c in xyz)
        rows = np.flatnonzero(d.dot_vertices == i)
        if not inside(view, q):
            if len(rows):
                want.setdefault(-1, []).append(d.dots[rows[0]])
            continue
        exact = np.array([float(c) for c in picture(view, q)])
        if i not in dotted:
            rings.append(exact)
            continue
        want.setdefault(_level(float(np.hypot(*(d.dots[rows[0]] - exact)))), []).append(
            d.dots[rows[0]])
    got = w.overlay.layer.dot_colours
    assert sorted(got) == sorted(want)
    for level, dots in want.items():
        assert _rows(got[level]) == _rows(dots), level
    assert 8 <= max(k for k in want if k >= 0) <= 13          # float32: 1e-8 ... 1e-3 mm
    assert sum(len(v) for v in want.values()) == len(d.dots)  # every dot has its colour
    np.testing.assert_allclose(np.reshape(_rows(w.overlay.layer.missing_dots), (-1, 2)),
                               np.reshape(_rows(rings), (-1, 2)), rtol=0, atol=1e-9)
    assert len(want[-1]) >= 20                                # the outer half at least


def test_float64_is_blue_and_the_tooltip_says_how_far(qtbot):
    w = _window(qtbot, dc.cube(), precision="float64")
    w.controller.set_option("error", True)
    assert w.overlay.settle(60)
    assert set(w.overlay.layer.colours) <= {0, 1, 2, 3}         # 1e-16 ... 1e-13 mm
    d = w.controller.drawing
    mid = d.segments[3].mean(axis=0)
    tip = w.paper.item_tooltip_at(QPointF(*mid))
    assert tip.startswith("edge 3") and tip.splitlines()[-1].endswith("mm from exact")
    dot = w.paper.item_tooltip_at(QPointF(*d.dots[0]))
    assert dot.splitlines()[-1].endswith("mm from exact")
    # off: nothing is painted over the picture, the tooltips are the picture's own
    w.controls.option_actions["error"].trigger()
    assert w.overlay.layer.colours == {} and not w.overlay.status_text()
    assert "exact" not in w.paper.item_tooltip_at(QPointF(*mid))


def test_it_follows_rotate_clicks_keeping_the_old_colours_until_the_new_answer(qtbot):
    w = _window(qtbot, _scene(200, seed=8), precision="float32")
    w.controller.set_option("error", True)
    assert w.overlay.settle(60)
    first = w.overlay._checked
    assert first.reference.picture.drawing is w.controller.picture.drawing
    w.rotate_step(+1)
    # at once: the new picture, coloured with the old answer (by edge); no exact-only
    # marks of the old pose
    assert w.overlay._checked is first and w.overlay.layer.colours
    assert w.overlay.settle(60)
    assert w.overlay._checked.reference.picture.drawing is w.controller.picture.drawing


def test_the_exact_answer_is_on_a_thread_and_cancel_keeps_the_picture(qtbot):
    w = _window(qtbot, _scene(3000, seed=2), precision="float32")
    w.overlay.limit = 3000                         # a few seconds of Fractions
    w.controller.set_option("error", True)
    assert w.overlay.background.running           # the window is free meanwhile
    assert w.rotate_step(+1)                       # a click is drawn at once
    w.overlay.background.cancel()
    assert not w.overlay.background.running
    assert w.overlay.layer.colours == {}           # nothing known yet: nothing painted
    assert "Stopped" in w.statusBar().currentMessage()


def test_after_cancel_the_field_says_its_numbers_are_the_previous_pictures(qtbot):
    # a rotate click, then Cancel: the field kept the previous pose's numbers as if
    # they were this one's, and the message ("Stopped: the colours on the paper are an
    # earlier picture's (the next change asks again)") was cut to "Stopped: the
    # colours on the p…" in a 1024 px wide window
    from PySide6.QtWidgets import QLabel
    w = _window(qtbot, _scene(3000, seed=2), precision="float32", limit=200)
    w.resize(1024, 768)
    w.show()
    qtbot.waitExposed(w)
    w.controller.set_option("error", True)
    assert w.overlay.settle(60)
    checked = w.overlay.status_text()
    assert checked.splitlines()[1] == "200 of 2,999 edges and 374 vertices checked"
    w.overlay.limit = 3000                         # a few seconds of Fractions
    assert w.rotate_step(+1)
    assert w.overlay.background.running
    assert w.overlay.status_text().splitlines() == [checked.splitlines()[0],
                                                    "of the previous picture: checking this one"]
    w.overlay.background.cancel()
    qtbot.wait(50)
    assert w.overlay.layer.colours                 # the old colours, on the new pose
    assert w.overlay.status_text().splitlines() == [checked.splitlines()[0],
                                                    "of the previous picture: stopped"]
    assert w.overlay.label.toolTip().startswith("For the previous picture, not the one on "
                                                "screen (its own was stopped")
    message = w.statusBar().message
    assert message.message() == "Stopped: colours not updated"
    assert QLabel.text(message) == message.message(), "elided"
    # the next change asks again, and the field is this picture's once it is done
    w.overlay.limit = 200
    assert w.rotate_step(+1)
    assert w.overlay.settle(60)
    assert w.overlay.status_text().splitlines()[1].endswith(" checked")


def test_the_row_is_saved_and_has_its_flag_and_key():
    from app.components import options as opts
    row = opts.BY_KEY["error"]
    assert (row.flag, row.shortcut, row.renders, row.section, row.pref_key) == \
        ("--error-against-exact", "E", False, "view", "error_against_exact")


def test_with_hidden_lines_the_pieces_get_their_edges_colours(qtbot):
    m = dc.cube()
    w = _window(qtbot, dc.Model(m.vertices + [0.2, 0.1, 1.8], m.edges, m.faces),
                precision="float32")
    w.controller.set_option("hidden_lines", "removed")
    w.controller.set_option("error", True)
    assert w.overlay.settle(60)
    got = w.overlay.layer.colours
    assert sum(len(v) for v in got.values()) == len(w.controller.drawing.segments)
    assert w.overlay.layer.missing.shape == (0, 2, 2)


@pytest.mark.parametrize("look", ["book", "light"])
def test_the_overlay_paints_in_either_look(qtbot, look, tmp_path):
    w = _window(qtbot, _scene(100), precision="float32")
    w.controller.set_option("style", look)
    w.controller.set_option("error", True)
    assert w.overlay.settle(60)
    from app.snapshot import snapshot
    snapshot(w, str(tmp_path / "s.png"))
    from PySide6.QtGui import QImage
    img = QImage(str(tmp_path / "s.png"))
    assert not img.isNull()


def test_the_overlay_holds_no_halo_plan_of_its_own(qtbot):
    # a haloed click at 1e6 edges must hold one plan (tests/app/test_halo_memory.py):
    # what the overlay keeps of a picture has none, on or off
    import gc
    import weakref
    w = _window(qtbot, dc.cube(), precision="float64")
    w.controller.set_option("halo", True)
    w.controller.set_option("error", True)
    assert w.overlay.settle(60)
    old = weakref.ref(w.controller.picture.halo)
    w.controller.set_option("halo", False)
    gc.collect()
    assert old() is None
    assert w.overlay._checked.reference.picture.halo is None


def test_the_svg_legend_draws_its_exact_only_key_dashed(qtbot, tmp_path):
    # Qt writes a real pen's dash pattern as lengths already (pattern x width): the
    # export must not scale it again, or the key's dashes shrink to 0.36 of themselves
    import re

    from app.export import export_picture
    w = _window(qtbot, _scene(100), precision="float32")
    w.controller.set_option("error", True)
    assert w.overlay.settle(60)
    out = tmp_path / "e.svg"
    export_picture(w.paper, str(out))
    groups = re.findall(r'<g\b[^>]*stroke-dasharray="([^"]+)"[^>]*stroke-width="([^"]+)"',
                        out.read_text(encoding="utf-8"))
    assert groups, "the legend's dashed key"
    for dashes, width in groups:
        numbers = [float(x) / float(width) for x in re.split(r"[ ,]+", dashes.strip())]
        assert numbers == pytest.approx([1.5, 1.0], rel=1e-5)


def _lab(rgb):
    """CIELAB of sRGB colours (…, 3) 0..255 (D65): distances in it are what an eye sees
    apart (ΔE 2.3 is just noticeable; two decades side by side are some 6 apart)."""
    c = np.asarray(rgb, float) / 255
    c = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    xyz = c @ np.array([[0.4124, 0.3576, 0.1805], [0.2126, 0.7152, 0.0722],
                        [0.0193, 0.1192, 0.9505]]).T / [0.95047, 1.0, 1.08883]
    f = np.where(xyz > (6 / 29) ** 3, np.cbrt(xyz), xyz / (3 * (6 / 29) ** 2) + 4 / 29)
    return np.stack([116 * f[..., 1] - 16, 500 * (f[..., 0] - f[..., 1]),
                     200 * (f[..., 1] - f[..., 2])], axis=-1)


def test_no_legend_key_looks_like_a_decade_and_unchecked_renderer_lines_are_its_grey(qtbot):
    # the compared renderer's unchecked key was orange (235, 120, 0), 5 ΔE from the
    # 1e-2 mm decade's (242, 133, 24): an unchecked segment read as "1e-2 mm off"
    from PySide6.QtWidgets import QGraphicsScene

    from app import overlaylayer as ol
    scene = QGraphicsScene()
    layer = ol.OverlayLayer(scene)
    d = dc.render(dc.cube(), dc.View())
    layer.show(d, "book", None, d, None, fresh=True)      # a renderer, nothing checked
    keys = layer.legend_keys()
    assert [label for *_, label in keys] == ["yours only", "exact only", "yours, | not checked",
                                             "reference"]
    alone = ol.OverlayLayer(scene)                        # the picture alone, no renderer
    alone.show(d, "book", None, None, None, fresh=True)
    assert [label for *_, label in alone.legend_keys()] == ["only here", "exact only"]
    decades = _lab([c.getRgb()[:3] for c in ol.COLOURS])
    for colour, _w, _dashed, label in keys + alone.legend_keys():
        far = np.linalg.norm(decades - _lab(colour.getRgb()[:3]), axis=1)
        assert far.min() > 25, (label, colour.getRgb(), int(far.argmin()), far.min())
    # the two greys apart from each other and from magenta
    greys = _lab([ol.UNCHECKED.getRgb()[:3], ol.REFERENCE.getRgb()[:3], ol.MAGENTA.getRgb()[:3]])
    assert min(np.linalg.norm(greys[i] - greys[j]) for i, j in ((0, 1), (0, 2), (1, 2))) > 25
    # what the keys say is what is painted: every unchecked segment of the renderer,
    # and the reference beneath, each in its key's colour
    assert list(layer.their_colours) == [-2] and len(layer.their_colours[-2]) == len(d.segments)
    assert keys[2][0] == ol.UNCHECKED and keys[3][0] == ol.REFERENCE
    assert list(layer.colours) == [ol.REFERENCE_LEVEL]


#: Three long edges crossing the near plane into a 0.1-wide window (from bench/scenes.py's
#: near_aperture_scene(3000, seed=9): its edges 2598, 2507, 1309), which float32 drops
#: and the exact answer draws, 0.15-0.55 mm of each.
NEAR_APERTURE = np.array([
    [5.187930084490951, -4.710855865698045, -1.5660927375203448],
    [-4.58589676113482, 4.165716680370115, 1.3867804454254882],
    [4.4822205853686095, -1.8494594311440362, -8.419947144749836],
    [-5.127128018381988, 2.116430659247772, 9.637391657289848],
    [-2.0160517559085456, 3.7712795188436643, -2.2411913488429316],
    [2.9787042552018876, -5.567553418498623, 3.3110817059734003]])
NEAR_VIEW = dc.View(xmin=0.95, xmax=1.05, ymin=-0.05, ymax=0.05, near=1e-3)


def _magenta(img):
    """(h, w) bool: the pixels of a QImage that are the overlay's MAGENTA (200, 0, 200),
    give or take antialiasing."""
    from PySide6.QtGui import QImage
    a = img.convertToFormat(QImage.Format.Format_RGB32)
    px = np.frombuffer(a.constBits(), np.uint8).reshape(a.height(), a.bytesPerLine() // 4, 4)
    b, g, r = (px[:, :a.width(), k].astype(int) for k in range(3))
    return (np.abs(r - 200) < 50) & (g < 70) & (np.abs(b - 200) < 50)


def render_mm(w, lo, hi, px_per_mm):
    """The paper's scene from lo to hi (mm, (2,) each) as a QImage, px_per_mm pixels a
    millimetre; row r is y = lo[1] + r / px_per_mm (the scene's own axes)."""
    from PySide6.QtCore import QRectF
    from PySide6.QtGui import QColor, QImage, QPainter
    size = np.ceil((np.asarray(hi) - lo) * px_per_mm).astype(int)
    img = QImage(int(size[0]), int(size[1]), QImage.Format.Format_ARGB32)
    img.fill(QColor("white"))
    p = QPainter(img)
    w.paper.scene().render(p, QRectF(0, 0, float(size[0]), float(size[1])),
                           QRectF(lo[0], lo[1], size[0] / px_per_mm, size[1] / px_per_mm))
    p.end()
    return img


def test_the_edges_float32_drops_near_the_eye_are_painted_exact_only(qtbot):
    # the picture leaves out what the exact answer draws: the auditor found this
    # asserted only as "missing is empty or one side draws something"
    model = dc.Model(NEAR_APERTURE, np.arange(6).reshape(3, 2))
    w = _window(qtbot, model, precision="float32")
    assert w.controller.set_view(NEAR_VIEW)
    d = w.controller.drawing
    exact = [_exact_segment(model, NEAR_VIEW, e) for e in range(3)]
    assert all(s is not None for s in exact) and not len(d.segments)    # dropped, all
    w.controller.set_option("error", True)
    assert w.overlay.settle(60)
    missing = w.overlay.layer.missing
    assert len(missing) == 3
    for s in exact:                         # each exact segment is one of the marks
        assert min(_hausdorff(m, s) for m in missing) < 1e-9
    assert "3 by one side only" in w.overlay.status_text()
    # painted: magenta along the longest (0.55 mm at the window's right side)
    s = max(exact, key=lambda s: np.hypot(*(s[1] - s[0])))
    lo, hi = s.min(axis=0) - 0.3, s.max(axis=0) + 0.3
    k = 200.0
    on = _magenta(render_mm(w, lo, hi, k))
    t = np.linspace(0.25, 0.75, 21)
    along = s[0] + t[:, None] * (s[1] - s[0])
    r, c = ((along[:, 1] - lo[1]) * k).astype(int), ((along[:, 0] - lo[0]) * k).astype(int)
    assert on[r, c].all()
    w.controller.set_option("error", False)
    assert not _magenta(render_mm(w, lo, hi, k)).any()      # the overlay's, not the picture's


def _two_models(n_a, n_b, seed=1):
    """Model A: n_a edges well inside the view, none clipped; model B: n_b edges each
    crossing the window's right side (every one clipped)."""
    rng = np.random.default_rng(seed)
    va = rng.uniform(-0.3, 0.3, (n_a, 3)) + [0, 0, 5]
    ea = np.stack([np.arange(n_a), (np.arange(n_a) + 1 + rng.integers(0, n_a - 1, n_a)) % n_a], 1)
    z = rng.uniform(2, 4, (n_b, 1))
    inner = np.hstack([rng.uniform(-0.2, 0.2, (n_b, 2)) * z, z])
    outer = np.hstack([rng.uniform(0.7, 0.9, (n_b, 1)) * z, rng.uniform(-0.2, 0.2, (n_b, 1)) * z, z])
    eb = np.stack([np.arange(n_b), n_b + np.arange(n_b)], 1)
    return dc.Model(va, ea), dc.Model(np.vstack([inner, outer]), eb)


@pytest.mark.parametrize("n_b, limit", [(120, 200), (300, 200)])
def test_with_two_models_every_clipped_edge_comes_first_then_the_rest_uniformly(n_b, limit):
    # the limit was split by the models' sizes: B's 500 clipped edges of 500 got 48
    # checked while 1,951 of A's unclipped were
    a, b = _two_models(1000, n_b)
    c = Controller(a, keep_file_coordinates=True)
    assert c.add_model(b)
    p = c.picture
    d = p.drawing
    cut = d.segment_clipped.any(axis=1)
    assert not cut[d.segment_sources == 0].any()
    assert set(d.segment_edges[cut & (d.segment_sources == 1)].tolist()) == set(range(n_b))
    ref = errorcheck.reference(p, limit)
    got = [sorted(ref.checked_edges[ref.checked_edges[:, 0] == k, 1].tolist()) for k in (0, 1)]
    # all of A's and B's edges one after the other: B's clipped ones first, the rest
    # drawn uniformly from both (here: from A, B has no unclipped edge)
    want = dc.sample_edges(1000 + n_b, 1000 + np.arange(n_b), limit, seed=0)
    assert got == [want[want < 1000].tolist(), (want[want >= 1000] - 1000).tolist()]
    assert len(got[1]) == min(n_b, limit) and len(got[0]) == limit - len(got[1])
    assert ref.candidates == 1000 + n_b and ref.sampled


def test_the_rest_of_the_sample_is_shared_uniformly_over_the_models():
    # no clipped edge: each edge of either model equally likely, so the models' shares
    # follow their sizes (1:3) as a uniform draw does, not a fixed split
    a, _ = _two_models(1000, 2, seed=2)
    c3, _ = _two_models(3000, 2, seed=3)
    c = Controller(a, keep_file_coordinates=True)
    assert c.add_model(c3)
    ref = errorcheck.reference(c.picture, 400)
    k = ref.checked_edges[:, 0]
    want = dc.sample_edges(4000, np.zeros(0, np.int64), 400, seed=0)
    assert (k == 0).sum() == (want < 1000).sum() and (k == 1).sum() == (want >= 1000).sum()
    assert 60 <= (k == 0).sum() <= 140


def test_while_comparing_only_the_renderers_lines_carry_error_colours(qtbot):
    # with Error against exact and Compare both on, the renderer's thin lines over the
    # picture's colours blended into other decades' (red over green looked orange):
    # the reference is drawn grey beneath them, its errors still in the status bar
    import pathlib

    from app import overlaylayer as ol
    w = _window(qtbot, _scene(200, seed=8), precision="float32")
    w.controller.set_option("error", True)
    assert w.overlay.settle(60)
    coloured = w.overlay.layer.colours
    assert coloured and all(k >= -1 for k in coloured)
    examples = pathlib.Path(__file__).resolve().parents[2] / "examples"
    assert w.overlay.compare_with(f"{examples / 'clip_then_divide.py'}:render")
    assert w.overlay.settle(60)
    d = w.controller.drawing
    grey = w.overlay.layer.colours
    assert list(grey) == [ol.REFERENCE_LEVEL] and len(grey[ol.REFERENCE_LEVEL]) == len(d.segments)
    assert w.overlay.layer.dot_colours == {} and not len(w.overlay.layer.missing)
    assert w.overlay.layer.their_colours                  # the renderer's, by decade
    assert "float32 vs exact: worst" in w.overlay.status_text()
    w.overlay.stop_comparing()
    assert sorted(w.overlay.layer.colours) == sorted(coloured)
