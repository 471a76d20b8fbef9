"""Fixtures for the window's tests: the user's settings never get touched."""

import pytest
from PySide6.QtCore import QSettings

from app import settings as prefs


@pytest.fixture(autouse=True)
def isolated_settings(tmp_path_factory, monkeypatch):
    """Point every QSettings (our INI store and the default format) at a fresh folder,
    and make sure the test starts with no recent files, no last folder, no prefs."""
    folder = tmp_path_factory.mktemp("settings")
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    for scope in (QSettings.Scope.UserScope, QSettings.Scope.SystemScope):
        QSettings.setPath(QSettings.Format.IniFormat, scope, str(folder))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(folder))   # for subprocesses
    s = prefs.settings()
    assert s.fileName().startswith(str(folder)), s.fileName()
    s.clear()
    yield folder
    s.clear()
