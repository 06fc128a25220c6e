"""The built-in composites of FORMATS.md §2, evaluated for a whole population at once.

Each composite walks its children in order, ticking each child once with exactly the
agents that reach it this tick (an index array), so a tick costs O(visited nodes) numpy
operations whatever the population size. ERROR from a child ends the composite at once
with ERROR for that agent, and RUNNING children the agent leaves behind are aborted.
"""

from __future__ import annotations

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.context import TickContext
from btstudio.bt.node import AbortGen, Node, TickGen
from btstudio.bt.status import ERROR, FAILED, RUNNING, STATUS_DTYPE, SUCCESS


def _abort_left_behind(
    node: Node, ctx: TickContext, agents: IntArray, previous: np.ndarray, now: np.ndarray
) -> AbortGen:
    """Abort ``children[previous]`` for agents whose running child changed to ``now``."""
    lost = (previous >= 0) & (previous != now)
    if not lost.any():
        return
    for k in np.unique(previous[lost]):
        yield from node.children[int(k)].abort(ctx, agents[lost & (previous == k)])


class Sequence(Node):
    """Children in order; RUNNING returns at once and resumes there; FAILED at once."""

    STATE = (StateField("current", np.int32, 0),)

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        current = ctx.state.fields[self.index]["current"]
        cur = current[agents]
        out = np.full(len(agents), SUCCESS, dtype=STATUS_DTYPE)
        open_ = np.ones(len(agents), dtype=bool)
        for k, child in enumerate(self.children):
            pos = np.flatnonzero(open_ & (cur <= k))
            if len(pos) == 0:
                if not open_.any():
                    break
                continue
            st = yield from child.tick(ctx, agents[pos])
            done = st != SUCCESS
            if done.any():
                out[pos[done]] = st[done]
                open_[pos[done]] = False
                current[agents[pos[st == RUNNING]]] = k
        return out


class Loop(Node):
    """A Sequence that starts over after its last child; SUCCESS after ``count`` rounds."""

    STATE = (StateField("current", np.int32, 0), StateField("rounds", np.int64, 0))

    def setup(self) -> None:
        self.count: int | None = self.params.get("count")

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        fields = ctx.state.fields[self.index]
        current, rounds = fields["current"], fields["rounds"]
        cur = current[agents]
        out = np.full(len(agents), RUNNING, dtype=STATUS_DTYPE)
        open_ = np.ones(len(agents), dtype=bool)
        for k, child in enumerate(self.children):
            pos = np.flatnonzero(open_ & (cur <= k))
            if len(pos) == 0:
                if not open_.any():
                    break
                continue
            st = yield from child.tick(ctx, agents[pos])
            done = st != SUCCESS
            if done.any():
                out[pos[done]] = st[done]
                open_[pos[done]] = False
                current[agents[pos[st == RUNNING]]] = k
        if open_.any():  # a full round completed
            looped = agents[open_]
            rounds[looped] += 1
            current[looped] = 0
            if self.count is not None:
                out[open_] = np.where(rounds[looped] >= self.count, SUCCESS, RUNNING)
        return out


class PrioritySelector(Node):
    """Children in order until one succeeds or runs; ``resume`` or ``reevaluate`` mode."""

    STATE = (StateField("running_child", np.int32, -1),)

    def setup(self) -> None:
        self.resume = self.params.get("mode", "reevaluate") == "resume"

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        running_child = ctx.state.fields[self.index]["running_child"]
        previous = running_child[agents]
        out = np.full(len(agents), FAILED, dtype=STATUS_DTYPE)
        now = np.full(len(agents), -1, dtype=np.int32)
        open_ = np.ones(len(agents), dtype=bool)
        for k, child in enumerate(self.children):
            reach = (open_ & (previous <= k)) if self.resume else open_
            pos = np.flatnonzero(reach)
            if len(pos) == 0:
                if not open_.any():
                    break
                continue
            st = yield from child.tick(ctx, agents[pos])
            done = st != FAILED
            if done.any():
                out[pos[done]] = st[done]
                open_[pos[done]] = False
                now[pos[st == RUNNING]] = k
        yield from _abort_left_behind(self, ctx, agents, previous, now)
        running_child[agents] = now
        return out


class RandomSelector(Node):
    """Picks one child per agent (seeded, weighted, per-agent streams) and returns its
    status; a RUNNING pick is ticked again directly until it finishes."""

    STATE = (
        StateField("pick", np.int32, -1),
        StateField("draws", np.int64, 0, reset_on_start=False),
    )

    def setup(self) -> None:
        weights = self.params.get("weights") or [1.0] * len(self.children)
        self.cumulative = np.cumsum(np.asarray(weights, dtype=np.float64))

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        pick = ctx.state.fields[self.index]["pick"]
        if starting is not None:
            fresh = agents[starting]
            u = ctx.agent_uniform(self, fresh) * self.cumulative[-1]
            chosen = np.searchsorted(self.cumulative, u, side="right")
            pick[fresh] = np.minimum(chosen, len(self.children) - 1)
        picked = pick[agents]
        out = np.empty(len(agents), dtype=STATUS_DTYPE)
        for k, child in enumerate(self.children):
            sel = picked == k
            if sel.any():
                out[sel] = yield from child.tick(ctx, agents[sel])
        return out


class Concurrent(Node):
    """Every child every tick; FAILED once ``failure_threshold`` children failed."""

    def setup(self) -> None:
        self.threshold = int(self.params.get("failure_threshold", 1))

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        n = len(agents)
        failures = np.zeros(n, dtype=np.int32)
        any_running = np.zeros(n, dtype=bool)
        out = np.full(n, SUCCESS, dtype=STATUS_DTYPE)
        open_ = np.ones(n, dtype=bool)
        for child in self.children:
            pos = np.flatnonzero(open_)
            if len(pos) == 0:
                break
            st = yield from child.tick(ctx, agents[pos])
            err = st == ERROR
            if err.any():
                out[pos[err]] = ERROR
                open_[pos[err]] = False
            failed = pos[st == FAILED]
            if len(failed):
                failures[failed] += 1
                over = failed[failures[failed] >= self.threshold]
                out[over] = FAILED
                open_[over] = False
            any_running[pos[st == RUNNING]] = True
        closed = ~open_
        if closed.any():
            left = agents[closed]
            for child in self.children:
                yield from child.abort(ctx, left)
        out[open_ & any_running] = RUNNING
        return out
