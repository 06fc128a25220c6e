"""Small real file systems for the save tests: a tiny tmpfs (full disk) or a read-only one.

Mounting needs root (CAP_SYS_ADMIN) on Linux; elsewhere the test is skipped with the
reason, never faked.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest


def _mount(options: str, where: Path) -> str | None:
    """Mount a tmpfs at ``where``; ``None`` on success, else why not."""
    if not sys.platform.startswith("linux"):
        return "tmpfs mounts are a Linux feature"
    if os.geteuid() != 0:
        return "mounting a tmpfs needs root"
    mount = shutil.which("mount")
    if mount is None:
        return "no mount command"
    done = subprocess.run(
        [mount, "-t", "tmpfs", "-o", options, "tmpfs", str(where)],
        capture_output=True,
        text=True,
        check=False,
    )
    return None if done.returncode == 0 else f"cannot mount a tmpfs: {done.stderr.strip()}"


@contextmanager
def small_tmpfs(where: Path, size_kb: int = 64, readonly: bool = False) -> Iterator[Path]:
    """A fresh tmpfs of ``size_kb`` KiB at ``where`` (created), unmounted afterwards."""
    where.mkdir(parents=True, exist_ok=True)
    options = f"size={size_kb}k,mode=0755" + (",ro" if readonly else "")
    why = _mount(options, where)
    if why is not None:
        pytest.skip(why)
    try:
        yield where
    finally:
        subprocess.run(["umount", "-l", str(where)], capture_output=True, check=False)


def remount(where: Path, readonly: bool) -> None:
    """Switch a tmpfs of :func:`small_tmpfs` between read-only and read-write."""
    flag = "ro" if readonly else "rw"
    subprocess.run(["mount", "-o", f"remount,{flag}", str(where)], check=True)


def fill(where: Path) -> Path:
    """Fill the file system at ``where`` to the last byte; returns the filler file."""
    filler = where / "filler.bin"
    fd = os.open(filler, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    try:
        for chunk in (4096, 1):
            try:
                while True:
                    os.write(fd, b"\0" * chunk)
            except OSError:
                pass
    finally:
        os.close(fd)
    return filler
