"""Messages for people, shared by the window and the command line (no Qt here)."""

from __future__ import annotations

import os


def describe_file_error(path: str, e: BaseException) -> str:
    """One message naming the file (and the line, when the loader knows): an OSError
    as "path: No such file or directory", anything else as its text, prefixed with
    the path unless the text already names the file."""
    if isinstance(e, OSError):
        return f"{path}: {e.strerror or e}"
    text = str(e)
    return text if os.path.basename(path) in text else f"{path}: {text}"


def format_offset(offset) -> str:
    """A placement translation as people read it: "(+0, +0, +1.75)"."""
    return "(" + ", ".join(f"{float(v):+.3g}" for v in offset) + ")"
