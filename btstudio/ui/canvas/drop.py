"""Where a drop lands: onto a node (as its last child) or between two children.

Pure geometry over the layout rectangles, so the palette drop, the node drag and the
tests share one rule:

* over a card that takes another child: become its last child;
* over a leaf or a full decorator: insert before/after it among its siblings
  (whichever half of the card the pointer is in);
* over the gap between (or just beside) the children of a node: insert at that index.
"""

from __future__ import annotations

from collections.abc import Set as AbstractSet
from dataclasses import dataclass

from btstudio.doc.document import TreeDocument
from btstudio.doc.layout import LayoutResult, Orientation

Line = tuple[float, float, float, float]


@dataclass(frozen=True)
class DropTarget:
    """Insert under ``parent`` at ``index`` (``None``: append); ``line`` is the indicator."""

    parent: str
    index: int | None
    onto: str | None
    line: Line | None


def _inside(rect: tuple[float, float, float, float], x: float, y: float) -> bool:
    return rect[0] <= x <= rect[0] + rect[2] and rect[1] <= y <= rect[1] + rect[3]


def _accepts(doc: TreeDocument, node_id: str, exclude: AbstractSet[str], incoming: int) -> bool:
    limit = doc.max_children(node_id)
    if limit is None:
        return True
    staying = [c for c in doc.children_ids(node_id) if c not in exclude]
    return len(staying) + incoming <= limit


def _sibling_line(layout: LayoutResult, node_id: str, after: bool) -> Line:
    x, y, w, h = layout.rects[node_id]
    if layout.orientation is Orientation.TOP_DOWN:
        lx = x + w + 12 if after else x - 12
        return (lx, y - 4, lx, y + h + 4)
    ly = y + h + 10 if after else y - 10
    return (x - 4, ly, x + w + 4, ly)


def find_drop_target(
    doc: TreeDocument,
    layout: LayoutResult,
    x: float,
    y: float,
    exclude: AbstractSet[str] = frozenset(),
    incoming: int = 1,
) -> DropTarget | None:
    """The target under scene point ``(x, y)``; ``exclude``: dragged subtrees' ids."""
    top_down = layout.orientation is Orientation.TOP_DOWN
    rects = layout.rects
    for node_id, rect in rects.items():
        if node_id in exclude or not _inside(rect, x, y):
            continue
        if _accepts(doc, node_id, exclude, incoming):
            return DropTarget(node_id, None, node_id, None)
        parent = doc.parent_id(node_id)
        if parent is None or not _accepts(doc, parent, exclude, incoming):
            return None
        after = (x > rect[0] + rect[2] / 2) if top_down else (y > rect[1] + rect[3] / 2)
        index = doc.index_of(node_id) + (1 if after else 0)
        return DropTarget(parent, index, None, _sibling_line(layout, node_id, after))
    best: tuple[float, DropTarget] | None = None
    for node in doc.nodes():
        kids = [c.id for c in node.children if c.id in rects]
        if not kids or node.id in exclude or node.id in layout.hidden:
            continue
        if not _accepts(doc, node.id, exclude, incoming):
            continue
        first, last = rects[kids[0]], rects[kids[-1]]
        if top_down:
            band_lo = min(rects[k][1] for k in kids)
            band_hi = max(rects[k][1] + rects[k][3] for k in kids)
            lo, hi, pos, depth = first[0] - 40, last[0] + last[2] + 40, x, y
        else:
            band_lo = min(rects[k][0] for k in kids)
            band_hi = max(rects[k][0] + rects[k][2] for k in kids)
            lo, hi, pos, depth = first[1] - 30, last[1] + last[3] + 30, y, x
        if not (band_lo - 8 <= depth <= band_hi + 8 and lo <= pos <= hi):
            continue
        centres = [
            (rects[k][0] + rects[k][2] / 2) if top_down else (rects[k][1] + rects[k][3] / 2)
            for k in kids
        ]
        slot = sum(1 for c in centres if c < pos)
        all_ids = doc.children_ids(node.id)
        index = all_ids.index(kids[slot]) if slot < len(kids) else len(all_ids)
        anchor, after = (kids[slot], False) if slot < len(kids) else (kids[-1], True)
        distance = abs(depth - (band_lo + band_hi) / 2)
        target = DropTarget(node.id, index, None, _sibling_line(layout, anchor, after))
        if best is None or distance < best[0]:
            best = (distance, target)
    return best[1] if best else None
