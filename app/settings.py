"""The user's preferences, in one INI file on every platform.

An explicit IniFormat (rather than the platform's native store) lets tests move the
whole store to a temporary folder with QSettings.setPath(IniFormat, UserScope, dir).
"""

from __future__ import annotations

import os

from PySide6.QtCore import QSettings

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


def recent_files() -> list[str]:
    return _str_list(settings().value("recent"))[:MAX_RECENT]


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


def set_last_folder(path: str) -> None:
    settings().setValue("last_folder", os.path.dirname(os.path.abspath(path)))


def get_bool(key: str, default: bool = False) -> bool:
    v = settings().value(key, default)
    if isinstance(v, str):       # INI stores booleans as "true"/"false"
        return v.lower() in ("1", "true", "yes")
    return bool(v)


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


def rotate_settings() -> tuple[str | None, float | None, dict[str, bool]]:
    """The Rotate plane and step and the display toggles as the user left them (None,
    or missing from the dict, for what was never saved or cannot be read)."""
    s = settings()
    plane = s.value("plane")
    try:
        step = float(s.value("step"))
    except (TypeError, ValueError):
        step = None
    options = {k[len("show_"):]: get_bool(k)
               for k in ("show_dots", "show_segments", "show_cull", "show_features", "show_halo")
               if s.contains(k)}
    return (plane if isinstance(plane, str) else None), step, options


def set_rotate_settings(plane: str, step: float, options: dict[str, bool]) -> None:
    s = settings()
    s.setValue("plane", plane)
    s.setValue("step", repr(float(step)))
    for name, on in options.items():
        s.setValue(f"show_{name}", bool(on))


def feature_angle() -> float | None:
    """View > Feature angle as the user left it (None: never set, or unreadable)."""
    try:
        return float(settings().value("feature_angle"))
    except (TypeError, ValueError):
        return None


def set_feature_angle(degrees: float) -> None:
    settings().setValue("feature_angle", repr(float(degrees)))


def squares_n() -> int | None:
    """View > Graph-paper squares as the user left it (None: never set, or unreadable)."""
    try:
        return int(settings().value("squares_n"))
    except (TypeError, ValueError):
        return None


def set_squares_n(n: int) -> None:
    settings().setValue("squares_n", int(n))
