"""Copy and paste of multi-node subtrees as text, across tabs and windows.

The clipboard text is JSON (``{"btstudio": "nodes/1", "nodes": [...]}``) of plain node
data, so it survives any system clipboard. Pasting gives every node a fresh id unique
in the target document.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from typing import Any

from btstudio.doc.document import TreeDocument
from btstudio.doc.tree_data import NodeData

MIME_TYPE = "application/x-btstudio-nodes"
TAG = "nodes/1"


def top_level(doc: TreeDocument, node_ids: Iterable[str]) -> list[str]:
    """The ids not inside another selected subtree, in tree order."""
    chosen = {i for i in node_ids if i in doc}
    order = {n.id: k for k, n in enumerate(doc.nodes())}
    return sorted(
        (i for i in chosen if not any(a in chosen for a in doc.ancestors(i))), key=order.__getitem__
    )


def node_to_dict(node: NodeData) -> dict[str, Any]:
    out: dict[str, Any] = {"id": node.id, "type": node.type}
    if node.name:
        out["name"] = node.name
    if node.params:
        out["params"] = node.params
    if node.ui:
        out["ui"] = node.ui
    if node.extras:
        out["extras"] = node.extras
    if node.children:
        out["children"] = [node_to_dict(c) for c in node.children]
    return out


def node_from_dict(data: dict[str, Any]) -> NodeData:
    return NodeData(
        id=str(data["id"]),
        type=str(data["type"]),
        name=data.get("name"),
        params=dict(data.get("params") or {}),
        children=[node_from_dict(c) for c in data.get("children") or []],
        ui=dict(data.get("ui") or {}),
        extras=dict(data.get("extras") or {}),
    )


def copy_text(doc: TreeDocument, node_ids: Iterable[str]) -> str:
    """Clipboard text of the selected subtrees (nested selections count once)."""
    nodes = [node_to_dict(doc.node(i)) for i in top_level(doc, node_ids)]
    return json.dumps({"btstudio": TAG, "nodes": nodes}, indent=1, sort_keys=True)


def parse_text(text: str) -> list[NodeData] | None:
    """The subtrees in clipboard text, or ``None`` when it is not btstudio node data."""
    try:
        data = json.loads(text)
    except (ValueError, TypeError):
        return None
    if not isinstance(data, dict) or data.get("btstudio") != TAG:
        return None
    try:
        return [node_from_dict(n) for n in data["nodes"]]
    except (KeyError, TypeError, ValueError, AttributeError):
        return None


def with_fresh_ids(doc: TreeDocument, nodes: Sequence[NodeData]) -> list[NodeData]:
    """Copies of ``nodes`` whose ids are unique in ``doc`` and among themselves.

    An id already free in the document is kept, so pasting into another tree keeps
    readable ids; clashing ones get a numeric suffix. Manual positions are dropped so
    the pasted nodes join the automatic layout.
    """
    taken: set[str] = set()
    out = []
    for top in nodes:
        copy = top.clone()
        for node in copy.walk():
            node.id = doc.unique_id(node.id, taken)
            taken.add(node.id)
        copy.ui.pop("pos", None)
        out.append(copy)
    return out
