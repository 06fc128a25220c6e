"""The Log tab: the trees' ``Log`` records as they come, filtered, with click-through.

Rows come from the time machine's :class:`~btstudio.engine.session_log.SessionLog`
(bounded; the count of dropped records is shown). Filters: fish (a number, or empty for
any), node (part of its id), minimum level and text (in the message or node id).
Clicking a row shows that tick on the scrubber, selects that fish and selects the node
on the canvas.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QComboBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from btstudio.engine.session_log import LEVELS, LogEntry, LogRing
from btstudio.ui.timetravel.controller import TimeTravel, TravelState

COLUMNS = ("tick", "time", "fish", "tree", "node", "status", "level", "message")
MAX_ROWS = 2000  # the newest rows shown (the filters search the whole ring)


class LogPanel(QWidget):
    """The bottom-strip "Log" tab (see the module docstring)."""

    def __init__(self, window: Any, travel: TimeTravel) -> None:
        super().__init__()
        self.setObjectName("timetravel.log")
        self.studio = window
        self.travel = travel
        self.log = LogRing()  # the GUI's copy of the rows (filled from the states)
        self.fish_filter = QLineEdit()
        self.fish_filter.setPlaceholderText("fish #")
        self.fish_filter.setMaximumWidth(70)
        self.node_filter = QLineEdit()
        self.node_filter.setPlaceholderText("node id")
        self.level_filter = QComboBox()
        self.level_filter.addItems(["any level", *LEVELS])
        self.text_filter = QLineEdit()
        self.text_filter.setPlaceholderText("text")
        self.count = QLabel("no records")
        self.count.setObjectName("timetravel.log.count")
        for edit in (self.fish_filter, self.node_filter, self.text_filter):
            edit.textChanged.connect(lambda _t: self.refilter())
        self.level_filter.currentIndexChanged.connect(lambda _i: self.refilter())
        self.table = QTableWidget(0, len(COLUMNS))
        self.table.setObjectName("timetravel.log.table")
        self.table.setHorizontalHeaderLabels(list(COLUMNS))
        self.table.verticalHeader().setVisible(False)
        self.table.setEditTriggers(QTableWidget.EditTrigger.NoEditTriggers)
        self.table.setSelectionBehavior(QTableWidget.SelectionBehavior.SelectRows)
        self.table.horizontalHeader().setStretchLastSection(True)
        self.table.cellClicked.connect(self.open_row)
        row = QHBoxLayout()
        row.addWidget(QLabel("Filter:"))
        for w in (self.fish_filter, self.node_filter, self.level_filter, self.text_filter):
            row.addWidget(w)
        row.addWidget(self.count, 1)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 4, 6, 4)
        layout.addLayout(row)
        layout.addWidget(self.table, 1)
        self.shown: list[LogEntry] = []
        travel.changed.connect(self.show_state)

    def show_state(self, state: TravelState) -> None:
        if state.log is None and state.log_dropped == self.log.dropped:
            return
        if state.log is not None:
            self.log.entries.clear()
            self.log.entries.extend(state.log)
        self.log.dropped = state.log_dropped
        self.refilter()

    def filters(self) -> tuple[int | None, str, str, str]:
        text = self.fish_filter.text().strip().lstrip("#")
        fish = int(text) if text.isdigit() else None
        level = self.level_filter.currentText()
        return (
            fish,
            self.node_filter.text().strip(),
            level if level in LEVELS else "",
            (self.text_filter.text().strip()),
        )

    def refilter(self) -> None:
        fish, node, level, text = self.filters()
        rows = self.log.matching(fish, node, level, text)
        self.shown = rows[-MAX_ROWS:]
        self.table.setRowCount(len(self.shown))
        for r, e in enumerate(self.shown):
            values = (e.tick, f"{e.time:.2f}", e.fish, e.tree, e.node, e.status, e.level, e.message)
            for c, value in enumerate(values):
                item = QTableWidgetItem(str(value))
                if c in (0, 2):
                    item.setTextAlignment(
                        Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter
                    )
                self.table.setItem(r, c, item)
        if self.shown:
            self.table.scrollToBottom()
        total = len(self.log.entries)
        dropped = f" · {self.log.dropped} dropped" if self.log.dropped else ""
        self.count.setText(f"{len(rows)} of {total} records{dropped}")

    def open_row(self, row: int, _column: int = 0) -> None:
        """A row was clicked: its tick, fish and node."""
        if not 0 <= row < len(self.shown):
            return
        entry = self.shown[row]
        self.travel.seek(entry.tick)
        select = getattr(self.studio, "select_fish", None)
        if callable(select) and entry.fish >= 0:
            select(entry.fish)
            panel = getattr(self.studio, "aquarium_panel", None)
            view = getattr(panel, "view", None)
            if view is not None and hasattr(view, "select"):
                view.select(entry.fish)
        on_tab = getattr(self.studio, "on_tab", None)
        if callable(on_tab):
            on_tab("select_node", entry.node)
