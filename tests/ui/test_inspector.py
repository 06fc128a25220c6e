"""The inspector: one editor per parameter type, invalid values refused, undoable."""

from __future__ import annotations

from canvas_helpers import click, node_point
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QCheckBox, QComboBox, QLabel, QLineEdit

from btstudio.doc.commands import AddNode
from btstudio.doc.tree_data import NodeData
from btstudio.ui.param_editors import BoolParamEditor, ComboParamEditor, TextParamEditor


def type_into(edit: QLineEdit, text: str) -> None:
    edit.setFocus()
    edit.selectAll()
    QTest.keyClicks(edit, text)
    QTest.keyClick(edit, Qt.Key.Key_Return)


def inspect(window, node_id: str):  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, node_id))
    assert window.inspector.node_id == node_id
    return tab, window.inspector


def test_number_edit_commits_and_undoes(window) -> None:  # type: ignore[no-untyped-def]
    tab, inspector = inspect(window, "retry")
    editor = inspector.editors["attempts"]
    assert isinstance(editor, TextParamEditor) and editor.edit.text() == "2"
    type_into(editor.edit, "5")
    assert tab.doc.node("retry").params["attempts"] == 5
    assert "attempts: 5" in tab.scene.items_by_id["retry"].lines
    tab.undo()
    assert tab.doc.node("retry").params["attempts"] == 2
    assert inspector.editors["attempts"].edit.text() == "2"


def test_invalid_values_are_refused_with_a_message(window) -> None:  # type: ignore[no-untyped-def]
    tab, inspector = inspect(window, "retry")
    editor = inspector.editors["attempts"]
    type_into(editor.edit, "0")
    assert tab.doc.node("retry").params["attempts"] == 2
    assert not editor.error.isHidden()
    assert editor.error.text() == "'attempts' must be >= 1, got 0"
    type_into(editor.edit, "two")
    assert editor.error.text() == "'attempts' must be a whole number, got 'two'"
    assert len(tab.stack) == 0
    type_into(editor.edit, "3")
    assert editor.error.isHidden() and tab.doc.node("retry").params["attempts"] == 3


def test_status_list_editor(window) -> None:  # type: ignore[no-untyped-def]
    tab, inspector = inspect(window, "idle")
    editor = inspector.editors["statuses"]
    type_into(editor.edit, "running, success")
    assert tab.doc.node("idle").params["statuses"] == ["RUNNING", "SUCCESS"]
    type_into(editor.edit, "RUNNING, MAYBE")
    assert "must be one of SUCCESS, RUNNING, FAILED, ERROR, got 'MAYBE'" in editor.error.text()
    assert tab.doc.node("idle").params["statuses"] == ["RUNNING", "SUCCESS"]


def test_enum_combo_and_default(window) -> None:  # type: ignore[no-untyped-def]
    tab, inspector = inspect(window, "idle")
    editor = inspector.editors["by"]
    assert isinstance(editor, ComboParamEditor)
    combo: QComboBox = editor.combo
    assert [combo.itemText(i) for i in range(combo.count())] == ["(default)", "run", "tick"]
    combo.activated.emit(combo.findText("tick"))
    assert tab.doc.node("idle").params["by"] == "tick"
    combo.activated.emit(combo.findText("(default)"))
    assert "by" not in tab.doc.node("idle").params
    assert len(tab.stack) == 2


def test_bool_duration_and_expression_editors(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    tab.push(AddNode("root", NodeData("bp", "Breakpoint"), 0))
    tab.push(AddNode("bp", NodeData("cool", "Cooldown", params={"period": 1.0})))
    tab.push(AddNode("cool", NodeData("leaf", "Mock", params={"statuses": ["SUCCESS"]})))
    _, inspector = inspect(window, "bp")
    enabled = inspector.editors["enabled"]
    assert isinstance(enabled, BoolParamEditor)
    box: QCheckBox = enabled.box
    assert box.isChecked()
    box.click()
    assert tab.doc.node("bp").params["enabled"] is False
    type_into(inspector.editors["condition"].edit, "time > 10")
    assert tab.doc.node("bp").params["condition"] == "time > 10"
    _, inspector = inspect(window, "cool")
    period = inspector.editors["period"]
    type_into(period.edit, "-2")
    assert period.error.text() == "'period' must be >= 0, got -2"
    type_into(period.edit, "2.5")
    assert tab.doc.node("cool").params["period"] == 2.5


def test_rename_id_and_name(window) -> None:  # type: ignore[no-untyped-def]
    tab, inspector = inspect(window, "flee")
    type_into(inspector.id_edit, "idle")
    assert not inspector.id_error.isHidden() and "already used" in inspector.id_error.text()
    assert "flee" in tab.doc
    type_into(inspector.id_edit, "escape")
    assert "escape" in tab.doc and tab.doc.children_ids("escape") == ["scared", "run"]
    assert "escape" in tab.scene.items_by_id and tab.selected() == ["escape"]
    assert inspector.node_id == "escape"
    type_into(inspector.name_edit, "Escape!")
    assert tab.doc.node("escape").name == "Escape!"
    assert tab.scene.items_by_id["escape"].title == "Escape!"
    tab.undo()
    tab.undo()
    assert "flee" in tab.doc and inspector.node_id == "flee"


def test_problems_shown_and_clickable(window, qtbot) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    tab.push(AddNode("root", NodeData("empty", "Sequence")))
    tab.revalidate()
    panel = window.problems
    qtbot.waitUntil(lambda: panel.viewport().height() > 60)  # the bottom strip opened
    assert panel.topLevelItemCount() == 1
    item = panel.topLevelItem(0)
    assert item.text(0) == "empty" and "child" in item.text(2)
    assert tab.scene.items_by_id["empty"].problems
    rect = panel.visualItemRect(item)
    QTest.mouseClick(
        panel.viewport(), Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, rect.center()
    )
    assert tab.selected() == ["empty"]
    assert window.inspector.node_id == "empty"
    assert window.inspector.problem_label.isVisibleTo(window.inspector)
    tab.undo()
    tab.revalidate()
    assert panel.topLevelItemCount() == 0


def test_validator_problem_shown_under_its_parameter(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    tab.push(AddNode("root", NodeData("bp", "Breakpoint"), 0))
    tab.push(AddNode("bp", NodeData("leaf", "Mock", params={"statuses": ["SUCCESS"]})))
    _, inspector = inspect(window, "bp")
    condition = inspector.editors["condition"]
    type_into(condition.edit, "time >>> 3")  # a text, so accepted; the validator objects
    assert tab.doc.node("bp").params["condition"] == "time >>> 3"
    tab.revalidate()
    problems = [p for p in tab.problems if p.node_id == "bp"]
    assert problems and problems[0].field == "params.condition"
    assert not condition.error.isHidden()
    assert condition.error.text() == f"\u26a0 {problems[0].message}"
    assert inspector.problem_label.isHidden()
    type_into(condition.edit, "time > 3")
    tab.revalidate()
    assert condition.error.isHidden()


def test_edit_a_parameter_of_several_nodes_at_once(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, "scared"))
    click(tab, node_point(tab, "idle"), Qt.KeyboardModifier.ControlModifier)
    inspector = window.inspector
    assert inspector.multi_ids == ["scared", "idle"]
    statuses = inspector.editors["statuses"]
    assert statuses.edit.text() == "" and statuses.edit.placeholderText() == "(mixed)"
    type_into(statuses.edit, "SUCCESS, FAILED")
    assert tab.doc.node("scared").params["statuses"] == ["SUCCESS", "FAILED"]
    assert tab.doc.node("idle").params["statuses"] == ["SUCCESS", "FAILED"]
    assert len(tab.stack) == 1
    tab.undo()
    assert tab.doc.node("scared").params["statuses"] == ["FAILED"]
    assert tab.doc.node("idle").params["statuses"] == ["RUNNING"]
    click(tab, node_point(tab, "retry"), Qt.KeyboardModifier.ControlModifier)
    assert (
        not inspector.editors
        and "3 nodes of 2 types" in inspector.widget().findChild(QLabel, "inspectorEmpty").text()
    )
