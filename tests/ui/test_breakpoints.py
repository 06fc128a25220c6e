"""F9 breakpoints are debugger state: markers and a per-user sidecar, never the tree."""

from __future__ import annotations

from pathlib import Path

from btstudio.ui.breakpoints import load_sidecar, sidecar_path
from btstudio.ui.menus import build_context_menu


def _breakpoint_menu(window, node_id: str):  # type: ignore[no-untyped-def]
    menu = build_context_menu(window, node_id)
    sub = next(m for m in menu.findChildren(type(menu)) if m.objectName() == "menu.breakpoint")
    return {a.objectName(): a for a in sub.actions() if a.objectName()}


def test_f9_toggles_a_marker_and_leaves_document_and_file_alone(window, tree_file: Path) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    before = tree_file.read_bytes()
    tab.select(["idle"])
    window.action_map["toggle_breakpoint"].trigger()
    assert not tab.dirty and tree_file.read_bytes() == before
    assert tab.scene.items_by_id["idle"].breakpoint == "plain"
    assert list(load_sidecar(tree_file)) == ["idle"]
    window.action_map["toggle_breakpoint"].trigger()
    assert tab.scene.items_by_id["idle"].breakpoint is None
    assert not sidecar_path(tree_file).exists() and tree_file.read_bytes() == before
    assert not tab.dirty


def test_fish_and_condition_from_the_markers_menu(window, dialogs, tree_file: Path) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    tab.select(["run"])
    window.toggle_breakpoint()
    dialogs.text = ("3", True)
    _breakpoint_menu(window, "run")["bp.fish"].trigger()
    dialogs.text = ("status == FAILED", True)
    _breakpoint_menu(window, "run")["bp.condition"].trigger()
    bp = window.breakpoints.of(tab.doc)["run"]
    assert (bp.fish, bp.condition, bp.enabled) == (3, "status == FAILED", True)
    assert tab.scene.items_by_id["run"].breakpoint == "conditional"
    dialogs.text = ("open('x')", True)
    _breakpoint_menu(window, "run")["bp.condition"].trigger()
    assert window.breakpoints.of(tab.doc)["run"].condition == "status == FAILED"  # refused
    _breakpoint_menu(window, "run")["bp.enable"].trigger()
    assert tab.scene.items_by_id["run"].breakpoint == "disabled"
    saved = load_sidecar(tree_file)["run"]
    assert (saved.fish, saved.condition, saved.enabled) == (3, "status == FAILED", False)
    assert not tab.dirty


def test_breakpoints_come_back_with_the_file(make_window, tree_file: Path) -> None:  # type: ignore[no-untyped-def]
    first = make_window()
    tab = first.open_file(tree_file)
    tab.select(["scared"])
    first.toggle_breakpoint()
    first.close()
    second = make_window()
    again = second.open_file(tree_file)
    assert again.scene.items_by_id["scared"].breakpoint == "plain"
    assert list(second.breakpoints.of(again.doc)) == ["scared"]


def test_the_breakpoint_node_type_stays(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    tab.select(["idle"])
    window.action_map["breakpoint_node"].trigger()
    assert tab.doc.node(tab.doc.parent_id("idle") or "").type == "Breakpoint"
    assert tab.dirty
