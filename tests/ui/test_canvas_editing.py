"""Editing on the canvas with mouse, drops and shortcuts; asserts on document and items."""

from __future__ import annotations

from canvas_helpers import click, drag, drop_type, node_point, scene_to_view
from PySide6.QtCore import QPointF, Qt
from PySide6.QtTest import QTest


def keys(window, sequence: str) -> None:  # type: ignore[no-untyped-def]
    """Type a key sequence into the canvas (shortcuts resolve in the window)."""
    from PySide6.QtGui import QKeySequence

    tab = window.tab()
    tab.view.setFocus()
    combo = QKeySequence(sequence)[0]
    QTest.keyClick(tab.view, combo.key(), combo.keyboardModifiers())


def test_palette_drop_onto_node_adds_child_and_undo(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    assert drop_type(
        tab, "Wait" if "Wait" in tab.doc.registry else "Pause", node_point(tab, "flee")
    )
    new_id = tab.doc.children_ids("flee")[-1]
    assert tab.doc.node(new_id).type in ("Wait", "Pause")
    assert new_id in tab.scene.items_by_id and tab.scene.items_by_id[new_id].isVisible()
    assert tab.selected() == [new_id]
    keys(window, "Ctrl+Z")
    assert tab.doc.children_ids("flee") == ["scared", "run"]
    assert new_id not in tab.scene.items_by_id
    keys(window, "Ctrl+Shift+Z")
    assert tab.doc.children_ids("flee")[-1] == new_id


def test_palette_drop_between_children_inserts(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    rects = tab.scene.layout.rects
    flee, retry = rects["flee"], rects["retry"]
    gap_x = (flee[0] + flee[2] + retry[0]) / 2
    assert drop_type(tab, "Sequence", scene_to_view(tab, gap_x, flee[1] + flee[3] / 2))
    ids = tab.doc.children_ids("root")
    assert ids[0] == "flee" and ids[2] == "retry" and tab.doc.node(ids[1]).type == "Sequence"


def test_drop_on_leaf_inserts_as_sibling_and_nowhere_is_refused(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    assert drop_type(tab, "Mock", node_point(tab, "scared", fx=0.1))
    assert tab.doc.children_ids("flee")[1:] == ["scared", "run"]
    assert not drop_type(tab, "Mock", scene_to_view(tab, 5000, 5000))
    assert len(tab.stack) == 1


def test_drag_node_onto_another_reparents_in_one_step(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    drag(tab, node_point(tab, "idle"), node_point(tab, "flee"))
    assert tab.doc.parent_id("idle") == "flee"
    assert tab.doc.children_ids("flee") == ["scared", "run", "idle"]
    assert len(tab.stack) == 1
    x, y, *_ = tab.scene.layout.rects["idle"]
    assert tab.scene.items_by_id["idle"].pos().x() == x
    keys(window, "Ctrl+Z")
    assert tab.doc.children_ids("root") == ["flee", "retry", "idle"]


def test_drag_reorders_among_siblings(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    drag(tab, node_point(tab, "idle"), node_point(tab, "flee", fx=0.02))
    # onto a composite means "last child", so drop into the gap left of 'flee' instead
    tab.stack.undo()
    rects = tab.scene.layout.rects
    flee = rects["flee"]
    drag(tab, node_point(tab, "idle"), scene_to_view(tab, flee[0] - 20, flee[1] + flee[3] / 2))
    assert tab.doc.children_ids("root") == ["idle", "flee", "retry"]


def test_drag_to_empty_space_sets_manual_position(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    before = tab.scene.layout.rects["idle"]
    start = node_point(tab, "idle")
    end = start + scene_to_view(tab, 300, 400) - scene_to_view(tab, 0, 0)
    drag(tab, start, end)
    pos = tab.doc.node("idle").ui["pos"]
    assert abs(pos[0] - (before[0] + 300)) <= 2 and abs(pos[1] - (before[1] + 400)) <= 2
    assert tab.scene.items_by_id["idle"].pos().x() == pos[0]
    assert len(tab.stack) == 1
    keys(window, "Ctrl+L")
    assert "pos" not in tab.doc.node("idle").ui


def test_reorder_with_shortcuts(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, "idle"))
    assert tab.selected() == ["idle"]
    keys(window, "Alt+Left")
    assert tab.doc.children_ids("root") == ["flee", "idle", "retry"]
    keys(window, "Alt+Left")
    assert tab.doc.children_ids("root") == ["idle", "flee", "retry"]
    keys(window, "Ctrl+Z")
    assert tab.doc.children_ids("root") == ["flee", "idle", "retry"]
    assert tab.scene.items_by_id["idle"].order == 2


def test_wrap_two_siblings_in_sequence(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, "retry"))
    click(tab, node_point(tab, "idle"), Qt.KeyboardModifier.ControlModifier)
    assert tab.selected() == ["retry", "idle"]
    keys(window, "Ctrl+G")
    wrapper = tab.doc.children_ids("root")[1]
    assert tab.doc.node(wrapper).type == "Sequence"
    assert tab.doc.children_ids(wrapper) == ["retry", "idle"]
    keys(window, "Ctrl+Z")
    assert tab.doc.children_ids("root") == ["flee", "retry", "idle"]
    assert wrapper not in tab.scene.items_by_id


def test_wrap_in_decorator_from_menu(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, "idle"))
    window.action_map["wrap_Cooldown"].trigger()
    wrapper = tab.doc.parent_id("idle")
    assert tab.doc.node(wrapper).type == "Cooldown" and tab.doc.parent_id(wrapper) == "root"


def test_rubber_band_selects_and_delete_key_removes(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    r1, r2 = tab.scene.layout.rects["scared"], tab.scene.layout.rects["run"]
    start = scene_to_view(tab, r1[0] - 10, r1[1] - 10)
    end = scene_to_view(tab, r2[0] + r2[2] / 2, r2[1] + r2[3] + 10)
    drag(tab, start, end)
    assert tab.selected() == ["scared", "run"]
    keys(window, "Delete")
    assert tab.doc.children_ids("flee") == []
    assert "scared" not in tab.scene.items_by_id
    keys(window, "Ctrl+Z")
    assert tab.doc.children_ids("flee") == ["scared", "run"]
    keys(window, "Ctrl+Y")
    assert tab.doc.children_ids("flee") == []


def test_root_is_never_deleted(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, "root"))
    keys(window, "Delete")
    assert tab.doc.root.id == "root" and len(tab.doc) == 7


def test_copy_paste_across_tabs_gets_unique_ids(window, tree_file, tmp_path) -> None:  # type: ignore[no-untyped-def]
    first = window.tab()
    click(first, node_point(first, "flee"))
    keys(window, "Ctrl+C")
    click(first, node_point(first, "root"))
    keys(window, "Ctrl+V")
    pasted = first.doc.children_ids("root")[-1]
    assert pasted == "flee_2" and first.doc.children_ids(pasted) == ["scared_2", "run_2"]
    ids = [n.id for n in first.doc.nodes()]
    assert len(ids) == len(set(ids))
    second = window.new_document()
    assert window.tab() is second
    click(second, node_point(second, "root"))
    keys(window, "Ctrl+V")
    assert second.doc.children_ids("root") == ["flee"]
    assert second.doc.children_ids("flee") == ["scared", "run"]
    assert second.selected() == ["flee"]
    click(second, node_point(second, "root"))
    keys(window, "Ctrl+V")
    assert second.doc.children_ids("root") == ["flee", "flee_2"]
    keys(window, "Ctrl+Z")
    assert second.doc.children_ids("root") == ["flee"]


def test_cut_and_duplicate(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, "idle"))
    keys(window, "Ctrl+D")
    assert tab.doc.children_ids("root") == ["flee", "retry", "idle", "idle_2"]
    click(tab, node_point(tab, "retry"))
    keys(window, "Ctrl+X")
    assert "retry" not in tab.doc and "try_it" not in tab.doc
    click(tab, node_point(tab, "flee"))
    keys(window, "Ctrl+V")
    assert tab.doc.children_ids("flee")[-1] == "retry"
    assert tab.doc.children_ids("retry") == ["try_it"]


def test_collapse_hides_subtree_and_search_reveals(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, "flee"))
    keys(window, "Ctrl+E")
    assert tab.doc.node("flee").ui["collapsed"] is True
    assert not tab.scene.items_by_id["scared"].isVisible()
    assert tab.scene.items_by_id["flee"].hidden_count == 2
    window.find_box.setText("run")
    QTest.keyClick(window.find_box, Qt.Key.Key_Return)
    assert tab.selected() == ["run"]
    assert tab.scene.items_by_id["run"].isVisible()
    assert "collapsed" not in tab.doc.node("flee").ui


def test_search_by_type_cycles_through_matches(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    hits = [tab.find_next("mock") for _ in range(5)]
    assert hits == ["scared", "run", "try_it", "idle", "scared"]


def test_left_right_layout_and_zoom_fit(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    window.action_map["left_right"].trigger()
    rects = tab.scene.layout.rects
    assert rects["flee"][0] > rects["root"][0] + rects["root"][2]
    assert tab.scene.items_by_id["flee"].pos().x() == rects["flee"][0]
    tab.view.set_zoom(3.0)
    window.action_map["fit"].trigger()
    assert tab.view.zoom <= 1.2
    visible = tab.view.mapToScene(tab.view.viewport().rect()).boundingRect()
    assert visible.contains(tab.scene.items_by_id["try_it"].sceneBoundingRect())


def test_incremental_layout_matches_a_fresh_layout(window) -> None:  # type: ignore[no-untyped-def]
    from btstudio.doc.commands import RenameNode, SetName, SetParam
    from btstudio.doc.layout import tidy_layout

    tab = window.tab()
    items = tab.scene.items_by_id

    def fresh() -> dict:  # type: ignore[type-arg]
        return tidy_layout(tab.doc.root, lambda n: items[n.id].size, tab.scene.orientation).rects

    steps = [
        lambda: tab.push(SetName("scared", "A much longer display name here")),
        lambda: tab.push(SetParam("idle", "statuses", ["RUNNING", "SUCCESS", "FAILED"])),
        lambda: drag(tab, node_point(tab, "idle"), node_point(tab, "flee")),
        lambda: tab.push(RenameNode("run", "sprint")),
        lambda: (tab.select(["flee"]), tab.toggle_collapse()),
        lambda: tab.push(SetName("sprint", "x" * 40)),  # hidden while collapsed
        lambda: (tab.select(["flee"]), tab.toggle_collapse()),
        lambda: tab.wrap_selected("Log"),
        tab.undo,
        tab.undo,
        tab.redo,
    ]
    for step in steps:
        step()
        assert tab.scene.layout.rects == fresh()


def test_arrow_keys_walk_the_tree(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, "root"))
    for key, expected in (
        (Qt.Key.Key_Down, "flee"),
        (Qt.Key.Key_Right, "retry"),
        (Qt.Key.Key_Down, "try_it"),
        (Qt.Key.Key_Up, "retry"),
        (Qt.Key.Key_Left, "flee"),
        (Qt.Key.Key_Left, "flee"),
    ):
        QTest.keyClick(tab.view, key)
        assert tab.selected() == [expected]


def test_f9_toggles_a_breakpoint_and_unwrap(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, "idle"))
    keys(window, "F9")  # a marker, not a node: the tree is unchanged
    assert tab.doc.parent_id("idle") == "root" and not tab.dirty
    assert tab.scene.items_by_id["idle"].breakpoint == "plain" and tab.selected() == ["idle"]
    keys(window, "F9")
    assert tab.scene.items_by_id["idle"].breakpoint is None
    click(tab, node_point(tab, "flee"))
    keys(window, "Ctrl+Shift+G")
    assert tab.doc.children_ids("root") == ["scared", "run", "retry", "idle"]
    assert tab.selected() == ["scared", "run"]
    keys(window, "Ctrl+Z")
    assert tab.doc.children_ids("root") == ["flee", "retry", "idle"]


def test_context_menu_offers_node_and_canvas_actions(window) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.menus import build_context_menu

    tab = window.tab()
    menu = build_context_menu(window, "flee")
    titles = [a.text() for a in menu.actions()]
    assert titles[0] == "Add Child" and "&Wrap In" in titles and "Toggle &Breakpoint" in titles
    add = menu.actions()[0].menu()
    categories = [a.text() for a in add.actions()]
    assert categories == list(tab.doc.registry.categories())
    composites = add.actions()[0].menu()
    tab.select(["flee"])
    next(a for a in composites.actions() if a.text() == "Loop").trigger()
    assert tab.doc.node(tab.doc.children_ids("flee")[-1]).type == "Loop"
    empty = [a.text() for a in build_context_menu(window, None).actions() if a.text()]
    assert empty[:2] == ["&Paste", "&Fit Tree"]


def test_middle_drag_pans_and_wheel_zooms(window) -> None:  # type: ignore[no-untyped-def]
    from PySide6.QtCore import QPoint, QPointF
    from PySide6.QtGui import QWheelEvent

    tab = window.tab()
    view = tab.view
    view.ensure_scene_rect()
    before = view.mapToScene(QPoint(0, 0))
    viewport = view.viewport()
    QTest.mousePress(
        viewport, Qt.MouseButton.MiddleButton, Qt.KeyboardModifier.NoModifier, QPoint(300, 300)
    )
    QTest.mouseMove(viewport, QPoint(340, 320))
    QTest.mouseMove(viewport, QPoint(380, 340))
    QTest.mouseRelease(
        viewport, Qt.MouseButton.MiddleButton, Qt.KeyboardModifier.NoModifier, QPoint(380, 340)
    )
    after = view.mapToScene(QPoint(0, 0))
    assert round((before.x() - after.x()) * view.zoom) == 80
    assert round((before.y() - after.y()) * view.zoom) == 40
    assert len(tab.stack) == 0 and tab.selected() == []
    zoom = view.zoom
    wheel = QWheelEvent(
        QPointF(200, 200),
        QPointF(view.mapToGlobal(QPoint(200, 200))),
        QPoint(0, 0),
        QPoint(0, 120),
        Qt.MouseButton.NoButton,
        Qt.KeyboardModifier.NoModifier,
        Qt.ScrollPhase.NoScrollPhase,
        False,
    )
    view.wheelEvent(wheel)
    assert abs(view.zoom / zoom - 1.15) < 1e-6


def test_debugger_statuses_colour_cards(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    tab.set_statuses({"root": "RUNNING", "flee": "FAILED"})
    items = tab.scene.items_by_id
    assert (items["root"].status, items["flee"].status, items["idle"].status) == (
        "RUNNING",
        "FAILED",
        None,
    )
    image = tab.view.grab().toImage()
    point = tab.view.mapFromScene(items["flee"].scenePos()) + QPointF(2, 30).toPoint()
    assert image.pixelColor(point).name() == "#e5534b"
    tab.set_statuses({})
    assert items["root"].status is None


def test_quick_add_searches_and_adds(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    click(tab, node_point(tab, "flee"))
    popup = window.quick_add_popup()
    assert popup is not None and popup.isVisible()
    QTest.keyClicks(popup.search, "cooldo")
    assert popup.visible_types() == ["Cooldown"]
    QTest.keyClick(popup.search, Qt.Key.Key_Return)
    new_id = tab.doc.children_ids("flee")[-1]
    assert tab.doc.node(new_id).type == "Cooldown" and not popup.isVisible()
    assert tab.doc.node(new_id).params == {"period": 1.0}  # required values pre-filled
    popup = window.quick_add_popup()
    QTest.keyClicks(popup.search, "mock")
    QTest.keyClick(popup.search, Qt.Key.Key_Escape)
    assert not popup.isVisible() and len(tab.stack) == 1


def test_comment_is_drawn_on_the_card(window) -> None:  # type: ignore[no-untyped-def]
    from btstudio.doc.commands import SetUi

    tab = window.tab()
    height = tab.scene.items_by_id["idle"].size[1]
    tab.push(SetUi("idle", "comment", "waits for food"))
    assert tab.scene.items_by_id["idle"].comment == "waits for food"
    assert tab.scene.items_by_id["idle"].size[1] == height + 15


def test_drop_onto_collapsed_node_expands_it_in_the_same_step(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    tab.select(["flee"])
    tab.toggle_collapse()
    assert not tab.scene.items_by_id["run"].isVisible()
    assert drop_type(tab, "Mock", node_point(tab, "flee"))
    new_id = tab.doc.children_ids("flee")[-1]
    assert "collapsed" not in tab.doc.node("flee").ui
    assert tab.scene.items_by_id[new_id].isVisible() and tab.selected() == [new_id]
    tab.undo()
    assert tab.doc.node("flee").ui["collapsed"] is True and new_id not in tab.doc


def test_double_click_selects_and_focuses_the_name(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    QTest.mouseDClick(
        tab.view.viewport(),
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
        node_point(tab, "retry"),
    )
    assert tab.selected() == ["retry"]
    assert window.inspector.node_id == "retry"
    QTest.qWait(50)
    assert window.focusWidget() is window.inspector.name_edit


def test_find_box_completes_ids_and_names(window) -> None:  # type: ignore[no-untyped-def]
    from btstudio.doc.commands import SetName

    tab = window.tab()
    words = window.find_model.stringList()
    assert "flee" in words and "Root" in words and "try_it" in words
    tab.push(SetName("idle", "Daydream"))
    tab.revalidate()  # the debounced refresh after an edit
    assert "Daydream" in window.find_model.stringList()
    window.find_completer.activated.emit("Daydream")
    assert tab.selected() == ["idle"]
