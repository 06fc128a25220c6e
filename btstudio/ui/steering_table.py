"""The priority table of one steering profile as a Qt model (drag to reorder).

Rows are the profile's behaviours, highest priority first. The "now" column is live:
for the selected fish (when it uses this profile) the row's force this step, and rows
the combiner's budget cut off are greyed (:mod:`btstudio.ui.steering_live`). The model reads the
document's plain profile data and turns every edit (a cell, a row drag) into a new
profile pushed as one :class:`~btstudio.doc.commands.SetProfile` command.
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Callable
from typing import Any

from PySide6.QtCore import (
    QAbstractTableModel,
    QMimeData,
    QModelIndex,
    QObject,
    QPersistentModelIndex,
    Qt,
    Signal,
)
from PySide6.QtGui import QColor, QPainter
from PySide6.QtWidgets import QStyledItemDelegate, QStyleOptionViewItem

from btstudio.steering.catalogue import BEHAVIOURS
from btstudio.ui.steering_live import LiveRow

ROW_MIME = "application/x-btstudio-steering-row"
COLUMNS = ("#", "behaviour", "now", "weight", "accumulator", "probability", "parameters")
HEADERS = {"accumulator": "accum.", "probability": "prob.", "parameters": "params"}
HEADER_TIPS = {
    "#": "priority: 1 is evaluated first",
    "now": "the selected fish, this step: the behaviour's weighted force (N); greyed = "
    "the combiner's budget cut it off (not steering)",
    "weight": "scales the behaviour's force (>= 0)",
    "accumulator": "force low-pass per step, (0, 1]; 1 = raw force",
    "probability": "chance the behaviour is evaluated (dithering combiner), [0, 1]",
    "parameters": "the behaviour's own parameters (edit them below)",
}
FIELD_RULES: dict[str, tuple[float, float, bool]] = {
    # name: (minimum, maximum, minimum excluded)
    "weight": (0.0, 100.0, False),
    "accumulator": (0.0, 1.0, True),
    "probability": (0.0, 1.0, False),
}

Index = QModelIndex | QPersistentModelIndex


def entry_value(entry: dict[str, Any], key: str) -> float:
    """An entry's weight/accumulator/probability (the catalogue default when absent)."""
    if key in entry:
        return float(entry[key])
    spec = BEHAVIOURS.get(str(entry.get("type")))
    return float(getattr(spec, key, 1.0)) if spec is not None else 1.0


def check_field(key: str, text: Any) -> float:
    """Parse and range-check a table cell; raises ValueError with the reason."""
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"'{key}' must be a number, got {text!r}") from None
    low, high, open_low = FIELD_RULES[key]
    if not math.isfinite(value) or value > high or value < low or (open_low and value == low):
        bound = f"in ({low:g}, {high:g}]" if open_low else f"in [{low:g}, {high:g}]"
        raise ValueError(f"'{key}' must be {bound}, got {text}")
    return value


def newtons(force: float) -> str:
    """A force for the live column: mN for the small fish, N otherwise."""
    if force == 0:
        return "0"
    return f"{force * 1000:.3g} mN" if abs(force) < 0.1 else f"{force:.3g} N"


def param_summary(entry: dict[str, Any]) -> str:
    keys = [k for k in entry if k not in ("type", *FIELD_RULES)]
    return ", ".join(
        f"{k}={entry[k]:g}" if isinstance(entry[k], float) else f"{k}={entry[k]}" for k in keys
    )


class SteeringTableModel(QAbstractTableModel):
    """Rows of ``profile['behaviours']``; ``apply(new_profile)`` pushes the change."""

    refused = Signal(str)

    def __init__(self, apply: Callable[[dict[str, Any]], None]):
        super().__init__()
        self.apply = apply
        self.profile: dict[str, Any] = {}
        self.live: list[LiveRow] | None = None  # per row, when the fish uses this profile

    def set_live(self, rows: list[LiveRow] | None) -> None:
        """The selected fish's rows this step (same order as the table), or None."""
        if rows is not None and [r.behaviour for r in rows] != self.order():
            rows = None  # the fish runs another version of the profile (edit pending)
        if rows == self.live:
            return
        self.live = rows
        if self.rows:
            self.dataChanged.emit(
                self.index(0, 0), self.index(len(self.rows) - 1, len(COLUMNS) - 1)
            )

    def live_scale(self) -> float:
        return max((r.force for r in self.live or () if not r.cut), default=0.0)

    def set_profile(self, profile: dict[str, Any] | None) -> None:
        self.beginResetModel()
        self.profile = copy.deepcopy(profile) if isinstance(profile, dict) else {}
        self.live = None
        self.endResetModel()

    @property
    def rows(self) -> list[dict[str, Any]]:
        rows = self.profile.get("behaviours")
        return rows if isinstance(rows, list) else []

    def max_weight(self) -> float:
        return max((entry_value(r, "weight") for r in self.rows), default=0.0)

    def order(self) -> list[str]:
        return [str(r.get("type")) for r in self.rows]

    # ------------------------------------------------------------------ Qt model
    def rowCount(self, parent: Index = QModelIndex()) -> int:  # noqa: B008
        return 0 if parent.isValid() else len(self.rows)

    def columnCount(self, parent: Index = QModelIndex()) -> int:  # noqa: B008
        return len(COLUMNS)

    def headerData(
        self,
        section: int,
        orientation: Qt.Orientation,
        role: int = Qt.ItemDataRole.DisplayRole,
    ) -> Any:
        if orientation == Qt.Orientation.Horizontal and role == Qt.ItemDataRole.DisplayRole:
            return HEADERS.get(COLUMNS[section], COLUMNS[section])
        if orientation == Qt.Orientation.Horizontal and role == Qt.ItemDataRole.ToolTipRole:
            return HEADER_TIPS.get(COLUMNS[section])
        return None

    def data(self, index: Index, role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        if not index.isValid() or index.row() >= len(self.rows):
            return None
        entry = self.rows[index.row()]
        column = COLUMNS[index.column()]
        live = self.live[index.row()] if self.live is not None else None
        if column == "now":
            return self._live_data(live, role)
        if role == Qt.ItemDataRole.ForegroundRole and live is not None and live.cut:
            return QColor("#6b7280")
        if role in (Qt.ItemDataRole.DisplayRole, Qt.ItemDataRole.EditRole):
            if column == "#":
                return index.row() + 1
            if column == "behaviour":
                return str(entry.get("type"))
            if column in FIELD_RULES:
                value = entry_value(entry, column)
                return f"{value:g}" if role == Qt.ItemDataRole.DisplayRole else value
            return param_summary(entry)
        if role == Qt.ItemDataRole.ToolTipRole and column == "behaviour":
            spec = BEHAVIOURS.get(str(entry.get("type")))
            return spec.doc if spec is not None else "unknown steering behaviour"
        if role == Qt.ItemDataRole.TextAlignmentRole and column in ("#", *FIELD_RULES):
            return int(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        return None

    @staticmethod
    def _live_data(live: LiveRow | None, role: int) -> Any:
        if role == Qt.ItemDataRole.DisplayRole:
            return "" if live is None else ("cut" if live.cut else newtons(live.force))
        if role == Qt.ItemDataRole.EditRole:
            return None if live is None or live.cut else live.force
        if role == Qt.ItemDataRole.ForegroundRole and live is not None and live.cut:
            return QColor("#6b7280")
        if role == Qt.ItemDataRole.ToolTipRole and live is not None:
            return (
                "cut off: the combiner's budget was spent before this row"
                if live.cut
                else f"steering with {newtons(live.force)} this step"
            )
        if role == Qt.ItemDataRole.TextAlignmentRole:
            return int(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        return None

    def flags(self, index: Index) -> Qt.ItemFlag:
        base = Qt.ItemFlag.ItemIsDropEnabled
        if not index.isValid():
            return base
        flags = (
            Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable | Qt.ItemFlag.ItemIsDragEnabled
        )
        if COLUMNS[index.column()] in FIELD_RULES:
            flags |= Qt.ItemFlag.ItemIsEditable
        return flags

    def setData(
        self,
        index: Index,
        value: Any,
        role: int = Qt.ItemDataRole.EditRole,
    ) -> bool:
        column = COLUMNS[index.column()]
        if role != Qt.ItemDataRole.EditRole or column not in FIELD_RULES:
            return False
        try:
            number = check_field(column, value)
        except ValueError as exc:
            self.refused.emit(str(exc))
            return False
        profile = copy.deepcopy(self.profile)
        profile["behaviours"][index.row()][column] = number
        self.apply(profile)
        return True

    # ------------------------------------------------------------------ drag reorder
    def supportedDropActions(self) -> Qt.DropAction:
        return Qt.DropAction.MoveAction

    def supportedDragActions(self) -> Qt.DropAction:
        return Qt.DropAction.MoveAction

    def mimeTypes(self) -> list[str]:
        return [ROW_MIME]

    def mimeData(self, indexes: list[QModelIndex]) -> QMimeData:  # type: ignore[override]
        rows = sorted({i.row() for i in indexes if i.isValid()})
        mime = QMimeData()
        mime.setData(ROW_MIME, json.dumps(rows).encode("utf-8"))
        return mime

    def dropMimeData(
        self,
        data: QMimeData,
        action: Qt.DropAction,
        row: int,
        column: int,
        parent: Index,
    ) -> bool:
        if action != Qt.DropAction.MoveAction or not data.hasFormat(ROW_MIME):
            return False
        rows = json.loads(bytes(data.data(ROW_MIME).data()).decode("utf-8"))
        if not rows:
            return False
        if row < 0:
            row = parent.row() if parent.isValid() else len(self.rows)
        self.move_rows(rows, row)
        return False  # we reordered ourselves; the view must not remove the source rows

    def move_rows(self, rows: list[int], before: int) -> None:
        """Move the given rows so they sit before row ``before`` (one undo step)."""
        moving = [self.rows[r] for r in rows]
        staying = [e for k, e in enumerate(self.rows) if k not in rows]
        before -= sum(1 for r in rows if r < before)
        new_rows = staying[:before] + moving + staying[before:]
        if new_rows == self.rows:
            return
        profile = copy.deepcopy(self.profile)
        profile["behaviours"] = copy.deepcopy(new_rows)
        self.apply(profile)


class BarDelegate(QStyledItemDelegate):
    """Draws a cell's number as a bar behind its text (weights, accumulators at a glance)."""

    def __init__(self, colour: str, full_scale: Callable[[], float], parent: QObject | None = None):
        super().__init__(parent)
        self.colour = QColor(colour)
        self.full_scale = full_scale

    def paint(self, painter: QPainter, option: QStyleOptionViewItem, index: Index) -> None:
        value = index.data(Qt.ItemDataRole.EditRole)
        scale = self.full_scale()
        if isinstance(value, int | float) and scale > 0:
            rect = option.rect.adjusted(2, 4, -2, -4)
            width = int(rect.width() * max(0.0, min(1.0, float(value) / scale)))
            painter.save()
            painter.setPen(Qt.PenStyle.NoPen)
            fill = QColor(self.colour)
            fill.setAlpha(110)
            painter.setBrush(fill)
            painter.drawRoundedRect(rect.adjusted(0, 0, width - rect.width(), 0), 3, 3)
            painter.restore()
        super().paint(painter, option, index)
