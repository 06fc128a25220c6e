"""What the debugger dock shows, copied on the simulation's thread (Qt-free).

The dock never reads the session while the worker steps it: it queues
:func:`take_snapshot` on the source's thread (between steps, or while paused) and draws
the immutable :class:`DebugSnapshot` it gets back.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from btstudio.bt.node import Node
from btstudio.bt.status import Status
from btstudio.engine.session_debugger import PauseLocation, SessionDebugger


@dataclass(frozen=True)
class DebugSnapshot:
    """The debugger's state and the selected fish's recent ticks."""

    paused: bool
    location: PauseLocation | None
    tick: int
    fish: int | None = None
    tree: str | None = None
    node_ids: tuple[str, ...] = ()
    labels: tuple[str, ...] = ()  # indented names, one per node (preorder)
    statuses: dict[str, str] = field(default_factory=dict)  # this tick so far
    ticks: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    history: np.ndarray = field(default_factory=lambda: np.zeros((0, 0), np.int8))

    def tick_statuses(self, column: int) -> dict[str, str]:
        """``{node_id: status name}`` of the kept tick ``column`` (0 = oldest)."""
        return status_names(self.node_ids, self.history[column])


def status_names(node_ids: tuple[str, ...], row: np.ndarray) -> dict[str, str]:
    """Status names of the visited nodes of one tick row."""
    return {nid: Status(int(v)).name for nid, v in zip(node_ids, row.tolist(), strict=True) if v}


def take_snapshot(debugger: SessionDebugger, fish: int | None, ticks: int = 120) -> DebugSnapshot:
    """Copy the debugger state; with ``fish`` also its tree, statuses and last ``ticks``."""
    session = debugger.session
    location = debugger.location
    if fish is None or not 0 <= fish < session.world.fish.n:
        return DebugSnapshot(debugger.paused, location, session.tick)
    slot, _agent = session.slot_of_fish(fish)
    timeline, agent = debugger.timeline(fish)
    nodes = slot.tree.nodes
    depth = _depths(slot.tree.root)
    labels = tuple("  " * depth[n.id] + n.name for n in nodes)
    status = timeline.agent(agent)[0][-ticks:].copy()
    kept = timeline.ticks[-ticks:].copy()
    statuses = {nid: Status(v).name for nid, v in debugger.statuses(fish).items()}
    return DebugSnapshot(
        debugger.paused,
        location,
        session.tick,
        fish,
        slot.name,
        tuple(n.id for n in nodes),
        labels,
        statuses,
        kept,
        status,
    )


def _depths(root: Node) -> dict[str, int]:
    out: dict[str, int] = {}
    stack = [(root, 0)]
    while stack:
        node, d = stack.pop()
        out[node.id] = d
        stack.extend((c, d + 1) for c in node.children)
    return out
