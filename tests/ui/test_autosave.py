"""Autosave on real file systems: failures are shown and retried, entries follow renames.

The recovery folder is a small tmpfs mounted where the studio looks for it (read-only,
or filled to the last byte); where no tmpfs can be mounted the test is skipped with the
reason. The timer itself fires: pytest-qt fails a test when a slot raises, so these
also show that nothing escapes from the QTimer.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from canvas_helpers import drop_type, node_point
from fs_mounts import fill, remount, small_tmpfs
from PySide6.QtWidgets import QMessageBox

from btstudio.doc.commands import SetMeta, SetParam
from btstudio.ui.window_files import AUTOSAVE_NOTICE, AUTOSAVE_RETRY_MS

Button = QMessageBox.StandardButton


def _fast(window, ms: int = 40) -> None:  # type: ignore[no-untyped-def]
    window.autosave_ms = ms
    window.autosave_timer.setInterval(ms)
    window.autosave_timer.start()


def _notice(window) -> str | None:  # type: ignore[no-untyped-def]
    found = window.notices.standing.get(AUTOSAVE_NOTICE)
    return found.text if found is not None else None


def test_read_only_recovery_folder_is_shown_retried_and_cleared(
    make_window, tree_file, tmp_path, qtbot
) -> None:  # type: ignore[no-untyped-def]
    with small_tmpfs(tmp_path / "recovery", readonly=True) as folder:
        window = make_window()
        tab = window.open_file(tree_file)
        tab.push(SetParam("retry", "attempts", 5))
        _fast(window)
        qtbot.waitUntil(lambda: _notice(window) is not None, timeout=5000)
        text = _notice(window)
        assert text == (
            f"autosave failed — unsaved changes are not backed up in {folder} "
            "(sample.yaml: Read-only file system); retrying every 0.04 s"
        )
        assert text in window.notices.banner_texts()  # the banner, non-modal
        assert text in window.problems.messages()  # and the Problems row
        remount(folder, readonly=False)
        qtbot.waitUntil(lambda: _notice(window) is None, timeout=5000)
        assert window.notices.banner_texts() == []
        entries = window.recovery.entries()
        assert [e.original for e in entries] == [tree_file]
        assert "attempts: 5" in entries[0].text()
        for t in window.all_tabs():
            t.stack.set_clean()
        window.autosave()
        assert window.recovery.entries() == []


def test_failing_autosave_retries_sooner_then_resumes_its_pace(
    make_window, tree_file, tmp_path
) -> None:  # type: ignore[no-untyped-def]
    with small_tmpfs(tmp_path / "recovery", readonly=True) as folder:
        window = make_window()
        tab = window.open_file(tree_file)
        tab.push(SetParam("retry", "attempts", 5))
        assert window.autosave() == 0
        assert window.autosave_timer.interval() == AUTOSAVE_RETRY_MS
        assert _notice(window) == (
            f"autosave failed — unsaved changes are not backed up in {folder} "
            "(sample.yaml: Read-only file system); retrying every 5 s"
        )
        remount(folder, readonly=False)
        assert window.autosave() == 1
        assert window.autosave_timer.interval() == window.autosave_ms and _notice(window) is None


def test_full_disk_is_shown_and_cleared_when_space_returns(
    make_window, tree_file, tmp_path, qtbot
) -> None:  # type: ignore[no-untyped-def]
    with small_tmpfs(tmp_path / "recovery", size_kb=64) as folder:
        filler = fill(folder)
        window = make_window()
        tab = window.open_file(tree_file)
        tab.push(SetParam("retry", "attempts", 3))
        _fast(window)
        qtbot.waitUntil(lambda: _notice(window) is not None, timeout=5000)
        assert _notice(window) == (
            f"autosave failed — unsaved changes are not backed up in {folder} "
            "(sample.yaml: No space left on device); retrying every 0.04 s"
        )
        assert sorted(p.name for p in folder.iterdir()) == ["filler.bin"]  # no litter
        filler.unlink()
        qtbot.waitUntil(lambda: _notice(window) is None, timeout=5000)
        assert len(window.recovery.entries()) == 1


def test_renamed_untitled_tree_leaves_no_stale_entry(make_window, tmp_path, dialogs) -> None:  # type: ignore[no-untyped-def]
    crashed = make_window()
    untitled = crashed.new_document()
    drop_type(untitled, "Sequence", node_point(untitled, "root"))
    assert crashed.autosave() == 1
    untitled.push(SetMeta("name", "hunting"))  # the designer names the tree
    assert crashed.autosave() == 1
    assert [e.title for e in crashed.recovery.entries()] == [untitled.title]
    assert len(list(crashed.recovery.folder.glob("*.yaml"))) == 1
    # Save As: the entry of the untitled tree goes with it
    dialogs.save_path = str(tmp_path / "hunting.yaml")
    assert crashed.save_as_dialog(untitled)
    assert crashed.recovery.entries() == []
    untitled.push(SetMeta("name", "x"))
    crashed.autosave()
    entries = crashed.recovery.entries()
    assert [e.original for e in entries] == [tmp_path / "hunting.yaml"]
    # Save As again to another name: the entry under the first file's key is dropped
    dialogs.save_path = str(tmp_path / "renamed.yaml")
    untitled.push(SetMeta("name", "y"))
    crashed.autosave()
    assert crashed.save_as_dialog(untitled)
    assert crashed.recovery.entries() == []
    fresh = make_window()
    assert fresh.offer_recovery() == [] and dialogs.kinds() == []  # nothing stale offered


def test_orphan_temp_files_in_the_recovery_folder_are_swept_at_start(make_window, tmp_path) -> None:  # type: ignore[no-untyped-def]
    folder = tmp_path / "recovery"
    folder.mkdir()
    old = time.time() - 3600
    orphan = folder / ".0123456789abcdef.yaml.btsave-k1l2m3n4.tmp"
    theirs = folder / ".0123456789abcdef.yaml.k1l2m3n4.tmp"  # not our naming pattern
    for path in (orphan, theirs):
        path.write_text("half a tree\n")
        os.utime(path, (old, old))
    window = make_window()
    assert window.offer_recovery() == []
    assert sorted(p.name for p in folder.iterdir()) == [theirs.name]


def test_orphans_beside_recent_files_are_swept_at_start(make_window, tree_file) -> None:  # type: ignore[no-untyped-def]
    first = make_window()
    first.open_file(tree_file)  # now a recent file
    orphan = Path(tree_file).parent / f".{Path(tree_file).name}.btsave-aaaa1111.tmp"
    orphan.write_text("half\n")
    old = time.time() - 3600
    os.utime(orphan, (old, old))
    fresh = make_window()
    fresh.offer_recovery()
    assert not orphan.exists() and Path(tree_file).exists()
