"""RoomPanel: View ▸ Show the room (issue 15), the room beside the picture, and the
hover link between the two views.

It holds the room's Qt-free state (components/roomstate.py's RoomState) and its view
(roomview.py's RoomView), turns what the view reports (a hover, a drag, the wheel,
the arrows) into RoomState changes and controller commands, and highlights a hovered
item in both views.  The window builds one, puts its view in the splitter beside the
paper and tells it of every new Picture and every change of the options.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QSplitter, QWidget

from .components.controller import Controller, Picture
from .components.roomstate import RoomState
from .graphpaper import GraphPaper
from .layers import Parts
from .roomview import RoomView


class RoomPanel:
    """The room's state, its view and their link to the paper.

    Parameters
    ----------
    controller : Controller
        What the room shows (its picture) and what the room's commands go to.
    paper : GraphPaper
        The picture's canvas, whose hovered items the room highlights and back.
    splitter : QSplitter
        Where the view goes, beside the paper (split evenly when shown).
    moving : callable
        Called before a step that moves the picture (a drag, the wheel, a held
        arrow), so that the canvases paint the fast look.
    repeating : callable returning bool
        Whether a key is held down now (its auto-repeats are arriving).
    parent : QWidget
        The view's parent (the window).
    """

    def __init__(self, controller: Controller, paper: GraphPaper, splitter: QSplitter,
                 moving: Callable[[], None], repeating: Callable[[], bool],
                 parent: QWidget) -> None:
        self.controller = controller
        self.paper = paper
        self._splitter = splitter
        self._moving = moving
        self._repeating = repeating
        self.state = RoomState()
        self.view = RoomView(parent)
        self.view.setAcceptDrops(False)
        self.view.hide()
        splitter.addWidget(self.view)
        paper.item_hovered.connect(self._picture_hovered)
        self.view.item_hovered.connect(self._room_hovered)
        self.view.orbit_dragged.connect(self.orbit)
        self.view.zoomed.connect(self.zoom_observer)
        self.view.move_requested.connect(self.move_models)

    def shown(self) -> bool:
        """View > Show the room is on (the controller's choice; the room view is then
        part of the window)."""
        return bool(self.controller.options["room"])

    def show_picture(self, p: Picture) -> None:
        """A new Picture: the room follows it while it is shown."""
        if self.shown():
            self.state.show(p)
            self.show_room()

    def show_choice(self) -> None:
        """Show or hide the room view as the controller's choice says."""
        on = self.shown()
        if on == (not self.view.isHidden()):
            return
        self.view.setVisible(on)
        self.paper.report_items = on
        if on:
            if self.state.picture is not self.controller.picture:
                self.state.show(self.controller.picture)     # else shown with it already
                self.show_room()
            # proportions, not pixels: the splitter may not be laid out yet
            self._splitter.setSizes([10_000, 10_000])
        else:
            self.state.hover(None)
            self.paper.layer.set_highlight()
        QTimer.singleShot(0, self.paper.fit_picture)    # once the split is laid out

    def show_room(self) -> None:
        """Show what RoomState holds: the room, then the hover (strings, highlights)."""
        r = self.state
        dots, segs = r.room_pickable()
        rd = r.drawing
        assert rd is not None and r.room is not None    # room_pickable() needs them too
        parts = Parts(rd.segment_part, rd.dot_part, r.room_dots_shown(), segs, dots,
                      self._room_text)
        eye = rd.drawing.dots[rd.drawing.dot_vertices == r.room.eye]
        self.view.show_room(rd, parts, eye[0] if len(eye) else None)
        self._show_hover()

    def _show_hover(self) -> None:
        r = self.state
        self.paper.layer.set_highlight(*r.picture_rows(r.hovered))
        dots, segs = r.room_rows(r.hovered)
        self.view.layer.set_highlight(
            dots, segs, None if r.overlay is None else r.overlay.segments)
        # a hovered item's own strings take the place of the default ones
        self.view.layer.set_hidden_parts(["string"] if r.hovered is not None else [])

    def _room_text(self, kind: str, row: int) -> str | None:
        """A room item's tooltip: the picture's for the same vertex or edge."""
        item = self.state.room_item(kind, row)
        if item is None:
            return None
        what, k, i = item
        layer = self.paper.layer
        return layer.vertex_text(k, i) if what == "vertex" else layer.edge_text(k, i)

    def _picture_hovered(self, hit: tuple | None) -> None:
        if self.shown():
            if hit is not None and hit[0] == "square":
                self.hover(hit)             # its ray, from the eye to what it touches
            else:
                self.hover(None if hit is None else self.state.picture_item(*hit))

    def _room_hovered(self, hit: tuple | None) -> None:
        if self.shown():
            self.hover(None if hit is None else self.state.room_item(*hit))

    def hover(self, item: tuple | None) -> None:
        """Show the strings of a picture item (("vertex" | "edge", model, index)), or
        the default ones (None), and highlight it in both views."""
        if self.state.hover(item):
            self._show_hover()

    def orbit(self, dx: float, dy: float) -> None:
        """A drag in the room (pixels): the observer orbits; nothing else changes."""
        self._moving()
        self.state.orbit(dx, dy)
        self.controller.set_room_observer(self.state.observer)
        self.show_room()

    def zoom_observer(self, notches: float) -> None:
        """The wheel in the room: the observer comes closer (+1 a notch away from the
        user) or goes back."""
        self._moving()
        self.state.zoom(notches)
        self.controller.set_room_observer(self.state.observer)
        self.show_room()

    def reset_observer(self) -> None:
        """View > Reset observer: back to Figure 3.7(a)'s pose."""
        if self.state.room is not None:
            self.state.reset()
            self.controller.set_room_observer(self.state.observer)
            if self.shown():
                self.show_room()

    def move_models(self, axis: int, sign: int, fine: bool = False) -> bool:
        """The room's arrow keys (Inline Exercise 3.1): every model one step along x,
        y or z; the controller renders and the new Picture updates both views."""
        if self._repeating():
            self._moving()
        return self.controller.move(axis, sign, fine)
