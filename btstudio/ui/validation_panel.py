"""The validation panel: live problems of the open document; a click selects the node."""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QTreeWidget, QTreeWidgetItem, QWidget

from btstudio.yamlio import Problem

NODE_ROLE = Qt.ItemDataRole.UserRole + 1


class ValidationPanel(QTreeWidget):
    """One row per problem (node, where, message), from the same validator as the CLI."""

    node_clicked = Signal(str)

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self.setColumnCount(3)
        self.setHeaderLabels(["node", "field", "problem"])
        self.setRootIsDecorated(False)
        self.setAlternatingRowColors(True)
        self.setColumnWidth(0, 140)
        self.setColumnWidth(1, 130)
        self.problems: list[Problem] = []
        self.itemClicked.connect(self._clicked)
        self.itemActivated.connect(self._clicked)

    def set_problems(self, problems: list[Problem]) -> None:
        self.problems = list(problems)
        self.clear()
        self.setHeaderLabels(
            [
                "node",
                "field",
                f"problem ({len(problems)})" if problems else "problem — none, the tree is valid",
            ]
        )
        for p in problems:
            item = QTreeWidgetItem([p.node_id or "(tree)", p.field or "", p.message])
            item.setData(0, NODE_ROLE, p.node_id)
            item.setToolTip(2, str(p))
            item.setForeground(0, Qt.GlobalColor.red)
            self.addTopLevelItem(item)

    def messages(self) -> list[str]:
        return [p.message for p in self.problems]

    def _clicked(self, item: QTreeWidgetItem, _column: int = 0) -> None:
        node_id = item.data(0, NODE_ROLE)
        if node_id:
            self.node_clicked.emit(str(node_id))
