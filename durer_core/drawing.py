"""What render() hands the canvas: dots and segments in picture millimetres."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


def _frozen(a, dtype, shape_tail) -> np.ndarray:
    a = np.ascontiguousarray(a, dtype=dtype).reshape((-1,) + shape_tail)
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Drawing:
    """The 2D result of rendering, in picture coordinates (mm, y up, 0..scale).

    dots            : (K, 2) float64, one row per visible vertex, ascending vertex order
    dot_vertices    : (K,) int64, which vertex each dot is
    segments        : (M, 2, 2) float64, one row per visible edge, ascending edge order;
                      segments[i, 0] lies toward the edge's first vertex
    segment_edges   : (M,) int64, which edge each segment is
    segment_clipped : (M, 2) bool, whether clipping moved that end
    scale           : the picture square's side in mm
    """

    dots: np.ndarray
    dot_vertices: np.ndarray
    segments: np.ndarray
    segment_edges: np.ndarray
    segment_clipped: np.ndarray
    scale: float = 100.0

    def __post_init__(self):
        object.__setattr__(self, "dots", _frozen(self.dots, np.float64, (2,)))
        object.__setattr__(self, "dot_vertices", _frozen(self.dot_vertices, np.int64, ()))
        object.__setattr__(self, "segments", _frozen(self.segments, np.float64, (2, 2)))
        object.__setattr__(self, "segment_edges", _frozen(self.segment_edges, np.int64, ()))
        object.__setattr__(self, "segment_clipped", _frozen(self.segment_clipped, bool, (2,)))
        if not (len(self.dots) == len(self.dot_vertices)
                and len(self.segments) == len(self.segment_edges) == len(self.segment_clipped)):
            raise ValueError("Drawing arrays disagree in length")

    def bounds(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(lo, hi), each (2,) mm: the box around everything drawn, or None when
        nothing is.  Computed once (the window asks on every new picture)."""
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
        """How much of the picture square's side the drawing spans (0..1): the larger
        of the width and height of what is drawn, over scale; 0 when nothing is."""
        b = self.bounds()
        if b is None:
            return 0.0
        return float((b[1] - b[0]).max() / self.scale)

    @property
    def n_clipped(self) -> int:
        """How many segments had at least one end moved by clipping."""
        return int(self.segment_clipped.any(axis=1).sum())
