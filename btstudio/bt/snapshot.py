"""Snapshots of a runner: rewind and replay for the debugger.

A :class:`RunnerSnapshot` copies what ticking changes in a :class:`TreeRunner`: the
per-agent arrays, the clock and the run's random generator state. Restoring it and
ticking with the same inputs repeats the run exactly (the world, owned by the engine, is
snapshotted there). Snapshots belong to the tree they were taken from.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from btstudio.bt.runner import TreeRunner
    from btstudio.bt.tree import Tree


@dataclass(frozen=True)
class RunnerSnapshot:
    """The evolving part of a runner at one moment."""

    tree: Tree
    time: float
    tick_count: int
    running: np.ndarray
    uids: np.ndarray
    ticks: np.ndarray
    fields: tuple[dict[str, np.ndarray], ...]
    next_uid: int
    rng_state: dict[str, Any]

    @classmethod
    def take(cls, runner: TreeRunner) -> RunnerSnapshot:
        state = runner.state
        return cls(
            tree=runner.tree,
            time=runner.time,
            tick_count=runner.tick_count,
            running=state.running.copy(),
            uids=state.uids.copy(),
            ticks=state.ticks.copy(),
            fields=tuple({k: v.copy() for k, v in f.items()} for f in state.fields),
            next_uid=state._next_uid,
            rng_state=dict(runner.ctx.rng.bit_generator.state),
        )

    def restore(self, runner: TreeRunner) -> None:
        if runner.tree is not self.tree:
            raise ValueError("this snapshot was taken from another tree")
        state = runner.state
        state.running = self.running.copy()
        state.uids = self.uids.copy()
        state.ticks = self.ticks.copy()
        state.fields = [{k: v.copy() for k, v in f.items()} for f in self.fields]
        state.count = len(self.uids)
        state._next_uid = self.next_uid
        runner.ctx.rng.bit_generator.state = self.rng_state
        runner.time, runner.tick_count = self.time, self.tick_count
        runner.last_summary = None
