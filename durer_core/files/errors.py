"""ModelFormatError, what load_model raises for malformed content, and FileNote,
what load_model_with_notes reports for content it read but had to tolerate."""

from __future__ import annotations

from dataclasses import dataclass

from .._typing import PathLike


def _where(path: str, line: int | None) -> str:
    return path if line is None else f"{path}:{line}"


class ModelFormatError(ValueError):
    """A model file's content is malformed: what is wrong, and where.

    ``str(error)`` reads "path:line: what is wrong (what was expected)", the form
    compilers use, so that editors and terminals can jump to the line.

    Parameters
    ----------
    path : str
        The file name as given to load_model.
    line : int or None
        1-based line number, or None where no line applies (binary PLY data, an
        unknown extension, a file that is empty).
    reason : str
        The message without the "path:line: " prefix.
    """

    def __init__(self, path: PathLike, line: int | None, reason: str) -> None:
        self.path = str(path)
        self.line = line
        self.reason = reason
        super().__init__(f"{_where(self.path, line)}: {reason}")

    def __reduce__(self) -> tuple[type[ModelFormatError], tuple[str, int | None, str]]:
        # Exceptions are pickled through their args; ours has three.
        return (type(self), (self.path, self.line, self.reason))


@dataclass(frozen=True)
class FileNote:
    """Something a file holds that was read although a strict reader would refuse it.

    For example a two-vertex OBJ face, or UTF-16 text.  ``str(note)`` reads
    "path:line: message", like a ModelFormatError.

    Attributes
    ----------
    path : str
        The file name as given to load_model_with_notes.
    line : int or None
        1-based line number, or None where no line applies.
    message : str
        What was tolerated and how it was read.
    """
    path: str
    line: int | None
    message: str

    def __str__(self) -> str:
        return f"{_where(self.path, self.line)}: {self.message}"
