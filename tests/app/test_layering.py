"""The house rules of app/, read from the source: only the core's public names, and
the Qt-free part (app/components/: the controller at the centre) with no Qt in it."""

import ast
import subprocess
import sys
from pathlib import Path

import pytest

APP = Path(__file__).resolve().parents[2] / "app"
MODULES = sorted(APP.rglob("*.py"))
#: the Qt-free part, subpackages included
COMPONENTS = sorted((APP / "components").rglob("*.py"))
#: the widgets: every module of app/ outside components/ but app/__init__.py and cli.py,
#: which components/ may not reach (they import Qt, or will)
WIDGETS = {p.stem for p in APP.glob("*.py")} - {"__init__", "cli"}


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


def module_of(path: Path) -> str:
    """The dotted name of the module at `path` (a package for its __init__.py)."""
    parts = path.relative_to(APP.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def package_of(path: Path) -> str:
    """The package `path`'s relative imports start from."""
    name = module_of(path)
    return name if path.stem == "__init__" else name.rpartition(".")[0]


def every_import(path: Path, package: str = "app.components") -> set[str]:
    """Every module `path` names in an import, at the top or inside a function, as an
    absolute name (relative ones resolved against `package`, the file's own)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level == 0:
                base = node.module or ""
            else:
                parts = package.split(".")
                base = ".".join(parts[:len(parts) + 1 - node.level])
                base = ".".join(filter(None, [base, node.module]))
            names.add(base)
            names.update(f"{base}.{a.name}" for a in node.names)
    return names


def reaches_qt(name: str) -> bool:
    top = name.split(".")
    return (top[0] in {"PySide6", "shiboken6"}
            or (top[0] == "app" and len(top) > 1 and top[1] in WIDGETS))


@pytest.mark.parametrize("path", COMPONENTS, ids=lambda p: str(p.relative_to(APP)))
def test_nothing_in_components_imports_qt_or_a_widget(path):
    # anywhere in the file, lazily inside a function too: components/ is Qt-free whole
    bad = sorted(n for n in every_import(path, package_of(path)) if reaches_qt(n))
    assert not bad, f"app/{path.relative_to(APP)} imports {bad}"


def test_a_module_in_a_subpackage_of_components_is_read_from_its_own_package():
    deep = APP / "components" / "sub" / "m.py"
    assert module_of(deep) == "app.components.sub.m"
    assert package_of(deep) == "app.components.sub"
    assert package_of(APP / "components" / "sub" / "__init__.py") == "app.components.sub"
    assert package_of(APP / "components" / "controller.py") == "app.components"


@pytest.mark.parametrize("code, package, reached", [
    ("from PySide6.QtCore import Qt\n", "app.components", "PySide6.QtCore"),
    ("def f():\n    import shiboken6\n", "app.components", "shiboken6"),
    ("from .. import style\n", "app.components", "app.style"),
    ("from ..window import MainWindow\n", "app.components", "app.window"),
    ("from app import graphpaper\n", "app.components", "app.graphpaper"),
    ("from ...window import MainWindow\n", "app.components.sub", "app.window"),
    ("from ... import style\n", "app.components.sub", "app.style"),
])
def test_the_qt_rule_sees_every_way_in(tmp_path, code, package, reached):
    f = tmp_path / "m.py"
    f.write_text(code)
    assert reached in every_import(f, package) and reaches_qt(reached)


@pytest.mark.slow
def test_importing_all_of_components_loads_no_qt():
    # tests/app/conftest.py has loaded Qt here, so ask a fresh interpreter
    names = ", ".join(module_of(p) for p in COMPONENTS if p.stem != "__init__")
    code = (f"import sys, {names}; "
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('PySide6', 'shiboken6')))")
    r = subprocess.run([sys.executable, "-c", code], cwd=APP.parent, capture_output=True,
                       text=True, timeout=60)
    assert r.stdout.strip() == "[]", r.stderr


def test_cli_imports_no_qt_at_the_top():
    # cli imports Qt lazily, inside the functions that open a window or a snapshot
    tree = ast.parse((APP / "cli.py").read_text(encoding="utf-8"))
    top = set()
    for node in tree.body:
        if isinstance(node, ast.Import):
            top.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            top.add("." * node.level + (node.module or ""))
    assert not {n for n in top if n.split(".")[0] == "PySide6" or n.lstrip(".") in WIDGETS}


@pytest.mark.parametrize("name", ["layers", "graphpaper", "paper", "squareslayer", "roomview"])
def test_the_canvases_do_not_import_the_controller(name):
    # they draw what they are given; STYLES comes from the table of options
    names = every_import(APP / f"{name}.py", package="app")
    assert not {n for n in names if n.startswith("app.components.controller")}
