"""The inspector: id, name, comment and one editor per parameter of the selected node.

Every change is a command pushed to the tab's stack (so it is undoable); the inspector
only shows what the document says and updates from its events.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from PySide6.QtCore import Qt
from PySide6.QtGui import QFocusEvent
from PySide6.QtWidgets import (
    QFormLayout,
    QFrame,
    QLabel,
    QLineEdit,
    QPlainTextEdit,
    QScrollArea,
    QVBoxLayout,
    QWidget,
)

from btstudio.doc import events as ev
from btstudio.doc.commands import (
    Command,
    Macro,
    RenameNode,
    SetMeta,
    SetName,
    SetParam,
    SetUi,
)
from btstudio.doc.document import ID_PATTERN, EditError, TreeDocument
from btstudio.ui import theme
from btstudio.ui.param_editors import ParamEditor, make_editor
from btstudio.yamlio import Problem

_UNSET: Any = object()


class _CommitTextEdit(QPlainTextEdit):
    """A multi-line field that commits when it loses focus (like a line edit's Enter)."""

    def __init__(self, text: str, commit: Callable[[str], None]):
        super().__init__(text)
        self._commit = commit

    def focusOutEvent(self, event: QFocusEvent) -> None:
        self._commit(self.toPlainText())
        super().focusOutEvent(event)


class Inspector(QScrollArea):
    """Shows one node of one document; ``bind`` switches documents (tabs)."""

    def __init__(self, parent: QWidget | None = None):
        super().__init__(parent)
        self.setWidgetResizable(True)
        self.setFrameShape(QFrame.Shape.NoFrame)
        self.doc: TreeDocument | None = None
        self.push: Callable[[Command], object] | None = None
        self.node_id: str | None = None
        self.multi_ids: list[str] = []
        self.editors: dict[str, ParamEditor] = {}
        self.problems: list[Problem] = []
        self.id_edit: QLineEdit | None = None
        self.name_edit: QLineEdit | None = None
        self.comment_edit: QLineEdit | None = None
        self._build_empty("Select a node to inspect it.")

    # ------------------------------------------------------------------ binding
    def bind(self, doc: TreeDocument | None, push: Callable[[Command], object] | None) -> None:
        if self.doc is not None:
            self.doc.events.disconnect(self._on_event)
        self.doc, self.push = doc, push
        if doc is not None:
            doc.events.connect(self._on_event)
        self.show_nodes([])

    def show_nodes(self, ids: list[str]) -> None:
        self.multi_ids = []
        if self.doc is None:
            self.node_id = None
            self._build_empty("Open a tree to inspect it.")
        elif not ids:
            self.node_id = None
            self._build_tree_page()
        elif len(ids) > 1:
            self.node_id = None
            self.multi_ids = list(ids)
            types = {self.doc.node(i).type for i in ids if i in self.doc}
            if len(types) == 1 and self.doc.spec(ids[0]) is not None:
                self._build_multi()
            else:
                self._build_empty(f"{len(ids)} nodes of {len(types)} types selected.")
        else:
            self.node_id = ids[0]
            self._build_node()

    def set_problems(self, problems: list[Problem]) -> None:
        self.problems = problems
        self._show_problems()

    # ------------------------------------------------------------------ building
    def _container(self) -> tuple[QWidget, QVBoxLayout]:
        """A fresh page. The old one is deleted later, never inside its own event handler
        (a commit on focus-out rebuilds the page while the editor is still running)."""
        old = self.takeWidget()
        if old is not None:
            old.hide()
            old.deleteLater()
        body = QWidget()
        layout = QVBoxLayout(body)
        layout.setContentsMargins(8, 8, 8, 8)
        layout.setSpacing(6)
        self.setWidget(body)
        return body, layout

    def _build_empty(self, text: str) -> None:
        self.editors = {}
        _body, layout = self._container()
        label = QLabel(text)
        label.setObjectName("inspectorEmpty")
        label.setStyleSheet(f"color: {theme.TEXT_DIM.name()};")
        layout.addWidget(label)
        layout.addStretch(1)
        self.id_edit = self.name_edit = self.comment_edit = None

    def _build_multi(self) -> None:
        """Several nodes of one type: edit a parameter of all of them in one step."""
        assert self.doc is not None
        doc, ids = self.doc, self.multi_ids
        spec = doc.spec(ids[0])
        assert spec is not None
        self.id_edit = self.name_edit = self.comment_edit = None
        _body, layout = self._container()
        colour = theme.kind_colour(spec.kind).name()
        layout.addWidget(
            QLabel(
                f"<span style='color:{colour}; font-size:13pt'><b>{spec.type_name}</b></span>"
                f"<br><span style='color:#9aa3b2'>{len(ids)} nodes: {', '.join(ids[:6])}"
                f"{' …' if len(ids) > 6 else ''}</span>"
            )
        )
        form = QFormLayout()
        form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        self.editors = {}
        for p in spec.params:
            editor = make_editor(p, self._multi_committer(p.name), doc.profile_names())
            values = [doc.node(i).params.get(p.name, _UNSET) for i in ids]
            if all(v == values[0] for v in values):
                editor.set_value(
                    None if values[0] is _UNSET else values[0], values[0] is not _UNSET
                )
            else:
                editor.set_value(None, False)
                editor.setToolTip(f"{editor.toolTip()}\n(values differ between the nodes)")
                if hasattr(editor, "edit"):
                    editor.edit.setPlaceholderText("(mixed)")
            form.addRow(QLabel(p.name + (" *" if p.required else "")), editor)
            self.editors[p.name] = editor
        layout.addLayout(form)
        layout.addStretch(1)

    def _multi_committer(self, name: str) -> Callable[[Any, bool], None]:
        def commit(value: Any, present: bool) -> None:
            assert self.doc is not None
            commands: list[Command] = [
                SetParam(i, name, value, present)
                for i in self.multi_ids
                if i in self.doc
                and (
                    (name in self.doc.node(i).params) != present
                    or self.doc.node(i).params.get(name) != value
                )
            ]
            if commands and self.push is not None:
                self.push(Macro(f"set {name} of {len(commands)} nodes", commands))

        return commit

    def _build_tree_page(self) -> None:
        """Nothing selected: the tree's own name and description, and a summary."""
        assert self.doc is not None
        doc = self.doc
        self.editors = {}
        self.id_edit = self.name_edit = self.comment_edit = None
        _body, layout = self._container()
        layout.addWidget(
            QLabel(
                f"<span style='font-size:13pt'><b>{doc.title}</b></span>"
                "<br><span style='color:#9aa3b2'>tree</span>"
            )
        )
        form = QFormLayout()
        form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        self.tree_name = QLineEdit(doc.tree.name)
        self.tree_name.editingFinished.connect(self._set_tree_name)
        self.tree_description = _CommitTextEdit(doc.tree.description or "", self._set_description)
        self.tree_description.setPlaceholderText("what this tree makes the fish do")
        self.tree_description.setMaximumHeight(90)
        form.addRow("name", self.tree_name)
        form.addRow("description", self.tree_description)
        layout.addLayout(form)
        kinds: dict[str, int] = {}
        for node in doc.nodes():
            spec = doc.spec(node.id)
            kind = spec.kind.value if spec else "unknown"
            kinds[kind] = kinds.get(kind, 0) + 1
        summary = ", ".join(f"{n} {k}" for k, n in sorted(kinds.items()))
        info = QLabel(
            f"{len(doc)} nodes ({summary})<br>{len(doc.profile_names())} steering "
            "profile(s)<br><br>Select a node to edit it."
        )
        info.setObjectName("inspectorEmpty")
        info.setStyleSheet(f"color: {theme.TEXT_DIM.name()};")
        info.setWordWrap(True)
        layout.addWidget(info)
        layout.addStretch(1)

    def _set_tree_name(self) -> None:
        if self.doc is None or self.push is None:
            return
        name = self.tree_name.text().strip()
        if not name:
            self.tree_name.setText(self.doc.tree.name)
        elif name != self.doc.tree.name:
            self.push(SetMeta("name", name))

    def _set_description(self, text: str) -> None:
        if self.doc is not None and self.push is not None:
            value = text.strip() or None
            if value != self.doc.tree.description:
                self.push(SetMeta("description", value))

    def _build_node(self) -> None:
        assert self.doc is not None and self.node_id is not None
        doc, node = self.doc, self.doc.node(self.node_id)
        spec = doc.spec(node.id)
        _body, layout = self._container()
        colour = theme.kind_colour(spec.kind if spec else None).name()
        head = QLabel(
            f"<span style='color:{colour}; font-size:13pt'><b>{node.type}</b></span>"
            f"<br><span style='color:#9aa3b2'>{spec.kind.value if spec else 'unknown'}"
            f" · {spec.category if spec else ''}</span>"
        )
        layout.addWidget(head)
        if spec is not None:
            doc_label = QLabel(
                spec.doc + (f"<br><small>{spec.description}</small>" if spec.description else "")
            )
            doc_label.setWordWrap(True)
            doc_label.setStyleSheet("color: #c8ceda;")
            layout.addWidget(doc_label)
        form = QFormLayout()
        form.setLabelAlignment(Qt.AlignmentFlag.AlignRight)
        form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        id_edit = QLineEdit(node.id)
        self.id_error = QLabel()
        self.id_error.setStyleSheet("color: #ef5350;")
        self.id_error.hide()
        id_edit.editingFinished.connect(self._rename)
        name_edit = QLineEdit(node.name or "")
        name_edit.setPlaceholderText(node.id)
        name_edit.editingFinished.connect(self._set_name)
        comment_edit = QLineEdit(str(node.ui.get("comment") or ""))
        comment_edit.setPlaceholderText("note for designers")
        comment_edit.editingFinished.connect(self._set_comment)
        form.addRow("id", id_edit)
        form.addRow("", self.id_error)
        form.addRow("name", name_edit)
        form.addRow("comment", comment_edit)
        self.id_edit, self.name_edit, self.comment_edit = id_edit, name_edit, comment_edit
        layout.addLayout(form)
        self.editors = {}
        if spec is not None and spec.params:
            title = QLabel("<b>Parameters</b>")
            layout.addWidget(title)
            pform = QFormLayout()
            pform.setLabelAlignment(Qt.AlignmentFlag.AlignRight)
            pform.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
            for p in spec.params:
                editor = make_editor(p, self._committer(p.name), doc.profile_names())
                editor.set_value(node.params.get(p.name), p.name in node.params)
                label = QLabel(p.name + (" *" if p.required else ""))
                label.setToolTip(editor.toolTip())
                pform.addRow(label, editor)
                self.editors[p.name] = editor
            layout.addLayout(pform)
        self.problem_label = QLabel()
        self.problem_label.setWordWrap(True)
        self.problem_label.setStyleSheet("color: #ef5350;")
        layout.addWidget(self.problem_label)
        layout.addStretch(1)
        self._show_problems()

    def _show_problems(self) -> None:
        if self.node_id is None or not hasattr(self, "problem_label"):
            return
        mine = [p for p in self.problems if p.node_id == self.node_id]
        by_param: dict[str, list[str]] = {}
        general = []
        for p in mine:
            name = p.field[len("params.") :] if p.field and p.field.startswith("params.") else None
            if name in self.editors:
                by_param.setdefault(name, []).append(p.message)
            else:
                general.append(p)
        try:
            for name, editor in self.editors.items():
                editor.show_problem("; ".join(by_param[name]) if name in by_param else None)
            self.problem_label.setText("\n".join(f"\u26a0 {p.message}" for p in general))
            self.problem_label.setVisible(bool(general))
        except RuntimeError:  # widgets already deleted with an old page
            pass

    # ------------------------------------------------------------------ commits
    def _push(self, command: Command) -> bool:
        assert self.push is not None
        try:
            self.push(command)
        except EditError as exc:
            self.id_error.setText(str(exc))
            self.id_error.show()
            return False
        return True

    def _committer(self, name: str) -> Callable[[Any, bool], None]:
        def commit(value: Any, present: bool) -> None:
            assert self.doc is not None and self.node_id is not None
            params = self.doc.node(self.node_id).params
            if (name in params) == present and (not present or params.get(name) == value):
                return
            self._push(SetParam(self.node_id, name, value, present))

        return commit

    def _rename(self) -> None:
        if self.doc is None or self.node_id is None or self.id_edit is None:
            return
        new_id = self.id_edit.text().strip()
        if new_id == self.node_id:
            self.id_error.hide()
            return
        if not ID_PATTERN.match(new_id):
            self.id_error.setText(f"'{new_id}' is not a valid id (letters, digits, _ . -)")
            self.id_error.show()
            return
        if new_id in self.doc:
            self.id_error.setText(f"id '{new_id}' is already used")
            self.id_error.show()
            return
        self.id_error.hide()
        self._push(RenameNode(self.node_id, new_id))

    def _set_name(self) -> None:
        if self.doc is None or self.node_id is None or self.name_edit is None:
            return
        name = self.name_edit.text().strip() or None
        if name != self.doc.node(self.node_id).name:
            self._push(SetName(self.node_id, name))

    def _set_comment(self) -> None:
        if self.doc is None or self.node_id is None or self.comment_edit is None:
            return
        text = self.comment_edit.text().strip()
        if text != (self.doc.node(self.node_id).ui.get("comment") or ""):
            self._push(SetUi(self.node_id, "comment", text or None, present=bool(text)))

    # ------------------------------------------------------------------ events
    def _on_event(self, event: ev.DocEvent) -> None:
        if self.doc is None:
            return
        if self.node_id is None:
            if isinstance(event, ev.MetaChanged) and not self.multi_ids:
                self._build_tree_page()
            elif isinstance(event, ev.ParamChanged) and event.node_id in self.multi_ids:
                editor = self.editors.get(event.name)
                values = {
                    repr(self.doc.node(i).params.get(event.name))
                    for i in self.multi_ids
                    if i in self.doc
                }
                if editor is not None and len(values) == 1:
                    editor.set_value(event.value, event.present)
            return
        if isinstance(event, ev.NodeRenamed) and event.old_id == self.node_id:
            self.node_id = event.new_id
            self._build_node()
        elif isinstance(event, ev.ParamChanged) and event.node_id == self.node_id:
            editor = self.editors.get(event.name)
            if editor is not None:
                editor.set_value(event.value, event.present)
        elif isinstance(event, ev.NodeRemoved) and self.node_id in event.subtree_ids:
            self.show_nodes([])
        elif isinstance(event, ev.NameChanged | ev.UiChanged) and event.node_id == self.node_id:
            self._build_node()
        elif isinstance(event, ev.SteeringChanged | ev.RootReplaced):
            if self.node_id in self.doc:
                self._build_node()
            else:
                self.show_nodes([])
