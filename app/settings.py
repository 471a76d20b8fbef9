"""The user's preferences, in one INI file on every platform.

An explicit IniFormat (rather than the platform's native store) lets tests move the
whole store to a temporary folder with QSettings.setPath(IniFormat, UserScope, dir).

Every display option and its numbers are saved under their rows' preference keys
(app/components/options.py); the others are the recent files, the folders, Keep file
coordinates, the Rotate plane and step and the window's geometry.  Every one is
checked when read: a value that is not one (`show_dots=maybe`, `plane=up`,
`geometry=hello`) gives its default, read_start() lists its key, and repair() takes it
out of the file, so a bad file never stops a start.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, replace

from PySide6.QtCore import QSettings

import durer_core as dc

from .components import options as opts
from .components.viewstate import DEFAULT_STEP, MAX_STEP, MIN_STEP

ORGANIZATION = "durer"
APPLICATION = "durer"
MAX_RECENT = 8


def settings() -> QSettings:
    return QSettings(QSettings.Format.IniFormat, QSettings.Scope.UserScope,
                     ORGANIZATION, APPLICATION)


def _str_list(value) -> list[str]:
    # QSettings gives back a str for a one-element list and None for an empty one
    if value is None:
        return []
    if isinstance(value, str):
        return [value] if value else []
    return [str(v) for v in value if v]


def _recent(value) -> list[str]:
    """The recent files' list as saved, or ValueError when it is not one: absolute
    paths, at most MAX_RECENT of them."""
    if value is not None and not isinstance(value, (str, list, tuple)):
        raise ValueError(f"not a list of files: {value!r}")
    if isinstance(value, (list, tuple)) and not all(isinstance(v, str) for v in value):
        raise ValueError(f"not a list of files: {value!r}")
    files = _str_list(value)
    if len(files) > MAX_RECENT or not all(os.path.isabs(f) for f in files):
        raise ValueError(f"not a list of at most {MAX_RECENT} files: {value!r}")
    return files


def recent_files() -> list[str]:
    try:
        return _recent(settings().value("recent"))
    except ValueError:
        return []


def add_recent_file(path: str) -> list[str]:
    path = os.path.abspath(path)
    files = [path] + [p for p in recent_files() if p != path]
    files = files[:MAX_RECENT]
    settings().setValue("recent", files)
    return files


def clear_recent_files() -> None:
    settings().remove("recent")


def last_folder() -> str:
    folder = settings().value("last_folder", "")
    return folder if isinstance(folder, str) and os.path.isdir(folder) else os.getcwd()


def _folder(value) -> str:
    """A folder as saved (one that is gone since is not an error: Open starts in the
    current folder then), or ValueError when it is not a path at all."""
    if not isinstance(value, str):
        raise ValueError(f"not a folder: {value!r}")
    return value


def set_last_folder(path: str) -> None:
    settings().setValue("last_folder", os.path.dirname(os.path.abspath(path)))


def get_bool(key: str, default: bool = False) -> bool:
    """A saved on/off preference ("true"/"false" in the INI file); `default` when it
    is missing or not one."""
    try:
        return opts.parse_bool(settings().value(key, default))
    except ValueError:
        return default


def keep_file_coordinates() -> bool:
    """View > Keep file coordinates, as the user left it."""
    return get_bool("keep_file_coordinates")


def set_bool(key: str, value: bool) -> None:
    settings().setValue(key, bool(value))


def folder(key: str) -> str:
    """A remembered folder ("export_folder", "save_folder"), else the last folder."""
    value = settings().value(key, "")
    return value if isinstance(value, str) and os.path.isdir(value) else last_folder()


def set_folder(key: str, path: str) -> None:
    settings().setValue(key, os.path.dirname(os.path.abspath(path)))


def _plane(value) -> str:
    if value not in dc.PLANES:
        raise ValueError(f"not a plane: {value!r}")
    return value


def _step(value) -> float:
    try:
        step = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"not a step: {value!r}") from None
    if not (math.isfinite(step) and MIN_STEP <= step <= MAX_STEP):
        raise ValueError(f"not a step from {MIN_STEP} to 2π: {value!r}")
    return step


#: The preferences outside the table: key -> the check of what is read.
OTHERS = {"keep_file_coordinates": opts.parse_bool, "plane": _plane, "step": _step,
          "recent": _recent, "last_folder": _folder, "save_folder": _folder,
          "export_folder": _folder}


@dataclass(frozen=True)
class Start:
    """What a window starts with: the Choices, Keep file coordinates, the Rotate plane
    and step as saved, and the preference keys that were not readable (given their
    defaults here), in the file's order."""
    choices: opts.Choices
    keep_file_coordinates: bool = False
    plane: str = "xy"
    step: float = DEFAULT_STEP
    reset: tuple = ()


def read_start() -> Start:
    """Every preference checked (see the module's docstring); never raises."""
    s = settings()
    reset = []

    def read(key, check, default):
        if not s.contains(key):
            return default
        try:
            return check(s.value(key))
        except (TypeError, ValueError):
            reset.append(key)
            return default

    values = {}
    rows: tuple[opts.Option | opts.Setting, ...] = (*opts.OPTIONS, *opts.SETTINGS)
    for row in rows:
        if row.pref_key:
            values[row.key] = read(row.pref_key, row.parse, row.default)
    others = {key: read(key, check, None) for key, check in OTHERS.items()}
    return Start(replace(opts.Choices(), **values),
                 bool(others["keep_file_coordinates"]), others["plane"] or "xy",
                 DEFAULT_STEP if others["step"] is None else others["step"], tuple(reset))


def repair(keys) -> None:
    """Take the unreadable preferences `keys` out of the file: their defaults then."""
    s = settings()
    for key in keys:
        s.remove(key)


def write_choice(key: str, value) -> None:
    """Save one option or number of the table (app/components/options.py) under its row's key;
    one without a preference key (the lamp) is not saved."""
    row = opts.BY_KEY.get(key) or opts.SETTING_BY_KEY[key]
    if row.pref_key:
        settings().setValue(row.pref_key, row.write(value))


def set_rotate_settings(plane: str, step: float) -> None:
    s = settings()
    s.setValue("plane", plane)
    s.setValue("step", repr(float(step)))
