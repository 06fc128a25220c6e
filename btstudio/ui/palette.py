"""The node palette: every registered type by category, searchable, draggable.

Built from the registry (``Registry.categories()``), never from a hand-kept list; each
entry's tooltip is the type's doc, description and parameters.
"""

from __future__ import annotations

from PySide6.QtCore import QMimeData, Qt, Signal
from PySide6.QtGui import QColor, QIcon, QPainter, QPixmap
from PySide6.QtWidgets import (
    QAbstractItemView,
    QLineEdit,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from btstudio.registry import NodeKind, NodeSpec, Registry
from btstudio.ui import theme
from btstudio.ui.canvas.view import NODE_TYPE_MIME

TYPE_ROLE = Qt.ItemDataRole.UserRole + 1


def palette_mime(type_name: str) -> QMimeData:
    """The drag payload of a palette entry (also what tests drop on the canvas)."""
    mime = QMimeData()
    mime.setData(NODE_TYPE_MIME, type_name.encode("utf-8"))
    mime.setText(type_name)
    return mime


def kind_icon(kind: NodeKind | None) -> QIcon:
    pix = QPixmap(14, 14)
    pix.fill(QColor(0, 0, 0, 0))
    painter = QPainter(pix)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    painter.setPen(Qt.PenStyle.NoPen)
    painter.setBrush(theme.kind_colour(kind))
    painter.drawRoundedRect(1, 1, 12, 12, 3, 3)
    painter.end()
    return QIcon(pix)


def spec_tooltip(spec: NodeSpec) -> str:
    params = "".join(
        f"<br>&nbsp;&nbsp;<b>{p.name}</b> <i>{p.type.value}</i>"
        + (f" [{p.describe_range()}]" if p.describe_range() else "")
        + (f" = {p.default!r}" if not p.required and p.default is not None else "")
        + (" (required)" if p.required else "")
        + f" — {p.doc}"
        for p in spec.params
    )
    body = f"<br><br>{spec.description}" if spec.description else ""
    arity = spec.children.describe()
    return f"<b>{spec.type_name}</b> <i>({spec.kind.value}, {arity})</i><br>{spec.doc}{body}" + (
        f"<br><br>Parameters:{params}" if params else ""
    )


class _PaletteTree(QTreeWidget):
    def mimeData(self, items: list[QTreeWidgetItem]) -> QMimeData:  # type: ignore[override]
        names = [i.data(0, TYPE_ROLE) for i in items if i.data(0, TYPE_ROLE)]
        return palette_mime(names[0]) if names else QMimeData()

    def mimeTypes(self) -> list[str]:
        return [NODE_TYPE_MIME]


class Palette(QWidget):
    """Search field over a category tree; double-click (or Enter) asks to add the type."""

    add_requested = Signal(str)

    def __init__(self, registry: Registry, parent: QWidget | None = None):
        super().__init__(parent)
        self.registry = registry
        self.search = QLineEdit()
        self.search.setPlaceholderText("Search nodes…")
        self.search.setClearButtonEnabled(True)
        self.tree = _PaletteTree()
        self.tree.setHeaderHidden(True)
        self.tree.setDragEnabled(True)
        self.tree.setDragDropMode(QAbstractItemView.DragDropMode.DragOnly)
        self.tree.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.tree.setIndentation(14)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.search)
        layout.addWidget(self.tree)
        self.items: dict[str, QTreeWidgetItem] = {}
        self._build()
        self.search.textChanged.connect(self.filter)
        self.tree.itemActivated.connect(self._activated)

    def _build(self) -> None:
        self.tree.clear()
        self.items.clear()
        for category, specs in self.registry.categories().items():
            group = QTreeWidgetItem([category])
            group.setFlags(Qt.ItemFlag.ItemIsEnabled)
            font = group.font(0)
            font.setBold(True)
            group.setFont(0, font)
            self.tree.addTopLevelItem(group)
            for spec in specs:
                item = QTreeWidgetItem([spec.type_name])
                item.setData(0, TYPE_ROLE, spec.type_name)
                item.setIcon(0, kind_icon(spec.kind))
                item.setToolTip(0, spec_tooltip(spec))
                item.setFlags(
                    Qt.ItemFlag.ItemIsEnabled
                    | Qt.ItemFlag.ItemIsSelectable
                    | Qt.ItemFlag.ItemIsDragEnabled
                )
                group.addChild(item)
                self.items[spec.type_name] = item
            group.setExpanded(True)

    def filter(self, text: str) -> None:
        """Show types whose name, category or doc contains ``text``."""
        needle = text.strip().lower()
        for i in range(self.tree.topLevelItemCount()):
            group = self.tree.topLevelItem(i)
            assert group is not None
            shown = 0
            for k in range(group.childCount()):
                item = group.child(k)
                assert item is not None
                spec = self.registry.get(item.data(0, TYPE_ROLE))
                hay = f"{spec.type_name} {spec.category} {spec.doc}".lower()
                hit = not needle or needle in hay
                item.setHidden(not hit)
                shown += hit
            group.setHidden(shown == 0)

    def visible_types(self) -> list[str]:
        return [
            name
            for name, item in self.items.items()
            if not item.isHidden() and not (item.parent() or item).isHidden()
        ]

    def _activated(self, item: QTreeWidgetItem, _column: int) -> None:
        type_name = item.data(0, TYPE_ROLE)
        if type_name:
            self.add_requested.emit(type_name)
