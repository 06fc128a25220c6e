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
        fled |= {i for i in np.flatnonzero(near) if actions[int(i)] == "flee_threat"}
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
    assert src.world.food.alive_count == 6


def test_studio_selection_highlights_running_nodes_and_edits_hot_reload(make_window) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install

    window = make_window()
    tab = window.open_file(ROOT / "trees" / "community_fish.yaml")
    assert tab is not None
    src = SessionSource.from_files(seed=4)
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
