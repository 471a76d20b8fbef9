"""Model files: load_model, save_model and ModelFormatError.

    m = load_model("models/cube.durer")     # .durer/.txt (tagged), .obj, .off, .ply
    save_model(m, "copy.durer")             # the tagged format, written atomically

Each reader turns bytes into plain arrays and checks them line by line; only then
is the Model built, so a call returns a complete, valid Model or raises.
"""

from __future__ import annotations

import errno
import os

from . import obj, off, ply, tagged
from .atomic import replacing
from .common import make_model, parse_decimal
from .errors import ModelFormatError

#: extension -> parse(data: bytes, path) -> (vertices, edges, faces, name)
READERS = {".durer": tagged.parse, ".txt": tagged.parse, ".obj": obj.parse,
           ".off": off.parse, ".ply": ply.parse}
#: What load_model reads (any case) and what save_model writes (the tagged format).
MODEL_SUFFIXES = tuple(READERS)
SAVE_SUFFIXES = (".durer", ".txt")

__all__ = ["MODEL_SUFFIXES", "SAVE_SUFFIXES", "ModelFormatError", "load_model",
           "parse_bytes", "parse_decimal", "replacing", "save_model"]


def _extension(path) -> str:
    return os.path.splitext(os.fspath(path))[1].lower()


def parse_bytes(data: bytes, ext: str, path="<bytes>"):
    """The Model that a file with extension `ext` (".obj", ...) and content `data`
    holds; `path` is only used in messages."""
    reader = READERS.get(ext.lower())
    if reader is None:
        known = ", ".join(READERS)
        raise ModelFormatError(path, None, f"unknown model file extension {ext or '(none)'!r} "
                                           f"(expected one of {known})")
    if ext.lower() != ".ply" and (data[:2] in (b"\xff\xfe", b"\xfe\xff") or _utf16_text(data)):
        # what Notepad's "Unicode" saves: every other byte is NUL
        raise ModelFormatError(path, 1, "the file is UTF-16 text (expected UTF-8 or ASCII: "
                                        "save it again as UTF-8)")
    vertices, edges, faces, name = reader(data, path)
    return make_model(path, vertices, edges, faces, name)


def _utf16_text(data: bytes) -> bool:
    """Two characters of UTF-16 without a BOM: NUL at every other byte."""
    if len(data) < 4:
        return False
    nul = [b == 0 for b in data[:4]]
    return nul in ([False, True, False, True], [True, False, True, False])


def load_model(path):
    """Read a Model from `path`; the format is chosen by the extension.

    Malformed content raises ModelFormatError (a ValueError) naming the line;
    a missing file, a directory or no permission raise the usual OSError.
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
    return parse_bytes(data, ext, path_s)


def save_model(model, path) -> None:
    """Write `model` in the tagged format to `path` (.durer or .txt).

    The file is written next to its destination and renamed into place, so a save
    that fails (disk full, a bad name) leaves any old file as it was.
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
