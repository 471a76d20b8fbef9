"""Every Python example in the README and the documentation runs (issue 31).

Each page's ```python blocks run in order, as one session (a later block may use what
an earlier one made, as a reader at a prompt would), in a fresh folder holding links
to the repository's models/ and examples/, so that the examples' relative paths work
and what they save lands nowhere in the tree.  A block that raises, or makes numpy
warn (pytest turns warnings into errors), fails the page's test with its file and line.

A block that shows results is written as a prompt session (``>>>`` lines, each result
under its line, as the interpreter prints it) and runs as a doctest, in the same
session: a shown result that is not what the code gives fails the test.  A result is
never shown in a comment, where nothing would compare it.  (Sphinx shows a python
block that starts with ``>>>`` as a console session.)
"""

from __future__ import annotations

import doctest
import re
import traceback
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
#: Other branches' notes waiting to be folded into the pages, and Sphinx's output.
SKIPPED = (DOCS / "incoming", DOCS / "_build")

FENCE = re.compile(r"^(`{3,}|~{3,})[ \t]*([^\s`]*)[^\n]*\n(.*?)^\1[ \t]*$", re.S | re.M)


def pages() -> list[Path]:
    found = [ROOT / "README.md"] + sorted(DOCS.rglob("*.md"))
    return [p for p in found if not any(p.is_relative_to(s) for s in SKIPPED)]


def blocks(text: str, language: str = "python") -> list[tuple[int, str]]:
    """(line, code) of each fenced block in `language`, the line its fence opens on."""
    return [(text.count("\n", 0, m.start()) + 1, m.group(3))
            for m in FENCE.finditer(text) if m.group(2) == language]


def test_the_extractor_sees_what_a_reader_sees():
    text = "a\n```python\nx = 1\n```\n\n```sh\nmake\n```\n````python\ny = 2\n````\n"
    assert blocks(text) == [(2, "x = 1\n"), (9, "y = 2\n")]
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert blocks(readme), "the README's core example is gone"
    assert len(blocks((DOCS / "core.md").read_text(encoding="utf-8"))) >= 5


@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_python_hides_under_another_name(page):
    """A block marked py, python3, pycon or ipython would be shown as Python and never
    run: the examples say python."""
    text = page.read_text(encoding="utf-8")
    for language in ("py", "python3", "pycon", "ipython", "{code-cell}"):
        assert not blocks(text, language), f"{page.name}: a ```{language} block; mark it ```python"


#: How a doctest block compares: whitespace runs are one space (a long list may wrap),
#: nothing else is loosened (no ELLIPSIS: every shown digit is compared).
DOCTEST_FLAGS = doctest.NORMALIZE_WHITESPACE


def run_page(text: str, where: str, namespace: dict) -> None:
    """Run the page's python blocks in order in `namespace`, the prompt ones as doctests.

    Raises
    ------
    AssertionError
        At the first block that raises or shows a result the code does not give, with
        the page's name and the block's line.
    """
    for line, code in blocks(text):
        if code.lstrip().startswith(">>>"):
            test = doctest.DocTestParser().get_doctest(code, namespace, where, where, line)
            report: list[str] = []
            runner = doctest.DocTestRunner(optionflags=DOCTEST_FLAGS)
            runner.run(test, out=report.append, clear_globs=False)
            if runner.failures:
                raise AssertionError(f"the example at {where}:{line} shows what it does not give:\n"
                                     + "".join(report))
            continue
        try:
            exec(compile(code, f"{where}:{line}", "exec"), namespace)
        except Exception as e:  # noqa: BLE001 - the page's line, then the traceback
            raise AssertionError(f"the example at {where}:{line} fails:\n{traceback.format_exc()}") from e


def test_a_shown_result_is_compared():
    """A prompt block is a real doctest: a wrong shown result fails, the right one passes,
    and the session carries from block to block, prompt or not."""
    right = "```python\nx = 20\n```\n\n```python\n>>> x + 1\n21\n>>> [0.1 * 3]\n[0.30000000000000004]\n```\n"
    run_page(right, "right.md", {})
    wrong = right.replace("[0.30000000000000004]", "[0.3]")
    with pytest.raises(AssertionError, match=r"wrong\.md:5 shows what it does not give"):
        run_page(wrong, "wrong.md", {})
    with pytest.raises(AssertionError, match=r"raises\.md:1 fails"):
        run_page("```python\n1 / 0\n```\n", "raises.md", {})


@pytest.mark.parametrize("page", [p for p in pages() if blocks(p.read_text(encoding="utf-8"))],
                         ids=lambda p: str(p.relative_to(ROOT)))
def test_the_examples_run(page, tmp_path, monkeypatch):
    for name in ("models", "examples"):
        (tmp_path / name).symlink_to(ROOT / name, target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    where = str(page.relative_to(ROOT))
    failure = None
    try:
        run_page(page.read_text(encoding="utf-8"), where, {"__name__": "__docs__"})
    except AssertionError as e:
        failure = str(e)
    if failure:
        pytest.fail(failure, pytrace=False)   # the page's line and the doctest's report, only
