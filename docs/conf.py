"""Sphinx configuration of Dürer's documentation (`make docs`).

Pages are Markdown (MyST, through myst-nb, which also executes the example notebook
at every build: its outputs are made here, never committed).  The API reference is
autodoc over the names of `durer_core.__all__`, with numpydoc sections read by napoleon.
"""

from __future__ import annotations

import os
import re
import sys
from html import unescape
from pathlib import Path

DOCS = Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))
# the notebook's kernel (a process of its own) documents this tree too, not another install
os.environ["PYTHONPATH"] = os.pathsep.join([str(ROOT)] + [p for p in [os.environ.get("PYTHONPATH")] if p])
# nothing here opens a window; the kernel inherits this too
os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

import durer_core as dc  # noqa: E402  (after sys.path)

sys.path.insert(0, str(DOCS))
import constants  # noqa: E402  (docs/constants.py: the constants' #: comments)

project = "Dürer"
author = "the Dürer project"
copyright = "the Dürer project"
release = dc.__version__
version = release

extensions = [
    "myst_nb",                  # MyST Markdown pages and the executed notebook
    "sphinx.ext.autodoc",
    "sphinx.ext.napoleon",
]

# docs/incoming/NAME.md are other branches' notes, folded into the pages at merge
exclude_patterns = ["_build", "incoming", "**/.ipynb_checkpoints", "Thumbs.db", ".DS_Store"]

# -- MyST --------------------------------------------------------------------------------------
# GitHub's anchors for headings down to ####, so the README's [text](#anchor) links carry over
myst_heading_anchors = 4
myst_enable_extensions = ["colon_fence"]
# a plain fence or an indented block is shell or text, never guessed at
highlight_language = "none"

# -- the notebook ------------------------------------------------------------------------------
nb_execution_mode = "force"             # every build executes it: outputs are never stale
nb_execution_raise_on_error = True      # a cell that raises fails the build
nb_execution_timeout = 300
nb_execution_show_tb = True
nb_merge_streams = True

# -- autodoc -----------------------------------------------------------------------------------
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
autodoc_member_order = "bysource"
autodoc_typehints = "none"         # the numpydoc sections say the types, with shapes and units
autodoc_preserve_defaults = True

# -- HTML --------------------------------------------------------------------------------------
html_theme = "alabaster"
html_title = f"Dürer {release}"
html_theme_options = {"description": "the Dürer renderer of CGPP, chapter 3",
                      "fixed_sidebar": True, "page_width": "1100px", "sidebar_width": "230px"}
html_static_path: list[str] = []


def _check_api_page(app) -> None:
    """The API page names every name of dc.__all__ once, and no other: a name added to
    the core but not to api.md fails the build (-W), and so does a stale one."""
    from sphinx.util import logging
    text = (DOCS / "api.md").read_text(encoding="utf-8")
    named = re.findall(r"^\.\. auto(?:class|function|data|exception):: durer_core\.(\w+)", text, re.M)
    log = logging.getLogger(__name__)
    for name in sorted(set(dc.__all__) - set(named)):
        log.warning(f"api.md: dc.{name} is in durer_core.__all__ but not on the page")
    for name in sorted(set(named) - set(dc.__all__)):
        log.warning(f"api.md: dc.{name} is on the page but not in durer_core.__all__")
    for name in sorted({n for n in named if named.count(n) > 1}):
        log.warning(f"api.md: dc.{name} is documented more than once")


#: |x| in a docstring is the absolute value of x (|coordinate|, |light|), never an
#: rST substitution: the bars are escaped before the docstring is parsed
_ABS = re.compile(r"(?<![\\|])\|([^|\s](?:[^|]*[^|\s])?)\|(?!\|)")


_LITERAL = re.compile(r"(`+[^`]*`+)")


def _escape_bars(line: str) -> str:
    """The line with each |x| escaped, except inside `literals`."""
    parts = _LITERAL.split(line)
    return "".join(p if i % 2 else _ABS.sub(r"\\|\1\\|", p) for i, p in enumerate(parts))


def _absolute_values(app, what, name, obj, options, lines: list[str]) -> None:
    lines[:] = [_escape_bars(line) for line in lines]


def _constant_doc(app, what, name, obj, options, lines: list[str]) -> None:
    """A constant of the core is documented by the `#:` comment where it is made (autodoc
    would look for one only in durer_core/__init__.py, find none, and show the docstring
    of its type: "Built-in immutable sequence.", "int([x]) -> integer")."""
    if what != "data" or not name.startswith("durer_core."):
        return
    from sphinx.util import logging
    short = name.removeprefix("durer_core.")
    found = constants.comment(short)
    if not found:
        module, line = constants.defining_module(short)
        logging.getLogger(__name__).warning(
            f"dc.{short} has no #: comment above its assignment ({module}, line {line})")
    lines[:] = found + [""] if found else []


def _builtin_docstrings(app, exception) -> None:
    """The API page shows no builtin type's docstring (a constant that lost its comment)."""
    if exception is not None or app.builder.format != "html":
        return
    from sphinx.util import logging
    page = Path(app.outdir) / "api.html"
    if not page.exists():
        logging.getLogger(__name__).warning("api.html was not written")
        return
    # compared as words, so that markup, entities and smart quotes do not hide one
    def words(text: str) -> str:
        return " " + " ".join(re.findall(r"\w+", text)) + " "
    shown = words(unescape(re.sub(r"<[^>]*>", " ", page.read_text(encoding="utf-8"))))
    for name in dc.__all__:
        obj = getattr(dc, name)
        if callable(obj) or name.startswith("_"):
            continue
        first = (type(obj).__doc__ or "").strip().splitlines()
        if first and words(first[0]) in shown:
            logging.getLogger(__name__).warning(
                f"api.html shows the docstring of {type(obj).__name__} ({first[0]!r}), "
                f"not dc.{name}'s own")


def setup(app) -> None:
    app.connect("builder-inited", _check_api_page)
    app.connect("autodoc-process-docstring", _constant_doc)      # before the bars are escaped
    app.connect("autodoc-process-docstring", _absolute_values)
    app.connect("build-finished", _builtin_docstrings)
