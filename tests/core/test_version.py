"""dc.__version__ is the installed distribution's, which is pyproject.toml's (issue 31)."""

import importlib.metadata
import tomllib

import durer_core as dc
from durer_core import _version

from ..scenes import ROOT


def test_the_version_is_pyprojects():
    want = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]["version"]
    assert dc.__version__ == want


def test_a_tree_never_installed_says_so(monkeypatch):
    def missing(name):
        raise importlib.metadata.PackageNotFoundError(name)
    monkeypatch.setattr(importlib.metadata, "version", missing)
    assert _version() == "0+unknown"
