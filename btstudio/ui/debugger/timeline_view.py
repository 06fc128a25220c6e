"""The timeline: the selected fish's last ticks as a grid, one row per node.

Columns are ticks (oldest left, newest right), rows the tree's nodes in preorder with
their indented names; a cell is coloured by the node's status in that tick (blank: not
visited); hovering a cell names node, tick and status. Clicking a column picks that
tick (``tickClicked(column)``); the dock then shows its statuses on the canvas. The
picked tick is framed.
"""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QEvent, QRectF, QSize, Qt, Signal
from PySide6.QtGui import QColor, QHelpEvent, QMouseEvent, QPainter, QPaintEvent
from PySide6.QtWidgets import QToolTip, QWidget

from btstudio.bt.status import Status
from btstudio.ui import theme

ROW_H = 16
LABEL_W = 150
HEADER_H = 16
BACKGROUND = QColor("#1e2126")
GRID = QColor("#2c3038")
TEXT = QColor("#c9d1d9")
PICK = QColor("#ffffff")
COLOURS = {int(s): theme.STATUS_COLOURS[s.name] for s in Status}


class TimelineView(QWidget):
    """Grid of per-node statuses over the kept ticks (see the module docstring)."""

    tickClicked = Signal(int)  # column, 0 = oldest kept tick

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.labels: tuple[str, ...] = ()
        self.ticks = np.zeros(0, np.int64)
        self.history = np.zeros((0, 0), np.int8)
        self.picked: int | None = None
        self.setMinimumHeight(HEADER_H + 4 * ROW_H)
        self.setMouseTracking(False)

    def sizeHint(self) -> QSize:
        return QSize(420, HEADER_H + ROW_H * max(len(self.labels), 4) + 2)

    def set_data(self, labels: tuple[str, ...], ticks: np.ndarray, history: np.ndarray) -> None:
        """Show ``history`` (ticks × nodes status codes) of the ticks ``ticks``."""
        if labels != self.labels:
            self.labels = labels
            self.setMinimumHeight(HEADER_H + ROW_H * max(len(labels), 4) + 2)
            self.updateGeometry()
        self.ticks, self.history = ticks, history
        if self.picked is not None and self.picked >= len(ticks):
            self.picked = None
        self.update()

    def cell_width(self) -> float:
        return max(2.0, (self.width() - LABEL_W - 2) / max(len(self.ticks), 1))

    def column_at(self, x: float) -> int | None:
        """The tick column under x (``None`` outside the grid)."""
        if x < LABEL_W or not len(self.ticks):
            return None
        col = int((x - LABEL_W) // self.cell_width())
        return col if 0 <= col < len(self.ticks) else None

    def column_x(self, column: int) -> float:
        """Centre of a column (for tests and tooltips)."""
        return LABEL_W + (column + 0.5) * self.cell_width()

    def describe_at(self, x: float, y: float) -> str | None:
        """Tooltip text of the cell at (x, y): node, tick and status."""
        col = self.column_at(x)
        row = int((y - HEADER_H) // ROW_H)
        if col is None or not 0 <= row < len(self.labels) or row >= self.history.shape[1]:
            return None
        code = int(self.history[col, row])
        status = Status(code).name if code else "not visited"
        return f"{self.labels[row].strip()} · tick {int(self.ticks[col])}: {status}"

    def event(self, event: QEvent) -> bool:
        if event.type() == QEvent.Type.ToolTip and isinstance(event, QHelpEvent):
            text = self.describe_at(event.pos().x(), event.pos().y())
            if text:
                QToolTip.showText(event.globalPos(), text, self)
            else:
                QToolTip.hideText()
            return True
        return super().event(event)

    def mousePressEvent(self, event: QMouseEvent) -> None:
        col = self.column_at(event.position().x())
        if col is not None and event.button() == Qt.MouseButton.LeftButton:
            self.picked = col
            self.update()
            self.tickClicked.emit(col)

    def paintEvent(self, event: QPaintEvent) -> None:
        p = QPainter(self)
        p.fillRect(self.rect(), BACKGROUND)
        p.setPen(TEXT)
        font = p.font()
        font.setPointSizeF(8.0)
        p.setFont(font)
        if not self.labels:
            p.drawText(
                self.rect(),
                Qt.AlignmentFlag.AlignCenter,
                "select a fish in the aquarium to see its timeline",
            )
            return
        cw = self.cell_width()
        n = len(self.ticks)
        if n:
            p.drawText(
                QRectF(LABEL_W, 0, 80, HEADER_H),
                Qt.AlignmentFlag.AlignLeft,
                f"tick {int(self.ticks[0])}",
            )
            p.drawText(
                QRectF(self.width() - 82, 0, 80, HEADER_H),
                Qt.AlignmentFlag.AlignRight,
                f"tick {int(self.ticks[-1])}",
            )
        for row, label in enumerate(self.labels):
            y = HEADER_H + row * ROW_H
            p.setPen(TEXT)
            p.drawText(
                QRectF(4, y, LABEL_W - 8, ROW_H),
                Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignLeft,
                label,
            )
            p.fillRect(QRectF(LABEL_W, y + ROW_H - 1, self.width() - LABEL_W, 1), GRID)
            if not n or row >= self.history.shape[1]:
                continue
            column = self.history[:, row]
            for code, colour in COLOURS.items():
                for col in np.flatnonzero(column == code).tolist():
                    p.fillRect(
                        QRectF(LABEL_W + col * cw, y + 2, max(cw - 1, 1.5), ROW_H - 4), colour
                    )
        if self.picked is not None:
            p.setPen(PICK)
            p.drawRect(
                QRectF(
                    LABEL_W + self.picked * cw,
                    HEADER_H,
                    max(cw - 1, 1.5),
                    ROW_H * len(self.labels) - 1,
                )
            )
        p.end()
