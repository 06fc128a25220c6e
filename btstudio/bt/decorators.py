"""The built-in decorators of FORMATS.md §2 (one child each), vectorised over agents.

ERROR always passes through a built-in decorator unchanged: it is a failure with side
effects that must be handled explicitly, not retried or masked.

Each ``update`` has a quiet twin in :mod:`btstudio.bt.quiet_decorators` (the tick while
nobody listens): change both; ``tests/bt/test_bt_quiet.py`` holds them equal.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.builtin import CONTROL, DEBUG, FILTERS, builtin
from btstudio.bt.context import TIME_EPSILON, TickContext
from btstudio.bt.events import Event, EventKind
from btstudio.bt.expression import check_expression, compile_expression, evaluate_for_agents
from btstudio.bt.node import Node, TickGen
from btstudio.bt.run_log import LogRecord
from btstudio.bt.status import (
    FAILED,
    FINISHED,
    IS_FAILED,
    NOT_VISITED,
    RUNNING,
    Status,
    count_true,
    filled,
    mapping,
    status_name,
)
from btstudio.registry import REQUIRED, NodeKind, NodeSpec, ParamSpec, ParamType


class Decorator(Node):
    """A node with exactly one child, ``self.child``."""

    uses_starting = False  # subclasses reading ``starting`` set it back to True

    def setup(self) -> None:
        self.child = self.children[0]


def _condition_is_safe(params: Mapping[str, Any], child_count: int) -> list[tuple[str | None, str]]:
    text = params.get("condition")
    if text is None:
        return []
    error = check_expression(text)
    return [("condition", error)] if error else []


@builtin(
    NodeSpec(
        "ForceStatus",
        NodeKind.DECORATOR,
        CONTROL,
        "Reports a fixed status when the child finishes.",
        "When the child returns SUCCESS or FAILED, returns `status`; RUNNING passes through.",
        (
            ParamSpec(
                "status",
                ParamType.STATUS,
                "the status to report",
                REQUIRED,
                choices=("SUCCESS", "FAILED"),
            ),
        ),
        key_params=("status",),
    )
)
class ForceStatus(Decorator):
    """When the child finishes (SUCCESS or FAILED) report ``status``; RUNNING passes."""

    def setup(self) -> None:
        super().setup()
        forced = Status.parse(self.params["status"])
        self.table = mapping(SUCCESS=forced, FAILED=forced)

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        st = yield from self.child.tick(ctx, agents)
        return self.table[st]


@builtin(
    NodeSpec(
        "FailAsRunning",
        NodeKind.DECORATOR,
        CONTROL,
        "Reports a failed child as RUNNING.",
        "A FAILED child is reported as RUNNING and starts again next tick.",
    )
)
class FailAsRunning(Decorator):
    """A FAILED child is reported as RUNNING (it starts again next tick)."""

    TABLE = mapping(FAILED=Status.RUNNING)

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        st = yield from self.child.tick(ctx, agents)
        return self.TABLE[st]


@builtin(
    NodeSpec(
        "Retry",
        NodeKind.DECORATOR,
        CONTROL,
        "Restarts a failing child up to a number of attempts.",
        "When the child fails, reports RUNNING and starts it again next tick, up to "
        "`attempts` failures in total; then FAILED. SUCCESS passes through.",
        (ParamSpec("attempts", ParamType.INT, "failures allowed in total", REQUIRED, 1),),
        key_params=("attempts",),
    )
)
class Retry(Decorator):
    """A failing child is restarted next tick (reporting RUNNING) until ``attempts``
    failures in total since this node started; then FAILED."""

    STATE = (StateField("failures", np.int64, 0),)

    def setup(self) -> None:
        super().setup()
        self.attempts = int(self.params["attempts"])

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        failures = ctx.state.fields[self.index]["failures"]
        st = yield from self.child.tick(ctx, agents)
        failed = IS_FAILED[st]
        if count_true(failed):
            who = agents[failed]
            failures[who] += 1
            st = st.copy()
            st[failed] = np.where(failures[who] >= self.attempts, FAILED, RUNNING)
        return st


@builtin(
    NodeSpec(
        "Cooldown",
        NodeKind.DECORATOR,
        FILTERS,
        "Blocks the child for a period after it finished.",
        "After the child finishes, for `period` seconds of simulation time it returns "
        "FAILED without ticking the child.",
        (ParamSpec("period", ParamType.DURATION, "seconds of simulation time", REQUIRED),),
        key_params=("period",),
    )
)
class Cooldown(Decorator):
    """After the child finishes, FAILED without ticking it for ``period`` seconds of
    simulation time (an abort does not start the cooldown)."""

    STATE = (StateField("ready_at", np.float64, -np.inf, reset_on_start=False),)

    def setup(self) -> None:
        super().setup()
        self.period = float(self.params["period"])

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        ready_at = ctx.state.fields[self.index]["ready_at"]
        allowed = ready_at[agents] <= ctx.time
        count = count_true(allowed)
        if count == len(agents):
            st = yield from self.child.tick(ctx, agents)
            finished = FINISHED[st]
            if count_true(finished):
                ready_at[agents[finished]] = ctx.time + self.period - TIME_EPSILON
            return st
        out = filled(len(agents), FAILED)
        if count:
            who = agents[allowed]
            st = yield from self.child.tick(ctx, who)
            out[allowed] = st
            ready_at[who[FINISHED[st]]] = ctx.time + self.period - TIME_EPSILON
        return out


@builtin(
    NodeSpec(
        "Limit",
        NodeKind.DECORATOR,
        FILTERS,
        "Caps how many agents may run the child at once.",
        "Across all agents sharing the tree, at most `max_running` may have the child "
        "RUNNING; an agent beyond that gets FAILED without ticking the child.",
        (ParamSpec("max_running", ParamType.INT, "agents allowed at once", REQUIRED, 1),),
        key_params=("max_running",),
    )
)
class Limit(Decorator):
    """At most ``max_running`` agents of the population may have the child RUNNING.

    Agents already running the child keep their slot; free slots go to the other
    agents in index order. A slot freed during a tick is available from the next tick.
    """

    def setup(self) -> None:
        super().setup()
        self.max_running = int(self.params["max_running"])

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        child_running = ctx.state.running[self.child.index]
        allowed = child_running[agents].copy()
        free = self.max_running - int(count_true(child_running))
        if free > 0:
            newcomers = np.flatnonzero(~allowed)[:free]
            allowed[newcomers] = True
        if count_true(allowed) == len(agents):
            return (yield from self.child.tick(ctx, agents))
        out = filled(len(agents), FAILED)
        if count_true(allowed):
            out[allowed] = yield from self.child.tick(ctx, agents[allowed])
        return out


@builtin(
    NodeSpec(
        "Breakpoint",
        NodeKind.DECORATOR,
        DEBUG,
        "Pauses the run before the child while a debugger is attached.",
        "When reached while a debugger is attached (and `condition` holds), pauses before "
        "ticking the child; without a debugger it is transparent.",
        (
            ParamSpec("enabled", ParamType.BOOL, "whether the breakpoint is armed", True),
            ParamSpec(
                "condition",
                ParamType.EXPRESSION,
                "only pause when this holds, e.g. `agent == 3 and time > 10`",
                None,
            ),
        ),
        key_params=("enabled", "condition"),
        check=_condition_is_safe,
    )
)
class Breakpoint(Decorator):
    """Reports a BREAKPOINT event (a debugger pauses there) before ticking the child,
    for the agents where it is enabled and ``condition`` holds; else transparent."""

    def setup(self) -> None:
        super().setup()
        self.enabled = bool(self.params.get("enabled", True))
        text = self.params.get("condition")
        self.condition = compile_expression(text) if text else None

    def hits(self, ctx: TickContext, agents: IntArray) -> IntArray:
        """The agents for which this breakpoint fires now."""
        if not self.enabled:
            return agents[:0]
        if self.condition is None:
            return agents
        previous = ctx.previous_status
        status = (
            previous[self.child.index, agents]
            if previous is not None and previous.shape[1] == ctx.state.count
            else np.zeros(len(agents), dtype=np.intp)
        )
        env = {"agent": agents, "time": ctx.time, "tick": ctx.tick, "dt": ctx.dt, "status": status}
        return agents[evaluate_for_agents(self.condition, env, len(agents))]

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        if ctx.debugging:
            hit = self.hits(ctx, agents)
            if len(hit):
                yield Event(EventKind.BREAKPOINT, self, hit)
        return (yield from self.child.tick(ctx, agents))


@builtin(
    NodeSpec(
        "Log",
        NodeKind.DECORATOR,
        DEBUG,
        "Writes the child's status to the run's log.",
        "Otherwise transparent: when the child returns, writes a record (node, status, "
        "level, message) for that agent - with `when: change` only when the status differs "
        "from the one the child returned the previous time this node was ticked for that "
        "agent (the first time always; aborts do not reset it), with `when: tick` every time.",
        (
            ParamSpec(
                "level",
                ParamType.ENUM,
                "log level of the records",
                "info",
                choices=("debug", "info", "warning"),
            ),
            ParamSpec("message", ParamType.STRING, "text written with each record", None),
            ParamSpec(
                "when",
                ParamType.ENUM,
                "change: only when the child's status changed for that agent; tick: every time",
                "change",
                choices=("change", "tick"),
            ),
        ),
        key_params=("level", "when"),
    )
)
class Log(Decorator):
    """Writes a record per agent to ``ctx.log`` when the child returns (``when: tick``)
    or only when its status differs from last time (``when: change``); transparent."""

    STATE = (StateField("last", np.intp, NOT_VISITED, reset_on_start=False),)

    def setup(self) -> None:
        super().setup()
        self.level = str(self.params.get("level") or "info")
        self.message = str(self.params.get("message") or "")
        self.on_change = self.params.get("when", "change") == "change"

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        st = yield from self.child.tick(ctx, agents)
        who, statuses = agents, st
        if self.on_change:
            last = ctx.state.fields[self.index]["last"]
            changed = last[agents] != st
            if not count_true(changed):
                return st
            last[agents] = st
            if count_true(changed) != len(agents):
                who, statuses = agents[changed], st[changed]
        tick, time, write = ctx.tick, ctx.time, ctx.log.write
        for agent, status in zip(who.tolist(), statuses.tolist(), strict=True):
            write(
                LogRecord(tick, time, agent, self.id, status_name(status), self.level, self.message)
            )
        return st


@builtin(
    NodeSpec(
        "Inverter",
        NodeKind.DECORATOR,
        CONTROL,
        "Swaps the child's SUCCESS and FAILED.",
        "SUCCESS is reported as FAILED and FAILED as SUCCESS; RUNNING and ERROR pass through.",
    )
)
class Inverter(Decorator):
    """SUCCESS is reported as FAILED and FAILED as SUCCESS; RUNNING and ERROR pass."""

    TABLE = mapping(SUCCESS=Status.FAILED, FAILED=Status.SUCCESS)

    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        st = yield from self.child.tick(ctx, agents)
        return self.TABLE[st]
