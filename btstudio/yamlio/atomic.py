"""Atomic file writes: a crash mid-save never leaves a half-written file.

Every file btstudio writes (trees, recovery files, breakpoint sidecars, recordings,
reports, sweeps, PNGs) goes through :func:`atomic_write_bytes`:

- the data goes to a temporary file ``.<name>.btsave-XXXXXXXX.tmp`` in the target's
  folder, which is flushed and fsynced, then renamed over the target (``os.replace``,
  atomic on POSIX), and the folder is fsynced so the rename itself survives a crash;
- a **symlink** is written through: the file it points to gets the new content and the
  link stays a link (a dangling link creates its target);
- an existing file keeps its **mode** (setuid/setgid/sticky bits included), **owner and
  group** where the process may set them (a non-root user keeps the group when a member
  of it; otherwise the new file is the user's, as any editor's save would be); a new
  file gets ``0o666`` minus the umask, and in a setgid folder the folder's group (the
  kernel's rule, left alone);
- a **hard-linked** file (more than one name) is replaced at the name written: that name
  gets the new content, the other names keep the old content and are no longer linked to
  it (an in-place write would keep the link but could leave half a file after a crash;
  atomicity wins);
- a FIFO or device (``/dev/stdout``, ``/dev/null``) is written straight into, since it
  cannot be replaced; a directory is refused (``IsADirectoryError``);
- temporary files of this naming pattern that a killed process left behind, older than
  the current process and owned by its user, are removed the first time this process
  saves into that folder (and by :func:`remove_orphans`, which the studio calls at start
  for its recovery folder). Nobody else's files match the pattern.
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import stat
import tempfile
import time
from pathlib import Path

TEMP_MARK = ".btsave-"
#: The names of our temporary files (mkstemp's 8 random characters).
TEMP_PATTERN = re.compile(r"\..*\.btsave-[a-z0-9_]{8}\.tmp", re.DOTALL)
_NAME_ROOM = 120  # characters of the target's name kept in the temp name (NAME_MAX 255)
_IMPORTED = time.time()
_cleaned: set[str] = set()  # folders already swept by this process


def _process_start() -> float:
    """When this process started (Unix time); the module's import time if unknown.

    On Linux from ``/proc`` (boot time in whole seconds, rounded down, plus the start
    tick): up to a second early, which only ever spares a file, never removes one."""
    try:
        with open("/proc/self/stat", encoding="ascii") as handle:
            fields = handle.read().rsplit(")", 1)[1].split()
        ticks = int(fields[19])  # field 22 of proc(5): starttime, after "pid (comm) state"
        with open("/proc/stat", encoding="ascii") as handle:
            boot = next(int(line.split()[1]) for line in handle if line.startswith("btime "))
        return min(_IMPORTED, boot + ticks / os.sysconf("SC_CLK_TCK"))
    except (OSError, ValueError, IndexError, StopIteration):
        return _IMPORTED


PROCESS_START = _process_start()


def remove_orphans(folder: str | os.PathLike[str]) -> int:
    """Delete our orphan temporary files in ``folder``; returns how many were removed.

    Only regular files whose name matches :data:`TEMP_PATTERN`, owned by this process's
    user and last modified before this process started: a save in progress in another
    studio (newer than us) or anyone else's file is never touched.
    """
    removed = 0
    uid = os.geteuid() if hasattr(os, "geteuid") else None
    try:
        entries = list(os.scandir(folder))
    except OSError:
        return 0
    for entry in entries:
        if not TEMP_PATTERN.fullmatch(entry.name):
            continue
        try:
            info = entry.stat(follow_symlinks=False)
            if not stat.S_ISREG(info.st_mode) or info.st_mtime >= PROCESS_START:
                continue
            if uid is not None and info.st_uid != uid:
                continue
            os.unlink(entry.path)
            removed += 1
        except OSError:
            continue
    return removed


def _new_file_mode() -> int:
    """``0o666`` minus the umask (``mkstemp`` alone would leave the file private, 0o600)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def _keep_owner(fd: int, old: os.stat_result) -> None:
    """Give the new file the old one's owner and group, as far as we are allowed."""
    if not hasattr(os, "fchown"):
        return
    now = os.fstat(fd)
    if (now.st_uid, now.st_gid) == (old.st_uid, old.st_gid):
        return
    try:
        os.fchown(fd, old.st_uid, old.st_gid)
    except PermissionError:
        with contextlib.suppress(PermissionError):
            os.fchown(fd, -1, old.st_gid)  # a member of the group may keep it


def _sync_folder(folder: Path) -> None:
    """fsync a folder so a rename in it is on disk (not possible on every system)."""
    if os.name != "posix":
        return
    fd = os.open(folder, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    try:
        os.fsync(fd)
    except OSError as exc:  # some file systems refuse fsync on a folder
        if exc.errno not in (errno.EINVAL, errno.ENOTSUP, errno.EBADF):
            raise
    finally:
        os.close(fd)


def _write_stream(target: Path, data: bytes) -> None:
    """Write into a FIFO or device, which cannot be replaced by a rename."""
    with open(target, "wb") as handle:
        handle.write(data)


def atomic_write_bytes(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` via a temporary file in the same folder and a rename.

    Readers see either the old or the new content, never a mix; symlinks are written
    through, mode / owner / group kept (see the module docstring, also for hard links).
    """
    try:
        old: os.stat_result | None = os.stat(path)  # through the links, as open() would
    except FileNotFoundError:
        old = None
    if old is not None and stat.S_ISDIR(old.st_mode):
        raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), os.fspath(path))
    if old is not None and not stat.S_ISREG(old.st_mode):
        _write_stream(Path(path), data)  # /dev/stdout may resolve to no path at all
        return
    target = Path(os.path.realpath(path))
    folder = target.parent
    folder.mkdir(parents=True, exist_ok=True)
    if str(folder) not in _cleaned:
        _cleaned.add(str(folder))
        remove_orphans(folder)
    prefix = f".{target.name[:_NAME_ROOM]}{TEMP_MARK}"
    fd, tmp = tempfile.mkstemp(prefix=prefix, suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as handle:
            if old is not None:
                _keep_owner(handle.fileno(), old)
            os.chmod(tmp, stat.S_IMODE(old.st_mode) if old else _new_file_mode())
            handle.write(data)
            handle.flush()
            os.fsync(handle.fileno())
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    _sync_folder(folder)


def atomic_write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write UTF-8 text atomically (see :func:`atomic_write_bytes`)."""
    atomic_write_bytes(path, text.encode("utf-8"))
