"""docs/chapter.ipynb runs, and is committed without outputs (issue 31).

`make docs` executes it in a Jupyter kernel (myst-nb) to make the outputs the site shows.
Here its code cells run in order in one namespace, from docs/ as the notebook expects,
with no Jupyter needed (the test extra stays light); where the docs extra is installed,
nbclient runs it once more in a real kernel.  Each cell's last expression is displayed
the way Jupyter would: through its _repr_svg_ / _repr_png_ when it has one, else repr.
"""

from __future__ import annotations

import ast
import json
import traceback
from pathlib import Path

import pytest

DOCS = Path(__file__).resolve().parents[2] / "docs"
NOTEBOOK = DOCS / "chapter.ipynb"


def cells(kind: str = "code") -> list[str]:
    nb = json.loads(NOTEBOOK.read_text(encoding="utf-8"))
    return ["".join(c["source"]) for c in nb["cells"] if c["cell_type"] == kind]


def shown(value) -> object:
    """What Jupyter would show for a cell's value: its richest representation."""
    for name in ("_repr_svg_", "_repr_png_"):
        method = getattr(value, name, None)
        if method is not None:
            out = method()
            assert out, f"{type(value).__name__}.{name}() gave nothing"
            return out
    return repr(value)


def run_cell(source: str, namespace: dict, where: str) -> object:
    tree = ast.parse(source, where)
    last = tree.body.pop() if tree.body and isinstance(tree.body[-1], ast.Expr) else None
    exec(compile(tree, where, "exec"), namespace)
    if last is None:
        return None
    return eval(compile(ast.Expression(last.value), where, "eval"), namespace)


def test_committed_without_outputs():
    nb = json.loads(NOTEBOOK.read_text(encoding="utf-8"))
    for i, c in enumerate(nb["cells"]):
        if c["cell_type"] == "code":
            assert c["outputs"] == [] and c["execution_count"] is None, f"cell {i} has outputs"
    assert nb["metadata"]["kernelspec"]["name"] == "python3"


def test_it_walks_the_chapter():
    text = "\n".join(cells("markdown"))
    for heading in ("## The cube", "## Rotate", "## Clip at the eye", "## Culling",
                    "## The room", "## The two methods"):
        assert heading in text
    code = "\n".join(cells())
    assert "import durer_core as dc" in code
    for call in ("dc.render(", "cull_back_faces=True", "dc.room(", "dc.render_room(",
                 "dc.render_squares(", "dc.visible_lines("):
        assert call in code


def test_every_cell_runs(monkeypatch):
    monkeypatch.chdir(DOCS)
    namespace: dict = {"__name__": "__main__"}
    for i, source in enumerate(cells()):
        where = f"docs/chapter.ipynb, code cell {i + 1}"
        try:
            value = run_cell(source, namespace, where)
            if value is not None:
                shown(value)
        except Exception:  # noqa: BLE001 - the cell, then the traceback
            pytest.fail(f"{where} fails:\n{traceback.format_exc()}")
    # what the chapter says it shows, checked on what it made
    assert namespace["d"].dots[0].tolist() == [70.0, 30.0]
    assert len(namespace["culled"].segments) == 7
    assert namespace["clipped"].segment_clipped.any()


@pytest.mark.slow
def test_in_a_kernel():
    nbclient = pytest.importorskip("nbclient", reason="the docs extra (make docs) brings nbclient")
    import nbformat
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(DOCS)}}).execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    assert len([o for o in outputs if o.output_type == "execute_result"]) >= 10
