"""Editing integrity in the studio: a file with repeated ids opens without cards on top
of each other; weighted RandomSelectors keep their weights through canvas edits."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtWidgets import QMessageBox

DUPLICATES = """btstudio: tree/1
name: dup
root:
  id: root
  type: Sequence
  children:
    - {id: a, type: Mock, params: {statuses: [SUCCESS]}}
    - {id: a, type: Mock, params: {statuses: [FAILED]}}
    - {id: b, type: Mock, params: {statuses: [SUCCESS]}}
"""


def test_repeated_ids_open_as_separate_cards_and_are_listed(
    make_window, dialogs, tmp_path: Path
) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "dup.yaml"
    path.write_text(DUPLICATES, encoding="utf-8")
    window = make_window()
    dialogs.question = [QMessageBox.StandardButton.Open]
    tab = window.open_file(path)
    assert tab is not None
    assert [n.id for n in tab.doc.nodes()] == ["root", "a", "a_2", "b"]
    rects = [tab.scene.items_by_id[i].sceneBoundingRect() for i in ("a", "a_2", "b")]
    for i, r in enumerate(rects):
        for other in rects[i + 1 :]:
            assert not r.adjusted(9, 9, -9, -9).intersects(other.adjusted(9, 9, -9, -9))
    assert any("'a' → 'a_2'" in m for m in window.problems.messages())
    assert tab.dirty and path.read_text(encoding="utf-8") == DUPLICATES
    assert window.save_tab(tab)
    assert not any("repeats node ids" in m for m in window.problems.messages())
    assert "id: a_2" in path.read_text(encoding="utf-8")


def test_deleting_a_weighted_child_on_the_canvas_and_undo(window) -> None:  # type: ignore[no-untyped-def]
    from btstudio.doc.commands import AddNode, SetParam
    from btstudio.doc.tree_data import NodeData

    tab = window.tab()
    pick = NodeData(
        "pick",
        "RandomSelector",
        children=[NodeData(k, "Mock", params={"statuses": ["SUCCESS"]}) for k in ("x", "y", "z")],
    )
    tab.push(AddNode("root", pick))
    tab.push(SetParam("pick", "weights", [1.0, 3.0, 6.0]))
    tab.select(["y"])
    tab.delete_selected()
    assert tab.doc.children_ids("pick") == ["x", "z"]
    assert tab.doc.node("pick").params["weights"] == [1.0, 6.0]
    assert not [p for p in tab.revalidate() if p.node_id == "pick"]
    tab.undo()
    assert tab.doc.children_ids("pick") == ["x", "y", "z"]
    assert tab.doc.node("pick").params["weights"] == [1.0, 3.0, 6.0]
