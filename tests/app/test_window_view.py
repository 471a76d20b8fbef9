"""The View menu, the Window and planes dialog, tooltips, the status bar, exports and
the last-resort exception hook."""

import re
import sys

import pytest
from PySide6.QtCore import QPointF
from PySide6.QtGui import QImage

import durer_core as dc
from app import export as export_mod
from app.dialogs import ViewDialog
from app.graphpaper import sane_dpi

from .conftest import max_diff


@pytest.mark.slow
def test_title_and_status_bar_describe_the_cube(window):
    assert window.windowTitle() == "cube (built in) — Dürer"
    assert window.status.counts.text() == ("8 vertices · 12 edges → "
                                           "8 dots · 12 segments · 0 clipped")
    assert window.status.rotation.text() == "rotation: none"
    assert window.status.placement.text() == "not moved"
    # both costs: the core's render and the canvas update
    assert re.fullmatch(r"float64: render \d+\.\d ms · draw \d+\.\d ms", window.status.timing.text())
    window.paper.cursor_moved.emit(12.345, -6.7)
    assert window.status.cursor.text() == "x   12.35  y   -6.70 mm"


@pytest.mark.slow
def test_tooltips_name_every_dot_and_segment(window):
    d, model = window.current_drawing(), window.controller.shown
    for i, (x, y) in zip(d.dot_vertices, d.dots, strict=True):
        tip = window.paper.item_tooltip_at(QPointF(x, y))
        assert tip is not None and tip.startswith(f"vertex {i} ")
        assert f"({x:.2f}, {y:.2f}) mm" in tip
        assert "(" + ", ".join(f"{c:g}" for c in model.vertices[i]) + ")" in tip
    for j, seg in zip(d.segment_edges, d.segments, strict=True):
        mid = seg.mean(axis=0)
        tip = window.paper.item_tooltip_at(QPointF(*mid))
        a, b = model.edges[j]
        assert tip is not None and tip.startswith(f"edge {j}: {a}–{b}")


@pytest.mark.slow
def test_tooltips_follow_a_rotation(window):
    window.rotate_step(+1)
    d = window.current_drawing()
    x, y = d.dots[0]
    tip = window.paper.item_tooltip_at(QPointF(x, y))
    assert f"({x:.2f}, {y:.2f}) mm" in tip
    assert "(30.00, 30.00)" not in tip          # where vertex 0 was before


@pytest.mark.slow
def test_show_dots_and_segments_toggles(window):
    d = window.current_drawing()
    dot = QPointF(*d.dots[0])
    mid = QPointF(*d.segments[0].mean(axis=0))
    window.controls.dots_action.trigger()                        # off
    assert not window.controls.dots_action.isChecked()
    tip = window.paper.item_tooltip_at(dot)
    assert tip is None or not tip.startswith("vertex")
    window.controls.segments_action.trigger()                    # off
    assert window.paper.item_tooltip_at(mid) is None
    window.controls.dots_action.trigger()
    window.controls.segments_action.trigger()
    assert window.paper.item_tooltip_at(dot).startswith("vertex")
    assert window.paper.item_tooltip_at(mid).startswith("edge")


@pytest.mark.slow
def test_fit_and_true_scale(window):
    window.paper.zoom_by(3.0)
    window.controls.fit_action.trigger()
    r, vp = window.paper.picture_rect(), window.paper.viewport().rect()
    assert window.paper.px_per_mm() == pytest.approx(
        min(vp.width() / r.width(), vp.height() / r.height()))
    window.controls.true_scale_action.trigger()
    s = window.paper.screen()
    assert window.paper.px_per_mm() == pytest.approx(
        sane_dpi(s.physicalDotsPerInch(), s.devicePixelRatio()) / 25.4)


# -- Window and planes ---------------------------------------------------------------
def fill(dialog, **values):
    for k, v in values.items():
        dialog.edits[k].setText(v)


def test_view_dialog_shows_the_core_error_and_stays_open(qtbot):
    dialog = ViewDialog(dc.View())
    qtbot.addWidget(dialog)
    dialog.show()
    assert dialog.edits["xmin"].text() == "-0.5" and dialog.edits["far"].text() == ""
    fill(dialog, xmax="0.7")
    dialog.accept()
    assert dialog.isVisible() and "square" in dialog.error_label.text()
    fill(dialog, xmax="0.5", near="abc")
    dialog.accept()
    assert dialog.isVisible() and "near must be a number" in dialog.error_label.text()
    fill(dialog, near="2", far="1")
    dialog.accept()
    assert dialog.isVisible() and "far" in dialog.error_label.text()
    fill(dialog, near="0.01", far="3", scale="150")
    dialog.accept()
    assert not dialog.isVisible() and dialog.error_label.text() == ""
    assert dialog.result_view() == dc.View(near=0.01, far=3.0, scale=150.0)


@pytest.mark.slow
def test_view_dialog_changes_the_window(qtbot, window, monkeypatch):
    def edit(dialog):
        fill(dialog, xmin="-0.25", xmax="0.25", ymin="-0.25", ymax="0.25", far="3",
             scale="120")
        dialog.accept()
        return dialog.result() == 1
    monkeypatch.setattr("app.dialogs.run", edit)
    window.controls.view_action.trigger()
    view = dc.View(-0.25, 0.25, -0.25, 0.25, far=3.0, scale=120.0)
    assert window.controller.state.view == view
    expected = dc.render(dc.cube(), view)
    assert max_diff(window.current_drawing(), expected) == 0.0
    assert expected.n_clipped > 0
    assert f"· {expected.n_clipped:,} clipped" in window.status.counts.text()
    assert window.paper.picture_rect().width() == pytest.approx(120 * 1.28)   # 14 % margins


def test_a_cancelled_view_dialog_changes_nothing(window, monkeypatch):
    before = window.current_drawing()
    monkeypatch.setattr("app.dialogs.run", lambda dialog: False)
    window.controls.view_action.trigger()
    assert window.controller.state.view == dc.View() and window.current_drawing() is before


# -- export -----------------------------------------------------------------------------
@pytest.mark.slow
def test_export_png_svg_pdf(window, tmp_path):
    r = window.paper.picture_rect()
    png = tmp_path / "p.png"
    assert window.export(str(png))
    img = QImage(str(png))
    assert (img.width(), img.height()) == (round(r.width() * export_mod.PX_PER_MM),
                                           round(r.height() * export_mod.PX_PER_MM))
    svg, pdf = tmp_path / "p.svg", tmp_path / "p.pdf"
    assert window.export(str(svg)) and window.export(str(pdf))
    text = svg.read_text(encoding="utf-8")
    assert "<svg" in text and f'width="{r.width():g}mm"' in text.replace(".0mm", "mm")
    assert pdf.read_bytes().startswith(b"%PDF") and pdf.stat().st_size > 1000
    assert "Exported" in window.statusBar().currentMessage()


@pytest.mark.slow
def test_export_dialog_adds_the_chosen_suffix(window, tmp_path, monkeypatch):
    seen = {}

    def ask(parent, title, start, filters):
        seen.update(title=title, start=start, filters=filters)
        return str(tmp_path / "picture"), "SVG drawing (*.svg)"
    monkeypatch.setattr("app.dialogs.QFileDialog.getSaveFileName", ask)
    window.controls.export_action.trigger()
    assert (tmp_path / "picture.svg").stat().st_size > 1000
    assert "*.png" in seen["filters"] and "*.pdf" in seen["filters"]
    assert seen["start"].endswith("cube.png")


@pytest.mark.slow
def test_export_errors_go_to_a_message_box(window, tmp_path, monkeypatch):
    shown = []
    monkeypatch.setattr("app.wrapping.show_error",
                        lambda parent, title, text: shown.append(text))
    assert not window.export(str(tmp_path / "p.gif"))
    assert not window.export(str(tmp_path / "missing" / "p.png"))
    assert len(shown) == 2 and ".png" in shown[0] and "missing" in shown[1]
    assert not (tmp_path / "p.gif").exists()


# -- last resort --------------------------------------------------------------------------
def test_excepthook_prints_one_line_not_a_traceback(capsys, monkeypatch):
    from app.window import install_excepthook
    monkeypatch.setattr(sys, "excepthook", sys.excepthook)
    monkeypatch.delenv("DURER_DEBUG", raising=False)
    install_excepthook()
    try:
        raise RuntimeError("boom")
    except RuntimeError:
        sys.excepthook(*sys.exc_info())
    err = capsys.readouterr().err
    assert err == "durer: unexpected error: RuntimeError: boom\n"


def _raise_and_hook(hook):
    try:
        raise RuntimeError("boom")
    except RuntimeError:
        hook(*sys.exc_info())


def test_excepthook_on_a_screen_shows_one_message_box(capsys, monkeypatch, boxes):
    from PySide6.QtWidgets import QApplication

    from app.window import last_resort_hook
    monkeypatch.delenv("DURER_DEBUG", raising=False)
    monkeypatch.setattr(QApplication, "platformName", lambda: "xcb")   # a real screen
    _raise_and_hook(last_resort_hook)
    assert len(boxes) == 1
    title, text = boxes[0]
    assert title == "Unexpected error" and "RuntimeError: boom" in text
    assert "Traceback" not in text
    assert capsys.readouterr().err == "durer: unexpected error: RuntimeError: boom\n"


def test_excepthook_offscreen_shows_no_box(capsys, monkeypatch, boxes):
    from app.window import last_resort_hook
    monkeypatch.delenv("DURER_DEBUG", raising=False)
    _raise_and_hook(last_resort_hook)
    assert boxes == []
    assert capsys.readouterr().err == "durer: unexpected error: RuntimeError: boom\n"


def test_excepthook_with_durer_debug_adds_the_traceback(capsys, monkeypatch, boxes):
    from app.window import last_resort_hook
    monkeypatch.setenv("DURER_DEBUG", "1")
    _raise_and_hook(last_resort_hook)
    err = capsys.readouterr().err
    assert err.startswith("durer: unexpected error: RuntimeError: boom\n")
    assert "Traceback" in err
