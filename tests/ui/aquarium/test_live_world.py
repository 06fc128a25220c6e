"""The live aquarium driver and the fixed-rate clock (no Qt, no GL)."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.render.overlays import OverlaySelection
from btstudio.ui.aquarium.clock import SimClock
from btstudio.ui.aquarium.live_world import LiveAquarium


@pytest.fixture(scope="module")
def live() -> LiveAquarium:
    return LiveAquarium(seed=5)


def test_clock_runs_fixed_steps_independent_of_frame_rate() -> None:
    fast, slow = SimClock(0.1), SimClock(0.1)
    fast_steps = sum(fast.steps_for(0.01) for _ in range(100))  # 100 frames of 10 ms
    slow_steps = sum(slow.steps_for(0.25) for _ in range(4))  # 4 frames of 250 ms
    assert fast_steps == 10 and slow_steps == 10
    half = SimClock(0.1, speed=0.5)
    assert sum(half.steps_for(0.05) for _ in range(40)) == 10
    paused = SimClock(0.1, playing=False)
    assert paused.steps_for(1.0) == 0


def test_clock_budget_drops_backlog_instead_of_freezing() -> None:
    clock = SimClock(0.01, max_steps_per_frame=5)
    assert clock.steps_for(0.4) == 5
    assert clock.steps_for(0.0) == 0  # the backlog was dropped
    assert clock.realtime_ratio == pytest.approx(0.05 / 0.4)


def test_frame_has_every_fish_grouped_by_species_with_their_joint_counts(
    live: LiveAquarium,
) -> None:
    frame = live.frame()
    assert frame.fish.count == live.world.fish.n
    assert np.array_equal(frame.fish.species, live.world.fish.species)
    counts = {live.world.species_names()[g.species]: g.joints.shape[1] for g in frame.fish.groups}
    assert counts["kuhli_loach"] == 11 and counts["neon_tetra"] == 8  # 10 and 7 segments
    for g in frame.fish.groups:
        assert np.allclose(g.joints[:, 0], live.world.fish.position[g.fish], atol=0.02)
    assert [d.kind for d in frame.decorations].count("plant") == 3
    assert frame.overlays is None


def test_overlay_data_comes_from_the_steering_debug_record(live: LiveAquarium) -> None:
    live.step(debug=True)
    sel = OverlaySelection(frozenset({"forces", "radar", "feelers", "bender", "labels"}), "all")
    frame = live.frame(sel, selected=0)
    o = frame.overlays
    assert o is not None and o.count == live.world.fish.n
    assert np.allclose(o.combined_force, live.last_debug.combined)
    assert "cohesion" in o.radar or "separation" in o.radar
    assert o.feeler_tips.shape == (live.world.fish.n, 1, 3)
    assert o.support_points is not None and o.support_counts[0] >= 1
    assert o.labels is not None and o.labels[0].startswith("neon_tetra #0")


def test_asking_for_overlays_does_not_change_the_run() -> None:
    a, b = LiveAquarium(seed=9), LiveAquarium(seed=9)
    for _ in range(5):
        a.step()
        b.step()
        b.last_debug = None
        b.frame(OverlaySelection(frozenset({"forces"}), "all"), 0)
    assert np.array_equal(a.world.fish.position, b.world.fish.position)


def test_food_and_taps_are_recorded_and_replay_identically() -> None:
    a = LiveAquarium(seed=11)
    a.step()
    a.drop_food(np.array([0.4, 0.5, 0.2]))
    a.step()
    a.tap_glass(np.array([0.6, 0.25, 0.45]), 2.0)
    for _ in range(10):
        a.step()
    assert [e.kind for e in a.events] == ["food", "tap"]
    assert a.world.food.alive_count == 6
    b = LiveAquarium(seed=11)
    b.replay(a.events, 12)
    assert np.array_equal(a.world.fish.position, b.world.fish.position)
    assert np.array_equal(a.world.food.position, b.world.food.position)


def test_tap_makes_near_fish_flee_from_it() -> None:
    calm, tapped = LiveAquarium(seed=2), LiveAquarium(seed=2)
    point = tapped.world.fish.position[0].copy()
    point[2] = tapped.world.tank.depth  # on the front glass in front of fish 0
    near = np.linalg.norm(tapped.world.fish.position - point, axis=1) < 0.3
    tapped.tap_glass(point, 1.5)
    for _ in range(30):
        calm.step()
        tapped.step()
    d_calm = np.linalg.norm(calm.world.fish.position[near] - point, axis=1).mean()
    d_tap = np.linalg.norm(tapped.world.fish.position[near] - point, axis=1).mean()
    assert d_tap > d_calm + 0.03


def test_dropped_food_is_drawn_sinking_to_the_sand() -> None:
    live = LiveAquarium(seed=12)
    live.drop_food(np.array([0.9, 0.5, 0.3]), 3)
    live.step()
    top = live.frame().food
    assert len(top) == 3 and np.all(top[:, 1] > 0.4)
    live.run(20.0)
    settled = live.frame().food
    assert len(settled) >= 1 and np.all(settled[:, 1] < top[:, 1].min())
