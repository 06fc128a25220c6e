"""The built-in composites of FORMATS.md §2, evaluated for a whole population at once.

Each composite walks its children in order, ticking each child once with exactly the
agents that reach it this tick (an index array), so a tick costs O(visited nodes) numpy
operations whatever the population size. ERROR from a child ends the composite at once
with ERROR for that agent, and RUNNING children the agent leaves behind are aborted.

The loops keep ``pos`` (positions into ``agents`` still going, in order) and an
``alive`` mask; they use the status lookup tables and ``count_nonzero`` rather than
ufunc comparisons, which keeps small populations (one agent in ``trace``) cheap.

Each ``update`` has a quiet twin in :mod:`btstudio.bt.quiet` (the tick while nobody
listens): change both; ``tests/bt/test_bt_quiet.py`` holds them equal.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.builtin import COMPOSITES, builtin
from btstudio.bt.context import TIME_EPSILON, TickContext
from btstudio.bt.node import AbortGen, Node, TickGen
from btstudio.bt.status import (
    ERROR,
    FAILED,
    IS_ERROR,
    IS_FAILED,
    IS_RUNNING,
    NOT_FAILED,
    NOT_SUCCESS,
    RUNNING,
    SUCCESS,
    all_true,
    count_true,
    filled,
    nobody,
    positions,
    zeros,
)
from btstudio.registry import NodeKind, NodeSpec, ParamSpec, ParamType

_TRUE = np.ones(1, dtype=bool)
_FALSE = np.zeros(1, dtype=bool)
_TRUE.flags.writeable = False
_FALSE.flags.writeable = False


_SUCCESS_1, _FAILED_1 = filled(1, SUCCESS), filled(1, FAILED)  # read-only one-agent answers
_SUCCESS_1.flags.writeable = _FAILED_1.flags.writeable = False
_MIN, _MAX = np.minimum.reduce, np.maximum.reduce  # without ndarray.min's Python wrapper


def _bounds(values: np.ndarray) -> tuple[int, int]:
    """Smallest and largest entry (the common all-zero case without a reduction; small
    arrays as a list, cheaper than two ufunc reductions)."""
    if len(values) == 1:
        v = int(values[0])
        return v, v
    if not count_true(values):
        return 0, 0
    if len(values) <= 64:
        listed = values.tolist()
        return min(listed), max(listed)
    return int(_MIN(values)), int(_MAX(values))


def _abort_left_behind(
    node: Node, ctx: TickContext, agents: IntArray, previous: np.ndarray, now: np.ndarray
) -> AbortGen:
    """Abort ``children[previous]`` for agents whose running child changed to ``now``."""
    changed = previous != now
    if not count_true(changed):
        return
    groups = set(previous[changed].tolist())
    for k in sorted(groups):
        if k < 0:
            continue
        sel = changed if len(groups) == 1 else changed & (previous == k)
        yield from node.children[k].abort(ctx, agents[sel])


def _run_in_order(
    node: Node,
    ctx: TickContext,
    agents: IntArray,
    start_at: np.ndarray,
    stop_table: np.ndarray,
    out: np.ndarray,
    running_at: np.ndarray | None,
) -> TickGen:
    """Tick children in order; agent *i* joins at child ``start_at[i]`` and leaves at the
    first status in ``stop_table`` (recorded in ``out``; child index of a RUNNING stop in
    ``running_at``). Returns the mask of agents that never stopped."""
    n = len(agents)
    if n == 1:  # the same rules, scalar (checked against the vector path by the tests)
        for k in range(int(start_at[0]), len(node.children)):
            st = yield from node.children[k].tick(ctx, agents)
            status = int(st[0])
            if stop_table[status]:
                out[0] = status
                if running_at is not None and status == RUNNING:
                    running_at[0] = k
                return _FALSE
        return _TRUE
    low, high = _bounds(start_at)
    children = node.children
    pos = positions(n)  # positions (into agents) still going, in order (read-only)
    alive: np.ndarray | None = None  # made at the first stop; None: pos is all of them
    for k in range(low, len(children)):
        if k >= high:
            reach = pos
            sub = agents if alive is None else agents[pos]
        else:
            reach = pos[start_at[pos] <= k]
            if not len(reach):
                continue
            sub = agents[reach]
        st = yield from children[k].tick(ctx, sub)
        stop = stop_table[st]
        stops = count_true(stop)
        if not stops:
            continue
        if stops == n and alive is None:  # everybody stops at once, here (reach: all)
            out[:] = st
            if running_at is not None:
                running = IS_RUNNING[st]
                if count_true(running):
                    running_at[running] = k
            return nobody(n)
        if stops == len(st):
            stopped, stopped_st = reach, st
        else:
            stopped, stopped_st = reach[stop], st[stop]
        out[stopped] = stopped_st
        if running_at is not None:
            running = IS_RUNNING[stopped_st]
            if count_true(running):
                running_at[stopped[running]] = k
        if alive is None:
            alive = all_true(n)
        alive[stopped] = False
        if stops == len(pos):  # everybody left
            return alive
        pos = pos[alive[pos]]
    return all_true(n) if alive is None else alive


def _every_needs_reevaluate(
    params: Mapping[str, Any], child_count: int
) -> list[tuple[str | None, str]]:
    if params.get("every", 0.0) > 0 and params.get("mode") == "resume":
        return [
            (
                "every",
                f"'every' ({params['every']:g}) needs mode: reevaluate; a resume selector "
                "always resumes its running child",
            )
        ]
    return []


def _weights_match_children(
    params: Mapping[str, Any], child_count: int
) -> list[tuple[str | None, str]]:
    weights = params.get("weights")
    if weights is None:
        return []
    problems: list[tuple[str | None, str]] = []
    if len(weights) != child_count:
        problems.append(
            ("weights", f"'weights' needs one entry per child ({child_count}), got {len(weights)}")
        )
    elif sum(weights) <= 0:
        problems.append(("weights", "'weights' must not all be zero"))
    return problems


def _threshold_fits_children(
    params: Mapping[str, Any], child_count: int
) -> list[tuple[str | None, str]]:
    if params["failure_threshold"] > child_count:
        return [
            (
                "failure_threshold",
                f"'failure_threshold' ({params['failure_threshold']}) exceeds the number of "
                f"children ({child_count})",
            )
        ]
    return []


@builtin(
    NodeSpec(
        "Sequence",
        NodeKind.COMPOSITE,
        COMPOSITES,
        "Ticks children in order; fails at the first failure.",
        "RUNNING is returned at once and the next tick resumes at that child; SUCCESS when "
        "every child succeeded; FAILED at once when a child fails (then it restarts at the "
        "first child).",
    )
)
class Sequence(Node):
    """Children in order; RUNNING returns at once and resumes there; FAILED at once."""

    uses_starting = False

    STATE = (StateField("current", np.intp, 0),)

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        current = ctx.state.fields[self.index]["current"]
        if len(agents) == 1:  # the same rules on scalars
            agent = agents[0]
            for k in range(int(current[agent]), len(self.children)):
                st = yield from self.children[k].tick(ctx, agents)
                status = st[0]
                if status != SUCCESS:
                    if status == RUNNING:
                        current[agent] = k
                    return st
            return _SUCCESS_1
        cur = current[agents]
        out = filled(len(agents), SUCCESS)
        running_at = cur.copy()
        yield from _run_in_order(self, ctx, agents, cur, NOT_SUCCESS, out, running_at)
        current[agents] = running_at
        return out


@builtin(
    NodeSpec(
        "Loop",
        NodeKind.COMPOSITE,
        COMPOSITES,
        "A sequence that starts over after its last child.",
        "When the last child succeeds it returns RUNNING and restarts at the first child "
        "next tick; FAILED when a child fails; with `count`, SUCCESS after that many full "
        "iterations.",
        (ParamSpec("count", ParamType.INT, "iterations before SUCCESS (none: forever)", None, 1),),
        key_params=("count",),
    )
)
class Loop(Node):
    """A Sequence that starts over after its last child; SUCCESS after ``count`` rounds."""

    uses_starting = False

    STATE = (StateField("current", np.intp, 0), StateField("rounds", np.int64, 0))

    def setup(self) -> None:
        self.count: int | None = self.params.get("count")

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        fields = ctx.state.fields[self.index]
        current, rounds = fields["current"], fields["rounds"]
        cur = current[agents]
        out = filled(len(agents), RUNNING)
        running_at = cur.copy()
        alive = yield from _run_in_order(self, ctx, agents, cur, NOT_SUCCESS, out, running_at)
        if count_true(alive):  # a full round completed
            running_at[alive] = 0
            looped = agents[alive]
            done = rounds[looped] + 1
            rounds[looped] = done
            if self.count is not None:
                out[alive] = np.where(done >= self.count, SUCCESS, RUNNING)
        current[agents] = running_at
        return out


@builtin(
    NodeSpec(
        "PrioritySelector",
        NodeKind.COMPOSITE,
        COMPOSITES,
        "Ticks children in order until one succeeds or runs.",
        "Returns the first child's SUCCESS or RUNNING; FAILED if all fail. `reevaluate` "
        "starts at the first child every tick and aborts a previously running child that "
        "is not running again; `resume` returns straight to the running child. With "
        "`every` > 0 (reevaluate only) a full evaluation happens at most every `every` "
        "seconds while a child is RUNNING; the ticks in between resume at that child "
        "(interval re-planning: put urgent guards above such a selector).",
        (
            ParamSpec(
                "mode",
                ParamType.ENUM,
                "reevaluate: restart at the first child each tick; resume: go back to the "
                "running child",
                default="reevaluate",
                choices=("reevaluate", "resume"),
            ),
            ParamSpec(
                "every",
                ParamType.DURATION,
                "interval re-planning (reevaluate only): after a full evaluation, resume the "
                "running child for this many seconds of simulation time (0: every tick)",
                default=0.0,
            ),
        ),
        key_params=("mode",),
        check=_every_needs_reevaluate,
    )
)
class PrioritySelector(Node):
    """Children in order until one succeeds or runs; ``resume`` or ``reevaluate`` mode.

    With ``every`` > 0 (reevaluate only) the thesis's interval re-planning: a tick that
    starts at the first child is a full evaluation at time t0 (kept in ``planned_at``);
    until t0 + ``every`` the ticks resume at the RUNNING child as ``resume`` does; the
    first tick at or after it, and any tick when the node starts or has no RUNNING
    child, is a full evaluation again.
    """

    uses_starting = False

    STATE = (
        StateField("running_child", np.intp, -1),
        StateField("planned_at", np.float64, -np.inf),
    )

    def setup(self) -> None:
        self.resume = self.params.get("mode", "reevaluate") == "resume"
        self.every = 0.0 if self.resume else float(self.params.get("every") or 0.0)
        # by running child (index -1: none, the last entry): whether there is one
        self._has_child = np.ones(len(self.children) + 1, dtype=bool)
        self._has_child[-1] = False

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        running_child = ctx.state.fields[self.index]["running_child"]
        if len(agents) == 1:
            return (yield from self._update_one(ctx, agents, running_child))
        previous = running_child[agents]
        n = len(agents)
        out = filled(n, FAILED)
        now = filled(n, -1)
        if self.resume:
            start_at = np.maximum(previous, 0)
        elif self.every > 0:
            start_at = self._plan(ctx, agents, previous)
        else:
            start_at = zeros(n)
        yield from _run_in_order(self, ctx, agents, start_at, NOT_FAILED, out, now)
        yield from _abort_left_behind(self, ctx, agents, previous, now)
        running_child[agents] = now
        return out

    def _update_one(self, ctx: TickContext, agents: IntArray, running_child: np.ndarray) -> TickGen:
        """:meth:`update` for one agent, on scalars (the property tests compare the two)."""
        agent = agents[0]
        previous = int(running_child[agent])
        first = 0
        if self.resume:
            first = max(previous, 0)
        elif self.every > 0:
            planned_at = ctx.state.fields[self.index]["planned_at"]
            if previous >= 0 and planned_at[agent] > ctx.time + TIME_EPSILON - self.every:
                first = previous
            else:
                planned_at[agent] = ctx.time
        result, now = _FAILED_1, -1
        for k in range(first, len(self.children)):
            st = yield from self.children[k].tick(ctx, agents)
            status = st[0]
            if status != FAILED:
                result = st
                if status == RUNNING:
                    now = k
                break
        if previous >= 0 and previous != now:
            yield from self.children[previous].abort(ctx, agents)
        running_child[agent] = now
        return result

    def _plan(self, ctx: TickContext, agents: IntArray, previous: np.ndarray) -> np.ndarray:
        """Where each agent starts under ``every``: its RUNNING child while its last full
        evaluation is recent, else the first child (a full evaluation, stamped now)."""
        planned_at = ctx.state.fields[self.index]["planned_at"]
        due = ctx.time + TIME_EPSILON - self.every  # full evaluation when planned_at <= due
        keep = self._has_child[previous]  # previous >= 0: a table, not a ufunc on a scalar
        keep &= planned_at[agents] > due
        if count_true(keep) == len(agents):
            return previous
        drop = ~keep
        planned_at[agents[drop]] = ctx.time
        start_at = previous.copy()
        start_at[drop] = 0
        return start_at


@builtin(
    NodeSpec(
        "RandomSelector",
        NodeKind.COMPOSITE,
        COMPOSITES,
        "Picks one child at random (seeded, weighted).",
        "Returns the picked child's status; while it is RUNNING it is ticked again "
        "directly, without a new pick.",
        (
            ParamSpec(
                "weights",
                ParamType.FLOAT_LIST,
                "relative chance of each child (none: equal)",
                None,
                0.0,
            ),
        ),
        key_params=("weights",),
        check=_weights_match_children,
    )
)
class RandomSelector(Node):
    """Picks one child per agent (seeded, weighted, per-agent streams) and returns its
    status; a RUNNING pick is ticked again directly until it finishes."""

    STATE = (
        StateField("pick", np.intp, -1),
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
        low, high = _bounds(picked)
        if low == high:
            return (yield from self.children[low].tick(ctx, agents))
        out = np.empty(len(agents), dtype=np.intp)
        for k in range(low, high + 1):
            sel = picked == k
            if count_true(sel):
                out[sel] = yield from self.children[k].tick(ctx, agents[sel])
        return out


@builtin(
    NodeSpec(
        "Concurrent",
        NodeKind.COMPOSITE,
        COMPOSITES,
        "Ticks every child every tick.",
        "FAILED as soon as `failure_threshold` children failed this tick (running ones are "
        "aborted); else RUNNING if any child runs; else SUCCESS. Put guard conditions first.",
        (
            ParamSpec(
                "failure_threshold",
                ParamType.INT,
                "how many failed children fail the node",
                1,
                1,
            ),
        ),
        key_params=("failure_threshold",),
        check=_threshold_fits_children,
    )
)
class Concurrent(Node):
    """Every child every tick; FAILED once ``failure_threshold`` children failed."""

    uses_starting = False

    def setup(self) -> None:
        self.threshold = int(self.params.get("failure_threshold", 1))

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        n = len(agents)
        failures = np.zeros(n, dtype=np.intp) if self.threshold > 1 else None
        any_running = np.zeros(n, dtype=bool)
        out = filled(n, SUCCESS)
        alive = all_true(n)
        pos = positions(n)
        closed = False
        for child in self.children:
            st = yield from child.tick(ctx, agents[pos])
            shrink = False
            err = IS_ERROR[st]
            if count_true(err):
                out[pos[err]] = ERROR
                alive[pos[err]] = False
                shrink = True
            failed = IS_FAILED[st]
            if count_true(failed):
                who = pos[failed]
                if failures is not None:
                    failures[who] += 1
                    who = who[failures[who] >= self.threshold]
                if len(who):
                    out[who] = FAILED
                    alive[who] = False
                    shrink = True
            running = IS_RUNNING[st]
            if count_true(running):
                any_running[pos[running]] = True
            if shrink:
                closed = True
                pos = pos[alive[pos]]
                if len(pos) == 0:
                    break
        if closed:
            left = agents[~alive]
            for child in self.children:
                yield from child.abort(ctx, left)
        out[pos[any_running[pos]]] = RUNNING
        return out
