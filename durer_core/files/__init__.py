"""Model files: load_model, load_model_with_notes, save_model, ModelFormatError
and FileNote.

    m = load_model("models/cube.durer")     # .durer/.txt (tagged), .obj, .off, .ply
    m, notes = load_model_with_notes("x.ply")   # and what was tolerated, as FileNotes
    save_model(m, "copy.durer")             # the tagged format, written atomically

Each reader turns bytes into plain arrays and checks them line by line; only then
is the Model built, so a call returns a complete, valid Model or raises.
"""

from __future__ import annotations

import errno
import os

from .._typing import PathLike, Progress
from ..model import Model
from . import obj, off, ply, tagged
from .atomic import replacing
from .common import Reading, make_model, parse_decimal
from .errors import FileNote, ModelFormatError

#: extension -> parse(data: bytes, path, reading=None) -> (vertices, edges, faces, name),
#: with the notes and progress calls going to `reading` (a common.Reading)
READERS = {".durer": tagged.parse, ".txt": tagged.parse, ".obj": obj.parse,
           ".off": off.parse, ".ply": ply.parse}
#: What load_model reads (any case): the tagged format, OBJ, OFF and PLY.
MODEL_SUFFIXES = tuple(READERS)
#: What save_model writes: the tagged format.
SAVE_SUFFIXES = (".durer", ".txt")

__all__ = ["MODEL_SUFFIXES", "SAVE_SUFFIXES", "FileNote", "ModelFormatError", "Reading",
           "load_model", "load_model_with_notes", "parse_bytes", "parse_decimal", "replacing", "save_model"]


def _extension(path: PathLike) -> str:
    return os.path.splitext(os.fspath(path))[1].lower()


def parse_bytes(data: bytes, ext: str, path: str = "<bytes>", reading: Reading | None = None) -> Model:
    """The Model that a file with extension `ext` (".obj", ...) and content `data`
    holds; `path` is only used in messages.  Notes and progress calls go to
    `reading` when one is given."""
    reader = READERS.get(ext.lower())
    if reader is None:
        known = ", ".join(READERS)
        raise ModelFormatError(path, None, f"unknown model file extension {ext or '(none)'!r} "
                                           f"(expected one of {known})")
    if reading is None:
        reading = Reading(path, len(data))
    reading.step(0)
    data = _utf8(data, ext.lower(), path, reading)
    vertices, edges, faces, name = reader(data, path, reading)
    model = make_model(path, vertices, edges, faces, name)
    reading.step(reading.total)
    return model


def _utf8(data: bytes, ext: str, path: PathLike, reading: Reading) -> bytes:
    """UTF-16 text with a byte-order mark (what Notepad's "Unicode" saves) as UTF-8,
    with a note; UTF-16 without a mark cannot be told from binary, and is refused."""
    if data[:2] in (b"\xff\xfe", b"\xfe\xff"):
        try:
            text = data.decode("utf-16")
        except UnicodeDecodeError as e:
            raise ModelFormatError(path, 1, f"the file starts with a UTF-16 byte-order mark but "
                                            f"is not UTF-16 text ({e.reason}; expected UTF-8 "
                                            f"or ASCII: save it again as UTF-8)") from None
        reading.note(None, "the file is UTF-16 text (it starts with a byte-order mark): "
                           "decoded as such; most other programs want it saved as UTF-8")
        return text.encode("utf-8", "surrogatepass")
    if ext != ".ply" and _utf16_text(data):
        # every other byte is NUL
        raise ModelFormatError(path, 1, "the file is UTF-16 text without a byte-order mark "
                                        "(expected UTF-8 or ASCII: save it again as UTF-8)")
    return data


def _utf16_text(data: bytes) -> bool:
    """Two characters of UTF-16 without a BOM: NUL at every other byte."""
    if len(data) < 4:
        return False
    nul = [b == 0 for b in data[:4]]
    return nul in ([False, True, False, True], [True, False, True, False])


def load_model(path: PathLike, progress: Progress = None) -> Model:
    """Read a Model from a file; the format is chosen by the extension.

    Parameters
    ----------
    path : str or os.PathLike
        .durer or .txt (the tagged format), .obj, .off or .ply, in any case.
    progress : callable, optional
        ``progress(done, total) -> bool | None``, called now and then with the bytes
        read so far; returning False stops it with `Cancelled`.

    Returns
    -------
    Model

    Raises
    ------
    ModelFormatError
        A ValueError naming the file and line, for malformed content.
    OSError
        For a missing file, a directory, no permission.
    Cancelled
        When `progress` returned False.

    Examples
    --------
    >>> import durer_core as dc
    >>> dc.load_model("models/cube.durer")
    Model(name='cube', vertices=8, edges=12, faces=6)
    """
    return load_model_with_notes(path, progress)[0]


def load_model_with_notes(path: PathLike, progress: Progress = None) -> tuple[Model, list[FileNote]]:
    """Read a Model as `load_model` does, and say what was tolerated.

    Parameters
    ----------
    path : str or os.PathLike
    progress : callable, optional
        As for `load_model`.

    Returns
    -------
    model : Model
    notes : list of FileNote
        One for each kind of thing the file holds that was tolerated (a two-vertex
        OBJ face, rows beyond the PLY header's counts, UTF-16 text, ...), in file
        order.

    Raises
    ------
    ModelFormatError, OSError, Cancelled
        As `load_model`.
    """
    path_s = os.fspath(path)
    if isinstance(path_s, bytes):
        path_s = os.fsdecode(path_s)
    ext = _extension(path_s)
    if ext not in READERS:
        # a mistyped name or a folder is an OSError first, as for any file
        if os.path.isdir(path_s):
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), path_s)
        os.stat(path_s)
        parse_bytes(b"", ext, path_s)          # raises, naming the known extensions
    with open(path_s, "rb") as f:
        data = f.read()
    reading = Reading(path_s, len(data), progress)
    model = parse_bytes(data, ext, path_s, reading)
    return model, sorted(reading.notes, key=lambda n: (n.line is not None, n.line or 0))


def save_model(model: Model, path: PathLike) -> None:
    """Write a model in the tagged format, atomically.

    The file is written next to its destination and renamed into place (see
    `replacing`), so a save that fails (disk full, a bad name) leaves any old file
    as it was.

    Parameters
    ----------
    model : Model
        At least one vertex (load_model would refuse an empty one).
    path : str or os.PathLike
        Ending in .durer or .txt.

    Raises
    ------
    ValueError
        For another extension, or a model with no vertices.
    OSError
        When the file cannot be written.
    """
    path_s = os.fspath(path)
    if isinstance(path_s, bytes):
        path_s = os.fsdecode(path_s)
    ext = _extension(path_s)
    if ext not in SAVE_SUFFIXES:
        raise ValueError(f"models are saved in the tagged Dürer format, so the file name must "
                         f"end in .durer or .txt (got {os.path.basename(path_s)!r})")
    if len(model.vertices) == 0:
        raise ValueError("a model with no vertices cannot be saved (load_model would refuse it)")
    data = tagged.write(model)
    with replacing(path_s, ".tmp") as tmp:
        with open(tmp, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
