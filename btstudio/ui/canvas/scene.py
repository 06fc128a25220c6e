"""TreeScene: the canvas items of one document, kept in step with its events.

Structural events add or remove only the affected items; text events refresh one card;
every change ends with a relayout (pure Python, :func:`btstudio.doc.layout.tidy_layout`)
that moves cards whose rectangles changed and redraws the edge layer.
"""

from __future__ import annotations

from PySide6.QtCore import QLineF, QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QPainter, QPen
from PySide6.QtWidgets import QGraphicsItem, QGraphicsScene, QStyleOptionGraphicsItem, QWidget

from btstudio.doc import events as ev
from btstudio.doc.document import TreeDocument
from btstudio.doc.layout import (
    LayoutCache,
    LayoutResult,
    Orientation,
    is_collapsed,
    tidy_layout,
)
from btstudio.doc.tree_data import NodeData
from btstudio.ui import theme
from btstudio.ui.canvas.node_item import NodeItem
from btstudio.ui.canvas.subtree_item import InnerItem, SubtreeItem, make_item


class EdgeLayer(QGraphicsItem):
    """All parent→child connections as elbow lines (like Groot2), drawn in one call."""

    def __init__(self) -> None:
        super().__init__()
        self.segments: list[tuple[float, float, float, float]] = []
        self._lines: list[QLineF] | None = None
        self._bounds = QRectF()
        self.setZValue(0.0)
        self.indicator: tuple[QPointF, QPointF] | None = None
        self.hot: list[tuple[str, tuple[float, ...]]] = []  # (status, segment) drawn on top

    def set_hot(self, hot: list[tuple[str, tuple[float, ...]]]) -> None:
        """Edges of the selected fish's path this tick, by the child's status."""
        if hot != self.hot:
            self.hot = hot
            self.update()

    def set_segments(self, segments: list[tuple[float, float, float, float]]) -> None:
        self.prepareGeometryChange()
        self.segments = segments
        self._lines = None
        if segments:
            xs = [v for s in segments for v in (s[0], s[2])]
            ys = [v for s in segments for v in (s[1], s[3])]
            self._bounds = QRectF(min(xs), min(ys), max(xs) - min(xs), max(ys) - min(ys))
        else:
            self._bounds = QRectF()
        self.update()

    def set_indicator(self, line: tuple[QPointF, QPointF] | None) -> None:
        self.prepareGeometryChange()
        self.indicator = line
        self.update()

    def boundingRect(self) -> QRectF:
        rect = self._bounds.adjusted(-4, -4, 4, 4)
        if self.indicator is not None:
            a, b = self.indicator
            rect = rect.united(QRectF(a, b).normalized().adjusted(-6, -6, 6, 6))
        return rect

    def paint(
        self, painter: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        if self._lines is None:
            self._lines = [QLineF(*s) for s in self.segments]
        painter.setPen(QPen(theme.EDGE, 1.6))
        painter.drawLines(self._lines)
        for status, seg in self.hot:
            colour = theme.STATUS_COLOURS.get(status, theme.EDGE)
            width = 4.0 if status == "RUNNING" else 2.6
            painter.setPen(QPen(colour, width, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap))
            painter.drawLine(QLineF(*seg))
        if self.indicator is not None:
            painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
            painter.setPen(QPen(theme.DROP, 4.0, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap))
            painter.drawLine(*self.indicator)


class TreeScene(QGraphicsScene):
    """Cards and edges of ``doc``; emits ``layout_changed`` after each relayout."""

    layout_changed = Signal()
    statuses_shown = Signal(bool)  # a fish's statuses appeared on / left the cards

    def __init__(self, doc: TreeDocument, orientation: Orientation = Orientation.TOP_DOWN):
        super().__init__()
        self.doc = doc
        self.orientation = orientation
        self.items_by_id: dict[str, NodeItem] = {}
        self._placed: dict[str, tuple[float, float]] = {}
        self.layout_cache = LayoutCache()
        self.layout = LayoutResult()
        self.edges = EdgeLayer()
        self.statuses: dict[str, str] = {}  # shown on the cards (set_statuses)
        self.addItem(self.edges)
        self.setBackgroundBrush(QBrush(theme.BACKGROUND))
        self.setItemIndexMethod(QGraphicsScene.ItemIndexMethod.NoIndex)
        self.rebuild()
        doc.events.connect(self._on_event)

    def close(self) -> None:
        self.doc.events.disconnect(self._on_event)

    # ------------------------------------------------------------------ items
    def _spec(self, node: NodeData):
        reg = self.doc.registry
        return reg.get(node.type) if node.type in reg else None

    def _add_subtree(self, node: NodeData) -> None:
        for n in node.walk():
            item = make_item(n, self._spec(n))
            self.items_by_id[n.id] = item
            self.addItem(item)

    def _remove_ids(self, ids: tuple[str, ...] | list[str]) -> None:
        self.layout_cache.forget(ids)
        for node_id in ids:
            self._placed.pop(node_id, None)
            item = self.items_by_id.pop(node_id, None)
            if item is not None:
                self.removeItem(item)

    def rebuild(self) -> None:
        """Drop every card and make them again (the slow path; also the bench baseline)."""
        self._remove_ids(list(self.items_by_id))
        self.layout_cache.clear()
        self._add_subtree(self.doc.root)
        self.relayout()

    def _invalidate(self, node_id: str) -> None:
        """The node's size or children changed: its and its ancestors' contours."""
        if node_id in self.doc:
            self.layout_cache.invalidate([node_id, *self.doc.ancestors(node_id)])

    def refresh_node(self, node_id: str) -> None:
        self._invalidate(node_id)
        if node_id in self.items_by_id and node_id in self.doc:
            node = self.doc.node(node_id)
            self.items_by_id[node_id].update_from(node, self._spec(node))

    def _on_event(self, event: ev.DocEvent) -> None:
        if isinstance(event, ev.NodeAdded):
            self._add_subtree(self.doc.node(event.node_id))
            self.refresh_node(event.parent_id)
        elif isinstance(event, ev.NodeRemoved):
            self._remove_ids(event.subtree_ids)
            self.refresh_node(event.parent_id)
        elif isinstance(event, ev.NodeMoved):
            self.refresh_node(event.old_parent)
            self.refresh_node(event.new_parent)
        elif isinstance(event, ev.RootReplaced):
            self.layout_cache.clear()
            missing = [n for n in self.doc.nodes() if n.id not in self.items_by_id]
            gone = [i for i in self.items_by_id if i not in self.doc]
            self._remove_ids(gone)
            for node in missing:
                item = make_item(node, self._spec(node))
                self.items_by_id[node.id] = item
                self.addItem(item)
        elif isinstance(event, ev.NodeRenamed):
            item = self.items_by_id.pop(event.old_id)
            self.items_by_id[event.new_id] = item
            self._placed.pop(event.old_id, None)
            self.layout_cache.forget([event.old_id])
            self.refresh_node(event.new_id)
        elif isinstance(event, ev.ParamChanged | ev.NameChanged | ev.UiChanged):
            self.refresh_node(event.node_id)
            if isinstance(event, ev.UiChanged) and event.key == "collapsed":
                for node in self.doc.node(event.node_id).walk():
                    self.refresh_node(node.id)
            for parent in self.doc.ancestors(event.node_id):
                if self.items_by_id[parent].collapsed:
                    self.refresh_node(parent)
        else:
            return
        self.relayout()

    # ------------------------------------------------------------------ layout
    def set_orientation(self, orientation: Orientation) -> None:
        self.orientation = orientation
        self.relayout()

    def relayout(self) -> None:
        """Place every card by the tidy layout and redraw the edges."""
        items = self.items_by_id
        self.layout = tidy_layout(
            self.doc.root, lambda n: items[n.id].size, self.orientation, cache=self.layout_cache
        )
        placed = self._placed
        for node_id, rect in self.layout.rects.items():
            item = items[node_id]
            xy = (rect[0], rect[1])
            if placed.get(node_id) != xy:
                item.setPos(*xy)
                placed[node_id] = xy
            if not item.isVisible():
                item.setVisible(True)
        for node_id in self.layout.hidden:
            item = items[node_id]
            if item.isVisible():
                item.setVisible(False)
                item.setSelected(False)
            placed.pop(node_id, None)
        self._update_orders()
        self.update_edges()
        self.layout_changed.emit()

    def forget_positions(self, ids) -> None:
        """Cards moved by hand (a drag) are placed again by the next relayout."""
        for node_id in ids:
            self._placed.pop(node_id, None)

    def _update_orders(self) -> None:
        items = self.items_by_id
        for node in self.doc.nodes():
            kids = node.children
            many = len(kids) > 1
            for k, child in enumerate(kids):
                item = items[child.id]
                order = k + 1 if many else None
                if item.order != order:
                    item.order = order
                    item.update()

    def update_edges(self, live: set[str] | frozenset[str] = frozenset()) -> None:
        """Recompute the edge lines from the layout; ``live`` ids (being dragged) are
        taken from their cards' current positions instead."""
        rects = dict(self.layout.rects)
        for node_id in live:
            item = self.items_by_id.get(node_id)
            if item is not None and node_id in rects:
                pos = item.pos()
                r = rects[node_id]
                rects[node_id] = (pos.x(), pos.y(), r[2], r[3])
        top_down = self.orientation is Orientation.TOP_DOWN
        segments: list[tuple[float, float, float, float]] = []
        add = segments.append
        stack = [self.doc.root]
        while stack:
            node = stack.pop()
            kids = node.children
            if not kids or node.id not in rects or is_collapsed(node):
                continue
            stack.extend(kids)
            px, py, pw, ph = rects[node.id]
            if top_down:
                sx, sy = px + pw / 2, py + ph
                ends = [(q[0] + q[2] / 2, q[1]) for c in kids if (q := rects.get(c.id))]
                if not ends:
                    continue
                mid = sy + max(14.0, (min(e[1] for e in ends) - sy) / 2)
                add((sx, sy, sx, mid))
                xs = [e[0] for e in ends] + [sx]
                add((min(xs), mid, max(xs), mid))
                for ex, ey in ends:
                    add((ex, mid, ex, ey))
            else:
                sx, sy = px + pw, py + ph / 2
                ends = [(q[0], q[1] + q[3] / 2) for c in kids if (q := rects.get(c.id))]
                if not ends:
                    continue
                mid = sx + max(14.0, (min(e[0] for e in ends) - sx) / 2)
                add((sx, sy, mid, sy))
                ys = [e[1] for e in ends] + [sy]
                add((mid, min(ys), mid, max(ys)))
                for ex, ey in ends:
                    add((mid, ey, ex, ey))
        self.edges.set_segments(segments)
        if self.statuses:
            self.edges.set_hot(self._hot_edges(self.statuses))

    # ------------------------------------------------------------------ selection
    def selected_ids(self) -> list[str]:
        """Selected node ids in tree order."""
        chosen = {i.node_id for i in self.selectedItems() if isinstance(i, NodeItem)}
        return [n.id for n in self.doc.nodes() if n.id in chosen]

    def select_ids(self, ids: list[str] | set[str]) -> None:
        wanted = set(ids)
        self.blockSignals(True)
        for node_id, item in self.items_by_id.items():
            item.setSelected(node_id in wanted and item.isVisible())
        self.blockSignals(False)
        self.selectionChanged.emit()

    def node_at(self, pos: QPointF, exclude: set[str] = frozenset()) -> NodeItem | None:  # type: ignore[assignment]
        for found in self.items(pos):
            item = found.parentItem() if isinstance(found, InnerItem) else found  # its SubTree
            if isinstance(item, NodeItem) and item.isVisible() and item.node_id not in exclude:
                return item
        return None

    # ------------------------------------------------------------------ overlays
    def set_problems(self, by_node: dict[str, list[str]]) -> None:
        for node_id, item in self.items_by_id.items():
            item.set_problems(by_node.get(node_id, []))

    def set_statuses(self, statuses: dict[str, str | None]) -> None:
        """Tint cards by this tick's status (the debugger calls this): visited cards in
        their status colour, the others dimmed, and the edges into visited nodes drawn
        in the child's status colour (the running path stands out). ``{}`` clears."""
        shown = {k: v for k, v in statuses.items() if v}
        if bool(shown) != bool(self.statuses):
            self.statuses_shown.emit(bool(shown))
        self.statuses = shown
        for node_id, item in self.items_by_id.items():
            item.set_status(shown.get(node_id), dimmed=bool(shown) and node_id not in shown)
            if isinstance(item, SubtreeItem):  # an expanded subtree: by prefixed id
                item.set_inner_statuses(shown)
        self.edges.set_hot(self._hot_edges(shown))

    def _hot_edges(self, shown: dict[str, str]) -> list[tuple[str, tuple[float, ...]]]:
        """(status, segment) for each parent→child elbow whose child was visited."""
        rects = self.layout.rects
        out: list[tuple[str, tuple[float, ...]]] = []
        top_down = self.orientation is Orientation.TOP_DOWN
        for node in self.doc.nodes():
            kids = [c for c in node.children if c.id in shown and c.id in rects]
            if not kids or node.id not in shown or node.id not in rects or is_collapsed(node):
                continue
            px, py, pw, ph = rects[node.id]
            every = [rects[c.id] for c in node.children if c.id in rects]
            for child in kids:
                q = rects[child.id]
                status = shown[child.id]
                if top_down:
                    sx, sy, ex, ey = px + pw / 2, py + ph, q[0] + q[2] / 2, q[1]
                    mid = sy + max(14.0, (min(r[1] for r in every) - sy) / 2)
                    out += [(status, (sx, sy, sx, mid)), (status, (sx, mid, ex, mid))]
                    out.append((status, (ex, mid, ex, ey)))
                else:
                    sx, sy, ex, ey = px + pw, py + ph / 2, q[0], q[1] + q[3] / 2
                    mid = sx + max(14.0, (min(r[0] for r in every) - sx) / 2)
                    out += [(status, (sx, sy, mid, sy)), (status, (mid, sy, mid, ey))]
                    out.append((status, (mid, ey, ex, ey)))
        return out
