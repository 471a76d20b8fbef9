"""The `durer` command that `pip install .` puts beside the interpreter: the same program
as `python main.py`, with the same options, output and exit codes."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from .conftest import MODELS, ROOT

DURER = Path(sys.executable).with_name("durer")


def run(argv: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=60,
                          env=dict(os.environ, QT_QPA_PLATFORM="offscreen"))


@pytest.fixture(scope="module")
def durer() -> str:
    # every install of the project (make's editable one included) writes the script
    assert DURER.is_file() and os.access(DURER, os.X_OK), (
        f"{DURER} is missing: pyproject.toml's [project.scripts] must declare it")
    return str(DURER)


@pytest.mark.parametrize("args", [
    ["--export-json", "out.json"],
    ["--export-json", "out.json", "--rotate", "3", "--plane", "yz", "--precision", "exact"],
    ["MODELS/book-sample.durer", "--export-json", "out.json"],
])
@pytest.mark.slow
def test_durer_writes_what_main_py_writes(durer, tmp_path, args):
    args = [a.replace("MODELS", str(MODELS)) for a in args]
    outputs = []
    for i, argv in enumerate(([durer], [sys.executable, str(ROOT / "main.py")])):
        cwd = tmp_path / str(i)
        cwd.mkdir()
        r = run(argv + args, cwd)
        assert r.returncode == 0, r.stderr
        outputs.append(((cwd / "out.json").read_bytes(), r.stdout, r.stderr))
    assert outputs[0] == outputs[1]
    assert b'"segments"' in outputs[0][0]


@pytest.mark.slow
def test_durer_refuses_a_bad_file_like_main_py(durer, tmp_path):
    (tmp_path / "bad.obj").write_text("v 0 0 1\nl 1 9\n", encoding="utf-8")
    results = [run(argv + ["bad.obj", "--export-json", "o.json"], tmp_path)
               for argv in ([durer], [sys.executable, str(ROOT / "main.py")])]
    assert [r.returncode for r in results] == [2, 2]
    assert results[0].stderr == results[1].stderr
    assert results[0].stderr.startswith("durer: bad.obj:2:")
    assert not (tmp_path / "o.json").exists()


@pytest.mark.slow
def test_durer_names_itself_in_help_and_usage_errors(durer, tmp_path):
    r = run([durer, "--help"], tmp_path)
    assert r.returncode == 0 and r.stdout.startswith("usage: durer ")
    r = run([durer, "--rotate", "many"], tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip().endswith("(see durer --help)")
    r = run([sys.executable, str(ROOT / "main.py"), "--rotate", "many"], tmp_path)
    assert r.returncode == 2
    assert r.stderr.strip().endswith("(see python main.py --help)")
