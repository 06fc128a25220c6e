"""Opening input files: regular files only, never a hang on a FIFO or device.

Every file btstudio reads (trees, species, aquariums, events, scenarios, recordings)
opens here. A FIFO, device, socket or directory given as an input is refused with one
located line (``file:0:0: cannot read file: it is a FIFO ...``) instead of blocking on
``open()`` or reading forever: the path is checked with ``stat`` first, opened with
``O_NONBLOCK`` (so even a FIFO swapped in after the check cannot block the open) and
checked again on the open descriptor.
"""

from __future__ import annotations

import os
import stat
from typing import BinaryIO

from btstudio.yamlio.problem import LoadError, Problem

_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO (named pipe)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def _kind(mode: int) -> str:
    for test, name in _KINDS:
        if test(mode):
            return name
    return "not a regular file"


def _refusal(name: str, mode: int) -> LoadError:
    kind = _kind(mode)
    if stat.S_ISDIR(mode):
        return LoadError([Problem(name, 0, 0, "cannot read file: it is a directory")])
    return LoadError(
        [Problem(name, 0, 0, f"cannot read file: it is {kind}; only regular files are read")]
    )


def _cannot(name: str, exc: OSError) -> LoadError:
    return LoadError([Problem(name, 0, 0, f"cannot read file: {exc.strerror or exc}")])


def open_regular(path: str | os.PathLike[str], name: str | None = None) -> BinaryIO:
    """Open ``path`` for binary reading if it is a regular file; else :class:`LoadError`
    (``name`` is the file as the messages show it, default the path)."""
    shown = name or os.fspath(path)
    try:
        mode = os.stat(path).st_mode
        if not stat.S_ISREG(mode):
            raise _refusal(shown, mode)
        flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0)
        fd = os.open(path, flags)
    except OSError as exc:
        raise _cannot(shown, exc) from None
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise _refusal(shown, mode)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


def read_regular(path: str | os.PathLike[str], limit: int, name: str | None = None) -> bytes:
    """The bytes of the regular file at ``path``, refused (located) above ``limit``."""
    shown = name or os.fspath(path)
    with open_regular(path, shown) as handle:
        try:
            size = os.fstat(handle.fileno()).st_size
            if size > limit:
                raise LoadError(
                    [Problem(shown, 0, 0, f"file is {size} bytes; at most {limit} are accepted")]
                )
            data = handle.read(limit + 1)
        except OSError as exc:
            raise _cannot(shown, exc) from None
    if len(data) > limit:
        raise LoadError([Problem(shown, 0, 0, f"file is over {limit} bytes; not accepted")])
    return data
