"""Snapshots (rewind/replay), timelines, running paths."""

from __future__ import annotations

import numpy as np
import pytest
from bt_support import M, N, build

from btstudio.bt import Status, TreeRunner
from btstudio.bt.timeline import Timeline

ROOT = N(
    "p",
    "PrioritySelector",
    N("c", "Cooldown", M("alarm", "FAILED", "FAILED", "SUCCESS", by="tick"), period=0.3),
    N(
        "r",
        "RandomSelector",
        M("x", "RUNNING", "SUCCESS"),
        M("y", "RUNNING", "RUNNING", "SUCCESS"),
        weights=[1.0, 2.0],
    ),
)


def _run(runner: TreeRunner, ticks: int) -> list[np.ndarray]:
    out = []
    for t in range(ticks):
        summary = runner.tick(0.1, agents=None if t % 3 else [0, 2])
        out.append(summary.node_status.copy())
        runner.ctx.rng.random()  # the run's generator is part of the snapshot
    return out


def test_restoring_a_snapshot_replays_the_run_exactly() -> None:
    runner = TreeRunner(build(ROOT), 4, seed=3)
    _run(runner, 4)
    snap = runner.snapshot()
    first = _run(runner, 8)
    runner.add_agents(1)
    runner.restore(snap)
    assert runner.agent_count == 4 and runner.tick_count == 4
    again = _run(runner, 8)
    assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))


def test_snapshot_refuses_other_trees() -> None:
    snap = TreeRunner(build(ROOT), 1).snapshot()
    with pytest.raises(ValueError):
        TreeRunner(build(ROOT), 1).restore(snap)


def test_timeline_keeps_the_last_ticks_per_agent_and_node() -> None:
    runner = TreeRunner(build(ROOT), 2)
    timeline = Timeline(runner, capacity=3)
    assert len(timeline) == 0 and timeline.agent(0)[0].shape == (0, 6)
    summaries = [runner.tick(0.1) for _ in range(5)]
    assert len(timeline) == 3
    assert timeline.ticks.tolist() == [3, 4, 5]
    assert timeline.times.tolist() == [0.3, 0.4, 0.5]
    # alarm fails at tick 1 (cooldown until 0.4), succeeds at tick 4, blocked at 5
    assert timeline.node("c", 0).tolist() == [Status.FAILED, Status.SUCCESS, Status.FAILED]
    assert timeline.node("alarm", 1).tolist() == [0, Status.SUCCESS, 0]
    status, aborted = timeline.agent(1)
    assert np.array_equal(status, np.stack([s.node_status[:, 1] for s in summaries[2:]]))
    assert np.array_equal(aborted, np.stack([s.aborted[:, 1] for s in summaries[2:]]))
    timeline.detach()
    runner.tick(0.1)
    assert timeline.ticks.tolist() == [3, 4, 5]


def test_running_path_is_the_active_branch() -> None:
    runner = TreeRunner(build(ROOT), 1, seed=0)
    runner.tick(0.1)
    path = runner.running_path(0)
    assert path[:2] == ["p", "r"] and path[2] in ("x", "y") and len(path) == 3
