"""Atomic writes: whole old or whole new content, sensible permissions, no litter."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from btstudio.yamlio import atomic_write_bytes, atomic_write_text


def test_new_file_gets_umask_permissions_not_private(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        target = tmp_path / "new.yaml"
        atomic_write_text(target, "a: 1\n")
    finally:
        os.umask(old)
    assert stat.S_IMODE(target.stat().st_mode) == 0o644
    assert target.read_bytes() == b"a: 1\n"


def test_existing_file_keeps_its_permissions(tmp_path: Path) -> None:
    target = tmp_path / "kept.yaml"
    target.write_text("old\n")
    target.chmod(0o640)
    atomic_write_bytes(target, b"new\n")
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    assert target.read_bytes() == b"new\n"


def test_failed_write_leaves_old_content_and_no_temp_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "tree.yaml"
    target.write_text("old\n")

    def broken_replace(src: str, dst: str) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError, match="disk full"):
        atomic_write_text(target, "new\n")
    assert target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["tree.yaml"]
