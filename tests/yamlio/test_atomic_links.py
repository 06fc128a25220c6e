"""Atomic saves on a real file system: symlinks, owners, hard links, fsync, orphans."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest
from fs_mounts import fill, small_tmpfs

from btstudio.yamlio import atomic, atomic_write_bytes, atomic_write_text

OLD = time.time() - 3600  # an hour before this process: certainly older than it


def _names(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_symlink_is_written_through_and_stays_a_link(tmp_path: Path) -> None:
    real = tmp_path / "real" / "tree.yaml"
    real.parent.mkdir()
    real.write_text("old\n")
    link = tmp_path / "link.yaml"
    link.symlink_to(Path("real") / "tree.yaml")  # a relative link, as users make them
    atomic_write_text(link, "new\n")
    assert link.is_symlink() and os.readlink(link) == os.path.join("real", "tree.yaml")
    assert real.read_text() == "new\n"
    assert _names(tmp_path) == ["link.yaml", "real"] and _names(real.parent) == ["tree.yaml"]


def test_dangling_symlink_creates_its_target(tmp_path: Path) -> None:
    link = tmp_path / "link.yaml"
    link.symlink_to(tmp_path / "later.yaml")
    atomic_write_text(link, "born\n")
    assert link.is_symlink() and (tmp_path / "later.yaml").read_text() == "born\n"


def test_chain_of_links_writes_the_last_target(tmp_path: Path) -> None:
    (tmp_path / "end.yaml").write_text("old\n")
    (tmp_path / "mid.yaml").symlink_to("end.yaml")
    (tmp_path / "start.yaml").symlink_to("mid.yaml")
    atomic_write_text(tmp_path / "start.yaml", "new\n")
    assert (tmp_path / "end.yaml").read_text() == "new\n"
    assert (tmp_path / "mid.yaml").is_symlink() and (tmp_path / "start.yaml").is_symlink()


def test_mode_bits_are_kept_including_setgid(tmp_path: Path) -> None:
    target = tmp_path / "kept.yaml"
    target.write_text("old\n")
    target.chmod(0o2751)
    atomic_write_bytes(target, b"new\n")
    assert stat.S_IMODE(target.stat().st_mode) == 0o2751


@pytest.mark.skipif(os.geteuid() != 0, reason="giving a file to another user needs root")
def test_owner_and_group_are_kept(tmp_path: Path) -> None:
    target = tmp_path / "owned.yaml"
    target.write_text("old\n")
    os.chown(target, 4321, 8765)
    target.chmod(0o640)
    atomic_write_text(target, "new\n")
    info = target.stat()
    assert (info.st_uid, info.st_gid, stat.S_IMODE(info.st_mode)) == (4321, 8765, 0o640)
    assert target.read_text() == "new\n"


@pytest.mark.skipif(os.geteuid() != 0, reason="a folder of another group needs root")
def test_new_file_in_setgid_folder_gets_the_folder_group(tmp_path: Path) -> None:
    shared = tmp_path / "shared"
    shared.mkdir()
    os.chown(shared, 0, 7777)
    shared.chmod(0o2775)
    atomic_write_text(shared / "new.yaml", "a: 1\n")
    assert (shared / "new.yaml").stat().st_gid == 7777
    existing = shared / "theirs.yaml"
    existing.write_text("old\n")
    os.chown(existing, 0, 5555)  # a file whose group differs from the folder's keeps it
    atomic_write_text(existing, "new\n")
    assert existing.stat().st_gid == 5555


def test_hard_link_other_names_keep_the_old_content(tmp_path: Path) -> None:
    """Documented in atomic.py: the name written gets the new content; other names of
    the same file keep the old content and are no longer linked (atomicity wins)."""
    first = tmp_path / "a.yaml"
    first.write_text("old\n")
    second = tmp_path / "b.yaml"
    os.link(first, second)
    assert first.stat().st_nlink == 2
    atomic_write_text(first, "new\n")
    assert first.read_text() == "new\n" and second.read_text() == "old\n"
    assert first.stat().st_nlink == 1 and second.stat().st_nlink == 1


def test_temp_file_and_folder_are_fsynced_around_the_rename(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    calls: list[tuple[str, str]] = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(fd: int) -> None:
        calls.append(("fsync", os.readlink(f"/proc/self/fd/{fd}")))
        real_fsync(fd)

    def replace(src: str, dst: str) -> None:
        calls.append(("replace", os.fspath(dst)))
        real_replace(src, dst)

    monkeypatch.setattr(os, "fsync", fsync)
    monkeypatch.setattr(os, "replace", replace)
    target = tmp_path / "tree.yaml"
    atomic_write_text(target, "x: 1\n")
    assert [c[0] for c in calls] == ["fsync", "replace", "fsync"]
    assert atomic.TEMP_PATTERN.fullmatch(Path(calls[0][1]).name)
    assert calls[1][1] == str(target) and calls[2][1] == str(tmp_path)


def test_orphans_of_our_pattern_older_than_the_process_are_removed(tmp_path: Path) -> None:
    folder = tmp_path / "trees"
    folder.mkdir()
    orphan = folder / ".tree.yaml.btsave-ab12cd_9.tmp"
    fresh = folder / ".tree.yaml.btsave-zz12cd_9.tmp"  # another studio saving right now
    foreign = [
        folder / ".tree.yaml.ab12cd_9.tmp",  # someone else's naming
        folder / "notes.btsave-ab12cd_9.tmp",  # not hidden: not ours
        folder / ".x.yaml.btsave-ab12cd_9.tmp.bak",
    ]
    for path in (orphan, fresh, *foreign):
        path.write_text("half\n")
    for path in (orphan, *foreign):
        os.utime(path, (OLD, OLD))
    linked = folder / ".link.yaml.btsave-ab12cd_8.tmp"
    linked.symlink_to(tmp_path / "elsewhere")
    os.utime(linked, (OLD, OLD), follow_symlinks=False)
    atomic_write_text(folder / "tree.yaml", "new\n")
    left = _names(folder)
    assert orphan.name not in left
    assert {fresh.name, linked.name, "tree.yaml"} | {p.name for p in foreign} == set(left)


@pytest.mark.skipif(os.geteuid() != 0, reason="a file of another user needs root")
def test_orphans_of_other_users_are_left_alone(tmp_path: Path) -> None:
    theirs = tmp_path / ".tree.yaml.btsave-qq12cd_9.tmp"
    theirs.write_text("half\n")
    os.chown(theirs, 4321, 4321)
    os.utime(theirs, (OLD, OLD))
    assert atomic.remove_orphans(tmp_path) == 0 and theirs.exists()


def test_directory_target_is_refused_and_devices_are_written_into(tmp_path: Path) -> None:
    (tmp_path / "dir.yaml").mkdir()
    with pytest.raises(IsADirectoryError, match="Is a directory"):
        atomic_write_text(tmp_path / "dir.yaml", "x\n")
    atomic_write_text("/dev/null", "into the void\n")  # not replaced by a regular file
    assert stat.S_ISCHR(os.stat("/dev/null").st_mode)


def test_dev_stdout_as_a_pipe_is_written_into() -> None:
    script = (
        "from btstudio.yamlio import atomic_write_text; atomic_write_text('/dev/stdout', 'hi\\n')"
    )
    done = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, timeout=60, check=False
    )
    assert (done.returncode, done.stdout, done.stderr) == (0, "hi\n", "")


def test_disk_full_keeps_the_old_file_and_leaves_no_litter(tmp_path: Path) -> None:
    with small_tmpfs(tmp_path / "disk", size_kb=64) as disk:
        target = disk / "tree.yaml"
        atomic_write_text(target, "old\n")
        filler = fill(disk)
        with pytest.raises(OSError) as caught:
            atomic_write_bytes(target, b"n" * 20_000)
        assert caught.value.errno == 28  # ENOSPC
        assert target.read_text() == "old\n"
        assert _names(disk) == ["filler.bin", "tree.yaml"]
        filler.unlink()
        atomic_write_text(target, "new\n")
        assert target.read_text() == "new\n"
