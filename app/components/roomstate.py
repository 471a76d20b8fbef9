"""The room's state, without Qt: who looks at the apparatus (the dc.Observer), which
picture item is hovered, and the room's pictures made from them (issue 15).

The window holds one RoomState beside the controller and hands it every Picture the
controller announces; the room view only shows what is here.  Nothing here does
geometry: the room, the observer and the strings are the core's (dc.room,
dc.Observer, dc.render_room, dc.strings_for, dc.render_strings); this object only
keeps them and looks items up by index.

Items are named as the picture's tooltips name them, ("vertex", model, index) or
("edge", model, index), so that hovering in either view means the same vertex.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, cast

import numpy as np

import durer_core as dc

if TYPE_CHECKING:                 # the controller imports nothing of the room's
    from .controller import Picture

#: A picture item: ("vertex" | "edge" | "square", model or square row, index).
Item = tuple[str, int, int]

WALL, EYE, FRAME, VOLUME, NEAR, PICTURE, STRING, MODEL = (
    dc.ROOM_PARTS.index(p) for p in ("wall", "eye", "frame", "volume", "near", "picture",
                                     "string", "model"))

#: How far a pixel of drag turns the observer (radians per pixel).
ORBIT_PER_PX = 0.01
#: One wheel notch (120) brings the observer this much nearer.
ZOOM_PER_NOTCH = 1 / 1.2


class RoomState:
    """picture  : the controller's Picture the room was made from (None before the first)
    room       : its dc.Room (default strings: the hull's corners)
    observer   : the dc.Observer; kept while the same models are shown in the same view
                 (rotating, moving, precision and culling keep it), back to the default
                 pose when the scene or the view changes, or on reset()
    drawing    : the dc.RoomDrawing, the room as the observer sees it
    hovered    : the picture item hovered, ("vertex" | "edge", model, index), or None
    strings    : (k, 2, 3) the hovered item's strings (dc.strings_for), None when
                 nothing is hovered (the room's own default strings show then)
    overlay    : their dc.Drawing as the observer sees them (dc.render_strings), or None
    """

    def __init__(self) -> None:
        self.picture: Picture | None = None
        self.room: dc.Room | None = None
        self.observer: dc.Observer | None = None
        self.drawing: dc.RoomDrawing | None = None
        self.hovered: Item | None = None
        self.strings: np.ndarray | None = None
        self.overlay: dc.Drawing | None = None
        self._scene_key: tuple | None = None

    # -- what is shown ----------------------------------------------------------------
    def show(self, picture: Picture) -> None:
        """The room of a new Picture (any change: open, add, rotate, move, view...):
        the one the controller made with the render when the Picture has it (on the
        worker for big scenes), else made here."""
        if picture.room is not None:
            self.picture, self.room = picture, picture.room.room
            self.observer, self.drawing = picture.room.observer, picture.room.drawing
            self._scene_key = (tuple(id(e.model) for e in picture.state.entries()),
                               picture.state.view)
            if self.hovered is not None and not self._exists(self.hovered):
                self.hovered = None
            self._render_strings()
            return
        view = picture.state.view
        room = dc.room(view, picture.drawing, list(picture.models))
        key = (tuple(id(e.model) for e in picture.state.entries()), view)
        if self.observer is None or key != self._scene_key:
            self.observer = dc.Observer.default(room)
        self._scene_key = key
        self.picture, self.room = picture, room
        if self.hovered is not None and not self._exists(self.hovered):
            self.hovered = None             # a removed model's, or a model with fewer
        self._render()
        self._render_strings()

    def _render(self) -> None:
        # show() came first: a picture, its room and an observer are there
        assert self.picture is not None and self.room is not None and self.observer is not None
        if self.picture.room is not None:       # the controller's room, maybe reduced
            self.drawing = self.picture.room.render(self.observer)
            return
        # float64 whatever the picture's precision: the room is an illustration, and
        # exact arithmetic would make every rotate click wait for it
        self.drawing = dc.render_room(self.room, self.observer,
                                      cull_back_faces=self.picture.choices.cull)

    def _render_strings(self) -> None:
        if self.hovered is None:
            self.strings = self.overlay = None
            return
        kind, k, i = self.hovered
        p = self.picture
        assert p is not None and self.observer is not None   # show() came first
        if kind == "square":
            # the graph-paper method's string through that square's centre
            sq = p.squares
            if sq is None or not (0 <= k < sq.n and 0 <= i < sq.n):
                self.strings = self.overlay = None
                return
            self.strings = dc.square_ray(sq, p.state.view, k, i)[None]
            self.overlay = dc.render_strings(self.strings, self.observer)
            return
        self.strings = dc.strings_for(p.state.view, p.drawing, list(p.models),
                                      **{kind: (k, i)})
        self.overlay = dc.render_strings(self.strings, self.observer)

    def _exists(self, item: Item) -> bool:
        assert self.picture is not None     # show() came first
        kind, k, i = item
        if kind == "square":
            sq = self.picture.squares
            return sq is not None and 0 <= k < sq.n and 0 <= i < sq.n
        models = self.picture.models
        if not 0 <= k < len(models):
            return False
        return 0 <= i < len(models[k].vertices if kind == "vertex" else models[k].edges)

    # -- hover ------------------------------------------------------------------------
    def hover(self, item: Item | None) -> bool:
        """Show the strings of `item` (("vertex" | "edge", model, index), or None for
        the default strings).  True when that changed what is shown."""
        if item is not None:
            kind, k, i = item
            if kind not in ("vertex", "edge", "square"):
                raise ValueError(f"an item is a vertex, an edge or a square, got {kind!r}")
            item = (kind, int(k), int(i))
        if item == self.hovered:
            return False
        self.hovered = item
        if self.picture is not None:
            self._render_strings()
        return True

    def picture_item(self, kind: str, row: int) -> Item:
        """The item of the picture's dot or segment `row` (kind "dot" or "segment")."""
        assert self.picture is not None     # show() came first
        d = self.picture.drawing
        # typed Optional for dc.Drawing's constructor; its __post_init__ fills them in
        dot_sources, segment_sources = cast(np.ndarray, d.dot_sources), \
            cast(np.ndarray, d.segment_sources)
        if kind == "dot":
            return ("vertex", int(dot_sources[row]), int(d.dot_vertices[row]))
        return ("edge", int(segment_sources[row]), int(d.segment_edges[row]))

    def room_item(self, kind: str, row: int) -> Item | None:
        """What the room drawing's dot or segment `row` shows of the scene, named as
        the picture names it: a model's vertex or edge, a mark on the frame (its
        vertex), a segment of the picture on the frame (its edge), a string (its
        vertex); None for the apparatus (wall, E, frame, volume, near plane)."""
        assert self.drawing is not None and self.picture is not None   # show() came first
        rd, d = self.drawing, self.picture.drawing
        if kind == "dot":
            part, src, k = int(rd.dot_part[row]), int(rd.dot_source[row]), \
                int(rd.dot_source_model[row])
            if part == MODEL:
                return ("vertex", k, src)
            if part == PICTURE and src >= 0:          # a mark: src is the picture's dot
                return ("vertex", k, int(d.dot_vertices[src]))
            return None
        part, src, k = int(rd.segment_part[row]), int(rd.segment_source[row]), \
            int(rd.segment_source_model[row])
        if part == MODEL:
            return ("edge", k, src)
        if part == STRING:
            return ("vertex", k, src)
        if part == PICTURE:                          # src is the picture's segment
            return ("edge", k, int(d.segment_edges[src]))
        return None

    def room_pickable(self) -> tuple[np.ndarray, np.ndarray]:
        """(dots (K,) bool, segments (M,) bool): the room drawing's items that name a
        picture item (room_item is not None), the ones hover looks for."""
        rd = self.drawing
        assert rd is not None               # show() came first
        dots = (rd.dot_part == MODEL) | ((rd.dot_part == PICTURE) & (rd.dot_source >= 0))
        part = rd.segment_part
        segs = (part == MODEL) | (part == STRING) | (part == PICTURE)   # np.isin sorts
        return dots, segs

    def room_dots_shown(self) -> np.ndarray:
        """(K,) bool: the room drawing's dots that get a mark on screen: the models'
        vertices, E and the marks on the frame (a room render has a dot for every
        vertex of the apparatus too: the wall's corners, the picture's segment ends...)."""
        rd = self.drawing
        assert rd is not None and self.room is not None   # show() came first
        eye = rd.drawing.dot_vertices == self.room.eye   # not the eye mark's arm ends
        marks = (rd.dot_part == PICTURE) & (rd.dot_source >= 0)
        return (rd.dot_part == MODEL) | eye | marks

    def picture_rows(self, item: Item | None) -> tuple[np.ndarray, np.ndarray]:
        """(dot rows, segment rows) of the picture's Drawing that show `item`."""
        assert self.picture is not None     # show() came first
        d = self.picture.drawing
        if item is None or item[0] == "square":
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        kind, k, i = item
        if kind == "vertex":
            return np.flatnonzero((d.dot_sources == k) & (d.dot_vertices == i)), \
                np.zeros(0, np.int64)
        return np.zeros(0, np.int64), \
            np.flatnonzero((d.segment_sources == k) & (d.segment_edges == i))

    def room_rows(self, item: Item | None) -> tuple[np.ndarray, np.ndarray]:
        """(dot rows, segment rows) of the room drawing that show `item`: the model's
        vertex or edge itself and its mark or segment on the frame."""
        rd = self.drawing
        assert rd is not None               # show() came first
        if item is None or item[0] == "square":
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        kind, k, i = item
        pd, ps = self.picture_rows(item)
        if kind == "vertex":
            on_model = (rd.dot_part == MODEL) & (rd.dot_source_model == k) & (rd.dot_source == i)
            marks = (rd.dot_part == PICTURE) & np.isin(rd.dot_source, pd) & (rd.dot_source >= 0)
            return np.flatnonzero(on_model | marks), np.zeros(0, np.int64)
        on_model = ((rd.segment_part == MODEL) & (rd.segment_source_model == k)
                    & (rd.segment_source == i))
        on_frame = (rd.segment_part == PICTURE) & np.isin(rd.segment_source, ps)
        return np.zeros(0, np.int64), np.flatnonzero(on_model | on_frame)

    # -- the observer -----------------------------------------------------------------
    def orbit(self, dx_px: float, dy_px: float) -> None:
        """A drag of (dx, dy) screen pixels: the room turns with the mouse (dragging
        right brings the observer round to its left, down raises it)."""
        assert self.observer is not None    # show() came first
        self._observe(self.observer.orbit(dx_px * ORBIT_PER_PX, dy_px * ORBIT_PER_PX))

    def zoom(self, notches: float) -> None:
        """The wheel: one notch forward (+1) comes 1.2 times nearer."""
        assert self.observer is not None    # show() came first
        self._observe(self.observer.zoom(ZOOM_PER_NOTCH ** float(notches)))

    def reset(self) -> None:
        """View > Reset observer: Figure 3.7(a)'s pose for this room."""
        assert self.observer is not None and self.room is not None   # show() came first
        self._observe(self.observer.reset(self.room))

    def _observe(self, observer: dc.Observer) -> None:
        self.observer = observer
        if self.picture is not None:
            self._render()
            self._render_strings()
