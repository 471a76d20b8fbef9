"""The core never imports Qt."""

import subprocess
import sys

import pytest


@pytest.mark.slow
def test_importing_durer_core_imports_no_qt():
    code = ("import sys, durer_core\n"
            "d = durer_core.render(durer_core.cube())\n"
            "bad = sorted(m for m in sys.modules if m.split('.')[0] in "
            "('PySide6', 'shiboken6', 'PyQt5', 'PyQt6', 'PySide2'))\n"
            "print(bad)\n"
            "sys.exit(1 if bad else 0)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.strip() == "[]"
