"""The steering-table editor: drag reorder changes priority, fields, params, used-by."""

from __future__ import annotations

from PySide6.QtCore import QModelIndex, Qt

from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_file import save_tree
from btstudio.ui.steering_table import COLUMNS


def steering_tree() -> TreeData:
    root = NodeData(
        "root",
        "PrioritySelector",
        children=[
            NodeData("run_away", "Flee", params={"profile": "escape"}),
            NodeData("roam", "Wander", params={"profile": "escape"}),
            NodeData("idle", "Mock", params={"statuses": ["RUNNING"]}),
        ],
    )
    steering = {
        "escape": {
            "combiner": "running_sum",
            "behaviours": [
                {"type": "containment", "weight": 2.0, "accumulator": 1.0},
                {"type": "flee", "weight": 1.0, "accumulator": 0.5},
                {"type": "wander", "weight": 0.3, "accumulator": 0.2},
            ],
        },
        "calm": {
            "combiner": "weighted_sum",
            "behaviours": [{"type": "wander", "weight": 1.0, "accumulator": 1.0}],
        },
    }
    return TreeData("steer", root, steering=steering)


def open_steering(make_window, tmp_path):  # type: ignore[no-untyped-def]
    path = tmp_path / "steer.yaml"
    save_tree(path, steering_tree())
    window = make_window()
    tab = window.open_file(path)
    assert tab is not None
    editor = window.steering
    editor.show_profile("escape")
    return window, tab, editor


def order(tab) -> list[str]:  # type: ignore[no-untyped-def]
    return [b["type"] for b in tab.doc.tree.steering["escape"]["behaviours"]]


def test_drag_row_reorders_priority_one_step(make_window, tmp_path) -> None:  # type: ignore[no-untyped-def]
    window, tab, editor = open_steering(make_window, tmp_path)
    model = editor.model
    assert [model.index(r, 1).data() for r in range(3)] == ["containment", "flee", "wander"]
    mime = model.mimeData([model.index(2, 0)])
    # what QTableView calls when the row is dropped above the first row
    model.dropMimeData(mime, Qt.DropAction.MoveAction, 0, 0, QModelIndex())
    assert order(tab) == ["wander", "containment", "flee"]
    assert [model.index(r, 1).data() for r in range(3)] == ["wander", "containment", "flee"]
    assert model.index(0, 0).data() == 1
    assert len(tab.stack) == 1
    tab.undo()
    assert order(tab) == ["containment", "flee", "wander"]
    assert [model.index(r, 1).data() for r in range(3)] == ["containment", "flee", "wander"]


def test_buttons_move_add_remove(make_window, tmp_path) -> None:  # type: ignore[no-untyped-def]
    window, tab, editor = open_steering(make_window, tmp_path)
    editor.table.selectRow(0)
    editor.down_btn.click()
    assert order(tab) == ["flee", "containment", "wander"]
    assert editor.selected_row() == 1
    editor.add_combo.setCurrentText("separation")
    editor.add_btn.click()
    assert "separation" in order(tab)
    assert order(tab).index("separation") < order(tab).index("wander")  # its natural rank
    assert editor.add_combo.findText("separation") < 0
    editor.table.selectRow(order(tab).index("separation"))
    editor.remove_btn.click()
    assert "separation" not in order(tab)
    assert len(tab.stack) == 3


def test_cells_validate_and_commit(make_window, tmp_path) -> None:  # type: ignore[no-untyped-def]
    window, tab, editor = open_steering(make_window, tmp_path)
    model = editor.model
    acc = model.index(1, COLUMNS.index("accumulator"))
    assert not model.setData(acc, "0")
    assert editor.error.text() == "'accumulator' must be in (0, 1], got 0"
    assert tab.doc.tree.steering["escape"]["behaviours"][1]["accumulator"] == 0.5
    assert model.setData(acc, "0.25")
    assert tab.doc.tree.steering["escape"]["behaviours"][1]["accumulator"] == 0.25
    weight = model.index(0, COLUMNS.index("weight"))
    assert not model.setData(weight, "heavy")
    assert model.setData(weight, 3)
    assert model.index(0, COLUMNS.index("weight")).data() == "3"
    editor.combiner.setCurrentText("dithering")
    editor.combiner.activated.emit(editor.combiner.currentIndex())
    assert tab.doc.tree.steering["escape"]["combiner"] == "dithering"
    editor.max_force.setText("-1")
    editor.max_force.editingFinished.emit()
    assert "max_force" not in tab.doc.tree.steering["escape"]
    editor.max_force.setText("1.5")
    editor.max_force.editingFinished.emit()
    assert tab.doc.tree.steering["escape"]["max_force"] == 1.5
    assert len(tab.stack) == 4


def test_behaviour_params_and_used_by(make_window, tmp_path) -> None:  # type: ignore[no-untyped-def]
    window, tab, editor = open_steering(make_window, tmp_path)
    assert [editor.used_by.item(i).text() for i in range(editor.used_by.count())] == [
        "run_away",
        "roam",
    ]
    editor.table.selectRow(2)
    assert set(editor.param_editors)  # wander has its own parameters
    name, param_editor = next(iter(editor.param_editors.items()))
    spec = param_editor.spec
    value = (spec.minimum or 0.0) + 0.5 if spec.maximum is None or spec.maximum >= 1 else 0.1
    param_editor.edit.setText(f"{value:g}")  # type: ignore[attr-defined]
    param_editor.edit.editingFinished.emit()  # type: ignore[attr-defined]
    assert tab.doc.tree.steering["escape"]["behaviours"][2][name] == value
    editor.used_by.itemClicked.emit(editor.used_by.item(1))
    assert tab.selected() == ["roam"]


def test_rename_profile_keeps_references(make_window, tmp_path) -> None:  # type: ignore[no-untyped-def]
    window, tab, editor = open_steering(make_window, tmp_path)
    assert editor.rename_profile("bolt")
    assert tab.doc.profile_names() == ["bolt", "calm"]
    assert tab.doc.node("run_away").params["profile"] == "bolt"
    assert tab.doc.node("roam").params["profile"] == "bolt"
    assert editor.current == "bolt"
    tab.undo()
    assert tab.doc.profile_names() == ["escape", "calm"]
    assert tab.doc.node("roam").params["profile"] == "escape"
    assert editor.new_profile("dart") and tab.doc.profile_names()[-1] == "dart"
    assert not editor.new_profile("calm")


def test_inspector_profile_combo_lists_document_profiles(make_window, tmp_path) -> None:  # type: ignore[no-untyped-def]
    window, tab, editor = open_steering(make_window, tmp_path)
    tab.select(["run_away"])
    combo = window.inspector.editors["profile"].combo  # type: ignore[attr-defined]
    items = [combo.itemText(i) for i in range(combo.count())]
    assert items[:3] == ["(default)", "escape", "calm"]
    combo.activated.emit(combo.findText("calm"))
    assert tab.doc.node("run_away").params["profile"] == "calm"
