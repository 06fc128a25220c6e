"""A weighted RandomSelector keeps one weight per child through every structural edit,
in the same undo step (a lone delete used to leave the tree invalid)."""

from __future__ import annotations

from btstudio.doc import edits
from btstudio.doc.command_stack import CommandStack
from btstudio.doc.commands import AddNode, ReorderNode
from btstudio.doc.document import TreeDocument
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_file import validate_tree
from btstudio.engine.node_types import make_registry


def _mock(node_id: str) -> NodeData:
    return NodeData(node_id, "Mock", params={"statuses": ["SUCCESS"]})


def make() -> tuple[TreeDocument, CommandStack]:
    pick = NodeData(
        "pick",
        "RandomSelector",
        params={"weights": [1.0, 2.0, 5.0]},
        children=[_mock("a"), _mock("b"), _mock("c")],
    )
    doc = TreeDocument(
        TreeData("w", NodeData("root", "Sequence", children=[pick])), make_registry()
    )
    return doc, CommandStack(doc)


def push(doc: TreeDocument, stack: CommandStack, command) -> None:  # type: ignore[no-untyped-def]
    stack.push(edits.keep_weights(doc, command))


def weights(doc: TreeDocument) -> list[float]:
    return list(doc.node("pick").params["weights"])


def children(doc: TreeDocument) -> list[str]:
    return doc.children_ids("pick")


def test_deleting_a_child_drops_its_weight_and_undo_restores_both() -> None:
    doc, stack = make()
    push(doc, stack, edits.delete(doc, ["b"]))
    assert children(doc) == ["a", "c"] and weights(doc) == [1.0, 5.0]
    assert validate_tree(doc.tree, doc.registry, "w.yaml") == []
    assert len(stack) == 1  # one undo step
    stack.undo()
    assert children(doc) == ["a", "b", "c"] and weights(doc) == [1.0, 2.0, 5.0]
    stack.redo()
    assert weights(doc) == [1.0, 5.0]


def test_an_added_child_gets_the_mean_weight_where_it_lands() -> None:
    doc, stack = make()
    push(doc, stack, AddNode("pick", _mock("d"), 1))
    assert children(doc) == ["a", "d", "b", "c"]
    assert weights(doc) == [1.0, 8.0 / 3.0, 2.0, 5.0]
    stack.undo()
    assert weights(doc) == [1.0, 2.0, 5.0]


def test_reordering_keeps_each_child_its_weight() -> None:
    doc, stack = make()
    push(doc, stack, ReorderNode(doc, "c", -2))
    assert children(doc) == ["c", "a", "b"] and weights(doc) == [5.0, 1.0, 2.0]
    stack.undo()
    assert children(doc) == ["a", "b", "c"] and weights(doc) == [1.0, 2.0, 5.0]


def test_wrapping_keeps_the_weight_on_the_wrapper_and_unwrapping_shares_it() -> None:
    doc, stack = make()
    command, wrapper = edits.wrap(doc, ["b"], "Sequence")
    push(doc, stack, command)
    assert children(doc) == ["a", wrapper, "c"] and weights(doc) == [1.0, 2.0, 5.0]
    push(doc, stack, AddNode(wrapper, _mock("e")))
    push(doc, stack, edits.unwrap(doc, [wrapper]))
    assert children(doc) == ["a", "b", "e", "c"] and weights(doc) == [1.0, 1.0, 1.0, 5.0]


def test_moving_a_child_out_to_another_parent() -> None:
    doc, stack = make()
    push(doc, stack, edits.move(doc, ["a"], "root", None))
    assert children(doc) == ["b", "c"] and weights(doc) == [2.0, 5.0]
    stack.undo()
    assert weights(doc) == [1.0, 2.0, 5.0] and children(doc) == ["a", "b", "c"]


def test_edits_elsewhere_are_not_wrapped() -> None:
    doc, _stack = make()
    command = AddNode("root", _mock("z"))
    assert edits.keep_weights(doc, command) is not command  # structural: wrapped
    plain = TreeDocument(
        TreeData("p", NodeData("root", "Sequence", children=[_mock("a")])), doc.registry
    )
    other = AddNode("root", _mock("z"))
    assert edits.keep_weights(plain, other) is other  # no weighted selector: as is
