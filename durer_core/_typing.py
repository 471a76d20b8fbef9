"""The names the core's annotations share: what a progress callback, a path, a scene
and an array-like argument are."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, TypeAlias

from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from .model import Model

#: progress(done, total): False stops the call (it raises Cancelled); None for none
Progress: TypeAlias = Callable[[int, int], "bool | None"] | None
#: a file's name, as open() takes it
PathLike: TypeAlias = str | os.PathLike[str]
#: a scene: one Model, or a sequence of them drawn together
Models: TypeAlias = "Model | Sequence[Model]"

__all__ = ["ArrayLike", "Models", "PathLike", "Progress"]
