"""The runtime node: one instance per tree node, shared by every agent of the tree.

``tick(ctx, agents)`` and ``abort(ctx, agents)`` are generators (they yield
:class:`~btstudio.bt.events.Event` objects while someone listens) whose return value is
the array of statuses, one per agent in ``agents``. Subclasses implement
:meth:`Node.update`, also a generator, and declare their per-agent fields in ``STATE``.
The base class owns the bookkeeping every node shares, written once in :meth:`Node.tick`
for composites, decorators and leaves alike: the RUNNING
flags, starting (reset of ``reset_on_start`` fields), the per-tick summary arrays and
the events (only materialised while someone listens).
"""

from __future__ import annotations

from collections.abc import Generator, Mapping
from typing import Any, ClassVar

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.context import TickContext
from btstudio.bt.events import Event, EventKind
from btstudio.bt.status import IS_RUNNING, RUNNING, StatusArray, count_true
from btstudio.registry import NodeSpec

TickGen = Generator[Event, None, StatusArray]
AbortGen = Generator[Event, None, None]
EMPTY_AGENTS: IntArray = np.zeros(0, dtype=np.intp)
ONE_TRUE = np.ones(1, dtype=bool)  # the ``starting`` mask of a single starting agent
ONE_TRUE.flags.writeable = False


class Node:
    """Base of every runtime node (composites, decorators and the leaf wrapper)."""

    STATE: ClassVar[tuple[StateField, ...]] = ()
    SPEC: ClassVar[NodeSpec | None] = None  # the node type's spec (set by ``@builtin``)
    plain: ClassVar[bool] = False  # True: ticks through run() (leaves), not update()
    # False: update() ignores ``starting`` (always None then, unless fields reset on start)
    uses_starting: bool = True

    def __init__(
        self,
        node_id: str,
        type_name: str,
        params: Mapping[str, Any],
        children: tuple[Node, ...] = (),
        name: str | None = None,
    ) -> None:
        self.id = node_id
        self.type_name = type_name
        self.name = name or node_id
        self.params = dict(params)
        self.children = tuple(children)
        self.index = -1  # position in the tree's preorder list, set by Tree
        self.parent: Node | None = None
        self.resets = any(f.reset_on_start for f in self.STATE)  # begin() restores fields
        self.setup()

    def setup(self) -> None:
        """Read ``self.params`` / ``self.children`` into attributes (called by __init__)."""

    def __repr__(self) -> str:
        return f"<{self.type_name} {self.id!r}>"

    # -- the shared bookkeeping (the one place it is written) ---------------------------
    def tick(self, ctx: TickContext, agents: IntArray) -> TickGen:
        """Tick this node for ``agents``; yields events, returns their statuses.

        Before :meth:`update`: which agents start now (``starting``, a mask aligned with
        ``agents``, ``None`` for nobody) and the reset of their ``reset_on_start``
        fields; after it, the RUNNING flags and this tick's statuses. One agent takes
        the same steps on scalars (cheaper); leaves (``plain``) run without a generator.
        """
        listening = ctx.listening
        if listening:
            yield Event(EventKind.ENTERED, self, agents)
        index = self.index
        running = ctx.state.running
        starting: np.ndarray | None = None
        if len(agents) == 1:
            agent = agents[0]
            if not running[index, agent]:
                starting = ONE_TRUE
                if self.resets:
                    ctx.state.reset_on_start(index, agents)
            if self.plain:
                statuses = self.run(ctx, agents, starting)
            else:
                statuses = yield from self.update(ctx, agents, starting)
            status = statuses[0]
            running[index, agent] = status == RUNNING
            ctx.node_status[index, agent] = status
        else:
            row = running[index]
            if self.resets or self.uses_starting:
                was_running = row[agents]
                if count_true(was_running) != len(agents):
                    starting = ~was_running
                    if self.resets:
                        ctx.state.reset_on_start(index, agents[starting])
            if self.plain:
                statuses = self.run(ctx, agents, starting)
            else:
                statuses = yield from self.update(ctx, agents, starting)
            row[agents] = IS_RUNNING[statuses]
            ctx.node_status[index][agents] = statuses
        if listening:
            yield Event(EventKind.RETURNED, self, agents, statuses)
        return statuses

    def book(self, ctx: TickContext, agents: IntArray, statuses: StatusArray) -> None:
        """The bookkeeping after :meth:`update` alone (RUNNING flags, this tick's
        statuses): for a transparent node that starts nothing and keeps no state."""
        index = self.index
        if len(agents) == 1:
            agent, status = agents[0], statuses[0]
            ctx.state.running[index, agent] = status == RUNNING
            ctx.node_status[index, agent] = status
        else:
            ctx.state.running[index][agents] = IS_RUNNING[statuses]
            ctx.node_status[index][agents] = statuses

    def abort(self, ctx: TickContext, agents: IntArray) -> AbortGen:
        """Abort the agents of ``agents`` for which this node is RUNNING (others: no-op).

        RUNNING descendants are aborted first, then :meth:`on_abort` runs.
        """
        row = ctx.state.running[self.index]
        mask = row[agents]
        if not count_true(mask):
            return
        hit = agents[mask]
        for child in self.children:
            yield from child.abort(ctx, hit)
        self.on_abort(ctx, hit)
        row[hit] = False
        ctx.aborted[self.index, hit] = True
        if ctx.listening:
            yield Event(EventKind.ABORTED, self, hit)

    # -- what subclasses write ---------------------------------------------------------
    def update(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> TickGen:
        """Compute the statuses of ``agents``; ``starting`` masks those that start now
        (``None``: nobody starts). Tick children with ``yield from child.tick(...)``."""
        raise NotImplementedError
        yield  # pragma: no cover - makes this a generator

    def run(self, ctx: TickContext, agents: IntArray, starting: np.ndarray | None) -> StatusArray:
        """:meth:`update` of a node without children (``plain``): a plain call, as it
        has nothing to yield."""
        raise NotImplementedError

    def on_abort(self, ctx: TickContext, agents: IntArray) -> None:
        """Called for agents aborted while RUNNING (after their descendants)."""

    def walk(self) -> list[Node]:
        """This node and its descendants in preorder."""
        out = [self]
        for child in self.children:
            out.extend(child.walk())
        return out
