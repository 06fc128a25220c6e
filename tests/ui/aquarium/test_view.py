"""The aquarium widget under Xvfb (GLX): it draws, and its tools act through the source."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QImage
from PySide6.QtTest import QTest

from btstudio.render.camera import project
from btstudio.ui.aquarium.panel import AquariumPanel
from btstudio.ui.aquarium.session_source import SessionSource

W, H = 800, 450


@pytest.fixture
def panel(qtbot):  # type: ignore[no-untyped-def]
    p = AquariumPanel(SessionSource.from_files(seed=4))
    qtbot.addWidget(p)
    p.view.setFixedSize(W, H)
    p.show()
    qtbot.waitExposed(p)
    p.view.pause()  # the tests drive time themselves
    p.view.set_preset("front")
    qtbot.waitUntil(lambda: p.view.renderer is not None, timeout=10000)
    return p


def _pixel(view, point: np.ndarray) -> QPoint:  # type: ignore[no-untyped-def]
    px, _ = project(
        np.asarray(point)[None],
        view.camera.view_projection(view.width(), view.height()),
        view.width(),
        view.height(),
    )
    return QPoint(int(round(px[0, 0])), int(round(px[0, 1])))


def test_view_draws_the_aquarium(panel) -> None:  # type: ignore[no-untyped-def]
    image = panel.view.grabFramebuffer().convertToFormat(QImage.Format.Format_RGB888)
    arr = np.frombuffer(image.constBits(), np.uint8, count=image.sizeInBytes())
    arr = arr.reshape(image.height(), image.bytesPerLine())[:, : image.width() * 3]
    assert arr.std() > 20
    tank_bottom = _pixel(panel.view, np.array([0.6, 0.03, 0.42]))
    y, x = tank_bottom.y(), tank_bottom.x()
    r, g, b = arr[y, 3 * x : 3 * x + 3].astype(int)
    assert r > b and g > b  # sand


def test_click_selects_the_fish_under_the_cursor(panel, qtbot) -> None:  # type: ignore[no-untyped-def]
    view = panel.view
    world = view.source.world
    frame = view.source.frame()
    order = np.argsort(-world.fish.position[:, 2])  # nearest the front glass first
    for index in order[:5]:
        joints = frame.fish.joints_of(int(index))
        point = _pixel(view, joints[len(joints) // 3])
        with qtbot.waitSignal(view.fishSelected, timeout=2000) as blocker:
            QTest.mouseClick(view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, point)
        if blocker.args[0] == int(index):
            break
    else:
        pytest.fail("no fish was selected by clicking on it")
    assert view.selected == int(index)
    assert "Selected fish" in panel.status.text()
    empty = _pixel(view, np.array([0.6, 0.49, 0.0]))  # top back edge, no fish
    QTest.mouseClick(view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(5, 5))
    assert view.selected is None and empty is not None


def test_feed_drops_food_where_clicked(panel) -> None:  # type: ignore[no-untyped-def]
    view = panel.view
    view.set_preset("top")
    view.set_tool("feed")
    target = np.array([0.35, 0.5, 0.15])
    QTest.mouseClick(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, _pixel(view, target)
    )
    view.step_once()
    food = view.source.world.food
    assert food.alive_count > 0
    xz = food.position[food.alive][:, [0, 2]]
    assert np.linalg.norm(xz.mean(axis=0) - target[[0, 2]]) < 0.02
    assert view.source.events[-1].type == "drop_food"


def test_tap_on_the_glass_makes_near_fish_flee(panel) -> None:  # type: ignore[no-untyped-def]
    view = panel.view
    source = view.source
    view.set_tool("tap")
    fish = int(np.argmax(source.world.fish.position[:, 2]))
    glass = source.world.fish.position[fish].copy()
    glass[2] = source.world.tank.depth
    calm = SessionSource.from_files(seed=4)
    QTest.mouseClick(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.ShiftModifier, _pixel(view, glass)
    )
    event = source.events[-1] if source.events else None
    view.step_once()
    event = source.events[-1]
    assert event.type == "tap" and event.strength == 2.0
    hit = np.asarray(event.point)
    assert hit[2] == pytest.approx(source.world.tank.depth)
    assert np.linalg.norm(hit[:2] - glass[:2]) < 0.01
    near = np.linalg.norm(calm.world.fish.position - hit, axis=1) < 0.3
    for _ in range(30):
        source.step()
    calm.run(31 * calm.dt)
    away_tap = np.linalg.norm(source.world.fish.position[near] - hit, axis=1).mean()
    away_calm = np.linalg.norm(calm.world.fish.position[near] - hit, axis=1).mean()
    assert away_tap > away_calm + 0.03


def test_camera_orbit_zoom_and_follow(panel, qtbot) -> None:  # type: ignore[no-untyped-def]
    view = panel.view
    yaw, distance = view.camera.yaw, view.camera.distance
    QTest.mousePress(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(400, 200)
    )
    for x in range(405, 480, 5):
        QTest.mouseMove(view, QPoint(x, 210))
    QTest.mouseRelease(
        view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, QPoint(480, 210)
    )
    assert view.camera.yaw != yaw and view.selected is None  # a drag orbits, it does not click
    view.camera.zoom(0.5)
    assert view.camera.distance == pytest.approx(distance * 0.5)
    view.select(3)
    view.follow(True)
    view.update()
    qtbot.waitUntil(
        lambda: np.linalg.norm(view.camera.target - view.source.frame().fish.joints_of(3)[0]) < 0.1,
        timeout=5000,
    )


def test_overlays_toggle_and_play_pause(panel, qtbot) -> None:  # type: ignore[no-untyped-def]
    view = panel.view
    view.select(0)
    panel.actions_by_name["overlay.velocity"].trigger()
    assert view.overlays == {"velocity"}
    view.update()
    qtbot.waitUntil(lambda: view.builder.batch is not None, timeout=5000)
    geo = view.builder.build(view.source.frame(view.selection(), 0), view.selection())
    assert len(geo.overlays) > 0
    panel.actions_by_name["play"].trigger()
    assert view.playing
    t = view.source.time
    qtbot.waitUntil(lambda: view.source.time > t, timeout=10000)
    panel.actions_by_name["play"].trigger()
    assert not view.playing
    panel.actions_by_name["fps"].trigger()
    assert view.show_fps and "fps" in view.stats_text()


def test_the_view_draws_the_overlay_lines_published_with_the_state(panel) -> None:  # type: ignore[no-untyped-def]
    view = panel.view
    view.select(0)
    view.set_overlay("velocity", True)
    view.set_overlay("forces", True)
    assert not view.grabFramebuffer().isNull()
    newest = view.loop.latest()[1]
    assert newest is not None and newest.overlays is not None
    lines = newest.overlays[0].segments
    assert len(lines) > 3 and view._geo is not None
    assert np.array_equal(view._geo.overlays.segments[: len(lines)], lines)
    assert view.builder.overlay_builds == 0  # drawn as published, not built again


def test_the_fps_readout_counts_frames_presented_not_frames_rendered(panel, qtbot) -> None:  # type: ignore[no-untyped-def]
    view = panel.view
    view.play()
    qtbot.waitUntil(lambda: view.presented >= 3, timeout=20000)
    view.pause()
    view.timer.stop()
    qtbot.wait(100)  # let an already scheduled swap land
    presented, paints = view.presented, view.paints
    for _ in range(3):
        view.grabFramebuffer()  # renders, but swaps nothing onto the screen
    assert view.paints == paints + 3 and view.presented == presented
    view.update()
    qtbot.waitUntil(lambda: view.presented > presented, timeout=20000)
    assert view.fps() > 0 and len(view.frame_times) == min(view.presented, 60)


def test_the_view_draws_fewer_frames_while_the_simulation_runs_flat_out(panel, qtbot) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.view import FRAME_MS, SATURATED_FRAME_MS

    view = panel.view
    view.set_speed(None)  # as fast as possible: the simulation gets the processor
    view.play()
    qtbot.waitUntil(lambda: view.timer.interval() == SATURATED_FRAME_MS, timeout=10000)
    assert view.loop.saturated
    view.pause()
    qtbot.waitUntil(lambda: view.timer.interval() == FRAME_MS, timeout=10000)
    assert not view.loop.saturated


def test_a_label_is_laid_out_once_and_drawn_above_its_fish(panel) -> None:  # type: ignore[no-untyped-def]
    view = panel.view
    view.select(0)
    plain = view.grabFramebuffer()
    view.set_overlay("labels", True)
    first, again = view.grabFramebuffer(), view.grabFramebuffer()
    assert len(view._labels) == 1 and view.label_sprites.painted == 1  # the same text: cached
    x, y, text = view._labels[0]
    assert text.startswith(view.source.describe_fish(0).split(" ")[1])  # species name
    for image in (first, again):  # the dark box just above the anchor, not below it
        above = [plain.pixelColor(int(x), int(y) - 12 + dy) for dy in range(3)]
        labelled = [image.pixelColor(int(x), int(y) - 12 + dy) for dy in range(3)]
        assert any(a != b for a, b in zip(above, labelled, strict=True))
        below = (int(x) - 60, int(y) + 30)
        assert image.pixelColor(*below) == plain.pixelColor(*below)


def test_the_copy_into_the_window_runs_while_steps_may_start(panel, qtbot) -> None:  # type: ignore[no-untyped-def]
    """The cached frame's copy into the window waits for the rasteriser: it is done after
    the frame's marker (``SimLoop.gui_frame``), so the simulation thread may step."""
    view = panel.view
    renderer = view.renderer
    assert renderer.cache_static  # Xvfb's window takes the copy
    seen: list[tuple[bool, bool]] = []
    finish = renderer.finish

    def spy() -> None:
        seen.append((renderer._pending is not None, view.loop._gui_idle.is_set()))
        finish()

    renderer.finish = spy
    paints = view.paints
    view.update()
    qtbot.waitUntil(lambda: view.paints > paints and bool(seen), timeout=5000)
    assert seen[-1] == (True, True)
    assert renderer._pending is None


def test_a_paused_view_draws_nothing_new_until_something_changes(threaded_panel, qtbot) -> None:  # type: ignore[no-untyped-def]
    view = threaded_panel.view
    qtbot.waitUntil(lambda: view.loop.running and view.paints > 2, timeout=20000)
    view.pause()
    qtbot.waitUntil(lambda: not view.loop.playing, timeout=5000)
    qtbot.wait(300)  # the last state published and blended in
    paints = view.paints
    qtbot.wait(400)  # ~25 timer ticks
    assert view.paints == paints
    serial = view.loop.serial
    view.step_once()  # a new state: drawn
    qtbot.waitUntil(lambda: view.loop.serial > serial and view.paints > paints, timeout=10000)
    paints = view.paints
    view.camera.orbit(10.0, 0.0)
    view.update()  # input repaints on its own
    qtbot.waitUntil(lambda: view.paints > paints, timeout=5000)
    view.stop_simulation()


def test_the_toolbar_shows_the_play_state_and_speed_whoever_asked(panel, qtbot) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.sim_loop import SPEEDS

    view, play = panel.view, panel.actions_by_name["play"]
    assert play.text() == "Play"  # the fixture paused the view (it said "Pause" before)
    view.set_speed(16.0)  # as the live bench does; the demo tour sets ×1
    assert panel.speed.currentText() == "×16"
    view.play()  # as the debugger's Continue and the demo tour do
    assert play.text() == "Pause"
    qtbot.waitUntil(lambda: view.loop.playing and view.loop.speed == 16.0, timeout=10000)
    panel.speed.setCurrentIndex(SPEEDS.index(4.0))  # the user picks ×4: asked once
    assert view.loop.speed == 4.0 or qtbot.waitUntil(lambda: view.loop.speed == 4.0) is None
    assert panel.speed.currentText() == "×4"
    play.trigger()  # pause, then play again, faster than the loop takes requests
    play.trigger()
    assert play.text() == "Pause"
    qtbot.waitUntil(lambda: view.loop.playing, timeout=10000)
    view.set_speed(None)
    assert panel.speed.currentText() == "as fast as possible"
