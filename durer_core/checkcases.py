"""The named cases check_renderer() puts a renderer through: the extremes this project
survives (points behind the eye, edges crossing z = 0, edges nearly in a side plane,
coordinates of 1e200, ...), each made from a fixed seed so that every run sees the
same numbers.

A case is (name, about, vertices (n, 3) float64, edges (m, 2) int64, view, sample):
`sample` is None when every edge is compared with the exact answer, or the (s,)
ascending edge indices that are (the random scene, whose exact answer for all its
edges would take seconds).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import cube
from .view import View

#: The random scene's edges, and how many of them are compared with the exact answer.
RANDOM_EDGES = 100_000
RANDOM_SAMPLE = 1_000


@dataclass(frozen=True, eq=False)
class Case:
    name: str
    about: str
    vertices: np.ndarray
    edges: np.ndarray
    view: View
    sample: np.ndarray | None = None


def _pairs(points: np.ndarray) -> np.ndarray:
    """(m, 2) edges joining points 2i and 2i + 1."""
    return np.arange(len(points), dtype=np.int64).reshape(-1, 2)


def _in_view(rng: np.random.Generator, n: int, z: np.ndarray, reach: float = 0.45) -> np.ndarray:
    """(n, 3) points at depths z : (n,) whose x/z and y/z lie within +-reach."""
    return np.stack([rng.uniform(-reach, reach, n) * z, rng.uniform(-reach, reach, n) * z, z],
                    axis=1)


def _random_edges(rng: np.random.Generator, n_vertices: int, m: int) -> np.ndarray:
    a = rng.integers(0, n_vertices, m)
    b = (a + rng.integers(1, n_vertices, m)) % n_vertices       # never a self-loop
    return np.stack([a, b], axis=1).astype(np.int64)


def _book_cube() -> Case:
    c = cube()
    return Case("the book's cube", "Figure 3.5's cube, wholly in view: dots at (70, 30) "
                "... (250/7, 250/7) mm", np.array(c.vertices), np.array(c.edges), View())


def _behind() -> Case:
    rng = np.random.default_rng(1)
    z = -rng.uniform(0.1, 10.0, 120)
    # x/z and y/z within the window: dividing by z mirrors them into the picture
    p = _in_view(rng, 120, z)
    return Case("behind the eye", "edges wholly behind the eye (z < 0): nothing of them "
                "is visible, but x/z and y/z land inside the window", p, _pairs(p), View())


def _crossing() -> Case:
    rng = np.random.default_rng(2)
    back = _in_view(rng, 100, -rng.uniform(0.01, 5.0, 100))
    front = _in_view(rng, 100, rng.uniform(0.5, 5.0, 100))
    p = np.empty((200, 3))
    p[0::2], p[1::2] = back, front
    return Case("crossing z = 0", "edges from behind the eye to in front of it (Inline "
                "Exercise 3.4): only the part in front of the near plane is drawn, never a "
                "line across the picture", p, _pairs(p), View())


def _through_eye() -> Case:
    rng = np.random.default_rng(3)
    # within 0.05 of the eye: this case is about the eye, not about how 1/z magnifies
    # the rounding of long edges (the near-plane case with the narrow window is)
    q = _in_view(rng, 20, rng.uniform(0.002, 0.05, 20))
    eye = np.zeros((1, 3))
    # from the eye itself to a point in view, and through the eye: -q/4 to q, exactly
    # on the ray (scaling by a power of two is exact)
    p = np.concatenate([eye, q, -q / 4])
    e = [(0, 1 + i) for i in range(20)] + [(21 + i, 1 + i) for i in range(20)]
    return Case("through the eye", "edges from a vertex at the eye (0, 0, 0), and edges "
                "passing through it, within 0.05 of it: each is seen end on, as one point",
                p, np.array(e, dtype=np.int64), View())


def _near_plane() -> Case:
    rng = np.random.default_rng(4)
    near = 0.001
    view = View(near=near)
    on = _in_view(rng, 60, np.full(60, near), reach=0.4)      # exactly on z = near
    far = _in_view(rng, 40, rng.uniform(0.5, 3.0, 40))
    front = _in_view(rng, 40, rng.uniform(0.1, 0.9, 40) * near)   # between eye and near
    p = np.concatenate([on, far, front])                  # rows 0.., 60.., 100..
    e = ([(2 * i, 2 * i + 1) for i in range(20)]          # lying in the near plane
         + [(40 + i, 60 + i) for i in range(20)]          # from it to far beyond it
         + [(100 + i, 80 + i) for i in range(20)]         # from in front of it, through it
         + [(120 + 2 * i, 121 + 2 * i) for i in range(10)])    # wholly in front of it
    return Case("on the near plane", "edges lying in the near plane z = 0.001, ending on "
                "it, crossing it from between the eye and it, and wholly between the eye "
                "and it (nothing of those is visible)", p, np.array(e, dtype=np.int64), view)


def _side_plane() -> Case:
    rng = np.random.default_rng(5)
    view = View()
    rows = []
    for side in range(4):
        for _ in range(20):
            z = rng.uniform(0.5, 5.0, 2)
            bound = (view.xmin, view.xmax, view.ymin, view.ymax)[side]
            along = bound * z                          # exactly on the plane (bound = +-1/2)
            other = rng.uniform(-1.0, 1.0, 2) * z      # running past the window
            for k in range(2):
                rows.append((along[k], other[k], z[k]) if side < 2 else
                            (other[k], along[k], z[k]))
    p = np.array(rows)
    return Case("an edge in a side plane", "edges lying exactly in the left, right, bottom or "
                "top plane (x = xmin z, ...), running past the window's corners", p,
                _pairs(p), view)


def _nearly_side_plane() -> Case:
    rng = np.random.default_rng(6)
    view = View()
    rows = []
    for side in range(4):
        bound = (view.xmin, view.xmax, view.ymin, view.ymax)[side]
        inward = 1.0 if side in (0, 2) else -1.0
        for i in range(30):
            z = rng.uniform(0.5, 8.0, 2)
            d = 10.0 ** rng.uniform(-12, -6, 2) * np.array([-1.0, 1.0])
            if i % 2:
                d = d[::-1]
            along = bound * z + inward * d             # 1e-12 to 1e-6 from the plane
            other = rng.uniform(-0.8, 0.8, 2) * z
            for k in range(2):
                rows.append((along[k], other[k], z[k]) if side < 2 else
                            (other[k], along[k], z[k]))
    p = np.array(rows)
    return Case("nearly in a side plane", "edges whose ends lie 1e-12 to 1e-6 from a side "
                "plane, one on each side: where they cross it is ill-conditioned", p,
                _pairs(p), view)


def _spread(rng: np.random.Generator, n: int, m: int, reach: float = 0.75
            ) -> tuple[np.ndarray, np.ndarray]:
    """(n, 3) points at depths 2..4 with x/z, y/z within +-reach (the book's window
    shows +-0.5: about a third of the random edges cross a side plane), and m edges."""
    return _in_view(rng, n, rng.uniform(2.0, 4.0, n), reach), _random_edges(rng, n, m)


def _far() -> Case:
    rng = np.random.default_rng(7)
    p, e = _spread(rng, 150, 300)
    w = 0.5e-7
    z = 1e7 + (p[:, 2] - 3.0)                            # a model about 2 deep at 1e7
    # the same directions x/z, y/z through a window 2 w wide
    p = np.stack([p[:, 0] / p[:, 2] * 2 * w * z, p[:, 1] / p[:, 2] * 2 * w * z, z], axis=1)
    return Case("far, z = 1e7", "a model of size about 1 at z = 1e7 through a window 1e-7 "
                "wide (x/z about 1e-7), partly outside it", p, e,
                View(xmin=-w, xmax=w, ymin=-w, ymax=w))


def _huge() -> Case:
    rng = np.random.default_rng(8)
    p, e = _spread(rng, 150, 300)
    return Case("huge, 1e200", "a model with coordinates near 1e200, partly outside the "
                "window: a product of two coordinates overflows", p * 1e200, e, View())


def _tiny() -> Case:
    rng = np.random.default_rng(9)
    p, e = _spread(rng, 150, 300)
    return Case("tiny, 1e-200", "a model with coordinates near 1e-200 (near = 1e-210), partly "
                "outside the window: a product of two coordinates underflows to 0",
                p * 1e-200, e, View(near=1e-210))


def _off_centre() -> Case:
    rng = np.random.default_rng(10)
    view = View(xmin=1.3, xmax=1.7, ymin=-1.1, ymax=-0.7)
    n = 150
    z = rng.uniform(1.0, 5.0, n)
    p = np.stack([rng.uniform(1.15, 1.85, n) * z, rng.uniform(-1.25, -0.55, n) * z, z], axis=1)
    return Case("an off-centre window", "the window x 1.3 .. 1.7, y -1.1 .. -0.7 (not around "
                "the axis, bounds not powers of two), edges partly outside it", p,
                _random_edges(rng, n, 300), view)


def _near_aperture() -> Case:
    rng = np.random.default_rng(11)
    near = 0.01
    view = View(xmin=0.95, xmax=1.05, ymin=-0.05, ymax=0.05, near=near)
    rows: list[np.ndarray] = []
    while len(rows) < 300:
        q = np.array([rng.uniform(0.95, 1.05) * near, rng.uniform(-0.05, 0.05) * near, near])
        d = rng.normal(size=3)
        d[2] = abs(d[2]) + 0.2
        a, b = q - d * rng.uniform(0.5, 4), q + d * rng.uniform(0.5, 4)
        if np.abs(np.r_[a, b]).max() <= 10:
            rows += [a, b]
    p = np.array(rows)
    return Case("long edges clipped at the near plane, 0.1-wide window",
                "edges up to 20 long (coordinates within 10) crossing the near plane z = 0.01 "
                "inside the window x 0.95 .. 1.05: 1/z and the narrow window magnify every "
                "rounding of the clipped end about 1e5 times", p, _pairs(p), view)


def _zero_length() -> Case:
    view = View()
    spots = np.array([[0.1, 0.2, 1.0], [-0.5, 0.25, 1.0], [0.5, 0.5, 2.0],   # in view, corner
                      [0.0, 0.0, 0.001], [3.0, 0.0, 1.0], [0.1, 0.1, -1.0]])
    p = np.repeat(spots, 2, axis=0)
    return Case("a zero-length edge", "edges between two vertices at the same place: in "
                "view, on the window's edge and corner, on the near plane, beside the window, "
                "behind the eye; none has a visible part of positive length", p, _pairs(p),
                view)


def _empty() -> Case:
    return Case("an empty model", "no vertices and no edges", np.zeros((0, 3)),
                np.zeros((0, 2), dtype=np.int64), View())


def _random() -> Case:
    rng = np.random.default_rng(12)
    n = RANDOM_EDGES // 2
    p = rng.uniform(-10, 10, (n, 3))
    p[:, 2] = rng.uniform(-2, 10, n)
    e = _random_edges(rng, n, RANDOM_EDGES)
    sample = np.sort(rng.choice(RANDOM_EDGES, RANDOM_SAMPLE, replace=False))
    return Case("1e5 random edges, for time", f"{RANDOM_EDGES:,} edges with coordinates in "
                "-10 .. 10 crossing every plane and the eye", p, e, View(), sample)


#: the cases' names, in the order they are run and reported (written out, so that
#: importing the core builds no case)
CASE_NAMES = ("the book's cube", "behind the eye", "crossing z = 0", "through the eye",
              "on the near plane", "an edge in a side plane", "nearly in a side plane",
              "far, z = 1e7", "huge, 1e200", "tiny, 1e-200", "an off-centre window",
              "long edges clipped at the near plane, 0.1-wide window", "a zero-length edge",
              "an empty model", "1e5 random edges, for time")

MAKERS = (_book_cube, _behind, _crossing, _through_eye, _near_plane, _side_plane,
          _nearly_side_plane, _far, _huge, _tiny, _off_centre, _near_aperture, _zero_length,
          _empty, _random)


def cases() -> tuple[Case, ...]:
    out = []
    for make in MAKERS:
        c = make()
        v = np.ascontiguousarray(c.vertices, dtype=np.float64)
        e = np.ascontiguousarray(c.edges, dtype=np.int64).reshape(-1, 2)
        v.setflags(write=False)
        e.setflags(write=False)
        out.append(Case(c.name, c.about, v, e, c.view, c.sample))
    if tuple(c.name for c in out) != CASE_NAMES:
        raise RuntimeError("checkcases: CASE_NAMES and the cases disagree")
    return tuple(out)

