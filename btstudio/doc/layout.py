"""Tidy tree layout (Qt-free): top-down or left-right, with manual positions.

A contour-based tidy layout in the spirit of Reingold–Tilford: every subtree is laid out
on its own, siblings are pushed together until their contours (the extent of each depth
level) keep ``sibling_gap`` apart, and each parent is centred over its first and last
child. Node sizes come from a callback (the canvas measures text); a node with a manual
position (``ui: {pos: [x, y]}``) moves its whole subtree along with it. Collapsed nodes
(``ui: {collapsed: true}``) hide their descendants.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from enum import StrEnum

from btstudio.doc.tree_data import NodeData

Size = tuple[float, float]
Rect = tuple[float, float, float, float]  # x, y (top-left), width, height


class Orientation(StrEnum):
    TOP_DOWN = "top_down"
    LEFT_RIGHT = "left_right"


@dataclass
class LayoutResult:
    """Rectangles of visible nodes, the ids hidden by collapsing, and the bounds."""

    rects: dict[str, Rect] = field(default_factory=dict)
    hidden: set[str] = field(default_factory=set)
    orientation: Orientation = Orientation.TOP_DOWN

    def bounds(self) -> Rect:
        if not self.rects:
            return (0.0, 0.0, 0.0, 0.0)
        xs = [r[0] for r in self.rects.values()]
        ys = [r[1] for r in self.rects.values()]
        x2 = max(r[0] + r[2] for r in self.rects.values())
        y2 = max(r[1] + r[3] for r in self.rects.values())
        return (min(xs), min(ys), x2 - min(xs), y2 - min(ys))


def is_collapsed(node: NodeData) -> bool:
    return bool(node.ui.get("collapsed")) and bool(node.children)


def manual_position(node: NodeData) -> tuple[float, float] | None:
    pos = node.ui.get("pos")
    if (
        isinstance(pos, list | tuple) and len(pos) == 2
        and all(isinstance(v, int | float) and not isinstance(v, bool) for v in pos)
    ):
        return float(pos[0]), float(pos[1])
    return None


def tidy_layout(
    root: NodeData,
    size_of: Callable[[NodeData], Size],
    orientation: Orientation = Orientation.TOP_DOWN,
    sibling_gap: float = 24.0,
    level_gap: float = 56.0,
    use_manual: bool = True,
) -> LayoutResult:
    """Lay out the visible tree under ``root``; returns top-left rectangles by id."""
    top_down = orientation is Orientation.TOP_DOWN
    sizes: dict[str, Size] = {}
    depth_of: dict[str, int] = {}
    level_extent: list[float] = []
    hidden: set[str] = set()
    order: list[NodeData] = []

    # Pass 1: sizes, depths and each level's thickness (iterative, parents first).
    stack: list[tuple[NodeData, int]] = [(root, 0)]
    while stack:
        node, depth = stack.pop()
        w, h = size_of(node)
        sizes[node.id] = (w, h)
        depth_of[node.id] = depth
        order.append(node)
        if len(level_extent) <= depth:
            level_extent.append(0.0)
        level_extent[depth] = max(level_extent[depth], h if top_down else w)
        if is_collapsed(node):
            for child in node.children:
                hidden.update(n.id for n in child.walk())
        else:
            stack.extend((c, depth + 1) for c in reversed(node.children))

    level_pos = [0.0]
    for extent in level_extent[:-1]:
        level_pos.append(level_pos[-1] + extent + level_gap)

    def breadth(node_id: str) -> float:
        w, h = sizes[node_id]
        return w if top_down else h

    # Pass 2 (children before parents): contours and child offsets relative to parent.
    offsets: dict[str, float] = {}
    contours: dict[str, list[tuple[float, float]]] = {}
    for node in reversed(order):
        half = breadth(node.id) / 2.0
        kids = [] if is_collapsed(node) else node.children
        if not kids:
            contours[node.id] = [(-half, half)]
            continue
        merged = list(contours[kids[0].id])
        placed = [0.0]
        for child in kids[1:]:
            cont = contours[child.id]
            shift = max(
                merged[d][1] - cont[d][0] + sibling_gap for d in range(min(len(merged), len(cont)))
            )
            placed.append(shift)
            for d, (lo, hi) in enumerate(cont):
                if d < len(merged):
                    merged[d] = (min(merged[d][0], lo + shift), max(merged[d][1], hi + shift))
                else:
                    merged.append((lo + shift, hi + shift))
            contours.pop(child.id)
        contours.pop(kids[0].id)
        mid = (placed[0] + placed[-1]) / 2.0
        for child, off in zip(kids, placed, strict=True):
            offsets[child.id] = off - mid
        contours[node.id] = [(-half, half)] + [(lo - mid, hi - mid) for lo, hi in merged]

    # Pass 3 (parents first): absolute centres, then manual positions shift subtrees.
    rects: dict[str, Rect] = {}
    centre: dict[str, float] = {root.id: 0.0}
    shift_of: dict[str, tuple[float, float]] = {root.id: (0.0, 0.0)}
    for node in order:
        c = centre[node.id]
        w, h = sizes[node.id]
        depth_at = level_pos[depth_of[node.id]]
        if top_down:
            x, y = c - w / 2.0, depth_at
        else:
            x, y = depth_at, c - h / 2.0
        dx, dy = shift_of[node.id]
        manual = manual_position(node) if use_manual else None
        if manual is not None:
            dx, dy = manual[0] - x, manual[1] - y
        rects[node.id] = (x + dx, y + dy, w, h)
        if not is_collapsed(node):
            for child in node.children:
                centre[child.id] = c + offsets[child.id]
                shift_of[child.id] = (dx, dy)
    return LayoutResult(rects, hidden, orientation)
