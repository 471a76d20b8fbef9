"""replacing(): the one way every file of ours is written."""

import contextlib
import errno
import os
import socket
import stat
import subprocess
import sys
import threading

import pytest

from durer_core.files.atomic import partial_stem, replacing


def test_success_replaces_and_leaves_no_temporary(tmp_path):
    p = tmp_path / "a.json"
    p.write_text("old")
    with replacing(p, ".json") as tmp:
        assert tmp.endswith(".json") and os.path.dirname(tmp) == str(tmp_path)
        with open(tmp, "w") as f:
            f.write("new")
    assert p.read_text() == "new"
    assert os.listdir(tmp_path) == ["a.json"]


def test_failure_keeps_the_old_file_and_removes_the_temporary(tmp_path):
    p = tmp_path / "a.png"
    p.write_text("old")
    with pytest.raises(RuntimeError):
        with replacing(p, ".png") as tmp:
            with open(tmp, "w") as f:
                f.write("half")
            raise RuntimeError("the writer failed")
    assert p.read_text() == "old"
    assert os.listdir(tmp_path) == ["a.png"]


def test_permissions_are_those_of_a_plain_open(tmp_path):
    umask = os.umask(0o022)
    try:
        fresh = tmp_path / "fresh.txt"
        with replacing(fresh) as tmp:
            open(tmp, "w").close()
        assert fresh.stat().st_mode & 0o777 == 0o644          # not mkstemp's 0600
        kept = tmp_path / "kept.txt"
        kept.write_text("x")
        kept.chmod(0o640)
        with replacing(kept) as tmp:
            open(tmp, "w").close()
        assert kept.stat().st_mode & 0o777 == 0o640
    finally:
        os.umask(umask)


def test_a_missing_folder_is_an_os_error(tmp_path):
    with pytest.raises(OSError):
        with replacing(tmp_path / "no" / "a.txt"):
            pass


# -- what is at the path (issue 21) -------------------------------------------------------
def _write(path, data: bytes, suffix: str = ""):
    with replacing(path, suffix) as tmp:
        with open(tmp, "wb") as f:
            f.write(data)


def test_a_symlink_stays_and_its_target_is_replaced_in_its_own_folder(tmp_path):
    there = tmp_path / "there"
    there.mkdir()
    target = there / "real.json"
    target.write_bytes(b"old")
    target.chmod(0o640)
    link = tmp_path / "link.json"
    link.symlink_to(os.path.join("there", "real.json"))       # relative, to its own folder
    old_inode = target.stat().st_ino
    _write(link, b"new", ".json")
    assert link.is_symlink() and os.readlink(link) == os.path.join("there", "real.json")
    assert target.read_bytes() == b"new"
    assert target.stat().st_ino != old_inode                  # replaced, not rewritten
    assert target.stat().st_mode & 0o777 == 0o640
    assert sorted(os.listdir(tmp_path)) == ["link.json", "there"]
    assert os.listdir(there) == ["real.json"]


def test_a_chain_of_links_is_followed_to_the_end(tmp_path):
    (tmp_path / "real").write_bytes(b"old")
    (tmp_path / "b").symlink_to("real")
    (tmp_path / "a").symlink_to(tmp_path / "b")                # absolute, then relative
    _write(tmp_path / "a", b"new")
    assert (tmp_path / "a").is_symlink() and (tmp_path / "b").is_symlink()
    assert (tmp_path / "real").read_bytes() == b"new"


def test_a_dangling_link_creates_its_target_as_open_would(tmp_path):
    umask = os.umask(0o027)
    try:
        (tmp_path / "sub").mkdir()
        link = tmp_path / "link.durer"
        link.symlink_to(os.path.join("sub", "new.durer"))
        _write(link, b"made", ".tmp")
    finally:
        os.umask(umask)
    made = tmp_path / "sub" / "new.durer"
    assert link.is_symlink() and made.read_bytes() == b"made"
    assert made.stat().st_mode & 0o777 == 0o640
    assert os.listdir(tmp_path / "sub") == ["new.durer"]


def test_a_dangling_link_into_a_missing_folder_is_the_systems_error(tmp_path):
    link = tmp_path / "link"
    link.symlink_to(tmp_path / "nowhere" / "x")
    with pytest.raises(FileNotFoundError):
        _write(link, b"x")
    assert link.is_symlink() and os.listdir(tmp_path) == ["link"]


@pytest.mark.parametrize("pair", [False, True])
def test_a_link_loop_is_the_systems_eloop(tmp_path, pair):
    a = tmp_path / "a"
    if pair:
        a.symlink_to("b")
        (tmp_path / "b").symlink_to("a")
    else:
        a.symlink_to("a")
    with pytest.raises(OSError) as e:
        _write(a, b"x")
    assert e.value.errno == errno.ELOOP
    assert e.value.strerror == os.strerror(errno.ELOOP)
    assert a.is_symlink() and sorted(os.listdir(tmp_path)) == (["a", "b"] if pair else ["a"])


def _reader(fifo, got):
    reader = threading.Thread(target=lambda: got.append(fifo.read_bytes()), daemon=True)
    reader.start()
    return reader


def _release(reader, fifo):
    """Wait for the reader; one that still waits for a writer gets end-of-file."""
    reader.join(10)
    if reader.is_alive():
        with contextlib.suppress(OSError):
            os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
        reader.join(10)


def test_a_fifo_is_written_in_place_and_its_reader_gets_everything(tmp_path):
    fifo = tmp_path / "pipe.json"
    os.mkfifo(fifo)
    data = bytes(range(256)) * 4096                           # 1 MiB, more than a pipe holds
    got = []
    reader = _reader(fifo, got)
    try:
        _write(fifo, data, ".json")
    finally:
        _release(reader, fifo)
    assert not reader.is_alive() and got == [data]
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)               # still a FIFO
    assert os.listdir(tmp_path) == ["pipe.json"]               # nothing left beside it


def test_a_link_to_a_fifo_writes_into_the_fifo(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    (tmp_path / "link").symlink_to("pipe")
    got = []
    reader = _reader(fifo, got)
    try:
        _write(tmp_path / "link", b"through the link")
    finally:
        _release(reader, fifo)
    assert got == [b"through the link"]
    assert (tmp_path / "link").is_symlink() and stat.S_ISFIFO(os.lstat(fifo).st_mode)


@pytest.mark.skipif(not os.access("/dev/null", os.W_OK), reason="/dev/null is not writable")
def test_dev_null_stays_a_device(tmp_path):
    before = os.stat("/dev/null")
    _write("/dev/null", b"gone", ".json")
    after = os.stat("/dev/null")
    assert stat.S_ISCHR(after.st_mode) and after.st_rdev == before.st_rdev
    assert after.st_ino == before.st_ino


@pytest.mark.skipif(not os.access("/dev/full", os.W_OK), reason="/dev/full is not writable")
def test_dev_full_says_the_device_is_full():
    with pytest.raises(OSError) as e:
        _write("/dev/full", b"x" * 100000, ".json")
    assert e.value.errno == errno.ENOSPC
    assert stat.S_ISCHR(os.stat("/dev/full").st_mode)


def test_a_failed_writer_leaves_a_fifo_unopened(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(RuntimeError):                        # would block in open() otherwise
        with replacing(fifo) as tmp:
            raise RuntimeError(tmp)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)


def test_a_socket_is_opened_as_open_would_and_refused_likewise(tmp_path):
    path = str(tmp_path / "sock")
    s = socket.socket(socket.AF_UNIX)
    try:
        s.bind(path)
        with pytest.raises(OSError) as e:
            _write(path, b"x")
        with pytest.raises(OSError) as plain:
            open(path, "wb")
        assert e.value.errno == plain.value.errno
        assert stat.S_ISSOCK(os.lstat(path).st_mode)
    finally:
        s.close()


def test_a_directory_is_not_replaced(tmp_path):
    d = tmp_path / "d.json"
    d.mkdir()
    with pytest.raises(IsADirectoryError):
        _write(d, b"x", ".json")
    assert d.is_dir() and os.listdir(tmp_path) == ["d.json"]


# -- temporary names ------------------------------------------------------------------------
def _temporaries(folder):
    return [n for n in os.listdir(folder) if ".partial-" in n]


def test_the_temporary_says_what_it_is_and_whose_it_is(tmp_path):
    p = tmp_path / "model.durer"
    with replacing(p, ".tmp") as tmp:
        assert os.path.basename(tmp) == f".model.durer.partial-{os.getpid()}.tmp"
        open(tmp, "w").close()


@pytest.mark.parametrize("length", [200, 241, 242, 250, 255])
def test_any_name_the_file_system_accepts_saves(tmp_path, length):
    name = ("n" * length)[:length - 5] + ".json"
    assert len(name) == length
    p = tmp_path / name
    p.write_bytes(b"plain open accepts it")                 # the file system's own limit
    with replacing(p, ".json") as tmp:
        assert len(os.fsencode(os.path.basename(tmp))) <= 255
        assert tmp.endswith(".json")
        with open(tmp, "wb") as f:
            f.write(b"new")
    assert p.read_bytes() == b"new" and os.listdir(tmp_path) == [name]


def test_a_long_name_of_multibyte_characters_saves(tmp_path):
    name = "ü" * 125 + ".durer"                               # 256 bytes... one too many
    name = name[1:]                                          # 254 bytes
    assert len(os.fsencode(name)) == 254
    _write(tmp_path / name, b"x", ".tmp")
    assert (tmp_path / name).read_bytes() == b"x"


def test_shortened_stems_are_distinct_for_distinct_names():
    a = partial_stem("a" * 250 + "1.png", ".png")
    b = partial_stem("a" * 250 + "2.png", ".png")
    assert a != b and a.startswith("a" * 100) and "~" in a
    assert len(os.fsencode(f".{a}.partial-4194304-999.png")) <= 255
    assert partial_stem("short.png", ".png") == "short.png"


def _dead_pid():
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid                   # reaped: no process has it (until reused)


@pytest.mark.parametrize("length", [10, 255])
def test_a_later_save_removes_a_stale_partial_of_a_dead_process(tmp_path, length):
    name = ("m" * length)[:length - 6] + ".durer"
    p = tmp_path / name
    stem = partial_stem(name, ".tmp")
    dead = _dead_pid()
    stale = tmp_path / f".{stem}.partial-{dead}.tmp"
    stale.write_bytes(b"half a save" * 1000)
    other = tmp_path / f".other.durer.partial-{dead}.tmp"   # another file's: not ours
    other.write_bytes(b"")
    _write(p, b"saved", ".tmp")
    assert p.read_bytes() == b"saved"
    assert not stale.exists() and other.exists()


def test_a_partial_of_a_running_process_is_never_removed(tmp_path):
    p = tmp_path / "model.durer"
    child = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        live = tmp_path / f".model.durer.partial-{child.pid}.tmp"
        live.write_bytes(b"another save under way")
        live2 = tmp_path / f".model.durer.partial-{child.pid}-2.tmp"
        live2.write_bytes(b"")
        _write(p, b"saved", ".tmp")
        assert live.read_bytes() == b"another save under way" and live2.exists()
    finally:
        child.kill()
        child.wait()
    _write(p, b"again", ".tmp")                            # now it is gone: removed
    assert sorted(os.listdir(tmp_path)) == ["model.durer"]


def test_a_stale_partial_with_our_own_pid_is_removed_but_not_a_save_under_way(tmp_path):
    p = tmp_path / "m.txt"
    mine = tmp_path / f".m.txt.partial-{os.getpid()}.tmp"
    mine.write_bytes(b"left by a dead process that had our pid")
    with replacing(p, ".tmp") as first:
        assert first == str(mine)
        assert os.path.getsize(first) == 0                 # a fresh one
        with replacing(p, ".tmp") as second:             # a second save at once
            assert second != first and os.path.exists(first)
            assert os.path.basename(second) == f".m.txt.partial-{os.getpid()}-2.tmp"
            open(second, "w").close()
        assert os.path.exists(first)                       # not taken for stale
        with open(first, "w") as f:
            f.write("first")
    assert p.read_text() == "first" and os.listdir(tmp_path) == ["m.txt"]


def test_a_bytes_path_is_written_like_a_str(tmp_path):
    p = os.fsencode(str(tmp_path / "b.json"))
    _write(p, b"x", ".json")
    assert (tmp_path / "b.json").read_bytes() == b"x"


@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="no /proc/self/fd")
def test_a_proc_fd_link_to_a_pipe_is_written_through(tmp_path):
    """/dev/stdout and /proc/self/fd/N are links whose text ("pipe:[1234]") is no
    path: they are written through, as open() goes, not resolved by hand."""
    r, w = os.pipe()
    try:
        _write(f"/proc/self/fd/{w}", b"down the pipe")
        os.close(w)
        w = None
        assert os.read(r, 100) == b"down the pipe"
    finally:
        os.close(r)
        if w is not None:
            os.close(w)


@pytest.mark.skipif(not os.path.isdir("/proc/self/fd"), reason="no /proc/self/fd")
def test_a_proc_fd_link_to_a_deleted_file_writes_into_that_file(tmp_path):
    p = tmp_path / "gone.txt"
    with open(p, "w+b") as f:
        p.unlink()
        _write(f"/proc/self/fd/{f.fileno()}", b"still there")
        f.seek(0)
        assert f.read() == b"still there"
    assert os.listdir(tmp_path) == []
