"""ModelFormatError, what load_model raises for malformed content, and FileNote,
what load_model_with_notes reports for content it read but had to tolerate."""

from __future__ import annotations

from dataclasses import dataclass

from .._typing import PathLike


def _where(path: str, line: int | None) -> str:
    return path if line is None else f"{path}:{line}"


class ModelFormatError(ValueError):
    """A model file's content is malformed.

    path   : the file name as given to load_model (str)
    line   : 1-based line number, or None where no line applies (binary PLY data,
             an unknown extension, a file that is empty)
    reason : the message without the "path:line: " prefix

    str(error) reads "path:line: what is wrong (what was expected)", the form that
    compilers use, so that editors and terminals can jump to the line.
    """

    def __init__(self, path: PathLike, line: int | None, reason: str) -> None:
        self.path = str(path)
        self.line = line
        self.reason = reason
        super().__init__(f"{_where(self.path, line)}: {reason}")

    def __reduce__(self):
        # Exceptions are pickled through their args; ours has three.
        return (type(self), (self.path, self.line, self.reason))


@dataclass(frozen=True)
class FileNote:
    """Something in a file that was read although its format's description, or a
    strict reader, would not have it (a two-vertex OBJ face, UTF-16 text, ...).

    path    : the file name as given to load_model_with_notes (str)
    line    : 1-based line number, or None where no line applies
    message : what was tolerated and how it was read

    str(note) reads "path:line: message", like a ModelFormatError.
    """
    path: str
    line: int | None
    message: str

    def __str__(self) -> str:
        return f"{_where(self.path, self.line)}: {self.message}"
