"""What render() hands the canvas: dots and segments in picture millimetres."""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike, DTypeLike


def _frozen(a: ArrayLike, dtype: DTypeLike, shape_tail: tuple[int, ...]) -> np.ndarray:
    a = np.ascontiguousarray(a, dtype=dtype).reshape((-1,) + shape_tail)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Drawing:
    """What `render` hands the canvas: dots and segments in picture millimetres.

    Picture coordinates are mm, y up, 0..scale.  Immutable: the arrays are read-only.
    In a notebook a Drawing shows itself as its picture (``_repr_svg_``).

    Parameters
    ----------
    dots : (K, 2) float64
        One row per visible vertex, in ascending vertex order.
    dot_vertices : (K,) int64
        Which vertex each dot is.
    segments : (M, 2, 2) float64
        In ascending edge order; ``segments[i, 0]`` lies toward the edge's first
        vertex.  render() gives one row per drawn edge; visible_lines() each edge's
        visible (or hidden) pieces, several rows of one edge in order along it.
    segment_edges : (M,) int64
        Which edge each segment is.
    segment_clipped : (M, 2) bool
        Whether clipping moved that end.
    scale : float
        The picture square's side, mm.
    dot_sources, segment_sources : (K,) and (M,) int64, optional
        Which model of the scene each item came from (all 0 for one model;
        `composite` numbers them).
    depths : optional
        The distances from the eye: None (unknown: NaN), a (dot (K,), segment
        (M, 2), midpoint (M,)) triple, or a function of no arguments returning one,
        called when first asked for (if it has a ``midpoints()`` method too, that
        gives the midpoint depths alone when only they are asked for).
    params : optional
        Where along its edge each segment's two ends lie: None (0 and 1, NaN at an
        end clipping moved: unknown), an (M, 2) array, or a function returning one.
    segment_cut : (M, 2) bool, optional
        Whether hidden-line removal (`visible_lines`) made that end, where the piece
        meets a face in front of it (never also clipped); None: all False.

    Raises
    ------
    ValueError
        When the arrays disagree in length.

    See Also
    --------
    render, composite, visible_lines
    """

    dots: np.ndarray
    dot_vertices: np.ndarray
    segments: np.ndarray
    segment_edges: np.ndarray
    segment_clipped: np.ndarray
    scale: float = 100.0
    dot_sources: np.ndarray | None = None
    segment_sources: np.ndarray | None = None
    depths: Any = field(default=None, repr=False)
    params: Any = field(default=None, repr=False)
    segment_cut: np.ndarray | None = None
    if TYPE_CHECKING:       # caches each instance sets once (object.__setattr__): no fields
        _depth_arrays: ClassVar[tuple[np.ndarray, np.ndarray, np.ndarray]]
        _midpoint_depths: ClassVar[np.ndarray]
        _params: ClassVar[np.ndarray]
        _bounds: ClassVar[tuple[np.ndarray, np.ndarray] | None]

    def __post_init__(self) -> None:
        object.__setattr__(self, "dots", _frozen(self.dots, np.float64, (2,)))
        object.__setattr__(self, "dot_vertices", _frozen(self.dot_vertices, np.int64, ()))
        object.__setattr__(self, "segments", _frozen(self.segments, np.float64, (2, 2)))
        object.__setattr__(self, "segment_edges", _frozen(self.segment_edges, np.int64, ()))
        object.__setattr__(self, "segment_clipped", _frozen(self.segment_clipped, bool, (2,)))
        # the optional ones: None becomes zeros (a Drawing always has them after this)
        sources = []
        for name, n in (("dot_sources", len(self.dots)),
                        ("segment_sources", len(self.segments))):
            a = getattr(self, name)
            a = _frozen(np.zeros(n, np.int64) if a is None else a, np.int64, ())
            object.__setattr__(self, name, a)
            sources.append(a)
        cut = self.segment_cut
        cut = _frozen(np.zeros((len(self.segments), 2), bool) if cut is None else cut, bool, (2,))
        object.__setattr__(self, "segment_cut", cut)
        if not (len(self.dots) == len(self.dot_vertices) == len(sources[0])
                and len(self.segments) == len(self.segment_edges) == len(self.segment_clipped)
                == len(sources[1]) == len(cut)):
            raise ValueError("Drawing arrays disagree in length")

    # -- distances from the eye (Exercise 3.1) ---------------------------------------
    def _depths(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        try:
            return self._depth_arrays
        except AttributeError:
            pass
        d = self.depths
        if callable(d):
            d = d()
        if d is None:
            d = (np.full(len(self.dots), np.nan), np.full((len(self.segments), 2), np.nan),
                 np.full(len(self.segments), np.nan))
        d = (_frozen(d[0], np.float64, ()), _frozen(d[1], np.float64, (2,)),
             _frozen(d[2], np.float64, ()))
        if not (len(d[0]) == len(self.dots) and len(d[1]) == len(d[2]) == len(self.segments)):
            raise ValueError("Drawing depths disagree in length with its items")
        object.__setattr__(self, "_depth_arrays", d)
        return d

    @property
    def segment_params(self) -> np.ndarray:
        """(M, 2) float64: where each segment's two ends lie along its edge, 0 at the
        edge's first vertex (edges[e][0]) and 1 at its second; [:, 0] <= [:, 1].
        NaN where a Drawing built by hand without them has an end clipping moved."""
        try:
            return self._params
        except AttributeError:
            pass
        p = self.params
        if callable(p):
            p = p()
        if p is None:
            p = np.zeros((len(self.segments), 2))
            p[:, 1] = 1.0
            p[self.segment_clipped] = np.nan
        p = _frozen(p, np.float64, (2,))
        if len(p) != len(self.segments):
            raise ValueError("Drawing params disagree in length with its segments")
        object.__setattr__(self, "_params", p)
        return p

    @property
    def dot_depths(self) -> np.ndarray:
        """(K,) float64: each dot's vertex's distance from the eye (NaN if unknown)."""
        return self._depths()[0]

    @property
    def segment_depths(self) -> np.ndarray:
        """(M, 2) float64: the distances from the eye of each segment's two drawn (clipped)
        3D ends, [:, 0] toward its edge's first vertex."""
        return self._depths()[1]

    @property
    def segment_midpoint_depths(self) -> np.ndarray:
        """(M,) float64: the distance from the eye of the 3D point halfway between each
        segment's drawn ends."""
        try:
            return self._depth_arrays[2]
        except AttributeError:
            pass
        try:
            return self._midpoint_depths
        except AttributeError:
            pass
        alone = getattr(self.depths, "midpoints", None)
        if alone is None:
            return self._depths()[2]
        mid = _frozen(alone(), np.float64, ())
        if len(mid) != len(self.segments):
            raise ValueError("Drawing depths disagree in length with its items")
        object.__setattr__(self, "_midpoint_depths", mid)
        return mid

    @property
    def has_depths(self) -> bool:
        """bool: whether the depths are known (a Drawing built by hand may have none)."""
        return self.depths is not None

    def bounds(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The box around everything drawn, computed once.

        Returns
        -------
        tuple of two (2,) float64, or None
            (lo, hi) in mm; None when nothing is drawn.
        """
        try:
            return self._bounds
        except AttributeError:
            pass
        # x and y as strided 1-D views: a reduction along axis 0 of an (n, 2) array
        # runs an inner loop of length 2, about ten times slower
        flat = [a.reshape(-1) for a in (self.dots, self.segments) if a.size]
        b = None
        if flat:
            xs = [f[0::2] for f in flat]
            ys = [f[1::2] for f in flat]
            # np.min/np.max of the parts' extremes, so that a NaN anywhere stays NaN
            b = (np.array([np.min([x.min() for x in xs]), np.min([y.min() for y in ys])]),
                 np.array([np.max([x.max() for x in xs]), np.max([y.max() for y in ys])]))
        object.__setattr__(self, "_bounds", b)
        return b

    def fill(self) -> float:
        """How much of the picture square's side the drawing spans.

        Returns
        -------
        float
            0..1: the larger of the width and height of what is drawn, over scale; 0
            when nothing is.
        """
        b = self.bounds()
        if b is None:
            return 0.0
        return float((b[1] - b[0]).max() / self.scale)

    @property
    def n_clipped(self) -> int:
        """int: how many segments had at least one end moved by clipping."""
        c = self.segment_clipped
        # two columns or'ed: any(axis=1) runs an inner loop of length 2, ten times slower
        # (2 ms of a Play frame at 1e5 segments)
        return int(np.count_nonzero(c[:, 0] | c[:, 1]))

    def _repr_svg_(self) -> str:
        """The picture on its graph paper, for Jupyter (see `durer_core.picture`)."""
        from .picture import drawing_svg
        return drawing_svg(self)


def composite(drawings: Iterable[Drawing]) -> Drawing:
    """One Drawing of several made apart (Exercise 3.1(a)).

    Parameters
    ----------
    drawings : iterable of Drawing
        At least one, all of one scale.

    Returns
    -------
    Drawing
        The items of drawings[0], then those of drawings[1], ..., in order, with
        dot_sources (K,) and segment_sources (M,) saying which input each came from;
        dot_vertices and segment_edges stay indices into each input's own model; the
        depths, params and segment_cut are carried over (depths and params computed
        when first asked for).

    Raises
    ------
    ValueError
        For no drawings, or drawings of different scales.
    TypeError
        When an item is not a Drawing.
    """
    drawings = list(drawings)
    if not drawings:
        raise ValueError("composite() needs at least one drawing")
    for k, d in enumerate(drawings):
        if not isinstance(d, Drawing):
            raise TypeError(f"composite() takes Drawings; item {k} is {type(d).__name__}")
    scale = drawings[0].scale
    if any(d.scale != scale for d in drawings):
        raise ValueError("composite() needs drawings of one scale, got "
                         + ", ".join(f"{d.scale:g}" for d in drawings))
    if len(drawings) == 1:
        return drawings[0]

    def cat(name: str, empty_tail: tuple[int, ...], dtype: DTypeLike) -> np.ndarray:
        parts = [getattr(d, name) for d in drawings]
        return np.concatenate(parts) if parts else np.zeros((0,) + empty_tail, dtype)

    def tags(counts: list[int]) -> np.ndarray:
        return np.repeat(np.arange(len(drawings), dtype=np.int64), counts)

    def depths() -> tuple[np.ndarray, ...]:
        return tuple(np.concatenate([d._depths()[i] for d in drawings]) for i in range(3))

    def params() -> np.ndarray:
        return np.concatenate([d.segment_params for d in drawings])

    known = all(d.has_depths for d in drawings)
    return Drawing(cat("dots", (2,), np.float64), cat("dot_vertices", (), np.int64),
                   cat("segments", (2, 2), np.float64), cat("segment_edges", (), np.int64),
                   cat("segment_clipped", (2,), bool), scale=scale,
                   dot_sources=tags([len(d.dots) for d in drawings]),
                   segment_sources=tags([len(d.segments) for d in drawings]),
                   depths=depths if known else None, params=params,
                   segment_cut=cat("segment_cut", (2,), bool))
