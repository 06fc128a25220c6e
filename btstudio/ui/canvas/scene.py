"""TreeScene: the canvas items of one document, kept in step with its events.

Structural events add or remove only the affected items; text events refresh one card;
every change ends with a relayout (pure Python, :func:`btstudio.doc.layout.tidy_layout`)
that moves cards whose rectangles changed and redraws the edge layer.
"""

from __future__ import annotations

from PySide6.QtCore import QPointF, QRectF, Qt, Signal
from PySide6.QtGui import QBrush, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import QGraphicsItem, QGraphicsScene, QStyleOptionGraphicsItem, QWidget

from btstudio.doc import events as ev
from btstudio.doc.document import TreeDocument
from btstudio.doc.layout import LayoutResult, Orientation, tidy_layout
from btstudio.doc.tree_data import NodeData
from btstudio.ui import theme
from btstudio.ui.canvas.node_item import NodeItem


class EdgeLayer(QGraphicsItem):
    """All parent→child connections as one path (elbow lines, like Groot2)."""

    def __init__(self) -> None:
        super().__init__()
        self.path = QPainterPath()
        self.setZValue(0.0)
        self.indicator: tuple[QPointF, QPointF] | None = None

    def set_path(self, path: QPainterPath) -> None:
        self.prepareGeometryChange()
        self.path = path

    def set_indicator(self, line: tuple[QPointF, QPointF] | None) -> None:
        self.prepareGeometryChange()
        self.indicator = line

    def boundingRect(self) -> QRectF:  # noqa: N802 - Qt API
        rect = self.path.boundingRect().adjusted(-4, -4, 4, 4)
        if self.indicator is not None:
            a, b = self.indicator
            rect = rect.united(QRectF(a, b).normalized().adjusted(-6, -6, 6, 6))
        return rect

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        painter.setPen(QPen(theme.EDGE, 1.6))
        painter.setBrush(Qt.BrushStyle.NoBrush)
        painter.drawPath(self.path)
        if self.indicator is not None:
            painter.setPen(QPen(theme.DROP, 4.0, Qt.PenStyle.SolidLine, Qt.PenCapStyle.RoundCap))
            painter.drawLine(*self.indicator)
            painter.setBrush(QBrush(theme.DROP))


class TreeScene(QGraphicsScene):
    """Cards and edges of ``doc``; emits ``layout_changed`` after each relayout."""

    layout_changed = Signal()

    def __init__(self, doc: TreeDocument, orientation: Orientation = Orientation.TOP_DOWN):
        super().__init__()
        self.doc = doc
        self.orientation = orientation
        self.items_by_id: dict[str, NodeItem] = {}
        self.layout = LayoutResult()
        self.edges = EdgeLayer()
        self.addItem(self.edges)
        self.setBackgroundBrush(QBrush(theme.BACKGROUND))
        self.setItemIndexMethod(QGraphicsScene.ItemIndexMethod.NoIndex)
        self.rebuild()
        doc.events.connect(self._on_event)

    def close(self) -> None:
        self.doc.events.disconnect(self._on_event)

    # ------------------------------------------------------------------ items
    def _spec(self, node: NodeData):  # type: ignore[no-untyped-def]
        reg = self.doc.registry
        return reg.get(node.type) if node.type in reg else None

    def _add_subtree(self, node: NodeData) -> None:
        for n in node.walk():
            item = NodeItem(n, self._spec(n))
            self.items_by_id[n.id] = item
            self.addItem(item)

    def _remove_ids(self, ids: tuple[str, ...] | list[str]) -> None:
        for node_id in ids:
            item = self.items_by_id.pop(node_id, None)
            if item is not None:
                self.removeItem(item)

    def rebuild(self) -> None:
        """Drop every card and make them again (the slow path; also the bench baseline)."""
        self._remove_ids(list(self.items_by_id))
        self._add_subtree(self.doc.root)
        self.relayout()

    def refresh_node(self, node_id: str) -> None:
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
            missing = [n for n in self.doc.nodes() if n.id not in self.items_by_id]
            gone = [i for i in self.items_by_id if i not in self.doc]
            self._remove_ids(gone)
            for node in missing:
                item = NodeItem(node, self._spec(node))
                self.items_by_id[node.id] = item
                self.addItem(item)
        elif isinstance(event, ev.NodeRenamed):
            item = self.items_by_id.pop(event.old_id)
            self.items_by_id[event.new_id] = item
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
        self.layout = tidy_layout(self.doc.root, lambda n: items[n.id].size, self.orientation)
        for node_id, (x, y, _w, _h) in self.layout.rects.items():
            item = items[node_id]
            if item.pos().x() != x or item.pos().y() != y:
                item.setPos(x, y)
            if not item.isVisible():
                item.setVisible(True)
        for node_id in self.layout.hidden:
            items[node_id].setVisible(False)
            items[node_id].setSelected(False)
        self._update_orders()
        self.update_edges()
        self.layout_changed.emit()

    def _update_orders(self) -> None:
        for node in self.doc.nodes():
            many = len(node.children) > 1
            for k, child in enumerate(node.children):
                item = self.items_by_id[child.id]
                order = k + 1 if many else None
                if item.order != order:
                    item.order = order
                    item.update()

    def update_edges(self, offsets: dict[str, QPointF] | None = None) -> None:
        """Redraw edges; ``offsets`` shifts dragged cards' anchors during a drag."""
        path = QPainterPath()
        top_down = self.orientation is Orientation.TOP_DOWN
        rects = self.layout.rects
        for node in self.doc.nodes():
            if node.id not in rects or not node.children or node.id in self.layout.hidden:
                continue
            if self.items_by_id[node.id].collapsed:
                continue
            parent = self.items_by_id[node.id]
            start = parent.bottom_anchor() if top_down else parent.right_anchor()
            for child in node.children:
                if child.id not in rects:
                    continue
                item = self.items_by_id[child.id]
                end = item.top_anchor() if top_down else item.left_anchor()
                if top_down:
                    mid = (start.y() + end.y()) / 2 if end.y() > start.y() else start.y() + 14
                    path.moveTo(start)
                    path.lineTo(start.x(), mid)
                    path.lineTo(end.x(), mid)
                    path.lineTo(end)
                else:
                    mid = (start.x() + end.x()) / 2 if end.x() > start.x() else start.x() + 14
                    path.moveTo(start)
                    path.lineTo(mid, start.y())
                    path.lineTo(mid, end.y())
                    path.lineTo(end)
        self.edges.set_path(path)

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
        for item in self.items(pos):
            if isinstance(item, NodeItem) and item.isVisible() and item.node_id not in exclude:
                return item
        return None

    # ------------------------------------------------------------------ overlays
    def set_problems(self, by_node: dict[str, list[str]]) -> None:
        for node_id, item in self.items_by_id.items():
            node = self.doc.node(node_id)
            item.set_problems(by_node.get(node_id, []), node, self._spec(node))

    def set_statuses(self, statuses: dict[str, str | None]) -> None:
        """Colour cards by run status (the debugger calls this); missing ids are cleared."""
        for node_id, item in self.items_by_id.items():
            item.set_status(statuses.get(node_id))
