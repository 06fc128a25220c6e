"""The debugger dock on the live session: a Breakpoint pauses the aquarium and the dock
shows where; Step node and Continue drive the run; a timeline click colours the canvas."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QAction, QKeySequence

from btstudio.doc.tree_data import NodeData
from btstudio.doc.tree_file import load_tree, save_tree
from btstudio.engine.node_types import make_registry

ROOT = Path(__file__).resolve().parents[3]


def _press(window, key: str) -> None:  # type: ignore[no-untyped-def]
    """Trigger the one action of the window bound to the shortcut ``key``."""
    bound = [a for a in window.findChildren(QAction) if a.shortcut() == QKeySequence(key)]
    assert len(bound) == 1, f"{key}: {[a.text() for a in bound]}"
    bound[0].trigger()


@pytest.fixture
def bp_tree(tmp_path: Path) -> Path:
    """community_fish with its Flee branch behind ``Breakpoint bp (agent == 2)``."""
    tree = load_tree(ROOT / "trees" / "community_fish.yaml", make_registry())
    flee = tree.root.children[0]
    tree.root.children[0] = NodeData(
        "bp", "Breakpoint", params={"condition": "agent == 2"}, children=[flee]
    )
    path = tmp_path / "community_fish.yaml"
    save_tree(path, tree)
    return path


@pytest.fixture
def studio(make_window, bp_tree: Path):  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource
    from btstudio.ui.debugger import install as install_debugger

    window = make_window()
    tab = window.open_file(bp_tree)
    src = SessionSource.from_files(tree=bp_tree, seed=4, fish_count=6)
    panel = install(window, src, threaded=False)
    panel.view.pause()  # the test steps the run itself
    dock = install_debugger(window, panel)
    assert dock is not None and window.debugger_dock is dock
    dock.timer.stop()
    return window, tab, src, panel, dock


def test_a_breakpoint_pauses_the_live_session_and_the_dock_shows_where(studio) -> None:  # type: ignore[no-untyped-def]
    window, tab, src, panel, dock = studio
    assert window.bottom.pages["debugger"] is dock
    src.step()
    assert src.paused
    t = src.time
    panel.view.step_once()  # the view no longer steps while the debugger holds the run
    panel.view.play()
    panel.view.grab()
    assert src.time == t and src.paused
    panel.view.pause()
    dock.refresh()
    assert dock.location_label.text() == "<b>paused</b> · community_fish › bp (breakpoint) · fish 2"
    assert window.selected_fish == 2
    assert tab.selected() == ["bp"]
    assert dock.continue_action.isEnabled() and not dock.pause_action.isEnabled()


def test_step_node_and_continue_drive_the_run(studio) -> None:  # type: ignore[no-untyped-def]
    window, tab, src, panel, dock = studio
    src.step()
    dock.refresh()
    for _ in range(3):  # flee entered, panic_check entered, panic_check returned
        dock.step_node()
    assert "panic_check (returned)" in dock.location_label.text()
    assert tab.selected() == ["panic_check"]
    assert tab.scene.items_by_id["panic_check"].status == "FAILED"
    assert src.session.tick == 0
    dock.resume()
    assert not src.paused and src.session.tick == 1
    assert dock.location_label.text() == "running · tick 1"
    src.step()  # the next tick stops at the breakpoint again
    dock.refresh()
    assert "bp (breakpoint)" in dock.location_label.text()
    dock.break_box.setChecked(False)
    dock.resume()
    for _ in range(5):
        src.step()
    assert not src.paused and src.session.tick == 7


def test_clicking_a_tick_in_the_timeline_shows_its_statuses_on_the_canvas(studio, qtbot) -> None:  # type: ignore[no-untyped-def]
    window, tab, src, panel, dock = studio
    dock.break_box.setChecked(False)
    for _ in range(10):
        src.step()
    panel.view.select(3)
    dock.refresh()
    snap = dock.snapshot
    assert snap is not None and snap.fish == 3 and len(snap.ticks) == 10
    dock.resize(700, 500)
    dock.show()
    timeline = dock.timeline
    timeline.resize(600, timeline.minimumHeight())
    x = int(timeline.column_x(4))
    qtbot.mouseClick(timeline, Qt.MouseButton.LeftButton, pos=QPoint(x, 20))
    assert dock.pinned == 4 and timeline.picked == 4
    # rows: Needs, bp, Flee, Panicking? (header 16 px, rows 16 px)
    assert timeline.describe_at(x, 16 + 3 * 16 + 5) == "Panicking? · tick 5: FAILED"
    slot, agent = src.session.slot_of_fish(3)
    row = dock.debugger.timelines["community_fish"].agent(agent)[0][4]
    expected = {n.id: n for n in slot.tree.nodes if row[n.index]}
    shown = {nid: item.status for nid, item in tab.scene.items_by_id.items() if item.status}
    assert set(shown) == set(expected) and shown["root"] in ("RUNNING", "SUCCESS")
    assert shown["panic_check"] == "FAILED"
    assert np.array_equal(snap.history[4], row)
    dock.show_live()
    assert dock.pinned is None and not dock.live_action.isEnabled()
    assert len(timeline.labels) == len(slot.tree.nodes)
    dock.visited_box.setChecked(True)  # rows only for the nodes fish 3 ran in these ticks
    visited = [n for n in slot.tree.nodes if snap.history[:, n.index].any()]
    assert len(timeline.labels) == len(visited) < len(slot.tree.nodes)
    assert timeline.history.shape == (10, len(visited)) and timeline.history.all(axis=0).any()


def test_f9_sets_a_breakpoint_without_touching_the_tree_and_the_fish_stop_there(
    make_window, qtbot, tmp_path: Path
) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource
    from btstudio.ui.breakpoints import sidecar_path
    from btstudio.ui.debugger import install as install_debugger

    path = tmp_path / "community_fish.yaml"
    path.write_bytes((ROOT / "trees" / "community_fish.yaml").read_bytes())
    before = path.read_bytes()
    window = make_window()
    tab = window.open_file(path)
    src = SessionSource.from_files(tree=path, seed=4, fish_count=6)
    panel = install(window, src, threaded=False)
    panel.view.pause()
    dock = install_debugger(window, panel)
    assert dock is not None
    dock.timer.stop()
    window.breakpoints.attach(src, panel.view.run_on_source)
    window.breakpoints.timer.stop()
    src.step()
    assert not src.paused
    tab.select(["panic_check"])
    _press(window, "F9")
    assert not tab.dirty and tab.stack.can_undo() is False  # the document is untouched
    assert all(n.type != "Breakpoint" for n in tab.doc.nodes())
    assert path.read_bytes() == before  # the tree file's bytes are unchanged
    assert "panic_check" in sidecar_path(path).read_text(encoding="utf-8")
    assert tab.scene.items_by_id["panic_check"].breakpoint == "plain"
    assert dock.breakpoint_list.rows() == [("community_fish › panic_check", "any", "")]
    src.step()
    assert src.paused
    dock.refresh()
    loc = dock.debugger.location
    assert loc is not None and (loc.node_id, loc.kind) == ("panic_check", "entered")
    assert tab.selected() == ["panic_check"] and window.selected_fish == loc.fish[0]
    assert len(dock.snapshot.ticks) >= 1  # no reload: the timeline was kept
    _press(window, "F11")  # Step node
    loc = dock.debugger.location
    assert loc is not None and loc.node_id is not None and loc.kind in ("returned", "entered")
    _press(window, "F5")  # Continue
    assert not src.paused and src.session.tick == 2


def test_the_threaded_live_run_stops_while_paused_and_goes_on_after_continue(
    make_window, bp_tree: Path, qtbot
) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource
    from btstudio.ui.debugger import install as install_debugger

    window = make_window()
    window.open_file(bp_tree)
    src = SessionSource.from_files(tree=bp_tree, seed=4, fish_count=6)
    panel = install(window, src, threaded=True)
    dock = install_debugger(window, panel)
    assert dock is not None
    panel.view.setFixedSize(320, 200)
    panel.view.play()
    qtbot.waitUntil(lambda: panel.view.loop.running, timeout=10000)
    qtbot.waitUntil(lambda: "bp (breakpoint)" in dock.location_label.text(), timeout=20000)
    tick = src.session.tick
    qtbot.wait(300)
    assert src.session.tick == tick and src.paused  # the worker does not step while paused
    dock.break_box.setChecked(False)
    dock.resume()
    qtbot.waitUntil(lambda: src.session.tick > tick + 2, timeout=20000)
    qtbot.waitUntil(lambda: dock.location_label.text().startswith("running"), timeout=10000)
    assert panel.view.loop.error is None
    panel.view.stop_simulation()
