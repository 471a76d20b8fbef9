"""The observer: who looks at the room, and the room's own picture.

An Observer stands on a sphere about a target (azimuth, elevation, distance) and
looks at it with y up, through a window of its own.  The default pose is Figure
3.7(a)'s: beside and above the apparatus, on the eye's left (+x) and toward the
wall, so that, as in Durer's woodcut, the wall with E is on the right, the object on
the left, and the frame is seen from the eye's side (its picture reads as on the
paper, not mirrored).  Orbit and zoom move only the observer; its window stays, so
zooming makes the room bigger and the room itself never changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ._typing import ArrayLike
from .drawing import Drawing
from .lookat import look_at
from .model import TRANSFORM_ROWS, Model, _checked_coordinates
from .render import render
from .room import ROOM_PARTS, Room
from .view import View

#: Figure 3.7(a)'s pose, in radians: azimuth from -z (behind the eye) toward +x,
#: elevation above the horizontal plane through the target.
DEFAULT_AZIMUTH = math.radians(35.0)
DEFAULT_ELEVATION = math.radians(25.0)
#: The default distance, in radii of the room's bounding sphere about the target.
DEFAULT_DISTANCE = 1.8
#: Orbiting stops short of the poles, where up would be the line of sight.
ELEVATION_LIMIT = math.radians(89.0)
#: The observer's near plane, in radii of the room: zooming into the room clips only
#: what is within this of the observer.
NEAR_FRACTION = 1e-3


@dataclass(frozen=True)
class Observer:
    """Where the room is seen from: a point on a sphere about a target, looking at it.

    Parameters
    ----------
    target : (3,) tuple of float
        The point looked at (the middle of the apparatus), the eye's coordinates.
    azimuth : float
        Radians about the vertical through the target: 0 behind the eye (toward -z),
        pi/2 on the eye's left (+x).
    elevation : float
        Radians above the target's horizontal plane, within +-ELEVATION_LIMIT.
    distance : float
        From the target, > 0.
    half_width : float
        Half the side of the observer's square window on its z = 1.
    near : float
        The observer's near plane, > 0.

    Raises
    ------
    ValueError
        For a value that is not finite or out of its range.
    """

    target: tuple[float, float, float]
    azimuth: float
    elevation: float
    distance: float
    half_width: float
    near: float

    def __post_init__(self) -> None:
        t = tuple(float(x) for x in self.target)
        if len(t) != 3 or not all(map(math.isfinite, t)):
            raise ValueError(f"target must be 3 finite numbers, got {self.target!r}")
        object.__setattr__(self, "target", t)
        for name in ("azimuth", "elevation", "distance", "half_width", "near"):
            v = float(getattr(self, name))
            if not math.isfinite(v):
                raise ValueError(f"{name} must be finite, got {v!r}")
            object.__setattr__(self, name, v)
        if abs(self.elevation) > ELEVATION_LIMIT:
            raise ValueError(f"elevation must be within +-{ELEVATION_LIMIT!r} rad, got {self.elevation!r}")
        for name in ("distance", "half_width", "near"):
            if getattr(self, name) <= 0:
                raise ValueError(f"{name} must be greater than 0, got {getattr(self, name)!r}")

    @classmethod
    def default(cls, room: Room, azimuth: float = DEFAULT_AZIMUTH,
                elevation: float = DEFAULT_ELEVATION) -> "Observer":
        """Figure 3.7(a)'s pose for a room, with nothing of it clipped.

        It looks at the centre of the room's bounding box from DEFAULT_DISTANCE times
        the radius of the sphere about it that holds the whole room, through the
        smallest square window centred on the target that holds every vertex of the
        room (2 % to spare).  Orbiting keeps the window, and may then clip the room
        as any picture is clipped.

        Parameters
        ----------
        room : Room
        azimuth, elevation : float
            Radians.

        Returns
        -------
        Observer
        """
        v = room.model.vertices
        target = (v.min(axis=0) + v.max(axis=0)) / 2
        r = float(np.sqrt(((v - target) ** 2).sum(axis=1).max()))
        if not r > 0:
            r = 1.0
        pose = cls(tuple(target.tolist()), azimuth, elevation, DEFAULT_DISTANCE * r, 1.0,
                   NEAR_FRACTION * r)
        rot, t = pose.transform()
        p = v @ rot.T + t                  # every z >= (DEFAULT_DISTANCE - 1) * r > 0
        half = 1.02 * float(np.abs(p[:, :2] / p[:, 2:]).max(initial=0.0))
        return replace(pose, half_width=half if half > 0 else 1.0)

    def reset(self, room: Room) -> "Observer":
        """The default pose (and window) for `room`: "Reset observer".

        Parameters
        ----------
        room : Room

        Returns
        -------
        Observer
            ``Observer.default(room)``.
        """
        return Observer.default(room)

    def orbit(self, d_azimuth: float, d_elevation: float = 0.0) -> "Observer":
        """The observer turned about the target; the distance and the window stay.

        Parameters
        ----------
        d_azimuth : float
            Radians added to the azimuth (wrapped to [-pi, pi)).
        d_elevation : float
            Radians added to the elevation (stopped at +-ELEVATION_LIMIT).

        Returns
        -------
        Observer

        Raises
        ------
        ValueError
            For an angle that is not finite.
        """
        da, de = float(d_azimuth), float(d_elevation)
        if not (math.isfinite(da) and math.isfinite(de)):
            raise ValueError(f"orbit angles must be finite, got {d_azimuth!r}, {d_elevation!r}")
        az = self.azimuth + da
        if not -math.pi <= az < math.pi:        # wrapping a turn within it would round
            az = (az + math.pi) % (2 * math.pi) - math.pi
        el = min(max(self.elevation + de, -ELEVATION_LIMIT), ELEVATION_LIMIT)
        return replace(self, azimuth=az, elevation=el)

    def zoom(self, factor: float) -> "Observer":
        """The observer closer (factor < 1) or farther (factor > 1) from the target.

        Parameters
        ----------
        factor : float
            The distance becomes distance * factor, never nearer the target than the
            near plane; the window stays, so the room grows.

        Returns
        -------
        Observer

        Raises
        ------
        ValueError
            For a factor that is not a positive finite number.
        """
        f = float(factor)
        if not (math.isfinite(f) and f > 0):
            raise ValueError(f"zoom factor must be a positive number, got {factor!r}")
        return replace(self, distance=max(self.distance * f, self.near))

    @property
    def position(self) -> np.ndarray:
        """(3,) float64: where the observer stands, in the eye's coordinates."""
        ce = math.cos(self.elevation)
        offset = np.array([ce * math.sin(self.azimuth), math.sin(self.elevation),
                           -ce * math.cos(self.azimuth)])
        return np.asarray(self.target) + self.distance * offset

    def transform(self) -> tuple[np.ndarray, np.ndarray]:
        """The rigid motion into the observer's coordinates, from `look_at`.

        Returns
        -------
        R : (3, 3) float64
        t : (3,) float64
            The room as the observer sees it is
            ``room.model.transformed(R, center=(0, 0, 0)).translated(t)``.
        """
        return look_at(self.position, self.target, (0.0, 1.0, 0.0))

    def view(self, scale: float = 100.0) -> View:
        """The observer's own View: the window +-half_width, its near plane, no far plane.

        Parameters
        ----------
        scale : float
            The picture's side, mm.

        Returns
        -------
        View
        """
        h = self.half_width
        return View(-h, h, -h, h, near=self.near, far=None, scale=scale)


@dataclass(frozen=True, eq=False)
class RoomDrawing:
    """The room's picture and what each item of it is.

    Attributes
    ----------
    drawing : Drawing
        room.model as the observer sees it; its dot_vertices and segment_edges
        index room.model.
    segment_part : (M,) int64
        Index into ROOM_PARTS.
    segment_source, segment_source_model : (M,) int64
        room.source and room.source_model of each segment's edge.
    dot_part, dot_source, dot_source_model : (K,) int64
        room.vertex_part, vertex_source and vertex_source_model of each dot's vertex.
    """

    drawing: Drawing
    segment_part: np.ndarray
    segment_source: np.ndarray
    segment_source_model: np.ndarray
    dot_part: np.ndarray
    dot_source: np.ndarray
    dot_source_model: np.ndarray

    def segments_of(self, part: str) -> np.ndarray:
        """The segments of one part of the room.

        Parameters
        ----------
        part : str
            One of ROOM_PARTS.

        Returns
        -------
        (k,) int64
            Rows of drawing.segments, ascending.

        Raises
        ------
        ValueError
            For a part not in ROOM_PARTS.
        """
        return np.flatnonzero(self.segment_part == ROOM_PARTS.index(part))


def _seen(model: Model, observer: Observer) -> Model:
    """`model` as the observer sees it: model.transformed(R, center=(0, 0, 0))
    .translated(t), the same numbers (the same product, block by block, and the same
    sums, each coordinate checked as both check it), in one new Model instead of two
    (a reduced room of 1e6 edges has 100,000 vertices a rotate click)."""
    r, t = observer.transform()
    if not (np.isfinite(r).all() and np.isfinite(t).all()):
        raise ValueError("the observer's transform is not finite")
    c = np.zeros(3)
    v = model.vertices - c
    out = np.empty_like(v)
    for lo in range(0, len(v), TRANSFORM_ROWS):
        np.matmul(v[lo:lo + TRANSFORM_ROWS], r.T, out=out[lo:lo + TRANSFORM_ROWS])
    del v
    out += c
    _checked_coordinates(out)
    out += t
    return model._moved(out)


def render_room(room: Room, observer: Observer, *, scale: float = 100.0,
                precision: str = "float64", cull_back_faces: bool = False) -> RoomDrawing:
    """The room as an observer sees it, drawn and clipped by `render` like any picture.

    Parameters
    ----------
    room : Room
    observer : Observer
    scale : float
        The picture's side, mm.
    precision : {"float64", "float32", "exact"}
    cull_back_faces : bool
        Cull the models' back faces as the observer sees them (the apparatus has no
        faces, so only the models are affected).

    Returns
    -------
    RoomDrawing

    Raises
    ------
    ValueError
        For a precision not listed or a scale View refuses, or when the room as the
        observer sees it has a coordinate past MAX_COORDINATE.
    """
    d = render(_seen(room.model, observer), observer.view(scale), precision=precision,
               cull_back_faces=cull_back_faces)
    e, v = d.segment_edges, d.dot_vertices
    return RoomDrawing(d, room.part.take(e), room.source.take(e), room.source_model.take(e),
                       room.vertex_part.take(v), room.vertex_source.take(v),
                       room.vertex_source_model.take(v))


def render_strings(strings: ArrayLike, observer: Observer, *, scale: float = 100.0) -> Drawing:
    """Strings as an observer sees them, to lay over `render_room`'s picture on hover.

    Parameters
    ----------
    strings : (k, 2, 3) array-like
        From `strings_for`, in the eye's coordinates.
    observer : Observer
    scale : float
        The picture's side, mm.

    Returns
    -------
    Drawing
        Its segment_edges index the k strings.
    """
    s = np.asarray(strings, np.float64).reshape(-1, 2, 3)
    k = len(s)
    m = Model(s.reshape(-1, 3), np.arange(2 * k, dtype=np.int64).reshape(-1, 2), name="strings")
    return render(_seen(m, observer), observer.view(scale))
