"""The events a tick yields: node entered, node returned, node aborted, breakpoint hit.

A tick is a generator of :class:`Event` objects (py_trees' idea of a tick as an
iterator): observers consume them and a debugger simply stops pulling when it wants to
pause. Events are only materialised while someone listens (``TickContext.listening``);
the unobserved tick pays one boolean test per node.
"""

from __future__ import annotations

from enum import StrEnum
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from btstudio.bt.status import StatusArray

if TYPE_CHECKING:
    from btstudio.bt.node import Node


class EventKind(StrEnum):
    """What happened at a node."""

    ENTERED = "entered"  # before the node does anything this tick
    RETURNED = "returned"  # after the node computed its statuses
    ABORTED = "aborted"  # the node was RUNNING and was aborted (stop hooks ran)
    BREAKPOINT = "breakpoint"  # a Breakpoint node was reached while a debugger is attached


class Event:
    """One event of a tick, for the agents in ``agents`` (indices into the population).

    ``statuses`` is aligned with ``agents`` for RETURNED events and ``None`` otherwise.
    A plain slotted class: cheap to create, as the event stream is built on the hot path
    whenever someone listens. Treat it as read-only.
    """

    __slots__ = ("agents", "kind", "node", "statuses")

    def __init__(
        self,
        kind: EventKind,
        node: Node,
        agents: npt.NDArray[np.intp],
        statuses: StatusArray | None = None,
    ) -> None:
        self.kind = kind
        self.node = node
        self.agents = agents
        self.statuses = statuses

    def __repr__(self) -> str:
        return f"Event({self.kind.value}, {self.node.id!r}, agents={self.agents.tolist()})"

    @property
    def node_id(self) -> str:
        return self.node.id

    def for_agent(self, agent: int) -> bool:
        """True when this event concerns ``agent``."""
        return bool(np.any(self.agents == agent))
