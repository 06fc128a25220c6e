"""Plain, editable data of a tree file (FORMATS.md §1), independent of the runtime.

This is what the file loader produces and the saver writes, what the document model
edits, and what the engine builds runtime trees from.
"""

from __future__ import annotations

import copy
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

FORMAT_TAG = "tree/1"


@dataclass
class NodeData:
    """One node: stable ``id``, registered ``type``, optional display ``name``.

    ``ui`` holds the editor's own per-node data (position, collapsed, comment);
    ``extras`` holds ``x-`` keys, kept verbatim.
    """

    id: str
    type: str
    name: str | None = None
    params: dict[str, Any] = field(default_factory=dict)
    children: list[NodeData] = field(default_factory=list)
    ui: dict[str, Any] = field(default_factory=dict)
    extras: dict[str, Any] = field(default_factory=dict)

    @property
    def display_name(self) -> str:
        return self.name or self.id

    def walk(self) -> Iterator[NodeData]:
        """This node and all descendants, depth first, parents before children."""
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children))

    def clone(self) -> NodeData:
        return copy.deepcopy(self)


@dataclass
class TreeData:
    """A whole tree file: name, description, root node, steering profiles, extras.

    ``source`` is the file it was read from (``None``: in memory); ``SubTree`` paths are
    resolved relative to its folder. It is not part of the file's content.
    """

    name: str
    root: NodeData
    description: str | None = None
    steering: dict[str, Any] = field(default_factory=dict)
    extras: dict[str, Any] = field(default_factory=dict)
    source: str | None = field(default=None, compare=False)

    def nodes(self) -> Iterator[NodeData]:
        return self.root.walk()

    def find(self, node_id: str) -> NodeData | None:
        for node in self.nodes():
            if node.id == node_id:
                return node
        return None

    def clone(self) -> TreeData:
        return copy.deepcopy(self)
