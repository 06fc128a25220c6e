"""The card of a ``SubTree`` node: the file it names, its broken reason, its subtree.

A SubTree node is a leaf of the document; its card shows the referenced file's name.
When the reference is broken the card is red and says why (the located problem). When
expanded (a view state, not saved), the card grows to hold the referenced subtree as
read-only, dimmed cards laid out like any tree; they take run statuses by their
prefixed ids (``<subtree id>/<inner id>``) like any other node.
"""

from __future__ import annotations

from collections.abc import Mapping

from PySide6.QtCore import QLineF, QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QPainter, QPen
from PySide6.QtWidgets import QGraphicsItem, QStyleOptionGraphicsItem, QWidget

from btstudio.doc.layout import Orientation, tidy_layout
from btstudio.doc.subtree import SUBTREE
from btstudio.doc.tree_data import NodeData
from btstudio.registry import NodeSpec, Registry
from btstudio.ui import theme
from btstudio.ui.canvas.node_item import HEADER_H, LINE_H, PAD, NodeItem

INNER_PAD = 12.0
INNER_OPACITY = 0.6
BROKEN_TINT = QColor(239, 83, 80, 70)  # over the card body: a red card


class InnerItem(NodeItem):
    """A read-only card of an expanded subtree: not selectable, not draggable."""

    def __init__(self, node: NodeData, spec: NodeSpec | None) -> None:
        super().__init__(node, spec)
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable, False)
        self.setAcceptedMouseButtons(Qt.MouseButton.NoButton)
        self.setOpacity(INNER_OPACITY)


class SubtreeItem(NodeItem):
    """A SubTree node's card (see the module docstring)."""

    def __init__(self, node: NodeData, spec: NodeSpec | None) -> None:
        self.resolved: NodeData | None = None
        self.registry: Registry | None = None
        self.expanded = False
        self.inner: dict[str, InnerItem] = {}
        self.inner_edges: list[QLineF] = []
        self.reason = ""
        self.inner_statuses: Mapping[str, str | None] = {}
        super().__init__(node, spec)

    @property
    def file(self) -> str:
        value = self._node.params.get("file")
        return value if isinstance(value, str) else ""

    def update_from(self, node: NodeData, spec: NodeSpec | None) -> None:
        super().update_from(node, spec)
        if self.file:  # the file it runs, in place of the plain 'file: ...' line
            shown = f"\u2192 {self.file}"
            self.lines = [shown if ln.startswith("file: ") else ln for ln in self.lines]
        self._grow()

    def set_problems(self, problems: list[str]) -> None:
        self.reason = problems[0] if problems else ""
        super().set_problems(problems)
        self._grow()

    def set_resolved(self, root: NodeData | None, registry: Registry, expanded: bool) -> bool:
        """Take the resolved (prefixed) subtree and whether to show it; True if the card's
        size changed."""
        before = self.size
        self.registry = registry
        if root != self.resolved or expanded != self.expanded:  # equal data: keep the cards
            self.resolved, self.expanded = root, expanded
            self._build_inner()
        self._grow()
        return self.size != before

    def _build_inner(self) -> None:
        for item in self.inner.values():
            scene = item.scene()
            if scene is not None:
                scene.removeItem(item)
        self.inner = {}
        if not self.expanded or self.resolved is None or self.registry is None:
            return
        registry = self.registry
        for node in self.resolved.walk():
            spec = registry.get(node.type) if node.type in registry else None
            item = InnerItem(node, spec)
            item.setParentItem(self)
            self.inner[node.id] = item
        self.set_inner_statuses(self.inner_statuses)  # a rebuilt subtree keeps this tick's

    def _grow(self) -> None:
        """The card's own text block, plus the expanded subtree below it."""
        base_h = HEADER_H + PAD / 2 + LINE_H + 2 + LINE_H * len(self.lines) + PAD / 2
        if self.comment:
            base_h += LINE_H
        if self.reason:
            base_h += LINE_H
        width = self._rect.width()
        height = base_h
        self.inner_edges = []
        if self.inner and self.resolved is not None:
            items = self.inner
            layout = tidy_layout(
                self.resolved, lambda n: items[n.id].size, Orientation.TOP_DOWN, use_manual=False
            )
            x0, y0, w, h = layout.bounds()
            for node_id, (x, y, _w, _h) in layout.rects.items():
                items[node_id].setPos(x - x0 + INNER_PAD, y - y0 + base_h + INNER_PAD)
            for node in self.resolved.walk():
                parent = items[node.id]
                for child in node.children:
                    a, b = parent.pos(), items[child.id].pos()
                    pw, ph = parent.size
                    cw = items[child.id].size[0]
                    self.inner_edges.append(
                        QLineF(a.x() + pw / 2, a.y() + ph, b.x() + cw / 2, b.y())
                    )
            width = max(width, w + 2 * INNER_PAD)
            height = base_h + h + 2 * INNER_PAD
        rect = QRectF(0, 0, round(width), round(height))
        if rect != self._rect:
            if self._in_scene:
                self.prepareGeometryChange()
            self._rect = rect
        if self._in_scene:
            self.update()

    def set_inner_statuses(self, statuses: Mapping[str, str | None]) -> None:
        """Run statuses of the expanded subtree's nodes, by prefixed id."""
        self.inner_statuses = dict(statuses)
        for node_id, item in self.inner.items():
            item.set_status(
                statuses.get(node_id), dimmed=bool(statuses) and node_id not in statuses
            )

    def inner_ids(self) -> set[str]:
        """Prefixed ids of the resolved subtree (shown or not)."""
        return {n.id for n in self.resolved.walk()} if self.resolved is not None else set()

    def paint(
        self, painter: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        super().paint(painter, option, widget)
        if self.reason:  # a broken reference: a red card that says why
            painter.setPen(Qt.PenStyle.NoPen)
            painter.setBrush(QBrush(BROKEN_TINT))
            body = QRectF(0, HEADER_H, self._rect.width(), self._rect.height() - HEADER_H)
            painter.drawRoundedRect(body, 6, 6)
            text_top = self._rect.height() - LINE_H - PAD / 2
            if self.inner:
                text_top = HEADER_H + PAD / 2 + LINE_H + 2 + LINE_H * len(self.lines)
            painter.setPen(QPen(theme.ERROR))
            painter.setFont(self.fonts()[2])
            text = self.metrics()[2].elidedText(
                self.reason, Qt.TextElideMode.ElideRight, self._rect.width() - 2 * PAD
            )
            painter.drawText(
                QRectF(PAD, text_top, self._rect.width() - 2 * PAD, LINE_H),
                Qt.AlignmentFlag.AlignVCenter,
                text,
            )
        if self.inner_edges:
            painter.setPen(QPen(theme.EDGE, 1.2, Qt.PenStyle.DotLine))
            painter.drawLines(self.inner_edges)


def make_item(node: NodeData, spec: NodeSpec | None) -> NodeItem:
    """The card for ``node``: a :class:`SubtreeItem` for SubTree nodes."""
    return SubtreeItem(node, spec) if node.type == SUBTREE else NodeItem(node, spec)
