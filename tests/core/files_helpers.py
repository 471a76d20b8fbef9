"""Writing a small model file and reading it back, for the format tests."""

import pytest

import durer_core as dc


def write(tmp_path, data, name):
    p = tmp_path / name
    p.write_bytes(data if isinstance(data, bytes) else data.encode())
    return p


def load_as(tmp_path, data, name):
    return dc.load_model(write(tmp_path, data, name))


def error_as(tmp_path, data, name):
    """The ModelFormatError that loading `data` as `name` raises, after checking the
    message starts with "path:line: " (or "path: " where no line applies)."""
    p = write(tmp_path, data, name)
    with pytest.raises(dc.ModelFormatError) as info:
        dc.load_model(p)
    e = info.value
    assert str(e).startswith(f"{p}:{e.line}: " if e.line is not None else f"{p}: ")
    assert e.path == str(p)
    return e
