"""The editor's SubTree support, driven through real widgets: the palette's Subtrees
(drag a tree file onto the canvas), the SubTree card (file name, red when broken, with
the located reason), expand in place with live statuses, open in its own tab, Extract
to subtree / Inline subtree as one undo step each, hot reload through an included file."""

from __future__ import annotations

import shutil
from pathlib import Path

from canvas_helpers import click, node_point
from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QColor, QDropEvent
from PySide6.QtWidgets import QMessageBox

from btstudio.doc.tree_file import dump_tree, load_tree
from btstudio.engine.node_types import make_registry
from btstudio.ui.canvas.subtree_item import InnerItem, SubtreeItem
from btstudio.ui.subtree_actions import ACTIONS

ROOT = Path(__file__).resolve().parents[2]
REGISTRY = make_registry()

MAIN = """btstudio: tree/1
name: main
root:
  id: root
  type: Sequence
  children:
    - id: first
      type: Mock
      params:
        statuses: [SUCCESS]
"""


def _project(tmp_path: Path) -> Path:
    trees = tmp_path / "trees"
    (trees / "common").mkdir(parents=True)
    shutil.copy(ROOT / "trees" / "common" / "flee.yaml", trees / "common" / "flee.yaml")
    (trees / "main.yaml").write_text(MAIN)
    return trees


def _drop_file(tab, palette, rel: str, node_id: str) -> bool:  # type: ignore[no-untyped-def]
    mime = palette.tree.mimeData([palette.file_items[rel]])  # what the palette drags
    event = QDropEvent(
        QPointF(node_point(tab, node_id)),
        Qt.DropAction.CopyAction,
        mime,
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
    )
    tab.view.dropEvent(event)
    return event.isAccepted()


def test_palette_lists_tree_files_and_a_drag_adds_a_subtree_node(make_window, tmp_path) -> None:  # type: ignore[no-untyped-def]
    trees = _project(tmp_path)
    window = make_window()
    palette = window.node_palette
    assert palette.list_tree_files(trees) == ["common/flee.yaml", "main.yaml"]
    group = palette.file_items["common/flee.yaml"].parent()
    assert group is not None and group.text(0) == "Subtrees"
    tab = window.open_file(trees / "main.yaml")
    assert _drop_file(tab, palette, "common/flee.yaml", "root")
    node = tab.doc.node("flee")
    assert (node.type, node.params) == ("SubTree", {"file": "common/flee.yaml"})
    assert tab.doc.children_ids("root") == ["first", "flee"]
    assert tab.stack.history()[-1] == "add SubTree"
    item = tab.scene.items_by_id["flee"]
    assert isinstance(item, SubtreeItem) and item.lines == ["\u2192 common/flee.yaml"]
    assert tab.problems == []
    # a tree file in a sub folder of the edited one is named relative to it
    (trees / "common" / "main_copy.yaml").write_text(MAIN.replace("name: main", "name: c"))
    palette.list_tree_files()
    tab2 = window.open_file(trees / "common" / "main_copy.yaml")
    assert _drop_file(tab2, palette, "main.yaml", "root")
    assert tab2.doc.node("main").params == {"file": "../main.yaml"}


def test_a_broken_reference_is_a_red_card_with_the_located_reason(
    make_window, dialogs, tmp_path
) -> None:  # type: ignore[no-untyped-def]
    trees = _project(tmp_path)
    text = MAIN + "    - {id: gone, type: SubTree, params: {file: common/gone.yaml}}\n"
    (trees / "main.yaml").write_text(text)
    window = make_window()
    dialogs.question = [QMessageBox.StandardButton.Open]  # "open it anyway to fix it?"
    tab = window.open_file(trees / "main.yaml")
    assert tab is not None
    item = tab.scene.items_by_id["gone"]
    assert isinstance(item, SubtreeItem)
    looked = trees / "common" / "gone.yaml"
    reason = f"subtree file 'common/gone.yaml' not found (looked for {looked})"
    assert item.reason == reason
    assert [str(p) for p in tab.problems] == [f"{trees / 'main.yaml'}:0:0: [node 'gone'] {reason}"]
    tab.view.fit()
    image = tab.view.grab().toImage()
    box = tab.view.mapFromScene(item.sceneBoundingRect()).boundingRect()
    body = [
        QColor(image.pixel(x, y))
        for x in range(box.left() + 8, box.right() - 8, 3)
        for y in range(box.top() + 26, box.bottom() - 8, 3)
    ]
    reddish = [c for c in body if c.red() > c.green() + 30 and c.red() > c.blue() + 20]
    assert len(reddish) > 0.6 * len(body)  # a red card (a sound one is blue-grey)
    other = tab.view.mapFromScene(tab.scene.items_by_id["first"].sceneBoundingRect())
    r = other.boundingRect()
    sound = QColor(image.pixel(r.center().x(), r.bottom() - 10))
    assert sound.red() < sound.blue()


def test_expand_in_place_shows_live_statuses_by_prefixed_id(make_window, tmp_path) -> None:  # type: ignore[no-untyped-def]
    trees = _project(tmp_path)
    window = make_window()
    tab = window.open_file(trees / "main.yaml")
    palette = window.node_palette
    palette.list_tree_files(trees)
    _drop_file(tab, palette, "common/flee.yaml", "root")
    item = tab.scene.items_by_id["flee"]
    assert isinstance(item, SubtreeItem)
    small = item.size
    tab.select(["flee"])
    window.action_map["expand_subtree"].trigger()
    assert set(item.inner) == {"flee/flee", "flee/panic_check", "flee/flee_threat"}
    assert item.size[0] >= small[0] and item.size[1] > small[1] + 40
    inner = item.inner["flee/panic_check"]
    assert (
        isinstance(inner, InnerItem) and not inner.flags() & inner.GraphicsItemFlag.ItemIsSelectable
    )
    assert tab.shows_node("flee/panic_check") and not tab.shows_node("flee/nothing")
    tab.set_statuses({"flee": "RUNNING", "flee/flee": "RUNNING", "flee/panic_check": "SUCCESS"})
    assert (item.status, inner.status, item.inner["flee/flee_threat"].status) == (
        "RUNNING",
        "SUCCESS",
        None,
    )
    tab.revalidate()  # a new resolution of the same file keeps the cards and their statuses
    assert item.inner["flee/panic_check"] is inner and inner.status == "SUCCESS"
    assert tab.doc.ids() == {"root", "first", "flee"}  # read-only: the document is unchanged
    tab.select([])
    click(tab, tab.view.mapFromScene(inner.sceneBoundingRect().center()))
    assert tab.selected() == ["flee"]  # a click inside the subtree picks its SubTree card
    window.action_map["expand_subtree"].trigger()
    assert item.inner == {} and item.size == small


def test_open_subtree_file_opens_it_in_its_own_tab(make_window, tmp_path) -> None:  # type: ignore[no-untyped-def]
    trees = _project(tmp_path)
    (trees / "main.yaml").write_text(
        MAIN + "    - {id: flee, type: SubTree, params: {file: common/flee.yaml}}\n"
    )
    window = make_window()
    tab = window.open_file(trees / "main.yaml")
    tab.select(["flee"])
    window.action_map["open_subtree"].trigger()
    front = window.tab()
    assert front is not tab and front.doc.path == trees / "common" / "flee.yaml"
    assert window.tabs.count() == 2


def test_extract_and_inline_through_the_menus_are_one_undo_step_each(
    make_window, dialogs, tmp_path
) -> None:  # type: ignore[no-untyped-def]
    trees = tmp_path / "trees"
    trees.mkdir()
    shutil.copy(ROOT / "trees" / "community_fish.yaml", trees / "community_fish.yaml")
    window = make_window()
    tab = window.open_file(trees / "community_fish.yaml")
    original = dump_tree(tab.doc.tree)
    target = trees / "common" / "feeding.yaml"
    dialogs.save_path = str(target)
    tab.select(["feed"])
    window.action_map["extract_subtree"].trigger()
    assert tab.doc.node("feed").params == {"file": "common/feeding.yaml"}
    assert load_tree(target, REGISTRY).root.id == "feed"
    assert tab.problems == []
    window.on_tab("undo")
    assert dump_tree(tab.doc.tree) == original and not target.exists()
    window.on_tab("redo")
    tab.select(["feed"])
    window.action_map["inline_subtree"].trigger()
    assert dump_tree(tab.doc.tree) == original
    assert tab.stack.history()[-2:] == ["extract feed to feeding.yaml", "inline subtree feed"]


def test_editing_an_included_file_in_the_studio_reloads_the_trees_using_it(
    make_window, tmp_path
) -> None:  # type: ignore[no-untyped-def]
    from btstudio.doc.commands import SetParam
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource

    window = make_window()
    rest = ROOT / "trees" / "common" / "rest.yaml"
    tab = window.open_file(rest)
    src = SessionSource.from_files(seed=4, fish_count=8)
    panel = install(window, src, threaded=False)
    panel.view.pause()
    users = sorted(n for n, s in src.session.trees.items() if s.uses(rest))
    assert users == ["peaceful_fish", "schooling_fish", "territorial_fish"][: len(users)]
    assert users
    tab.push(SetParam("rest_levelled", "profile", "pause"))
    assert panel.link.reload_now()
    assert sorted(panel.link.reloads) == users
    for name in users:
        node = src.session.trees[name].tree.node("rest/rest_levelled")
        assert node.leaf.params["profile"] == "pause"
    assert rest.read_text() == dump_tree(load_tree(rest, REGISTRY))  # nothing saved


def test_the_subtree_shortcuts_clash_with_no_other(make_window) -> None:  # type: ignore[no-untyped-def]
    window = make_window(show=False)
    keys = [
        (key.toString(), name)
        for name, action in window.action_map.items()
        for key in action.shortcuts()
    ]
    for text, name in keys:
        if name in ACTIONS:
            assert [n for t, n in keys if t == text] == [name], text
    assert window.action_map["expand_subtree"].shortcut().toString() == "Ctrl+T"
    assert window.action_map["open_subtree"].shortcut().toString() == "Ctrl+Shift+T"
