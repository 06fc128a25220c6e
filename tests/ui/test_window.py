"""The main window: palette from the registry, docks remembered, add_dock, the shot."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QImage
from PySide6.QtWidgets import QLabel

from btstudio.engine.node_types import make_registry
from btstudio.ui import app as studio_app
from btstudio.ui.window_shot import render_window

Area = Qt.DockWidgetArea


def test_palette_lists_every_registered_type_by_category(make_window) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    registry = make_registry()
    palette = window.node_palette
    assert set(palette.items) == set(registry.names())
    tree = palette.tree
    groups = [tree.topLevelItem(i).text(0) for i in range(tree.topLevelItemCount())]
    assert groups == list(registry.categories())
    item = palette.items["Retry"]
    assert item.parent().text(0) == "Decorators/Control"
    assert registry.get("Retry").doc in item.toolTip(0) and "attempts" in item.toolTip(0)
    palette.search.setText("cooldown")
    assert palette.visible_types() == ["Cooldown"]
    palette.search.setText("")
    assert len(palette.visible_types()) == len(registry)
    mime = tree.mimeData([item])
    assert bytes(mime.data("application/x-btstudio-node-type").data()) == b"Retry"


def test_palette_double_click_adds_to_selection(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    tab.select(["flee"])
    window.node_palette.tree.itemActivated.emit(window.node_palette.items["Mock"], 0)
    new_id = tab.doc.children_ids("flee")[-1]
    assert tab.doc.node(new_id).type == "Mock" and tab.selected() == [new_id]


def test_dock_layout_is_remembered(make_window) -> None:  # type: ignore[no-untyped-def]
    first = make_window()
    dock = first.docks["dock.palette"]
    assert first.dockWidgetArea(dock) == Area.LeftDockWidgetArea
    first.addDockWidget(Area.RightDockWidgetArea, dock)
    dock.hide()
    first.close()
    second = make_window()
    assert second.dockWidgetArea(second.docks["dock.palette"]) == Area.RightDockWidgetArea
    assert not second.docks["dock.palette"].isVisible()
    second.action_map["reset_layout"].trigger()
    assert second.dockWidgetArea(second.docks["dock.palette"]) == Area.LeftDockWidgetArea


def test_add_dock_for_other_panels(make_window) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    dock = window.add_dock(QLabel("plots"), "Plots", Area.RightDockWidgetArea, "dock.plots")
    assert dock is not None
    assert window.docks["dock.plots"] is dock and dock.widget().text() == "plots"
    assert dock.toggleViewAction() in window.docks_menu.actions()
    window.addDockWidget(Area.BottomDockWidgetArea, dock)
    window.close()
    again = make_window()
    late = again.add_dock(QLabel("plots"), "Plots", Area.RightDockWidgetArea, "dock.plots")
    assert late is not None and again.dockWidgetArea(late) == Area.BottomDockWidgetArea


def test_the_aquarium_is_not_docked_but_the_pane_beside_the_canvas(make_window) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    fish = QLabel("fish")
    assert window.add_dock(fish, "Aquarium", Area.RightDockWidgetArea) is None
    assert window.split.aquarium is fish and window.split.indexOf(window.split.pane) == 1
    assert fish.parent() is window.split.pane
    assert "dock.aquarium" not in window.docks


def test_render_window_writes_the_studio(tmp_path, tree_file) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "shot" / "studio.png"
    render_window(out, tree_file, size=(1200, 800), with_aquarium=False)
    image = QImage(str(out))
    assert (image.width(), image.height()) == (1200, 800)
    colours = {
        QColor(image.pixel(x, y)).name() for x in range(0, 1200, 7) for y in range(0, 800, 7)
    }
    assert "#1e2127" in colours  # canvas background
    kinds = {"#3f7fd9", "#9c6ade", "#36a86f"}  # composite, decorator, action headers
    darker = {QColor(c).darker(115).name() for c in kinds}
    assert darker <= colours


def test_default_tree_choice(tmp_path: Path) -> None:
    assert studio_app.default_tree(tmp_path) is None
    (tmp_path / "b.yaml").write_text("x")
    (tmp_path / "a.yaml").write_text("x")
    assert studio_app.default_tree(tmp_path) == tmp_path / "a.yaml"
    (tmp_path / "schooling_fish.yaml").write_text("x")
    assert studio_app.default_tree(tmp_path) == tmp_path / "schooling_fish.yaml"


def test_select_fish_shows_its_running_nodes(window) -> None:  # type: ignore[no-untyped-def]
    class Source:
        def running_path(self, index: int) -> list[str]:
            return ["root", "flee", "run"] if index == 3 else []

    window.fish_source = Source()
    window.select_fish(3)
    items = window.tab().scene.items_by_id
    assert [i for i, item in items.items() if item.status == "RUNNING"] == ["root", "flee", "run"]
    window.select_fish(None)
    assert all(item.status is None for item in items.values())


def test_shortcut_help_lists_live_shortcuts(make_window, dialogs) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    window.action_map["shortcuts"].trigger()
    kind, title, text = dialogs.shown[-1]
    assert kind == "information" and title == "Keyboard shortcuts"
    for keys, what in (
        ("F9", "Toggle Breakpoint"),
        ("Ctrl+G", "Sequence"),
        ("Ctrl+Z", "Undo"),
        ("Ctrl+Space", "Add Node"),
    ):
        assert f"<b>{keys}</b>" in text and what in text


def test_history_panel_jumps_between_steps(window) -> None:  # type: ignore[no-untyped-def]
    from btstudio.doc.commands import SetName, SetParam

    tab = window.tab()
    tab.push(SetParam("retry", "attempts", 3))
    tab.push(SetName("flee", "Run!"))
    tab.push(SetParam("retry", "attempts", 4))
    panel = window.history
    assert panel.texts() == [
        "(opened)",
        "set attempts of retry",
        "name flee",
        "set attempts of retry",
    ]
    assert panel.currentRow() == 3
    panel.itemClicked.emit(panel.item(1))
    assert tab.doc.node("retry").params["attempts"] == 3 and tab.doc.node("flee").name is None
    assert panel.currentRow() == 1 and panel.count() == 4
    panel.itemClicked.emit(panel.item(0))
    assert tab.doc.node("retry").params["attempts"] == 2 and not tab.dirty
    panel.itemClicked.emit(panel.item(3))
    assert tab.doc.node("retry").params["attempts"] == 4 and tab.doc.node("flee").name == "Run!"
