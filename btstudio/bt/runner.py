"""Ticking a shared tree for a population of agents.

:class:`TreeRunner` owns one :class:`AgentState` and one :class:`TickContext` for a
tree. ``tick(dt, agents)`` evaluates the tree once for all (or a subset of) agents and
returns a :class:`TickSummary`: the root status of each ticked agent plus, per node, the
status each agent got (``NOT_VISITED`` if it did not reach the node) and whether it was
aborted — cheap arrays a recorder can keep to draw a timeline.

``tick_events(dt, agents)`` is the same tick as a generator of events (entered,
returned, aborted, breakpoint), returning the summary at the end; :meth:`tick` runs that
very generator while observers are attached or a debugger drives the runner. While
nobody listens it runs the quiet tick (:mod:`btstudio.bt.quiet`: the same rules as plain
closures, no generator frames), which the property tests hold equal to the generator
tick in every status, row, field, hook call, log record and error
(``tests/bt/test_bt_quiet.py``). Observers are callables taking an :class:`Event`.
"""

from __future__ import annotations

from collections.abc import Callable, Generator, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from btstudio.bt.agent_state import AgentState, IntArray
from btstudio.bt.compiled import interpreter
from btstudio.bt.context import LeafError, TickContext
from btstudio.bt.events import Event
from btstudio.bt.run_log import LogRecord, RunLog
from btstudio.bt.snapshot import RunnerSnapshot
from btstudio.bt.status import NOT_VISITED, SUMMARY_DTYPE, Status, StatusArray, status_name
from btstudio.bt.tree import Tree

Observer = Callable[[Event], None]
SMALL_POPULATION = 64


@dataclass
class TickSummary:
    """What one tick did, as arrays (rows: nodes in preorder; columns: all agents)."""

    tree: Tree
    tick: int
    time: float
    dt: float
    agents: IntArray  # the agents ticked
    statuses: StatusArray  # root status of each ticked agent (aligned with ``agents``)
    node_status: np.ndarray  # int8 (nodes, agents): status returned, NOT_VISITED if not
    aborted: np.ndarray  # bool (nodes, agents)

    def status_of(self, agent: int) -> Status | None:
        """The root status of ``agent`` (``None`` if it was not ticked)."""
        value = int(self.node_status[0, agent]) if len(self.tree.nodes) else NOT_VISITED
        return None if value == NOT_VISITED else Status(value)

    def visited(self, agent: int) -> list[tuple[str, str]]:
        """``(node id, status name)`` of every node ``agent`` reached, in entry order.

        Within one tick each node is entered at most once per agent and always after
        the nodes before it in preorder, so preorder is the entry order.
        """
        column = self.node_status[:, agent]
        return [(self.tree.nodes[i].id, status_name(column[i])) for i in np.flatnonzero(column)]

    def aborted_ids(self, agent: int) -> list[str]:
        """Ids of the nodes aborted for ``agent`` this tick (preorder)."""
        return [self.tree.nodes[i].id for i in np.flatnonzero(self.aborted[:, agent])]


class TreeRunner:
    """One shared tree ticking a population: per-agent state, clock, observers."""

    # False: the quiet tick runs the closures alone, without the compiled interpreter
    # (the property tests compare the two; an instance attribute there)
    compiled: bool = True

    def __init__(
        self,
        tree: Tree,
        agents: int = 1,
        *,
        seed: int = 0,
        world: Any = None,
        uids: Sequence[int] | None = None,
    ) -> None:
        self.tree = tree
        self.state = AgentState(tree, agents, uids)
        self.ctx = TickContext(
            state=self.state, rng=np.random.default_rng(seed), seed=seed, world=world
        )
        self.observers: list[Observer] = []
        # called with each finished tick's summary (recorders, timelines, statistics)
        self.tick_listeners: list[Callable[[TickSummary], None]] = []
        self.time = 0.0
        self.tick_count = 0
        self.last_summary: TickSummary | None = None
        self.debugging = False  # set by an attached Debugger
        self._in_tick = False
        self._everyone = np.zeros(0, dtype=np.intp)  # _select's range of all agents

    # -- population ----------------------------------------------------------------
    @property
    def agent_count(self) -> int:
        return self.state.count

    def add_agents(self, count: int, uids: Sequence[int] | None = None) -> IntArray:
        """Add fresh agents (their state arrays grow); returns their indices."""
        self._not_in_tick("add agents")
        self.last_summary = None
        return self.state.add(count, uids)

    def remove_agents(self, indices: Sequence[int] | IntArray) -> None:
        """Remove agents without stop hooks; later agents' indices move down."""
        self._not_in_tick("remove agents")
        self.last_summary = None
        self.state.remove(indices)

    def reset_agents(self, indices: Sequence[int] | IntArray, stop_hooks: bool = True) -> None:
        """Return agents to their initial state; first abort what they run (stop hooks)."""
        self._not_in_tick("reset agents")
        idx = np.unique(np.asarray(indices, dtype=np.intp))
        if stop_hooks and len(idx):
            self._prepare(0.0, idx, advance=False)
            for _ in self.tree.root.abort(self.ctx, idx):
                pass
        self.state.reset(idx)

    def snapshot(self) -> RunnerSnapshot:
        """A copy of everything that evolves when ticking (not the world): see
        :mod:`btstudio.bt.snapshot`."""
        self._not_in_tick("take a snapshot")
        return RunnerSnapshot.take(self)

    def restore(self, snapshot: RunnerSnapshot) -> None:
        """Return to ``snapshot``: the same ticks then give the same run again."""
        self._not_in_tick("restore a snapshot")
        snapshot.restore(self)

    def running_path(self, agent: int) -> list[str]:
        """Ids of the nodes RUNNING for ``agent`` (preorder: the active branch)."""
        return [self.tree.nodes[i].id for i in np.flatnonzero(self.state.running[:, agent])]

    @property
    def log(self) -> RunLog:
        """The Log nodes' records not drained yet (bounded; see :class:`RunLog`)."""
        return self.ctx.log

    def drain_log(self) -> list[LogRecord]:
        """The Log nodes' records since the last call, in write order (then forgotten)."""
        return self.ctx.log.drain()

    def drain_errors(self) -> list[LeafError]:
        """Leaf exceptions (turned into ERROR) since the last call."""
        errors, self.ctx.errors = self.ctx.errors, []
        return errors

    # -- ticking -----------------------------------------------------------------------
    def tick(self, dt: float = 0.1, agents: Sequence[int] | IntArray | None = None) -> TickSummary:
        """One tick for ``agents`` (default all); observers receive its events."""
        observers = self.observers
        if not observers and not self.debugging:  # nobody listens: no generator either
            idx = self._start(dt, agents, listening=False, debugging=False)
            try:
                statuses = self._quiet(idx)
            finally:
                self._in_tick = False
            return self._finish(dt, idx, statuses)
        gen = self._run(dt, agents, listening=bool(observers), debugging=self.debugging)
        try:
            while True:
                event = next(gen)
                for observer in observers:
                    observer(event)
        except StopIteration as stop:
            summary: TickSummary = stop.value
            return summary

    def tick_events(
        self, dt: float = 0.1, agents: Sequence[int] | IntArray | None = None
    ) -> Generator[Event, None, TickSummary]:
        """The same tick as a generator of every event; returns the summary.

        Attached observers are *not* called: the consumer decides what to forward.
        """
        return self._run(dt, agents, listening=True, debugging=self.debugging)

    def _not_in_tick(self, what: str) -> None:
        if self._in_tick:
            raise RuntimeError(f"cannot {what} while a tick is in progress")

    def _select(self, agents: Sequence[int] | IntArray | None) -> IntArray:
        if agents is None:  # everyone: a kept read-only range (nodes only read ``agents``)
            everyone = self._everyone
            if everyone.shape[0] != self.state.count:
                everyone = np.arange(self.state.count, dtype=np.intp)
                everyone.flags.writeable = False
                self._everyone = everyone
            return everyone
        idx = np.unique(np.asarray(agents, dtype=np.intp))
        if len(idx) and (idx[0] < 0 or idx[-1] >= self.state.count):
            raise IndexError(f"agent index out of range 0..{self.state.count - 1}")
        return idx

    def _prepare(self, dt: float, idx: IntArray, advance: bool) -> None:
        ctx = self.ctx
        if advance:
            self.tick_count += 1
            self.time = round(self.time + dt, 9)
            ctx.previous_status = (
                self.last_summary.node_status if self.last_summary is not None else None
            )
        ctx.tick, ctx.time, ctx.dt = self.tick_count, self.time, dt
        shape = (len(self.tree.nodes), self.state.count)
        # small populations: intp rows take intp statuses without a cast; large ones: int8
        # (a quarter of the memory to clear, the cast is amortised over many agents)
        # (the compiled tick writes intp rows)
        small = self.state.count <= SMALL_POPULATION or self.compiled
        dtype = np.intp if small else SUMMARY_DTYPE
        ctx.node_status = np.zeros(shape, dtype=dtype)
        ctx.aborted = np.zeros(shape, dtype=bool)

    def _start(
        self, dt: float, agents: Sequence[int] | IntArray | None, listening: bool, debugging: bool
    ) -> IntArray:
        """A tick's beginning: the agents, the clock, the fresh rows (``_in_tick`` set)."""
        self._not_in_tick("start a tick")
        if not dt > 0:
            raise ValueError(f"dt must be positive, got {dt}")
        idx = self._select(agents)
        self._in_tick = True
        try:
            self._prepare(dt, idx, advance=True)
            ctx = self.ctx
            ctx.listening, ctx.debugging = listening, debugging
            if len(idx) == self.state.count:
                self.state.ticks += 1
            else:
                self.state.ticks[idx] += 1
        except BaseException:
            self._in_tick = False
            raise
        return idx

    def _quiet(self, idx: IntArray) -> StatusArray:
        """The tick nobody listens to: compiled, or as plain closures (``compiled``)."""
        if not len(idx):
            return np.zeros(0, dtype=np.intp)
        if self.compiled:
            return interpreter(self.tree, self.state).tick(self.ctx, idx)
        return self.tree.quiet_tick()(self.ctx, idx)

    def _finish(self, dt: float, idx: IntArray, statuses: StatusArray) -> TickSummary:
        """A tick's end: its summary, kept and handed to the tick listeners."""
        summary = TickSummary(
            self.tree,
            self.tick_count,
            self.time,
            dt,
            idx,
            statuses,
            self.ctx.node_status.astype(SUMMARY_DTYPE, copy=False),
            self.ctx.aborted,
        )
        self.last_summary = summary
        for listener in self.tick_listeners:
            listener(summary)
        return summary

    def _run(
        self, dt: float, agents: Sequence[int] | IntArray | None, listening: bool, debugging: bool
    ) -> Generator[Event, None, TickSummary]:
        idx = self._start(dt, agents, listening, debugging)
        try:
            if len(idx) and (listening or debugging):
                statuses = yield from self.tree.root.tick(self.ctx, idx)
            else:  # nobody hears the events: the same tick without generators
                statuses = self._quiet(idx)
        finally:
            self._in_tick = False
            self.ctx.listening = False
        return self._finish(dt, idx, statuses)
