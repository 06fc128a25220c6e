"""Headless model-level tests: every command does, undoes and redoes exactly."""

from __future__ import annotations

import pytest

from btstudio.doc import clipboard, edits
from btstudio.doc import events as ev
from btstudio.doc.command_stack import CommandStack
from btstudio.doc.commands import (
    AddNode,
    MoveNode,
    RemoveNode,
    RenameNode,
    ReorderNode,
    SetMeta,
    SetName,
    SetParam,
    SetProfile,
    SetUi,
    WrapNodes,
)
from btstudio.doc.document import EditError, TreeDocument
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.engine.node_types import make_registry


def shape(node: NodeData) -> object:
    """Ids, types, params and ui of a subtree as nested tuples (for exact comparison)."""
    return (
        node.id,
        node.type,
        node.name,
        sorted(node.params.items()),
        sorted(node.ui.items()),
        [shape(c) for c in node.children],
    )


def make_doc() -> TreeDocument:
    root = NodeData(
        "root",
        "PrioritySelector",
        children=[
            NodeData(
                "flee",
                "Sequence",
                children=[
                    NodeData("m1", "Mock", params={"statuses": ["SUCCESS"]}),
                    NodeData("m2", "Mock", params={"statuses": ["RUNNING"]}),
                ],
            ),
            NodeData(
                "retry",
                "Retry",
                params={"attempts": 2},
                children=[
                    NodeData("m3", "Mock", params={"statuses": ["FAILED"]}),
                ],
            ),
            NodeData("idle", "Mock", params={"statuses": ["RUNNING"]}),
        ],
    )
    tree = TreeData("t", root, steering={"cruise": {"combiner": "weighted_sum", "behaviours": []}})
    return TreeDocument(tree, make_registry())


@pytest.fixture
def doc() -> TreeDocument:
    return make_doc()


def roundtrip(doc: TreeDocument, command) -> tuple[object, object]:  # type: ignore[no-untyped-def]
    """Push, undo, redo; assert undo restores exactly and redo repeats exactly."""
    stack = CommandStack(doc)
    before = shape(doc.root)
    stack.push(command)
    after = shape(doc.root)
    assert after != before or command.text.startswith("steering")
    stack.undo()
    assert shape(doc.root) == before
    stack.redo()
    assert shape(doc.root) == after
    return before, after


def test_add_node_inserts_at_index_and_emits(doc: TreeDocument) -> None:
    seen: list[ev.DocEvent] = []
    doc.events.connect(seen.append)
    roundtrip(doc, AddNode("flee", NodeData("new", "Mock", params={"statuses": ["SUCCESS"]}), 1))
    assert doc.children_ids("flee") == ["m1", "new", "m2"]
    assert seen[0] == ev.NodeAdded("flee", 1, "new")
    structural = [e for e in seen if not isinstance(e, ev.CleanChanged)]
    assert isinstance(structural[1], ev.NodeRemoved) and isinstance(structural[2], ev.NodeAdded)
    assert doc.parent_id("new") == "flee"


def test_add_refuses_full_decorator_and_leaf(doc: TreeDocument) -> None:
    with pytest.raises(EditError, match="'retry' takes exactly 1 child"):
        CommandStack(doc).push(AddNode("retry", NodeData("x", "Mock")))
    with pytest.raises(EditError, match="'idle' takes no children"):
        CommandStack(doc).push(AddNode("idle", NodeData("x", "Mock")))
    assert "x" not in doc


def test_remove_node_and_its_subtree(doc: TreeDocument) -> None:
    roundtrip(doc, RemoveNode("flee"))
    stack = CommandStack(doc)
    assert "m1" not in doc and "flee" not in doc
    assert doc.children_ids("root") == ["retry", "idle"]
    with pytest.raises(EditError, match="root cannot be deleted"):
        stack.push(RemoveNode("root"))


def test_move_node_reparents(doc: TreeDocument) -> None:
    roundtrip(doc, MoveNode("idle", "flee", 0))
    assert doc.children_ids("flee") == ["idle", "m1", "m2"]
    assert doc.parent_id("idle") == "flee"
    with pytest.raises(EditError, match="own subtree"):
        doc.apply_move("flee", "m1", 0)


def test_reorder_node_moves_among_siblings(doc: TreeDocument) -> None:
    roundtrip(doc, ReorderNode(doc, "idle", -2))
    assert doc.children_ids("root") == ["idle", "flee", "retry"]


def test_set_param_and_merge_into_one_step(doc: TreeDocument) -> None:
    roundtrip(doc, SetParam("retry", "attempts", 5))
    assert doc.node("retry").params["attempts"] == 5
    doc = make_doc()
    stack = CommandStack(doc)
    for value in (3, 4, 7):
        stack.push(SetParam("retry", "attempts", value, merge_key="drag"))
    assert len(stack) == 1 and doc.node("retry").params["attempts"] == 7
    stack.undo()
    assert doc.node("retry").params["attempts"] == 2
    stack.redo()
    assert doc.node("retry").params["attempts"] == 7
    stack.end_merge()
    stack.push(SetParam("retry", "attempts", 9, merge_key="drag"))
    assert len(stack) == 2


def test_param_remove_restores_on_undo(doc: TreeDocument) -> None:
    roundtrip(doc, SetParam("root", "mode", "resume"))
    stack = CommandStack(doc)
    stack.push(SetParam("retry", "attempts", present=False))
    assert "attempts" not in doc.node("retry").params
    stack.undo()
    assert doc.node("retry").params == {"attempts": 2}


def test_rename_node_keeps_index(doc: TreeDocument) -> None:
    roundtrip(doc, RenameNode("flee", "escape"))
    assert doc.parent_id("m1") == "escape" and doc.children_ids("root")[0] == "escape"
    with pytest.raises(EditError, match="already used"):
        CommandStack(doc).push(RenameNode("escape", "idle"))
    with pytest.raises(EditError, match="not a valid id"):
        CommandStack(doc).push(RenameNode("escape", "9lives"))


def test_set_name_and_ui(doc: TreeDocument) -> None:
    roundtrip(doc, SetName("flee", "Flee!"))
    roundtrip(doc, SetUi("flee", "collapsed", True))
    stack = CommandStack(doc)
    for x in range(5):
        stack.push(SetUi("m1", "pos", [x, 0], merge_key="nudge"))
    assert len(stack) == 1 and doc.node("m1").ui["pos"] == [4, 0]
    stack.undo()
    assert "pos" not in doc.node("m1").ui


def test_wrap_siblings_and_root(doc: TreeDocument) -> None:
    roundtrip(doc, WrapNodes(["retry", "flee"], NodeData("seq", "Sequence")))
    assert doc.children_ids("root") == ["seq", "idle"]
    assert doc.children_ids("seq") == ["flee", "retry"]
    doc = make_doc()
    roundtrip(doc, WrapNodes(["root"], NodeData("log", "Log")))
    assert doc.root.id == "log" and doc.parent_id("root") == "log"
    with pytest.raises(EditError, match="at most 1 child"):
        CommandStack(doc).push(WrapNodes(["flee", "idle"], NodeData("lg", "Log")))
    with pytest.raises(EditError, match="only siblings"):
        CommandStack(doc).push(WrapNodes(["m1", "idle"], NodeData("s2", "Sequence")))


def test_set_profile_add_change_remove_keeps_order(doc: TreeDocument) -> None:
    stack = CommandStack(doc)
    stack.push(SetProfile("flee", {"combiner": "dithering", "behaviours": []}))
    assert doc.profile_names() == ["cruise", "flee"]
    stack.push(SetProfile("cruise", None))
    assert doc.profile_names() == ["flee"]
    stack.undo()
    assert doc.profile_names() == ["cruise", "flee"]
    stack.push(SetProfile("cruise", {"combiner": "running_sum"}, merge_key="k"))
    stack.push(SetProfile("cruise", {"combiner": "dithering"}, merge_key="k"))
    assert doc.tree.steering["cruise"] == {"combiner": "dithering"}
    stack.undo()
    assert doc.tree.steering["cruise"]["combiner"] == "weighted_sum"
    assert doc.profile_names() == ["cruise", "flee"]


def test_set_meta(doc: TreeDocument) -> None:
    stack = CommandStack(doc)
    stack.push(SetMeta("description", "hello"))
    assert doc.tree.description == "hello"
    stack.undo()
    assert doc.tree.description is None


def test_failed_macro_rolls_back(doc: TreeDocument) -> None:
    before = shape(doc.root)
    command, _ = edits.paste(doc, [NodeData("a", "Mock"), NodeData("b", "Mock")], "flee")
    command.commands.append(RemoveNode("root"))  # type: ignore[attr-defined]
    with pytest.raises(EditError):
        CommandStack(doc).push(command)
    assert shape(doc.root) == before


def test_clean_mark_follows_undo(doc: TreeDocument) -> None:
    stack = CommandStack(doc)
    states: list[bool] = []
    doc.events.connect(lambda e: states.append(e.clean) if isinstance(e, ev.CleanChanged) else None)
    stack.push(SetName("flee", "x"))
    assert not stack.is_clean
    stack.undo()
    assert stack.is_clean
    assert states == [False, True]


def test_copy_paste_gives_fresh_unique_ids(doc: TreeDocument) -> None:
    text = clipboard.copy_text(doc, ["flee", "m1", "idle"])
    nodes = clipboard.parse_text(text)
    assert nodes is not None and [n.id for n in nodes] == ["flee", "idle"]
    stack = CommandStack(doc)
    command, new_ids = edits.paste(doc, nodes, "root")
    stack.push(command)
    assert new_ids == ["flee_2", "idle_2"]
    assert doc.children_ids("flee_2") == ["m1_2", "m2_2"]
    all_ids = [n.id for n in doc.nodes()]
    assert len(all_ids) == len(set(all_ids))
    stack.undo()
    assert "flee_2" not in doc and len(doc) == 7
    assert clipboard.parse_text("not json") is None


def test_delete_and_move_selection(doc: TreeDocument) -> None:
    stack = CommandStack(doc)
    stack.push(edits.delete(doc, ["m1", "idle", "flee"]))
    assert doc.children_ids("root") == ["retry"]
    stack.undo()
    assert doc.children_ids("root") == ["flee", "retry", "idle"]
    stack.push(edits.move(doc, ["idle", "m3"], "flee", 1))
    assert doc.children_ids("flee") == ["m1", "m3", "idle", "m2"]
    stack.undo()
    stack.push(edits.move(doc, ["idle"], "root", 0))
    assert doc.children_ids("root") == ["idle", "flee", "retry"]


def test_rename_profile_updates_references() -> None:
    from btstudio.registry import NodeKind, NodeSpec, ParamSpec, ParamType

    registry = make_registry()
    registry.register(
        NodeSpec(
            "Swim",
            NodeKind.ACTION,
            "Fish",
            "swim",
            params=(ParamSpec("profile", ParamType.PROFILE, "p"),),
        )
    )
    swim = NodeData("s", "Swim", params={"profile": "cruise"})
    root = NodeData("root", "Sequence", children=[swim])
    doc = TreeDocument(TreeData("t", root, steering={"a": {}, "cruise": {}, "z": {}}), registry)
    assert doc.profile_users("cruise") == ["s"]
    stack = CommandStack(doc)
    stack.push(edits.rename_profile(doc, "cruise", "glide"))
    assert doc.profile_names() == ["a", "glide", "z"] and doc.node("s").params["profile"] == "glide"
    stack.undo()
    assert doc.profile_names() == ["a", "cruise", "z"]
    assert doc.node("s").params["profile"] == "cruise"


def test_find_nodes_and_unique_ids(doc: TreeDocument) -> None:
    assert doc.find_nodes("mock") == ["m1", "m2", "m3", "idle"]
    assert doc.find_nodes("FLE") == ["flee"]
    assert doc.unique_id("flee") == "flee_2"
    assert doc.id_for_type("PrioritySelector") == "priority_selector"
    assert edits.new_node(doc, "Retry").params == {"attempts": 1}


def test_unwrap_keeps_children_in_place(doc: TreeDocument) -> None:
    roundtrip(doc, edits.unwrap(doc, ["flee"]))
    assert doc.children_ids("root") == ["m1", "m2", "retry", "idle"] and "flee" not in doc
    doc = make_doc()
    stack = CommandStack(doc)
    stack.push(WrapNodes(["flee"], NodeData("lg", "Log")))
    with pytest.raises(EditError, match="no room"):  # a decorator takes one child, not two
        stack.push(edits.unwrap(doc, ["flee"]))
    assert doc.children_ids("lg") == ["flee"]
    stack.undo()
    with pytest.raises(EditError, match="exactly one child"):
        stack.push(edits.unwrap(doc, ["root"]))
    stack.push(WrapNodes(["root"], NodeData("top", "Log")))
    stack.push(edits.unwrap(doc, ["top"]))
    assert doc.root.id == "root"
    stack.undo()
    assert doc.root.id == "top" and doc.children_ids("top") == ["root"]


def test_toggle_breakpoint_wraps_and_unwraps(doc: TreeDocument) -> None:
    stack = CommandStack(doc)
    command, select = edits.toggle_breakpoint(doc, "idle")
    stack.push(command)
    bp = doc.parent_id("idle")
    assert bp is not None and doc.node(bp).type == "Breakpoint" and select == "idle"
    assert doc.parent_id(bp) == "root" and doc.index_of(bp) == 2
    command, _ = edits.toggle_breakpoint(doc, "idle")
    stack.push(command)
    assert doc.parent_id("idle") == "root" and bp not in doc
    stack.undo()
    assert doc.parent_id("idle") == bp


def test_history_and_goto(doc: TreeDocument) -> None:
    stack = CommandStack(doc)
    stack.push(SetName("flee", "a"))
    stack.push(SetName("flee", "b"))
    stack.push(SetName("flee", "c"))
    stack.goto(1)
    assert doc.node("flee").name == "a" and stack.history() == ["name flee"] * 3
    assert stack.position == 1
    stack.goto(3)
    assert doc.node("flee").name == "c"
    stack.goto(0)
    assert doc.node("flee").name is None and stack.is_clean
