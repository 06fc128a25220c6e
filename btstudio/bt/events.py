"""The events a tick yields: node entered, node returned, node aborted, breakpoint hit.

A tick is a generator of :class:`Event` objects (py_trees' idea of a tick as an
iterator): observers consume them and a debugger simply stops pulling when it wants to
pause. Events are only materialised while someone listens (``TickContext.listening``);
the unobserved tick pays one boolean test per node.
"""

from __future__ import annotations

from dataclasses import dataclass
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


@dataclass(frozen=True)
class Event:
    """One event of a tick, for the agents in ``agents`` (indices into the population).

    ``statuses`` is aligned with ``agents`` for RETURNED events and ``None`` otherwise.
    """

    kind: EventKind
    node: Node
    agents: npt.NDArray[np.intp]
    statuses: StatusArray | None = None

    @property
    def node_id(self) -> str:
        return self.node.id

    def for_agent(self, agent: int) -> bool:
        """True when this event concerns ``agent``."""
        return bool(np.any(self.agents == agent))
