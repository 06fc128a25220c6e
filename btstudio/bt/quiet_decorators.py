"""The quiet ticks of the built-in decorators (see :mod:`btstudio.bt.quiet`).

Each rule is its decorator's ``update`` with the child's generator tick replaced by the
child's quiet closure. The runner ticks quietly only while no debugger is attached, so a
Breakpoint is transparent here.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from btstudio.bt.agent_state import IntArray
from btstudio.bt.context import TIME_EPSILON, TickContext
from btstudio.bt.decorators import (
    Breakpoint,
    Cooldown,
    FailAsRunning,
    ForceStatus,
    Inverter,
    Limit,
    Log,
    Retry,
)
from btstudio.bt.node import Node
from btstudio.bt.run_log import LogRecord
from btstudio.bt.status import (
    FAILED,
    FINISHED,
    IS_FAILED,
    RUNNING,
    StatusArray,
    count_true,
    filled,
    status_name,
)

QuietFn = Callable[[TickContext, IntArray], StatusArray]  # a compiled node (bt/quiet.py too)
BodyFn = Callable[[TickContext, IntArray, "np.ndarray | None"], StatusArray]
Compile = Callable[[Node], QuietFn]
Book = Callable[[Node, BodyFn], QuietFn]


def makers(compile_quiet: Compile, booked: Book) -> dict[type, Callable[[Node], QuietFn]]:
    """The quiet rule makers of the built-in decorators (``compile_quiet`` compiles a
    child, ``booked`` wraps a rule in :meth:`Node.tick`'s bookkeeping)."""

    def table(node: Node) -> QuietFn:
        """ForceStatus, FailAsRunning, Inverter: the child's statuses through a table."""
        lookup = node.table if isinstance(node, ForceStatus) else node.TABLE  # type: ignore[attr-defined]
        child = compile_quiet(node.children[0])

        def body(ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
            result: StatusArray = lookup[child(ctx, agents)]
            return result

        return booked(node, body)

    def transparent(node: Node) -> QuietFn:
        """Breakpoint without a debugger: the child's statuses."""
        child = compile_quiet(node.children[0])

        def body(ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
            return child(ctx, agents)

        return booked(node, body)

    def retry(node: Node) -> QuietFn:
        assert isinstance(node, Retry)
        index, attempts = node.index, node.attempts
        child = compile_quiet(node.child)

        def body(ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
            failures = ctx.state.fields[index]["failures"]
            st = child(ctx, agents)
            failed = IS_FAILED[st]
            if count_true(failed):
                who = agents[failed]
                failures[who] += 1
                st = st.copy()
                st[failed] = np.where(failures[who] >= attempts, FAILED, RUNNING)
            return st

        return booked(node, body)

    def cooldown(node: Node) -> QuietFn:
        assert isinstance(node, Cooldown)
        index, period = node.index, node.period
        child = compile_quiet(node.child)

        def body(ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
            ready_at = ctx.state.fields[index]["ready_at"]
            allowed = ready_at[agents] <= ctx.time
            count = count_true(allowed)
            if count == len(agents):
                st = child(ctx, agents)
                finished = FINISHED[st]
                if count_true(finished):
                    ready_at[agents[finished]] = ctx.time + period - TIME_EPSILON
                return st
            out = filled(len(agents), FAILED)
            if count:
                who = agents[allowed]
                st = child(ctx, who)
                out[allowed] = st
                ready_at[who[FINISHED[st]]] = ctx.time + period - TIME_EPSILON
            return out

        return booked(node, body)

    def limit(node: Node) -> QuietFn:
        assert isinstance(node, Limit)
        child_index, most = node.child.index, node.max_running
        child = compile_quiet(node.child)

        def body(ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
            child_running = ctx.state.running[child_index]
            allowed = child_running[agents].copy()
            free = most - int(count_true(child_running))
            if free > 0:
                newcomers = np.flatnonzero(~allowed)[:free]
                allowed[newcomers] = True
            if count_true(allowed) == len(agents):
                return child(ctx, agents)
            out = filled(len(agents), FAILED)
            if count_true(allowed):
                out[allowed] = child(ctx, agents[allowed])
            return out

        return booked(node, body)

    def log(node: Node) -> QuietFn:
        assert isinstance(node, Log)
        index, node_id, level, message = node.index, node.id, node.level, node.message
        on_change = node.on_change
        child = compile_quiet(node.child)

        def body(ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
            st = child(ctx, agents)
            who, statuses = agents, st
            if on_change:
                last = ctx.state.fields[index]["last"]
                changed = last[agents] != st
                if not count_true(changed):
                    return st
                last[agents] = st
                if count_true(changed) != len(agents):
                    who, statuses = agents[changed], st[changed]
            tick, time, write = ctx.tick, ctx.time, ctx.log.write
            for agent, status in zip(who.tolist(), statuses.tolist(), strict=True):
                write(LogRecord(tick, time, agent, node_id, status_name(status), level, message))
            return st

        return booked(node, body)

    return {
        ForceStatus: table,
        FailAsRunning: table,
        Inverter: table,
        Breakpoint: transparent,
        Retry: retry,
        Cooldown: cooldown,
        Limit: limit,
        Log: log,
    }
