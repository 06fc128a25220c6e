"""The tick context: what every node and leaf sees while a tick runs.

Public for leaves: ``time`` (simulation seconds, after this tick's step), ``dt``,
``tick`` (1 for the first tick), ``rng`` (the run's seeded ``numpy.random.Generator``),
``world`` (opaque: whatever the engine passes, e.g. the fish arrays), ``log`` (the
bounded :class:`~btstudio.bt.run_log.RunLog` that Log nodes write to), ``errors``
(exceptions isolated to ERROR statuses), :meth:`memory` (a leaf's per-agent arrays)
and :meth:`agent_uniform` (per-agent random streams). The remaining attributes are the
runtime's bookkeeping for the current tick.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from btstudio.bt import random_streams
from btstudio.bt.agent_state import AgentState, IntArray
from btstudio.bt.run_log import LogRecord as LogRecord  # re-exported (older imports)
from btstudio.bt.run_log import RunLog

if TYPE_CHECKING:
    from btstudio.bt.node import Node

TIME_EPSILON = 1e-9  # simulation times are sums of dt: compare them with a tolerance


@dataclass(frozen=True)
class LeafError:
    """An exception raised by a leaf hook, turned into ERROR for ``agent``."""

    tick: int
    node_id: str
    agent: int
    hook: str
    message: str


@dataclass
class TickContext:
    """Shared by all nodes during one tick (one instance per runner, updated each tick)."""

    state: AgentState
    rng: np.random.Generator
    seed: int = 0
    world: Any = None
    time: float = 0.0
    dt: float = 0.0
    tick: int = 0
    log: RunLog = field(default_factory=RunLog)
    errors: list[LeafError] = field(default_factory=list)
    listening: bool = False  # someone consumes events: materialise them
    debugging: bool = False  # a debugger drives the tick: Breakpoint nodes report
    node_status: np.ndarray = field(  # intp for small populations, int8 for large
        default_factory=lambda: np.zeros((0, 0), dtype=np.intp)
    )
    aborted: npt.NDArray[np.bool_] = field(default_factory=lambda: np.zeros((0, 0), dtype=bool))
    previous_status: npt.NDArray[np.int8] | None = None

    def memory(self, node: Node) -> dict[str, np.ndarray]:
        """The per-agent arrays ``node`` declared in ``STATE`` (index them by agent)."""
        return self.state.fields[node.index]

    def agent_uniform(self, node: Node, agents: IntArray, stream: int = 0) -> np.ndarray:
        """One uniform number in [0, 1) per agent, independent of the other agents.

        Each call with the same ``stream`` advances that node's per-agent draw counter
        (``node`` must declare a ``draws`` field, as :class:`Leaf` does on request).
        """
        draws = self.state.fields[node.index]["draws"]
        values = random_streams.uniform(
            self.seed + 7919 * stream, self.state.uids[agents], node.index, draws[agents]
        )
        draws[agents] += 1
        return values

    @property
    def agent_uids(self) -> np.ndarray:
        """Stable ids of all agents (index with the ``agents`` a hook receives)."""
        return self.state.uids
