"""replacing(): the one way every file of ours is written."""

import os

import pytest

from durer_core.files.atomic import replacing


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
