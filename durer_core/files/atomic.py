"""Writing a file so that a failure never destroys the old one."""

from __future__ import annotations

import contextlib
import os
import tempfile


@contextlib.contextmanager
def replacing(path, suffix: str = ""):
    """Yield a fresh temporary path in `path`'s folder, ending in `suffix` (for writers
    that choose the format by extension).  When the block succeeds, the temporary
    file replaces `path` in one step (os.replace); when it raises, the temporary file
    is removed and `path` is left as it was.

    The new file gets the permissions a plain open() would give it (those of the file
    it replaces, else 0o666 less the umask), not mkstemp's private 0o600.
    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{os.path.basename(path)}.", suffix=suffix,
                               dir=folder)
    os.close(fd)
    try:
        yield tmp
        os.chmod(tmp, _mode_for(path))
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _mode_for(path: str) -> int:
    try:
        return os.stat(path).st_mode & 0o777
    except OSError:
        umask = os.umask(0)
        os.umask(umask)
        return 0o666 & ~umask
