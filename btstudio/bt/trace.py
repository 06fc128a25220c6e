"""Dry runs for one agent with no world: what ``btstudio trace`` prints (FORMATS.md §3).

Only built-in and world-free leaves (Mock) act; every other leaf returns FAILED. Each
tick becomes one JSON object with keys in the fixed order tick, time, status, visited,
aborted (and log); ``visited`` comes from the tick's ENTERED/RETURNED events (entry
order), ``aborted`` from its ABORTED events, and ``log`` - only on ticks where Log nodes
wrote - lists their records in write order.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

from btstudio.bt.events import Event, EventKind
from btstudio.bt.runner import TreeRunner
from btstudio.bt.status import status_name
from btstudio.bt.tree import NodeLike, Tree
from btstudio.registry import Registry

TIME_DIGITS = 9  # tick × dt, rounded: 0.3, never 0.30000000000000004


class TraceRecorder:
    """Observer that collects one agent's visited nodes (entry order) and aborts."""

    def __init__(self, agent: int = 0) -> None:
        self.agent = agent
        self.visited: list[list[str]] = []
        self.aborted: list[str] = []
        self._open: dict[str, list[list[str]]] = {}

    def clear(self) -> None:
        self.visited, self.aborted, self._open = [], [], {}

    def __call__(self, event: Event) -> None:
        if not event.for_agent(self.agent):
            return
        node_id = event.node.id
        if event.kind is EventKind.ENTERED:
            entry = [node_id, ""]
            self.visited.append(entry)
            self._open.setdefault(node_id, []).append(entry)
        elif event.kind is EventKind.RETURNED:
            assert event.statuses is not None
            status = event.statuses[list(event.agents).index(self.agent)]
            self._open[node_id].pop()[1] = status_name(status)
        elif event.kind is EventKind.ABORTED:
            self.aborted.append(node_id)


def trace_records(
    root: NodeLike, registry: Registry, ticks: int = 10, dt: float = 0.1, seed: int = 0
) -> Iterator[dict[str, Any]]:
    """Build the tree world-free and yield one trace record per tick for one agent."""
    tree = Tree.build(root, registry, world_free_only=True)
    runner = TreeRunner(tree, 1, seed=seed)
    recorder = TraceRecorder(0)
    runner.observers.append(recorder)
    for tick in range(1, ticks + 1):
        recorder.clear()
        summary = runner.tick(dt)
        status = summary.status_of(0)
        record: dict[str, Any] = {
            "tick": tick,
            "time": round(tick * dt, TIME_DIGITS),
            "status": status.name if status is not None else "NONE",
            "visited": [list(v) for v in recorder.visited],
            "aborted": list(recorder.aborted),
        }
        log = [r.to_dict() for r in runner.drain_log() if r.agent == 0]
        if log:
            record["log"] = log
        yield record


def trace_lines(
    root: NodeLike, registry: Registry, ticks: int = 10, dt: float = 0.1, seed: int = 0
) -> Iterator[str]:
    """The JSON lines of :func:`trace_records` (no trailing newline)."""
    for record in trace_records(root, registry, ticks, dt, seed):
        yield json.dumps(record)
