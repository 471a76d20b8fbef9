"""Colours, sizes and pens shared by the canvas and the exports (one place to tune the look).

Sizes named *_MM are in scene millimetres (they scale with zoom, like ink on paper);
sizes named *_PX are in screen pixels (they stay the same under zoom).
"""

from PySide6.QtCore import Qt
from PySide6.QtGui import QBrush, QColor, QPainter, QPen
from PySide6.QtWidgets import QAbstractButton, QFrame, QGraphicsView, QToolTip

# The book's Dot and Segment (Listing 3.6 / Figure 3.8), named by their WPF colours.
DOT_RADIUS_MM = 1.5
DOT_FILL = QColor("plum")
DOT_OUTLINE = QColor("darkmagenta")
DOT_OUTLINE_PX = 1.3
SEGMENT_COLOR = QColor("darkseagreen")
SEGMENT_WIDTH_MM = 0.6
# The light look of big pictures (app/layers.py): 1 px lines need a darker green.
SEGMENT_LIGHT = QColor("seagreen")
# ... and its dots, see-through so that dense dots do not bury the lines
DOT_LIGHT = QColor(139, 0, 139, 150)

# Stacking: the paper is the background; segments above it, dots above segments
# (Exercise 3.2: the book's dots were hidden behind the edges).
SEGMENT_Z = 1.0
DOT_Z = 2.0
# The graph-paper method's squares lie on the paper, under everything drawn.
SQUARES_Z = 0.5
SQUARES_INK = QColor(38, 38, 46)

# Graph paper.
PAPER = QColor(252, 251, 245)
# 1 mm lines strong enough to be seen on the paper at ~30 px per mm (45 was not)
GRID_1MM = QColor(120, 165, 205, 80)
GRID_5MM = QColor(105, 148, 195, 100)
GRID_10MM = QColor(90, 130, 180, 170)
AXIS = QColor(55, 62, 80)
LABEL = QColor(70, 90, 120)
SQUARE = QColor(160, 70, 60)


def dot_pen() -> QPen:
    # A hairline outline (cosmetic): it stays crisp at any zoom, and Qt strokes it
    # about four times faster than an outline in mm, which matters with 1e4 dots.
    pen = QPen(DOT_OUTLINE, DOT_OUTLINE_PX)
    pen.setCosmetic(True)
    return pen


def dot_brush() -> QBrush:
    return QBrush(DOT_FILL)


#: The picture scale the book draws (Figure 3.8): its 1 mm graph paper, 1.5 mm dots
#: and 0.6 mm segments are sized for a 100 mm picture.
BOOK_SCALE = 100.0


def ink_scale(scale: float) -> float:
    """How much the ink (dots, segments, the margin, axis overshoot) grows for a
    picture of side `scale` mm: 1 up to the book's 100 mm, scale / 100 beyond, so a
    1000 mm picture looks like the book's 100 mm one, ten times larger."""
    scale = float(scale)
    return max(1.0, scale / BOOK_SCALE) if scale == scale else 1.0


def segment_pen(ink: float = 1.0) -> QPen:
    # 0.6 mm of ink, not a hairline: it scales with zoom like the dots do.
    pen = QPen(SEGMENT_COLOR, SEGMENT_WIDTH_MM * ink)
    pen.setCapStyle(Qt.PenCapStyle.RoundCap)
    pen.setCosmetic(False)
    return pen


# The room (issue 15, app/roomview.py): each part of the apparatus in a pen of its
# own.  Sizes are screen pixels: the room view always shows the whole room fitted to
# it, so nothing there is measured in mm, and a 1 px string stays a string at any size.
# part -> (colour, width px); the frame and the picture in the paper's colours (the
# red picture square, the green segments), strings thin and light like twine, the
# volume, near plane and wall light grey, the models as in the picture.
ROOM_PENS = {
    "wall": (QColor(185, 185, 185), 1.0),
    "volume": (QColor(170, 170, 170), 1.0),
    "near": (QColor(170, 170, 170), 1.0),
    "frame": (SQUARE, 1.5),
    "picture": (SEGMENT_COLOR, 1.5),
    "string": (QColor(184, 128, 62), 1.2),
    "model": (SEGMENT_LIGHT, 1.4),
    "eye": (AXIS, 1.5),
}
#: Back to front: the models and E above the apparatus, the strings above the models
#: they run to, so that each string is seen to end at its vertex.
ROOM_ORDER = ("wall", "volume", "near", "frame", "picture", "model", "string", "eye")
#: The dots' radii (px): the models' vertices, the marks on the frame, E.
ROOM_DOT_PX = {"model": 1.8, "picture": 1.5, "eye": 3.2}
#: Past this many dots in one part, square points instead of round dots (speed).
ROOM_POINTS_ABOVE = 5_000

# What hover points at, in both views, and the hovered item's strings in the room.
HIGHLIGHT = QColor(230, 70, 20)
HIGHLIGHT_PX = 3.0
HIGHLIGHT_STRING_PX = 1.6
HIGHLIGHT_Z = 3.0


def set_up_canvas(view: QGraphicsView) -> None:
    """What the paper and the room's view share: no frame, antialiased lines and text,
    no scroll bars (both pan or orbit by hand), zoom anchored by hand, every repaint of
    the whole viewport (labels stick to its edges), and hover without a button."""
    view.setFrameShape(QFrame.Shape.NoFrame)
    view.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    view.setRenderHint(QPainter.RenderHint.TextAntialiasing, True)
    view.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
    view.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
    view.setTransformationAnchor(QGraphicsView.ViewportAnchor.NoAnchor)
    view.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.FullViewportUpdate)
    view.setMouseTracking(True)


def answer_tooltip(view: QGraphicsView, event, text: str | None) -> bool:
    """A ToolTip event over a canvas: show `text` at the mouse, or hide a stale tip and
    let the event go (nothing is under the mouse).  True: the event was handled."""
    if text:
        QToolTip.showText(event.globalPos(), text, view.viewport())
    else:
        QToolTip.hideText()
        event.ignore()
    return True


def keep_width(button: QAbstractButton, texts) -> None:
    """Make `button` as wide as it is with the widest of `texts`, so that the buttons
    after it do not shift when its text changes (Play becomes Pause)."""
    now, widest = button.text(), 0
    for text in texts:
        button.setText(text)
        widest = max(widest, button.sizeHint().width())
    button.setText(now)
    button.setMinimumWidth(widest)
