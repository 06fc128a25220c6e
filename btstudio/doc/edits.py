"""Editing operations as a designer thinks of them, each built as one undoable command.

These turn a selection and a target into commands from :mod:`btstudio.doc.commands`
(or raise :class:`~btstudio.doc.document.EditError` saying why not), so the canvas,
the menus and the tests share exactly one implementation of every gesture.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from btstudio.doc import clipboard
from btstudio.doc.commands import (
    AddNode,
    Command,
    Macro,
    MoveNode,
    RemoveNode,
    SetParam,
    SetProfile,
    SetUi,
    UnwrapNode,
    WrapNodes,
)
from btstudio.doc.document import EditError, TreeDocument
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.registry import NodeSpec, ParamType


def new_node(doc: TreeDocument, type_name: str, taken: Iterable[str] = ()) -> NodeData:
    """A node of ``type_name`` with a fresh id and its required parameters pre-filled."""
    spec = doc.registry.get(type_name)
    return NodeData(
        id=doc.id_for_type(type_name, taken), type=type_name, params=starter_params(doc, spec)
    )


def starter_params(doc: TreeDocument, spec: NodeSpec) -> dict[str, Any]:
    """Values for required parameters so a new node is valid where that is possible."""
    params: dict[str, Any] = {}
    for p in spec.params:
        if not p.required:
            continue
        if p.type is ParamType.PROFILE and doc.profile_names():
            params[p.name] = doc.profile_names()[0]
        elif p.type in (ParamType.STATUS,) and p.choices:
            params[p.name] = p.choices[0]
        elif p.type is ParamType.STATUS_LIST:
            params[p.name] = ["SUCCESS"]
        elif p.type is ParamType.ENUM and p.choices:
            params[p.name] = p.choices[0]
        elif p.type is ParamType.INT:
            params[p.name] = int(p.minimum) if p.minimum is not None else 1
        elif p.type in (ParamType.FLOAT, ParamType.DURATION):
            params[p.name] = float(p.minimum) if p.minimum is not None else 1.0
        elif p.type is ParamType.BOOL:
            params[p.name] = False
    return params


def add_child(
    doc: TreeDocument, parent_id: str, type_name: str, index: int | None = None
) -> tuple[Command, str]:
    """Add a new node of ``type_name`` under ``parent_id`` (at ``index``, default last).

    Returns the command and the new id. A collapsed parent is expanded in the same
    step, so the new node is visible (and one undo removes both).
    """
    if not doc.can_add_child(parent_id):
        spec = doc.spec(parent_id)
        what = spec.children.describe() if spec else "no children"
        raise EditError(f"'{parent_id}' takes {what}")
    node = new_node(doc, type_name)
    add = AddNode(parent_id, node, index)
    if doc.node(parent_id).ui.get("collapsed"):
        return Macro(add.text, [add, SetUi(parent_id, "collapsed", present=False)]), node.id
    return add, node.id


def delete(doc: TreeDocument, node_ids: Iterable[str]) -> Command:
    """Delete the selected subtrees (the root is kept)."""
    ids = [i for i in clipboard.top_level(doc, node_ids) if i != doc.root.id]
    if not ids:
        raise EditError("the root cannot be deleted")
    commands: list[Command] = [RemoveNode(i) for i in reversed(ids)]
    return commands[0] if len(commands) == 1 else Macro(f"delete {len(ids)} nodes", commands)


def paste(
    doc: TreeDocument, nodes: Sequence[NodeData], parent_id: str, index: int | None = None
) -> tuple[Command, list[str]]:
    """Insert copies of ``nodes`` with fresh ids; returns the command and the new top ids."""
    fresh = clipboard.with_fresh_ids(doc, nodes)
    limit = doc.max_children(parent_id)
    if limit is not None and len(doc.node(parent_id).children) + len(fresh) > limit:
        raise EditError(f"'{parent_id}' has no room for {len(fresh)} more child(ren)")
    start = len(doc.node(parent_id).children) if index is None else index
    commands: list[Command] = [AddNode(parent_id, n, start + k) for k, n in enumerate(fresh)]
    text = f"paste {len(fresh)} node" + ("s" if len(fresh) != 1 else "")
    return Macro(text, commands), [n.id for n in fresh]


def paste_target(doc: TreeDocument, selected: str | None) -> tuple[str, int | None]:
    """Where a paste goes: into the selected node if it takes children, else after it."""
    if selected is None or selected not in doc:
        return doc.root.id, None
    if doc.max_children(selected) != 0 and doc.can_add_child(selected):
        return selected, None
    parent = doc.parent_id(selected)
    if parent is None:
        return selected, None
    return parent, doc.index_of(selected) + 1


def move(doc: TreeDocument, node_ids: Sequence[str], parent_id: str, index: int | None) -> Command:
    """Reparent/reorder the selected subtrees under ``parent_id`` at ``index`` (one step)."""
    ids = clipboard.top_level(doc, node_ids)
    if any(doc.is_ancestor(i, parent_id) for i in ids):
        raise EditError("a node cannot be moved into its own subtree")
    if doc.root.id in ids:
        raise EditError("the root cannot be moved")
    children = doc.children_ids(parent_id)
    incoming = [i for i in ids if i not in children]
    limit = doc.max_children(parent_id)
    if limit is not None and len(children) + len(incoming) > limit:
        raise EditError(f"'{parent_id}' has no room for more children")
    # Index counted in the list without the moved nodes.
    target = len(children) if index is None else index
    target -= sum(1 for i in ids if i in children and children.index(i) < target)
    commands: list[Command] = []
    for k, node_id in enumerate(ids):
        commands.append(MoveNode(node_id, parent_id, target + k))
    commands.extend(SetUi(i, "pos", present=False) for i in ids if "pos" in doc.node(i).ui)
    return commands[0] if len(commands) == 1 else Macro(f"move {len(ids)} nodes", commands)


def wrap(doc: TreeDocument, node_ids: Sequence[str], wrapper_type: str) -> tuple[Command, str]:
    """Wrap sibling subtrees in a new node of ``wrapper_type``; returns command and its id."""
    spec = doc.registry.get(wrapper_type)
    if spec.children.maximum == 0:
        raise EditError(f"{wrapper_type} is a leaf and cannot wrap nodes")
    wrapper = new_node(doc, wrapper_type)
    return WrapNodes(clipboard.top_level(doc, node_ids), wrapper), wrapper.id


def clear_positions(doc: TreeDocument) -> Command | None:
    """Drop every manual position so the whole tree follows the automatic layout."""
    commands: list[Command] = [
        SetUi(n.id, "pos", present=False) for n in doc.nodes() if "pos" in n.ui
    ]
    return Macro("automatic layout", commands) if commands else None


class RenameProfileKey(Command):
    """Rename one steering profile in place (its position in the section is kept)."""

    def __init__(self, old: str, new: str, index: int):
        self.old, self.new, self.index = old, new, index
        self.text = f"rename profile {old}"

    def do(self, doc: TreeDocument) -> None:
        profile = doc.tree.steering[self.old]
        doc.apply_profile(self.old, None)
        doc.apply_profile(self.new, profile, self.index)

    def undo(self, doc: TreeDocument) -> None:
        profile = doc.tree.steering[self.new]
        doc.apply_profile(self.new, None)
        doc.apply_profile(self.old, profile, self.index)


def rename_profile(doc: TreeDocument, old: str, new: str) -> Command:
    """Rename a steering profile and every node parameter that refers to it."""
    if old not in doc.tree.steering:
        raise EditError(f"there is no profile named '{old}'")
    if new in doc.tree.steering:
        raise EditError(f"a profile named '{new}' already exists")
    if not new.strip():
        raise EditError("a profile needs a name")
    commands: list[Command] = [RenameProfileKey(old, new, doc.profile_names().index(old))]
    for node_id in doc.profile_users(old):
        spec = doc.spec(node_id)
        assert spec is not None
        params = doc.node(node_id).params
        for p in spec.params:
            if p.type is ParamType.PROFILE and params.get(p.name, p.default) == old:
                commands.append(SetParam(node_id, p.name, new))
    return Macro(f"rename profile {old} to {new}", commands)


def remove_profile(doc: TreeDocument, name: str) -> Command:
    return SetProfile(name, None)


def unwrap(doc: TreeDocument, node_ids: Sequence[str]) -> Command:
    """Remove the selected node, keeping its children in its place."""
    ids = clipboard.top_level(doc, node_ids)
    if len(ids) != 1:
        raise EditError("select one node to unwrap")
    if not doc.node(ids[0]).children:
        raise EditError(f"'{ids[0]}' has no children to keep; use delete")
    return UnwrapNode(ids[0])


def toggle_breakpoint(doc: TreeDocument, node_id: str) -> tuple[Command, str]:
    """Wrap ``node_id`` in a Breakpoint decorator, or remove the one directly above it.

    Returns the command and the id to select afterwards (like F9 in Unreal's editor).
    """
    parent = doc.parent_id(node_id)
    if parent is not None and doc.node(parent).type == "Breakpoint":
        return UnwrapNode(parent), node_id
    if doc.node(node_id).type == "Breakpoint" and doc.node(node_id).children:
        return UnwrapNode(node_id), doc.node(node_id).children[0].id
    command, _wrapper = wrap(doc, [node_id], "Breakpoint")
    return command, node_id


# -- weighted RandomSelectors keep one weight per child --------------------------------

WEIGHTED = "RandomSelector"
STRUCTURAL = (AddNode, RemoveNode, MoveNode, WrapNodes, UnwrapNode)


def _weighted(doc: TreeDocument) -> dict[str, tuple[list[str], list[float]]]:
    """Every RandomSelector with ``weights``: (child ids, weights)."""
    out: dict[str, tuple[list[str], list[float]]] = {}
    for node in doc.nodes():
        weights = node.params.get("weights")
        if node.type == WEIGHTED and isinstance(weights, list):
            out[node.id] = ([c.id for c in node.children], [float(w) for w in weights])
    return out


def followed_weights(
    doc: TreeDocument, before_ids: list[str], before_weights: list[float], node_id: str
) -> list[float]:
    """The weights of ``node_id``'s children now, from those they had before an edit.

    A child that stayed keeps its weight (whatever its new place). New children that
    stand where old children went (between the same kept neighbours) share those old
    children's summed weight — a wrap keeps the weight on the wrapper, an unwrap shares
    it among the lifted children; a child added where nothing went gets the mean of the
    old weights. Deleted children take their weight with them.
    """
    old = dict(zip(before_ids, before_weights, strict=False))
    fallback = sum(before_weights) / len(before_weights) if before_weights else 1.0
    children = [c.id for c in doc.node(node_id).children]
    kept = [c for c in children if c in old]
    runs: dict[tuple[str | None, str | None], list[str]] = {}  # (prev, next kept) -> new
    previous: str | None = None
    for k, child in enumerate(children):
        if child in old:
            previous = child
            continue
        following = next((c for c in children[k + 1 :] if c in old), None)
        runs.setdefault((previous, following), []).append(child)
    weights: dict[str, float] = {c: old[c] for c in kept}
    for (prev, following), new in runs.items():
        lo = before_ids.index(prev) + 1 if prev is not None else 0
        hi = before_ids.index(following) if following is not None else len(before_ids)
        gone = [i for i in before_ids[lo:hi] if i not in children]
        if gone:
            total = sum(old[g] for g in gone)
            weights.update({c: total / len(new) for c in new})
        else:
            weights.update({c: fallback for c in new})
    return [weights[c] for c in children]


class FollowWeights(Command):
    """A structural edit plus the ``weights`` updates it implies, as one undo step."""

    def __init__(self, inner: Command):
        self.inner = inner
        self.text = inner.text
        self.merge_key = inner.merge_key
        self._sets: list[SetParam] = []

    def do(self, doc: TreeDocument) -> None:
        before = _weighted(doc)
        self.inner.do(doc)
        self._sets = []
        for node_id, (ids, weights) in before.items():
            if node_id not in doc:
                continue
            now = [c.id for c in doc.node(node_id).children]
            if now == ids and len(weights) == len(ids):
                continue
            new = followed_weights(doc, ids, weights, node_id)
            command = SetParam(node_id, "weights", new)
            command.do(doc)
            self._sets.append(command)

    def undo(self, doc: TreeDocument) -> None:
        for command in reversed(self._sets):
            command.undo(doc)
        self.inner.undo(doc)

    def merge(self, other: Command) -> bool:
        return False


def _structural(command: Command) -> bool:
    if isinstance(command, Macro):
        return any(_structural(c) for c in command.commands)
    return isinstance(command, STRUCTURAL)


def keep_weights(doc: TreeDocument, command: Command) -> Command:
    """``command``, wrapped so weighted RandomSelectors keep one weight per child."""
    if isinstance(command, FollowWeights) or not _structural(command) or not _weighted(doc):
        return command
    return FollowWeights(command)


def unique_ids(tree: TreeData) -> tuple[TreeData, list[tuple[str, str]]]:
    """A copy of ``tree`` in which every repeated node id (a broken file opened anyway)
    gets a fresh one (``a`` → ``a_2``), so each node has its own card; returns the copy
    and the (old, new) renames in tree order."""
    copy = tree.clone()
    seen: set[str] = {n.id for n in copy.root.walk()}
    used: set[str] = set()
    renames: list[tuple[str, str]] = []
    for node in copy.root.walk():
        if node.id not in used:
            used.add(node.id)
            continue
        k = 2
        while f"{node.id}_{k}" in seen:
            k += 1
        new = f"{node.id}_{k}"
        renames.append((node.id, new))
        seen.add(new)
        used.add(new)
        node.id = new
    return copy, renames
