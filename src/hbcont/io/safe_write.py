"""Safe file writes: exclusive temporary files, renames, a lock per output, output checks before computing.

Every file hbcont writes (HDF5 results, study files, figures) goes through :func:`write_atomically`:

* the temporary file is created in the target's folder with an unpredictable name
  (``.<name>.tmp-XXXXXXXX``, :func:`tempfile.mkstemp`: ``O_CREAT | O_EXCL | O_NOFOLLOW``, mode 0600),
  and written through that open descriptor only, so a planted symlink is never followed;
* it is flushed, ``fsync``-ed and renamed over the target (``os.replace``): a killed run leaves
  the old file or the new one, never a half-written one (the rename replaces a symlink at the
  target itself, not the file it points to);
* read-modify-write (``save(..., append=True)``) happens under :func:`locked`: an exclusive
  ``flock`` on a side file ``.<name>.lock``, so two runs appending to one file both keep their
  branches.  A lock held longer than :data:`LOCK_WAIT` seconds (a study writes for its whole
  run) refuses the second writer with an :class:`~hbcont.errors.InputError` instead.

:func:`check_output_path` is what the commands call before computing: the folder exists (or
can be created) and is writable, the target is not a folder, FIFO, device or socket.
"""
from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import shutil
import stat
import tempfile
import threading
import time
from pathlib import Path

from ..errors import InputError

#: seconds a writer waits for another one's lock before it gives up
LOCK_WAIT = 60.0
#: seconds between attempts to take a lock
LOCK_POLL = 0.05

_HELD: dict = {}                 # lock path -> [fd, depth]: locks this process holds (re-entrant)
_HELD_GUARD = threading.Lock()
_UMASK = os.umask(0)
os.umask(_UMASK)
#: permissions of a new file (as ``open`` would create it under the process's umask)
NEW_FILE_MODE = 0o666 & ~_UMASK


def _kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO"), (stat.S_ISCHR, "a character device"),
                       (stat.S_ISBLK, "a block device"), (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a regular file"


def existing_kind(path: Path) -> str | None:
    """None when ``path`` does not exist or is a regular file (through symlinks), else what it is ("a FIFO", ...).

    Parameters
    ----------
    path : Path

    Returns
    -------
    str or None
    """
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return None if not os.path.islink(path) else "a dangling symlink"
    except OSError as exc:
        return f"not accessible ({exc.strerror})"
    return None if stat.S_ISREG(st.st_mode) else _kind(st.st_mode)


def _probe_folder(folder: Path, option: str, path) -> None:
    """The nearest existing ancestor of ``folder`` is a folder we can create files in."""
    probe = folder
    while not probe.exists() and probe != probe.parent:
        if probe.is_symlink():
            break
        probe = probe.parent
    if not probe.is_dir():
        raise InputError(option, str(path), f"{probe} is not a folder; give a path inside a folder")
    try:
        fd, name = tempfile.mkstemp(dir=probe, prefix=".hbcont-probe-")
    except OSError as exc:
        raise InputError(option, str(path), f"cannot write in the folder {probe} ({exc.strerror}); "
                         "choose a writable folder") from None
    os.close(fd)
    os.unlink(name)


def check_output_path(path, option: str = "-o") -> Path:
    """Refuse an output location that cannot be written, before any computation.

    Parameters
    ----------
    path : str or Path
        The file to be written.
    option : str
        The option named in messages (default ``"-o"``).

    Returns
    -------
    Path

    Raises
    ------
    InputError
        The target is a folder, a FIFO, a device or a socket; a parent is not a folder; the
        folder is not writable.
    """
    p = Path(path)
    kind = existing_kind(p)
    if kind == "a directory":
        raise InputError(option, str(path), f"is a directory; give a file name such as {p / 'out.h5'}")
    if kind is not None:
        raise InputError(option, str(path), f"is {kind}, not a regular file; give a file name")
    _probe_folder(p.parent, option, path)
    return p


def _lock_path(path: Path) -> Path:
    return path.with_name(f".{path.name}.lock")


def _acquire(path: Path, lock: Path, wait: float) -> int:
    deadline = time.monotonic() + wait
    while True:
        try:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT | os.O_NOFOLLOW | os.O_CLOEXEC, NEW_FILE_MODE)
        except OSError as exc:
            raise InputError("file", str(path), f"cannot create its lock file {lock.name} ({exc.strerror}); "
                             "remove it if it is not a regular file, or choose a writable folder") from None
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError as exc:
            os.close(fd)
            if exc.errno not in (errno.EWOULDBLOCK, errno.EAGAIN, errno.EACCES):
                raise
            if time.monotonic() >= deadline:
                raise InputError("file", str(path), "another hbcont process is writing it; wait for it to finish or choose another "
                                 "file") from None
            time.sleep(LOCK_POLL)
            continue
        # the holder before us may have removed the lock file after we opened it: use the current one
        try:
            same = os.stat(lock, follow_symlinks=False).st_ino == os.fstat(fd).st_ino
        except FileNotFoundError:
            same = False
        if same:
            return fd
        os.close(fd)


@contextlib.contextmanager
def locked(path, wait: float = LOCK_WAIT):
    """Hold the exclusive write lock of ``path`` (re-entrant within this process).

    Parameters
    ----------
    path : str or Path
        The file to be written.
    wait : float
        Seconds to wait for another process's lock (default :data:`LOCK_WAIT`; 0: refuse at once).

    Yields
    ------
    Path
        ``path``.

    Raises
    ------
    InputError
        The lock is still held by another process after ``wait`` seconds.
    """
    path = Path(path)
    lock = _lock_path(path.absolute())
    key = str(lock)
    with _HELD_GUARD:
        held = _HELD.get(key)
        if held is not None:
            held[1] += 1
    if held is None:
        path.absolute().parent.mkdir(parents=True, exist_ok=True)
        fd = _acquire(path, lock, wait)
        with _HELD_GUARD:
            _HELD[key] = held = [fd, 1]
    try:
        yield path
    finally:
        with _HELD_GUARD:
            held[1] -= 1
            last = held[1] == 0
            if last:
                del _HELD[key]
        if last:
            with contextlib.suppress(OSError):
                os.unlink(lock)   # while still locked: a waiter sees the new inode and retries
            os.close(held[0])


def write_atomically(path, fill, *, copy_from=None, h5=True) -> Path:
    """Write ``path`` through an exclusive temporary sibling, then rename it over ``path``.

    Parameters
    ----------
    path : str or Path
        The target; missing parent folders are created.
    fill : callable
        ``fill(h5py.File)`` (``h5=True``) or ``fill(binary file object)``.
    copy_from : Path, optional
        Start from a copy of this file (an HDF5 file opened ``r+``).
    h5 : bool
        The content is an HDF5 file built by h5py (default True).

    Returns
    -------
    Path

    Raises
    ------
    InputError
        ``path`` is a folder or not a regular file.
    """
    path = Path(path)
    kind = existing_kind(path)
    if kind is not None:
        raise InputError("path", str(path), f"is {kind}; give a file name such as out.h5")
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.tmp-")
    try:
        with os.fdopen(fd, "w+b") as fh:
            os.fchmod(fh.fileno(), _mode_of(path))
            if copy_from is not None:
                with open(copy_from, "rb") as src:
                    shutil.copyfileobj(src, fh)
                fh.seek(0)
            if h5:
                import h5py
                with h5py.File(fh, "r+" if copy_from is not None else "w", track_order=True) as f:
                    fill(f)
                    f.flush()
            else:
                fill(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
        _sync_folder(path.parent)
    finally:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
    return path


def _mode_of(path: Path) -> int:
    """The permissions of the file being replaced, else those of a new file."""
    try:
        return stat.S_IMODE(os.stat(path).st_mode)
    except OSError:
        return NEW_FILE_MODE


def _sync_folder(folder: Path) -> None:
    """fsync the folder so that the rename itself is on disk (best effort)."""
    try:
        fd = os.open(folder, os.O_RDONLY | os.O_DIRECTORY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


__all__ = ["LOCK_WAIT", "check_output_path", "existing_kind", "locked", "write_atomically"]
