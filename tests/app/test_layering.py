"""The house rules of app/, read from the source: only the core's public names, and
the controller at the centre with no Qt in it."""

import ast
from pathlib import Path

import pytest

APP = Path(__file__).resolve().parents[2] / "app"
MODULES = sorted(APP.glob("*.py"))


CORE = APP.parent / "durer_core"
#: the core's submodules and subpackages: names app/ must not reach for
SUBMODULES = {p.stem for p in CORE.glob("*.py") if p.stem != "__init__"} | {
    p.name for p in CORE.iterdir() if (p / "__init__.py").exists()}


def imports(path: Path) -> set[str]:
    """Every module `path` imports or reaches (absolute names; relative ones as
    ".name"): `import durer_core.x`, `from durer_core.x import y`,
    `from durer_core import x` and an attribute `dc.x` all count as durer_core.x when
    x is one of the core's submodules and not one of its public names."""
    import durer_core
    public = set(durer_core.__all__)
    names = set()
    tree = ast.parse(path.read_text(encoding="utf-8"))
    core_aliases = {"durer_core"}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
            core_aliases.update(a.asname for a in node.names
                                if a.name == "durer_core" and a.asname)
        elif isinstance(node, ast.ImportFrom):
            names.add("." * node.level + (node.module or ""))
            if node.level == 0 and node.module == "durer_core":
                names.update(f"durer_core.{a.name}" for a in node.names
                             if a.name in SUBMODULES and a.name not in public)
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name)
                and node.value.id in core_aliases and node.attr in SUBMODULES
                and node.attr not in public):
            names.add(f"durer_core.{node.attr}")
    return names


@pytest.mark.parametrize("path", MODULES, ids=lambda p: p.name)
def test_app_uses_only_the_cores_public_names(path):
    inner = sorted(n for n in imports(path) if n.startswith("durer_core."))
    assert not inner, f"{path.name} imports {inner}: export it from durer_core instead"


@pytest.mark.parametrize("code, reached", [
    ("import durer_core.model\n", "durer_core.model"),
    ("from durer_core.files import atomic\n", "durer_core.files"),
    ("from durer_core import files\n", "durer_core.files"),
    ("import durer_core as dc\nx = dc.files.atomic\n", "durer_core.files"),
    ("import durer_core as dc\nx = dc.clip.LIMIT\n", "durer_core.clip"),
])
def test_the_rule_sees_every_way_in(tmp_path, code, reached):
    f = tmp_path / "m.py"
    f.write_text(code)
    assert reached in imports(f)


def test_public_names_that_share_a_submodules_name_are_allowed(tmp_path):
    f = tmp_path / "m.py"
    f.write_text("import durer_core as dc\nfrom durer_core import render\nd = dc.render\n")
    assert not {n for n in imports(f) if n.startswith("durer_core.")}


@pytest.mark.parametrize("name", ["controller", "viewstate", "formats", "messages",
                                  "tooltips", "cli", "options", "rendering", "roomstate"])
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

