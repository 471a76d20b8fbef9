"""What --export-json, --snapshot, File ▸ Export and dc.save_model do to what is at the
path (issue 21): links are followed, FIFOs and devices are written in place, a link
loop and `--snapshot -` are exit 2."""

import contextlib
import errno
import json
import os
import stat
import threading

import pytest

import durer_core as dc
from app import cli
from app.export import export_picture

from .test_cli import one_line_error, run_main


def _read_in_background(fifo, got):
    t = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    t.start()
    return t


def _release(reader, fifo):
    reader.join(20)
    if reader.is_alive():         # nothing opened it for writing: end its wait
        with contextlib.suppress(OSError):
            os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
        reader.join(10)


def test_export_json_into_a_fifo_reaches_its_reader(tmp_path, capsys):
    fifo = tmp_path / "drawing.json"
    os.mkfifo(fifo)
    got = []
    reader = _read_in_background(fifo, got)
    try:
        assert cli.main(["--export-json", str(fifo)]) == 0
    finally:
        _release(reader, fifo)
    assert json.loads(got[0])["models"] == ["cube"]
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


@pytest.mark.slow
@pytest.mark.skipif(not os.path.exists("/dev/stdout"), reason="no /dev/stdout")
def test_export_json_to_dev_stdout_reaches_the_pipe():
    r = run_main("--export-json", "/dev/stdout")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["models"] == ["cube"]


def test_export_json_through_a_symlink_keeps_the_link(tmp_path):
    (tmp_path / "out").mkdir()
    real = tmp_path / "out" / "d.json"
    real.write_text("old")
    link = tmp_path / "d.json"
    link.symlink_to(real)
    assert cli.main(["--export-json", str(link)]) == 0
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert json.loads(real.read_text())["models"] == ["cube"]
    assert os.listdir(tmp_path / "out") == ["d.json"]


@pytest.mark.skipif(not os.access("/dev/null", os.W_OK), reason="/dev/null is not writable")
def test_export_json_to_dev_null_leaves_the_device(capsys):
    assert cli.main(["--export-json", "/dev/null"]) == 0
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


@pytest.mark.skipif(not os.access("/dev/full", os.W_OK), reason="/dev/full is not writable")
def test_export_json_to_dev_full_is_exit_2(capsys):
    assert cli.main(["--export-json", "/dev/full"]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert line == f"durer: /dev/full: cannot write it: {os.strerror(errno.ENOSPC)}"   # a device: its word
    assert stat.S_ISCHR(os.stat("/dev/full").st_mode)


@pytest.mark.slow
@pytest.mark.parametrize("flag", ["--export-json", "--snapshot"])
def test_a_link_loop_is_the_systems_message_and_exit_2(tmp_path, capsys, flag):
    loop = tmp_path / "loop.png"
    loop.symlink_to("loop.png")
    assert cli.main([flag, str(loop)]) == 2
    line = one_line_error(capsys.readouterr().err)
    assert line == f"durer: {loop}: cannot write it: {os.strerror(errno.ELOOP)}"
    assert loop.is_symlink() and os.listdir(tmp_path) == ["loop.png"]


def test_snapshot_to_stdout_is_a_usage_error(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["--snapshot", "-"]) == 2
    captured = capsys.readouterr()
    assert "not to stdout" in one_line_error(captured.err)
    assert captured.out == "" and os.listdir(tmp_path) == []


@pytest.mark.slow
def test_snapshot_through_a_dangling_link_creates_its_target(tmp_path):
    link = tmp_path / "shot.png"
    link.symlink_to("made.png")
    assert cli.main(["--snapshot", str(link)]) == 0
    assert link.is_symlink()
    assert (tmp_path / "made.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(os.listdir(tmp_path)) == ["made.png", "shot.png"]




def test_export_into_a_fifo_and_through_a_link(paper, tmp_path):
    fifo = tmp_path / "pipe.svg"
    os.mkfifo(fifo)
    got = []
    reader = _read_in_background(fifo, got)
    try:
        export_picture(paper, str(fifo))
    finally:
        _release(reader, fifo)
    assert got and b"<svg" in got[0]
    (tmp_path / "real.pdf").write_bytes(b"old")
    (tmp_path / "link.pdf").symlink_to("real.pdf")
    export_picture(paper, str(tmp_path / "link.pdf"))
    assert (tmp_path / "link.pdf").is_symlink()
    assert (tmp_path / "real.pdf").read_bytes()[:5] == b"%PDF-"


def test_save_model_into_a_fifo_and_through_a_link(tmp_path):
    m = dc.cube()
    fifo = tmp_path / "pipe.durer"
    os.mkfifo(fifo)
    got = []
    reader = _read_in_background(fifo, got)
    try:
        dc.save_model(m, fifo)         # (fsync is on the temporary, a regular file)
    finally:
        _release(reader, fifo)
    (tmp_path / "real.durer").write_bytes(got[0])
    again = dc.load_model(tmp_path / "real.durer")
    assert (again.vertices == m.vertices).all()
    (tmp_path / "link.durer").symlink_to("real.durer")
    dc.save_model(m.translated((1, 0, 0)), tmp_path / "link.durer")
    assert (tmp_path / "link.durer").is_symlink()
    assert (dc.load_model(tmp_path / "real.durer").vertices == m.vertices + [1, 0, 0]).all()
