"""Per-agent state of a shared tree: one array per (node, field), indexed by agent.

The tree structure is immutable and shared; everything that differs between agents
(which node is RUNNING, a Sequence's current child, a Retry's failure count, a
Cooldown's ready time, a Mock's counter ...) lives here. Nodes declare their fields
with :class:`StateField`; adding, removing and resetting agents is generic.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from btstudio.bt.tree import Tree

IntArray = npt.NDArray[np.intp]


@dataclass(frozen=True)
class StateField:
    """One per-agent value a node keeps.

    ``fill`` is the value of a new or reset agent; with ``reset_on_start`` the value is
    also restored whenever the node starts (is ticked while not RUNNING).
    """

    name: str
    dtype: Any
    fill: Any
    reset_on_start: bool = True


class AgentState:
    """The arrays of every agent ticking one tree (rows = nodes, columns = agents)."""

    def __init__(self, tree: Tree, count: int, uids: Sequence[int] | None = None) -> None:
        self.tree = tree
        self.count = 0
        size = len(tree.nodes)
        self.running = np.zeros((size, 0), dtype=bool)
        self.uids = np.zeros(0, dtype=np.uint64)
        self.ticks = np.zeros(0, dtype=np.int64)  # how often each agent was ticked
        self.fields: list[dict[str, np.ndarray]] = [
            {f.name: np.zeros(0, dtype=f.dtype) for f in node.STATE} for node in tree.nodes
        ]
        self._resets = [
            tuple((f.name, f.fill) for f in node.STATE if f.reset_on_start) for node in tree.nodes
        ]
        self._next_uid = 0
        self.add(count, uids)

    def add(self, count: int, uids: Sequence[int] | None = None) -> IntArray:
        """Append ``count`` fresh agents; returns their indices.

        ``uids`` (default: increasing numbers never reused) key each agent's random
        streams, so an agent's trace does not depend on who else is in the population.
        """
        if count < 0:
            raise ValueError("cannot add a negative number of agents")
        if uids is None:
            new_uids = np.arange(self._next_uid, self._next_uid + count, dtype=np.uint64)
        else:
            new_uids = np.asarray(list(uids), dtype=np.uint64)
            if new_uids.shape != (count,):
                raise ValueError(f"need {count} uids, got {len(new_uids)}")
        if count:
            self._next_uid = max(self._next_uid, int(new_uids.max()) + 1)
        start = self.count
        self.running = np.concatenate(
            [self.running, np.zeros((self.running.shape[0], count), dtype=bool)], axis=1
        )
        self.uids = np.concatenate([self.uids, new_uids])
        self.ticks = np.concatenate([self.ticks, np.zeros(count, dtype=np.int64)])
        for node, arrays in zip(self.tree.nodes, self.fields, strict=True):
            for f in node.STATE:
                arrays[f.name] = np.concatenate(
                    [arrays[f.name], np.full(count, f.fill, dtype=f.dtype)]
                )
        self.count += count
        return np.arange(start, self.count, dtype=np.intp)

    def remove(self, indices: Sequence[int] | IntArray) -> None:
        """Drop agents; later agents move down (keep world arrays in step)."""
        idx = np.asarray(indices, dtype=np.intp)
        self.running = np.delete(self.running, idx, axis=1)
        self.uids = np.delete(self.uids, idx)
        self.ticks = np.delete(self.ticks, idx)
        for arrays in self.fields:
            for name in arrays:
                arrays[name] = np.delete(arrays[name], idx)
        self.count = len(self.uids)

    def reset(self, indices: Sequence[int] | IntArray) -> None:
        """Put agents back to their initial state (no stop hooks: see TreeRunner)."""
        idx = np.asarray(indices, dtype=np.intp)
        self.running[:, idx] = False
        self.ticks[idx] = 0
        for node, arrays in zip(self.tree.nodes, self.fields, strict=True):
            for f in node.STATE:
                arrays[f.name][idx] = f.fill

    def reset_on_start(self, node_index: int, agents: IntArray) -> None:
        """Restore the ``reset_on_start`` fields of one node for starting agents."""
        arrays = self.fields[node_index]
        for name, fill in self._resets[node_index]:
            arrays[name][agents] = fill
