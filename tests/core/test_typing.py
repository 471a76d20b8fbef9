"""Types (issue 31, item 5): the core ships its annotations (py.typed) and every name
of dc.__all__ is annotated whole, so that a user's type checker sees them; mypy (make
lint) checks the annotations themselves."""

import inspect
from pathlib import Path

import pytest

import durer_core as dc

CORE = Path(dc.__file__).parent


def test_the_core_is_marked_typed_and_the_wheel_carries_the_marker():
    assert (CORE / "py.typed").is_file()
    text = (CORE.parent / "pyproject.toml").read_text(encoding="utf-8")
    assert 'durer_core = ["py.typed"]' in text


def missing(fn) -> list[str]:
    """The parameters of `fn` (and "return") that have no annotation."""
    try:
        sig = inspect.signature(fn)
    except (TypeError, ValueError):      # a builtin slot wrapper: nothing to annotate
        return []
    out = [p.name for p in sig.parameters.values()
           if p.name not in ("self", "cls") and p.annotation is inspect.Parameter.empty]
    if sig.return_annotation is inspect.Signature.empty:
        out.append("return")
    return out


def public_callables():
    """(qualified name, function) for every function of dc.__all__ and every method a
    class of dc.__all__ defines itself (public ones, __init__, and _repr_*_ ones)."""
    for name in dc.__all__:
        obj = getattr(dc, name)
        if inspect.isfunction(obj):
            yield name, obj
        elif inspect.isclass(obj):
            for attr, value in vars(obj).items():
                if attr.startswith("_") and attr != "__init__" and not attr.startswith("_repr_"):
                    continue
                if isinstance(value, (staticmethod, classmethod)):
                    value = value.__func__
                if isinstance(value, property):
                    value = value.fget
                if inspect.isfunction(value) and value.__module__.startswith("durer_core"):
                    yield f"{name}.{attr}", value


CALLABLES = dict(public_callables())


def test_there_is_something_to_check():
    assert {"render", "View.__init__", "Model.rotated", "load_model"} <= set(CALLABLES)


@pytest.mark.parametrize("name", sorted(CALLABLES))
def test_the_public_api_is_annotated_whole(name):
    assert not missing(CALLABLES[name]), f"dc.{name} lacks annotations: {missing(CALLABLES[name])}"


def test_mypy_checks_every_body_and_every_def_of_the_public_modules():
    """pyproject.toml's mypy section: check_untyped_defs for all, and no module that
    defines a name of dc.__all__ among those let off disallow_untyped_defs."""
    import tomllib
    mypy = tomllib.loads((CORE.parent / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["mypy"]
    assert mypy.get("check_untyped_defs") is True
    let_off = {m for o in mypy.get("overrides", []) if o.get("disallow_untyped_defs") is False
               for m in ([o["module"]] if isinstance(o["module"], str) else o["module"])}
    public = {getattr(dc, n).__module__ for n in dc.__all__
              if getattr(getattr(dc, n), "__module__", "").startswith("durer_core")}
    assert "durer_core.render" in public
    assert not public & let_off, f"public modules with unannotated defs: {sorted(public & let_off)}"
