"""docs/api.md documents every name of dc.__all__ once, and nothing else (issue 31):
conf.py fails the build on the same check; this says it without Sphinx."""

import re
from pathlib import Path

import durer_core as dc

PAGE = Path(__file__).resolve().parents[2] / "docs" / "api.md"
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
