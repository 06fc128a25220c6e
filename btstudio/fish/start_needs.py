"""Start need levels from the aquarium's population entries (``start: {hunger: 0.8}``).

The world lays fish out entry by entry, so entry ``k``'s fish are the ``k``-th block of
``scaled_counts(population, n)`` rows. Levels are set after the needs were drawn, so a
``start`` changes no random number drawn for anything else.
"""

from __future__ import annotations

from btstudio.fish.needs import Needs
from btstudio.sim.aquarium import PopulationEntry, scaled_counts


def apply_start_levels(needs: Needs, population: tuple[PopulationEntry, ...]) -> None:
    """Set the ``start`` levels of every population entry on its block of fish."""
    if not any(entry.start for entry in population):
        return
    counts = scaled_counts(population, len(needs))
    first = 0
    for entry, count in zip(population, counts, strict=True):
        for name, value in entry.start:
            getattr(needs, name)[first : first + count] = value
        first += count
