"""Undoable edits of a :class:`~btstudio.doc.document.TreeDocument`.

Each command stores only what it needs to undo itself (no document snapshots) and
changes the document through its ``apply_*`` methods, so every change is announced by
a document event. ``merge`` lets consecutive commands of one gesture (a slider drag,
typing into a field) collapse into one undo step.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from typing import Any

from btstudio.doc.document import EditError, TreeDocument
from btstudio.doc.tree_data import NodeData

_MISSING: Any = object()


def _copy_or_missing(mapping: dict[str, Any], key: str) -> Any:
    """A deep copy of ``mapping[key]``, or the ``_MISSING`` sentinel itself."""
    return copy.deepcopy(mapping[key]) if key in mapping else _MISSING


class Command:
    """Base: ``do`` applies, ``undo`` reverts, ``merge`` absorbs a follow-up command."""

    text = "edit"
    merge_key: str | None = None

    def do(self, doc: TreeDocument) -> None:
        raise NotImplementedError

    def undo(self, doc: TreeDocument) -> None:
        raise NotImplementedError

    def merge(self, other: Command) -> bool:
        """Absorb ``other`` (already done) into this command; True when it did."""
        return False


class Macro(Command):
    """Several commands done and undone as one step; a failing part rolls back the rest."""

    def __init__(self, text: str, commands: Sequence[Command]):
        self.text = text
        self.commands = list(commands)

    def do(self, doc: TreeDocument) -> None:
        done: list[Command] = []
        try:
            for command in self.commands:
                command.do(doc)
                done.append(command)
        except Exception:
            for command in reversed(done):
                command.undo(doc)
            raise

    def undo(self, doc: TreeDocument) -> None:
        for command in reversed(self.commands):
            command.undo(doc)


class AddNode(Command):
    """Insert a subtree under ``parent_id`` at ``index`` (``None``: append)."""

    def __init__(self, parent_id: str, node: NodeData, index: int | None = None):
        self.parent_id = parent_id
        self.node = node
        self.index = index
        self.text = f"add {node.type}"

    def do(self, doc: TreeDocument) -> None:
        if not doc.can_add_child(self.parent_id):
            spec = doc.spec(self.parent_id)
            what = spec.children.describe() if spec else "no more children"
            raise EditError(f"'{self.parent_id}' takes {what}")
        parent = doc.node(self.parent_id)
        index = len(parent.children) if self.index is None else self.index
        self.index = max(0, min(index, len(parent.children)))
        doc.apply_insert(self.parent_id, self.index, copy.deepcopy(self.node))

    def undo(self, doc: TreeDocument) -> None:
        doc.apply_remove(self.node.id)


class RemoveNode(Command):
    """Delete the subtree ``node_id``."""

    def __init__(self, node_id: str):
        self.node_id = node_id
        self.text = f"delete {node_id}"
        self._where: tuple[str, int, NodeData] | None = None

    def do(self, doc: TreeDocument) -> None:
        self._where = doc.apply_remove(self.node_id)

    def undo(self, doc: TreeDocument) -> None:
        assert self._where is not None
        parent, index, node = self._where
        doc.apply_insert(parent, index, node)


class MoveNode(Command):
    """Move ``node_id`` under ``new_parent`` at ``new_index`` (index after removal)."""

    def __init__(self, node_id: str, new_parent: str, new_index: int | None = None):
        self.node_id = node_id
        self.new_parent = new_parent
        self.new_index = new_index
        self.text = f"move {node_id}"
        self._old: tuple[str, int] | None = None

    def do(self, doc: TreeDocument) -> None:
        old_parent = doc.parent_id(self.node_id)
        if old_parent is None:
            raise EditError("the root cannot be moved")
        if old_parent != self.new_parent and not doc.can_add_child(self.new_parent):
            spec = doc.spec(self.new_parent)
            what = spec.children.describe() if spec else "no more children"
            raise EditError(f"'{self.new_parent}' takes {what}")
        self._old = (old_parent, doc.index_of(self.node_id))
        index = self.new_index
        if index is None:
            index = len(doc.node(self.new_parent).children) - (old_parent == self.new_parent)
        doc.apply_move(self.node_id, self.new_parent, index)
        self.new_index = doc.index_of(self.node_id)

    def undo(self, doc: TreeDocument) -> None:
        assert self._old is not None
        doc.apply_move(self.node_id, *self._old)


class ReorderNode(MoveNode):
    """Move a node ``delta`` places among its siblings (clamped)."""

    def __init__(self, doc: TreeDocument, node_id: str, delta: int):
        parent = doc.parent_id(node_id)
        if parent is None:
            raise EditError("the root has no siblings")
        last = len(doc.node(parent).children) - 1
        index = max(0, min(last, doc.index_of(node_id) + delta))
        super().__init__(node_id, parent, index)
        self.text = f"reorder {node_id}"


class SetParam(Command):
    """Set (or with ``present=False`` remove) a parameter; merges under ``merge_key``."""

    def __init__(
        self,
        node_id: str,
        name: str,
        value: Any = None,
        present: bool = True,
        merge_key: str | None = None,
    ):
        self.node_id, self.name, self.value, self.present = node_id, name, value, present
        self.merge_key = merge_key
        self.text = f"set {name} of {node_id}"
        self._old: Any = _MISSING

    def do(self, doc: TreeDocument) -> None:
        self._old = _copy_or_missing(doc.node(self.node_id).params, self.name)
        doc.apply_param(self.node_id, self.name, copy.deepcopy(self.value), self.present)

    def undo(self, doc: TreeDocument) -> None:
        if self._old is _MISSING:
            doc.apply_param(self.node_id, self.name, None, present=False)
        else:
            doc.apply_param(self.node_id, self.name, copy.deepcopy(self._old))

    def merge(self, other: Command) -> bool:
        if (
            isinstance(other, SetParam)
            and self.merge_key is not None
            and other.merge_key == self.merge_key
            and (other.node_id, other.name) == (self.node_id, self.name)
        ):
            self.value, self.present = other.value, other.present
            return True
        return False


class RenameNode(Command):
    """Change a node's id. Views and breakpoints follow the ``NodeRenamed`` event."""

    def __init__(self, old_id: str, new_id: str):
        self.old_id, self.new_id = old_id, new_id
        self.text = f"rename {old_id} to {new_id}"

    def do(self, doc: TreeDocument) -> None:
        doc.apply_rename(self.old_id, self.new_id)

    def undo(self, doc: TreeDocument) -> None:
        doc.apply_rename(self.new_id, self.old_id)


class SetName(Command):
    """Change a node's display name (empty: back to the id)."""

    def __init__(self, node_id: str, name: str | None):
        self.node_id, self.name = node_id, name or None
        self.text = f"name {node_id}"
        self._old: str | None = None

    def do(self, doc: TreeDocument) -> None:
        self._old = doc.node(self.node_id).name
        doc.apply_name(self.node_id, self.name)

    def undo(self, doc: TreeDocument) -> None:
        doc.apply_name(self.node_id, self._old)


class SetUi(Command):
    """Set or remove the node's editor data ``ui[key]``; merges under ``merge_key``."""

    def __init__(
        self,
        node_id: str,
        key: str,
        value: Any = None,
        present: bool = True,
        merge_key: str | None = None,
    ):
        self.node_id, self.key, self.value, self.present = node_id, key, value, present
        self.merge_key = merge_key
        self.text = {"pos": "move node", "collapsed": "collapse"}.get(key, f"set {key}")
        self._old: Any = _MISSING

    def do(self, doc: TreeDocument) -> None:
        self._old = _copy_or_missing(doc.node(self.node_id).ui, self.key)
        doc.apply_ui(self.node_id, self.key, copy.deepcopy(self.value), self.present)

    def undo(self, doc: TreeDocument) -> None:
        if self._old is _MISSING:
            doc.apply_ui(self.node_id, self.key, None, present=False)
        else:
            doc.apply_ui(self.node_id, self.key, copy.deepcopy(self._old))

    def merge(self, other: Command) -> bool:
        if (
            isinstance(other, SetUi)
            and self.merge_key is not None
            and other.merge_key == self.merge_key
            and (other.node_id, other.key) == (self.node_id, self.key)
        ):
            self.value, self.present = other.value, other.present
            return True
        return False


class WrapNodes(Command):
    """Put ``wrapper`` (a fresh childless node) where the siblings ``node_ids`` were,
    with them as its children in their order. Wrapping the root makes a new root."""

    def __init__(self, node_ids: Sequence[str], wrapper: NodeData):
        self.node_ids = list(node_ids)
        self.wrapper = wrapper
        self.text = f"wrap in {wrapper.type}"
        self._slots: list[tuple[str, int]] = []
        self._root_wrapped = False

    def do(self, doc: TreeDocument) -> None:
        if not self.node_ids:
            raise EditError("nothing to wrap")
        if self.wrapper.id in doc:
            raise EditError(f"id '{self.wrapper.id}' is already used")
        limit = doc.registry.get(self.wrapper.type).children.maximum
        if limit is not None and len(self.node_ids) > limit:
            raise EditError(f"a {self.wrapper.type} takes at most {limit} child")
        if self.node_ids == [doc.root.id]:
            wrapper = copy.deepcopy(self.wrapper)
            wrapper.children = [doc.root]
            doc.apply_replace_root(wrapper)
            self._root_wrapped = True
            return
        parents = {doc.parent_id(i) for i in self.node_ids}
        if len(parents) != 1 or None in parents:
            raise EditError("only siblings (nodes with the same parent) can be wrapped together")
        parent = parents.pop()
        assert parent is not None
        ordered = sorted(self.node_ids, key=doc.index_of)
        self._slots = [(i, doc.index_of(i)) for i in ordered]
        first = self._slots[0][1]
        doc.apply_insert(parent, first, copy.deepcopy(self.wrapper))
        for n, node_id in enumerate(ordered):
            doc.apply_move(node_id, self.wrapper.id, n)

    def undo(self, doc: TreeDocument) -> None:
        if self._root_wrapped:
            doc.apply_replace_root(doc.node(self.wrapper.id).children[0])
            return
        parent = doc.parent_id(self.wrapper.id)
        assert parent is not None
        for node_id, _ in self._slots:
            doc.apply_move(node_id, parent, len(doc.node(parent).children))
        doc.apply_remove(self.wrapper.id)
        for node_id, index in self._slots:
            doc.apply_move(node_id, parent, index)


class SetProfile(Command):
    """Add, replace (``profile`` given) or remove (``None``) a steering profile."""

    def __init__(self, name: str, profile: Any | None, merge_key: str | None = None):
        self.name, self.profile, self.merge_key = name, copy.deepcopy(profile), merge_key
        self.text = f"steering {name}"
        self._old: Any = None
        self._index: int | None = None

    def do(self, doc: TreeDocument) -> None:
        names = doc.profile_names()
        self._index = names.index(self.name) if self.name in names else None
        self._old = copy.deepcopy(doc.tree.steering.get(self.name))
        doc.apply_profile(self.name, copy.deepcopy(self.profile))

    def undo(self, doc: TreeDocument) -> None:
        doc.apply_profile(self.name, None)
        if self._old is not None:
            doc.apply_profile(self.name, copy.deepcopy(self._old), self._index)

    def merge(self, other: Command) -> bool:
        if (
            isinstance(other, SetProfile)
            and self.merge_key is not None
            and other.merge_key == self.merge_key
            and other.name == self.name
        ):
            self.profile = copy.deepcopy(other.profile)
            return True
        return False


class SetMeta(Command):
    """Change the tree's name or description."""

    def __init__(self, field: str, value: Any):
        self.field, self.value = field, value
        self.text = f"set tree {field}"
        self._old: Any = None

    def do(self, doc: TreeDocument) -> None:
        self._old = getattr(doc.tree, self.field)
        doc.apply_meta(self.field, self.value)

    def undo(self, doc: TreeDocument) -> None:
        doc.apply_meta(self.field, self._old)


class UnwrapNode(Command):
    """Remove a node but keep its children, which take its place (in order).

    The inverse of :class:`WrapNodes`; unwrapping the root needs exactly one child,
    which becomes the new root.
    """

    def __init__(self, node_id: str):
        self.node_id = node_id
        self.text = f"unwrap {node_id}"
        self._parent: str | None = None
        self._index = 0
        self._kids: list[str] = []
        self._shell: NodeData | None = None

    def do(self, doc: TreeDocument) -> None:
        node = doc.node(self.node_id)
        parent = doc.parent_id(self.node_id)
        self._kids = [c.id for c in node.children]
        if parent is None:
            if len(self._kids) != 1:
                raise EditError("the root can only be unwrapped when it has exactly one child")
            child = node.children[0]
            node.children = []
            self._shell = node
            doc.apply_replace_root(child)
            self._parent = None
            return
        limit = doc.max_children(parent)
        if limit is not None and len(doc.node(parent).children) - 1 + len(self._kids) > limit:
            raise EditError(f"'{parent}' has no room for the children of '{self.node_id}'")
        self._parent, self._index = parent, doc.index_of(self.node_id)
        for k, kid in enumerate(self._kids):
            doc.apply_move(kid, parent, self._index + 1 + k)
        _, _, self._shell = doc.apply_remove(self.node_id)

    def undo(self, doc: TreeDocument) -> None:
        assert self._shell is not None
        shell = copy.deepcopy(self._shell)
        shell.children = []
        if self._parent is None:
            shell.children = [doc.root]
            doc.apply_replace_root(shell)
            return
        doc.apply_insert(self._parent, self._index, shell)
        for k, kid in enumerate(self._kids):
            doc.apply_move(kid, shell.id, k)
