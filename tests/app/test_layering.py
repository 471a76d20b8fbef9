"""The house rules of app/, read from the source: only the core's public names, and
the controller at the centre with no Qt in it."""

import ast
from pathlib import Path

import pytest

APP = Path(__file__).resolve().parents[2] / "app"
MODULES = sorted(APP.glob("*.py"))


def imports(path: Path) -> set[str]:
    """Every module `path` imports (absolute names; relative ones as ".name")."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            names.add("." * node.level + (node.module or ""))
    return names


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_app_uses_only_the_cores_public_names(path):
    inner = sorted(n for n in imports(path) if n.startswith("durer_core."))
    assert not inner, f"{path.name} imports {inner}: export it from durer_core instead"


def test_the_rule_sees_both_import_forms(tmp_path):
    f = tmp_path / "m.py"
    f.write_text("import durer_core.model\nfrom durer_core.files import atomic\n")
    assert {"durer_core.model", "durer_core.files"} <= imports(f)


@pytest.mark.parametrize("name", ["controller", "viewstate", "formats", "messages",
                                  "tooltips", "cli"])
def test_the_qt_free_modules_import_no_qt_at_the_top(name):
    # cli imports Qt lazily, inside the functions that open a window or a snapshot
    tree = ast.parse((APP / f"{name}.py").read_text(encoding="utf-8"))
    top = set()
    for node in tree.body:
        if isinstance(node, ast.Import):
            top.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            top.add("." * node.level + (node.module or ""))
    qt = {"PySide6", ".window", ".snapshot", ".export", ".adapter", ".actions",
          ".graphpaper", ".settings", ".excepthook", ".dialogs", ".play", ".statusbar"}
    assert not {n for n in top if n.split(".")[0] == "PySide6" or n in qt}

