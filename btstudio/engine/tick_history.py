"""Per-tick history of a session over its recorded range: what the scrubber, the plots
and the population view draw.

A :class:`TickRecord` keeps, for one tick (the state after that many steps), every
tree's node statuses per agent (``int8`` nodes x agents, from the runner's last
summary), the fish's needs, speed and depth, and - when the step kept the steering debug
record - each steering behaviour's force magnitude per fish. Records are small
(about 3.5 kB at 50 fish with a 45-node tree) and live in a bounded ring keyed by tick.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from btstudio.engine.session import Session

SERIES = ("hunger", "stress", "fatigue", "speed", "depth")


@dataclass
class TickRecord:
    """One tick of history (see the module docstring)."""

    tick: int
    time: float
    statuses: dict[str, np.ndarray]  # tree -> int8 (nodes, agents); 0 = not visited
    values: np.ndarray  # float32 (len(SERIES), fish)
    forces: dict[str, np.ndarray] = field(default_factory=dict)  # behaviour -> |F| (fish,)

    @property
    def nbytes(self) -> int:
        arrays = [*self.statuses.values(), self.values, *self.forces.values()]
        return sum(a.nbytes for a in arrays)


def take_record(session: Session) -> TickRecord:
    """The history record of ``session`` as it stands now."""
    fish = session.world.fish
    needs = session.fish_world.needs
    values = np.empty((len(SERIES), fish.n), dtype=np.float32)
    values[0] = needs.hunger
    values[1] = needs.stress
    values[2] = needs.fatigue
    sq = fish.velocity * fish.velocity  # np.linalg.norm(velocity, axis=1), bit for bit
    values[3] = np.sqrt((sq[:, 0] + sq[:, 1]) + sq[:, 2]) if fish.n else 0.0
    values[4] = fish.position[:, 1] if fish.n else 0.0
    statuses: dict[str, np.ndarray] = {}
    for name, slot in session.trees.items():
        summary = slot.runner.last_summary
        if summary is not None:
            statuses[name] = summary.node_status.copy()
    forces: dict[str, np.ndarray] = {}
    debug = session.last_debug
    if debug is not None and debug.n == fish.n and debug.forces:
        forces = _magnitudes(debug.forces, fish.n)
    return TickRecord(session.tick, session.time, statuses, values, forces)


def _magnitudes(forces: dict[str, np.ndarray], n: int) -> dict[str, np.ndarray]:
    """``|F|`` per fish of every behaviour's (n, 3) force, as float32, in one pass over
    all behaviours - bit for bit ``np.linalg.norm(f, axis=1)``, which sums the squared
    components in this order, ``(x + y) + z`` (a reduction over a 3-long axis is also
    the slowest way numpy has to add three numbers)."""
    stacked = np.concatenate(list(forces.values()))
    sq = stacked * stacked
    out = np.sqrt((sq[:, 0] + sq[:, 1]) + sq[:, 2]).astype(np.float32).reshape(len(forces), n)
    return dict(zip(forces, out, strict=True))


class TickHistory:
    """A ring of :class:`TickRecord` by tick, at most ``capacity`` ticks."""

    def __init__(self, capacity: int = 18_000) -> None:
        self.capacity = max(1, int(capacity))
        self.records: dict[int, TickRecord] = {}

    def __len__(self) -> int:
        return len(self.records)

    def add(self, record: TickRecord) -> None:
        self.records[record.tick] = record
        while len(self.records) > self.capacity:
            del self.records[min(self.records)]

    def get(self, tick: int) -> TickRecord | None:
        return self.records.get(tick)

    def ticks(self) -> list[int]:
        return sorted(self.records)

    def drop_after(self, tick: int) -> None:
        """Forget the records after ``tick`` (another future is being recorded)."""
        for t in [t for t in self.records if t > tick]:
            del self.records[t]

    def drop_before(self, tick: int) -> None:
        for t in [t for t in self.records if t < tick]:
            del self.records[t]

    def copy_until(self, tick: int) -> TickHistory:
        out = TickHistory(self.capacity)
        out.records = {t: r for t, r in self.records.items() if t <= tick}
        return out

    @property
    def nbytes(self) -> int:
        return sum(r.nbytes for r in self.records.values())

    def series(self, name: str, fish: int) -> tuple[np.ndarray, np.ndarray]:
        """``(ticks, values)`` of one fish's ``name`` (a :data:`SERIES` entry or a
        steering behaviour's force) over the kept range; NaN where unknown."""
        ticks = self.ticks()
        out = np.full(len(ticks), np.nan)
        row = SERIES.index(name) if name in SERIES else -1
        for i, t in enumerate(ticks):
            record = self.records[t]
            if row >= 0:
                if fish < record.values.shape[1]:
                    out[i] = record.values[row, fish]
            else:
                force = record.forces.get(name)
                if force is not None and fish < force.size:
                    out[i] = force[fish]
        return np.asarray(ticks, dtype=np.int64), out

    def behaviours(self) -> list[str]:
        """Steering behaviours with recorded forces, in first-seen order."""
        names: dict[str, None] = {}
        for t in self.ticks():
            names.update(dict.fromkeys(self.records[t].forces))
        return list(names)

    def node_share(self, tree: str, agents: Iterable[int], until: int, last: int) -> np.ndarray:
        """Per node, the share of (tick, agent) pairs of the ``last`` ticks up to
        ``until`` in which the agents were in that node (visited it)."""
        rows = list(agents)
        total: np.ndarray | None = None
        counted = 0
        for t in range(until - last + 1, until + 1):
            record = self.records.get(t)
            status = record.statuses.get(tree) if record is not None else None
            if status is None or not rows:
                continue
            hits = (status[:, rows] != 0).sum(axis=1)
            total = hits if total is None or total.shape != hits.shape else total + hits
            counted += len(rows)
        if total is None or counted == 0:
            return np.zeros(0)
        return total / counted
