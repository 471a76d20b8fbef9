"""app: the Qt (PySide6) window of the Duerer test bed.

The only Qt code in the project.  It holds no geometry of its own: it draws the
`Drawing` that `durer_core.render(model, view)` returns, on a `GraphPaper` whose scene
units are millimetres with y up.
"""


def version() -> str:
    """The installed distribution's version (pyproject.toml), or "" when run from a
    tree that was never installed."""
    from importlib.metadata import PackageNotFoundError
    from importlib.metadata import version as _version
    try:
        return _version("durer")
    except PackageNotFoundError:
        return ""
