"""Messages for people wrap at spaces only, and long paths lose their middle."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QLabel

import durer_core as dc
from app.dialogs import ViewDialog

from .conftest import make_window as make

# -- messages wrap at spaces only --------------------------------------------------------
LONG = ("Cannot open /home/user/models/book-sample-as-printed.durer: line 4: edge "
        "1–3 or / -1–-3 must name two vertices")


def _line_texts(text, font, width):
    """The lines of `text` laid out as a word-wrapped label of `width` px lays it out."""
    from PySide6.QtGui import QTextLayout, QTextOption
    layout = QTextLayout(text, font)
    layout.setTextOption(QTextOption(Qt.AlignmentFlag.AlignLeft))
    opt = layout.textOption()
    opt.setWrapMode(QTextOption.WrapMode.WordWrap)
    layout.setTextOption(opt)
    layout.beginLayout()
    lines = []
    while (line := layout.createLine()).isValid():
        line.setLineWidth(width)
        lines.append(text[line.textStart():line.textStart() + line.textLength()])
    layout.endLayout()
    return lines


def _breaks_at_spaces_only(lines):
    return all(a.endswith(" ") or not b for a, b in zip(lines, lines[1:], strict=False))


def test_a_refusal_box_breaks_its_text_at_spaces_only(qtbot):
    from PySide6.QtGui import QFontMetricsF

    from app import wrapping
    box = wrapping.message_box(None, "Cannot open model", LONG)
    qtbot.addWidget(box)
    label = next(lb for lb in box.findChildren(QLabel) if wrapping.plain(lb.text()) == LONG)
    fm = QFontMetricsF(label.font())
    widest = max(fm.horizontalAdvance(w) for w in LONG.split(" "))
    # the plain text would break inside the path and the ranges at these widths ...
    plain_lines = [_line_texts(LONG, label.font(), widest + extra) for extra in (5, 40, 90)]
    assert not all(_breaks_at_spaces_only(ls) for ls in plain_lines)
    # ... the box's text breaks only at spaces, and reads as the message
    for extra in (5, 40, 90):
        lines = _line_texts(label.text(), label.font(), widest + extra)
        assert len(lines) > 1 and _breaks_at_spaces_only(lines), lines
        assert wrapping.plain("".join(lines)) == LONG
    assert box.detailedText() == ""        # nothing was elided


def test_a_path_too_long_for_a_box_loses_its_middle_and_details_give_it_whole(qtbot):
    from app import wrapping
    path = "/home/user/" + "very-long-folder-name/" * 8 + "book-sample-as-printed.durer"
    box = wrapping.message_box(None, "Cannot open model", f"{path}: No such file or directory")
    qtbot.addWidget(box)
    shown = wrapping.plain(box.text())
    assert shown.startswith("/home/user/") and "…" in shown
    assert shown.endswith("printed.durer: No such file or directory")
    assert box.detailedText() == f"{path}: No such file or directory"


@pytest.mark.slow
def test_the_status_bar_elides_a_path_in_the_middle(qtbot):
    from PySide6.QtGui import QFontMetricsF

    from app import wrapping
    w = make(qtbot)
    fm = QFontMetricsF(w.statusBar().font())
    path = "/home/user/" + "folder/" * 30 + "cube-rotated.png"
    text = wrapping.elide_line(f"Exported {path}", fm, 300)
    assert text.startswith("Exported /home/") and text.endswith("cube-rotated.png")
    assert fm.horizontalAdvance(text) <= 300
    w.statusBar().showMessage(f"Exported {path}", 5000)
    assert w.statusBar().toolTip() == f"Exported {path}"    # the whole of it


def test_the_view_dialogs_message_breaks_at_spaces_only(qtbot):
    from app import wrapping
    d = ViewDialog(dc.View())
    qtbot.addWidget(d)
    d.edits["near"].setText("1-3")
    d.accept()
    text = d.error_label.text()
    assert wrapping.plain(text) == "near must be a number, got '1-3'"
    assert text != wrapping.plain(text)              # "'1-3'" is kept in one piece
