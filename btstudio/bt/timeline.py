"""A ring buffer of tick summaries: what a timeline view draws.

:class:`Timeline` subscribes to a runner's ``tick_listeners`` and keeps, for the last
``capacity`` ticks, each agent's status at every node (``int8``, 0 = not visited) and
the aborts. Memory is ``capacity x nodes x agents`` bytes (x2): 600 ticks of a 30-node
tree for 500 fish is 18 MB. Populations that change size restart the buffer.
"""

from __future__ import annotations

import numpy as np

from btstudio.bt.runner import TickSummary, TreeRunner


class Timeline:
    """The last ``capacity`` ticks of one runner, queryable per agent and node."""

    def __init__(self, runner: TreeRunner, capacity: int = 600) -> None:
        if capacity < 1:
            raise ValueError("capacity must be at least 1")
        self.runner = runner
        self.capacity = capacity
        self._status: np.ndarray | None = None
        self._aborted: np.ndarray | None = None
        self._tick = np.zeros(capacity, dtype=np.int64)
        self._time = np.zeros(capacity, dtype=np.float64)
        self._count = 0  # ticks recorded since the buffer (re)started
        runner.tick_listeners.append(self.record)

    def detach(self) -> None:
        self.runner.tick_listeners.remove(self.record)

    def clear(self) -> None:
        self._count = 0
        self._status = self._aborted = None

    def record(self, summary: TickSummary) -> None:
        """Keep one tick (called by the runner after every tick)."""
        shape = summary.node_status.shape
        if self._status is None or self._status.shape[1:] != shape:
            self._status = np.zeros((self.capacity, *shape), dtype=np.int8)
            self._aborted = np.zeros((self.capacity, *shape), dtype=bool)
            self._count = 0
        assert self._aborted is not None
        slot = self._count % self.capacity
        self._status[slot] = summary.node_status
        self._aborted[slot] = summary.aborted
        self._tick[slot] = summary.tick
        self._time[slot] = summary.time
        self._count += 1

    def carry_over(self, old: Timeline, rows: dict[int, int]) -> bool:
        """Take ``old``'s history (a hot reload): ``rows`` maps old node rows to this
        tree's rows for the nodes that remain; new nodes read as not visited in the
        past ticks. False (nothing taken) when the population or capacity differ."""
        if old._status is None or old._aborted is None or old.capacity != self.capacity:
            return False
        agents = old._status.shape[2]
        if agents != self.runner.state.count:
            return False
        size = len(self.runner.tree.nodes)
        src = np.fromiter(rows.keys(), dtype=np.intp, count=len(rows))
        dst = np.fromiter(rows.values(), dtype=np.intp, count=len(rows))
        self._status = np.zeros((self.capacity, size, agents), dtype=np.int8)
        self._aborted = np.zeros((self.capacity, size, agents), dtype=bool)
        self._status[:, dst] = old._status[:, src]
        self._aborted[:, dst] = old._aborted[:, src]
        self._tick[:] = old._tick
        self._time[:] = old._time
        self._count = old._count
        return True

    def __len__(self) -> int:
        return min(self._count, self.capacity)

    def _order(self) -> np.ndarray:
        n = len(self)
        start = self._count - n
        return (np.arange(start, start + n) % self.capacity).astype(np.intp)

    @property
    def ticks(self) -> np.ndarray:
        """Tick numbers kept, oldest first."""
        return self._tick[self._order()]

    @property
    def times(self) -> np.ndarray:
        return self._time[self._order()]

    def agent(self, agent: int) -> tuple[np.ndarray, np.ndarray]:
        """``(status, aborted)`` of ``agent``: arrays (ticks, nodes), oldest tick first."""
        if self._status is None or self._aborted is None:
            size = len(self.runner.tree.nodes)
            return np.zeros((0, size), np.int8), np.zeros((0, size), bool)
        order = self._order()
        return self._status[order, :, agent], self._aborted[order, :, agent]

    def node(self, node_id: str, agent: int) -> np.ndarray:
        """Status of one node for one agent per kept tick (0 = not visited)."""
        row = self.runner.tree.node(node_id).index
        return self.agent(agent)[0][:, row]
