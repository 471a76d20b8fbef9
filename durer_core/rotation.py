"""The accumulated rotation of the test bed's Rotate button (Exercise 3.7).

The state is one float64 matrix, pre-multiplied by each step and kept orthonormal.
Every displayed pose is computed from the loaded model, never by rotating rotated
coordinates, so errors do not pile up in the vertices.
"""

from __future__ import annotations

import numpy as np

from .model import Model, plane_rotation

PLANES = ("xy", "yz", "xz")


class Rotation:
    """matrix : (3, 3) float64, orthonormal; the composition of all steps so far."""

    def __init__(self):
        self.reset()

    def reset(self) -> None:
        self.matrix = np.eye(3)
        # steps taken, per (plane, step): totals stay exact multiples of each step
        self._counts: dict[tuple[str, float], int] = {}

    def step(self, plane: str, angle: float, count: int = 1) -> None:
        """Rotate by `angle` in `plane`, `count` times (a negative count turns back),
        exactly as `count` clicks would."""
        count = int(count)
        r = plane_rotation(plane, angle if count >= 0 else -angle)
        m = self.matrix
        for _ in range(abs(count)):
            m = _orthonormalize(r @ m)
        self.matrix = m
        key = (plane, float(angle))
        self._counts[key] = self._counts.get(key, 0) + count

    def total(self, plane: str) -> float:
        """The sum of the angles stepped in `plane`, in radians."""
        return float(sum(a * n for (p, a), n in self._counts.items() if p == plane))

    def is_identity(self) -> bool:
        return bool(np.array_equal(self.matrix, np.eye(3)))

    def describe(self) -> str:
        """For people: "xy +0.350 rad", "none", or several planes joined by commas."""
        parts = [f"{p} {self.total(p):+.3f} rad" for p in PLANES
                 if any(pp == p and n for (pp, _), n in self._counts.items())]
        return ", ".join(parts) if parts else "none"

    def apply(self, model: Model) -> Model:
        """The model rotated about its own bounding-box centre, in the room's axes."""
        if self.is_identity():
            return model
        return model.transformed(self.matrix)


def _orthonormalize(m: np.ndarray) -> np.ndarray:
    """One Newton step toward the nearest rotation (polar decomposition): enough to
    cancel the rounding a single step adds."""
    return 1.5 * m - 0.5 * m @ m.T @ m
