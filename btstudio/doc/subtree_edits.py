"""Extract to subtree / Inline subtree: one undoable command each (FORMATS.md §2.1).

:class:`ExtractSubtree` moves a node's subtree into a new tree file, with the steering
profiles it uses, and puts a ``SubTree`` node with the same id in its place (so run-time
ids read ``<id>/<inner id>``). The document keeps its own profiles: identical definitions
in both files are allowed, and the rest of the tree may still use them. Undo puts the
subtree back and deletes the new file - only if this command created it and it is
unchanged since (an edited file is the designer's work and stays).

:class:`InlineSubtree` is the reverse: the SubTree node is replaced by the referenced
file's root (ids that clash with the document's get a unique suffix) and the file's
profiles the document lacks are added. Extract then inline, or extract then undo, gives
back the document byte for byte.
"""

from __future__ import annotations

import copy
import os
from pathlib import Path

from btstudio.doc.commands import AddNode, Command
from btstudio.doc.document import EditError, TreeDocument
from btstudio.doc.subtree import SUBTREE, referenced_path
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_file import read_tree
from btstudio.doc.tree_save import dump_tree
from btstudio.registry import ParamType
from btstudio.yamlio.atomic import atomic_write_text


def used_profiles(doc: TreeDocument, root: NodeData) -> list[str]:
    """Profile names that nodes of ``root``'s subtree name (given or by default)."""
    names: list[str] = []
    for node in root.walk():
        spec = doc.registry.get(node.type) if node.type in doc.registry else None
        if spec is None:
            continue
        for param in spec.params:
            value = node.params.get(param.name, param.default)
            if param.type is ParamType.PROFILE and isinstance(value, str):
                names.append(value)
    return list(dict.fromkeys(names))


def relative_file(doc: TreeDocument, target: str | os.PathLike[str]) -> str:
    """``target`` as a SubTree ``file`` of ``doc``: relative to its folder, ``/`` separated."""
    if doc.path is None:
        raise EditError("save the tree first: a subtree file is named relative to it")
    rel = os.path.relpath(os.path.abspath(target), os.path.dirname(os.path.abspath(doc.path)))
    return rel.replace(os.sep, "/")


def _replace(doc: TreeDocument, node_id: str, new: NodeData) -> NodeData:
    """Put ``new`` where ``node_id`` is; returns the node taken out."""
    parent = doc.parent_id(node_id)
    if parent is None:
        return doc.apply_replace_root(new)
    _, index, old = doc.apply_remove(node_id)
    doc.apply_insert(parent, index, new)
    return old


class ExtractSubtree(Command):
    """Move ``node_id``'s subtree to the new tree file ``target`` (see the module doc)."""

    def __init__(self, node_id: str, target: str | os.PathLike[str], name: str | None = None):
        self.node_id = node_id
        self.target = Path(target)
        self.name = name or self.target.stem
        self.text = f"extract {node_id} to {self.target.name}"
        self._old: NodeData | None = None
        self._written: str | None = None  # the text this command wrote (None: none)

    def do(self, doc: TreeDocument) -> None:
        node = doc.node(self.node_id).clone()
        if node.type == SUBTREE:
            raise EditError(f"'{self.node_id}' is a SubTree node already")
        file = relative_file(doc, self.target)
        steering = doc.tree.steering
        profiles = {p: steering[p] for p in used_profiles(doc, node) if p in steering}
        text = dump_tree(TreeData(name=self.name, root=node, steering=profiles))
        self._written = None
        if self.target.exists():
            if self.target.read_text(encoding="utf-8") != text:
                raise EditError(f"'{self.target.name}' exists already; choose another name")
        else:
            self.target.parent.mkdir(parents=True, exist_ok=True)
            atomic_write_text(self.target, text)
            self._written = text
        sub = NodeData(node.id, SUBTREE, name=node.name, params={"file": file}, ui=dict(node.ui))
        try:
            self._old = _replace(doc, self.node_id, sub)
        except Exception:
            self._delete_written()
            raise

    def undo(self, doc: TreeDocument) -> None:
        assert self._old is not None
        _replace(doc, self.node_id, self._old)
        self._delete_written()

    def _delete_written(self) -> None:
        if self._written is None:
            return
        try:
            unchanged = self.target.read_text(encoding="utf-8") == self._written
        except OSError:
            unchanged = False
        if unchanged:
            self.target.unlink()
        self._written = None


class InlineSubtree(Command):
    """Replace the SubTree node ``node_id`` by its file's root (see the module doc)."""

    def __init__(self, node_id: str, tree: TreeData | None = None):
        self.node_id = node_id
        self.tree = tree  # the referenced file's tree (None: read it)
        self.text = f"inline subtree {node_id}"
        self._old: NodeData | None = None
        self._root_id = node_id
        self._added: list[str] = []

    def _load(self, doc: TreeDocument, node: NodeData) -> TreeData:
        file = node.params.get("file")
        if not isinstance(file, str) or doc.path is None:
            raise EditError(f"'{self.node_id}' names no subtree file that can be found")
        path = referenced_path(os.fspath(doc.path), file)
        tree, problems = read_tree(path, doc.registry)
        if tree is None or problems:
            reason = str(problems[0]) if problems else "not a tree file"
            raise EditError(f"cannot inline '{file}': {reason}")
        return tree

    def do(self, doc: TreeDocument) -> None:
        node = doc.node(self.node_id)
        if node.type != SUBTREE:
            raise EditError(f"'{self.node_id}' is not a SubTree node")
        tree = self.tree if self.tree is not None else self._load(doc, node)
        steering = doc.tree.steering
        clashes = [p for p, v in tree.steering.items() if p in steering and steering[p] != v]
        if clashes:
            raise EditError(
                f"steering profile '{clashes[0]}' is defined differently in this tree and "
                "in the subtree file"
            )
        root = tree.root.clone()
        taken = doc.ids() - {self.node_id}
        for inner in root.walk():
            if inner.id in taken:
                inner.id = doc.unique_id(inner.id, taken)
            taken.add(inner.id)
        self._old = _replace(doc, self.node_id, root)
        self._root_id = root.id
        self._added = []
        for name, profile in tree.steering.items():
            if name not in steering:
                doc.apply_profile(name, copy.deepcopy(profile))
                self._added.append(name)

    def undo(self, doc: TreeDocument) -> None:
        assert self._old is not None
        for name in reversed(self._added):
            doc.apply_profile(name, None)
        _replace(doc, self._root_id, self._old)


def add_subtree_node(
    doc: TreeDocument, parent_id: str, target: str | os.PathLike[str], index: int | None = None
) -> tuple[Command, str]:
    """A command adding a SubTree node for the tree file ``target`` under ``parent_id``
    (its ``file`` relative to the document's folder); returns it and the new id."""
    file = relative_file(doc, target)
    node = NodeData(doc.unique_id(Path(target).stem), SUBTREE, params={"file": file})
    return AddNode(parent_id, node, index), node.id
