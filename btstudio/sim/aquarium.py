"""The aquarium description: tank, decoration, rest places, clock, population, seed.

Plain data, as read from an ``aquarium/1`` file by :mod:`btstudio.sim.aquarium_file`
(the file format is documented there) or built in code by tests and tools.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from btstudio.sim.decoration import Decoration, RestPlace
from btstudio.sim.tank import Tank


@dataclass(frozen=True)
class PopulationEntry:
    """``count`` fish of species ``species`` (a species name); ``start`` sets the need
    levels (``hunger``, ``stress``, ``fatigue`` in 0..1) these fish start with instead of
    the drawn defaults."""

    species: str
    count: int
    start: tuple[tuple[str, float], ...] = ()


@dataclass(frozen=True)
class ClockSettings:
    """Day length in simulated seconds and the hour of day at t = 0."""

    day_length: float = 1440.0
    start_hour: float = 9.0


@dataclass(frozen=True)
class Aquarium:
    """Everything an aquarium file says."""

    name: str = "aquarium"
    description: str = ""
    tank: Tank = field(default_factory=Tank)
    decorations: tuple[Decoration, ...] = ()
    rest_places: tuple[RestPlace, ...] = ()
    clock: ClockSettings = field(default_factory=ClockSettings)
    population: tuple[PopulationEntry, ...] = ()
    seed: int = 0
    dt: float = 1.0 / 30.0
    source: str = "<memory>"

    @property
    def fish_count(self) -> int:
        return sum(p.count for p in self.population)


def scaled_counts(population: tuple[PopulationEntry, ...], total: int) -> list[int]:
    """Counts per entry scaled to ``total`` fish (largest remainder; deterministic)."""
    base = sum(p.count for p in population)
    if total < 0:
        raise ValueError("fish count must be >= 0")
    if base == 0 or not population:
        return [0 for _ in population]
    exact = [p.count * total / base for p in population]
    counts = [int(x) for x in exact]
    order = sorted(range(len(exact)), key=lambda i: (-(exact[i] - counts[i]), i))
    for i in order[: total - sum(counts)]:
        counts[i] += 1
    return counts
