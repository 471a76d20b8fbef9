"""Rational rendering with fractions.Fraction: every decision exact, every output
correctly rounded to float64.  Slow (a Python loop per edge): it is the oracle."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction

import numpy as np

from ._typing import Progress
from .depths import exact_distance, float_point_distance
from .progress import report
from .view import View

#: a point of the scene, three Fractions (x, y, z)
Point = Sequence[Fraction]

#: Edges between two progress reports (about 15 ms of exact arithmetic).
BATCH = 256


class ExactFrame:
    def __init__(self, view: View) -> None:
        self.xmin, self.xmax = Fraction(view.xmin), Fraction(view.xmax)
        self.ymin, self.ymax = Fraction(view.ymin), Fraction(view.ymax)
        self.near = Fraction(view.near)
        self.far = None if view.far is None else Fraction(view.far)
        self.scale = Fraction(view.scale)

    def distances(self, p: Point) -> list[Fraction]:
        x, y, z = p
        d = [z - self.near, x - self.xmin * z, self.xmax * z - x,
             y - self.ymin * z, self.ymax * z - y]
        if self.far is not None:
            d.append(self.far - z)
        return d

    def inside(self, p: Point) -> bool:
        return all(d >= 0 for d in self.distances(p))

    def picture(self, p: Point) -> tuple[float, float]:
        """Correctly rounded picture coordinates (mm) of a point in the volume."""
        x, y, z = p
        X = self.scale * (1 - (x / z - self.xmin) / (self.xmax - self.xmin))
        Y = self.scale * (y / z - self.ymin) / (self.ymax - self.ymin)
        return float(X), float(Y)

    def clip(self, a: Point, b: Point) -> tuple[Fraction, Fraction] | None:
        """The part of segment a-b inside the volume, as (t0, t1) parameters from a
        (0 <= t0 < t1 <= 1), or None when it has no positive length."""
        if a == b:
            return None
        t0, t1 = Fraction(0), Fraction(1)
        for da, db in zip(self.distances(a), self.distances(b), strict=True):
            if da < 0 and db < 0:
                return None
            if da < 0:
                t0 = max(t0, da / (da - db))
            elif db < 0:
                t1 = min(t1, da / (da - db))
        return (t0, t1) if t0 < t1 else None


def render_exact(vertices: np.ndarray, edges: np.ndarray, view: View, progress: Progress = None
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                            tuple[np.ndarray, np.ndarray, np.ndarray], np.ndarray]:
    """Returns (dots, dot_vertices, segments, segment_edges, segment_clipped, depths,
    params), depths being (dot depths (K,), segment depths (M, 2), midpoint depths
    (M,)), each the correctly rounded distance of the exact point from the eye, and
    params (M, 2) the correctly rounded clip parameters of each segment's ends.

    progress(done, total), if given, hears of the vertices and then the edges done,
    every BATCH of them (total = vertices + edges); returning False stops the render
    with durer_core.Cancelled."""
    f = ExactFrame(view)
    total = len(vertices) + len(edges)
    report(progress, 0, total)
    pts = [tuple(Fraction(c) for c in row) for row in vertices.tolist()]
    dot_v = []
    for i, p in enumerate(pts):
        if i % BATCH == 0 and i:
            report(progress, i, total)
        if f.inside(p):
            dot_v.append(i)
    dots = [f.picture(pts[i]) for i in dot_v]
    rows = vertices.tolist()
    far: dict[int, float] = {}          # each vertex's distance, found once

    def vertex_depth(i: int) -> float:
        d = far.get(i)
        if d is None:
            d = far[i] = float_point_distance(rows[i])
        return d
    dot_d = [vertex_depth(i) for i in dot_v]
    segs, seg_e, seg_c, seg_d, mid_d, seg_t = [], [], [], [], [], []
    for j, (i0, i1) in enumerate(edges.tolist()):
        if j % BATCH == 0:
            report(progress, len(pts) + j, total)
        a, b = pts[i0], pts[i1]
        r = f.clip(a, b)
        if r is None:
            continue
        t0, t1 = r
        pa = tuple(ca + t0 * (cb - ca) for ca, cb in zip(a, b, strict=True))
        pb = tuple(ca + t1 * (cb - ca) for ca, cb in zip(a, b, strict=True))
        segs.append((f.picture(pa), f.picture(pb)))
        seg_e.append(j)
        seg_c.append((t0 > 0, t1 < 1))
        seg_t.append((float(t0), float(t1)))
        # an end clipping did not move is its vertex: the distance of floats, in
        # integers; only a moved end needs the Fractions of the clip
        seg_d.append((vertex_depth(i0) if t0 == 0 else exact_distance(pa),
                      vertex_depth(i1) if t1 == 1 else exact_distance(pb)))
        mid_d.append(float_point_distance(rows[i0], rows[i1]) if t0 == 0 and t1 == 1 else
                     exact_distance([(ca + cb) / 2 for ca, cb in zip(pa, pb, strict=True)]))
    report(progress, total, total)
    depths = (np.array(dot_d, dtype=np.float64), np.array(seg_d, dtype=np.float64).reshape(-1, 2),
              np.array(mid_d, dtype=np.float64))
    return (np.array(dots, dtype=np.float64).reshape(-1, 2), np.array(dot_v, dtype=np.int64),
            np.array(segs, dtype=np.float64).reshape(-1, 2, 2), np.array(seg_e, dtype=np.int64),
            np.array(seg_c, dtype=bool).reshape(-1, 2), depths,
            np.array(seg_t, dtype=np.float64).reshape(-1, 2))
