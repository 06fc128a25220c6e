"""The history panel: every undo step of the front document; click one to go back to it."""

from __future__ import annotations

from PySide6.QtGui import QColor
from PySide6.QtWidgets import QListWidget, QListWidgetItem, QWidget

from btstudio.doc.command_stack import CommandStack

START = "(opened)"


class HistoryPanel(QListWidget):
    """Row 0 is the state the document was opened in; row k is after step k."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self.stack: CommandStack | None = None
        self._watched: set[int] = set()  # stacks we already listen to (once each)
        self.itemClicked.connect(self._clicked)
        self.itemActivated.connect(self._clicked)

    def bind(self, stack: CommandStack | None) -> None:
        self.stack = stack
        if stack is not None and id(stack) not in self._watched:
            self._watched.add(id(stack))
            stack.on_change(lambda: self._changed(stack))
        self.refresh()

    def _changed(self, stack: CommandStack) -> None:
        if stack is self.stack:
            self.refresh()

    def refresh(self) -> None:
        self.blockSignals(True)
        self.clear()
        if self.stack is not None:
            done = self.stack.position
            for k, text in enumerate([START, *self.stack.history()]):
                item = QListWidgetItem(text)
                if k > done:
                    item.setForeground(QColor("#6b7280"))
                self.addItem(item)
            self.setCurrentRow(done)
        self.blockSignals(False)

    def _clicked(self, item: QListWidgetItem) -> None:
        if self.stack is not None:
            self.stack.goto(self.row(item))
            self.setCurrentRow(self.stack.position)

    def texts(self) -> list[str]:
        return [self.item(i).text() for i in range(self.count())]
