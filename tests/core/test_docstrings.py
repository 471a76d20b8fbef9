"""Every public name of the core documents itself in numpydoc form (issue 31 item 3):
a one-line summary first, then the sections the API reference is built from."""

import inspect

import pytest

import durer_core as dc

CALLABLES = [n for n in dc.__all__ if inspect.isclass(getattr(dc, n)) or callable(getattr(dc, n))]


def _doc(name):
    doc = inspect.getdoc(getattr(dc, name))
    assert doc, f"dc.{name} has no docstring"
    return doc


@pytest.mark.parametrize("name", CALLABLES)
def test_a_public_name_starts_with_a_one_line_summary(name):
    lines = _doc(name).splitlines()
    # a summary of one line, then a blank line or nothing
    assert lines[0].strip() and (len(lines) == 1 or not lines[1].strip()), lines[:2]


def _parameters(obj):
    target = obj.__init__ if inspect.isclass(obj) else obj
    try:
        sig = inspect.signature(target)
    except (TypeError, ValueError):
        return []
    return [p for p in sig.parameters if p not in ("self", "cls")
            and sig.parameters[p].kind not in (inspect.Parameter.VAR_POSITIONAL,
                                               inspect.Parameter.VAR_KEYWORD)]


def _section(doc, title):
    lines = doc.splitlines()
    for i, line in enumerate(lines[:-1]):
        if line.strip() == title and set(lines[i + 1].strip()) == {"-"}:
            return "\n".join(lines[i + 2:])
    return None


def _is_exception(obj) -> bool:
    return inspect.isclass(obj) and issubclass(obj, Exception)


@pytest.mark.parametrize("name", [n for n in CALLABLES if not _is_exception(getattr(dc, n))])
def test_a_public_name_documents_every_parameter(name):
    obj = getattr(dc, name)
    params = _parameters(obj)
    if not params:
        return
    doc = _doc(name)
    body = _section(doc, "Parameters") or _section(doc, "Attributes")
    assert body is not None, f"dc.{name} has no Parameters (or Attributes) section"
    for p in params:
        # "p : type" or "a, p : type" at the start of a line of the section
        assert any(line.split(":")[0].replace(" ", "").split(",").count(p)
                   for line in body.splitlines() if ":" in line and not line.startswith(" ")), \
            f"dc.{name} does not document {p!r}"


@pytest.mark.parametrize("name", [n for n in CALLABLES if inspect.isfunction(getattr(dc, n))])
def test_a_public_function_says_what_it_returns(name):
    if inspect.signature(getattr(dc, name)).return_annotation in (None, "None"):
        return
    doc = _doc(name)
    assert _section(doc, "Returns") is not None or _section(doc, "Yields") is not None, \
        f"dc.{name} has no Returns section"


def _methods():
    """(Class.name, function) of each public method a class of dc.__all__ defines itself."""
    for name in dc.__all__:
        cls = getattr(dc, name)
        if not inspect.isclass(cls) or issubclass(cls, BaseException):
            continue
        for attr, f in vars(cls).items():
            f = f.__func__ if isinstance(f, (staticmethod, classmethod)) else f
            if not attr.startswith("_") and inspect.isfunction(f):
                yield f"{name}.{attr}", f


#: methods whose sections are still to write (strict: an entry fails once they are there)
_PENDING: set[str] = set()


@pytest.mark.parametrize("name, f", [pytest.param(
    n, f, marks=[pytest.mark.xfail(strict=True, reason="halo.py is edited elsewhere")]
    if n in _PENDING else []) for n, f in _methods()], ids=lambda x: x if isinstance(x, str) else "")
def test_a_public_method_has_its_sections(name, f):
    """Methods too (issue 31 item 3): their parameters in Parameters, what they return
    in Returns, as the functions'."""
    doc = inspect.getdoc(f) or ""
    assert doc and doc.splitlines()[0].strip(), f"{name} has no one-line summary"
    sig = inspect.signature(f)
    if _parameters(f):
        body = _section(doc, "Parameters")
        assert body is not None, f"{name} has no Parameters section"
        for p in _parameters(f):
            assert any(line.split(":")[0].replace(" ", "").split(",").count(p)
                       for line in body.splitlines() if ":" in line and not line.startswith(" ")), \
                f"{name} does not document {p!r}"
    if sig.return_annotation not in (None, "None"):
        assert _section(doc, "Returns") is not None, f"{name} has no Returns section"
