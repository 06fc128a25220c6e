"""The view with the simulation on its own thread: frames flow, tools are queued."""

from __future__ import annotations

import numpy as np


def test_threaded_view_advances_the_run_and_queues_tools(threaded_panel, qtbot) -> None:  # type: ignore[no-untyped-def]
    view, source = threaded_panel.view, threaded_panel.view.source
    qtbot.waitUntil(lambda: view.loop.running, timeout=10000)
    qtbot.waitUntil(
        lambda: source.time > 0.2, timeout=60000
    )  # steps run on the worker (a cold kernel cache compiles first)
    qtbot.waitUntil(lambda: view._frame is not None, timeout=10000)
    assert view.loop.error is None
    view.pause()
    qtbot.wait(100)
    t = source.time
    view.step_once()
    qtbot.waitUntil(lambda: source.time > t, timeout=10000)
    assert np.isclose(source.time - t, source.dt)
    view.set_tool("feed")
    assert view.click(240, 135) is not None
    qtbot.waitUntil(lambda: any(e.type == "drop_food" for e in source.events), timeout=10000)
    assert source.world.food.alive_count > 0
    view.set_overlay("velocity", True)
    serial = view.loop.latest()[1].serial
    qtbot.waitUntil(lambda: view.loop.latest()[1].serial > serial, timeout=10000)
    frame = view.loop.latest()[1].frame
    assert frame is not None and frame.overlays is not None
    view.stop_simulation()
    assert not view.loop.running


def test_the_view_draws_without_the_scenery_cache_while_the_simulation_runs_flat_out(
    threaded_panel, qtbot
) -> None:  # type: ignore[no-untyped-def]
    view = threaded_panel.view
    qtbot.waitUntil(lambda: view.loop.running and view.paints > 0, timeout=60000)
    renderer = view.renderer
    assert renderer.cache_static  # Xvfb's window takes the cache's copy
    frames: list[tuple[bool, bool]] = []  # (drawn direct, a cached frame waits for its copy)
    render = renderer.render

    def spy(*args, **kwargs) -> None:  # type: ignore[no-untyped-def]
        render(*args, **kwargs)
        frames.append((bool(args[6]), renderer._pending is not None))

    renderer.render = spy
    view.set_speed(None)  # as fast as possible: saturated from now on
    qtbot.waitUntil(lambda: view.loop.saturated and len(frames) > 2, timeout=20000)
    count = len(frames)
    qtbot.waitUntil(lambda: len(frames) > count + 2, timeout=20000)
    assert frames[-1] == (True, False)  # direct, nothing left to copy
    view.stop_simulation()
