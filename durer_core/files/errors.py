"""ModelFormatError: what load_model raises for any malformed content."""

from __future__ import annotations


class ModelFormatError(ValueError):
    """A model file's content is malformed.

    path   : the file name as given to load_model (str)
    line   : 1-based line number, or None where no line applies (binary PLY data,
             an unknown extension, a file that is empty)
    reason : the message without the "path:line: " prefix

    str(error) reads "path:line: what is wrong (what was expected)", the form that
    compilers use, so that editors and terminals can jump to the line.
    """

    def __init__(self, path, line: int | None, reason: str):
        self.path = str(path)
        self.line = line
        self.reason = reason
        where = self.path if line is None else f"{self.path}:{line}"
        super().__init__(f"{where}: {reason}")

    def __reduce__(self):
        # Exceptions are pickled through their args; ours has three.
        return (type(self), (self.path, self.line, self.reason))
