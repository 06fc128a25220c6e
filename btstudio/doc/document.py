"""TreeDocument: the editable, Qt-free model of one tree file.

The document owns a :class:`~btstudio.doc.tree_data.TreeData`, keeps an id index for
O(1) look-ups, and emits a fine-grained :mod:`~btstudio.doc.events` event for every
change. Only commands (:mod:`btstudio.doc.commands`) call the mutating ``apply_*``
methods; views read through the query methods and listen to ``events``.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any

from btstudio.doc import events as ev
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.registry import NodeSpec, ParamType, Registry

ID_PATTERN = re.compile(r"^[A-Za-z_][A-Za-z0-9_.-]*$")


class EditError(ValueError):
    """An edit that the tree's rules forbid; the message says why (shown to the user)."""


class TreeDocument:
    """One open tree: data, file path, id index and change events."""

    def __init__(self, tree: TreeData, registry: Registry, path: str | Path | None = None):
        self.tree = tree
        self.registry = registry
        self.path: Path | None = Path(path) if path is not None else None
        self.events = ev.EventEmitter()
        self._nodes: dict[str, NodeData] = {}
        self._parent: dict[str, str | None] = {}
        self._reindex()

    # ------------------------------------------------------------------ creation
    @classmethod
    def new(cls, registry: Registry, name: str = "untitled") -> TreeDocument:
        """A fresh document whose root is a PrioritySelector (or the first composite type)."""
        root_type = (
            "PrioritySelector"
            if "PrioritySelector" in registry
            else next(s.type_name for s in registry if s.children.maximum != 0)
        )
        return cls(TreeData(name=name, root=NodeData(id="root", type=root_type)), registry)

    def _reindex(self) -> None:
        self._nodes.clear()
        self._parent.clear()
        self._index_subtree(self.tree.root, None)

    def _index_subtree(self, node: NodeData, parent: str | None) -> None:
        self._nodes[node.id] = node
        self._parent[node.id] = parent
        for child in node.children:
            self._index_subtree(child, node.id)

    def _unindex_subtree(self, node: NodeData) -> list[str]:
        ids = [n.id for n in node.walk()]
        for node_id in ids:
            self._nodes.pop(node_id, None)
            self._parent.pop(node_id, None)
        return ids

    # ------------------------------------------------------------------ queries
    @property
    def root(self) -> NodeData:
        return self.tree.root

    @property
    def title(self) -> str:
        """File name for tabs and the window title (tree name when unsaved)."""
        return self.path.name if self.path else f"{self.tree.name}.yaml"

    def __contains__(self, node_id: object) -> bool:
        return node_id in self._nodes

    def __len__(self) -> int:
        return len(self._nodes)

    def node(self, node_id: str) -> NodeData:
        try:
            return self._nodes[node_id]
        except KeyError:
            raise EditError(f"no node with id '{node_id}'") from None

    def nodes(self) -> Iterator[NodeData]:
        return self.tree.root.walk()

    def ids(self) -> set[str]:
        return set(self._nodes)

    def parent_id(self, node_id: str) -> str | None:
        self.node(node_id)
        return self._parent[node_id]

    def index_of(self, node_id: str) -> int:
        """Position of ``node_id`` among its parent's children (0 for the root)."""
        parent = self.parent_id(node_id)
        if parent is None:
            return 0
        for i, child in enumerate(self._nodes[parent].children):
            if child.id == node_id:
                return i
        raise EditError(f"index of '{node_id}' not found")  # pragma: no cover

    def children_ids(self, node_id: str) -> list[str]:
        return [c.id for c in self.node(node_id).children]

    def ancestors(self, node_id: str) -> list[str]:
        """Parent, grandparent, ... up to the root."""
        out = []
        parent = self.parent_id(node_id)
        while parent is not None:
            out.append(parent)
            parent = self._parent[parent]
        return out

    def is_ancestor(self, ancestor: str, node_id: str) -> bool:
        """True when ``ancestor`` is ``node_id`` itself or above it."""
        return ancestor == node_id or ancestor in self.ancestors(node_id)

    def depth(self, node_id: str) -> int:
        return len(self.ancestors(node_id))

    def spec(self, node_id: str) -> NodeSpec | None:
        node = self.node(node_id)
        return self.registry.get(node.type) if node.type in self.registry else None

    def max_children(self, node_id: str) -> int | None:
        """How many children the node's type accepts (``None``: unbounded)."""
        spec = self.spec(node_id)
        return spec.children.maximum if spec is not None else None

    def can_add_child(self, node_id: str, extra: int = 1) -> bool:
        limit = self.max_children(node_id)
        return limit is None or len(self.node(node_id).children) + extra <= limit

    def unique_id(self, base: str, taken: Iterable[str] = ()) -> str:
        """``base`` if free, else ``base_2``, ``base_3`` ... (never clashing with ``taken``)."""
        used = set(self._nodes) | set(taken)
        stem = re.sub(r"[^A-Za-z0-9_.-]", "_", base) or "node"
        if not re.match(r"[A-Za-z_]", stem[0]):
            stem = f"n_{stem}"
        if stem not in used:
            return stem
        match = re.match(r"^(.*?)_(\d+)$", stem)
        if match:
            stem = match.group(1)
        n = 2
        while f"{stem}_{n}" in used:
            n += 1
        return f"{stem}_{n}"

    def id_for_type(self, type_name: str, taken: Iterable[str] = ()) -> str:
        """A fresh id derived from a type name, e.g. ``FindFood`` -> ``find_food``."""
        snake = re.sub(r"(?<!^)(?=[A-Z])", "_", type_name).lower()
        return self.unique_id(snake, taken)

    def profile_names(self) -> list[str]:
        return list(self.tree.steering)

    def profile_users(self, profile: str) -> list[str]:
        """Ids of nodes whose profile parameter (given or default) names ``profile``."""
        users = []
        for node in self.nodes():
            spec = self.registry.get(node.type) if node.type in self.registry else None
            if spec is None:
                continue
            for p in spec.params:
                if p.type is ParamType.PROFILE and node.params.get(p.name, p.default) == profile:
                    users.append(node.id)
                    break
        return users

    def find_nodes(self, text: str) -> list[str]:
        """Ids whose id, display name or type contains ``text`` (case-insensitive)."""
        needle = text.strip().lower()
        if not needle:
            return []
        return [
            n.id
            for n in self.nodes()
            if needle in n.id.lower()
            or needle in n.display_name.lower()
            or needle in n.type.lower()
        ]

    # ------------------------------------------------------------------ mutations
    # Called by commands only. Each one changes the data and emits one event.
    def apply_insert(self, parent_id: str, index: int, node: NodeData) -> None:
        clash = {n.id for n in node.walk()} & set(self._nodes)
        if clash:
            raise EditError(f"id '{sorted(clash)[0]}' is already used")
        parent = self.node(parent_id)
        index = max(0, min(index, len(parent.children)))
        parent.children.insert(index, node)
        self._index_subtree(node, parent_id)
        self.events.emit(ev.NodeAdded(parent_id, index, node.id))

    def apply_remove(self, node_id: str) -> tuple[str, int, NodeData]:
        parent_id = self.parent_id(node_id)
        if parent_id is None:
            raise EditError("the root cannot be deleted")
        index = self.index_of(node_id)
        node = self._nodes[parent_id].children.pop(index)
        ids = self._unindex_subtree(node)
        self.events.emit(ev.NodeRemoved(parent_id, index, node_id, tuple(ids)))
        return parent_id, index, node

    def apply_move(self, node_id: str, new_parent: str, new_index: int) -> None:
        """Move a subtree; ``new_index`` counts in the new parent's list *after* removal."""
        old_parent = self.parent_id(node_id)
        if old_parent is None:
            raise EditError("the root cannot be moved")
        if self.is_ancestor(node_id, new_parent):
            raise EditError(f"'{node_id}' cannot be moved into its own subtree")
        old_index = self.index_of(node_id)
        node = self._nodes[old_parent].children.pop(old_index)
        target = self._nodes[new_parent].children
        new_index = max(0, min(new_index, len(target)))
        target.insert(new_index, node)
        self._parent[node_id] = new_parent
        self.events.emit(ev.NodeMoved(node_id, old_parent, old_index, new_parent, new_index))

    def apply_replace_root(self, new_root: NodeData) -> NodeData:
        """Make ``new_root`` the root (its subtree must already contain the old root or not)."""
        old = self.tree.root
        self.tree.root = new_root
        self._reindex()
        self.events.emit(ev.RootReplaced(old.id, new_root.id))
        return old

    def apply_param(self, node_id: str, name: str, value: Any, present: bool = True) -> None:
        node = self.node(node_id)
        if present:
            node.params[name] = value
        else:
            node.params.pop(name, None)
        self.events.emit(ev.ParamChanged(node_id, name, value if present else None, present))

    def apply_rename(self, old_id: str, new_id: str) -> None:
        if not ID_PATTERN.match(new_id):
            raise EditError(
                f"'{new_id}' is not a valid id (letters, digits, _ . -; not a digit first)"
            )
        if new_id in self._nodes and new_id != old_id:
            raise EditError(f"id '{new_id}' is already used")
        node = self.node(old_id)
        node.id = new_id
        parent = self._parent.pop(old_id)
        del self._nodes[old_id]
        self._nodes[new_id] = node
        self._parent[new_id] = parent
        for child in node.children:
            self._parent[child.id] = new_id
        self.events.emit(ev.NodeRenamed(old_id, new_id))

    def apply_name(self, node_id: str, name: str | None) -> None:
        self.node(node_id).name = name or None
        self.events.emit(ev.NameChanged(node_id, name or None))

    def apply_ui(self, node_id: str, key: str, value: Any, present: bool = True) -> None:
        node = self.node(node_id)
        if present:
            node.ui[key] = value
        else:
            node.ui.pop(key, None)
        self.events.emit(ev.UiChanged(node_id, key, value if present else None, present))

    def apply_profile(self, name: str, profile: Any | None, index: int | None = None) -> None:
        """Set (``profile`` not None) or remove a steering profile; ``index`` keeps order."""
        steering = self.tree.steering
        if profile is None:
            steering.pop(name, None)
        elif name in steering or index is None:
            steering[name] = profile
        else:
            items = list(steering.items())
            items.insert(index, (name, profile))
            steering.clear()
            steering.update(items)
        self.events.emit(ev.SteeringChanged(name, profile is not None))

    def apply_meta(self, field: str, value: Any) -> None:
        if field not in ("name", "description"):
            raise EditError(f"unknown tree field '{field}'")
        setattr(self.tree, field, value)
        self.events.emit(ev.MetaChanged(field, value))
