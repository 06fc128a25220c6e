"""The fixed-rate clock of the aquarium view (no Qt, no GL)."""

from __future__ import annotations

import pytest

from btstudio.ui.aquarium.clock import SimClock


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
