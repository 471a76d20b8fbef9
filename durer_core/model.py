"""The model: vertices, edges and (where a feature needs them) faces. Nothing else.

Faces are wound counter-clockwise seen from outside, as OBJ, OFF and PLY wind them,
so that (P1 - P0) x (P2 - P0) points outward.  The book's Exercise 3.3 uses
w = (P2 - P1) x (P1 - P0), which is the same vector with the opposite sign: it assumes
clockwise faces.  Test a face against the eye with our winding, not the book's.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import NoReturn

import numpy as np
from numpy.typing import ArrayLike

#: Coordinates larger than this in magnitude are refused.  Below it every scene
#: renders without overflow (render() rescales by a power of two where needed).
MAX_COORDINATE = 1e300

#: Rows of vertices per matrix product in transformed(): BLAS (OpenBLAS) uses one
#: thread below about 2.6e5 multiply-adds a call.
TRANSFORM_ROWS = 16384

#: The planes a rotation can turn in, each as (first axis, second axis): "xy" turns
#: x toward y (the book's footnote 6).
_PLANE_AXES = {"xy": (0, 1), "yz": (1, 2), "xz": (0, 2)}
#: The planes a rotation can turn in, in the order menus list them ("xy" turns x
#: toward y).
PLANES = tuple(_PLANE_AXES)


def _readonly(a: np.ndarray) -> np.ndarray:
    """A read-only copy that cannot be made writable again: its memory is an
    immutable bytes object, so setflags(write=True) raises."""
    a = np.ascontiguousarray(a)
    return np.frombuffer(a.tobytes(), dtype=a.dtype).reshape(a.shape)


class Model:
    """An immutable wireframe: vertices, edges and, where a feature needs them, faces.

    Parameters
    ----------
    vertices : (n, 3) array-like of real numbers
        Coordinates in model units, finite and at most MAX_COORDINATE in magnitude.
    edges : (m, 2) array-like of int
        Pairs of vertex indices; duplicates are kept as given, a loop is refused.
    faces : sequence of (k,) int, k >= 3, optional
        Polygons, counter-clockwise seen from outside.
    name : str
        Shown in titles and messages.

    Attributes
    ----------
    vertices : (n, 3) float64, read-only
    edges : (m, 2) int64, read-only
    faces : tuple of (k,) int64 read-only arrays
    name : str

    Raises
    ------
    ValueError
        Naming the item: a wrong shape, a non-finite or too large coordinate, an index
        out of range or negative, an edge from a vertex to itself, a face of fewer
        than 3 vertices.
    """

    __slots__ = ("vertices", "edges", "faces", "name", "_max_abs", "_center")
    vertices: np.ndarray
    edges: np.ndarray
    faces: tuple[np.ndarray, ...]
    name: str
    _max_abs: float
    _center: tuple[np.ndarray, np.ndarray, np.ndarray]

    def __init__(self, vertices: ArrayLike, edges: ArrayLike, faces: Iterable[ArrayLike] | None = None,
                 name: str = "") -> None:
        v = _as_coordinates(vertices)
        if v.shape in ((0,), (0, 0)):
            v = v.reshape(0, 3)
        if v.ndim != 2 or v.shape[1] != 3:
            raise ValueError(f"vertices must have shape (n, 3), got {v.shape}")
        max_abs = _checked_coordinates(v)
        n = len(v)
        e = _as_index_array(edges, "edges")
        if e.shape in ((0,), (0, 0)):
            e = e.reshape(0, 2)
        if e.ndim != 2 or e.shape[1] != 2:
            raise ValueError(f"edges must have shape (m, 2), got {e.shape}")
        _check_indices(e, n, "edge")
        loops = e[:, 0] == e[:, 1]
        if loops.any():
            j = int(np.flatnonzero(loops)[0])
            raise ValueError(f"edge {j} joins vertex {int(e[j, 0])} to itself")
        fs = _faces(faces, n)
        object.__setattr__(self, "vertices", _readonly(v))
        object.__setattr__(self, "edges", _readonly(e))
        object.__setattr__(self, "faces", tuple(fs))
        object.__setattr__(self, "name", str(name))
        object.__setattr__(self, "_max_abs", max_abs)

    @property
    def max_abs(self) -> float:
        """float: the largest |coordinate| (0 for an empty model), kept from validation."""
        return self._max_abs

    def __setattr__(self, key: str, value: object) -> NoReturn:
        raise AttributeError("Model is immutable: build a new one")

    def __delattr__(self, key: str) -> NoReturn:
        raise AttributeError("Model is immutable: build a new one")

    def __repr__(self) -> str:
        return (f"Model(name={self.name!r}, vertices={len(self.vertices)}, "
                f"edges={len(self.edges)}, faces={len(self.faces)})")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Model):
            return NotImplemented
        return (self.name == other.name
                and np.array_equal(self.vertices, other.vertices)
                and np.array_equal(self.edges, other.edges)
                and len(self.faces) == len(other.faces)
                and all(np.array_equal(a, b) for a, b in zip(self.faces, other.faces, strict=True)))

    __hash__ = None     # type: ignore[assignment]  # unhashable; mypy wants a method

    # -- transforms ---------------------------------------------------------------
    def bounding_box_center(self) -> np.ndarray:
        """The centre of the bounding box, (lo + hi) / 2.

        It cannot overflow below MAX_COORDINATE and, unlike lo/2 + hi/2, keeps
        subnormal points where they are.

        Returns
        -------
        (3,) float64
            Model units; (0, 0, 0) for an empty model.
        """
        if len(self.vertices) == 0:
            return np.zeros(3)
        return self._box()[2].copy()

    def bounding_box(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The corners of the bounding box.

        Returns
        -------
        tuple of two (3,) float64, or None
            (lo, hi) in model units; None for an empty model.
        """
        if len(self.vertices) == 0:
            return None
        lo, hi, _ = self._box()
        return lo.copy(), hi.copy()

    def _box(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        try:
            return self._center
        except AttributeError:            # once per model: every rotate click asks
            lo, hi = self.vertices.min(axis=0), self.vertices.max(axis=0)
            box = (lo, hi, (lo + hi) / 2)
            for a in box:
                a.setflags(write=False)
            object.__setattr__(self, "_center", box)
            return box

    def transformed(self, matrix: ArrayLike, center: ArrayLike | None = None) -> "Model":
        """A new Model with every vertex P mapped to C + M (P - C).

        Parameters
        ----------
        matrix : (3, 3) array-like
            M, finite.
        center : (3,) array-like, optional
            C, finite; default the bounding-box centre.

        Returns
        -------
        Model
            Sharing this model's edges and faces (read-only, validated already).

        Raises
        ------
        ValueError
            For a matrix or centre of the wrong shape or not finite, or a result
            beyond MAX_COORDINATE.
        """
        m = np.asarray(matrix, dtype=np.float64)
        if m.shape != (3, 3) or not np.isfinite(m).all():
            raise ValueError(f"matrix must be a finite 3x3, got shape {m.shape}")
        if len(self.vertices) == 0:
            return self
        c = self.bounding_box_center() if center is None else np.asarray(center, np.float64)
        if c.shape != (3,) or not np.isfinite(c).all():
            raise ValueError(f"center must be 3 finite numbers, got {c!r}")
        v = self.vertices - c
        # (v - C) @ M.T in blocks of rows small enough that BLAS takes each in one
        # thread: the same numbers as one call (each row is its own dot products), but
        # at 1e5 vertices a 3 ms product instead of 20 ms of threads started and
        # waited for, on a machine whose cores are busy (a Play frame pays it each tick)
        out = np.empty_like(v)
        for lo in range(0, len(v), TRANSFORM_ROWS):
            np.matmul(v[lo:lo + TRANSFORM_ROWS], m.T, out=out[lo:lo + TRANSFORM_ROWS])
        del v
        out += c
        return self._moved(out)

    def rotated(self, plane: str, angle: float, center: ArrayLike | None = None) -> "Model":
        """A new Model rotated in a plane, from its first axis toward its second.

        Parameters
        ----------
        plane : {"xy", "yz", "xz"}
            "xy" turns x toward y (the book's footnote 6).
        angle : float
            Radians, finite.
        center : (3,) array-like, optional
            The fixed point; default the bounding-box centre.

        Returns
        -------
        Model
        """
        return self.transformed(plane_rotation(plane, angle), center)

    def translated(self, offset: ArrayLike) -> "Model":
        """A new Model moved by `offset`.

        Parameters
        ----------
        offset : (3,) array-like
            Finite, model units.

        Returns
        -------
        Model

        Raises
        ------
        ValueError
            For an offset that is not 3 finite numbers, or a moved coordinate past
            MAX_COORDINATE.
        """
        o = np.asarray(offset, dtype=np.float64)
        if o.shape != (3,) or not np.isfinite(o).all():
            raise ValueError(f"offset must be 3 finite numbers, got {o!r}")
        return self._moved(self.vertices + o)

    def with_edges(self, edges: ArrayLike) -> "Model":
        """This model with other edges.

        The vertices and the faces, validated already, are shared: feature edges of
        1e6 faces must not pay for checking the faces again.

        Parameters
        ----------
        edges : (m, 2) array-like of int
            Checked as Model checks its edges.

        Returns
        -------
        Model

        Raises
        ------
        ValueError
            For edges that are not (m, 2) whole indices of the vertices, or an edge
            from a vertex to itself.
        """
        e = _as_index_array(edges, "edges")
        if e.shape in ((0,), (0, 0)):
            e = e.reshape(0, 2)
        if e.ndim != 2 or e.shape[1] != 2:
            raise ValueError(f"edges must have shape (m, 2), got {e.shape}")
        _check_indices(e, len(self.vertices), "edge")
        loops = e[:, 0] == e[:, 1]
        if loops.any():
            j = int(np.flatnonzero(loops)[0])
            raise ValueError(f"edge {j} joins vertex {int(e[j, 0])} to itself")
        m = object.__new__(Model)
        object.__setattr__(m, "vertices", self.vertices)
        object.__setattr__(m, "edges", _readonly(e))
        object.__setattr__(m, "faces", self.faces)
        object.__setattr__(m, "name", self.name)
        object.__setattr__(m, "_max_abs", self._max_abs)
        return m

    def _moved(self, v: np.ndarray) -> "Model":
        """This model with the coordinates v : (n, 3) float64 instead: only they are
        checked; the edges and faces, validated already and read-only, are shared (a
        rotate click must not pay for the topology again: 0.3 s for 5e5 faces)."""
        max_abs = _checked_coordinates(v)
        m = object.__new__(Model)
        object.__setattr__(m, "vertices", _readonly(v))
        object.__setattr__(m, "edges", self.edges)
        object.__setattr__(m, "faces", self.faces)
        object.__setattr__(m, "name", self.name)
        object.__setattr__(m, "_max_abs", max_abs)
        return m


def concatenate(models: Iterable[Model], name: str | None = None) -> Model:
    """One Model of several.

    Parameters
    ----------
    models : iterable of Model
    name : str, optional
        Default the models' names joined with " + " ("lute + candlestick").

    Returns
    -------
    Model
        Their vertices in order, each one's edges and faces renumbered past the
        vertices before it.

    Raises
    ------
    TypeError
        When an item is not a Model.
    """
    models = list(models)
    for k, m in enumerate(models):
        if not isinstance(m, Model):
            raise TypeError(f"concatenate() takes Models; item {k} is {type(m).__name__}")
    if name is None:
        name = " + ".join(m.name for m in models if m.name)
    if len(models) == 1:
        m = models[0]
        return m if m.name == name else Model(m.vertices, m.edges, m.faces, name=name)
    starts = np.cumsum([0] + [len(m.vertices) for m in models])
    v = np.concatenate([m.vertices for m in models] or [np.zeros((0, 3))])
    e = np.concatenate([m.edges + s for m, s in zip(models, starts, strict=False)]
                       or [np.zeros((0, 2), np.int64)])
    counts = [len(f) for m in models for f in m.faces]
    flat = [np.concatenate(m.faces) + s for m, s in zip(models, starts, strict=False) if m.faces]
    faces = FaceRuns(np.concatenate(flat), counts) if flat else None
    return Model(v, e, faces, name=name)


def scene_center(models: Iterable[Model]) -> np.ndarray:
    """The centre of the bounding box of several models together: what a scene turns about.

    Parameters
    ----------
    models : iterable of Model

    Returns
    -------
    (3,) float64
        Model units; (0, 0, 0) when they have no vertices.
    """
    boxes = [b for b in (m.bounding_box() for m in models) if b is not None]
    if not boxes:
        return np.zeros(3)
    lo = np.min([b[0] for b in boxes], axis=0)
    hi = np.max([b[1] for b in boxes], axis=0)
    return (lo + hi) / 2


def plane_rotation(plane: str, angle: float) -> np.ndarray:
    """The matrix of a rotation in a plane, from its first axis toward its second.

    Parameters
    ----------
    plane : {"xy", "yz", "xz"}
        "xy": x' = x cos t - y sin t, y' = x sin t + y cos t.
    angle : float
        t, radians, finite.

    Returns
    -------
    (3, 3) float64

    Raises
    ------
    ValueError
        For another plane or a non-finite angle.
    """
    if plane not in _PLANE_AXES:
        raise ValueError(f"plane must be one of {', '.join(PLANES)}, got {plane!r}")
    angle = float(angle)
    if not np.isfinite(angle):
        raise ValueError(f"angle must be finite, got {angle!r}")
    i, j = _PLANE_AXES[plane]
    c, s = np.cos(angle), np.sin(angle)
    r = np.eye(3)
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


class FaceRuns:
    """Faces as file readers hold them: one flat index array and the number of
    vertices of each face.  Model takes it wherever it takes a list of faces, and
    checks it without a Python step per face.

    flat : (t,) int, counts : (f,) int with counts.sum() == t
    """

    def __init__(self, flat: ArrayLike, counts: ArrayLike) -> None:
        self.flat = np.asarray(flat)
        self.counts = np.asarray(counts, dtype=np.int64).reshape(-1)
        self.ends = np.cumsum(self.counts)
        if self.flat.ndim != 1 or (len(self.ends) and self.ends[-1] != len(self.flat)):
            raise ValueError("face counts do not add up to the flat index array")

    def __len__(self) -> int:
        return len(self.counts)

    def __getitem__(self, k: int) -> np.ndarray:
        k = range(len(self))[k]
        return self.flat[self.ends[k] - self.counts[k]:self.ends[k]]

    def __iter__(self) -> Iterator[np.ndarray]:
        return (self[k] for k in range(len(self)))


def _faces(faces: Iterable[ArrayLike] | None, n: int) -> tuple:
    """Validate faces in bulk (files carry hundreds of thousands) and return them as
    read-only views of one int64 array."""
    if faces is None:
        return ()
    if not isinstance(faces, FaceRuns):
        faces = list(faces)                 # a generator of faces is fine too
    if len(faces) == 0:
        return ()
    if isinstance(faces, FaceRuns):
        lens, ends, flat = faces.counts, faces.ends, faces.flat
        short = np.flatnonzero(lens < 3)
        if short.size:
            k = int(short[0])
            raise ValueError(f"face {k} must list at least 3 vertex indices, "
                             f"got {faces[k].tolist()}")
        arrs: FaceRuns | list[np.ndarray] = faces
    else:
        arrs = [np.asarray(f) for f in faces]
        for k, fa in enumerate(arrs):
            if fa.ndim != 1 or len(fa) < 3:
                raise ValueError(f"face {k} must list at least 3 vertex indices, "
                                 f"got {fa.tolist()}")
        lens = np.fromiter(map(len, arrs), dtype=np.int64, count=len(arrs))
        ends = np.cumsum(lens)
        flat = np.concatenate(arrs)
    try:
        flat = _as_index_array(flat, "faces")
    except ValueError:                      # say which face
        for k in range(len(arrs)):
            _as_index_array(arrs[k], f"face {k}")
        raise
    bad = (flat < 0) | (flat >= n)
    if bad.any():
        k = int(np.searchsorted(ends, np.flatnonzero(bad)[0], side="right"))
        _check_indices(flat[ends[k] - lens[k]:ends[k]].reshape(1, -1), n, f"face {k}",
                       row_label=False)
    flat = _readonly(flat)
    # plain slices: np.split costs several microseconds a piece
    bounds = ends.tolist()
    return tuple(flat[a:b] for a, b in zip([0] + bounds[:-1], bounds, strict=True))


def _checked_coordinates(v: np.ndarray) -> float:
    """The largest |coordinate| of v : (n, 3) float64, after refusing a non-finite
    coordinate or one beyond MAX_COORDINATE with a ValueError naming the vertex."""
    if not v.size:
        return 0.0
    # two reductions answer for the usual, valid case: NaN and inf show in them too
    max_abs = max(float(v.max()), -float(v.min()))
    if max_abs <= MAX_COORDINATE:
        return max_abs
    bad = ~np.isfinite(v).all(axis=1)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(f"vertex {i} has a non-finite coordinate {tuple(v[i].tolist())}")
    if max_abs > MAX_COORDINATE:
        i = int(np.flatnonzero((np.abs(v) > MAX_COORDINATE).any(axis=1))[0])
        raise ValueError(
            f"vertex {i} has a coordinate beyond {MAX_COORDINATE:g} in magnitude "
            f"{tuple(v[i].tolist())}")
    return max_abs


def _as_coordinates(a: ArrayLike) -> np.ndarray:
    """(n, 3) float64 from an array-like of real numbers, with a clear ValueError."""
    arr = a if isinstance(a, np.ndarray) else _asarray(a, "vertices")
    if arr.dtype.kind not in "biuf":
        raise ValueError(f"vertices must be real numbers, got dtype {arr.dtype}")
    return arr.astype(np.float64, copy=False)


def _asarray(a: ArrayLike, what: str) -> np.ndarray:
    try:
        return np.asarray(a)
    except (OverflowError, TypeError, ValueError) as e:
        raise ValueError(f"{what} must be an array of numbers ({e})") from None


def _as_index_array(a: ArrayLike, what: str) -> np.ndarray:
    arr = a if isinstance(a, np.ndarray) else _asarray(a, what)
    if arr.size == 0:
        if arr.dtype.kind not in "biuf" and arr.dtype != object:
            raise ValueError(f"{what} must be integer indices, got dtype {arr.dtype}")
        return arr.astype(np.int64) if arr.dtype != object else np.zeros(arr.shape, np.int64)
    if arr.dtype.kind == "b" or arr.dtype.kind not in "iuf":
        raise ValueError(f"{what} must be integer indices, got dtype {arr.dtype}")
    if arr.dtype.kind == "f":
        if not np.isfinite(arr).all() or (arr != np.round(arr)).any():
            raise ValueError(f"{what} must be whole numbers")
        if (np.abs(arr) >= 2.0 ** 63).any():
            raise ValueError(f"{what}: an index is far too large ({np.abs(arr).max():g})")
    if arr.dtype.kind == "u" and arr.max() > np.iinfo(np.int64).max:
        raise ValueError(f"{what}: an index is far too large ({int(arr.max())})")
    return arr.astype(np.int64, copy=False)   # Model copies it read-only anyway


def _check_indices(idx: np.ndarray, n: int, what: str, row_label: bool = True) -> None:
    bad = (idx < 0) | (idx >= n)
    if bad.any():
        r, c = (int(x) for x in np.argwhere(bad)[0])
        where = f"{what} {r}" if row_label else what
        val = int(idx[r, c])
        if val < 0:
            raise ValueError(f"{where} names vertex {val}: indices must not be negative")
        if n == 0:
            raise ValueError(f"{where} names vertex {val}, but the model has no vertices")
        span = "0" if n == 1 else f"0..{n - 1}"
        raise ValueError(f"{where} names vertex {val}, but the model has "
                         f"{n} {'vertex' if n == 1 else 'vertices'} ({span})")


def cube() -> Model:
    """The book's cube (CGPP 3e, section 3.3): side 1, front face at z = 2.5.

    Returns
    -------
    Model
        8 vertices, 12 edges and 6 square faces, named "cube".

    Examples
    --------
    >>> import durer_core as dc
    >>> m = dc.cube()
    >>> m.vertices.shape, m.edges.shape, len(m.faces)
    ((8, 3), (12, 2), 6)
    """
    v = [(-.5, -.5, 2.5), (-.5, .5, 2.5), (.5, .5, 2.5), (.5, -.5, 2.5),
         (-.5, -.5, 3.5), (-.5, .5, 3.5), (.5, .5, 3.5), (.5, -.5, 3.5)]
    e = [(0, 1), (1, 2), (2, 3), (3, 0), (0, 4), (1, 5), (2, 6), (3, 7),
         (4, 5), (5, 6), (6, 7), (7, 4)]
    # Counter-clockwise seen from outside: (P1-P0) x (P2-P0) points out of the cube.
    f = [(0, 1, 2, 3),      # front, z = 2.5, normal -z (toward the eye)
         (4, 7, 6, 5),      # back,  z = 3.5, normal +z
         (0, 4, 5, 1),      # x = -0.5, normal -x
         (3, 2, 6, 7),      # x = +0.5, normal +x
         (0, 3, 7, 4),      # y = -0.5, normal -y
         (1, 5, 6, 2)]      # y = +0.5, normal +y
    return Model(v, e, f, name="cube")
