"""The studio's time travel: the scrubber seeks the live session, Shift+F10 steps back,
the fish inspector shows the engine's values, Save Recording writes a replayable file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtTest import QTest

from btstudio.engine.recording import load_recording
from btstudio.engine.replay import Replayer, session_from_recording
from btstudio.engine.state_hash import state_hash

ROOT = Path(__file__).resolve().parents[2]
THESIS = ROOT / "trees" / "community_fish.yaml"  # the default aquarium runs species trees


def _press(window, key: str) -> None:  # type: ignore[no-untyped-def]
    bound = [a for a in window.findChildren(QAction) if a.shortcut() == QKeySequence(key)]
    assert len(bound) == 1, f"{key}: {[a.text() for a in bound]}"
    bound[0].trigger()


@pytest.fixture
def studio(make_window):  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource
    from btstudio.ui.debugger import install as install_debugger
    from btstudio.ui.timetravel import install as install_time_travel

    window = make_window()
    window.open_file(ROOT / "trees" / "community_fish.yaml")
    src = SessionSource.from_files(tree=THESIS, seed=4, fish_count=8)  # for every species
    panel = install(window, src, threaded=False)
    panel.view.pause()  # the test steps the run itself
    dock = install_debugger(window, panel)
    dock.timer.stop()
    travel = install_time_travel(window, panel)
    assert travel is not None
    travel.timer.stop()
    return window, src, travel


def test_scrubbing_shows_the_tick_and_step_back_round_trips(studio) -> None:  # type: ignore[no-untyped-def]
    window, src, travel = studio
    session = src.session
    hashes = {}
    for _ in range(40):
        src.step()
        hashes[session.tick] = state_hash(session)
    travel.refresh()
    panel = window.bottom.pages["timetravel"]
    assert panel.scrubber.head == 40 and "tick 40" in panel.label.text()
    scrubber = panel.scrubber
    scrubber.resize(600, 34)
    x = int(scrubber.x_of(13))
    QTest.mouseClick(scrubber, Qt.MouseButton.LeftButton, pos=QPoint(x, 17))
    assert session.tick == 13 and state_hash(session) == hashes[13]
    assert src.paused  # held at the shown tick
    _press(window, "Shift+F10")
    assert session.tick == 12 and state_hash(session) == hashes[12]
    travel.replay_from_here()
    for _ in range(28):
        session.step()
    assert session.tick == 40 and state_hash(session) == hashes[40]
    travel.refresh()
    assert "live" in panel.label.text()


def test_the_fish_inspector_shows_the_engine_values(studio) -> None:  # type: ignore[no-untyped-def]
    window, src, travel = studio
    for _ in range(15):
        src.step(debug=True)
    window.select_fish(3)
    travel.refresh()
    inspector = window.side.pages["fish"]
    sections = {
        inspector.tree.topLevelItem(i).text(0): inspector.tree.topLevelItem(i)
        for i in range(inspector.tree.topLevelItemCount())
    }
    needs = {
        sections["Needs"].child(i).text(0): sections["Needs"].child(i).text(1)
        for i in range(sections["Needs"].childCount())
    }
    hunger = src.session.fish_world.needs.hunger[3]
    assert needs["hunger"] == f"{hunger:.3f}"
    action = sections["Action"].child(0).text(1)
    assert action == src.session.action_of(3)
    ticks, values = inspector.curves["hunger"].getData()
    assert ticks[-1] == 15
    assert values[-1] == pytest.approx(np.float32(hunger))
    assert inspector.cursors[0].value() == 15


def test_save_recording_replays_to_the_same_state(studio, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.timetravel import save_recording

    window, src, travel = studio
    session = src.session
    for _ in range(10):
        src.step()
    src.drop_food(np.array([0.4, 0.3, 0.2]))
    for _ in range(10):
        src.step()
    end = state_hash(session)
    path = tmp_path / "studio.btrec"
    assert save_recording(window, travel, str(path))
    rec = load_recording(path)
    assert rec.ticks == 20 and [e.tick for e in rec.events] == [10]
    replay = session_from_recording(rec)
    replayer = Replayer(replay, rec)
    for _ in range(rec.ticks):
        replayer.step()
    assert state_hash(replay) == end


@pytest.fixture
def log_studio(make_window, tmp_path: Path):  # type: ignore[no-untyped-def]
    from btstudio.doc.tree_data import NodeData
    from btstudio.doc.tree_file import load_tree, save_tree
    from btstudio.engine.node_types import make_registry
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource
    from btstudio.ui.timetravel import install as install_time_travel

    tree = load_tree(ROOT / "trees" / "community_fish.yaml", make_registry())
    first = tree.root.children[0]
    tree.root.children[0] = NodeData(
        "flee_log",
        "Log",
        params={"level": "warning", "message": "flee checked", "when": "tick"},
        children=[first],
    )
    path = tmp_path / "community_fish.yaml"
    save_tree(path, tree)
    window = make_window()
    tab = window.open_file(path)
    src = SessionSource.from_files(tree=path, seed=4, fish_count=5)
    panel = install(window, src, threaded=False)
    panel.view.pause()
    travel = install_time_travel(window, panel)
    assert travel is not None
    travel.timer.stop()
    return window, tab, src, travel


def test_the_log_panel_filters_and_clicks_through(log_studio) -> None:  # type: ignore[no-untyped-def]
    window, tab, src, travel = log_studio
    for _ in range(6):
        src.step()
    travel.refresh()
    log = window.bottom.pages["log"]
    assert log.count.text() == "30 of 30 records"
    assert {e.node for e in log.shown} == {"flee_log"} and {e.level for e in log.shown} == {
        "warning"
    }
    log.fish_filter.setText("3")
    assert len(log.shown) == 6 and {e.fish for e in log.shown} == {3}
    assert [e.tick for e in log.shown] == [1, 2, 3, 4, 5, 6]
    log.text_filter.setText("no such text")
    assert log.shown == [] and log.count.text() == "0 of 30 records"
    log.text_filter.setText("flee")
    log.level_filter.setCurrentText("warning")
    assert len(log.shown) == 6
    log.open_row(1)  # fish 3 at tick 2
    assert src.session.tick == 2 and window.selected_fish == 3
    assert tab.scene.selected_ids() == ["flee_log"]
    # the replayed ticks are not logged twice
    travel.replay_from_here()
    for _ in range(4):
        src.session.step()
    travel.refresh()
    log.fish_filter.setText("")
    log.text_filter.setText("")
    assert log.count.text() == "30 of 30 records"


def test_the_population_view_counts_the_fish_in_every_node(studio) -> None:  # type: ignore[no-untyped-def]
    window, src, travel = studio
    for _ in range(12):
        src.step()
    window.time_travel_panel.population_box.setChecked(True)
    assert window.action_map["population_view"].isChecked()
    travel.refresh()
    view = window.population_view
    slot = src.session.trees["community_fish"]
    root = slot.tree.root
    badges = view.badges
    assert badges[root.id].count == badges[root.id].total == len(slot.fish) == 8
    status = slot.runner.last_summary.node_status
    for node in slot.tree.nodes:
        if node.id in badges:
            assert badges[node.id].count == int((status[node.index] != 0).sum())
    # the root's children partition nothing, but every fish ends in exactly one running
    # or last-visited leaf: the leaves' counts cover the population
    leaves = [n for n in slot.tree.nodes if not n.children and n.id in badges]
    assert sum(badges[n.id].count for n in leaves) >= len(slot.fish)
    branch = root.children[-1]
    members = badges[branch.id].members
    assert members and all(slot.fish.tolist().count(f) == 1 for f in members)
    menu = badges[branch.id].fish_menu()
    assert [a.data() for a in menu.actions()] == members
    badges[branch.id].choose(members[0])
    assert window.selected_fish == members[0]
    assert 0 < badges[root.id].heat <= 1.0
    window.action_map["population_view"].setChecked(False)
    assert view.badges == {}


def test_open_recording_scrubs_the_recorded_run(studio, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    from btstudio.engine.replay import Recorder, read_sources
    from btstudio.engine.session import Session
    from btstudio.ui.timetravel import open_recording

    window, src, travel = studio
    recorded = Session.from_files(seed=6, fish_count=7)
    recorder = Recorder(recorded, read_sources(), every=20)
    hashes = {}
    for _ in range(45):
        recorder.step()
        hashes[recorded.tick] = state_hash(recorded)
    path = tmp_path / "other.btrec"
    recorder.recording().save(path)
    assert open_recording(window, travel, str(path))
    assert src.session is travel.machine.session and src.world.fish.n == 7
    assert src.paused and src.session.tick == 0
    travel.refresh()
    panel = window.bottom.pages["timetravel"]
    assert panel.scrubber.head == 45 and "recording" in panel.branches.itemText(0)
    travel.seek(44)
    assert src.session.tick == 44 and state_hash(src.session) == hashes[44]
    bad = tmp_path / "bad.btrec"
    bad.write_text("not a zip")
    assert not open_recording(window, travel, str(bad))
    assert window.statusBar().currentMessage().startswith(f"{bad}:0:0: not a recording")


def test_a_recording_opens_at_its_focus_tick(studio, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    """A scenario failure's recording (``focus``) opens where it failed, saying why."""
    from btstudio.engine.replay import Recorder, read_sources
    from btstudio.engine.session import Session
    from btstudio.ui.timetravel import open_recording

    window, src, travel = studio
    recorded = Session.from_files(seed=2, fish_count=5)
    recorder = Recorder(recorded, read_sources(), every=20)
    hashes = {}
    for _ in range(40):
        recorder.step()
        hashes[recorded.tick] = state_hash(recorded)
    rec = recorder.recording()
    rec.focus_tick, rec.focus_note = 33, "FAIL demo: all fish count == 99"
    path = tmp_path / "focus.btrec"
    rec.save(path)
    assert open_recording(window, travel, str(path))
    assert src.session.tick == 33 and state_hash(src.session) == hashes[33]
    message = window.statusBar().currentMessage()
    assert message == f"recording opened at tick 33: {path} — FAIL demo: all fish count == 99"
    assert open_recording(window, travel, str(path), at_tick=12)
    assert src.session.tick == 12 and state_hash(src.session) == hashes[12]
