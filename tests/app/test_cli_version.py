"""durer --version says the package's version, as Help ▸ About does (issue 31)."""

import subprocess
import sys

import durer_core as dc
from app import cli, version

from .conftest import ROOT


def test_version_flag(capsys):
    assert cli.main(["--version"]) == 0
    out = capsys.readouterr()
    assert out.out == f"durer {dc.__version__}\n" and out.err == ""
    assert dc.__version__ == version() != ""


def test_version_flag_of_main_py_starts_no_qt():
    code = ("import runpy, sys; sys.argv = ['main.py', '--version']\n"
            "try:\n    runpy.run_path('main.py', run_name='__main__')\n"
            "except SystemExit as e:\n    assert e.code in (0, None), e.code\n"
            "assert not any(m.startswith('PySide6') for m in sys.modules), 'Qt was imported'\n")
    r = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True,
                       timeout=120)
    assert r.returncode == 0, r.stderr
    assert r.stdout == f"durer {dc.__version__}\n"
