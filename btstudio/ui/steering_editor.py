"""The steering-table editor: a profile's combiner, max force and priority table.

Reorder behaviours by dragging rows (or the arrow buttons), edit weight, accumulator
and probability in the table, the selected behaviour's own parameters below it, add and
remove behaviours, and see which action nodes use the profile. Every change is one
undoable command on the document (``SetProfile``).
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from typing import Any

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QAbstractItemView,
    QCheckBox,
    QComboBox,
    QFormLayout,
    QHBoxLayout,
    QHeaderView,
    QInputDialog,
    QLabel,
    QLineEdit,
    QListWidget,
    QPushButton,
    QTableView,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from btstudio.doc import edits
from btstudio.doc import events as ev
from btstudio.doc.commands import Command, SetProfile
from btstudio.doc.document import EditError, TreeDocument
from btstudio.steering.catalogue import BEHAVIOURS
from btstudio.steering.profile import COMBINERS
from btstudio.ui.param_editors import ParamEditor, make_editor
from btstudio.ui.steering_live import SteeringLive
from btstudio.ui.steering_table import COLUMNS, BarDelegate, SteeringTableModel

MIN_ROWS = 8  # the priority table always shows this many rows


def _button(text: str, tip: str) -> QToolButton:
    button = QToolButton()
    button.setText(text)
    button.setToolTip(tip)
    return button


class SteeringEditor(QWidget):
    """Edits the steering profiles of the bound document."""

    select_node = Signal(str)
    message = Signal(str)

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self.doc: TreeDocument | None = None
        self.push: Callable[[Command], object] | None = None
        self.param_editors: dict[str, ParamEditor] = {}
        self.profile_combo = QComboBox()
        self.add_profile_btn = _button("+", "new profile")
        self.rename_profile_btn = _button("\u270e", "rename profile (references follow)")
        self.remove_profile_btn = _button("\u2212", "delete profile")
        top = QHBoxLayout()
        top.addWidget(QLabel("Profile"))
        top.addWidget(self.profile_combo, 1)
        for b in (self.add_profile_btn, self.rename_profile_btn, self.remove_profile_btn):
            top.addWidget(b)
        self.live_label = QLabel("select a fish in the aquarium: its live forces show here")
        self.live_label.setObjectName("steering.live")
        self.live_label.setWordWrap(True)
        self.live_label.setStyleSheet("color: #9ab;")
        self.follow_fish = QCheckBox("Show the selected fish's profile")
        self.follow_fish.setChecked(True)
        self.follow_fish.setToolTip("switch the table to the profile the selected fish is using")
        self.live: SteeringLive | None = None
        self.combiner = QComboBox()
        self.combiner.addItems(list(COMBINERS))
        self.max_force = QLineEdit()
        self.max_force.setPlaceholderText("1")
        self.max_force.setToolTip("multiplier on each fish's max force (> 0)")
        settings = QFormLayout()
        settings.addRow("combiner", self.combiner)
        settings.addRow("max force ×", self.max_force)
        self.model = SteeringTableModel(self._apply)
        self.table = QTableView()
        self.table.setModel(self.model)
        self.table.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.table.setDragDropMode(QAbstractItemView.DragDropMode.InternalMove)
        self.table.setDragEnabled(True)
        self.table.setAcceptDrops(True)
        self.table.setDropIndicatorShown(True)
        self.table.setDefaultDropAction(Qt.DropAction.MoveAction)
        self.table.verticalHeader().hide()
        self.table.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        self.table.horizontalHeader().setStretchLastSection(True)
        self.table.setAlternatingRowColors(True)
        self._bars = [  # kept referenced: a view does not own its delegates
            BarDelegate("#e0a030", self.model.live_scale, self.table),
            BarDelegate("#36a86f", self.model.max_weight, self.table),
            BarDelegate("#3f7fd9", lambda: 1.0, self.table),
            BarDelegate("#9c6ade", lambda: 1.0, self.table),
        ]
        bar_columns = ("now", "weight", "accumulator", "probability")
        for column, bar in zip(bar_columns, self._bars, strict=True):
            self.table.setItemDelegateForColumn(COLUMNS.index(column), bar)
        self.add_combo = QComboBox()
        self.add_btn = QPushButton("Add")
        self.remove_btn = _button("\u2212", "remove the selected behaviour")
        self.up_btn = _button("\u25b2", "higher priority")
        self.down_btn = _button("\u25bc", "lower priority")
        rows = QHBoxLayout()
        rows.addWidget(self.add_combo, 1)
        rows.addWidget(self.add_btn)
        rows.addWidget(self.remove_btn)
        rows.addWidget(self.up_btn)
        rows.addWidget(self.down_btn)
        self.params_box = QFormLayout()
        self.params_title = QLabel()
        self.used_by = QListWidget()
        self.used_by.setMaximumHeight(64)
        self.table.setMinimumHeight(
            self.table.verticalHeader().defaultSectionSize() * MIN_ROWS
            + self.table.horizontalHeader().sizeHint().height()
            + 4
        )
        self.error = QLabel()
        self.error.setStyleSheet("color: #ef5350;")
        self.error.setWordWrap(True)
        self.error.hide()
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 6, 6, 6)
        layout.addLayout(top)
        layout.addLayout(settings)
        layout.addWidget(self.live_label)
        layout.addWidget(self.follow_fish)
        layout.addWidget(self.table, 1)
        layout.addLayout(rows)
        layout.addWidget(self.error)
        layout.addWidget(self.params_title)
        layout.addLayout(self.params_box)
        layout.addWidget(QLabel("Used by"))
        layout.addWidget(self.used_by)
        self.profile_combo.currentTextChanged.connect(lambda _t: self.refresh())
        self.combiner.activated.connect(
            lambda _i: self._set_key("combiner", self.combiner.currentText())
        )
        self.max_force.editingFinished.connect(self._set_max_force)
        self.add_btn.clicked.connect(lambda: self.add_behaviour(self.add_combo.currentText()))
        self.remove_btn.clicked.connect(self.remove_selected)
        self.up_btn.clicked.connect(lambda: self.move_selected(-1))
        self.down_btn.clicked.connect(lambda: self.move_selected(1))
        self.add_profile_btn.clicked.connect(self._ask_new_profile)
        self.rename_profile_btn.clicked.connect(self._ask_rename_profile)
        self.remove_profile_btn.clicked.connect(self.remove_profile)
        self.table.selectionModel().currentRowChanged.connect(lambda *_: self._show_params())
        self.model.refused.connect(self._refused)
        self.used_by.itemActivated.connect(lambda item: self.select_node.emit(item.text()))
        self.used_by.itemClicked.connect(lambda item: self.select_node.emit(item.text()))
        self.bind(None, None)

    # ------------------------------------------------------------------ live
    def set_live(self, live: SteeringLive | None) -> None:
        """The selected fish's steering this step (the table's "now" column)."""
        self.live = live
        if live is None:
            self.live_label.setText("select a fish in the aquarium: its live forces show here")
            self.model.set_live(None)
            return
        names = self.doc.profile_names() if self.doc is not None else []
        if self.follow_fish.isChecked() and live.profile in names and live.profile != self.current:
            self.show_profile(live.profile)
        active = [r for r in live.rows if not r.cut and r.force > 0]
        steering = max(active, key=lambda r: r.force).behaviour if active else None
        if live.profile == self.current:
            self.live_label.setText(
                f"fish #{live.fish} · tick {live.tick} · steered by <b>{steering or 'nothing'}</b>"
            )
            self.model.set_live(list(live.rows))
        else:
            self.live_label.setText(
                f"fish #{live.fish} uses profile <b>{live.profile}</b>, not this one"
            )
            self.model.set_live(None)

    # ------------------------------------------------------------------ binding
    def bind(self, doc: TreeDocument | None, push: Callable[[Command], object] | None) -> None:
        if self.doc is not None:
            self.doc.events.disconnect(self._on_event)
        self.doc, self.push = doc, push
        if doc is not None:
            doc.events.connect(self._on_event)
        self._fill_profiles()

    def _on_event(self, event: ev.DocEvent) -> None:
        if isinstance(event, ev.SteeringChanged):
            self._fill_profiles(keep=event.profile if event.present else None)
        elif isinstance(event, ev.ParamChanged | ev.NodeAdded | ev.NodeRemoved | ev.NodeRenamed):
            self._fill_used_by()

    @property
    def current(self) -> str | None:
        text = self.profile_combo.currentText()
        return text if self.doc is not None and text in self.doc.tree.steering else None

    def profile(self) -> dict[str, Any]:
        assert self.doc is not None and self.current is not None
        data = self.doc.tree.steering[self.current]
        return copy.deepcopy(data) if isinstance(data, dict) else {}

    def show_profile(self, name: str) -> None:
        self.profile_combo.setCurrentText(name)

    def _fill_profiles(self, keep: str | None = None) -> None:
        wanted = keep or self.profile_combo.currentText()
        self.profile_combo.blockSignals(True)
        self.profile_combo.clear()
        names = self.doc.profile_names() if self.doc is not None else []
        self.profile_combo.addItems(names)
        if wanted in names:
            self.profile_combo.setCurrentText(wanted)
        self.profile_combo.blockSignals(False)
        self.refresh()

    def refresh(self) -> None:
        """Show the current profile (or an empty, disabled editor)."""
        has = self.current is not None
        for w in (
            self.combiner,
            self.max_force,
            self.table,
            self.add_combo,
            self.add_btn,
            self.remove_btn,
            self.up_btn,
            self.down_btn,
            self.rename_profile_btn,
            self.remove_profile_btn,
        ):
            w.setEnabled(has)
        self.add_profile_btn.setEnabled(self.doc is not None)
        row = self.table.currentIndex().row()
        self.model.set_profile(self.profile() if has else None)
        if self.live is not None and self.live.profile == self.current:
            self.model.set_live(list(self.live.rows))
        if has:
            profile = self.profile()
            self.combiner.setCurrentText(str(profile.get("combiner", "running_sum")))
            mf = profile.get("max_force")
            self.max_force.setText("" if mf is None else f"{float(mf):g}")
            present = set(self.model.order())
            self.add_combo.clear()
            self.add_combo.addItems([n for n in BEHAVIOURS if n not in present])
            if 0 <= row < self.model.rowCount():
                self.table.selectRow(row)
        self._fill_used_by()
        self._show_params()

    def _fill_used_by(self) -> None:
        self.used_by.clear()
        if self.doc is not None and self.current is not None:
            self.used_by.addItems(self.doc.profile_users(self.current))

    # ------------------------------------------------------------------ edits
    def _apply(self, profile: dict[str, Any], merge_key: str | None = None) -> None:
        if self.push is None or self.current is None:
            return
        self.error.hide()
        self.push(SetProfile(self.current, profile, merge_key))

    def _refused(self, message: str) -> None:
        self.error.setText(message)
        self.error.show()
        self.message.emit(message)

    def _set_key(self, key: str, value: Any) -> None:
        if self.current is None:
            return
        profile = self.profile()
        if profile.get(key) != value:
            profile[key] = value
            self._apply(profile)

    def _set_max_force(self) -> None:
        if self.current is None:
            return
        text = self.max_force.text().strip()
        profile = self.profile()
        if not text:
            if "max_force" in profile:
                del profile["max_force"]
                self._apply(profile)
            return
        try:
            value = float(text)
            if not value > 0 or value != value or value == float("inf"):
                raise ValueError
        except ValueError:
            self._refused(f"'max_force' must be a number > 0, got {text!r}")
            return
        self._set_key("max_force", value)

    def selected_row(self) -> int:
        return self.table.currentIndex().row() if self.table.currentIndex().isValid() else -1

    def add_behaviour(self, type_name: str) -> None:
        spec = BEHAVIOURS.get(type_name)
        if spec is None or self.current is None:
            return
        profile = self.profile()
        rows = profile.setdefault("behaviours", [])
        if any(r.get("type") == type_name for r in rows):
            self._refused(f"'{type_name}' is already in this profile")
            return
        entry = {"type": type_name, "weight": spec.weight, "accumulator": spec.accumulator}
        ranks = [BEHAVIOURS[r["type"]].rank if r.get("type") in BEHAVIOURS else 99 for r in rows]
        index = sum(1 for r in ranks if r <= spec.rank)  # its natural priority place
        rows.insert(index, entry)
        self._apply(profile)
        self.table.selectRow(index)

    def remove_selected(self) -> None:
        row = self.selected_row()
        if row < 0 or self.current is None:
            return
        profile = self.profile()
        del profile["behaviours"][row]
        self._apply(profile)

    def move_selected(self, delta: int) -> None:
        row = self.selected_row()
        if row < 0:
            return
        target = max(0, min(self.model.rowCount() - 1, row + delta))
        if target != row:
            self.model.move_rows([row], target + (1 if delta > 0 else 0))
            self.table.selectRow(target)

    def _show_params(self) -> None:
        while self.params_box.rowCount():
            taken = self.params_box.takeRow(0)  # delete later: an editor may be mid-commit
            for part in (taken.labelItem, taken.fieldItem):
                widget = part.widget() if part is not None else None
                if widget is not None:
                    widget.hide()
                    widget.deleteLater()
        self.param_editors = {}
        row = self.selected_row()
        if row < 0 or row >= self.model.rowCount():
            self.params_title.setText("")
            return
        entry = self.model.rows[row]
        spec = BEHAVIOURS.get(str(entry.get("type")))
        if spec is None:
            self.params_title.setText(f"unknown behaviour '{entry.get('type')}'")
            return
        self.params_title.setText(f"<b>{spec.name}</b> — {spec.doc}")
        self.params_title.setWordWrap(True)
        for p in spec.params:
            editor = make_editor(p, self._param_committer(row, p.name))
            editor.set_value(entry.get(p.name), p.name in entry)
            self.params_box.addRow(p.name, editor)
            self.param_editors[p.name] = editor

    def _param_committer(self, row: int, name: str) -> Callable[[Any, bool], None]:
        def commit(value: Any, present: bool) -> None:
            profile = self.profile()
            entry = profile["behaviours"][row]
            if present:
                if entry.get(name) == value:
                    return
                entry[name] = value
            elif name in entry:
                del entry[name]
            else:
                return
            self._apply(profile)

        return commit

    # ------------------------------------------------------------------ profiles
    def new_profile(self, name: str) -> bool:
        if self.doc is None or self.push is None:
            return False
        name = name.strip()
        if not name or name in self.doc.tree.steering:
            self._refused(f"a profile needs a new, unique name (got {name!r})")
            return False
        first = next(iter(BEHAVIOURS.values()))  # highest default priority (containment)
        row = {"type": first.name, "weight": first.weight, "accumulator": first.accumulator}
        self.push(SetProfile(name, {"combiner": "running_sum", "behaviours": [row]}))
        self.show_profile(name)
        return True

    def rename_profile(self, new: str) -> bool:
        if self.doc is None or self.push is None or self.current is None:
            return False
        try:
            self.push(edits.rename_profile(self.doc, self.current, new.strip()))
        except EditError as exc:
            self._refused(str(exc))
            return False
        self.show_profile(new.strip())
        return True

    def remove_profile(self) -> None:
        if self.push is not None and self.current is not None:
            self.push(SetProfile(self.current, None))

    def _ask_new_profile(self) -> None:
        name, ok = QInputDialog.getText(self, "New steering profile", "Name:")
        if ok:
            self.new_profile(name)

    def _ask_rename_profile(self) -> None:
        if self.current is None:
            return
        name, ok = QInputDialog.getText(self, "Rename profile", "New name:", text=self.current)
        if ok and name.strip() != self.current:
            self.rename_profile(name)
