"""durer --check MODULE_OR_FILE:FUNCTION: the table, --tolerance, --json, and the exit
statuses 0 (every case passes), 1 (one fails), 2 (usage) and 3 (the harness's bug)."""

import json
import os
import subprocess
import sys

import pytest

import durer_core as dc
from app import cli

from .conftest import ROOT

MAIN = str(ROOT / "main.py")
FLOAT32 = ("import durer_core as dc\n\n\ndef render(vertices, edges, view):\n"
           "    return dc.render(dc.Model(vertices, edges), view, precision='float32')\n")


def run_main(*args, cwd=ROOT):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    return subprocess.run([sys.executable, MAIN, *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


def one_line(err: str) -> str:
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


@pytest.mark.slow
def test_listing_3_6_fails_with_status_1_and_a_table(tmp_path):
    out = tmp_path / "report.json"
    r = run_main("--check", "examples/listing_3_6.py:render", "--json", str(out))
    assert r.returncode == 1, r.stderr
    assert r.stderr == ""
    lines = r.stdout.splitlines()
    assert lines[0] == ("Checking examples/listing_3_6.py:render against the exact renderer, "
                        "tolerance 1e-09 mm")
    assert lines[2].split()[:8] == ["case", "result", "max", "error", "mm", "kept", "dropped",
                                    "NaN/inf"]
    assert lines[4].startswith("the book's cube") and " pass " in lines[4]
    assert lines[5].startswith("behind the eye") and " FAIL " in lines[5]
    assert "3 of 15 cases pass." in r.stdout
    assert "behind the eye: FAIL\n  the case: " in r.stdout
    doc = json.loads(out.read_text())
    assert doc["renderer"] == "examples/listing_3_6.py:render" and doc["passed"] is False
    assert sum(c["passed"] for c in doc["cases"]) == 3


@pytest.mark.slow
def test_a_module_on_the_current_folder_with_a_tolerance(tmp_path):
    (tmp_path / "mine.py").write_text(FLOAT32)
    r = run_main("--check", "mine:render", "--tolerance", "1e-3", cwd=tmp_path)
    assert r.returncode == 1, r.stderr
    failing = [line.split("  ")[0] for line in r.stdout.splitlines() if " FAIL " in line]
    assert failing == ["huge, 1e200", "long edges clipped at the near plane, 0.1-wide window"]
    assert "tolerance 0.001 mm" in r.stdout.splitlines()[0]


@pytest.mark.slow
def test_a_correct_renderer_passes_with_status_0(capsys):
    assert cli.main(["--check", str(ROOT / "examples" / "clip_then_divide.py") + ":render"]) == 0
    out, err = capsys.readouterr()
    assert err == "" and "15 of 15 cases pass." in out
    assert out.rstrip().endswith("Every case is within 1e-09 mm of the exact answer.")


@pytest.mark.slow
def test_json_to_stdout_puts_the_table_on_stderr(capsys):
    spec = str(ROOT / "examples" / "clip_then_divide.py") + ":render"
    assert cli.main(["--check", spec, "--json", "-", "--tolerance", "1e-6"]) == 0
    out, err = capsys.readouterr()
    doc = json.loads(out)
    assert doc["tolerance_mm"] == 1e-6 and doc["passed"] is True and len(doc["cases"]) == 15
    assert "15 of 15 cases pass." in err


@pytest.mark.slow
def test_a_report_that_cannot_be_written_says_why_as_every_output_does(tmp_path, capsys):
    spec = str(ROOT / "examples" / "clip_then_divide.py") + ":render"
    out = tmp_path / "gone" / "r.json"
    assert cli.main(["--check", spec, "--json", str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()[-1]
    assert err == f"durer: {out}: cannot write it: the folder {out.parent} does not exist"


@pytest.mark.slow
def test_a_file_beside_which_it_imports(tmp_path, capsys):
    (tmp_path / "helper.py").write_text(FLOAT32)
    (tmp_path / "student.py").write_text("from helper import render as draw\n")
    assert cli.main(["--check", f"{tmp_path / 'student.py'}:draw", "--tolerance", "1e-3"]) == 1
    assert str(tmp_path) not in sys.path                   # put back as it was
    assert "13 of 15 cases pass." in capsys.readouterr().out


@pytest.mark.parametrize("files, argv, message", [
    ({}, ["--json", "x.json"], "--json needs --check MODULE_OR_FILE:FUNCTION"),
    ({}, ["--tolerance", "1e-3"], "--tolerance needs --check MODULE_OR_FILE:FUNCTION"),
    ({}, ["--check", "examples/listing_3_6.py"], "--check examples/listing_3_6.py: give "
     "MODULE_OR_FILE:FUNCTION, e.g. examples/listing_3_6.py:render"),
    ({}, ["m.obj", "--check", "a:b"], "--check runs its own cases: it takes no MODEL"),
    ({}, ["--check", "a:b", "--export-json", "-"], "--check runs its own cases: it takes no "
     "--export-json"),
    ({}, ["--check", "a:b", "--tolerance", "-1"], "--tolerance -1: a number of mm, 0 or more"),
    ({}, ["--check", "a:b", "--tolerance", "x"], "argument --tolerance: invalid float value: 'x'"),
    ({}, ["--check", "nosuch.py:render"], "--check: nosuch.py: no such file"),
    ({}, ["--check", "no_such_module_here:render"], "--check: no_such_module_here: no such "
     "module (nor a file of that name)"),
    ({"s.py": "def render(v, e, view):\n    return v\n"}, ["--check", "{d}/s.py:draw"],
     "--check: {d}/s.py has no 'draw'"),
    ({"s.py": "render = 3\n"}, ["--check", "{d}/s.py:render"],
     "--check: {d}/s.py:render is a int, not a function"),
    ({"s.py": "def render(v, e, view)\n    return v\n"}, ["--check", "{d}/s.py:render"],
     "--check: {d}/s.py: cannot load it: SyntaxError: expected ':' (line 1)"),
    ({"s.py": "raise RuntimeError('not today')\n"}, ["--check", "{d}/s.py:render"],
     "--check: {d}/s.py: cannot load it: RuntimeError: not today"),
    ({"s.py": "import sys\nsys.exit(0)\n"}, ["--check", "{d}/s.py:render"],
     "--check: {d}/s.py: cannot load it: SystemExit: 0"),
])
def test_usage_errors_exit_2_with_one_line(tmp_path, capsys, files, argv, message):
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    argv = [a.replace("{d}", str(tmp_path)) for a in argv]
    assert cli.main(argv) == 2
    out, err = capsys.readouterr()
    assert out == ""
    assert one_line(err) == (f"durer: {message.replace('{d}', str(tmp_path))} "
                             f"(see {cli.invoked_as()} --help)")


def test_a_bug_in_the_harness_exits_3_with_one_line(monkeypatch, capsys):
    def broken(*args, **kwargs):
        raise RuntimeError("boom")
    monkeypatch.setattr(dc, "check_renderer", broken)
    monkeypatch.delenv("DURER_DEBUG", raising=False)
    assert cli.main(["--check", str(ROOT / "examples" / "listing_3_6.py") + ":render"]) == 3
    out, err = capsys.readouterr()
    assert out == "" and one_line(err) == "durer: internal error: RuntimeError: boom"


def test_help_says_that_loading_runs_the_code(capsys):
    assert cli.main(["--help"]) == 0
    text = " ".join(capsys.readouterr().out.split())
    assert "--check MODULE_OR_FILE:FUNCTION" in text
    assert "Loading the file or module runs its code, as python would: name only code you trust" \
        in text
    assert "--tolerance MM with --check" in text and "--json FILE with --check" in text
