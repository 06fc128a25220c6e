"""Quick add: a search popup over every node type (Ctrl+Space), like Unreal's node search.

Type part of a name, category or doc; Enter adds the highlighted type under the
selected node (or after a selected leaf). Read from the registry, like the palette.
"""

from __future__ import annotations

from PySide6.QtCore import QEvent, QObject, QPoint, Qt, Signal
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import QFrame, QLineEdit, QListWidget, QListWidgetItem, QVBoxLayout, QWidget

from btstudio.registry import Registry
from btstudio.ui.palette import TYPE_ROLE, kind_icon


class QuickAdd(QFrame):
    """The popup; ``chosen`` carries the type name picked."""

    chosen = Signal(str)

    def __init__(self, registry: Registry, parent: QWidget | None = None):
        super().__init__(parent, Qt.WindowType.Popup)
        self.registry = registry
        self.setFrameShape(QFrame.Shape.StyledPanel)
        self.search = QLineEdit()
        self.search.setPlaceholderText("Add node…")
        self.list = QListWidget()
        self.list.setMinimumWidth(320)
        self.list.setMinimumHeight(260)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.search)
        layout.addWidget(self.list)
        for spec in registry:
            item = QListWidgetItem(kind_icon(spec.kind), f"{spec.type_name}   ·  {spec.category}")
            item.setData(TYPE_ROLE, spec.type_name)
            item.setToolTip(spec.doc)
            self.list.addItem(item)
        self.search.textChanged.connect(self.filter)
        self.search.installEventFilter(self)
        self.list.itemActivated.connect(self._pick)
        self.filter("")

    def popup(self, at: QPoint) -> None:
        self.search.clear()
        self.move(at)
        self.show()
        self.search.setFocus()

    def filter(self, text: str) -> None:
        needle = text.strip().lower()
        first = None
        for i in range(self.list.count()):
            item = self.list.item(i)
            spec = self.registry.get(item.data(TYPE_ROLE))
            hit = not needle or needle in f"{spec.type_name} {spec.category} {spec.doc}".lower()
            item.setHidden(not hit)
            if hit and first is None:
                first = item
        if first is not None:
            self.list.setCurrentItem(first)
        else:
            self.list.setCurrentRow(-1)

    def visible_types(self) -> list[str]:
        return [
            self.list.item(i).data(TYPE_ROLE)
            for i in range(self.list.count())
            if not self.list.item(i).isHidden()
        ]

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:
        if watched is self.search and event.type() == QEvent.Type.KeyPress:
            assert isinstance(event, QKeyEvent)
            key = event.key()
            if key in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
                self._pick(self.list.currentItem())
                return True
            if key in (Qt.Key.Key_Down, Qt.Key.Key_Up):
                self._step(1 if key == Qt.Key.Key_Down else -1)
                return True
            if key == Qt.Key.Key_Escape:
                self.hide()
                return True
        return super().eventFilter(watched, event)

    def _step(self, delta: int) -> None:
        rows = [i for i in range(self.list.count()) if not self.list.item(i).isHidden()]
        if not rows:
            return
        current = self.list.currentRow()
        k = rows.index(current) + delta if current in rows else 0
        self.list.setCurrentRow(rows[max(0, min(len(rows) - 1, k))])

    def _pick(self, item: QListWidgetItem | None) -> None:
        if item is None or item.isHidden():
            return
        self.hide()
        self.chosen.emit(str(item.data(TYPE_ROLE)))
