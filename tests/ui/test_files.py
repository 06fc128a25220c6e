"""Files in the studio: save/reopen, broken files, unsaved prompt, crash recovery."""

from __future__ import annotations

from pathlib import Path

from canvas_helpers import drop_type, node_point
from PySide6.QtWidgets import QMessageBox

from btstudio.doc.commands import SetParam
from btstudio.doc.tree_file import dump_tree, load_tree
from btstudio.engine.node_types import make_registry

Button = QMessageBox.StandardButton


def test_save_and_reopen_gives_identical_document_and_bytes(
    window, tree_file, tmp_path, dialogs
) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    original = tree_file.read_bytes()
    assert tab.text().encode("utf-8") == original  # untouched document dumps the same bytes
    assert drop_type(tab, "Mock", node_point(tab, "flee"))
    tab.push(SetParam("retry", "attempts", 4))
    tab.doc.node("idle").ui["comment"] = "kept"  # ui data travels through the file
    out = tmp_path / "saved.yaml"
    dialogs.save_path = str(out)
    window.action_map["save_as"].trigger()
    assert out.is_file() and tab.doc.path == out and not tab.dirty
    saved = out.read_bytes()
    assert saved == tab.text().encode("utf-8")
    second = make_registry()
    reloaded = load_tree(out, second)
    assert dump_tree(reloaded).encode("utf-8") == saved
    assert reloaded.find("retry").params == {"attempts": 4}
    assert [n.id for n in reloaded.nodes()] == [n.id for n in tab.doc.nodes()]
    window.close_current_tab()
    tab2 = window.open_file(out)
    assert tab2 is not None and [n.id for n in tab2.doc.nodes()] == [n.id for n in reloaded.nodes()]
    window.action_map["save"].trigger()
    assert out.read_bytes() == saved
    assert not list(tmp_path.glob(".saved.yaml.*.tmp"))  # atomic write left nothing behind


def test_title_shows_file_and_unsaved_mark(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    assert window.windowTitle() == "sample.yaml — btstudio"
    tab.push(SetParam("retry", "attempts", 3))
    assert window.windowTitle() == "sample.yaml* — btstudio"
    assert window.tabs.tabText(0) == "sample.yaml*"
    assert window.action_map["undo"].text() == "&Undo set attempts of retry"
    tab.undo()
    assert window.windowTitle() == "sample.yaml — btstudio"
    assert not window.action_map["undo"].isEnabled() and window.action_map["redo"].isEnabled()


def test_broken_file_opens_nothing_and_shows_errors(make_window, tmp_path, dialogs) -> None:  # type: ignore[no-untyped-def]
    broken = tmp_path / "broken.yaml"
    text = "btstudio: tree/1\nname: b\nroot:\n  id: root\n  type: Sequense\n  children: []\n"
    broken.write_text(text)
    window = make_window()
    dialogs.question = [Button.Cancel]
    assert window.open_file(broken) is None
    assert window.tabs.count() == 0
    kind, title, message = dialogs.shown[-1]
    assert kind == "question" and title == "Cannot open broken.yaml"
    assert f"{broken}:5:9:" in message and "Sequense" in message
    assert window.last_load_errors and window.last_load_errors[0].startswith(f"{broken}:5:9:")
    assert broken.read_text() == text  # never modified


def test_unreadable_file_is_refused(make_window, tmp_path, dialogs) -> None:  # type: ignore[no-untyped-def]
    bad = tmp_path / "bad.yaml"
    bad.write_text("btstudio: tree/1\nname: [unclosed\n")
    window = make_window()
    assert window.open_file(bad) is None and window.tabs.count() == 0
    kind, title, message = dialogs.shown[-1]
    assert kind == "critical" and f"{bad}:" in message


def test_file_with_problems_can_be_opened_anyway(make_window, tmp_path, dialogs) -> None:  # type: ignore[no-untyped-def]
    wip = tmp_path / "wip.yaml"
    wip.write_text("btstudio: tree/1\nname: w\nroot:\n  id: root\n  type: Sequence\n")
    window = make_window()
    dialogs.question = [Button.Open]
    tab = window.open_file(wip)
    assert tab is not None and window.problems.topLevelItemCount() == 1
    assert window.problems.topLevelItem(0).text(0) == "root"


def test_unsaved_changes_prompt_on_close(make_window, tree_file, dialogs) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    tab = window.open_file(tree_file)
    tab.push(SetParam("retry", "attempts", 7))
    dialogs.question = [Button.Cancel]
    assert not window.close()
    assert window.isVisible() and dialogs.shown[-1][1] == "Unsaved changes"
    dialogs.question = [Button.Save]
    assert window.close()
    assert load_tree(tree_file, make_registry()).find("retry").params["attempts"] == 7


def test_discard_on_tab_close(make_window, tree_file, dialogs) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    tab = window.open_file(tree_file)
    before = tree_file.read_bytes()
    tab.push(SetParam("retry", "attempts", 9))
    dialogs.question = [Button.Discard]
    assert window.close_current_tab()
    assert window.tabs.count() == 0 and tree_file.read_bytes() == before


def test_recovery_after_simulated_crash(make_window, tree_file, tmp_path, dialogs) -> None:  # type: ignore[no-untyped-def]
    crashed = make_window()
    tab = crashed.open_file(tree_file)
    tab.push(SetParam("retry", "attempts", 6))
    untitled = crashed.new_document()
    drop_type(untitled, "Sequence", node_point(untitled, "root"))
    assert crashed.autosave() == 2
    # the process dies here: no close, no save; a new studio starts with the same folders
    fresh = make_window()
    dialogs.question = [Button.Yes, Button.Yes]
    recovered = fresh.offer_recovery()
    assert len(recovered) == 2
    by_path = {t.doc.path: t for t in recovered}
    again = by_path[tree_file]
    assert again.doc.node("retry").params["attempts"] == 6 and again.dirty
    assert fresh.windowTitle().endswith("* — btstudio")
    assert by_path[None].doc.children_ids("root")
    assert load_tree(tree_file, make_registry()).find("retry").params["attempts"] == 2
    fresh.save_tab(again)
    assert load_tree(tree_file, make_registry()).find("retry").params["attempts"] == 6
    for t in fresh.all_tabs():
        t.stack.set_clean()
    fresh.autosave()
    for t in crashed.all_tabs():
        t.stack.set_clean()
    crashed.autosave()
    assert fresh.recovery.entries() == []


def test_recovery_declined_is_discarded(make_window, tree_file, dialogs) -> None:  # type: ignore[no-untyped-def]
    crashed = make_window()
    tab = crashed.open_file(tree_file)
    tab.push(SetParam("retry", "attempts", 6))
    crashed.autosave()
    fresh = make_window()
    dialogs.question = [Button.No]
    assert fresh.offer_recovery() == [] and fresh.recovery.entries() == []


def test_recent_files_menu(make_window, tree_file, tmp_path) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    window.open_file(tree_file)
    assert window.recent_files()[0] == Path(tree_file).resolve()
    other = make_window()
    actions = other.recent_menu.actions()
    assert [a.text() for a in actions] == ["sample.yaml"]
    actions[0].trigger()
    assert other.tab() is not None and other.tab().doc.path == tree_file
