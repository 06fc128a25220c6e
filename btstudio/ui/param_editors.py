"""One editor widget per :class:`~btstudio.registry.ParamType`, checked by the spec.

Every editor parses what the user entered, runs ``ParamSpec.check`` (the same rule the
file validator applies) and either calls ``commit(value, present)`` or shows the message
inline and keeps the document unchanged. Clearing an optional value removes it (the
default applies again).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from btstudio.registry import ParamError, ParamSpec, ParamType
from btstudio.ui.canvas.node_item import format_value

Commit = Callable[[Any, bool], None]
_DEFAULT = "(default)"


def parse_text(spec: ParamSpec, text: str) -> Any:
    """Turn typed text into a value of the spec's type (before ``spec.check``)."""
    t = spec.type
    text = text.strip()
    try:
        if t is ParamType.INT:
            return int(text)
        if t in (ParamType.FLOAT, ParamType.DURATION):
            return float(text.removesuffix("s").strip()) if t is ParamType.DURATION else float(text)
        if t in (ParamType.FLOAT_LIST, ParamType.POINT):
            body = text.strip("[]")
            return [float(v) for v in body.replace(";", ",").split(",") if v.strip()]
        if t is ParamType.STATUS_LIST:
            body = text.strip("[]")
            return [v.strip().upper() for v in body.replace(";", ",").split(",") if v.strip()]
    except ValueError:
        kind = {ParamType.INT: "a whole number"}.get(
            t, "a number" if t in (ParamType.FLOAT, ParamType.DURATION) else "a list of numbers"
        )
        raise ParamError(f"'{spec.name}' must be {kind}, got {text!r}") from None
    return text


class ParamEditor(QWidget):
    """Base: a row with the input, a reset button and an inline message line."""

    def __init__(self, spec: ParamSpec, commit: Commit, parent: QWidget | None = None):
        super().__init__(parent)
        self.spec = spec
        self.commit = commit
        self.error = QLabel()
        self.error.setObjectName("paramError")
        self.error.setStyleSheet("color: #ef5350;")
        self.error.setWordWrap(True)
        self.error.hide()
        self.reset = QToolButton()
        self.reset.setText("\u21ba")
        self.reset.setToolTip("reset to the default")
        self.reset.setAutoRaise(True)
        self.reset.clicked.connect(lambda: self._emit(None, False))
        self.reset.setVisible(not spec.required)
        self.row = QHBoxLayout()
        self.row.setContentsMargins(0, 0, 0, 0)
        outer = QVBoxLayout(self)
        outer.setContentsMargins(0, 0, 0, 0)
        outer.setSpacing(1)
        outer.addLayout(self.row)
        outer.addWidget(self.error)
        tip = spec.doc + (f"  [{spec.describe_range()}]" if spec.describe_range() else "")
        self.setToolTip(tip)
        self._present = False

    def add_input(self, widget: QWidget) -> None:
        self.row.addWidget(widget, 1)
        self.row.addWidget(self.reset)

    def show_error(self, message: str | None) -> None:
        """Why the last input was refused (cleared by the next accepted one)."""
        self.error.setText(message or "")
        self.error.setVisible(bool(message))
        self._refused = bool(message)

    def show_problem(self, message: str | None) -> None:
        """A validator problem of the stored value (e.g. a bad expression or reference);
        shown in the same place unless a refusal message is up."""
        if getattr(self, "_refused", False):
            return
        self.error.setText(f"\u26a0 {message}" if message else "")
        self.error.setVisible(bool(message))

    def try_commit(self, raw: Any) -> bool:
        """Check ``raw`` with the spec; commit it or show why not. True when committed."""
        try:
            value = self.spec.check(raw)
        except ParamError as exc:
            self.show_error(str(exc))
            return False
        self._emit(value, True)
        return True

    def _emit(self, value: Any, present: bool) -> None:
        self.show_error(None)
        self.commit(value, present)

    def set_value(self, value: Any, present: bool) -> None:
        raise NotImplementedError


class TextParamEditor(ParamEditor):
    """Numbers, durations, lists, points, texts and expressions: typed, then checked."""

    def __init__(self, spec: ParamSpec, commit: Commit, parent: QWidget | None = None):
        super().__init__(spec, commit, parent)
        self.edit = QLineEdit()
        hint = spec.describe_range()
        default = "" if spec.required or spec.default is None else format_value(spec.default)
        self.edit.setPlaceholderText(default or hint or spec.type.value)
        self.add_input(self.edit)
        self.edit.editingFinished.connect(self._finished)
        self._shown = ""

    def _finished(self) -> None:
        text = self.edit.text()
        if text == self._shown:
            return
        if not text.strip() and not self.spec.required:
            self._emit(None, False)
            return
        try:
            raw = parse_text(self.spec, text)
        except ParamError as exc:
            self.show_error(str(exc))
            return
        self.try_commit(raw)

    def set_value(self, value: Any, present: bool) -> None:
        self._present = present
        self._shown = format_value(value).strip("[]") if present and value is not None else ""
        if self.spec.type in (ParamType.STRING, ParamType.EXPRESSION) and present:
            self._shown = str(value)
        self.edit.setText(self._shown)
        self.show_error(None)


class ComboParamEditor(ParamEditor):
    """Enums, statuses and profile references: a choice list."""

    def __init__(
        self, spec: ParamSpec, commit: Commit, choices: Sequence[str], parent: QWidget | None = None
    ):
        super().__init__(spec, commit, parent)
        self.combo = QComboBox()
        self.optional = not spec.required
        if self.optional:
            self.combo.addItem(_DEFAULT)
        self.combo.addItems(list(choices))
        self.add_input(self.combo)
        self.reset.hide()
        self.combo.activated.connect(self._chosen)

    def _chosen(self, index: int) -> None:
        text = self.combo.itemText(index)
        if text == _DEFAULT:
            self._emit(None, False)
        else:
            self.try_commit(text)

    def set_value(self, value: Any, present: bool) -> None:
        self._present = present
        text = str(value) if present and value is not None else (_DEFAULT if self.optional else "")
        if self.combo.findText(text) < 0 and text:
            self.combo.addItem(text)  # e.g. a profile that does not exist: shown, flagged
        self.combo.setCurrentText(text)
        self.show_error(None)


class BoolParamEditor(ParamEditor):
    def __init__(self, spec: ParamSpec, commit: Commit, parent: QWidget | None = None):
        super().__init__(spec, commit, parent)
        self.box = QCheckBox()
        self.add_input(self.box)
        self.box.clicked.connect(lambda checked: self.try_commit(bool(checked)))

    def set_value(self, value: Any, present: bool) -> None:
        self._present = present
        shown = value if present else self.spec.default
        self.box.setChecked(bool(shown))
        self.show_error(None)


def make_editor(
    spec: ParamSpec, commit: Commit, profiles: Sequence[str] = (), parent: QWidget | None = None
) -> ParamEditor:
    """The editor widget for one parameter spec."""
    t = spec.type
    if t is ParamType.BOOL:
        return BoolParamEditor(spec, commit, parent)
    if t is ParamType.ENUM:
        return ComboParamEditor(spec, commit, spec.choices or (), parent)
    if t is ParamType.STATUS:
        from btstudio.registry.params import STATUS_NAMES

        return ComboParamEditor(spec, commit, spec.choices or STATUS_NAMES, parent)
    if t is ParamType.PROFILE:
        return ComboParamEditor(spec, commit, profiles, parent)
    editor = TextParamEditor(spec, commit, parent)
    if t in (ParamType.FLOAT, ParamType.INT, ParamType.DURATION):
        editor.edit.setAlignment(Qt.AlignmentFlag.AlignRight)
    return editor
