"""Writing a file so that a failure never destroys the old one, whatever is at the path.

What `replacing` does depends on what the path names (the rule of issue 21):

- nothing, or a regular file: a temporary file in the same folder is renamed over it
  in one step (os.replace), keeping an existing file's permission bits;
- a symbolic link: it is followed; the link stays and what it points to is replaced
  that way, in its own folder (a dangling link gets its target created, as open()
  would; a loop is the system's ELOOP error);
- anything else (a FIFO, a device such as /dev/null, a socket, a directory): it is
  opened and written in place, as open() would, from a temporary file written first.

The temporary file is `.NAME.partial-PID` (plus the writer's suffix), with NAME
shortened, and a hash of the whole name added, where the folder's limit on a name's
length demands it, so that any name the file system accepts can be saved.  A save
killed midway leaves such a file behind; the next save of the same file removes every
one whose process is gone, and never one whose process still runs.
"""

from __future__ import annotations

import contextlib
import errno
import hashlib
import os
import re
import shutil
import stat
import tempfile
import threading
from collections.abc import Iterator

from .._typing import PathLike

_MAX_LINKS = 40                   # as Linux's own limit on following links
_WIDEST_TAIL = ".partial-9999999999-999"   # the longest pid and counter we reserve room for
_MIDDLE = re.compile(r"(\d+)(?:-\d+)?")

_claimed: set[str] = set()        # temporary files this process is writing now
_claimed_lock = threading.Lock()


@contextlib.contextmanager
def replacing(path: PathLike, suffix: str = "") -> Iterator[str]:
    """A context manager for writing a file so that a failed write loses nothing.

    It yields a fresh temporary path beside `path`.  When the block succeeds, what
    it wrote goes to `path` by the module's rule (renamed over a regular file or a
    symlink's target, copied into a FIFO or device); when it raises, the temporary
    file is removed and `path` is left as it was.  A new file gets the permissions a
    plain open() would give it (0o666 less the umask); a replaced one keeps its own.

    Parameters
    ----------
    path : str or os.PathLike
        Where the file is to end up.
    suffix : str
        The temporary path's ending, for writers that choose the format by extension.

    Yields
    ------
    str
        The temporary path to write.

    Raises
    ------
    OSError
        As the file system says: ELOOP for a link loop, ENOENT for a missing folder...
    """
    path = os.fsdecode(os.fspath(path))
    try:
        st = os.stat(path)                # through every link; a loop raises ELOOP
    except FileNotFoundError:
        st = None                         # missing, or a dangling link
    writer = None
    if st is None or stat.S_ISREG(st.st_mode):
        target = _final_target(path)
        try:
            same = st is not None and os.path.samestat(st, os.stat(target))
        except OSError:
            same = False
        if st is None or same:
            writer = _replace(target, suffix, None if st is None else st.st_mode & 0o777)
    # a FIFO, a device...; or a link that names its file only to the kernel
    # (/proc/self/fd/N of a deleted file): through the links, as open() goes
    with writer or _in_place(path, suffix) as tmp:
        yield tmp


def _final_target(path: str) -> str:
    """`path` with the symbolic links of its last component followed to what they name
    (which may not exist yet).  A loop raises the system's ELOOP error."""
    hops = 0
    while True:
        try:
            st = os.lstat(path)
        except FileNotFoundError:
            return path
        if not stat.S_ISLNK(st.st_mode):
            return path
        hops += 1
        if hops > _MAX_LINKS:     # a loop through a missing name that stat did not see
            raise OSError(errno.ELOOP, os.strerror(errno.ELOOP), path)
        path = os.path.join(os.path.dirname(path), os.readlink(path))


@contextlib.contextmanager
def _replace(target: str, suffix: str, mode: int | None) -> Iterator[str]:
    folder, name = os.path.split(os.path.abspath(target))
    if not os.path.basename(target):
        raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), target)
    head = f".{partial_stem(name, suffix, _name_max(folder))}.partial-"
    _remove_stale(folder, head, suffix)
    tmp = _claim(folder, head, suffix)
    try:
        yield tmp
        os.chmod(tmp, _new_file_mode() if mode is None else mode)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise
    finally:
        with _claimed_lock:
            _claimed.discard(tmp)


@contextlib.contextmanager
def _in_place(target: str, suffix: str) -> Iterator[str]:
    """For what cannot be replaced: the writer writes a private temporary file, whose
    bytes are then written into `target` through open(), as any program would."""
    fd, tmp = tempfile.mkstemp(prefix="durer-partial-", suffix=suffix)
    os.close(fd)
    try:
        yield tmp
        with open(tmp, "rb") as src, open(target, "wb") as dst:
            shutil.copyfileobj(src, dst)
    finally:
        with contextlib.suppress(OSError):
            os.unlink(tmp)


def partial_stem(name: str, suffix: str, name_max: int = 255) -> str:
    """What stands for `name` in its temporary file's name: `name` itself when
    `.name.partial-PID-N` + `suffix` fits in `name_max` bytes for any pid, else the
    longest start of it that fits with `~` and 8 hex digits of its hash."""
    room = name_max - len(os.fsencode("." + _WIDEST_TAIL + suffix))
    encoded = os.fsencode(name)
    if len(encoded) <= room:
        return name
    mark = "~" + hashlib.sha256(encoded).hexdigest()[:8]
    room -= len(mark)
    kept, used = [], 0
    for ch in name:               # whole characters only, so the name stays readable
        n = len(os.fsencode(ch))
        if used + n > room:
            break
        kept.append(ch)
        used += n
    return "".join(kept) + mark


def _name_max(folder: str) -> int:
    try:
        return int(os.pathconf(folder, "PC_NAME_MAX"))
    except (OSError, ValueError, AttributeError):
        return 255


def _claim(folder: str, head: str, suffix: str) -> str:
    """Create and return `folder/head PID suffix`, or with -2, -3... when this process is
    already writing that name (two saves of one file at once)."""
    pid = os.getpid()
    n = 1
    while True:
        tmp = os.path.join(folder, f"{head}{pid}{'' if n == 1 else f'-{n}'}{suffix}")
        with _claimed_lock:
            if tmp not in _claimed:
                try:
                    os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600))
                except FileExistsError:
                    # our pid, yet not ours now: left by a dead process with our pid
                    try:
                        os.unlink(tmp)
                        continue
                    except OSError:
                        pass              # (not ours to remove after all): the next name
                else:
                    _claimed.add(tmp)
                    return tmp
        n += 1


def _remove_stale(folder: str, head: str, suffix: str) -> None:
    """Remove the temporary files of this name whose process is gone."""
    try:
        names = os.listdir(folder)
    except OSError:
        return
    for entry in names:
        if not (entry.startswith(head) and entry.endswith(suffix)):
            continue
        middle = _MIDDLE.fullmatch(entry[len(head):len(entry) - len(suffix)])
        if middle is None:
            continue
        path = os.path.join(folder, entry)
        pid = int(middle.group(1))
        if pid == os.getpid():
            with _claimed_lock:
                gone = path not in _claimed
        else:
            gone = _process_gone(pid)
        if gone:
            with contextlib.suppress(OSError):
                os.unlink(path)


def _process_gone(pid: int) -> bool:
    """True only when no process `pid` runs now (one we may not signal still runs)."""
    if pid <= 0:
        return False
    if os.name == "nt":
        return _windows_process_gone(pid)
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except (OSError, OverflowError):
        return False
    return False


def _windows_process_gone(pid: int) -> bool:     # pragma: no cover - not Windows here
    # (os.kill(pid, 0) would terminate the process on Windows)
    import ctypes
    kernel32 = ctypes.windll.kernel32    # type: ignore[attr-defined]  # windll: Windows' stubs only
    handle = kernel32.OpenProcess(0x1000, False, pid)   # PROCESS_QUERY_LIMITED_INFORMATION
    if not handle:
        return kernel32.GetLastError() == 87             # ERROR_INVALID_PARAMETER: no such pid
    try:
        code = ctypes.c_ulong()
        if not kernel32.GetExitCodeProcess(handle, ctypes.byref(code)):
            return False
        return code.value != 259                         # STILL_ACTIVE
    finally:
        kernel32.CloseHandle(handle)


def _new_file_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask
