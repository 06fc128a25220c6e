"""Extract to subtree and Inline subtree: one undoable command each; the document's
bytes come back exactly after extract -> undo and after extract -> inline; undo deletes
the new file only when the command created it and it is unchanged."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from btstudio.doc.command_stack import CommandStack
from btstudio.doc.document import EditError, TreeDocument
from btstudio.doc.subtree_edits import ExtractSubtree, InlineSubtree
from btstudio.doc.tree_file import dump_tree, load_expanded_tree, load_tree
from btstudio.engine.node_types import make_registry

ROOT = Path(__file__).resolve().parents[2]
REGISTRY = make_registry()


@pytest.fixture
def doc(tmp_path: Path) -> TreeDocument:
    path = tmp_path / "trees" / "community_fish.yaml"
    path.parent.mkdir()
    shutil.copy(ROOT / "trees" / "community_fish.yaml", path)
    return TreeDocument(load_tree(path, REGISTRY), REGISTRY, path)


def test_extract_moves_the_subtree_and_its_profiles_to_a_new_file(doc: TreeDocument) -> None:
    assert doc.path is not None
    target = doc.path.parent / "common" / "rest.yaml"
    before = load_expanded_tree(doc.path, REGISTRY)
    stack = CommandStack(doc)
    stack.push(ExtractSubtree("rest", target))
    assert stack.history()[-1] == "extract rest to rest.yaml"
    node = doc.node("rest")
    assert (node.type, node.params, node.children) == ("SubTree", {"file": "common/rest.yaml"}, [])
    written = load_tree(target, REGISTRY)
    assert written.name == "rest" and written.root.id == "rest"
    assert [n.id for n in written.nodes()] == [
        "rest",
        "needs_rest",
        "rest_time",
        "tired",
        "go_to_rest_place",
        "rest_levelled",
    ]
    assert list(written.steering) == ["go_rest", "rest"]  # the profiles it uses
    assert target.read_text() == dump_tree(written)  # canonical form
    # saved, the including tree runs what it ran, with the rest branch's ids prefixed
    doc.path.write_text(dump_tree(doc.tree))
    after = load_expanded_tree(doc.path, REGISTRY)
    rest = after.find("rest")
    assert rest is not None and [c.id for c in rest.children] == ["rest/rest"]
    assert [n.type for n in after.nodes() if n.type != "SubTree"] == [
        n.type for n in before.nodes()
    ]


def test_extract_then_undo_gives_back_the_bytes_and_deletes_the_new_file(
    doc: TreeDocument,
) -> None:
    assert doc.path is not None
    original = dump_tree(doc.tree)
    target = doc.path.parent / "flee.yaml"
    stack = CommandStack(doc)
    stack.push(ExtractSubtree("flee", target))
    assert target.exists() and dump_tree(doc.tree) != original
    stack.undo()
    assert dump_tree(doc.tree) == original
    assert not target.exists()
    stack.redo()
    assert target.exists() and doc.node("flee").type == "SubTree"


def test_undo_keeps_a_new_file_that_was_edited_since(doc: TreeDocument) -> None:
    assert doc.path is not None
    target = doc.path.parent / "flee.yaml"
    stack = CommandStack(doc)
    stack.push(ExtractSubtree("flee", target))
    target.write_text(target.read_text().replace("name: Flee\n", "name: Run away\n"))
    stack.undo()
    assert doc.node("flee").type == "Sequence"
    assert "Run away" in target.read_text()  # the designer's edit stays


def test_extract_never_overwrites_another_file(doc: TreeDocument) -> None:
    assert doc.path is not None
    target = doc.path.parent / "taken.yaml"
    target.write_text("mine\n")
    with pytest.raises(EditError, match="'taken.yaml' exists already; choose another name"):
        CommandStack(doc).push(ExtractSubtree("flee", target))
    assert target.read_text() == "mine\n" and doc.node("flee").type == "Sequence"


def test_extract_then_inline_gives_back_the_bytes(doc: TreeDocument) -> None:
    assert doc.path is not None
    original = dump_tree(doc.tree)
    stack = CommandStack(doc)
    for node_id in ("fight", "root"):  # a branch, then the whole tree
        target = doc.path.parent / "common" / f"{node_id}.yaml"
        stack.push(ExtractSubtree(node_id, target))
        stack.push(InlineSubtree(node_id))
        assert dump_tree(doc.tree) == original
        stack.undo()
        assert doc.node(node_id).type == "SubTree"
        stack.undo()
        assert dump_tree(doc.tree) == original


def test_inline_renames_clashing_ids_and_adds_missing_profiles(
    doc: TreeDocument, tmp_path: Path
) -> None:
    assert doc.path is not None
    sub = doc.path.parent / "extra.yaml"
    sub.write_text(
        "btstudio: tree/1\nname: extra\nroot:\n  id: eat\n  type: Wander\n"
        "  params:\n    profile: drift\nsteering:\n  drift:\n    behaviours:\n"
        "      - type: wander\n        weight: 1.0\n"
    )
    stack = CommandStack(doc)
    from btstudio.doc.commands import AddNode
    from btstudio.doc.tree_data import NodeData

    stack.push(AddNode("wander", NodeData("extra", "SubTree", params={"file": "extra.yaml"}), 0))
    stack.push(InlineSubtree("extra"))
    assert doc.children_ids("wander")[0] == "eat_2"  # 'eat' is taken by the Feed branch
    assert doc.tree.steering["drift"] == {"behaviours": [{"type": "wander", "weight": 1.0}]}
    stack.undo()
    assert "drift" not in doc.tree.steering and doc.node("extra").type == "SubTree"


def test_inline_refuses_a_broken_reference(doc: TreeDocument) -> None:
    from btstudio.doc.commands import AddNode
    from btstudio.doc.tree_data import NodeData

    stack = CommandStack(doc)
    stack.push(AddNode("wander", NodeData("gone", "SubTree", params={"file": "gone.yaml"})))
    with pytest.raises(EditError, match="cannot inline 'gone.yaml': "):
        stack.push(InlineSubtree("gone"))
