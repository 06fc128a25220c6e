"""The ``Log`` records of a recorded session for the studio's Log panel, by tick.

:class:`LogRing` is a sink of the session's log (:mod:`btstudio.engine.tree_log`): the
time machine commits its records at the end of every step as :class:`LogEntry` rows -
the fields of ``btstudio sim --log`` with ``tick`` the session tick after that step,
the one the scrubber shows - in a ring of ``capacity`` rows, counting what was dropped.
Ticks that are re-simulated (a seek, a replay of the recorded branch) were logged the
first time and are not logged twice; a fork forgets the old branch's rows after the
fork tick.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, replace
from typing import Any

from btstudio.engine.session import Session

LEVELS = ("debug", "info", "warning")


@dataclass(frozen=True)
class LogEntry:
    """One Log record of one fish (see the module docstring)."""

    tick: int  # session ticks done after the step that wrote it
    time: float
    fish: int
    tree: str
    node: str
    status: str
    level: str
    message: str


class LogRing:
    """A bounded ring of :class:`LogEntry` (see the module docstring)."""

    def __init__(self, capacity: int = 20_000) -> None:
        self.capacity = max(1, int(capacity))
        self.entries: deque[LogEntry] = deque(maxlen=self.capacity)
        self.dropped = 0
        self.total = 0  # changes whenever the rows change (readers compare it)
        self.last_tick = -1
        self._pending: list[LogEntry] = []

    def add(self, record: Any) -> None:
        """A sink for ``session.log`` (:mod:`btstudio.engine.tree_log`): keep the record
        until the step ends."""
        self._pending.append(
            LogEntry(
                record.tick,
                record.time,
                record.fish,
                record.tree,
                record.node,
                record.status,
                record.level,
                record.message,
            )
        )

    def commit(self, session: Session) -> int:
        """End of a step: keep its records, tagged with the session's tick, unless the
        tick was logged already (a re-simulation). Returns the rows added."""
        tick, pending, self._pending = session.tick, self._pending, []
        if tick <= self.last_tick:
            return 0
        self.last_tick = tick
        for entry in pending:
            if len(self.entries) == self.capacity:
                self.dropped += 1
            self.entries.append(replace(entry, tick=tick))
        source = getattr(session, "log", None)
        self.dropped = max(self.dropped, int(getattr(source, "dropped", 0)))
        self.total += len(pending)
        return len(pending)

    def drop_after(self, tick: int) -> None:
        """Forget the rows after ``tick`` (another future is being recorded)."""
        kept = [e for e in self.entries if e.tick <= tick]
        self.entries = deque(kept, maxlen=self.capacity)
        self.last_tick = min(self.last_tick, tick)
        self.total += 1  # readers refresh

    def matching(
        self, fish: int | None = None, node: str = "", level: str = "", text: str = ""
    ) -> list[LogEntry]:
        """The rows passing the Log panel's filters (empty filter: any)."""
        needle = text.lower()
        floor = LEVELS.index(level) if level in LEVELS else 0
        return [
            e
            for e in self.entries
            if (fish is None or e.fish == fish)
            and (not node or node in e.node)
            and (e.level not in LEVELS or LEVELS.index(e.level) >= floor)
            and (not needle or needle in e.message.lower() or needle in e.node.lower())
        ]
