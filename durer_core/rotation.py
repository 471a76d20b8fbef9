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
    """The Rotate button's accumulated turn (Exercise 3.7), kept in float64.

    Each step pre-multiplies one matrix, which is re-orthonormalized every time; the
    pose shown is always ``loaded.transformed(matrix)``, never a rotation of rotated
    coordinates.

    Attributes
    ----------
    matrix : (3, 3) float64
        Orthonormal: the composition of all steps so far.
    """

    def __init__(self) -> None:
        self.reset()

    def reset(self) -> None:
        """Back to no turn at all: the identity, and no steps."""
        self.matrix = np.eye(3)
        # steps taken, per (plane, step): totals stay exact multiples of each step
        self._counts: dict[tuple[str, float], int] = {}

    def step(self, plane: str, angle: float, count: int = 1) -> None:
        """Turn by `angle` in `plane`, `count` times, exactly as `count` clicks would.

        Parameters
        ----------
        plane : {"xy", "yz", "xz"}
        angle : float
            Radians.
        count : int
            A negative count turns back.

        Raises
        ------
        ValueError
            For a count that is not whole, a plane not in PLANES, an angle not finite.
        """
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
        """The steps taken, as `from_steps` takes them.

        Returns
        -------
        tuple of ((str, float), int)
            ((plane, angle), count) for each distinct step.
        """
        return tuple(self._counts.items())

    @classmethod
    def from_steps(cls, matrix: ArrayLike, 
                   steps: Iterable[tuple[tuple[str, float], int]] = ()) -> "Rotation":
        """A snapshot made live again.

        Parameters
        ----------
        matrix : (3, 3) array-like
        steps : iterable of ((str, float), int)
            As `steps` gives them.

        Returns
        -------
        Rotation
        """
        r = cls()
        r.matrix = np.array(matrix, dtype=np.float64)
        r._counts = {(str(p), float(a)): int(n) for (p, a), n in steps}
        return r

    def total(self, plane: str) -> float:
        """The sum of the angles stepped in `plane`.

        Parameters
        ----------
        plane : str
            One of PLANES.

        Returns
        -------
        float
            Radians; 0.0 for a plane never stepped.
        """
        return float(sum(a * n for (p, a), n in self._counts.items() if p == plane))

    def is_identity(self) -> bool:
        """Whether the matrix is exactly the identity (no step, or none left).

        Returns
        -------
        bool
        """
        return bool(np.array_equal(self.matrix, np.eye(3)))

    def net(self) -> tuple[float, np.ndarray]:
        """The one turn that gives the same pose.

        Returns
        -------
        angle : float
            Radians, in [0, pi].
        axis : (3,) float64
            A unit vector; (0, 0, 1) for the identity.
        """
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
        """The turn for people: "none", "xy +0.350 rad", or sums and the net turn.

        Returns
        -------
        str
            The per-plane sums; where they do not tell the pose (turns in several
            planes, which do not commute, or one sum beyond +-pi), the net turn too:
            "xy +0.100, yz -0.050 rad; net 0.112 rad about (0.45, -0.89, 0.00)".
        """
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
        """The model turned by the matrix about a centre.

        Parameters
        ----------
        model : Model
        center : (3,) array-like, optional
            Default the model's own bounding-box centre; a scene of several models
            turns about theirs together (`scene_center`).

        Returns
        -------
        Model
            `model` itself when the turn is the identity.
        """
        if self.is_identity():
            return model
        return model.transformed(self.matrix, center)


def _orthonormalize(m: np.ndarray) -> np.ndarray:
    """One Newton step toward the nearest rotation (polar decomposition): enough to
    cancel the rounding a single step adds."""
    return 1.5 * m - 0.5 * m @ m.T @ m
