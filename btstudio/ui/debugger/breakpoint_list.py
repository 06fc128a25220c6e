"""The Debugger tab's Breakpoints list: every F9 breakpoint of the open trees.

One row per breakpoint (tree, node, fish, condition, on/off); a double-click shows the
node on its canvas; Delete removes the selected one. Below the list, the lines the last
sync with the running session reported (a node that does not run, a fish that runs
another tree, a condition that does not compile).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from PySide6.QtCore import Qt
from PySide6.QtGui import QKeyEvent
from PySide6.QtWidgets import QLabel, QTreeWidget, QTreeWidgetItem, QVBoxLayout, QWidget

ROLE = Qt.ItemDataRole.UserRole + 1


class BreakpointList(QWidget):
    """The list (see the module docstring); follows ``window.breakpoints``."""

    def __init__(self, window: Any) -> None:
        super().__init__()
        self.studio = window
        self.tree = _Rows(self._delete)
        self.tree.setObjectName("debugger.breakpoints")
        self.tree.setHeaderLabels(["breakpoint", "fish", "condition"])
        self.tree.setRootIsDecorated(False)
        self.tree.itemDoubleClicked.connect(lambda item, _c: self._show(item))
        self.tree.itemActivated.connect(lambda item, _c: self._show(item))
        self.note = QLabel()
        self.note.setWordWrap(True)
        self.note.setStyleSheet("color: #f4b400;")
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        title = QLabel("Breakpoints (F9 on a card; right-click it for fish / condition)")
        title.setWordWrap(True)
        layout.addWidget(title)
        layout.addWidget(self.tree, 1)
        layout.addWidget(self.note)
        breakpoints = getattr(window, "breakpoints", None)
        if breakpoints is not None:
            breakpoints.changed.connect(self.refresh)
            breakpoints.problems.connect(lambda lines: self.note.setText("\n".join(lines)))
        signal = getattr(window, "current_tab_changed", None)
        if signal is not None:
            signal.connect(lambda _tab: self.refresh())
        self.refresh()

    def refresh(self) -> None:
        self.tree.clear()
        breakpoints = getattr(self.studio, "breakpoints", None)
        if breakpoints is None:
            return
        for tab in self.studio.all_tabs():
            for bp in breakpoints.of(tab.doc).values():
                label = f"{tab.doc.tree.name} › {bp.node_id}" + ("" if bp.enabled else " (off)")
                item = QTreeWidgetItem(
                    [label, "any" if bp.fish is None else f"#{bp.fish}", bp.condition]
                )
                item.setData(0, ROLE, (tab, bp.node_id))
                self.tree.addTopLevelItem(item)

    def rows(self) -> list[tuple[str, str, str]]:
        return [
            (it.text(0), it.text(1), it.text(2))
            for it in (self.tree.topLevelItem(i) for i in range(self.tree.topLevelItemCount()))
            if it is not None
        ]

    def _show(self, item: QTreeWidgetItem) -> None:
        tab, node_id = item.data(0, ROLE)
        self.studio.tabs.setCurrentWidget(tab)
        tab.select_node(node_id)

    def _delete(self) -> None:
        item = self.tree.currentItem()
        if item is not None:
            tab, node_id = item.data(0, ROLE)
            self.studio.breakpoints.remove(tab, node_id)


class _Rows(QTreeWidget):
    """The list widget; Delete / Backspace removes the current breakpoint."""

    def __init__(self, delete: Callable[[], None]) -> None:
        super().__init__()
        self._delete = delete

    def keyPressEvent(self, event: QKeyEvent) -> None:
        if event.key() in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace):
            self._delete()
            return
        super().keyPressEvent(event)
