"""Population handling: subsets, adding/removing/resetting agents, tick summaries."""

from __future__ import annotations

import numpy as np
import pytest
from bt_support import M, N, P, build, probe_registry

from btstudio.bt import Status, TreeRunner

ROOT = N("s", "Sequence", M("a", "SUCCESS"), M("b", "RUNNING", "RUNNING", "SUCCESS"))


def test_ticking_a_subset_leaves_the_others_untouched() -> None:
    runner = TreeRunner(build(ROOT), 3)
    runner.tick(agents=[0, 2])
    summary = runner.tick(agents=[2])
    assert summary.agents.tolist() == [2]
    assert summary.statuses.tolist() == [Status.RUNNING]
    assert summary.status_of(0) is None and summary.visited(0) == []
    assert summary.visited(2) == [("s", "RUNNING"), ("b", "RUNNING")]
    assert runner.tick(agents=[2]).statuses.tolist() == [Status.SUCCESS]
    # agent 0 is still at its second tick of b
    assert runner.tick(agents=[0]).visited(0) == [("s", "RUNNING"), ("b", "RUNNING")]
    assert runner.state.ticks.tolist() == [2, 0, 3]


def test_summary_arrays_cover_all_agents_and_nodes() -> None:
    runner = TreeRunner(build(ROOT), 2)
    summary = runner.tick()
    assert summary.node_status.shape == (3, 2) and summary.aborted.shape == (3, 2)
    assert summary.node_status[:, 1].tolist() == [Status.RUNNING, Status.SUCCESS, Status.RUNNING]
    assert (summary.tick, summary.time, summary.dt) == (1, 0.1, 0.1)


def test_time_is_rounded_tick_times() -> None:
    runner = TreeRunner(build(ROOT), 1)
    times = [runner.tick(0.1).time for _ in range(3)]
    assert times == [0.1, 0.2, 0.3]


def test_added_agents_start_fresh_and_removed_agents_vanish() -> None:
    runner = TreeRunner(build(ROOT), 2)
    runner.tick()
    new = runner.add_agents(2)
    assert new.tolist() == [2, 3]
    summary = runner.tick()
    assert summary.visited(0) == [("s", "RUNNING"), ("b", "RUNNING")]
    assert summary.visited(2) == [("s", "RUNNING"), ("a", "SUCCESS"), ("b", "RUNNING")]
    runner.remove_agents([0, 2])
    assert runner.agent_count == 2
    summary = runner.tick()  # old agent 1 (third tick: b succeeds), old agent 3 (second)
    assert summary.statuses.tolist() == [Status.SUCCESS, Status.RUNNING]
    assert runner.state.uids.tolist() == [1, 3]


def test_reset_agent_aborts_with_stop_hooks_and_starts_over() -> None:
    root = N("s", "Sequence", P("x", "SUCCESS"), P("y", "RUNNING"))
    log: list = []
    runner = TreeRunner(build(root, probe_registry()), 2, world=log)
    runner.tick()
    log.clear()
    runner.reset_agents([1])
    assert log == [("abort", "y", 1)]
    assert not runner.state.running[:, 1].any() and runner.state.running[:, 0].any()
    summary = runner.tick()
    assert summary.visited(1) == [("s", "RUNNING"), ("x", "SUCCESS"), ("y", "RUNNING")]
    assert summary.visited(0) == [("s", "RUNNING"), ("y", "RUNNING")]


def test_empty_subset_advances_the_clock_only() -> None:
    runner = TreeRunner(build(ROOT), 2)
    summary = runner.tick(agents=[])
    assert summary.tick == 1 and len(summary.statuses) == 0
    assert not summary.node_status.any()


def test_bad_arguments_are_refused() -> None:
    runner = TreeRunner(build(ROOT), 2)
    with pytest.raises(IndexError):
        runner.tick(agents=[5])
    with pytest.raises(ValueError):
        runner.tick(dt=0)
    assert runner.tick_count == 0
    with pytest.raises(ValueError):
        runner.add_agents(2, uids=[1])
    assert np.array_equal(runner.state.uids, [0, 1])
