"""The core never imports Qt."""

import subprocess
import sys

import pytest


@pytest.mark.slow
def test_importing_durer_core_imports_no_qt():
    """Neither importing it, nor rendering, nor a notebook's pictures of a Drawing, of
    Squares and of VisibleLines (issue 31 item 4: "with no Qt import")."""
    code = ("import sys, durer_core as dc\n"
            "m, v = dc.cube(), dc.View()\n"
            "d = dc.render(m)\n"
            "assert d._repr_svg_().startswith('<svg')\n"
            "assert dc.render_squares(m, v, n=8)._repr_png_().startswith(b'\\x89PNG')\n"
            "assert dc.visible_lines(m, v)._repr_svg_().startswith('<svg')\n"
            "bad = sorted(m for m in sys.modules if m.split('.')[0] in "
            "('PySide6', 'shiboken6', 'PyQt5', 'PyQt6', 'PySide2'))\n"
            "print(bad)\n"
            "sys.exit(1 if bad else 0)\n")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert r.stdout.strip() == "[]"
