"""Per-tick samples of a running session, kept as cumulative series so any time window
of the run can be read afterwards (a difference of two rows).

After every step the probe stores, per species (the last column is "all fish"):
the cumulative event counters (food eaten, flights, chases, feints), the cumulative
fish-ticks per top-level branch, the running sums behind the sim report's means
(polarization, nearest-neighbour distance, depth band) and the need levels, the
all-fish counts (outside the tank, inside decoration, non-finite), and the longest
current corner streak. Row 0 is the state before the first step, row ``k`` after step
``k`` (time ``k * dt``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from btstudio.engine.run_metrics import Metrics
from btstudio.engine.session import Session

NEEDS = ("hunger", "stress", "fatigue")
_COUNTERS = ("food_eaten", "flee_events", "chases", "feints", "displays", "courtships")


@dataclass
class ProbeSeries:
    """The sampled series of one run (rows: ticks 0..T; columns: species + all)."""

    dt: float
    species: list[str]
    counts: np.ndarray
    series: dict[str, np.ndarray] = field(default_factory=dict)
    branches: dict[str, np.ndarray] = field(default_factory=dict)
    branch_total: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    event_ticks: dict[str, list[int]] = field(default_factory=dict)

    @property
    def ticks(self) -> int:
        return int(self.branch_total.shape[0]) - 1

    def column(self, species: str | None) -> int:
        return len(self.species) if species is None else self.species.index(species)


class Probe:
    """Samples a :class:`Session` after each step (see the module docstring)."""

    def __init__(self, session: Session) -> None:
        self.session = session
        self.metrics = Metrics(session.world, 10)
        self.names = [s.name for s in session.species]
        self.n = len(self.names)
        self.rows: dict[str, list[np.ndarray]] = {}
        self.branch_rows: list[dict[str, np.ndarray]] = []
        self.total_rows: list[np.ndarray] = []
        self.sums = {need: np.zeros(self.n + 1) for need in NEEDS}
        self.need_n = np.zeros(self.n + 1)
        self.sample()

    def _per_species(self, values: np.ndarray) -> np.ndarray:
        """Sums of a per-fish array per species, plus the all-fish total."""
        f = self.session.world.fish
        out = np.zeros(self.n + 1)
        if f.n:
            out[: self.n] = np.bincount(f.species, weights=values, minlength=self.n)[: self.n]
            out[self.n] = float(values.sum())
        return out

    def _add(self, name: str, row: np.ndarray) -> None:
        self.rows.setdefault(name, []).append(row)

    def sample(self) -> None:
        """Append one row (call once before the run and after every step)."""
        session = self.session
        first = not self.total_rows
        if not first:
            self.metrics.sample()
        m = self.metrics
        fw = session.fish_world
        for name in _COUNTERS:
            arr = fw.counters.get(name)
            self._add(
                name,
                self._per_species(arr.astype(float)) if arr is not None else np.zeros(self.n + 1),
            )
        n = session.world.fish.n
        if not first and n:
            needs = fw.needs
            for need in NEEDS:
                self.sums[need] += self._per_species(getattr(needs, need))
            self.need_n += self._per_species(np.ones(n))
        for need in NEEDS:
            self._add(f"{need}.sum", self.sums[need].copy())
        self._add("needs.n", self.need_n.copy())
        for key, num, den in (
            ("polarization", m.pol_sum, m.pol_n),
            ("nnd_body_lengths", m.nnd_sum, m.nnd_n),
            ("depth_band_share", m.band_in, m.band_n),
        ):
            self._add(f"{key}.sum", np.append(num, num.sum()))
            self._add(f"{key}.n", np.append(den, den.sum()))
        totals = np.zeros(self.n + 1)
        totals[self.n] = 1.0
        self._add("outside_tank", totals * m.outside)
        self._add("obstacle_penetrations", totals * m.penetrations)
        self._add("nan_count", totals * m.nan)
        streak = np.zeros(self.n + 1)
        if n and m.streak.shape[0] == n:
            species = session.world.fish.species
            np.maximum.at(streak, species, m.streak.astype(float))
            streak[self.n] = float(m.streak.max())
        self._add("corner_streak", streak)
        branch_now: dict[str, np.ndarray] = {}
        total = np.zeros(self.n + 1)
        for s in range(self.n):
            for label, count in session.stats.branch_ticks.get(s, {}).items():
                row = branch_now.setdefault(label, np.zeros(self.n + 1))
                row[s] += count
                row[self.n] += count
                total[s] += count
                total[self.n] += count
        self.branch_rows.append(branch_now)
        self.total_rows.append(total)

    def series(self) -> ProbeSeries:
        """The samples so far as arrays."""
        f = self.session.world.fish
        counts = np.zeros(self.n + 1)
        if f.n:
            counts[: self.n] = np.bincount(f.species, minlength=self.n)[: self.n]
            counts[self.n] = f.n
        labels = sorted({label for row in self.branch_rows for label in row})
        zero = np.zeros(self.n + 1)
        branches = {
            label: np.array([row.get(label, zero) for row in self.branch_rows]) for label in labels
        }
        event_ticks: dict[str, list[int]] = {}
        for event in self.session.events:
            event_ticks.setdefault(event.type, []).append(event.tick)
        return ProbeSeries(
            dt=self.session.world.dt,
            species=list(self.names),
            counts=counts,
            series={k: np.array(v) for k, v in self.rows.items()},
            branches=branches,
            branch_total=np.array(self.total_rows),
            event_ticks=event_ticks,
        )
