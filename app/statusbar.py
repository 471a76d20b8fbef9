"""The status bar's permanent fields: what was drawn, how it is turned and placed, how
long it took, and where the mouse is (in picture millimetres)."""

from __future__ import annotations

import numpy as np
from PySide6.QtWidgets import QLabel, QStatusBar

import durer_core as dc


def _label(tip: str) -> QLabel:
    lab = QLabel()
    lab.setToolTip(tip)
    return lab


def format_offset(offset) -> str:
    return "(" + ", ".join(f"{v:+.3g}" for v in np.asarray(offset, float)) + ")"


class StatusFields:
    """Owns the labels; the window calls update_* after each change."""

    def __init__(self, bar: QStatusBar):
        self.counts = _label("Vertices and edges in the model; dots and segments drawn "
                             "(a segment is clipped when the view volume cut an end)")
        self.rotation = _label("The accumulated rotation, per plane, since the model was "
                               "loaded (View ▸ Reset rotation returns to the loaded pose)")
        self.placement = _label("")
        self.timing = _label("How long the last render took: the core's projection and "
                             "clipping, then updating the canvas")
        self.cursor = _label("The mouse position in picture millimetres (y up)")
        self.cursor.setMinimumWidth(150)
        # The counts are a "normal" widget: a temporary message (Opened..., moved by...)
        # takes their place for a few seconds instead of being squeezed to nothing.
        self.counts.setStyleSheet("QLabel { padding: 0 8px; }")
        bar.addWidget(self.counts, 1)
        for w in (self.rotation, self.placement, self.timing, self.cursor):
            # a thin rule between fields: the default style draws none
            w.setStyleSheet("QLabel { padding: 0 8px; border-left: 1px solid palette(mid); }")
            bar.addPermanentWidget(w)
        self.update_cursor(None, None)

    def update_drawing(self, model: dc.Model, d: dc.Drawing) -> None:
        self.counts.setText(
            f"{len(model.vertices)} vertices · {len(model.edges)} edges   "
            f"{len(d.dots)} dots · {len(d.segments)} segments / {d.n_clipped} clipped")

    def update_rotation(self, rotation: dc.Rotation) -> None:
        self.rotation.setText(f"rotation: {rotation.describe()}")

    def update_placement(self, placed_by: str, offset) -> None:
        if not placed_by:
            self.placement.setText("not moved")
            self.placement.setToolTip("The model is drawn where its file (or the book) puts it")
            return
        how = "auto-placed" if placed_by == "auto" else "framed"
        self.placement.setText(f"{how}: moved {format_offset(offset)}")
        self.placement.setToolTip(
            "The model was translated (never rotated or scaled; the file is untouched) "
            "so that it sits in front of the eye, filling about 80 % of the window.\n"
            "View ▸ Keep file coordinates turns the automatic move off.")

    def update_timing(self, render_s: float, draw_s: float) -> None:
        self.timing.setText(f"render {render_s * 1e3:.1f} ms")
        self.timing.setToolTip(f"core render {render_s * 1e3:.2f} ms, "
                               f"canvas update {draw_s * 1e3:.2f} ms")

    def update_cursor(self, x: float | None, y: float | None) -> None:
        if x is None:
            self.cursor.setText("x —  y — mm")
        else:
            self.cursor.setText(f"x {x:7.2f}  y {y:7.2f} mm")
