"""The quiet tick: :meth:`Node.tick`'s rules without generators, for ticks nobody hears.

While nobody listens (no observer, no debugger) a tick yields no event, yet every node
visit still pays for two or three generator frames and their ``yield from`` chains.
:func:`compile_quiet` turns each node of a tree, once, into a plain closure
``fn(ctx, agents) -> statuses`` that does exactly what the node's generator tick does:
the bookkeeping of :meth:`Node.tick` (starting, ``reset_on_start``, the RUNNING row, the
tick's status row), then the node type's rules, its children through their own closures.
Aborts still run the nodes' :meth:`Node.abort` (rare; they yield nothing here).

A node type without a rule here (a subclass, a node type of a plug-in) runs its
generator tick to completion: identical, only slower. The property tests tick the same
populations both ways and compare statuses, RUNNING rows, per-node statuses, aborts,
state fields, logs and errors (``tests/bt/test_bt_quiet.py``).

Agents are always a strictly increasing subset of the population (the runner selects
them sorted, the composites only ever take ordered subsets), so an ``agents`` as long as
the population *is* ``0 .. count - 1``: the closures then read and write whole rows with
slices instead of fancy indexing.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np

from btstudio.bt import quiet_decorators
from btstudio.bt.agent_state import IntArray
from btstudio.bt.composites import (
    _FAILED_1,
    _FALSE,
    _SUCCESS_1,
    _TRUE,
    Concurrent,
    Loop,
    PrioritySelector,
    RandomSelector,
    Sequence,
    _abort_left_behind,
    _bounds,
)
from btstudio.bt.context import TIME_EPSILON, TickContext
from btstudio.bt.decorators import Cooldown
from btstudio.bt.leaves import LeafNode
from btstudio.bt.node import ONE_TRUE, Node
from btstudio.bt.quiet_decorators import BodyFn, QuietFn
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
    TEMPLATE_MAX,
    StatusArray,
    all_true,
    count_true,
    filled,
    nobody,
    positions,
    zeros,
)
from btstudio.bt.subtree_node import SubTree

ACTIVE = threading.local()
"""``ACTIVE.interp``: the compiled interpreter (:mod:`btstudio.bt.compiled`) ticking a
tree on this thread, if any; the closures of its compiled node types enter it."""


def compile_quiet(node: Node) -> QuietFn:
    """The quiet tick of ``node`` and its subtree (see the module docstring)."""
    maker = _MAKERS.get(type(node))
    if maker is None:
        return _generator_tick(node)
    if type(node) in _COMPILED:
        return _entering(node, maker(node))
    return maker(node)


def _entering(node: Node, closure: QuietFn) -> QuietFn:
    """A node type the compiled interpreter walks: below a node it does not compile
    (a decorator, a Concurrent ...) its tick enters the interpreter again, if one runs."""
    index = node.index

    def tick(ctx: TickContext, agents: IntArray) -> StatusArray:
        interp: Any = getattr(ACTIVE, "interp", None)
        if interp is None:
            return closure(ctx, agents)
        statuses: StatusArray = interp.run(ctx, index, agents)
        return statuses

    return tick


def drain(events: Iterator[object]) -> None:
    """Run an event generator (an abort) to its end; nobody listens to its events."""
    for _ in events:
        pass


def _generator_tick(node: Node) -> QuietFn:
    """A node type without a quiet rule: its generator tick, run to completion."""

    def tick(ctx: TickContext, agents: IntArray) -> StatusArray:
        gen = node.tick(ctx, agents)
        try:
            while True:
                next(gen)
        except StopIteration as stop:
            statuses: StatusArray = stop.value
            return statuses

    return tick


def _everyone_masks() -> tuple[np.ndarray, ...]:
    masks = tuple(np.ones(count, dtype=bool) for count in range(TEMPLATE_MAX + 1))
    for mask in masks:
        mask.flags.writeable = False
    return masks


# read-only masks of ``count`` True values, "all of them start" (made at import: a
# simulation thread and the GUI thread may tick trees at once)
_EVERYONE = _everyone_masks()


def everyone(count: int) -> np.ndarray:
    """The ``starting`` mask of ``count`` agents that all start (read-only if kept)."""
    if count == 1:
        return ONE_TRUE
    return _EVERYONE[count] if count <= TEMPLATE_MAX else np.ones(count, dtype=bool)


def booked(node: Node, body: BodyFn) -> QuietFn:
    """:meth:`Node.tick`'s bookkeeping around ``body`` (the node type's rules)."""
    index = node.index
    resets = tuple((f.name, f.fill) for f in node.STATE if f.reset_on_start)
    needs_start = node.resets or node.uses_starting

    def tick(ctx: TickContext, agents: IntArray) -> StatusArray:
        state = ctx.state
        running = state.running
        n = len(agents)
        starting: np.ndarray | None = None
        if n == 1:
            agent = agents[0]
            if not running[index, agent]:
                starting = ONE_TRUE
                if resets:
                    state.reset_on_start(index, agents)
            statuses = body(ctx, agents, starting)
            status = statuses[0]
            running[index, agent] = status == RUNNING
            ctx.node_status[index, agent] = status
            return statuses
        row = running[index]
        whole = n == state.count
        if needs_start:
            was_running = row if whole else row[agents]
            going = count_true(was_running)
            if going != n:
                fresh = agents
                if going:
                    starting = ~was_running
                    fresh = agents[starting]
                else:  # nobody was running this node: everyone starts
                    starting = _EVERYONE[n] if n <= TEMPLATE_MAX else ~was_running
                if resets:
                    fields = state.fields[index]
                    for name, fill in resets:
                        fields[name][fresh] = fill
        statuses = body(ctx, agents, starting)
        if whole:
            row[:] = IS_RUNNING[statuses]
            ctx.node_status[index] = statuses
        else:
            row[agents] = IS_RUNNING[statuses]
            ctx.node_status[index][agents] = statuses
        return statuses

    return tick


def book(ctx: TickContext, index: int, agents: IntArray, statuses: StatusArray) -> None:
    """:meth:`Node.book`: the RUNNING row and the tick's statuses of ``agents``."""
    if len(agents) == 1:
        agent, status = agents[0], statuses[0]
        ctx.state.running[index, agent] = status == RUNNING
        ctx.node_status[index, agent] = status
    elif len(agents) == ctx.state.count:
        ctx.state.running[index] = IS_RUNNING[statuses]
        ctx.node_status[index] = statuses
    else:
        ctx.state.running[index][agents] = IS_RUNNING[statuses]
        ctx.node_status[index][agents] = statuses


def _leaf(node: Node) -> QuietFn:
    """A leaf: its hooks (:meth:`LeafNode.run`); a leaf without ``on_start``,
    ``on_stop`` and fields reset on start (a condition, mostly) starts nothing: only
    ``update`` and the rows."""
    assert isinstance(node, LeafNode)
    if node._has_start or node._has_stop:
        return booked(node, node.run)
    if node.resets:  # fields reset on start: the full bookkeeping
        return booked(node, node.run)
    index, update = node.index, node._statuses

    def tick(ctx: TickContext, agents: IntArray) -> StatusArray:
        statuses = update(ctx, agents)
        n = len(agents)
        if n == 1:
            agent, status = agents[0], statuses[0]
            ctx.state.running[index, agent] = status == RUNNING
            ctx.node_status[index, agent] = status
        elif n == ctx.state.count:
            ctx.state.running[index] = IS_RUNNING[statuses]
            ctx.node_status[index] = statuses
        else:
            ctx.state.running[index][agents] = IS_RUNNING[statuses]
            ctx.node_status[index][agents] = statuses
        return statuses

    return tick


def _subtree(node: Node) -> QuietFn:
    """A resolved SubTree: its child's tick, then the bookkeeping (no start logic)."""
    child = compile_quiet(node.children[0])
    index = node.index

    def tick(ctx: TickContext, agents: IntArray) -> StatusArray:
        statuses = child(ctx, agents)
        book(ctx, index, agents, statuses)
        return statuses

    return tick


def in_order(
    kids: list[QuietFn],
    ctx: TickContext,
    agents: IntArray,
    start_at: np.ndarray,
    stop_table: np.ndarray,
    out: np.ndarray,
    running_at: np.ndarray | None,
    joined: tuple[np.ndarray, ...],
    first: StatusArray | None = None,
) -> np.ndarray:
    """``composites._run_in_order`` on closures (multi-agent). ``joined``: the node's
    :func:`joined_tables`; ``first``: the statuses of child ``start_at``'s minimum for
    all agents, already ticked (every agent starts there). Returns the mask of agents
    that never stopped."""
    n = len(agents)
    low, high = _bounds(start_at)
    pos = positions(n)
    alive: np.ndarray | None = None
    for k in range(low, len(kids)):
        if k >= high:
            reach = pos
            sub = agents if alive is None else agents[pos]
        else:
            reach = pos[joined[k][start_at[pos]]]
            if not len(reach):
                continue
            sub = agents[reach]
        if first is not None:
            st, first = first, None
        else:
            st = kids[k](ctx, sub)
        stop = stop_table[st]
        stops = count_true(stop)
        if not stops:
            continue
        if stops == n and alive is None:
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
        if stops == len(pos):
            return alive
        pos = pos[alive[pos]]
    return all_true(n) if alive is None else alive


def joined_tables(count: int) -> tuple[np.ndarray, ...]:
    """``joined[k][j]``: whether an agent that starts at child ``j`` of ``count`` has
    joined by child ``k`` (``j <= k``) - a lookup, cheaper than a ufunc on a scalar.
    Each composite makes its own when it is compiled."""
    tables = tuple(np.arange(count) <= k for k in range(count))
    for table in tables:
        table.flags.writeable = False
    return tables


def _sequence(node: Node) -> QuietFn:
    """Sequence, its bookkeeping written out: a Sequence nobody was running starts for
    everyone (``current`` reset to 0, so nobody needs reading), and when its first child
    stops everyone (a failing guard, mostly) it is done at once."""
    index = node.index
    kids = [compile_quiet(c) for c in node.children]
    joined = joined_tables(len(kids))
    head, count = kids[0], len(kids)

    def tick(ctx: TickContext, agents: IntArray) -> StatusArray:
        state = ctx.state
        current = state.fields[index]["current"]
        n = len(agents)
        if n == 1:
            agent = agents[0]
            running = state.running
            if not running[index, agent]:
                current[agent] = 0  # reset on start
            st = _SUCCESS_1
            for k in range(int(current[agent]), count):
                st = kids[k](ctx, agents)
                status = st[0]
                if status != SUCCESS:
                    if status == RUNNING:
                        current[agent] = k
                    break
            status = st[0]
            running[index, agent] = status == RUNNING
            ctx.node_status[index, agent] = status
            return st
        row = state.running[index]
        whole = n == state.count
        was_running = row if whole else row[agents]
        going = count_true(was_running)
        if not going:  # everyone starts at the first child
            current[agents] = 0
            cur = zeros(n)
        else:
            if going != n:
                current[agents[~was_running]] = 0
            cur = current[agents]
        out: StatusArray | None = None
        if not going or not count_true(cur):
            first = head(ctx, agents)
            if count_true(NOT_SUCCESS[first]) == n:  # everyone stops there: done
                out = first  # (a RUNNING stop at child 0 leaves ``current`` at 0)
        else:
            first = None
        if out is None:
            out = filled(n, SUCCESS)
            running_at = cur.copy()
            in_order(kids, ctx, agents, cur, NOT_SUCCESS, out, running_at, joined, first)
            current[agents] = running_at
        if whole:
            row[:] = IS_RUNNING[out]
            ctx.node_status[index] = out
        else:
            row[agents] = IS_RUNNING[out]
            ctx.node_status[index][agents] = out
        return out

    return tick


def _loop(node: Node) -> QuietFn:
    assert isinstance(node, Loop)
    index, limit = node.index, node.count
    kids = [compile_quiet(c) for c in node.children]
    joined = joined_tables(len(kids))

    def body(ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
        fields = ctx.state.fields[index]
        current, rounds = fields["current"], fields["rounds"]
        cur = current[agents]
        out = filled(len(agents), RUNNING)
        running_at = cur.copy()
        if len(agents) == 1:
            alive = _in_order_one(kids, ctx, agents, cur, NOT_SUCCESS, out, running_at)
        else:
            alive = in_order(kids, ctx, agents, cur, NOT_SUCCESS, out, running_at, joined)
        if count_true(alive):
            running_at[alive] = 0
            looped = agents[alive]
            done = rounds[looped] + 1
            rounds[looped] = done
            if limit is not None:
                out[alive] = np.where(done >= limit, SUCCESS, RUNNING)
        current[agents] = running_at
        return out

    return booked(node, body)


def _in_order_one(
    kids: list[QuietFn],
    ctx: TickContext,
    agents: IntArray,
    start_at: np.ndarray,
    stop_table: np.ndarray,
    out: np.ndarray,
    running_at: np.ndarray | None,
) -> np.ndarray:
    """:func:`in_order` for one agent, on scalars (``_run_in_order``'s scalar branch)."""
    for k in range(int(start_at[0]), len(kids)):
        st = kids[k](ctx, agents)
        status = int(st[0])
        if stop_table[status]:
            out[0] = status
            if running_at is not None and status == RUNNING:
                running_at[0] = k
            return _FALSE
    return _TRUE


def _priority(node: Node) -> QuietFn:
    assert isinstance(node, PrioritySelector)
    index, resume, every = node.index, node.resume, node.every
    kids = [compile_quiet(c) for c in node.children]
    joined = joined_tables(len(kids))

    def one(ctx: TickContext, agents: IntArray, running_child: np.ndarray) -> StatusArray:
        agent = agents[0]
        previous = int(running_child[agent])
        first = 0
        if resume:
            first = max(previous, 0)
        elif every > 0:
            planned_at = ctx.state.fields[index]["planned_at"]
            if previous >= 0 and planned_at[agent] > ctx.time + TIME_EPSILON - every:
                first = previous
            else:
                planned_at[agent] = ctx.time
        result, now = _FAILED_1, -1
        for k in range(first, len(kids)):
            st = kids[k](ctx, agents)
            status = st[0]
            if status != FAILED:
                result = st
                if status == RUNNING:
                    now = k
                break
        if previous >= 0 and previous != now:
            drain(node.children[previous].abort(ctx, agents))
        running_child[agent] = now
        return result

    def body(ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
        running_child = ctx.state.fields[index]["running_child"]
        if len(agents) == 1:
            return one(ctx, agents, running_child)
        previous = running_child[agents]
        n = len(agents)
        out = filled(n, FAILED)
        now = filled(n, -1)
        if resume:
            start_at = np.maximum(previous, 0)
        elif every > 0:
            start_at = node._plan(ctx, agents, previous)
        else:
            start_at = zeros(n)
        in_order(kids, ctx, agents, start_at, NOT_FAILED, out, now, joined)
        if count_true(previous != now):  # someone left a running child behind
            drain(_abort_left_behind(node, ctx, agents, previous, now))
            running_child[agents] = now
        return out

    return booked(node, body)


def _random(node: Node) -> QuietFn:
    assert isinstance(node, RandomSelector)
    index, cumulative, count = node.index, node.cumulative, len(node.children)
    kids = [compile_quiet(c) for c in node.children]
    picks = [np.arange(count) == k for k in range(count)]  # picks[k][pick]: pick == k

    def body(ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
        pick = ctx.state.fields[index]["pick"]
        if starting is not None:
            fresh = agents[starting]
            u = ctx.agent_uniform(node, fresh) * cumulative[-1]
            chosen = np.searchsorted(cumulative, u, side="right")
            pick[fresh] = np.minimum(chosen, count - 1)
        picked = pick[agents]
        low, high = _bounds(picked)
        if low == high:
            return kids[low](ctx, agents)
        out = np.empty(len(agents), dtype=np.intp)
        for k in range(low, high + 1):
            sel = picks[k][picked]  # picked == k
            if count_true(sel):
                out[sel] = kids[k](ctx, agents[sel])
        return out

    return booked(node, body)


def _concurrent(node: Node) -> QuietFn:
    assert isinstance(node, Concurrent)
    threshold = node.threshold
    kids = [compile_quiet(c) for c in node.children]

    def body(ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
        n = len(agents)
        failures = np.zeros(n, dtype=np.intp) if threshold > 1 else None
        any_running = np.zeros(n, dtype=bool)
        out = filled(n, SUCCESS)
        alive = all_true(n)
        pos = positions(n)
        closed = False
        for kid in kids:
            st = kid(ctx, agents[pos])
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
                    who = who[failures[who] >= threshold]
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
            for child in node.children:
                drain(child.abort(ctx, left))
        out[pos[any_running[pos]]] = RUNNING
        return out

    return booked(node, body)


# the node types btstudio.bt.compiled walks
_COMPILED = (Sequence, PrioritySelector, SubTree, RandomSelector, Cooldown)

_MAKERS: dict[type, Callable[[Node], QuietFn]] = {
    LeafNode: _leaf,
    SubTree: _subtree,
    Sequence: _sequence,
    Loop: _loop,
    PrioritySelector: _priority,
    RandomSelector: _random,
    Concurrent: _concurrent,
    **quiet_decorators.makers(compile_quiet, booked),
}
