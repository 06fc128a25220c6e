"""The run's log: what ``Log`` nodes write (FORMATS.md §2), bounded.

A :class:`LogRecord` is one agent's record: the tick and time it was written, the
agent (index into the runner's population), the Log node's id, the status its child
returned, and the node's level and message. :class:`RunLog` keeps the records in write
order in a ring of ``capacity`` entries: when full, the oldest record is dropped and
counted in :attr:`RunLog.dropped`, so a long run that nobody drains cannot fill memory.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass

DEFAULT_CAPACITY = 10_000


@dataclass(frozen=True, slots=True)
class LogRecord:
    """One record a Log node wrote for one agent."""

    tick: int
    time: float
    agent: int
    node_id: str
    status: str  # SUCCESS, FAILED, RUNNING or ERROR
    level: str  # debug, info or warning
    message: str  # "" when the node has none

    def to_dict(self) -> dict[str, str]:
        """The record as ``btstudio trace`` prints it (FORMATS.md §3)."""
        return {
            "node": self.node_id,
            "status": self.status,
            "level": self.level,
            "message": self.message,
        }


class RunLog:
    """Log records in write order, at most ``capacity`` of them (oldest dropped first)."""

    def __init__(self, capacity: int = DEFAULT_CAPACITY) -> None:
        if capacity < 1:
            raise ValueError(f"a log needs room for at least one record, got {capacity}")
        self.capacity = capacity
        self._records: deque[LogRecord] = deque(maxlen=capacity)
        self.dropped = 0  # records lost to the bound (a reader that reports them resets it)

    def __len__(self) -> int:
        return len(self._records)

    def __iter__(self) -> Iterator[LogRecord]:
        return iter(self._records)

    def write(self, record: LogRecord) -> None:
        """Append ``record``; when full, the oldest record is dropped and counted."""
        if len(self._records) == self.capacity:
            self.dropped += 1
        self._records.append(record)

    def drain(self) -> list[LogRecord]:
        """Every record kept, in write order; the log is empty afterwards."""
        records = list(self._records)
        self._records.clear()
        return records
