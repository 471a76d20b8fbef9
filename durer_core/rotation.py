"""The accumulated rotation of the test bed's Rotate button (Exercise 3.7).

The state is one float64 matrix, pre-multiplied by each step and kept orthonormal.
Every displayed pose is computed from the loaded model, never by rotating rotated
coordinates, so errors do not pile up in the vertices.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
from numpy.typing import ArrayLike

from .model import PLANES, Model, plane_rotation


class Rotation:
    """matrix : (3, 3) float64, orthonormal; the composition of all steps so far."""

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        self.matrix = np.eye(3)
        # steps taken, per (plane, step): totals stay exact multiples of each step
        self._counts: dict[tuple[str, float], int] = {}

    def step(self, plane: str, angle: float, count: int = 1) -> None:
        """Rotate by `angle` in `plane`, `count` times (a negative count turns back),
        exactly as `count` clicks would."""
        if int(count) != count:
            raise ValueError(f"count must be a whole number of steps, got {count!r}")
        count = int(count)
        r = plane_rotation(plane, angle if count >= 0 else -angle)
        m = self.matrix
        for _ in range(abs(count)):
            m = _orthonormalize(r @ m)
        self.matrix = m
        key = (plane, float(angle))
        self._counts[key] = self._counts.get(key, 0) + count

    def steps(self) -> tuple:
        """The steps taken, ((plane, angle), count) each, as from_steps takes them."""
        return tuple(self._counts.items())

    @classmethod
    def from_steps(cls, matrix: ArrayLike, 
                   steps: Iterable[tuple[tuple[str, float], int]] = ()) -> "Rotation":
        """A Rotation whose matrix is `matrix` (3, 3) and whose steps are `steps`
        (as steps() gives them): a snapshot made live again."""
        r = cls()
        r.matrix = np.array(matrix, dtype=np.float64)
        r._counts = {(str(p), float(a)): int(n) for (p, a), n in steps}
        return r

    def total(self, plane: str) -> float:
        """The sum of the angles stepped in `plane`, in radians."""
        return float(sum(a * n for (p, a), n in self._counts.items() if p == plane))

    def is_identity(self) -> bool:
        return bool(np.array_equal(self.matrix, np.eye(3)))

    def net(self) -> tuple[float, np.ndarray]:
        """(angle in [0, pi], unit axis (3,)) of the accumulated matrix: the one turn
        that gives the same pose (axis (0, 0, 1) for the identity)."""
        m = self.matrix
        c = float(np.clip((np.trace(m) - 1) / 2, -1.0, 1.0))
        axis = np.array([m[2, 1] - m[1, 2], m[0, 2] - m[2, 0], m[1, 0] - m[0, 1]])
        s = float(np.linalg.norm(axis))
        angle = float(np.arctan2(s / 2, c))
        if s > 1e-12:
            return angle, axis / s
        if c > 0:                                 # no turn at all
            return 0.0, np.array([0.0, 0.0, 1.0])
        # a half turn: the axis is the column of m + I with the largest norm
        b = m + np.eye(3)
        k = int(np.argmax(np.linalg.norm(b, axis=0)))
        return float(np.pi), b[:, k] / np.linalg.norm(b[:, k])

    def describe(self) -> str:
        """For people: "none", "xy +0.350 rad", or, when the per-plane sums do not
        tell the pose (turns in several planes do not commute, or more than a full
        turn), those sums and the net turn: "xy +0.100, yz -0.050 rad; net 0.112 rad
        about (0.45, -0.89, 0.00)"."""
        used = [p for p in PLANES if any(pp == p and n for (pp, _), n in self._counts.items())]
        if not used:
            return "none"
        sums = ", ".join(f"{p} {self.total(p):+.3f}" for p in used) + " rad"
        if len(used) == 1 and abs(self.total(used[0])) <= np.pi:
            return sums
        angle, axis = self.net()
        ax = ", ".join(f"{a:.2f}" for a in axis + 0.0)
        return f"{sums}; net {angle:.3f} rad about ({ax})"

    def apply(self, model: Model, center: ArrayLike | None = None) -> Model:
        """The model rotated about `center` : (3,) (default: its own bounding-box
        centre; a scene of several models turns about theirs together), in the room's
        axes."""
        if self.is_identity():
            return model
        return model.transformed(self.matrix, center)


def _orthonormalize(m: np.ndarray) -> np.ndarray:
    """One Newton step toward the nearest rotation (polar decomposition): enough to
    cancel the rounding a single step adds."""
    return 1.5 * m - 0.5 * m @ m.T @ m
