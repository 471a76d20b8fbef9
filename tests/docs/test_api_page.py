"""docs/api.md documents every name of dc.__all__ once, and nothing else (issue 31):
conf.py fails the build on the same check; this says it without Sphinx."""

import importlib.util
import re
from pathlib import Path

import pytest

import durer_core as dc

DOCS = Path(__file__).resolve().parents[2] / "docs"
PAGE = DOCS / "api.md"
DIRECTIVE = re.compile(r"^\.\. auto(class|function|data|exception):: durer_core\.(\w+)$", re.M)


def test_every_public_name_once():
    named = [n for _, n in DIRECTIVE.findall(PAGE.read_text(encoding="utf-8"))]
    assert sorted(named) == sorted(dc.__all__)


def test_each_by_what_it_is():
    for kind, name in DIRECTIVE.findall(PAGE.read_text(encoding="utf-8")):
        obj = getattr(dc, name)
        if kind == "exception":
            assert isinstance(obj, type) and issubclass(obj, BaseException), name
        elif kind == "class":
            assert isinstance(obj, type) and not issubclass(obj, BaseException), name
        elif kind == "function":
            assert callable(obj) and not isinstance(obj, type), name
        else:
            assert not callable(obj), name


def _constants():
    """docs/constants.py, which conf.py asks for each constant's documentation."""
    spec = importlib.util.spec_from_file_location("constants", DOCS / "constants.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


CONSTANTS = [n for n in dc.__all__ if not callable(getattr(dc, n))]


@pytest.mark.parametrize("name", CONSTANTS)
def test_a_constant_has_its_own_documentation(name):
    """Each constant is shown with the #: comment where it is made, never its type's
    docstring ("Built-in immutable sequence.", "int([x]) -> integer"): conf.py puts the
    comment in, and fails the build if api.html shows a builtin docstring all the same."""
    module, line = _constants().defining_module(name)
    assert module.startswith("durer_core.") and line > 0
    text = " ".join(_constants().comment(name))
    assert text, f"dc.{name} has no #: comment above its assignment in {module}, line {line}"
    builtin = (type(getattr(dc, name)).__doc__ or "").strip().splitlines()[0]
    assert builtin not in text


def test_the_comment_is_read_where_the_name_is_made():
    """Through two imports (durer_core -> durer_core.files), the lines just above only."""
    c = _constants()
    assert c.defining_module("MODEL_SUFFIXES")[0] == "durer_core.files"
    assert c.defining_module("PLANES")[0] == "durer_core.model"
    assert c.comment("ERROR_RANGE") == [
        "The errors error_levels() tells apart, in mm: one level per decade from the first",
        "to the second (below the first: level 0; from the second up: the last level)."]
    with pytest.raises(LookupError):
        c.defining_module("NO_SUCH_NAME")
