"""The view on the engine session: frames, tools through user events, studio wiring."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtTest import QTest

from btstudio.render.camera import preset, project
from btstudio.render.overlays import OverlaySelection
from btstudio.ui.aquarium.session_source import SessionSource

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="module")
def source() -> SessionSource:
    src = SessionSource.from_files(seed=6)
    src.run(0.5)
    return src


def test_frame_shows_every_fish_with_the_sessions_poses(source: SessionSource) -> None:
    frame = source.frame()
    assert frame.fish.count == source.world.fish.n
    for g in frame.fish.groups:
        pose = source.session.pose_of_species(g.species)
        assert pose is not None and np.array_equal(g.joints, pose.joints)
    assert {s.name for s in frame.species} == set(source.world.species_names())


def test_labels_name_the_running_action_and_needs(source: SessionSource) -> None:
    frame = source.frame(OverlaySelection(frozenset({"labels", "forces"}), "all"), 0)
    assert frame.overlays is not None and frame.overlays.labels is not None
    label = frame.overlays.labels[0]
    action = source.session.action_of(0)
    assert label.startswith(f"neon_tetra #0: {action}")
    assert "hunger" in label and "stress" in label and "fatigue" in label
    assert frame.overlays.forces  # from the steering debug record


def test_running_path_starts_at_the_root(source: SessionSource) -> None:
    path = source.running_path(0)
    assert path[0] == "root" and source.session.action_of(0) in path


def test_tap_through_the_engine_makes_near_fish_flee() -> None:
    calm, tapped = SessionSource.from_files(seed=8), SessionSource.from_files(seed=8)
    fish = int(np.argmax(tapped.world.fish.position[:, 2]))
    point = tapped.world.fish.position[fish].copy()
    point[2] = tapped.world.tank.depth
    near = np.linalg.norm(tapped.world.fish.position - point, axis=1) < 0.2
    tapped.tap_glass(point, 2.0)
    assert tapped.events[-1].type == "tap"
    fled = set()
    for _ in range(20):
        calm.step()
        tapped.step()
        actions = tapped.session.actions()
        fled |= {i for i in np.flatnonzero(near) if actions[int(i)] == "flee/flee_threat"}
    assert fled, "no fish near the tap ran the flee action"
    d_calm = np.linalg.norm(calm.world.fish.position[near] - point, axis=1).mean()
    d_tap = np.linalg.norm(tapped.world.fish.position[near] - point, axis=1).mean()
    assert d_tap > d_calm


def test_feed_click_is_a_recorded_session_event(qtbot) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import AquariumPanel

    src = SessionSource.from_files(seed=2)
    panel = AquariumPanel(src)
    qtbot.addWidget(panel)
    panel.view.setFixedSize(640, 360)
    panel.show()
    qtbot.waitExposed(panel)
    view = panel.view
    view.pause()
    view.set_preset("top")
    view.set_tool("feed")
    target = np.array([0.8, 0.5, 0.3])
    px, _ = project(target[None], view.camera.view_projection(640, 360), 640, 360)
    QTest.mouseClick(
        view,
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
        QPoint(int(px[0, 0]), int(px[0, 1])),
    )
    event = src.events[-1]
    assert event.type == "drop_food"
    assert np.linalg.norm(np.array(event.point)[[0, 2]] - target[[0, 2]]) < 0.01
    assert src.world.food.alive_count == 5  # the engine's default drop


def test_studio_selection_highlights_running_nodes_and_edits_hot_reload(make_window) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install

    window = make_window()
    tab = window.open_file(ROOT / "trees" / "community_fish.yaml")
    assert tab is not None
    src = SessionSource.from_files(tree=ROOT / "trees" / "community_fish.yaml", seed=4)
    src.run(0.3)
    panel = install(window, src, threaded=False)
    assert window.fish_source is src
    panel.view.select(0)
    assert window.selected_fish == 0
    running = set(src.running_path(0))
    assert running and running <= set(tab.doc.ids())
    assert panel.link.reload_now()  # the front document is the tree the fish run
    assert panel.link.reloads == ["community_fish"]
    assert src.session.trees["community_fish"].data.root.id == tab.doc.root.id
    preset("front", src.tank_size)


def test_frame_groups_every_fish_by_species_with_their_joint_counts() -> None:
    src = SessionSource.from_files(seed=5)
    src.step()
    frame = src.frame()
    world = src.world
    assert frame.fish.count == world.fish.n
    assert np.array_equal(frame.fish.species, world.fish.species)
    counts = {world.species_names()[g.species]: g.joints.shape[1] for g in frame.fish.groups}
    assert counts["kuhli_loach"] == 11 and counts["neon_tetra"] == 8  # 10 and 7 segments
    assert [d.kind for d in frame.decorations].count("plant") == 3
    assert frame.overlays is None


def test_asking_for_overlays_does_not_change_the_run() -> None:
    a, b = SessionSource.from_files(seed=9), SessionSource.from_files(seed=9)
    selection = OverlaySelection(frozenset({"forces", "radar", "bender", "labels"}), "all")
    for _ in range(5):
        a.step()
        b.step()
        b.frame(selection, 0)  # computes a steering debug record for the current state
    assert np.array_equal(a.world.fish.position, b.world.fish.position)
    assert np.array_equal(a.session.fish_world.needs.hunger, b.session.fish_world.needs.hunger)


def test_tools_are_recorded_events_that_replay_identically() -> None:
    from btstudio.engine.session import Session

    a = SessionSource.from_files(seed=11)
    a.step()
    a.drop_food(np.array([0.4, 0.5, 0.2]))
    a.step()
    a.tap_glass(np.array([0.6, 0.25, 0.45]), 2.0)
    for _ in range(10):
        a.step()
    assert [(e.type, e.tick) for e in a.events] == [("drop_food", 1), ("tap", 2)]
    b = Session.from_files(seed=11, events=list(a.events))
    b.run(12 * b.world.dt)
    assert np.array_equal(a.world.fish.position, b.world.fish.position)
    assert np.array_equal(a.world.food.position, b.world.food.position)


def test_dropped_food_is_drawn_sinking_to_the_sand() -> None:
    src = SessionSource.from_files(seed=12, steering_only=True)  # nobody eats it
    src.drop_food(np.array([0.9, 0.5, 0.3]), 3)
    src.step()
    top = src.frame().food
    assert len(top) == 3 and np.all(top[:, 1] > 0.4)
    src.run(20.0)
    settled = src.frame().food
    assert len(settled) >= 1 and np.all(settled[:, 1] < top[:, 1].min())


def test_a_broken_tree_starts_steering_only_and_says_why(tmp_path: Path, qtbot) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import AquariumPanel

    bad = tmp_path / "community_fish.yaml"
    bad.write_text("btstudio: tree/1\nname: community_fish\nroot: {id: r, type: Nope}\n")
    with pytest.raises(Exception):  # noqa: B017 - without fallback the error is raised
        SessionSource.from_files(tree=bad)
    src = SessionSource.from_files(tree=bad, seed=3, fallback=True)
    assert src.session.steering_only and src.session.trees == {}
    assert src.problem is not None
    assert src.problem.startswith("behaviour trees not running: ")
    assert "community_fish.yaml:3" in src.problem and "Nope" in src.problem
    before = src.world.fish.position.copy()
    src.run(0.5)
    assert not np.array_equal(before, src.world.fish.position)  # the fish still swim
    assert src.running_path(0) == []
    panel = AquariumPanel(src)
    qtbot.addWidget(panel)
    panel.show()
    qtbot.waitExposed(panel)
    assert panel.problem.isVisible() and panel.problem.text() == src.problem
    good = AquariumPanel(SessionSource.from_files(seed=3, fish_count=4))
    qtbot.addWidget(good)
    assert good.problem.text() == "" and good.view.source.problem is None
