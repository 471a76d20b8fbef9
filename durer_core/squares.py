"""Dürer's second method, the graph-paper renderer (CGPP 3e section 3.2, Figure 3.2):
for each square of the picture, the string from the eye through the square's centre
touches the first face in its way, and the square is shaded by how bright that
point looks.

    sq = dc.render_squares([lute, table], dc.View(), n=200)
    sq.grey          # (200, 200) in [0, 1], 1 white paper; row 0 at the bottom
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ._typing import ArrayLike, Models, Progress
from .model import Model
from .progress import report
from .raycast import Rays, cast
from .triangulate import Prepared, newell, prepared
from .validate import validate_light, validate_square_count
from .view import View

#: What to tell someone who asks for squares of a scene without faces.
NO_FACES_MESSAGE = "the graph-paper method needs faces; this model has none"
#: The default lamp, in the eye's coordinates: above the eye and behind it.
DEFAULT_LIGHT = (0.3, 0.6, -1.0)

#: a scene's triangles: their three corners, (T,) intp indices into its vertices
Triangles = tuple[np.ndarray, np.ndarray, np.ndarray]


@dataclass(frozen=True, eq=False)
class Squares:
    """The graph paper filled in by `render_squares`: n x n shaded squares.

    Square [i, j] is centred at picture position ((j + 0.5) scale / n,
    (i + 0.5) scale / n) mm, so rows count up like Y.  In a notebook the squares
    show themselves as a greyscale picture (``_repr_png_``).

    Attributes
    ----------
    grey : (n, n) float64
        In [0, 1], 1 white paper (ink is 1 - grey).
    face : (n, n) int64
        The index in its model's faces of the face the ray touches first, -1 where
        it touches nothing.
    model : (n, n) int64
        Which model of the scene that face belongs to, or -1.
    point : (n, n, 3) float64
        The touched point in the eye's coordinates, NaN where nothing is touched.
    depth : (n, n) float64
        That point's distance from the eye, inf where nothing is touched.
    n : int
    scale : float
        The picture's side, mm.
    has_faces : bool
        Whether the scene had any face at all (when not, every square is white and
        NO_FACES_MESSAGE says why).
    """

    grey: np.ndarray
    face: np.ndarray
    model: np.ndarray
    point: np.ndarray
    depth: np.ndarray
    n: int
    scale: float
    has_faces: bool

    def _repr_png_(self) -> bytes:
        """The squares as a greyscale picture, for Jupyter (see `durer_core.picture`)."""
        from .picture import squares_png
        return squares_png(self)


def render_squares(models: Models, view: View | None = None, n: int = 100,
                   light: ArrayLike = DEFAULT_LIGHT, ambient: float = 0.2,
                   progress: Progress = None, *, accelerate: bool = True) -> Squares:
    """Dürer's second method (§3.2): a ray through each square, shaded by the first face it meets.

    The ray-triangle test is watertight (a ray through a shared side or vertex hits
    every face that has it), and of hits at the same float64 depth the one with the
    lowest (model index, face index) wins.

    Parameters
    ----------
    models : Model or sequence of Model
        The scene; faces are polygons of any size, triangulated (a fan when convex,
        ear clipping otherwise).
    view : View, optional
        Default ``View()``; a hit counts only in the view volume's depth range,
        near <= z (and z <= far).
    n : int
        Squares along each side, from 1 to MAX_SQUARES.
    light : (3,) sequence of float
        The direction toward the lamp, in the eye's coordinates (finite, not zero).
    ambient : float
        In [0, 1]: grey = ambient + (1 - ambient) max(0, n . l), n the face's unit
        (Newell) normal turned toward the eye, l = light / |light|.
    progress : callable, optional
        ``progress(done, total) -> bool | None``, called as the rays are cast;
        returning False stops it with `Cancelled`.
    accelerate : bool
        Bin the triangles by their picture-space bounds (True) or test every square
        against every triangle (False); the hits are the same.

    Returns
    -------
    Squares

    Raises
    ------
    ValueError
        For n, light or ambient out of range.
    TypeError
        When an item of the scene is not a Model.
    Cancelled
        When `progress` returned False.

    Examples
    --------
    >>> import durer_core as dc
    >>> sq = dc.render_squares(dc.cube(), dc.View(), n=4)
    >>> sq.face                    # the front face (0) covers the middle four squares
    array([[-1, -1, -1, -1],
           [-1,  0,  0, -1],
           [-1,  0,  0, -1],
           [-1, -1, -1, -1]])
    """
    n = validate_square_count(n)
    lamp = lamp_direction(light)
    ambient = _ambient(ambient)
    scene = [models] if isinstance(models, Model) else list(models)
    for k, m in enumerate(scene):
        if not isinstance(m, Model):
            raise TypeError(f"render_squares() needs Models, got {type(m).__name__} at {k}")
    view = View() if view is None else view
    report(progress, 0, 1)
    preps = [prepared(m) for m in scene]
    n_tris = [len(p.face_of) for p in preps]
    has_faces = sum(len(m.faces) for m in scene) > 0
    # one power of two for the whole scene so that no product of two coordinates
    # overflows (nor, for tiny scenes, underflows); it changes no hit and no tie
    big = max((m.max_abs for m, t in zip(scene, n_tris, strict=True) if t), default=0.0)
    k = -math.frexp(big)[1] if big > 0 else 0
    own = [p.triangles(m.vertices) for m, p in zip(scene, preps, strict=True)]
    verts, vfirst, tris = _joined(scene, own, n_tris, k)
    j = np.arange(n)
    xs = view.xmin + view.width * (1 - (j + 0.5) / n)
    ys = view.ymin + (view.ymax - view.ymin) * ((j + 0.5) / n)
    with np.errstate(over="ignore", under="ignore"):
        near = float(np.ldexp(view.near, k))
        far = None if view.far is None else float(np.ldexp(view.far, k))
    rays = Rays(xs, ys, near, far, (view.xmin, view.width, view.ymin, view.ymax - view.ymin))
    with np.errstate(all="ignore"):        # rays far off the scale give no hit, not NaN
        t, tri = cast(verts, tris, rays, accelerate, progress)
    del rays
    return _fill(scene, preps, n_tris, verts, vfirst, tris, t, tri, xs, ys, k, n, lamp, ambient, view.scale,
                 has_faces)


def _joined(scene: list[Model], own: list[Triangles], n_tris: list[int], k: int
            ) -> tuple[np.ndarray, dict[int, int], Triangles]:
    """(vertices (V, 3) float64 scaled by 2**k, where each model's start in them,
    three (T,) intp corners): the scene's models one after another, each one's
    triangles renumbered past the vertices before it (one model with faces, the
    common case, is taken as it is)."""
    used = [i for i, t in enumerate(n_tris) if t]
    if len(used) == 1:
        i = used[0]
        v = scene[i].vertices
        return (np.ldexp(v, k) if k else v), {i: 0}, own[i]
    verts = np.concatenate([np.ldexp(m.vertices, k) for m in scene] + [np.zeros((0, 3))])
    first = np.cumsum([0] + [len(m.vertices) for m in scene])[:-1].tolist()
    tris = [np.concatenate([c[a] + s for c, s in zip(own, first, strict=True)] + [np.zeros(0, np.intp)])
            for a in range(3)]
    return verts, dict(enumerate(first)), (tris[0], tris[1], tris[2])


def _fill(scene: list[Model], preps: list[Prepared], n_tris: list[int], verts: np.ndarray,
          vfirst: dict[int, int], tris: Triangles, t: np.ndarray, tri: np.ndarray,
          xs: np.ndarray, ys: np.ndarray, k: int, n: int, lamp: np.ndarray, ambient: float,
          scale: float, has_faces: bool) -> Squares:
    """The Squares from each square's nearest z (scaled by 2**k) and triangle."""
    hit = np.flatnonzero(tri >= 0)
    d = np.stack([xs[hit % n], ys[hit // n], np.ones(len(hit))], axis=1)
    at, dist = _hit_points(t[hit], d, k)
    # a true hit lies on a face, within the 1e300 limit: one whose point overflows
    # came from rounding past the arithmetic's range (windows beyond about 1e150)
    good = np.isfinite(at).all(axis=1) & np.isfinite(dist)
    if not good.all():
        hit, d, at, dist = hit[good], d[good], at[good], dist[good]
    ps = t[hit, None] * d                                  # scaled: for the normal's side
    h_tri = tri[hit]
    first = np.cumsum([0] + n_tris)
    h_model = np.searchsorted(first, h_tri, side="right") - 1
    h_face = np.zeros(len(hit), np.int64)
    normal = np.zeros((len(hit), 3))
    for i in np.unique(h_model).tolist():
        sel = np.flatnonzero(h_model == i)
        h_face[sel] = preps[i].face_of[h_tri[sel] - first[i]]
        faces, inv = np.unique(h_face[sel], return_inverse=True)
        own = verts[vfirst[i]:vfirst[i] + len(scene[i].vertices)]
        normal[sel] = newell(own, preps[i].table, faces)[inv]
    # a face whose outline cancels its own area (a bow tie) has no Newell normal:
    # the hit triangle's own then
    flat = ~normal.any(axis=1)
    if flat.any():
        c = [verts[corner[h_tri[flat]]] for corner in tris]
        normal[flat] = np.cross(_up_to_one(c[1] - c[0]), _up_to_one(c[2] - c[0]))
    # corners in a line have no normal at all, yet rounding in the ray test can still
    # hit them: lit as if they faced the eye
    none = ~normal.any(axis=1)
    normal[none] = -d[none]
    normal = _up_to_one(normal)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    normal[np.einsum("ij,ij->i", normal, ps) > 0] *= -1       # toward the eye
    shade = ambient + (1 - ambient) * np.maximum(0.0, normal @ lamp)
    # flat now, (n, n) below: typed as arrays of any shape
    grey: np.ndarray = np.ones(n * n)
    grey[hit] = np.clip(shade, 0.0, 1.0)
    face: np.ndarray = np.full(n * n, -1, np.int64)
    model: np.ndarray = np.full(n * n, -1, np.int64)
    face[hit], model[hit] = h_face, h_model
    point: np.ndarray = np.full((n * n, 3), np.nan)
    depth: np.ndarray = np.full(n * n, np.inf)
    point[hit], depth[hit] = at, dist
    arrays = [a.reshape((n, n) + a.shape[1:]) for a in (grey, face, model, point, depth)]
    for a in arrays:
        a.setflags(write=False)
    grey, face, model, point, depth = arrays    # five names: mypy counts no *list
    return Squares(grey, face, model, point, depth, n=n, scale=float(scale), has_faces=has_faces)


def _hit_points(t: np.ndarray, d: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """(point (h, 3), depth (h,)) of hits at scaled depth t (h,) along rays d (h, 3),
    d_z = 1: inf where a number overflows (the caller drops those).  |d| is taken as
    max|d| >= 1 times the length of d / max|d|, which cannot overflow."""
    with np.errstate(over="ignore"):       # checked: an overflow is inf, and dropped
        z = np.ldexp(t, -k)
        point = z[:, None] * d
        s = np.abs(d).max(axis=1)
        u = d / s[:, None]
        depth = (z * s) * np.sqrt(np.einsum("ij,ij->i", u, u))
    return point, depth


def _up_to_one(v: np.ndarray) -> np.ndarray:
    """v (m, 3) with each nonzero row scaled by a power of two to a largest |entry|
    in [0.5, 1): the direction kept exactly, and products neither over- nor underflow."""
    _, e = np.frexp(np.abs(v).max(axis=1, keepdims=True))
    return np.ldexp(v, -e)


def lamp_direction(light: ArrayLike) -> np.ndarray:
    """The unit vector toward a lamp.

    Parameters
    ----------
    light : sequence of 3 numbers
        Finite, not all 0, as `validate_light` checks.

    Returns
    -------
    (3,) float64

    Raises
    ------
    ValueError
        Saying what is wrong with `light`.
    """
    a = validate_light(light)
    a = a / np.abs(a).max()                    # no overflow in the norm
    return a / np.linalg.norm(a)


def _ambient(ambient: float) -> float:
    try:
        a = float(ambient)
    except (TypeError, ValueError):
        raise ValueError(f"ambient must be a number from 0 to 1, got {ambient!r}") from None
    if not (math.isfinite(a) and 0 <= a <= 1):
        raise ValueError(f"ambient must be a number from 0 to 1, got {ambient!r}")
    return a


def square_ray(squares: Squares, view: View, i: int, j: int,
               reach: float | None = None) -> np.ndarray:
    """The graph-paper method's string for one square, from the eye to what it touches.

    The ray's direction is (x', y', 1) with x', y' the square centre's Listing 3.5
    inverse (`picture_to_plane`).

    Parameters
    ----------
    squares : Squares
    view : View
        The View the squares were made with.
    i, j : int
        The square's row (up, like Y) and column.
    reach : float, optional
        Where the ray touches nothing, how deep it is drawn: default the far plane,
        else 10.

    Returns
    -------
    (2, 3) float64
        From the eye (the origin) to the touched point, in the eye's coordinates.

    Raises
    ------
    IndexError
        For a square outside the n x n.
    """
    n = int(squares.n)
    if not (0 <= i < n and 0 <= j < n):
        raise IndexError(f"square ({i}, {j}) is outside the {n} x {n} squares")
    p = squares.point[i, j]
    if np.isfinite(p).all():
        return np.array([np.zeros(3), p], dtype=np.float64)
    xp = view.xmin + view.width * (1 - (j + 0.5) / n)
    yp = view.ymin + (view.ymax - view.ymin) * ((i + 0.5) / n)
    z = float(reach) if reach is not None else (view.far if view.far is not None else 10.0)
    return np.array([np.zeros(3), [xp * z, yp * z, z]], dtype=np.float64)
