"""Live status on the canvas: the selected fish's statuses of this tick tint the cards
(unvisited ones dimmed, the path's edges highlighted, a legend); zoomed out the cards keep
a title and a minimap shows the whole tree; Fit Tree stays readable."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QPointF

from btstudio.bt.status import Status
from btstudio.ui.canvas.view import READABLE_ZOOM

ROOT = Path(__file__).resolve().parents[2]
THESIS = ROOT / "trees" / "community_fish.yaml"  # the default aquarium runs species trees


@pytest.fixture
def studio(make_window):  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource
    from btstudio.ui.debugger import install as install_debugger

    window = make_window()
    tab = window.open_file(ROOT / "trees" / "community_fish.yaml")
    src = SessionSource.from_files(tree=THESIS, seed=4, fish_count=6)  # for every species
    panel = install(window, src, threaded=False)
    panel.view.pause()
    dock = install_debugger(window, panel)
    dock.timer.stop()
    return window, tab, src, panel, dock


def _runner_statuses(src, fish: int) -> dict[str, str]:  # type: ignore[no-untyped-def]
    slot, agent = src.session.slot_of_fish(fish)
    column = slot.runner.last_summary.node_status[:, agent]
    return {n.id: Status(int(column[n.index])).name for n in slot.tree.nodes if column[n.index]}


def test_tinted_cards_for_the_selected_fish_match_the_runners_statuses(studio) -> None:  # type: ignore[no-untyped-def]
    window, tab, src, panel, dock = studio
    src.run(0.4)
    panel.view.select(2)
    for _ in range(3):
        src.session.step()
        dock.refresh()
        expected = _runner_statuses(src, 2)
        items = tab.scene.items_by_id
        shown = {i: item.status for i, item in items.items() if item.status}
        assert shown == expected
        assert {i for i, item in items.items() if item.dimmed} == set(items) - set(expected)
    assert tab.view.legend.isVisible()
    hot = tab.scene.edges.hot
    assert hot and {status for status, _seg in hot} <= set(expected.values())
    running = [i for i, s in expected.items() if s == "RUNNING"]
    assert ("RUNNING" in {s for s, _ in hot}) == (len(running) > 1)


def test_no_fish_no_tint(studio) -> None:  # type: ignore[no-untyped-def]
    window, tab, src, panel, dock = studio
    src.run(0.2)
    panel.view.select(1)
    dock.refresh()
    assert tab.scene.statuses
    panel.view.select(-1)
    dock.refresh()
    assert not tab.scene.statuses
    assert not any(item.dimmed or item.status for item in tab.scene.items_by_id.values())
    assert not tab.view.legend.isVisible()


def test_keep_running_leaf_in_view_scrolls_to_it(studio) -> None:  # type: ignore[no-untyped-def]
    window, tab, src, panel, dock = studio
    src.run(0.4)
    panel.view.select(0)
    tab.view.set_zoom(1.5)
    tab.view.centerOn(QPointF(-5000, -5000))
    window.action_map["follow_running"].setChecked(True)
    dock.refresh()
    statuses = _runner_statuses(src, 0)
    leaf = tab.show_running_leaf(statuses)
    assert leaf is not None
    visible = tab.view.mapToScene(tab.view.viewport().rect()).boundingRect()
    assert visible.intersects(tab.scene.items_by_id[leaf].sceneBoundingRect())


def test_fit_tree_keeps_the_default_tree_readable_and_the_minimap_shows_it_all(
    make_window, qtbot
) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    window.resize(1280, 800)
    tab = window.open_file(ROOT / "trees" / "community_fish.yaml")
    qtbot.waitUntil(lambda: tab.view.isVisible())
    window.action_map["fit"].trigger()
    assert tab.view.zoom >= READABLE_ZOOM - 1e-6
    minimap = tab.view.minimap
    minimap.refit()
    assert minimap.isVisible()  # the tree is bigger than the view at a readable zoom
    whole = minimap.tree_rect()
    shown = minimap.mapToScene(minimap.viewport().rect()).boundingRect()
    assert shown.adjusted(-2, -2, 2, 2).contains(whole)
    tab.view.fit_all()
    minimap.refit()
    assert not minimap.isVisible()  # everything is on screen: no minimap needed


def test_zoomed_out_cards_keep_their_title(make_window, qtbot) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    tab = window.open_file(ROOT / "trees" / "community_fish.yaml")
    qtbot.waitUntil(lambda: tab.view.isVisible())
    item = tab.scene.items_by_id["flee_threat"]
    tab.view.set_zoom(0.2)
    tab.view.centerOn(item)
    tab.view.minimap.hide()
    window.repaint()
    image = tab.view.viewport().grab().toImage()
    box = tab.view.mapFromScene(item.sceneBoundingRect()).boundingRect()
    body = box.adjusted(2, box.height() // 3, -2, -2)
    light = [
        (x, y)
        for x in range(body.left(), body.right())
        for y in range(body.top(), body.bottom())
        if image.pixelColor(x, y).lightness() > 140
    ]
    assert len(light) > 5  # the title's text pixels, not a flat dark block


def test_the_problem_badge_and_breakpoint_marker_lie_inside_the_repainted_area(window) -> None:  # type: ignore[no-untyped-def]
    from PySide6.QtCore import QRectF

    item = window.tab().scene.items_by_id["root"]
    width = item.size[0]
    bounds = item.boundingRect()
    assert bounds.contains(QRectF(width - 9, -7, 16, 16))  # the "!" badge
    assert bounds.contains(QRectF(-7, -7, 16, 16))  # the breakpoint dot
