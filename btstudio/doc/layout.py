"""Tidy tree layout (Qt-free): top-down or left-right, with manual positions.

A contour-based tidy layout in the spirit of Reingold–Tilford: every subtree is laid out
on its own, siblings are pushed together until their contours (the extent of each depth
level) keep ``sibling_gap`` apart, and each parent is centred over its first and last
child. Node sizes come from a callback (the canvas measures text); a node with a manual
position (``ui: {pos: [x, y]}``) moves its whole subtree along with it. Collapsed nodes
(``ui: {collapsed: true}``) hide their descendants.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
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


@dataclass
class LayoutCache:
    """Subtree contours kept between layouts, so an edit re-lays out only its ancestors.

    Call :meth:`invalidate` with every node whose size, children or collapsed state
    changed, together with its ancestors; everything else is reused. A cache belongs to
    one orientation and gap setting (:meth:`clear` when they change).
    """

    contours: dict[str, list[tuple[float, float]]] = field(default_factory=dict)
    offsets: dict[str, float] = field(default_factory=dict)
    dirty: set[str] = field(default_factory=set)
    key: tuple[object, ...] = ()

    def invalidate(self, ids: Iterable[str]) -> None:
        self.dirty.update(ids)

    def forget(self, ids: Iterable[str]) -> None:
        for node_id in ids:
            self.contours.pop(node_id, None)
            self.offsets.pop(node_id, None)
            self.dirty.discard(node_id)

    def clear(self) -> None:
        self.contours.clear()
        self.offsets.clear()
        self.dirty.clear()


def is_collapsed(node: NodeData) -> bool:
    return bool(node.ui.get("collapsed")) and bool(node.children)


def manual_position(node: NodeData) -> tuple[float, float] | None:
    pos = node.ui.get("pos")
    if (
        isinstance(pos, list | tuple)
        and len(pos) == 2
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
    cache: LayoutCache | None = None,
) -> LayoutResult:
    """Lay out the visible tree under ``root``; returns top-left rectangles by id.

    With a ``cache``, contours of subtrees not marked dirty are reused (same result,
    less work); without one everything is computed afresh.
    """
    top_down = orientation is Orientation.TOP_DOWN
    if cache is not None:
        key = (orientation, sibling_gap)
        if cache.key != key:
            cache.clear()
            cache.key = key
    sizes: dict[str, Size] = {}
    breadth: dict[str, float] = {}
    depth_of: dict[str, int] = {}
    level_extent: list[float] = []
    hidden: set[str] = set()
    closed: set[str] = set()
    order: list[NodeData] = []

    # Pass 1: sizes, depths and each level's thickness (iterative, parents first).
    stack: list[tuple[NodeData, int]] = [(root, 0)]
    while stack:
        node, depth = stack.pop()
        w, h = size_of(node)
        nid = node.id
        sizes[nid] = (w, h)
        breadth[nid] = w if top_down else h
        depth_of[nid] = depth
        order.append(node)
        if len(level_extent) <= depth:
            level_extent.append(0.0)
        thickness = h if top_down else w
        if thickness > level_extent[depth]:
            level_extent[depth] = thickness
        if node.ui and is_collapsed(node):
            closed.add(nid)
            for child in node.children:
                hidden.update(n.id for n in child.walk())
        elif node.children:
            stack.extend((c, depth + 1) for c in reversed(node.children))

    level_pos = [0.0]
    for extent in level_extent[:-1]:
        level_pos.append(level_pos[-1] + extent + level_gap)

    # Pass 2 (children before parents): contours and child offsets relative to parent.
    offsets: dict[str, float] = cache.offsets if cache is not None else {}
    contours: dict[str, list[tuple[float, float]]] = cache.contours if cache is not None else {}
    dirty = cache.dirty if cache is not None else None
    for node in reversed(order):
        if dirty is not None and node.id not in dirty and node.id in contours:
            continue
        half = breadth[node.id] / 2.0
        kids = node.children if node.id not in closed else []
        if not kids:
            contours[node.id] = [(-half, half)]
            continue
        merged = list(contours[kids[0].id])
        placed = [0.0]
        for child in kids[1:]:
            cont = contours[child.id]
            common = min(len(merged), len(cont))
            shift = max(merged[d][1] - cont[d][0] for d in range(common)) + sibling_gap
            placed.append(shift)
            for d in range(common):
                lo, hi = cont[d]
                mlo, mhi = merged[d]
                merged[d] = (
                    mlo if mlo < lo + shift else lo + shift,
                    mhi if mhi > hi + shift else hi + shift,
                )
            for d in range(common, len(cont)):
                lo, hi = cont[d]
                merged.append((lo + shift, hi + shift))
        mid = (placed[0] + placed[-1]) / 2.0
        for child, off in zip(kids, placed, strict=True):
            offsets[child.id] = off - mid
        merged.insert(0, (-half + mid, half + mid))
        contours[node.id] = [(lo - mid, hi - mid) for lo, hi in merged]

    if dirty is not None:  # nodes hidden by collapsing stay dirty until they are shown
        dirty.difference_update(n.id for n in order)

    # Pass 3 (parents first): absolute centres, then manual positions shift subtrees.
    rects: dict[str, Rect] = {}
    centre: dict[str, float] = {root.id: 0.0}
    shift_of: dict[str, tuple[float, float]] = {root.id: (0.0, 0.0)}
    for node in order:
        nid = node.id
        c = centre[nid]
        w, h = sizes[nid]
        depth_at = level_pos[depth_of[nid]]
        if top_down:
            x, y = c - w / 2.0, depth_at
        else:
            x, y = depth_at, c - h / 2.0
        dx, dy = shift_of[nid]
        manual = manual_position(node) if use_manual and node.ui else None
        if manual is not None:
            dx, dy = manual[0] - x, manual[1] - y
        rects[nid] = (x + dx, y + dy, w, h)
        if nid not in closed:
            for child in node.children:
                centre[child.id] = c + offsets[child.id]
                shift_of[child.id] = (dx, dy)
    return LayoutResult(rects, hidden, orientation)
