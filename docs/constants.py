"""The documentation of the core's constants: the `#:` comment above each, where it is made.

autodoc reads `#:` comments only in the module it is asked about; `durer_core.PLANES` is
assigned in `durer_core.model` and imported by `durer_core/__init__.py`, so autodoc found
none and showed the docstring of the value's type ("Built-in immutable sequence.").  Here
the import is followed to the module that assigns the name, and the comment read there.
Plain `ast` and the source text, no Sphinx: `tests/docs/test_api_page.py` asks it too.
"""

from __future__ import annotations

import ast
import importlib.util
from pathlib import Path


def _source(module: str) -> tuple[list[str], ast.Module, str]:
    """The module's lines, its syntax tree, and the package its relative imports start at."""
    spec = importlib.util.find_spec(module)
    if spec is None or spec.origin is None:
        raise LookupError(f"no source for module {module}")
    text = Path(spec.origin).read_text(encoding="utf-8")
    package = module if spec.submodule_search_locations is not None else module.rpartition(".")[0]
    return text.splitlines(), ast.parse(text), package


def _assigns(node: ast.stmt, name: str) -> bool:
    if isinstance(node, ast.Assign):
        return any(isinstance(t, ast.Name) and t.id == name for t in node.targets)
    return isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name) \
        and node.target.id == name


def defining_module(name: str, module: str = "durer_core") -> tuple[str, int]:
    """(module, line) of the module-level assignment of `name`, following `from .x import`.

    Raises
    ------
    LookupError
        When neither an assignment nor an import of `name` is found.
    """
    _, tree, package = _source(module)
    for node in tree.body:
        if _assigns(node, name):
            return module, node.lineno
        if isinstance(node, ast.ImportFrom):
            for alias in node.names:
                if (alias.asname or alias.name) == name:
                    source = importlib.util.resolve_name("." * node.level + (node.module or ""),
                                                         package)
                    return defining_module(alias.name, source)
    raise LookupError(f"{name} is neither assigned nor imported in {module}")


def comment(name: str, module: str = "durer_core") -> list[str]:
    """The lines of the `#:` comment just above the assignment of `name` (empty if none)."""
    where, line = defining_module(name, module)
    lines = _source(where)[0]
    found: list[str] = []
    i = line - 2                                  # the line above, 0-based
    while i >= 0 and lines[i].lstrip().startswith("#:"):
        text = lines[i].lstrip()[2:]
        found.insert(0, text[1:] if text.startswith(" ") else text)
        i -= 1
    return found
