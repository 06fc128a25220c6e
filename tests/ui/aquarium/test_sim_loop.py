"""The studio's loop: the simulation thread and the view never wait for each other, the
readout is measured from completed steps, skip ahead and time of day (pytest-qt, counters)."""

from __future__ import annotations

import sys
import threading
import time

import numpy as np
import pytest

from btstudio.render.frame import FrameInput
from btstudio.ui.aquarium.panel import AquariumPanel
from btstudio.ui.aquarium.session_source import SessionSource
from btstudio.ui.aquarium.sim_loop import SimLoop


class FakeClock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


class CostlySource:
    """A source whose every step costs ``cost`` seconds of the fake clock."""

    def __init__(self, clock: FakeClock, dt: float, cost: float) -> None:
        self.clock, self.dt, self.cost = clock, dt, cost
        self.tick = 0
        self.paused = False

    def step(self, debug: bool = False) -> None:
        self.clock.now += self.cost
        self.tick += 1

    def frame(self, selection: object = None, selected: object = None) -> FrameInput:
        return FrameInput(time=self.tick * self.dt)


def _drive(loop: SimLoop, clock: FakeClock, seconds: float, frame_s: float) -> None:
    end = clock.now + seconds
    while clock.now < end:
        clock.now += frame_s
        loop.iterate()


def test_the_readout_is_the_steps_actually_completed_not_the_speed_asked_for() -> None:
    clock = FakeClock()
    slow = CostlySource(clock, dt=0.1, cost=0.05)  # a step takes half its simulated time
    loop = SimLoop(slow, clock=clock)  # type: ignore[arg-type]
    loop.set_speed(16.0)
    _drive(loop, clock, 3.0, 0.01)
    stats = loop.stats()
    assert stats.steps == slow.tick > 0
    assert stats.rate == pytest.approx(stats.window_steps * slow.dt / stats.window_wall)
    assert stats.rate == pytest.approx(0.1 / (0.05 + 0.01 / 2), rel=0.15)  # ~1.8, not 16
    assert stats.behind and stats.dropped_s > 0
    assert stats.text() == f"{stats.rate:.2f}× real time · cannot keep up with ×16"
    easy = CostlySource(clock, dt=0.1, cost=0.0)
    loop = SimLoop(easy, clock=clock)  # type: ignore[arg-type]
    _drive(loop, clock, 3.0, 0.02)
    stats = loop.stats()
    assert stats.rate == pytest.approx(stats.window_steps * easy.dt / stats.window_wall)
    assert stats.rate == pytest.approx(1.0, rel=0.1) and not stats.behind  # ±1 step / window
    assert stats.text() == f"{stats.rate:.2f}× real time"
    loop.set_playing(False)
    ticks = easy.tick
    _drive(loop, clock, 1.0, 0.02)
    assert easy.tick == ticks and loop.stats().text().endswith("· paused")


def _threaded_panel(qtbot, source: SessionSource) -> AquariumPanel:  # type: ignore[no-untyped-def]
    panel = AquariumPanel(source, threaded=True)
    qtbot.addWidget(panel)
    panel.view.setFixedSize(480, 270)
    panel.show()
    qtbot.waitExposed(panel)
    qtbot.waitUntil(lambda: panel.view.loop.running, timeout=10000)
    return panel


def test_the_simulation_thread_runs_on_while_the_gui_thread_is_blocked(qtbot) -> None:  # type: ignore[no-untyped-def]
    source = SessionSource.from_files(seed=3, fish_count=8)
    panel = _threaded_panel(qtbot, source)
    loop = panel.view.loop
    loop.set_speed(None)  # as fast as possible
    qtbot.waitUntil(lambda: panel.view.paints > 0, timeout=20000)
    start, paints = source.tick, panel.view.paints
    # the GUI thread waits here without processing a single event (no paint can happen)
    assert loop.wait_for(lambda: source.tick >= start + 20, timeout=60.0)
    assert panel.view.paints == paints and source.tick >= start + 20
    assert loop.error is None
    panel.view.stop_simulation()


class GatedSource(SessionSource):
    """A session source whose next step waits for a gate (a step that takes long)."""

    def __init__(self, session: object) -> None:
        super().__init__(session)  # type: ignore[arg-type]
        self.gate = threading.Event()
        self.gate.set()
        self.in_step = threading.Event()

    def step(self, debug: bool = False) -> None:
        if not self.gate.is_set():
            self.in_step.set()
            self.gate.wait(60.0)
        super().step(debug)


def test_the_gui_thread_keeps_painting_while_a_step_runs(qtbot) -> None:  # type: ignore[no-untyped-def]
    source = GatedSource(SessionSource.from_files(seed=3, fish_count=8).session)
    panel = _threaded_panel(qtbot, source)
    view = panel.view
    source.gate.clear()
    qtbot.waitUntil(source.in_step.is_set, timeout=20000)
    tick, paints = source.tick, view.paints
    qtbot.waitUntil(lambda: view.paints >= paints + 5, timeout=20000)
    assert source.tick == tick  # the step is still running
    source.gate.set()
    qtbot.waitUntil(lambda: source.tick > tick, timeout=20000)
    view.stop_simulation()


def test_skip_ahead_lands_exactly_at_the_requested_time_then_the_view_resumes(qtbot) -> None:  # type: ignore[no-untyped-def]
    source = SessionSource.from_files(seed=5, fish_count=8)
    panel = _threaded_panel(qtbot, source)
    loop = panel.view.loop
    panel.view.pause()
    assert loop.wait_for(lambda: not loop.playing)
    tick, t = source.tick, source.time
    panel.skip_seconds.setValue(7)
    panel.actions_by_name["skip"].trigger()
    target = tick + round(7.0 / source.dt)
    assert loop.wait_for(lambda: (loop.latest()[1] or loop.latest()[0]).tick == target, 60.0)  # type: ignore[union-attr]
    newest = loop.latest()[1]
    assert newest is not None and newest.interval == 0.0  # the view snaps to it
    assert source.tick == target and source.time == pytest.approx(t + 7.0)
    assert newest.frame.time == pytest.approx(t + 7.0)
    assert loop.stats().skipping is None
    panel.view.play()
    assert loop.wait_for(lambda: source.tick > target, 30.0)  # the run goes on from there
    panel.view.stop_simulation()


def test_set_time_of_day_changes_the_light_and_the_fish_schedule(qtbot) -> None:  # type: ignore[no-untyped-def]
    source = SessionSource.from_files(seed=2, fish_count=12)
    panel = AquariumPanel(source)  # the loop in the view's thread: the test drives it
    qtbot.addWidget(panel)
    panel.view.pause()
    panel.hour.setValue(12.0)
    day = source.frame()
    assert source.hour == pytest.approx(12.0) and day.light == pytest.approx(1.0)

    def rest_ticks() -> int:
        return sum(source.session.stats.branch_ticks[s].get("rest", 0) for s in range(3))

    source.run(2.0)
    rest_by_day = rest_ticks()
    panel.hour.setValue(1.0)  # deep night: rest time for every diurnal species
    assert source.hour == pytest.approx(1.0)
    night = panel.view.loop.latest()[1]
    assert night is not None and night.frame.light < 0.2  # the view's state, republished
    source.run(2.0)
    assert rest_ticks() - rest_by_day > 0.5 * 60 * 12  # most fish-ticks now in "rest"
    assert np.isfinite(source.world.fish.position).all()


def test_no_step_starts_while_the_view_draws_a_frame(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """The worker waits between steps while the GUI thread is inside ``gui_frame`` (so the
    frame's GL calls do not each wait for the GIL), then runs on."""
    from btstudio.ui.aquarium import sim_loop

    monkeypatch.setattr(sim_loop, "GUI_WAIT_S", 60.0)  # no timeout: the gate alone decides
    monkeypatch.setattr(sim_loop, "SATURATED_WAIT_S", 60.0)
    source = CostlySource(FakeClock(), dt=0.01, cost=0.0)
    loop = SimLoop(source)  # type: ignore[arg-type]
    loop.set_speed(None)
    switch = sys.getswitchinterval()
    loop.start()
    assert sys.getswitchinterval() == min(switch, sim_loop.SWITCH_S)
    assert loop.wait_for(lambda: source.tick > 10, timeout=30.0)
    with loop.gui_frame():
        deadline = time.monotonic() + 30.0
        while loop.gui_waits == 0 and time.monotonic() < deadline:  # the worker is at the gate
            time.sleep(0.001)
        assert loop.gui_waits > 0
        held = source.tick
        time.sleep(0.3)
        assert source.tick == held
    assert loop.wait_for(lambda: source.tick > held + 10, timeout=30.0)
    loop.stop()
    assert sys.getswitchinterval() == switch and loop.error is None


def test_a_state_is_published_when_the_view_took_the_last_one_or_it_is_stale() -> None:
    """A view drawing fewer frames than there are batches of steps gets a copy per frame,
    not per batch; an untaken state is still replaced once it is STALE_S old."""
    clock = FakeClock()
    source = CostlySource(clock, dt=0.02, cost=0.001)
    loop = SimLoop(source, clock=clock)  # type: ignore[arg-type]
    loop.set_speed(1.0)
    loop.iterate()  # starts the loop's clock
    first = loop.publishes
    for _ in range(3):  # nobody reads: the steps run, no copies are made
        clock.now += 0.02
        loop.iterate()
    assert source.tick == 3 and loop.publishes == first
    newest = loop.latest()[1]  # the view takes the (old) state ...
    assert newest is not None and newest.tick == 0
    clock.now += 0.02
    loop.iterate()  # ... so the next batch is published
    assert loop.publishes == first + 1
    assert loop._latest is not None and loop._latest.tick == source.tick == 4  # not taken
    ticks = []
    for _ in range(8):  # untaken again: one more copy once the last is STALE_S old
        clock.now += 0.02
        loop.iterate()
        ticks.append(loop._latest.tick)  # type: ignore[union-attr]  # without taking it
    assert loop.publishes == first + 2
    assert ticks[0] == 4 and ticks[-1] > 4


def test_a_state_carries_the_overlay_lines_of_its_selection() -> None:
    """The overlays are built with the state (on the simulation's thread in the studio),
    for the selection it was published with; drawing it builds none."""
    from btstudio.render.overlays import OverlaySelection, build_overlays
    from btstudio.render.scene import SceneBuilder

    source = SessionSource.from_files(seed=2, fish_count=6)
    loop = SimLoop(source)
    source.step(debug=True)
    selection = OverlaySelection(frozenset({"velocity", "forces", "radar"}), "selected")
    loop.selection, loop.selected = selection, 0
    loop.republish()
    newest = loop.latest()[1]
    assert newest is not None and newest.selection == selection and newest.overlays is not None
    lines, labels = build_overlays(newest.frame, selection)
    assert len(lines) > 20
    assert np.array_equal(newest.overlays[0].segments, lines.segments)
    builder = SceneBuilder()
    geo = builder.build(newest.frame, selection, newest.overlays)
    assert builder.overlay_builds == 0
    assert np.array_equal(geo.overlays.segments[: len(lines)], lines.segments)
    loop.selection = None
    loop.republish()
    plain = loop.latest()[1]
    assert plain is not None and plain.overlays is None and plain.selection is None


def test_flat_out_a_step_waits_for_the_view_only_briefly() -> None:
    """As fast as possible, a frame holds the worker back at most ``SATURATED_WAIT_S``
    per step: steps go on while the GUI thread stays inside ``gui_frame``."""
    source = CostlySource(FakeClock(), dt=0.01, cost=0.0)
    loop = SimLoop(source)  # type: ignore[arg-type]
    loop.set_speed(None)
    loop.start()
    try:
        assert loop.wait_for(lambda: source.tick > 10, timeout=30.0)
        with loop.gui_frame():
            held = source.tick
            time.sleep(0.3)
            assert source.tick > held + 3 and loop.gui_waits > 3
    finally:
        loop.stop()
