"""The validation panel: live problems of the open document; a click selects the node.

Standing notices of the studio (reload refused, save failed, tree running nowhere —
:mod:`btstudio.ui.notifications`) are listed above the tree's own problems until resolved.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import QTreeWidget, QTreeWidgetItem, QWidget

from btstudio.ui.notifications import Notice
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
        self.notices: list[Notice] = []
        self.itemClicked.connect(self._clicked)
        self.itemActivated.connect(self._clicked)

    def set_notices(self, notices: list[Notice]) -> None:
        """The studio's standing notices (listed first, until resolved)."""
        self.notices = list(notices)
        self.set_problems(self.problems)

    def set_problems(self, problems: list[Problem]) -> None:
        self.problems = list(problems)
        self.clear()
        total = len(problems) + len(self.notices)
        self.setHeaderLabels(
            [
                "node",
                "field",
                f"problem ({total})" if total else "problem — none, the tree is valid",
            ]
        )
        for n in self.notices:
            item = QTreeWidgetItem(["(studio)", n.key, n.text])
            item.setToolTip(2, n.text)
            item.setForeground(
                0, Qt.GlobalColor.yellow if n.level != "error" else Qt.GlobalColor.red
            )
            self.addTopLevelItem(item)
        for p in problems:
            item = QTreeWidgetItem([p.node_id or "(tree)", p.field or "", p.message])
            item.setData(0, NODE_ROLE, p.node_id)
            item.setToolTip(2, str(p))
            colour = Qt.GlobalColor.yellow if p.is_warning else Qt.GlobalColor.red
            item.setForeground(0, colour)
            if p.is_warning:
                item.setText(2, f"warning: {p.message}")
            self.addTopLevelItem(item)

    def messages(self) -> list[str]:
        return [n.text for n in self.notices] + [p.message for p in self.problems]

    def count(self) -> int:
        """Rows listed: notices plus the tree's problems."""
        return len(self.notices) + len(self.problems)

    def _clicked(self, item: QTreeWidgetItem, _column: int = 0) -> None:
        node_id = item.data(0, NODE_ROLE)
        if node_id:
            self.node_clicked.emit(str(node_id))
