"""Scenes for the render benchmarks, made from a seed (nothing big is committed)."""

import numpy as np


def inside_scene(m: int, seed: int = 0):
    """(vertices (m//3, 3), edges (m, 2)): a mesh-like scene, ~99 % of edges inside."""
    rng = np.random.default_rng(seed)
    n = max(m // 3, 2)
    z = rng.uniform(2.0, 4.0, n)
    x = rng.uniform(-0.49, 0.49, n) * z
    y = rng.uniform(-0.49, 0.49, n) * z
    v = np.stack([x, y, z], axis=1)
    # 1 % of the vertices stray outside, so some edges are clipped or dropped
    stray = rng.random(n) < 0.01
    v[stray, 0] *= 3.0
    a = rng.integers(0, n, m)
    b = (a + rng.integers(1, n, m)) % n          # never a self-loop
    return v, np.stack([a, b], axis=1)


def grid_scene(m: int, seed: int = 0):
    """(vertices, edges): models/generate.py's wavy grid, in mesh order (each edge joins
    neighbours, so the gathers run through memory in order), wholly in view."""
    import os
    import sys
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(
        __file__))), "models"))
    import generate
    g = generate.grid(m, seed)
    return np.array(g.vertices), np.array(g.edges)


def straddle_scene(m: int, seed: int = 0):
    """(vertices (2m, 3), edges (m, 2)): every edge has one end inside the view
    volume and the other outside one of its planes (the sides, the near plane)."""
    rng = np.random.default_rng(seed)
    z = rng.uniform(1.0, 5.0, m)
    inner = np.stack([rng.uniform(-0.4, 0.4, m) * z, rng.uniform(-0.4, 0.4, m) * z, z], 1)
    outer = inner.copy()
    side = rng.integers(0, 5, m)
    push = rng.uniform(1.5, 3.0, m)
    outer[side == 0, 0] = 0.5 * z[side == 0] * push[side == 0]
    outer[side == 1, 0] = -0.5 * z[side == 1] * push[side == 1]
    outer[side == 2, 1] = 0.5 * z[side == 2] * push[side == 2]
    outer[side == 3, 1] = -0.5 * z[side == 3] * push[side == 3]
    outer[side == 4, 2] = -z[side == 4]                           # behind the eye
    v = np.empty((2 * m, 3))
    v[0::2], v[1::2] = inner, outer
    e = np.arange(2 * m).reshape(m, 2)
    return v, e


def random_scene(m: int, seed: int = 0):
    """(vertices, edges): coordinates in [-10, 10]^3, crossing every plane and the eye."""
    rng = np.random.default_rng(seed)
    n = max(m // 2, 2)
    v = rng.uniform(-10, 10, (n, 3))
    v[:, 2] = rng.uniform(-2, 10, n)
    a = rng.integers(0, n, m)
    b = (a + rng.integers(1, n, m)) % n
    return v, np.stack([a, b], axis=1)


def near_aperture_scene(pairs: int, seed: int = 7, view_x=(0.95, 1.05), view_y=(-0.05, 0.05),
                        near: float = 0.001):
    """(vertices (2 pairs, 3), edges (pairs, 2)): long edges (coordinates within 10)
    that cross the near plane inside the window's aperture, the hardest case of
    float64's 1e-9 mm contract."""
    rng = np.random.default_rng(seed)
    rows = []
    while len(rows) < 2 * pairs:
        q = np.array([rng.uniform(*view_x) * near, rng.uniform(*view_y) * near, near])
        d = rng.normal(size=3)
        d[2] = abs(d[2]) + 0.2
        a, b = q - d * rng.uniform(0.5, 4), q + d * rng.uniform(0.5, 4)
        if np.abs(np.r_[a, b]).max() <= 10:
            rows += [a, b]
    v = np.array(rows)
    return v, np.arange(len(v)).reshape(-1, 2)
