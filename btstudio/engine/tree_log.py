"""The session's log: every tree's ``Log`` records, per fish, bounded.

After each tree ticks, :meth:`SessionLog.collect` drains its runner's records and turns
each into a :class:`SessionLogRecord` - tick, time, fish (world index), tree name, node
id, status, level, message - kept in write order in a ring of ``capacity`` records (the
oldest dropped first and counted in :attr:`SessionLog.dropped`, together with any the
runner itself dropped). Sinks (callables) see every record as it is collected:
:class:`JsonLinesWriter` is the one ``btstudio sim --log FILE`` uses; the studio's Log
panel reads :meth:`SessionLog.records` or adds its own sink.
"""

from __future__ import annotations

import json
from collections import deque
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import IO, TYPE_CHECKING, Any

if TYPE_CHECKING:
    from btstudio.engine.tree_slot import TreeSlot

DEFAULT_CAPACITY = 50_000


@dataclass(frozen=True, slots=True)
class SessionLogRecord:
    """One Log record of one fish; the keys of ``btstudio sim --log`` lines."""

    tick: int
    time: float
    fish: int
    tree: str
    node: str
    status: str
    level: str
    message: str

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


Sink = Callable[[SessionLogRecord], None]


class SessionLog:
    """The records of every tree of a session (see the module docstring)."""

    def __init__(self, capacity: int = DEFAULT_CAPACITY) -> None:
        if capacity < 1:
            raise ValueError(f"a log needs room for at least one record, got {capacity}")
        self.capacity = capacity
        self._records: deque[SessionLogRecord] = deque(maxlen=capacity)
        self.dropped = 0
        self.sinks: list[Sink] = []

    def __len__(self) -> int:
        return len(self._records)

    def records(self) -> list[SessionLogRecord]:
        """The records kept, oldest first."""
        return list(self._records)

    def clear(self) -> None:
        self._records.clear()

    def collect(self, tree: str, slot: TreeSlot) -> None:
        """Take the records ``slot``'s runner wrote this tick."""
        log = slot.runner.log
        if log.dropped:  # the runner's own ring overflowed within one tick
            self.dropped, log.dropped = self.dropped + log.dropped, 0
        if not len(log):
            return
        fish = slot.fish
        keep, sinks = self._records, self.sinks
        for r in log.drain():
            record = SessionLogRecord(
                r.tick, r.time, int(fish[r.agent]), tree, r.node_id, r.status, r.level, r.message
            )
            if len(keep) == self.capacity:
                self.dropped += 1
            keep.append(record)
            for sink in sinks:
                sink(record)


class JsonLinesWriter:
    """A sink writing each record as one JSON object per line to ``stream``."""

    def __init__(self, stream: IO[str]) -> None:
        self.stream = stream
        self.written = 0

    def __call__(self, record: SessionLogRecord) -> None:
        self.stream.write(json.dumps(record.to_dict()) + "\n")
        self.written += 1
